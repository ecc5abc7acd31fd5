"""From a scene to what the engines run: the one scene builder.

:func:`build_plan` turns a :class:`~tsm_analysis.scenario.Scenario` into a
:class:`Plan`: the time grid, the law's gains and, per robot, the obstacles
it sees (in its configuration space), its direction field and its Kalman
filter. The python-control engine wires blocks around a plan; the batch
engine stacks the plans of many scenes. Neither builds a core object from a
scene in any other way.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tsm_analysis.core.baselines import KhatibGains, PDGains
from tsm_analysis.core.cbf import CBFGains
from tsm_analysis.core.direction import DirectionField
from tsm_analysis.core.disturbance import disturbance_signal
from tsm_analysis.core.field import direction_field
from tsm_analysis.core.kalman import KalmanModel, motion_model, state_dim
from tsm_analysis.core.mpc import MPCSettings
from tsm_analysis.core.obstacles import Obstacles, clearance, obstacle_terms
from tsm_analysis.core.sensor import windows_array
from tsm_analysis.core.signals import robot_signals, width
from tsm_analysis.core.targets import Target
from tsm_analysis.core.tsm import TSMGains
from tsm_analysis.scenario.errors import ScenarioError
from tsm_analysis.scenario.spec import WALL_DISTANCES, ActuatorSpec, DisturbanceSpec, Scenario


def n_steps(scenario: Scenario) -> int:
    """Steps of the scene's time grid, ``round(horizon / h)``.

    Parameters
    ----------
    scenario : Scenario
        The scene.

    Returns
    -------
    int
        The number of steps; the grid has one more sample.
    """
    return int(round(scenario.simulation.horizon / scenario.simulation.h))


#: Copies of the record an engine holds at once (its own arrays, python-control's
#: response, the result object), for :func:`check_memory`.
RECORD_COPIES = 3


def record_bytes(scenario: Scenario) -> int:
    """Bytes of one copy of a scene's record: every signal of every robot at every sample.

    Parameters
    ----------
    scenario : Scenario
        The scene.

    Returns
    -------
    int
        ``(steps + 1) x signals x 8``.
    """
    safe = scenario.controller.filter.kind != "none"
    signals = sum(width(robot_signals(rob.estimator.is_filter, safe)) for rob in scenario.robots)
    return (n_steps(scenario) + 1) * signals * 8


@dataclass(frozen=True)
class MemoryItem:
    """One buffer a scene implies, for :func:`check_memory`.

    Parameters
    ----------
    field : str
        The setting that drives its size (``robots[0].actuator.delay``).
    what : str
        The buffer in words, for the message.
    size : int
        Bytes, all the copies an engine holds at once.
    advice : str
        How to make it smaller.
    """

    field: str
    what: str
    size: int
    advice: str


def memory_items(scenario: Scenario) -> list[MemoryItem]:
    """Every buffer a scene implies, with the setting that drives each.

    The record (every signal at every sample, :data:`RECORD_COPIES` copies);
    per robot, the actuator's delay line (python-control keeps its ``delay x
    2`` samples as states, recorded at every sample like the signals), a
    disturbance on the grid and a random one's pieces (two draws and the
    ``(P, 2)`` pieces, ``P = horizon / hold + 1``), and a Kalman filter's
    ``n + n^2 + 1`` states (mean, covariance, a flag), recorded alike.

    Parameters
    ----------
    scenario : Scenario
        The scene.

    Returns
    -------
    list of MemoryItem
        The record first, then each robot's buffers that exist.
    """
    sim = scenario.simulation
    samples = n_steps(scenario) + 1
    grid = "raise simulation.h, shorten simulation.horizon"
    items = [MemoryItem("simulation.h, simulation.horizon", "the record", RECORD_COPIES * record_bytes(scenario), grid)]
    for i, rob in enumerate(scenario.robots):
        where = f"robots[{i}]"
        delay = int(rob.actuator.delay)
        if delay > 0:
            line = delay * 2 * 8
            items.append(
                MemoryItem(
                    f"{where}.actuator.delay",
                    f"the delay line of {delay:,} samples, recorded at each of {samples:,} samples",
                    line * (RECORD_COPIES * samples + 1),
                    f"lower {where}.actuator.delay",
                )
            )
        kind = rob.disturbance.kind
        if kind != "none":
            size, what, advice = samples * 2 * 8, "the disturbance on the grid", grid
            if kind == "random":
                pieces = int(np.floor(sim.horizon / rob.disturbance.hold)) + 1  # as random_pieces counts them
                size += 4 * pieces * 8  # the draws of angle and size, then the (P, 2) pieces
                what = f"the disturbance's {pieces:,} random pieces"
                advice = f"raise {where}.disturbance.hold"
            items.append(MemoryItem(f"{where}.disturbance.hold" if kind == "random" else grid, what, size, advice))
        if rob.estimator.is_filter:
            n = state_dim(rob.estimator.kind)
            items.append(
                MemoryItem(
                    f"{where}.estimator.kind",
                    f"the {rob.estimator.kind} filter's {n + n * n + 1} states at each of {samples:,} samples",
                    RECORD_COPIES * samples * (n + n * n + 1) * 8,
                    grid,
                )
            )
    return items


def check_memory(scenario: Scenario) -> None:
    """Refuse, before it starts, a simulation whose buffers would not fit ``simulation.max_memory_mb``.

    Parameters
    ----------
    scenario : Scenario
        The scene.

    Returns
    -------
    None
        Raises ScenarioError naming the field that drives the largest buffer
        (:func:`memory_items`), its size, the total and how to proceed.
    """
    sim = scenario.simulation
    items = memory_items(scenario)
    total = sum(item.size for item in items)
    if total <= sim.max_memory_mb * 2**20:
        return
    top = max(items, key=lambda item: item.size)
    if top is items[0]:
        what = f"{n_steps(scenario):,} steps ({sim.horizon:g} s at h = {sim.h:g}) would take about"
        what += f" {top.size / 2**30:,.3g} GiB for the record"
    else:
        what = f"{top.what} would take about {top.size / 2**30:,.3g} GiB"
    raise ScenarioError(
        f"{top.field}: {what} ({total / 2**30:,.3g} GiB in all), above simulation.max_memory_mb = "
        f"{sim.max_memory_mb:g}; {top.advice}, or raise simulation.max_memory_mb"
    )


def time_grid(scenario: Scenario) -> np.ndarray:
    """Sample times ``0, h, 2h, ...`` up to the horizon.

    Parameters
    ----------
    scenario : Scenario
        The scene.

    Returns
    -------
    ndarray
        Times stepping by exactly ``h`` (a discrete simulation requires it).
    """
    return np.arange(n_steps(scenario) + 1) * scenario.simulation.h


def controller_gains(scenario: Scenario) -> TSMGains:
    """The controller's gains as the core law takes them.

    Parameters
    ----------
    scenario : Scenario
        The scene.

    Returns
    -------
    TSMGains
        K, m, n, switching, phi, feed-forward, the hold radius in force, the
        sample time (0 outside sampled mode), the divergence limit, the
        stop radius (the capture radius with ``after_capture = "stop"``, else 0),
        the surface, ``alpha`` and the super-twisting gain.
    """
    c, sim = scenario.controller, scenario.simulation
    h = sim.h if sim.mode == "sampled" else 0.0
    stop = sim.capture_radius if c.after_capture == "stop" else 0.0
    return TSMGains(
        c.K,
        c.m,
        c.n,
        c.switching,
        c.phi,
        c.feedforward,
        scenario.hold_radius,
        h,
        sim.divergence_limit,
        stop,
        c.surface,
        c.alpha,
        c.twisting_gain,
    )


def robot_obstacles(scenario: Scenario, index: int) -> Obstacles:
    """The obstacles robot `index` sees, in its configuration space.

    Parameters
    ----------
    scenario : Scenario
        The scene.
    index : int
        Robot index.

    Returns
    -------
    Obstacles
        Walls moved in and discs grown by the robot's radius; the other
        robots as mobile discs of radius ``a_j + a_i``.
    """
    me = scenario.robots[index]
    lam = scenario.field.lam
    others = [r for j, r in enumerate(scenario.robots) if j != index]
    walls, discs = scenario.walls, scenario.discs
    power = WALL_DISTANCES[scenario.field.wall_distance]
    return Obstacles(
        wall_points=np.array([np.add(w.point, me.radius * np.asarray(w.normal)) for w in walls]).reshape(-1, 2),
        wall_normals=np.array([w.normal for w in walls]).reshape(-1, 2),
        wall_power=np.full(len(walls), power),
        disc_centres=np.array([d.centre for d in discs]).reshape(-1, 2),
        disc_radii=np.array([d.radius + me.radius for d in discs]),
        mobile_radii=np.array([o.radius + me.radius for o in others]),
        wall_lambda=np.array([lam if w.lam is None else w.lam for w in walls]),
        disc_lambda=np.array([lam if d.lam is None else d.lam for d in discs]),
        mobile_lambda=np.full(len(others), lam),
    )


@dataclass(frozen=True)
class FieldParameters:
    """What :func:`~tsm_analysis.core.field.direction_field` takes, from ``[field]``.

    Attributes
    ----------
    kind, b_scaling : str
        Field kind and scaling rule.
    beta_r, grad_tolerance, scaling_distance : float or ndarray
        Numeric parameters: floats for one scene, ``(N, R)`` arrays where the
        batch engine stacks scenes.
    """

    kind: str
    b_scaling: str
    beta_r: float | np.ndarray
    grad_tolerance: float | np.ndarray
    scaling_distance: float | np.ndarray

    @classmethod
    def of(cls, scenario: Scenario) -> FieldParameters:
        """The field parameters of a scene.

        Parameters
        ----------
        scenario : Scenario
            The scene.

        Returns
        -------
        FieldParameters
            From ``scenario.field``.
        """
        f = scenario.field
        return cls(f.kind, f.b_scaling, f.beta_r, f.grad_tolerance, f.scaling_distance)

    def build(self, obstacles: Obstacles) -> DirectionField:
        """Build the field on `obstacles`.

        Parameters
        ----------
        obstacles : Obstacles
            The robot's (or a stack of robots') obstacles.

        Returns
        -------
        DirectionField
            :func:`~tsm_analysis.core.field.direction_field` of these parameters.
        """
        return direction_field(
            self.kind, obstacles, self.beta_r, self.grad_tolerance, self.b_scaling, self.scaling_distance
        )


def robot_field(scenario: Scenario, index: int) -> DirectionField:
    """The direction field of robot `index`.

    Parameters
    ----------
    scenario : Scenario
        The scene.
    index : int
        Robot index.

    Returns
    -------
    DirectionField
        As :func:`~tsm_analysis.core.field.direction_field` builds it from
        ``scenario.field`` on :func:`robot_obstacles`.
    """
    return FieldParameters.of(scenario).build(robot_obstacles(scenario, index))


def initial_clearance(scenario: Scenario, index: int) -> float:
    """Clearance of robot `index` at ``t = 0``.

    Parameters
    ----------
    scenario : Scenario
        The scene.
    index : int
        Robot index.

    Returns
    -------
    float
        Smallest distance to an obstacle surface (``CLEARANCE_FAR`` with none).
    """
    others = np.array([r.position for j, r in enumerate(scenario.robots) if j != index]).reshape(-1, 2)
    position = np.asarray(scenario.robots[index].position)
    return float(clearance(obstacle_terms(position, others, robot_obstacles(scenario, index))))


@dataclass(frozen=True)
class EstimatorPlan:
    """A robot's target sensor and Kalman filter, ready to build or stack.

    Attributes
    ----------
    kind : str
        ``kf-cv`` or ``kf-ca``.
    model : KalmanModel
        ``F, H, Q, R`` at the loop's ``h``.
    P0 : ndarray
        Covariance at initialisation, ``(n, n)``.
    std : float
        Measurement noise ``sigma_z``.
    process_noise : float
        Intensity ``q``.
    seed : int
        Seed of the measurement noise on the grid.
    windows : ndarray
        Drop-out windows, ``(w, 2)``.
    los_centres, los_radii : ndarray
        Discs that hide the target (line of sight), ``(d, 2)`` and ``(d,)``;
        empty when line of sight is off.
    """

    kind: str
    model: KalmanModel
    P0: np.ndarray
    std: float
    process_noise: float
    seed: int
    windows: np.ndarray
    los_centres: np.ndarray
    los_radii: np.ndarray

    @property
    def line_of_sight(self) -> bool:
        """Whether some disc can hide the target."""
        return bool(self.los_radii.size)


def estimator_plan(scenario: Scenario, index: int) -> EstimatorPlan | None:
    """The filter of robot `index`, or None for the oracle.

    Parameters
    ----------
    scenario : Scenario
        The scene.
    index : int
        Robot index.

    Returns
    -------
    EstimatorPlan or None
        The filter's model and sensor settings.
    """
    e = scenario.robots[index].estimator
    if not e.is_filter:
        return None
    discs = scenario.discs if e.line_of_sight else ()
    return EstimatorPlan(
        kind=e.kind,
        model=motion_model(e.kind, scenario.simulation.h, e.process_noise, e.measurement_std),
        P0=e.covariance(),
        std=e.measurement_std,
        process_noise=e.process_noise,
        seed=e.seed,
        windows=windows_array(e.dropout_windows),
        los_centres=np.array([d.centre for d in discs], dtype=float).reshape(-1, 2),
        los_radii=np.array([d.radius for d in discs], dtype=float),
    )


@dataclass(frozen=True)
class RobotPlan:
    """One robot of a plan.

    Attributes
    ----------
    name : str
        Robot name.
    position, velocity : tuple of float
        Initial state.
    target : Target
        The target's motion.
    others : tuple of int
        Indices of the other robots (its mobile obstacles), in order.
    obstacles : Obstacles
        What it sees.
    field : DirectionField
        Its direction field.
    estimator : EstimatorPlan or None
        Its filter (None: oracle).
    actuator : ActuatorSpec
        Its actuator stages (``core.actuator``).
    disturbance : ndarray or None
        Its disturbance on the time grid, ``(T, 2)`` (None: none).
    """

    name: str
    position: tuple[float, float]
    velocity: tuple[float, float]
    target: Target
    others: tuple[int, ...]
    obstacles: Obstacles
    field: DirectionField
    estimator: EstimatorPlan | None
    actuator: ActuatorSpec = ActuatorSpec()
    disturbance: np.ndarray | None = None


@dataclass(frozen=True)
class MethodPlan:
    """The scene's control method, its gains and its safety filter.

    Attributes
    ----------
    name : str
        ``tsm``, ``pd``, ``khatib`` or ``mpc`` (``controller.method``).
    pd : PDGains
        PD tracking's gains.
    khatib : KhatibGains
        Khatib's field's gains.
    mpc : MPCSettings
        The planner's settings.
    cbf : CBFGains or None
        The safety filter's gains (None: no filter).
    """

    name: str = "tsm"
    pd: PDGains = PDGains()
    khatib: KhatibGains = KhatibGains()
    mpc: MPCSettings = MPCSettings()
    cbf: CBFGains | None = None

    @classmethod
    def of(cls, scenario: Scenario) -> MethodPlan:
        """The method of a scene.

        Parameters
        ----------
        scenario : Scenario
            The scene.

        Returns
        -------
        MethodPlan
            From ``scenario.controller``.
        """
        c = scenario.controller
        return cls(c.method, c.pd, c.khatib, c.mpc, c.filter.gains)


@dataclass(frozen=True)
class Plan:
    """Everything the engines need to run one scene.

    Attributes
    ----------
    scenario : Scenario
        The scene.
    time : ndarray
        The time grid, ``(T,)``.
    gains : TSMGains
        The law's gains.
    field : FieldParameters
        The field settings every robot's field was built from.
    robots : tuple of RobotPlan
        Per robot, in order.
    method : MethodPlan
        The control method and the safety filter.
    """

    scenario: Scenario
    time: np.ndarray
    gains: TSMGains
    field: FieldParameters
    robots: tuple[RobotPlan, ...]
    method: MethodPlan = MethodPlan()

    @property
    def h(self) -> float:
        """Sample time."""
        return self.scenario.simulation.h

    @property
    def n_steps(self) -> int:
        """Steps of the grid."""
        return len(self.time) - 1


def build_plan(scenario: Scenario) -> Plan:
    """Build every core object a scene needs.

    Parameters
    ----------
    scenario : Scenario
        The scene.

    Returns
    -------
    Plan
        Grid, gains and per-robot obstacles, field and filter.
    """
    params = FieldParameters.of(scenario)
    time = time_grid(scenario)
    robots = []
    for i, rob in enumerate(scenario.robots):
        obstacles = robot_obstacles(scenario, i)
        robots.append(
            RobotPlan(
                name=rob.name,
                position=rob.position,
                velocity=rob.velocity,
                target=rob.target,
                others=tuple(j for j in range(len(scenario.robots)) if j != i),
                obstacles=obstacles,
                field=params.build(obstacles),
                estimator=estimator_plan(scenario, i),
                actuator=rob.actuator,
                disturbance=disturbance_plan(rob.disturbance, time),
            )
        )
    return Plan(scenario, time, controller_gains(scenario), params, tuple(robots), MethodPlan.of(scenario))


def disturbance_plan(spec: DisturbanceSpec, time: np.ndarray, horizon: float | None = None) -> np.ndarray | None:
    """A robot's disturbance on the grid (``core.disturbance.disturbance_signal``).

    Parameters
    ----------
    spec : DisturbanceSpec
        The scene's disturbance of the robot.
    time : ndarray
        The grid (or any times in ``[0, horizon]``).
    horizon : float, optional
        The end of the scene's grid, whose random pieces are read at `time`;
        default ``time[-1]``.

    Returns
    -------
    ndarray or None
        ``(T, 2)``, or None for ``kind = 'none'``.
    """
    if spec.kind == "none":
        return None
    return disturbance_signal(spec.kind, time, spec.value, spec.bound, spec.hold, spec.seed, horizon=horizon)


__all__ = [
    "EstimatorPlan",
    "FieldParameters",
    "MethodPlan",
    "Plan",
    "RobotPlan",
    "RECORD_COPIES",
    "build_plan",
    "MemoryItem",
    "check_memory",
    "memory_items",
    "disturbance_plan",
    "controller_gains",
    "estimator_plan",
    "initial_clearance",
    "n_steps",
    "record_bytes",
    "robot_field",
    "robot_obstacles",
    "time_grid",
]
