"""Scenarios as data: the dataclasses of a scene.

A :class:`Scenario` holds everything about a scene: robots (initial state,
radius, target motion), stationary discs, walls, the controller's gains, the
direction field, and the simulation settings. It checks itself on
construction against the rules of :mod:`tsm_analysis.scenario.validate`, so
a bad scene raises :class:`~tsm_analysis.scenario.errors.ScenarioError` (a
:class:`ValueError`) naming the field before any
simulation starts. :mod:`tsm_analysis.scenario.loading` reads the TOML form
(documented in the README), :mod:`tsm_analysis.scenario.plan` turns a scene
into the core objects the engines run.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from tsm_analysis.core.actuator import ACTUATOR_STAGES
from tsm_analysis.core.baselines import KhatibGains, PDGains
from tsm_analysis.core.cbf import CBFGains
from tsm_analysis.core.kalman import KF_MODELS, initial_covariance
from tsm_analysis.core.mpc import MPCSettings
from tsm_analysis.core.targets import Target
from tsm_analysis.core.tsm import TSMGains
from tsm_analysis.scenario.errors import ScenarioError
from tsm_analysis.scenario.values import is_pair

#: Simulation modes: the sampled-data loop (exact zero-order hold), solve_ivp on a
#: boundary-layer law, or the ideal continuous-time system with exact sliding (events).
MODES = ("sampled", "continuous", "ideal")
#: Explicit Runge-Kutta solvers only: the implicit ones (Radau, BDF) return
#: wrong answers with success=True on these switching laws.
SOLVERS = ("RK45", "RK23", "DOP853")
#: Wall distance functions by name, as the power of the signed distance.
WALL_DISTANCES = {"abs": 1.0, "square": 2.0}
#: Default hold radius in units of ``K h^2``, the distance a sampled sgn law
#: moves the robot in one step: with less than ~10 a robot chattering into the
#: target can cross the hold region in one step and leave it turning fast.
HOLD_FACTOR = 30.0
#: What a robot does once it has captured its target: keep tracking it, or stop.
AFTER_CAPTURE = ("track", "stop")
#: Default dwell, as a fraction of the horizon: how long a capture must have lasted at the end of
#: a run for the robot to count as converged (``simulation.dwell``, ``results.metrics``).
DWELL_FRACTION = 0.02
#: Estimator kinds: the true target signals, or a Kalman filter on noisy positions.
ESTIMATOR_KINDS = ("oracle", *KF_MODELS)
#: Control methods: the paper's terminal sliding mode, PD tracking, Khatib's potential field, nonlinear MPC.
METHODS = ("tsm", "pd", "khatib", "mpc")
#: Safety filters between the controller and the plant: none, or the control-barrier-function programme.
FILTER_KINDS = ("none", "cbf")


class SingularExponentWarning(UserWarning):
    """Warned when a scenario opts in to ``2m <= n`` (singular ``u_r``)."""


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
class ActuatorSpec:
    """What lies between a robot's controller and its plant (``core.actuator``).

    TOML: the sub-table ``[robots.actuator]``. The default is the paper's
    ideal actuator: the command is applied as it is. The stages set are
    applied in the order delay, lag, rate limit, saturation, each a block
    of its own in the closed loop (``blocks.actuator``); the ideal engine
    takes none, the continuous mode no delay and no rate limit.

    Parameters
    ----------
    u_max : float or None
        Saturation of the applied acceleration, > 0 (None: none).
    saturation : {'norm', 'axis'}
        Bound the vector's norm (keeps the direction) or each axis.
    rate_max : float or None
        Largest rate of change of the applied acceleration, > 0, in
        acceleration per second (None: none); sampled mode only.
    lag : float
        Time constant of a first-order lag, >= 0 (0: none).
    delay : int
        Transport delay in samples, >= 0 (0: none); sampled mode only.
    """

    u_max: float | None = None
    saturation: str = "norm"
    rate_max: float | None = None
    lag: float = 0.0
    delay: int = 0

    @property
    def stages(self) -> tuple[str, ...]:
        """The stages set, in the order they are applied (``core.actuator.ACTUATOR_STAGES``)."""
        present = {
            "delay": self.delay > 0,
            "lag": self.lag > 0,
            "rate_max": self.rate_max is not None,
            "u_max": self.u_max is not None,
        }
        return tuple(stage for stage in ACTUATOR_STAGES if present[stage])


@dataclass(frozen=True)
class DisturbanceSpec:
    """An acceleration disturbance at a robot's plant input (``core.disturbance``).

    TOML: the sub-table ``[robots.disturbance]``. Added to the applied
    acceleration in the fixed frame (``v' = a + d``), unseen by the
    controller, held over each sample; the ideal engine takes none.

    Parameters
    ----------
    kind : {'none', 'constant', 'random'}
        No disturbance (default); ``value`` throughout; or piecewise
        constant over pieces of ``hold`` seconds, each uniform in the disc
        ``|d| <= bound``, drawn from ``seed``.
    value : tuple of float
        The constant disturbance.
    bound : float
        ``D >= 0`` of the random disturbance.
    hold : float
        Length of a random piece, > 0.
    seed : int
        Seed of the random pieces, >= 0.
    """

    kind: str = "none"
    value: tuple[float, float] = (0.0, 0.0)
    bound: float = 0.0
    hold: float = 0.5
    seed: int = 0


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
    actuator : ActuatorSpec
        Delay, lag, rate limit and saturation of the applied acceleration
        (default: none, the paper's ideal actuator).
    disturbance : DisturbanceSpec
        An acceleration disturbance at the plant's input (default: none).
    """

    name: str
    position: tuple[float, float]
    velocity: tuple[float, float]
    target: Target
    radius: float = 0.0
    estimator: EstimatorSpec = dataclasses.field(default_factory=EstimatorSpec)
    actuator: ActuatorSpec = dataclasses.field(default_factory=ActuatorSpec)
    disturbance: DisturbanceSpec = dataclasses.field(default_factory=DisturbanceSpec)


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

    def __post_init__(self) -> None:
        # The wall builds its own unit normal; a normal that is not two finite numbers with a length is
        # kept as given, for the rules to refuse by name (validate.check_wall_normals).
        if is_pair(self.normal):
            nrm = np.array([float(self.normal[0]), float(self.normal[1])])
            length = float(np.hypot(*nrm))
            if np.all(np.isfinite(nrm)) and length != 0.0:
                object.__setattr__(self, "normal", tuple(float(c) for c in nrm / length))


@dataclass(frozen=True)
class FilterSpec:
    """The safety filter between the controller and the plant (``[controller.filter]``).

    Parameters
    ----------
    kind : {'none', 'cbf'}
        No filter, or the control-barrier-function programme of
        :mod:`tsm_analysis.core.cbf`: the command nearest the controller's
        that keeps ``h'' + k1 h' + k0 h >= 0`` on every clearance ``h``.
    k0, k1 : float
        The barrier's gains, > 0; ``k1^2 >= 4 k0`` (real roots) is what makes
        the clearance stay positive (a warning otherwise).
    slack_weight : float
        The weight ``W`` of a condition's slack when no command meets them
        all, > 0.
    """

    kind: str = "none"
    k0: float = CBFGains.k0
    k1: float = CBFGains.k1
    slack_weight: float = CBFGains.slack_weight

    @property
    def gains(self) -> CBFGains | None:
        """The filter's gains as the core takes them, or None for ``kind = 'none'``."""
        return None if self.kind == "none" else CBFGains(self.k0, self.k1, self.slack_weight)


@dataclass(frozen=True)
class ControllerSpec:
    """Controller settings: the method, the TSM law's (paper eq. 4) and the other methods' gains, the filter.

    Parameters
    ----------
    K : float
        Reaching gain, > 0.
    m, n : int
        Terminal exponent, integers ``n > m >= 1``.
    switching : {'sign', 'sat', 'tanh', 'super-twisting'}
        Switching function (``super-twisting``: Levant's second-order sliding
        mode, sampled mode only, every surface but ``ntsm``).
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
    after_capture : {'track', 'stop'}
        What a robot does once its range falls below
        ``simulation.capture_radius``: keep tracking its target (the hold
        law), or stop where it is for good (it stays an obstacle to the
        others; its status is ``converged`` from that moment).
    surface : {'tsm', 'ntsm', 'fast-tsm', 'linear', 'cartesian-tsm'}
        The sliding surface (``core.surfaces``): the paper's ``tsm``
        (default), the non-singular TSM, the fast TSM, linear (asymptotic)
        sliding, or a reconstruction of the authors' earlier Cartesian method.
    alpha : float
        Linear gain of ``fast-tsm`` (``S1 = r' + alpha r + beta_r r^(m/n)``), > 0.
    twisting_gain : float
        With ``switching = 'super-twisting'``: the gain ``lambda`` of the
        square-root term (``K`` is the integrator's gain), > 0.
    twisting_bound : float
        With super-twisting: a bound ``C`` on the rate of the perturbation of
        ``S'`` that the gains must reject (0: none). Levant's sufficient
        condition ``K > C``, ``lambda^2 >= 4 C (K + C) / (K - C)`` is checked.
    method : {'tsm', 'pd', 'khatib', 'mpc'}
        The control law: the paper's terminal sliding mode (every setting
        above), PD tracking (``[controller.pd]``), Khatib's potential field
        (``[controller.khatib]``) or nonlinear MPC (``[controller.mpc]``,
        sampled mode); see :mod:`tsm_analysis.core.baselines`,
        :mod:`tsm_analysis.core.mpc`. Every method shares ``feedforward``,
        ``after_capture`` and the stops (contact, divergence, capture).
    pd : PDGains
        ``kp``, ``kd`` of ``method = 'pd'``.
    khatib : KhatibGains
        ``kp``, ``kd``, ``eta``, ``influence`` of ``method = 'khatib'``.
    mpc : MPCSettings
        Horizon, step, weights and margin of ``method = 'mpc'``.
    filter : FilterSpec
        The safety filter after the law (``[controller.filter]``).
    """

    # The core law's own defaults, so a scene and TSMGains() agree.
    K: float = TSMGains.K
    m: int = TSMGains.m
    n: int = TSMGains.n
    switching: str = TSMGains.switching
    phi: float = TSMGains.phi
    feedforward: bool = TSMGains.feedforward
    allow_singular: bool = False
    hold_radius: float | None = None
    after_capture: str = "track"
    surface: str = TSMGains.surface
    alpha: float = TSMGains.alpha
    twisting_gain: float = TSMGains.twisting_gain
    twisting_bound: float = 0.0
    method: str = "tsm"
    pd: PDGains = PDGains()
    khatib: KhatibGains = KhatibGains()
    mpc: MPCSettings = MPCSettings()
    filter: FilterSpec = FilterSpec()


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
    mode : {'sampled', 'continuous', 'ideal'}
        Sampled-data loop with exact zero-order hold (default); solve_ivp on
        a boundary-layer law (``continuous``); or the continuous-time system
        the paper reasons about, the ``sign`` law with exact sliding located
        by events (``ideal``, :mod:`tsm_analysis.engines.ideal`).
    h : float
        Sample time (sampled), maximum step (continuous) or the spacing of
        the output grid (ideal), > 0.
    horizon : float
        Simulated time, >= h.
    capture_radius : float
        Range at which a robot counts as converged, > 0.
    dwell : float or None
        How long, in seconds, the last stay inside the capture radius must
        have lasted at the end of the run for the robot to count as
        ``converged`` (``results.metrics``), >= 0 and at most the horizon:
        a capture in the run's last instants says nothing about holding it.
        None (default): :data:`~tsm_analysis.scenario.spec.DWELL_FRACTION` of the horizon (see
        :attr:`Scenario.dwell`); 0: held at the last sample is enough.
    trap_tolerance : float
        A robot not converged whose median ``|grad L| / r`` over the last 10 %
        of the horizon is at most this is ``trapped`` (see ``metrics``).
    solver : {'RK45', 'RK23', 'DOP853'}
        solve_ivp method in continuous and ideal mode.
    rtol, atol : float
        solve_ivp's relative and absolute tolerances in ideal mode, > 0.
    divergence_limit : float
        Range or relative speed beyond which a robot counts as ``diverged``
        and halts, so that nothing grows without bound, > 0.
    max_memory_mb : float
        Largest memory a simulation may take for its record (every signal of
        every robot at every sample, with the engine's copies), in MiB, > 0;
        a longer or finer run is refused before it starts, naming ``h`` and
        ``horizon``.
    """

    mode: str = "sampled"
    h: float = 1e-3
    horizon: float = 10.0
    capture_radius: float = 1e-3
    trap_tolerance: float = 0.1
    solver: str = "RK45"
    rtol: float = 1e-10
    atol: float = 1e-12
    divergence_limit: float = TSMGains.divergence_limit
    max_memory_mb: float = 2048.0
    dwell: float | None = None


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
    ScenarioError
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
        object.__setattr__(self, "walls", tuple(self.walls))
        for rule in SCENE_RULES:
            rule(self)

    def replace(self, **changes: Any) -> Scenario:
        """Return a copy with fields changed, keeping what is not named (validated again).

        Parameters
        ----------
        **changes
            Top-level field names and new values. A section given as a
            mapping is merged into the current one, nested: only the keys it
            names change (``field={"kind": "corrected"}`` keeps the field's
            ``lam`` and every other setting; ``simulation={"horizon": 5.0}``
            keeps ``h``). ``robots`` as a mapping merges by robot name
            (``robots={"robot1": {"disturbance": {"kind": "constant",
            "value": [0.1, 0.0]}}}``); lists become tuples, as in a TOML file.
            A value that is not a mapping replaces the field whole, as
            :func:`dataclasses.replace` does: ``field=FieldSpec(kind="corrected")``
            is that object, with its defaults for everything it does not set.

        Returns
        -------
        Scenario
            The new scenario.

        Raises
        ------
        ScenarioError
            Naming the key, for a setting or robot the scene does not have.
        """
        names = {f.name for f in dataclasses.fields(self)}
        unknown = sorted(set(changes) - names)
        if unknown:
            raise ScenarioError(f"changes: unknown field {unknown[0]!r}; expected one of {sorted(names)}")
        merged = {}
        for key, value in changes.items():
            if key == "robots" and isinstance(value, Mapping):
                by_name = {rob.name: rob for rob in self.robots}
                missing = sorted(set(value) - set(by_name))
                if missing:
                    raise ScenarioError(f"robots: no robot named {missing[0]!r}; robots are {self.robot_names}")
                merged[key] = tuple(
                    _merged(rob, value[rob.name], f"robots.{rob.name}") if rob.name in value else rob
                    for rob in self.robots
                )
            elif isinstance(value, Mapping) and dataclasses.is_dataclass(getattr(self, key)):
                merged[key] = _merged(getattr(self, key), value, key)
            else:
                merged[key] = value
        return dataclasses.replace(self, **merged)

    @property
    def robot_names(self) -> list[str]:
        """Names of the robots, in order."""
        return [r.name for r in self.robots]

    @property
    def dwell(self) -> float:
        """The dwell in force, in seconds.

        ``simulation.dwell``, or :data:`~tsm_analysis.scenario.spec.DWELL_FRACTION` of the horizon.
        """
        sim = self.simulation
        return float(sim.dwell) if sim.dwell is not None else DWELL_FRACTION * sim.horizon

    @property
    def hold_radius(self) -> float:
        """The hold radius in force: ``controller.hold_radius`` or ``HOLD_FACTOR K h^2``."""
        c = self.controller
        if c.hold_radius is not None:
            return float(c.hold_radius)
        return HOLD_FACTOR * c.K * self.simulation.h**2


def _plain_tuples(value: Any) -> Any:
    # Lists (as a TOML file or a user writes them) to the tuples the dataclasses hold.
    return tuple(_plain_tuples(v) for v in value) if isinstance(value, list) else value


def _merged(obj: Any, changes: Mapping[str, Any], where: str) -> Any:
    """`obj` (a dataclass) with the keys of `changes` changed, nested mappings merged in turn.

    Parameters
    ----------
    obj : dataclass instance
        The current value.
    changes : mapping
        Field name -> new value (a mapping to merge into a dataclass field).
    where : str
        The path of `obj`, for messages (``field``, ``robots.robot1.target``).

    Returns
    -------
    dataclass instance
        The changed copy.
    """
    if not isinstance(changes, Mapping):
        raise ScenarioError(f"{where}: expected a mapping of settings, got {changes!r}")
    names = [f.name for f in dataclasses.fields(obj)]
    unknown = sorted(set(changes) - set(names))
    if unknown:
        raise ScenarioError(f"{where}: unknown setting {unknown[0]!r}; expected one of {sorted(names)}")
    values = {}
    for key, value in changes.items():
        current = getattr(obj, key)
        if isinstance(value, Mapping) and dataclasses.is_dataclass(current):
            values[key] = _merged(current, value, f"{where}.{key}")
        else:
            values[key] = _plain_tuples(value)
    return dataclasses.replace(obj, **values)


#: Checks a :class:`Scenario` runs on construction, each ``rule(scenario)``
#: raising ScenarioError; :mod:`tsm_analysis.scenario.validate` adds them when
#: the package is imported, so this module needs nothing from the builders.
SCENE_RULES: list[Callable[[Scenario], None]] = []


__all__ = [
    "AFTER_CAPTURE",
    "DWELL_FRACTION",
    "FILTER_KINDS",
    "FilterSpec",
    "METHODS",
    "ActuatorSpec",
    "DisturbanceSpec",
    "ESTIMATOR_KINDS",
    "HOLD_FACTOR",
    "MODES",
    "SCENE_RULES",
    "SOLVERS",
    "WALL_DISTANCES",
    "ControllerSpec",
    "DiscSpec",
    "EstimatorSpec",
    "FieldSpec",
    "RobotSpec",
    "Scenario",
    "SimulationSpec",
    "SingularExponentWarning",
    "WallSpec",
]
