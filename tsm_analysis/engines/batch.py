"""The batch engine: many sampled-data closed loops advanced together.

python-control steps one scenario at a time through Python; this engine
advances ``N`` scenarios of the same *shape* at once, with a leading batch
axis on every array: positions and velocities are ``(N, R, 2)`` for ``R``
robots, obstacle arrays ``(N, R, ...)`` (each robot sees its own
configuration-space obstacles). Each step calls the very functions the
python-control blocks call, so there is one control law in the project:

* :func:`tsm_analysis.core.tsm.tsm_controller` on the stacked states, with a
  stacked :class:`~tsm_analysis.core.obstacles.Obstacles`, the same direction
  field classes and :class:`~tsm_analysis.core.tsm.TSMGains` whose ``K`` and
  ``phi`` are arrays where scenarios differ;
* :func:`tsm_analysis.core.plant.halting_step` for the plant.

Each scene is first turned into a :class:`~tsm_analysis.scenario.plan.Plan`
by the same builder the python-control engine uses; the batch stacks the
plans (obstacle arrays, field parameters, gains, filters) along the batch axis.

The discrete semantics are python-control's (``input_output_response`` on a
``dt = h`` loop): at step ``k`` the controller sees the plant state ``x_k`` and
the target at ``t_k = k h``; ``x_{k+1} = halting_step(x_k, a_k)``; signals are
recorded at every grid point, the last one included. Target motions are
evaluated on the whole time grid before stepping (vectorised over time, one
call per robot), so a step has no Python loop over scenarios or robots.

Scenarios are grouped by :func:`shape_key` (robot, wall and disc counts,
field kind and ``beta`` scaling, each robot's estimator kind, ``h``, the
number of steps, and the gains other than ``K``, ``phi`` and the hold radius:
``m``, ``n``, switching law, feed-forward); everything else (initial states,
targets, geometry, radii, ``lambda``, wall distance, ``K``, ``phi``, hold
radius, ``beta_r``, gradient tolerance, scaling distance, filter noise,
seeds, drop-outs, line of sight) varies freely inside a group. Results come back as
:class:`~tsm_analysis.results.SimulationResult`, whose metrics are computed by
the same code as for :func:`tsm_analysis.simulate <tsm_analysis.engines.control.simulate>`. A scene of another mode
(``continuous``) is simulated by its own engine, python-control's.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Iterator, Sequence
from typing import Any

import numpy as np

from tsm_analysis.core.actuator import lag_factor
from tsm_analysis.core.signals import PLANT, robot_signal_labels, width
from tsm_analysis.core.targets import CircleTarget, LineTarget
from tsm_analysis.engines.batch_filters import (
    filter_banks,
    filter_sample,
    initial_filter_state,
    measurement,
)
from tsm_analysis.engines.batch_loop import FILTER_SIGNALS, RECORDED_PER_ROBOT, ActuatorBank, BatchLoop, record_width
from tsm_analysis.engines.reference import reference_advance
from tsm_analysis.engines.stacking import (
    COLUMN_FIELD,
    COLUMN_GAINS,
    stack_obstacles,
    stacked_field,
    stacked_gains,
)
from tsm_analysis.kernels import pack_law
from tsm_analysis.kernels.compiled import (
    ACTUATOR,
    MOBILE_STATE,
    OUTPUT,
    SATURATION_CODES,
    STAGE_CODES,
    advance_steps,
    gather_scenes,
)
from tsm_analysis.results import SimulationResult
from tsm_analysis.scenario import Scenario, as_scenario
from tsm_analysis.scenario.plan import Plan, build_plan, check_memory, controller_gains, n_steps

#: Most scenarios per block: a larger group is advanced block by block
#: (beyond about this many a step costs no less per scene).
MAX_BLOCK = 4096

#: Bytes one block's record may take: long horizons get smaller blocks, so
#: a group of many long scenes does not allocate its whole record at once
#: (the compiled step's cost per scene does not grow as blocks shrink to a
#: few dozen scenes).
RECORD_BUDGET = 256 * 2**20

#: Bytes of the time-last copies :func:`iter_results` makes of a block of scenes at once.
GATHER_BUDGET = 64 * 2**20


def shape_key(scenario: Scenario) -> tuple:
    """What scenarios must share to be advanced together.

    Parameters
    ----------
    scenario : Scenario
        A sampled-mode scene.

    Returns
    -------
    tuple
        ``(robots, walls, discs, field kind, b scaling, h, steps, estimator
        kind of each robot, each robot's actuator stages (with its delay and
        saturation shape), whether any robot is disturbed, the method with its
        gains and the safety filter with its gains, and every gain of
        :func:`~tsm_analysis.scenario.plan.controller_gains` but those in
        COLUMN_GAINS: m, n, switching, feed-forward, sample time)``.

    Notes
    -----
    ``m`` and ``n`` stay scalars, because numpy evaluates a power with a
    Python-float exponent as the controller block does only when the exponent
    is the same Python float; the equivalence with python-control is
    bit-level.
    """
    f, s = scenario.field, scenario.simulation
    gains = controller_gains(scenario)
    return (
        len(scenario.robots),
        len(scenario.walls),
        len(scenario.discs),
        f.kind,
        f.b_scaling,
        s.h,
        n_steps(scenario),
        tuple(rob.estimator.kind for rob in scenario.robots),
        # Each robot's actuator stages, its delay line's length and saturation shape; whether any is disturbed.
        tuple((rob.actuator.stages, rob.actuator.delay, rob.actuator.saturation) for rob in scenario.robots),
        any(rob.disturbance.kind != "none" for rob in scenario.robots),
        # The method, its gains and the safety filter's (scalars of the step).
        scenario.controller.method,
        scenario.controller.pd if scenario.controller.method == "pd" else None,
        scenario.controller.khatib if scenario.controller.method == "khatib" else None,
        scenario.controller.filter,
        tuple(
            (item.name, getattr(gains, item.name))
            for item in dataclasses.fields(gains)
            if item.name not in COLUMN_GAINS
        ),
    )


def batchable(scenario: Scenario) -> bool:
    """Whether the batch engine steps this scenario itself.

    Parameters
    ----------
    scenario : Scenario
        A scene.

    Returns
    -------
    bool
        True for sampled mode (with or without Kalman filters) and every
        method but MPC; the other modes and MPC run on python-control's engine.
    """
    return scenario.simulation.mode == "sampled" and scenario.controller.method != "mpc"


def group_by_shape(scenarios: Sequence[Scenario]) -> dict[tuple, list[int]]:
    """Indices of the scenarios of each shape, in first-seen order.

    Parameters
    ----------
    scenarios : sequence of Scenario
        Sampled-mode scenes.

    Returns
    -------
    dict
        :func:`shape_key` -> list of indices into `scenarios`.
    """
    groups: dict[tuple, list[int]] = {}
    for i, sc in enumerate(scenarios):
        groups.setdefault(shape_key(sc), []).append(i)
    return groups


def actuator_banks(plans: Sequence[Plan]) -> tuple[ActuatorBank, ...]:
    """Stack the robots' actuator settings (the stages are a shape's: equal across `plans`).

    Parameters
    ----------
    plans : sequence of Plan
        The scenes of one shape.

    Returns
    -------
    tuple of ActuatorBank
        One per robot that has a stage.
    """
    banks = []
    h = plans[0].h
    for j, rob in enumerate(plans[0].robots):
        if not rob.actuator.stages:
            continue
        acts = [pl.robots[j].actuator for pl in plans]
        banks.append(
            ActuatorBank(
                robot=j,
                stages=rob.actuator.stages,
                delay=rob.actuator.delay,
                saturation=rob.actuator.saturation,
                lag_factor=np.array([lag_factor(a.lag, h) if a.lag > 0 else 0.0 for a in acts]),
                rate_step=np.array([a.rate_max * h if a.rate_max is not None else np.inf for a in acts]),
                u_max=np.array([a.u_max if a.u_max is not None else np.inf for a in acts]),
            )
        )
    return tuple(banks)


def _disturbance(plans: Sequence[Plan], time: np.ndarray) -> np.ndarray | None:
    # (T, N, R, 2), zeros for an undisturbed robot; None when no robot is.
    if all(rob.disturbance is None for pl in plans for rob in pl.robots):
        return None
    d = np.zeros((time.size, len(plans), len(plans[0].robots), 2))
    for i, pl in enumerate(plans):
        for j, rob in enumerate(pl.robots):
            if rob.disturbance is not None:
                d[:, i, j] = rob.disturbance
    return d


def _target_motion(plans: Sequence[Plan], time: np.ndarray) -> np.ndarray:
    # (3, T, N, R, 2): every target's motion on the grid, time-major as the kernel reads it. Circles and
    # lines of all the scenes at once, in the arithmetic of their own calls (core.targets), written where
    # the target is of that kind; any other target by its own call.
    N, R = len(plans), len(plans[0].robots)
    motion = np.empty((3, time.size, N, R, 2))
    targets = [[rob.target for rob in pl.robots] for pl in plans]
    t = time[:, None, None]

    def parameters(kind: type, value) -> tuple[np.ndarray, np.ndarray]:
        # (N, R) mask of the targets of `kind`, and value(target) of each as (N, R, k) (0 elsewhere).
        mask = np.array([[type(tg) is kind for tg in row] for row in targets])
        width = len(value(next(tg for row in targets for tg in row if type(tg) is kind)))
        table = [[value(tg) if type(tg) is kind else (0.0,) * width for tg in row] for row in targets]
        return mask, np.array(table, dtype=float)

    def write(part: int, axis: int, x: np.ndarray, mask: np.ndarray) -> None:
        np.copyto(motion[part, ..., axis], x, where=mask)

    kinds = {type(tg) for row in targets for tg in row}
    if CircleTarget in kinds:
        # As CircleTarget: the speed R w and the pull -R w^2 per target in floats, then times cos, sin.
        mask, p = parameters(
            CircleTarget, lambda c: (*c.centre, c.radius, c.omega, c.phase, c.radius * c.omega, -c.radius * c.omega**2)
        )
        ang = p[..., 3] * t + p[..., 4]
        c, s = np.cos(ang), np.sin(ang)
        write(0, 0, p[..., 0] + p[..., 2] * c, mask)
        write(0, 1, p[..., 1] + p[..., 2] * s, mask)
        write(1, 0, p[..., 5] * -s, mask)
        write(1, 1, p[..., 5] * c, mask)
        write(2, 0, p[..., 6] * c, mask)
        write(2, 1, p[..., 6] * s, mask)
    if LineTarget in kinds:
        mask, p = parameters(LineTarget, lambda line: (*line.start, *line.velocity))
        for axis in (0, 1):
            write(0, axis, p[..., axis] + t * p[..., 2 + axis], mask)
            write(1, axis, np.broadcast_to(p[..., 2 + axis], t.shape[:1] + mask.shape), mask)
            write(2, axis, np.zeros(()), mask)
    for i, row in enumerate(targets):
        for j, tg in enumerate(row):
            if type(tg) not in (CircleTarget, LineTarget):
                for part, x in enumerate(tg(time)):
                    motion[part, :, i, j] = x
    return motion


def prepare(scenarios: Sequence[Scenario]) -> BatchLoop:
    """Stack scenarios of one shape into a :class:`BatchLoop`.

    Parameters
    ----------
    scenarios : sequence of Scenario
        At least one sampled-mode scene, all with the same :func:`shape_key`.

    Returns
    -------
    BatchLoop
        Initial states, target motions on the grid, obstacles, field, gains.

    Raises
    ------
    ValueError
        If `scenarios` is empty, not all sampled, or of different shapes.
    """
    scenarios = tuple(scenarios)
    if not scenarios:
        raise ValueError("scenarios: expected at least one scenario")
    if not all(batchable(sc) for sc in scenarios):
        raise ValueError("scenarios: the batch engine steps sampled-mode scenarios only")
    key = shape_key(scenarios[0])
    for i, sc in enumerate(scenarios):
        if shape_key(sc) != key:
            raise ValueError(f"scenarios[{i}]: shape {shape_key(sc)} differs from {key}; see group_by_shape")
    n_robots = key[0]
    plans = [build_plan(sc) for sc in scenarios]
    time = plans[0].time
    obstacles = stack_obstacles(plans)
    tp, tv, ta = _target_motion(plans, time)
    others = np.array([pl_rob.others for pl_rob in plans[0].robots], dtype=np.int64).reshape(n_robots, n_robots - 1)
    field = stacked_field(plans, obstacles)
    gains = stacked_gains(plans)
    # The others' true steps are known once every command is: the first contact test is left to them.
    law = pack_law(field, obstacles, gains, defer_contact=n_robots > 1)
    method = plans[0].method
    bound = None
    if method.cbf is not None:
        bound = np.array([[np.inf if rob.actuator.u_max is None else rob.actuator.u_max for rob in sc.robots]
                          for sc in scenarios])  # fmt: skip
    return BatchLoop(
        scenarios=scenarios,
        time=time,
        h=plans[0].h,
        position=np.array([[rob.position for rob in pl.robots] for pl in plans], dtype=float),
        velocity=np.array([[rob.velocity for rob in pl.robots] for pl in plans], dtype=float),
        target_position=tp,
        target_velocity=tv,
        target_acceleration=ta,
        others=others,
        obstacles=obstacles,
        field=field,
        gains=gains,
        filters=filter_banks(plans, time),
        actuators=actuator_banks(plans),
        disturbance=_disturbance(plans, time),
        law=law,
        method=method,
        filter_bound=bound,
        filter_shapes=tuple(rob.actuator.saturation for rob in scenarios[0].robots),
    )


_NO_DISTURBANCE = np.zeros((0, 0, 0, 2))


def _actuator_arrays(loop: BatchLoop) -> tuple:
    # The stages as the kernel takes them: codes per robot (-1 pads), a row of ACTUATOR per robot, the delay lines.
    N, R = loop.n_scenarios, loop.n_robots
    stages = np.full((R, len(STAGE_CODES)), -1, dtype=np.int64)
    delay_len = np.ones(R, dtype=np.int64)
    act = np.zeros((N, R, len(ACTUATOR)))
    for bank in loop.actuators:
        j = bank.robot
        stages[j, : len(bank.stages)] = [STAGE_CODES[stage] for stage in bank.stages]
        delay_len[j] = max(bank.delay, 1)
        act[:, j, ACTUATOR.index("lag_factor")] = bank.lag_factor
        act[:, j, ACTUATOR.index("rate_step")] = bank.rate_step
        act[:, j, ACTUATOR.index("u_max")] = bank.u_max
        act[:, j, ACTUATOR.index("per_axis")] = SATURATION_CODES[bank.saturation]
    ring = np.zeros((N, R, int(delay_len.max()), 2))
    return stages, act, ring, np.zeros((N, R), dtype=np.int64), delay_len


def advance(loop: BatchLoop, steps: int | None = None) -> np.ndarray:
    """Step every closed loop of the batch over the grid and record its signals.

    At grid point ``k``: the sensors read and the filters give their estimate
    (robots with a Kalman filter), ``out = tsm_controller(x_k, target_k,
    others_k)``, record, the filters update; then
    ``x_{k+1} = halting_step(x_k, a_k + d_k, h, out.halt_at)`` (not after the last
    point), where ``a_k`` is the command through each robot's actuator
    stages and ``d_k`` its disturbance, exactly as python-control's discrete
    simulation does. The steps run in the compiled kernel
    (:func:`tsm_analysis.kernels.compiled.advance_steps`): the whole grid in
    one call, or one call per step between the filters' updates.

    Parameters
    ----------
    loop : BatchLoop
        From :func:`prepare`.
    steps : int, optional
        Record only the first `steps` grid points (benchmarks); default all.

    Returns
    -------
    ndarray
        ``(T, N, R, S)``: per robot p, v, the command a and the diagnostics,
        in ``robot_signal_labels`` order without the target's motion
        (``S = RECORDED_PER_ROBOT``); with filters in the batch ``S`` adds
        ``ESTIMATOR_SIGNALS`` columns, filled for the filtered robots, and
        with a safety filter ``FILTER_SIGNALS`` columns after them.
    """
    if loop.stepped_in_numpy:
        return reference_advance(loop, steps)
    n_t = len(loop.time) if steps is None else int(steps)
    if not 1 <= n_t <= len(loop.time):
        raise ValueError(f"steps: expected 1..{len(loop.time)}, got {steps}")
    N, R = loop.n_scenarios, loop.n_robots
    width = record_width(bool(loop.filters))
    rec = np.zeros((n_t, N, R, width)) if loop.filters else np.empty((n_t, N, R, width))
    p, v = loop.position.copy(), loop.velocity.copy()
    halted = np.zeros((N, R), dtype=bool)
    # The super-twisting controllers' integrators, as the controller block's states.
    twist = np.zeros((N, R, 2))
    law = loop.law
    disturbance = _NO_DISTURBANCE if loop.disturbance is None else loop.disturbance
    scratch = (np.zeros((R, R - 1, len(MOBILE_STATE))), np.zeros((R, len(OUTPUT))))
    common = (loop.others, *law.kernel_arguments, disturbance, *_actuator_arrays(loop), *scratch)
    if not loop.filters:
        targets = (loop.target_position, loop.target_velocity, loop.target_acceleration)
        advance_steps(0, n_t, n_t, p, v, halted, twist, *targets, 0, *common, rec)
        return rec
    states = [initial_filter_state(bank) for bank in loop.filters]
    for k in range(n_t):
        tp, tv, ta = loop.target_position[k].copy(), loop.target_velocity[k].copy(), loop.target_acceleration[k].copy()
        # One pass per filter model (at most two), each over all its robots.
        for b, bank in enumerate(loop.filters):
            z, valid = measurement(bank, k, p, loop.target_position[k])
            est, states[b] = filter_sample(bank, states[b], z, valid)
            tp[:, bank.robots], tv[:, bank.robots], ta[:, bank.robots] = est.position, est.velocity, est.acceleration
            rec[k][:, bank.robots, RECORDED_PER_ROBOT:] = est.signals
        advance_steps(k, k + 1, n_t, p, v, halted, twist, tp[None], tv[None], ta[None], k, *common, rec)
    return rec


def iter_results(loop: BatchLoop, rec: np.ndarray) -> Iterator[SimulationResult]:
    """Wrap recorded signals as :class:`~tsm_analysis.results.result.SimulationResult` objects, one scenario at a time.

    Each result's signals are copied out of `rec` when it is made, so a
    caller that keeps only what it measures holds one scenario's signals at
    a time beside the record.

    Parameters
    ----------
    loop : BatchLoop
        The batch that produced `rec`.
    rec : ndarray
        From :func:`advance`.

    Yields
    ------
    SimulationResult
        In batch order, with metrics.
    """
    n_t = rec.shape[0]
    N, R = loop.n_scenarios, loop.n_robots
    first = loop.scenarios[0]
    safe = loop.method.cbf is not None
    widths = [record_width(rob.estimator.is_filter) for rob in first.robots]
    plant = width(PLANT)
    # The safety filter's columns follow the Kalman filters' (present for every robot when any has one).
    safe_at = record_width(bool(loop.filters))
    # Per robot, in the signal table's order: plant, target, controller (and Kalman filter, and safety
    # filter), each as (first row, end row, source, robot, first column, end column).
    layout = []
    row = 0
    for j, w in enumerate(widths):
        layout.append((row, row + plant, "rec", j, 0, plant))
        row += plant
        for m in range(3):
            layout.append((row, row + 2, m, j, 0, 2))
            row += 2
        layout.append((row, row + w - plant, "rec", j, plant, w))
        row += w - plant
        if safe:
            layout.append((row, row + FILTER_SIGNALS, "rec", j, safe_at, safe_at + FILTER_SIGNALS))
            row += FILTER_SIGNALS
    # Scenes in blocks whose time-last copies take about GATHER_BUDGET bytes.
    size = max(1, min(N, GATHER_BUDGET // max(1, n_t * R * (rec.shape[3] + 6) * 8)))
    for start in range(0, N, size):
        block = min(size, N - start)
        parts = {"rec": np.empty((block, R, rec.shape[3], n_t))}
        gather_scenes(np.ascontiguousarray(rec), start, parts["rec"])
        for m, part in enumerate((loop.target_position, loop.target_velocity, loop.target_acceleration)):
            parts[m] = np.empty((block, R, 2, n_t))
            gather_scenes(part[:n_t], start, parts[m])
        for b in range(block):
            sc = loop.scenarios[start + b]
            outputs = np.empty((row, n_t))
            for lo, hi, source, j, a, c in layout:
                outputs[lo:hi] = parts[source][b, j, a:c]
            labels = [
                label
                for rob in sc.robots
                for label in robot_signal_labels(rob.name, estimator=rob.estimator.is_filter, safety_filter=safe)
            ]
            yield SimulationResult(sc, loop.time[:n_t], outputs, labels)


def results_from_record(loop: BatchLoop, rec: np.ndarray) -> list[SimulationResult]:
    """Wrap recorded signals as one :class:`~tsm_analysis.results.result.SimulationResult` per scenario.

    Parameters
    ----------
    loop : BatchLoop
        The batch that produced `rec`.
    rec : ndarray
        From :func:`advance`.

    Returns
    -------
    list of SimulationResult
        In batch order, with metrics (:func:`iter_results`, collected).
    """
    return list(iter_results(loop, rec))


def block_size(scenario: Scenario, record_budget: int | None = None) -> int:
    """Scenarios of this one's shape that are advanced together.

    Parameters
    ----------
    scenario : Scenario
        A sampled-mode scene (its group shares the grid and robot count).
    record_budget : int, optional
        Bytes a block's record may take (default :data:`RECORD_BUDGET`).

    Returns
    -------
    int
        :data:`MAX_BLOCK`, or fewer where one block's record would exceed
        the budget (``T x block x R x S`` doubles); at least 1.
    """
    budget = RECORD_BUDGET if record_budget is None else int(record_budget)
    if budget < 1:
        raise ValueError(f"record_budget: expected a positive number of bytes, got {record_budget!r}")
    width = record_width(
        any(rob.estimator.is_filter for rob in scenario.robots), scenario.controller.filter.kind != "none"
    )
    per_scene = (n_steps(scenario) + 1) * len(scenario.robots) * width * 8
    return int(max(1, min(MAX_BLOCK, budget // per_scene)))


def simulate_batch(
    scenarios: Sequence[Scenario],
    record_budget: int | None = None,
    reduce: Callable[[int, SimulationResult], Any] | None = None,
) -> list:
    """Simulate many scenarios, advancing those of one shape together.

    Parameters
    ----------
    scenarios : sequence of Scenario, str or path
        Any scenes (built-in names and TOML paths are loaded). Those :func:`batchable` are grouped by :func:`shape_key`
        and each group is advanced as one batch (in blocks of
        :func:`block_size`); a scene of another mode runs on that mode's
        engine (``continuous``: :func:`tsm_analysis.simulate <tsm_analysis.engines.control.simulate>`; ``ideal``:
        :func:`tsm_analysis.engines.ideal.simulate_ideal`).
    record_budget : int, optional
        Bytes one block's record may take (default :data:`RECORD_BUDGET`);
        larger blocks cost less per scene (a step's numpy overhead is shared)
        and hold more memory.
    reduce : callable, optional
        ``reduce(i, result)`` for the ``i``-th scenario, called as soon as its
        result is made; the list then holds what it returns and the result
        is dropped, so a block's signals are held once (its record), not
        twice. Default: keep the results.

    Returns
    -------
    list
        One :class:`~tsm_analysis.results.SimulationResult` (or ``reduce``'s
        value) per scenario, in input order; signals and metrics equal those
        of :func:`tsm_analysis.simulate <tsm_analysis.engines.control.simulate>`.

    Raises
    ------
    ValueError
        If an item is not a :class:`~tsm_analysis.scenario.Scenario`, or its
        record would exceed ``simulation.max_memory_mb``.
    """
    scenarios = [as_scenario(sc, f"scenarios[{i}]") for i, sc in enumerate(scenarios)]
    for sc in scenarios:
        check_memory(sc)
    keep = reduce if reduce is not None else (lambda i, res: res)
    results: list = [None] * len(scenarios)
    sampled = [i for i, sc in enumerate(scenarios) if batchable(sc)]
    for i, sc in enumerate(scenarios):
        if not batchable(sc):
            from tsm_analysis.engines.control import simulate  # python-control or ideal: only when needed

            results[i] = keep(i, simulate(sc))
    for indices in group_by_shape([scenarios[i] for i in sampled]).values():
        members = [sampled[j] for j in indices]
        size = block_size(scenarios[members[0]], record_budget)
        for start in range(0, len(members), size):
            block = members[start : start + size]
            loop = prepare([scenarios[i] for i in block])
            for i, res in zip(block, iter_results(loop, advance(loop)), strict=True):
                results[i] = keep(i, res)
    return results


__all__ = [
    "ActuatorBank",
    "COLUMN_FIELD",
    "COLUMN_GAINS",
    "FILTER_SIGNALS",
    "MAX_BLOCK",
    "RECORDED_PER_ROBOT",
    "RECORD_BUDGET",
    "BatchLoop",
    "actuator_banks",
    "advance",
    "batchable",
    "block_size",
    "group_by_shape",
    "iter_results",
    "prepare",
    "results_from_record",
    "shape_key",
    "simulate_batch",
    "stack_obstacles",
    "stacked_field",
    "stacked_gains",
]
