"""Scenarios as data: dataclasses, TOML loading and validation.

A :class:`Scenario` holds everything about a scene: robots (initial state,
radius, target motion), stationary discs, walls, the controller's gains, the
direction field, and the simulation settings. It validates itself on
construction, so a bad scene raises :class:`ValueError` naming the field
before any simulation starts. The TOML format is documented in the README;
the built-in scenes live in ``tsm_analysis/scenarios/*.toml``.
"""

from __future__ import annotations

import dataclasses
import tomllib
import warnings
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from tsm_analysis.core.direction import DirectionField, Directionless, SteepestDescent
from tsm_analysis.core.kalman import KF_MODELS, initial_covariance, line_of_sight_blocked, state_dim
from tsm_analysis.core.obstacles import Obstacles, clearance, obstacle_terms
from tsm_analysis.core.potential import POTENTIALS, make_potential
from tsm_analysis.core.scaling import SCALING_RULES, ClearanceScaling
from tsm_analysis.core.sliding import SWITCHING_LAWS
from tsm_analysis.core.targets import CircleTarget, LineTarget, StationaryTarget, Target, WaypointTarget
from tsm_analysis.core.tsm import TSMGains

FIELD_KINDS = ("directionless", *POTENTIALS)
MODES = ("sampled", "continuous")
#: Explicit Runge-Kutta solvers only: Radau and BDF return wrong answers with
#: success=True on these switching laws (PYTHON_CONTROL_NOTES.md).
SOLVERS = ("RK45", "RK23", "DOP853")
WALL_DISTANCES = {"abs": 1.0, "square": 2.0}
#: Default hold radius in units of ``K h^2``, the distance a sampled sgn law
#: moves the robot in one step. Below ~10 a robot chattering into the target
#: can cross the hold region in one step and leave it with a large bearing
#: rate, which the polar law turns into a spiral; 30 leaves margin.
HOLD_FACTOR = 30.0


class SingularExponentWarning(UserWarning):
    """Warned when a scenario opts in to ``2m <= n`` (singular ``u_r``)."""


def _finite(name: str, value: Any) -> None:
    arr = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: expected finite numbers, got {value!r}")


def _vec2(name: str, value: Any) -> tuple[float, float]:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected two numbers [x, y], got {value!r}") from None
    if arr.shape != (2,):
        raise ValueError(f"{name}: expected two numbers [x, y], got {value!r}")
    _finite(name, arr)
    return float(arr[0]), float(arr[1])


def _positive(name: str, value: Any, allow_zero: bool = False) -> None:
    _finite(name, value)
    if (value < 0) if allow_zero else (value <= 0):
        raise ValueError(f"{name}: expected a number {'>= 0' if allow_zero else '> 0'}, got {value!r}")


#: Estimator kinds: the true target signals, or a Kalman filter on noisy positions.
ESTIMATOR_KINDS = ("oracle", *KF_MODELS)


@dataclass(frozen=True)
class EstimatorSpec:
    """Where a robot's controller gets its target's position, velocity and acceleration.

    TOML: the sub-table ``[robots.estimator]``.

    Parameters
    ----------
    kind : {'oracle', 'kf-cv', 'kf-ca'}
        ``oracle``: the true target signals (the paper's assumption);
        ``kf-cv`` / ``kf-ca``: a constant-velocity / constant-acceleration
        Kalman filter on noisy position measurements (``core.kalman``).
    process_noise : float
        Intensity ``q`` of the white noise on the model's highest derivative
        (m^2/s^3 for cv, m^2/s^5 for ca), >= 0.
    measurement_std : float
        Standard deviation of each measured coordinate, > 0 for a filter.
    seed : int
        Seed of the measurement noise sequence, >= 0 (give robots distinct seeds).
    dropout_windows : tuple of (start, stop)
        Times ``[start, stop)`` without measurements.
    line_of_sight : bool
        Also drop the measurement while a stationary disc lies between the
        robot and its target.
    velocity_std, acceleration_std : float
        Prior spread of the unmeasured velocity and acceleration at
        initialisation, > 0 (used when `initial_covariance` is None).
    initial_covariance : tuple or None
        Covariance after initialisation from the first measurement:
        ``n x n`` symmetric positive definite, or ``n`` positive variances
        (the diagonal); ``n = 4`` (cv) or 6 (ca). None:
        ``diag(measurement_std^2, velocity_std^2, acceleration_std^2)`` per axis.
    h : float or None
        Filter sample time; must equal ``simulation.h`` (None takes it).
    """

    kind: str = "oracle"
    process_noise: float = 1.0
    measurement_std: float = 0.01
    seed: int = 0
    dropout_windows: tuple[tuple[float, float], ...] = ()
    line_of_sight: bool = False
    velocity_std: float = 1.0
    acceleration_std: float = 1.0
    initial_covariance: tuple | None = None
    h: float | None = None

    def __post_init__(self) -> None:
        def tup(v: Any) -> Any:
            return tuple(tup(e) for e in v) if isinstance(v, (list, tuple, np.ndarray)) else v

        object.__setattr__(self, "dropout_windows", tup(self.dropout_windows))
        if self.initial_covariance is not None:
            object.__setattr__(self, "initial_covariance", tup(self.initial_covariance))

    @property
    def is_filter(self) -> bool:
        """Whether this is a Kalman filter (not the oracle)."""
        return self.kind != "oracle"

    def covariance(self) -> np.ndarray:
        """The covariance ``P0`` at initialisation, ``(n, n)``.

        Returns
        -------
        ndarray
            `initial_covariance` as a matrix, or the default diagonal.
        """
        if self.initial_covariance is None:
            return initial_covariance(self.kind, self.measurement_std, self.velocity_std, self.acceleration_std)
        P = np.asarray(self.initial_covariance, dtype=float)
        return np.diag(P) if P.ndim == 1 else P


@dataclass(frozen=True)
class RobotSpec:
    """One robot: initial state, size and target.

    Parameters
    ----------
    name : str
        Identifier, used in signal names (letters, digits, underscores).
    position, velocity : tuple of float
        Initial state.
    target : Target
        The target's motion (a ``core.targets`` object).
    radius : float
        Physical radius; 0 is the paper's point robot.
    estimator : EstimatorSpec
        How the controller learns the target's motion (default: oracle).
    """

    name: str
    position: tuple[float, float]
    velocity: tuple[float, float]
    target: Target
    radius: float = 0.0
    estimator: EstimatorSpec = dataclasses.field(default_factory=EstimatorSpec)


@dataclass(frozen=True)
class DiscSpec:
    """A stationary disc obstacle.

    Parameters
    ----------
    centre : tuple of float
        Centre.
    radius : float
        Radius, > 0.
    lam : float or None
        Penalty multiplier; None takes the field's ``lam``.
    """

    centre: tuple[float, float]
    radius: float
    lam: float | None = None


@dataclass(frozen=True)
class WallSpec:
    """A straight wall: a point on it and the unit normal pointing inside.

    Parameters
    ----------
    point : tuple of float
        Any point on the wall.
    normal : tuple of float
        Normal towards the free side (normalised on construction).
    lam : float or None
        Penalty multiplier; None takes the field's ``lam``.
    """

    point: tuple[float, float]
    normal: tuple[float, float]
    lam: float | None = None


@dataclass(frozen=True)
class ControllerSpec:
    """TSM law settings (paper eq. 4).

    Parameters
    ----------
    K : float
        Reaching gain, > 0.
    m, n : int
        Terminal exponent, integers ``n > m >= 1``.
    switching : {'sign', 'sat', 'tanh'}
        Switching function.
    phi : float
        Boundary-layer width (``sat``, ``tanh``), > 0.
    feedforward : bool
        Feed the target's acceleration forward.
    allow_singular : bool
        Accept ``2m <= n`` (singular ``u_r``), with a warning.
    hold_radius : float or None
        Range below which a captured robot is held on its target by the
        Cartesian hold law (``core.tsm.hold_acceleration``); > 0 and below
        ``simulation.capture_radius``. None (the default) takes
        ``HOLD_FACTOR * K * h^2``: a sampled ``sgn`` law moves the robot by
        about ``K h^2`` per step, and the polar frame needs several steps to
        resolve the approach (see :attr:`Scenario.hold_radius`).
    """

    K: float = 1.0
    m: int = 3
    n: int = 5
    switching: str = "sign"
    phi: float = 0.05
    feedforward: bool = True
    allow_singular: bool = False
    hold_radius: float | None = None


@dataclass(frozen=True)
class FieldSpec:
    """Where ``beta_r, beta_theta`` come from.

    Parameters
    ----------
    kind : {'directionless', 'paper', 'corrected'}
        Constant ``beta_r`` (section 4), or steepest descent on the paper's or
        the corrected potential.
    beta_r : float
        The constant ``beta_r`` of ``directionless``, > 0.
    lam : float
        Default penalty multiplier ``lambda_i``, > 0.
    wall_distance : {'abs', 'square'}
        Wall distance function ``|s|`` (eq. 10) or ``s^2`` (eq. 11).
    grad_tolerance : float
        ``|grad L| / r`` at or below which the robot counts as at a critical
        point of L and is held still relative to its target
        (``core.direction.steepest_descent_direction``).
    b_scaling : {'none', 'clearance'}
        Scale ``beta_r, beta_theta`` down near obstacles (the remedy of paper
        section 6, ``core.scaling.ClearanceScaling``) or not.
    scaling_distance : float
        Clearance beyond which ``clearance`` scaling leaves the field
        unchanged, > 0.
    """

    kind: str = "paper"
    beta_r: float = 1.0
    lam: float = 0.1
    wall_distance: str = "abs"
    grad_tolerance: float = 0.05
    b_scaling: str = "none"
    scaling_distance: float = 1.0


@dataclass(frozen=True)
class SimulationSpec:
    """How to simulate and what counts as an outcome.

    Parameters
    ----------
    mode : {'sampled', 'continuous'}
        Sampled-data loop with exact zero-order hold (default) or solve_ivp.
    h : float
        Sample time (sampled) or maximum step (continuous), > 0.
    horizon : float
        Simulated time, >= h.
    capture_radius : float
        Range at which a robot counts as converged, > 0.
    trap_tolerance : float
        A robot not converged whose median ``|grad L| / r`` over the last 10 %
        of the horizon is at most this is ``trapped`` (see ``metrics``).
    solver : {'RK45', 'RK23', 'DOP853'}
        solve_ivp method in continuous mode.
    """

    mode: str = "sampled"
    h: float = 1e-3
    horizon: float = 10.0
    capture_radius: float = 1e-3
    trap_tolerance: float = 0.1
    solver: str = "RK45"


@dataclass(frozen=True)
class Scenario:
    """A complete scene, validated on construction.

    Parameters
    ----------
    name : str
        Scenario name.
    robots : tuple of RobotSpec
        One or more robots; each is a mobile disc obstacle for the others.
    discs : tuple of DiscSpec
        Stationary disc obstacles.
    walls : tuple of WallSpec
        Walls.
    controller : ControllerSpec
        TSM law settings (shared by all robots).
    field : FieldSpec
        Direction field.
    simulation : SimulationSpec
        Simulation settings.
    description : str
        Free text.

    Raises
    ------
    ValueError
        Naming the offending field, for any invalid setting.
    """

    name: str
    robots: tuple[RobotSpec, ...]
    discs: tuple[DiscSpec, ...] = ()
    walls: tuple[WallSpec, ...] = ()
    controller: ControllerSpec = dataclasses.field(default_factory=ControllerSpec)
    field: FieldSpec = dataclasses.field(default_factory=FieldSpec)
    simulation: SimulationSpec = dataclasses.field(default_factory=SimulationSpec)
    description: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "robots", tuple(self.robots))
        object.__setattr__(self, "discs", tuple(self.discs))
        walls = []
        for i, w in enumerate(self.walls):
            nrm = np.asarray(_vec2(f"walls[{i}].normal", w.normal))
            length = float(np.hypot(*nrm))
            if length == 0.0:
                raise ValueError(f"walls[{i}].normal: expected a non-zero vector, got {w.normal!r}")
            walls.append(dataclasses.replace(w, normal=tuple(float(c) for c in nrm / length)))
        object.__setattr__(self, "walls", tuple(walls))
        _validate(self)

    def replace(self, **changes: Any) -> Scenario:
        """Return a copy with top-level fields replaced (validated again).

        Parameters
        ----------
        **changes
            Field names and new values, as for :func:`dataclasses.replace`.

        Returns
        -------
        Scenario
            The new scenario.
        """
        return dataclasses.replace(self, **changes)

    @property
    def robot_names(self) -> list[str]:
        """Names of the robots, in order."""
        return [r.name for r in self.robots]

    def gains(self) -> TSMGains:
        """The controller's gains as the core law takes them.

        Returns
        -------
        TSMGains
            K, m, n, switching, phi, feed-forward, hold radius and sample time.
        """
        c = self.controller
        return TSMGains(c.K, c.m, c.n, c.switching, c.phi, c.feedforward, self.hold_radius, self.simulation.h)

    @property
    def hold_radius(self) -> float:
        """The hold radius in force: ``controller.hold_radius`` or ``HOLD_FACTOR K h^2``."""
        c = self.controller
        if c.hold_radius is not None:
            return float(c.hold_radius)
        return HOLD_FACTOR * c.K * self.simulation.h**2

    def obstacles_for(self, index: int) -> Obstacles:
        """The obstacles robot `index` sees, in its configuration space.

        Parameters
        ----------
        index : int
            Robot index.

        Returns
        -------
        Obstacles
            Walls moved in and discs grown by the robot's radius; the other
            robots as mobile discs of radius ``a_j + a_i``.
        """
        me = self.robots[index]
        lam = self.field.lam
        others = [r for j, r in enumerate(self.robots) if j != index]
        power = WALL_DISTANCES[self.field.wall_distance]
        return Obstacles(
            wall_points=np.array([np.add(w.point, me.radius * np.asarray(w.normal)) for w in self.walls]).reshape(
                -1, 2
            ),
            wall_normals=np.array([w.normal for w in self.walls]).reshape(-1, 2),
            wall_power=np.full(len(self.walls), power),
            disc_centres=np.array([d.centre for d in self.discs]).reshape(-1, 2),
            disc_radii=np.array([d.radius + me.radius for d in self.discs]),
            mobile_radii=np.array([o.radius + me.radius for o in others]),
            wall_lambda=np.array([lam if w.lam is None else w.lam for w in self.walls]),
            disc_lambda=np.array([lam if d.lam is None else d.lam for d in self.discs]),
            mobile_lambda=np.full(len(others), lam),
        )

    def direction_field_for(self, index: int) -> DirectionField:
        """The direction field of robot `index`.

        Parameters
        ----------
        index : int
            Robot index.

        Returns
        -------
        DirectionField
            :class:`Directionless` or :class:`SteepestDescent` on the named potential,
            wrapped in :class:`~tsm_analysis.core.scaling.ClearanceScaling` when
            ``field.b_scaling == 'clearance'``.
        """
        f = self.field
        if f.kind == "directionless":
            field: DirectionField = Directionless(f.beta_r)
        else:
            field = SteepestDescent(make_potential(f.kind, self.obstacles_for(index)), f.grad_tolerance)
        if f.b_scaling == "clearance":
            field = ClearanceScaling(field, self.obstacles_for(index), f.scaling_distance)
        return field

    def initial_clearance(self, index: int) -> float:
        """Clearance of robot `index` at ``t = 0``.

        Parameters
        ----------
        index : int
            Robot index.

        Returns
        -------
        float
            Smallest distance to an obstacle surface (``CLEARANCE_FAR`` with none).
        """
        others = np.array([r.position for j, r in enumerate(self.robots) if j != index]).reshape(-1, 2)
        terms = obstacle_terms(np.asarray(self.robots[index].position), others, self.obstacles_for(index))
        return float(clearance(terms))


def _validate_target(where: str, target: Any) -> None:
    if isinstance(target, StationaryTarget):
        _vec2(f"{where}.position", target.position)
    elif isinstance(target, CircleTarget):
        _vec2(f"{where}.centre", target.centre)
        _positive(f"{where}.radius", target.radius, allow_zero=True)
        _finite(f"{where}.omega", target.omega)
        _finite(f"{where}.phase", target.phase)
    elif isinstance(target, LineTarget):
        _vec2(f"{where}.start", target.start)
        _vec2(f"{where}.velocity", target.velocity)
    elif isinstance(target, WaypointTarget):
        if len(target.points) < 2 or len(target.points) != len(target.times):
            raise ValueError(f"{where}.points: expected at least two waypoints, one time each")
        for k, pt in enumerate(target.points):
            _vec2(f"{where}.points[{k}]", pt)
        _finite(f"{where}.times", target.times)
        if np.any(np.diff(target.times) <= 0):
            raise ValueError(f"{where}.times: expected strictly increasing times, got {target.times!r}")
    else:
        raise ValueError(f"{where}: expected a stationary, circle, line or waypoints target, got {target!r}")


def _validate(sc: Scenario) -> None:
    c, f, s = sc.controller, sc.field, sc.simulation
    for name in ("m", "n"):
        val = getattr(c, name)
        if isinstance(val, bool) or not isinstance(val, (int, np.integer)):
            raise ValueError(f"controller.{name}: expected an integer, got {val!r}")
    if c.m < 1:
        raise ValueError(f"controller.m: expected an integer >= 1, got {c.m}")
    if c.n <= c.m:
        raise ValueError(f"controller.n: expected an integer greater than m={c.m}, got {c.n}")
    if 2 * c.m <= c.n:
        if not c.allow_singular:
            raise ValueError(
                f"controller.m: 2m > n is needed for a non-singular u_r (got m={c.m}, n={c.n}); "
                "set controller.allow_singular = true to study the singular case"
            )
        warnings.warn(
            f"{sc.name}: 2m <= n (m={c.m}, n={c.n}): u_r is singular as r -> 0", SingularExponentWarning, stacklevel=3
        )
    _positive("controller.K", c.K)
    if c.switching not in SWITCHING_LAWS:
        raise ValueError(f"controller.switching: expected one of {SWITCHING_LAWS}, got {c.switching!r}")
    _positive("controller.phi", c.phi)
    if f.kind not in FIELD_KINDS:
        raise ValueError(f"field.kind: expected one of {FIELD_KINDS}, got {f.kind!r}")
    _positive("field.beta_r", f.beta_r)
    _positive("field.lam", f.lam)
    if f.wall_distance not in WALL_DISTANCES:
        raise ValueError(f"field.wall_distance: expected one of {tuple(WALL_DISTANCES)}, got {f.wall_distance!r}")
    _positive("field.grad_tolerance", f.grad_tolerance, allow_zero=True)
    if f.b_scaling not in SCALING_RULES:
        raise ValueError(f"field.b_scaling: expected one of {SCALING_RULES}, got {f.b_scaling!r}")
    _positive("field.scaling_distance", f.scaling_distance)
    if s.mode not in MODES:
        raise ValueError(f"simulation.mode: expected one of {MODES}, got {s.mode!r}")
    if s.solver not in SOLVERS:
        raise ValueError(f"simulation.solver: expected one of {SOLVERS} (explicit Runge-Kutta), got {s.solver!r}")
    if s.mode == "continuous" and c.switching == "sign":
        raise ValueError(
            "controller.switching: continuous mode needs a boundary-layer law ('sat' or 'tanh'); "
            "with 'sign' the solver stalls on the discontinuity. Use simulation.mode = 'sampled'."
        )
    _positive("simulation.h", s.h)
    _positive("simulation.horizon", s.horizon)
    if s.horizon < s.h:
        raise ValueError(f"simulation.horizon: expected at least one step h={s.h}, got {s.horizon}")
    _positive("simulation.capture_radius", s.capture_radius)
    if c.hold_radius is not None:
        _positive("controller.hold_radius", c.hold_radius)
        if c.hold_radius >= s.capture_radius:
            raise ValueError(
                f"controller.hold_radius: expected a radius below simulation.capture_radius={s.capture_radius}, "
                f"got {c.hold_radius}"
            )
    elif sc.hold_radius >= s.capture_radius:
        raise ValueError(
            f"simulation.capture_radius: {s.capture_radius} is inside the hold radius "
            f"{HOLD_FACTOR:g} K h^2 = {sc.hold_radius:.3g}, which a sampled law cannot resolve; "
            "lower simulation.h or raise the capture radius"
        )
    _positive("simulation.trap_tolerance", s.trap_tolerance, allow_zero=True)
    if not sc.robots:
        raise ValueError("robots: expected at least one robot")
    names = [r.name for r in sc.robots]
    for i, r in enumerate(sc.robots):
        if not isinstance(r.name, str) or not r.name.isidentifier():
            raise ValueError(f"robots[{i}].name: expected an identifier (letters, digits, _), got {r.name!r}")
        if names.count(r.name) > 1:
            raise ValueError(f"robots[{i}].name: duplicate robot name {r.name!r}")
        _vec2(f"robots[{i}].position", r.position)
        _vec2(f"robots[{i}].velocity", r.velocity)
        _positive(f"robots[{i}].radius", r.radius, allow_zero=True)
        _validate_target(f"robots[{i}].target", r.target)
        _validate_estimator(sc, i)
    for i, d in enumerate(sc.discs):
        _vec2(f"discs[{i}].centre", d.centre)
        _positive(f"discs[{i}].radius", d.radius)
        if d.lam is not None:
            _positive(f"discs[{i}].lam", d.lam)
    for i, w in enumerate(sc.walls):
        _vec2(f"walls[{i}].point", w.point)
        if w.lam is not None:
            _positive(f"walls[{i}].lam", w.lam)
    for i, r in enumerate(sc.robots):
        gap = sc.initial_clearance(i)
        if gap <= 0.0:
            raise ValueError(
                f"robots[{i}].position: {r.name} starts inside an obstacle or outside the walls (clearance {gap:.3g})"
            )


def _validate_estimator(sc: Scenario, i: int) -> None:
    e, where, sim = sc.robots[i].estimator, f"robots[{i}].estimator", sc.simulation
    if not isinstance(e, EstimatorSpec):
        raise ValueError(f"{where}: expected an EstimatorSpec, got {e!r}")
    if e.kind not in ESTIMATOR_KINDS:
        raise ValueError(f"{where}.kind: expected one of {ESTIMATOR_KINDS}, got {e.kind!r}")
    if not e.is_filter:
        return
    if sim.mode != "sampled":
        raise ValueError(
            f"{where}.kind: a Kalman filter is a discrete block (dt = h); "
            "use simulation.mode = 'sampled' or estimator kind 'oracle'"
        )
    _positive(f"{where}.process_noise", e.process_noise, allow_zero=True)
    _positive(f"{where}.measurement_std", e.measurement_std)
    _positive(f"{where}.velocity_std", e.velocity_std)
    _positive(f"{where}.acceleration_std", e.acceleration_std)
    if isinstance(e.seed, bool) or not isinstance(e.seed, (int, np.integer)) or e.seed < 0:
        raise ValueError(f"{where}.seed: expected an integer >= 0, got {e.seed!r}")
    if not isinstance(e.line_of_sight, bool):
        raise ValueError(f"{where}.line_of_sight: expected true or false, got {e.line_of_sight!r}")
    if e.h is not None:
        _positive(f"{where}.h", e.h)
        if not np.isclose(e.h, sim.h, rtol=1e-12, atol=0.0):
            raise ValueError(f"{where}.h: the filter's sample time {e.h} differs from the loop's simulation.h={sim.h}")
    for k, w in enumerate(e.dropout_windows):
        start, stop = _vec2(f"{where}.dropout_windows[{k}]", w)
        if not start < stop:
            raise ValueError(f"{where}.dropout_windows[{k}]: expected start < stop, got {w!r}")
        if start <= 0.0:
            raise ValueError(
                f"{where}.dropout_windows[{k}]: the filter initialises from the measurement at t = 0, "
                f"so a window must start after 0, got {w!r}"
            )
    if e.initial_covariance is not None:
        n = state_dim(e.kind)
        try:
            P = np.asarray(e.initial_covariance, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"{where}.initial_covariance: expected numbers, got {e.initial_covariance!r}") from None
        if P.shape not in ((n,), (n, n)):
            raise ValueError(
                f"{where}.initial_covariance: expected shape ({n}, {n}) or ({n},) for {e.kind}, got {P.shape}"
            )
        _finite(f"{where}.initial_covariance", P)
        P = np.diag(P) if P.ndim == 1 else P
        if not np.allclose(P, P.T, rtol=1e-12, atol=1e-12 * np.max(np.abs(P))):
            raise ValueError(f"{where}.initial_covariance: expected a symmetric matrix")
        if np.min(np.linalg.eigvalsh(0.5 * (P + P.T))) <= 0.0:
            raise ValueError(f"{where}.initial_covariance: expected a positive definite matrix")
    if e.line_of_sight and sc.discs:
        r = sc.robots[i]
        centres = np.array([d.centre for d in sc.discs])
        radii = np.array([d.radius for d in sc.discs])
        if line_of_sight_blocked(np.asarray(r.position), r.target(0.0).position, centres, radii):
            raise ValueError(
                f"{where}.line_of_sight: a disc hides the target at t = 0, and the filter initialises "
                "from that first measurement"
            )


# ---------------------------------------------------------------- TOML ----

_TARGETS = {
    "stationary": (StationaryTarget, {"position"}),
    "circle": (CircleTarget, {"centre", "radius", "omega", "phase"}),
    "line": (LineTarget, {"start", "velocity"}),
    "waypoints": (WaypointTarget, {"points", "times"}),
}


def _check_keys(where: str, table: dict, allowed: set[str]) -> None:
    unknown = set(table) - allowed
    if unknown:
        raise ValueError(f"{where}: unknown key(s) {sorted(unknown)}; expected some of {sorted(allowed)}")


def _target_from_dict(where: str, table: Any) -> Target:
    if not isinstance(table, dict) or "kind" not in table:
        raise ValueError(f"{where}: expected a table with a 'kind' of {sorted(_TARGETS)}")
    kind = table["kind"]
    if kind not in _TARGETS:
        raise ValueError(f"{where}.kind: expected one of {sorted(_TARGETS)}, got {kind!r}")
    cls, keys = _TARGETS[kind]
    body = {k: v for k, v in table.items() if k != "kind"}
    _check_keys(where, body, keys)
    if kind == "waypoints":
        body = {"points": tuple(tuple(p) for p in body.get("points", ())), "times": tuple(body.get("times", ()))}
    else:
        body = {k: tuple(v) if isinstance(v, list) else v for k, v in body.items()}
    try:
        return cls(**body)
    except TypeError as exc:
        raise ValueError(f"{where}: {exc}") from None


def _section(cls: type, where: str, table: Any) -> Any:
    if not isinstance(table, dict):
        raise ValueError(f"{where}: expected a table")
    names = {f.name for f in dataclasses.fields(cls)}
    _check_keys(where, table, names)
    return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in table.items()})


def scenario_from_dict(data: dict, name: str | None = None) -> Scenario:
    """Build a :class:`Scenario` from a parsed TOML document.

    Parameters
    ----------
    data : dict
        The document (see the README for the format).
    name : str, optional
        Name to use when the document has none.

    Returns
    -------
    Scenario
        The validated scenario.

    Raises
    ------
    ValueError
        Naming the field, for unknown keys or invalid values.
    """
    top = {"name", "description", "robots", "discs", "walls", "controller", "field", "simulation"}
    _check_keys("scenario", data, top)
    robots = []
    for i, rob in enumerate(data.get("robots", [])):
        where = f"robots[{i}]"
        _check_keys(where, rob, {"name", "position", "velocity", "radius", "target", "estimator"})
        if "target" not in rob:
            raise ValueError(f"{where}.target: every robot needs a target table")
        robots.append(
            RobotSpec(
                name=rob.get("name", f"robot{i + 1}"),
                position=_vec2(f"{where}.position", rob.get("position")),
                velocity=_vec2(f"{where}.velocity", rob.get("velocity", [0.0, 0.0])),
                target=_target_from_dict(f"{where}.target", rob["target"]),
                radius=rob.get("radius", 0.0),
                estimator=_section(EstimatorSpec, f"{where}.estimator", rob.get("estimator", {})),
            )
        )
    discs = [_section(DiscSpec, f"discs[{i}]", d) for i, d in enumerate(data.get("discs", []))]
    walls = [_section(WallSpec, f"walls[{i}]", w) for i, w in enumerate(data.get("walls", []))]
    return Scenario(
        name=data.get("name", name or "scenario"),
        description=data.get("description", ""),
        robots=tuple(robots),
        discs=tuple(discs),
        walls=tuple(walls),
        controller=_section(ControllerSpec, "controller", data.get("controller", {})),
        field=_section(FieldSpec, "field", data.get("field", {})),
        simulation=_section(SimulationSpec, "simulation", data.get("simulation", {})),
    )


def builtin_scenarios() -> list[str]:
    """Names of the scenarios shipped with the package.

    Returns
    -------
    list of str
        Sorted names, usable with :func:`load_scenario`.
    """
    folder = resources.files("tsm_analysis") / "scenarios"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def load_scenario(name_or_path: str | Path) -> Scenario:
    """Load a built-in scenario by name, or a TOML file by path.

    Parameters
    ----------
    name_or_path : str or path
        A built-in name (see :func:`builtin_scenarios`) or a ``.toml`` path.

    Returns
    -------
    Scenario
        The validated scenario.

    Raises
    ------
    ValueError
        If the name is unknown, the file is not valid TOML, or a field is invalid.
    """
    path = Path(name_or_path)
    if path.suffix == ".toml" or path.exists():
        if not path.is_file():
            raise ValueError(f"name_or_path: no scenario file at {str(path)!r}")
        text = path.read_text()
        default_name = path.stem
    else:
        name = str(name_or_path)
        if name not in builtin_scenarios():
            raise ValueError(f"name_or_path: unknown scenario {name!r}; built-ins are {builtin_scenarios()}")
        text = (resources.files("tsm_analysis") / "scenarios" / f"{name}.toml").read_text()
        default_name = name
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"name_or_path: {name_or_path} is not valid TOML: {exc}") from None
    return scenario_from_dict(data, default_name)


__all__ = [
    "ControllerSpec",
    "DiscSpec",
    "EstimatorSpec",
    "FieldSpec",
    "RobotSpec",
    "Scenario",
    "SimulationSpec",
    "SingularExponentWarning",
    "WallSpec",
    "builtin_scenarios",
    "load_scenario",
    "scenario_from_dict",
]
