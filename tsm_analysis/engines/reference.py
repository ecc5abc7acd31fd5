"""The batch engine's steps in numpy: the readable reference of its compiled kernel.

:func:`reference_advance` steps a :class:`~tsm_analysis.engines.batch.BatchLoop`
with the numpy functions of :mod:`tsm_analysis.core` (the law, the plant's
halting step, the actuator stages), one vectorised call per step over every
scene and robot; :func:`tsm_analysis.engines.batch.advance` runs the same
arithmetic compiled. The equivalence tests hold the two together, and the
benchmark times both.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tsm_analysis.core.actuator import delay_shift, lag_step, rate_limit, saturate
from tsm_analysis.core.baselines import khatib_controller, pd_controller
from tsm_analysis.core.cbf import FilterOutcome, FilterSettings, filter_commands, filter_output
from tsm_analysis.core.plant import halting_step
from tsm_analysis.core.signals import RECORDED
from tsm_analysis.core.sliding import has_integrator
from tsm_analysis.core.tsm import ControlInput, ControlOutput, tsm_controller, with_others_steps
from tsm_analysis.engines.batch_filters import filter_sample, initial_filter_state, measurement
from tsm_analysis.engines.batch_loop import FILTER_SIGNALS, RECORDED_PER_ROBOT, ActuatorBank, BatchLoop, record_width


def _actuate(banks: Sequence[ActuatorBank], command: np.ndarray, states: list[dict]) -> np.ndarray:
    # The applied acceleration (N, R, 2) and, in `states`, each stage's next state: the blocks' order and maths.
    applied = command.copy() if banks else command
    for bank, state in zip(banks, states, strict=True):
        u = command[:, bank.robot]
        for stage in bank.stages:
            if stage == "delay":
                y, state["delay"] = delay_shift(state["delay"], u)
            elif stage == "lag":
                y = state["lag"]
                state["lag"] = lag_step(y, u, bank.lag_factor)
            elif stage == "rate_max":
                y = state["rate_max"] = rate_limit(u, state["rate_max"], bank.rate_step)
            else:
                y = saturate(u, bank.u_max, bank.saturation)
            u = y
        applied[:, bank.robot] = u
    return applied


def _actuator_states(banks: Sequence[ActuatorBank], n: int) -> list[dict]:
    # Every stage starts at rest, as initial_state sets the blocks' states.
    return [
        {"delay": np.zeros((n, bank.delay, 2)), "lag": np.zeros((n, 2)), "rate_max": np.zeros((n, 2))} for bank in banks
    ]


def _recorded(p: np.ndarray, v: np.ndarray, halted: np.ndarray, out) -> list[np.ndarray]:
    # The components of the RECORDED signals, in table order.
    values = {"position": p, "velocity": v, "halted": halted}
    parts = []
    for s in RECORDED:
        x = values[s.attribute] if s.group == "plant" else getattr(out, s.attribute)
        parts += [x] if s.width == 1 else [x[..., i] for i in range(s.width)]
    return parts


def _law(loop: BatchLoop, p, v, tp, tv, ta, centres, centre_velocities, halted, twist, defer: bool) -> ControlOutput:
    # The scene's method on the stack, as its controller block calls it.
    method, obstacles, gains = loop.method, loop.obstacles, loop.gains
    seen = ControlInput(p, v, tp, tv, ta, centres, centre_velocities)
    if method.name == "pd":
        return pd_controller(seen, obstacles, method.pd, gains, halted)
    if method.name == "khatib":
        return khatib_controller(seen, obstacles, method.khatib, gains, halted)
    return tsm_controller(
        seen,
        loop.field,
        obstacles,
        gains,
        halted=halted,
        twisting=None if twist is None else (twist[..., 0], twist[..., 1]),
        defer_contact=defer,
    )


def _safety_filter(loop: BatchLoop, out: ControlOutput, p, v, centres, centre_velocities) -> tuple:
    # Every robot's safe command first (the others' steps need them), then each robot's contact test along its
    # own and the others' filtered steps: the filter blocks' arithmetic on the stack.
    cbf, bound = loop.method.cbf, loop.filter_bound
    parts = []
    for shape in dict.fromkeys(loop.filter_shapes):
        robots = [j for j, s in enumerate(loop.filter_shapes) if s == shape]
        parts.append((robots, filter_commands(
            out, p, v, centres, centre_velocities, loop.obstacles, cbf, bound, shape
        )))  # fmt: skip
    outcome = parts[0][1]
    if len(parts) > 1:  # robots whose bounds differ in shape: each robot's from its own shape's programme
        fields = [np.array(x, copy=True) for x in outcome]
        for robots, other in parts[1:]:
            for x, y in zip(fields, other, strict=True):
                x[:, robots] = y[:, robots]
        outcome = FilterOutcome(*fields)
    safe = np.take(outcome.command, loop.others, axis=1)
    filtered = filter_output(
        out, p, v, centres, centre_velocities, safe, loop.obstacles, FilterSettings(cbf, bound, loop.filter_shapes[0]),
        loop.h, outcome=outcome,
    )  # fmt: skip
    return filtered.out, filtered.slack, filtered.infeasible


def reference_advance(loop: BatchLoop, steps: int | None = None) -> np.ndarray:
    """:func:`~tsm_analysis.engines.batch.advance` in numpy: the reference the compiled steps are held to.

    At grid point ``k``: the sensors read and the filters give their estimate
    (robots with a Kalman filter), ``out = tsm_controller(x_k, target_k,
    others_k)`` (or the scene's other method: PD, Khatib's field) with the
    contact test along the others' steps, then the safety filter where the
    scene has one (every robot's safe command, then each robot's contact
    test along its own and the others' safe steps, as the filter blocks
    settle); record, the filters update; then
    ``x_{k+1} = halting_step(x_k, a_k + d_k, h, out.halt_at)`` (not after the last
    point), where ``a_k`` is the command through each robot's actuator
    stages and ``d_k`` its disturbance, exactly as python-control's discrete
    simulation does.

    Parameters
    ----------
    loop : BatchLoop
        From :func:`~tsm_analysis.engines.batch.prepare`.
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
    n_t = len(loop.time) if steps is None else int(steps)
    if not 1 <= n_t <= len(loop.time):
        raise ValueError(f"steps: expected 1..{len(loop.time)}, got {steps}")
    N, R = loop.n_scenarios, loop.n_robots
    safe = loop.method.cbf is not None
    safe_at = record_width(bool(loop.filters))
    width = safe_at + (FILTER_SIGNALS if safe else 0)
    rec = np.zeros((n_t, N, R, width)) if loop.filters else np.empty((n_t, N, R, width))
    p, v = loop.position, loop.velocity
    halted = np.zeros((N, R), dtype=bool)
    others = loop.others
    stage = np.empty((RECORDED_PER_ROBOT, N, R))
    states = [initial_filter_state(bank) for bank in loop.filters]
    # The super-twisting controllers' integrators, as the controller block's states.
    twist = np.zeros((N, R, 2)) if has_integrator(loop.gains.switching) else None
    stage_states = _actuator_states(loop.actuators, N)
    # with_others_steps redoes the contact test along the others' true steps, so the first is skipped.
    tsm, has_others = loop.method.name == "tsm", R > 1 and bool(loop.obstacles.n_mobile)
    # The other methods' blocks test once, then again along the others' steps, as their blocks do.
    defer = tsm and has_others
    for k in range(n_t):
        tp, tv, ta = loop.target_position[k], loop.target_velocity[k], loop.target_acceleration[k]
        if loop.filters:
            tp, tv, ta = tp.copy(), tv.copy(), ta.copy()
            # One pass per filter model (at most two), each over all its robots.
            for b, bank in enumerate(loop.filters):
                z, valid = measurement(bank, k, p, loop.target_position[k])
                est, states[b] = filter_sample(bank, states[b], z, valid)
                tp[:, bank.robots], tv[:, bank.robots], ta[:, bank.robots] = (
                    est.position,
                    est.velocity,
                    est.acceleration,
                )
                rec[k][:, bank.robots, RECORDED_PER_ROBOT:] = est.signals
        # np.take: the same (N, R, R - 1, 2) copy as p[:, others], by a faster route.
        centres, centre_velocities = np.take(p, others, axis=1), np.take(v, others, axis=1)
        out = _law(loop, p, v, tp, tv, ta, centres, centre_velocities, halted, twist, defer)
        if has_others:
            out = with_others_steps(
                out,
                p,
                v,
                centres,
                centre_velocities,
                np.take(out.acceleration, others, axis=1),
                loop.obstacles,
                loop.gains,
            )
        if safe:
            nominal = out.acceleration
            out, slack, infeasible = _safety_filter(loop, out, p, v, centres, centre_velocities)
            rec[k, :, :, safe_at : safe_at + 2] = nominal
            rec[k, :, :, safe_at + 2] = slack
            rec[k, :, :, safe_at + 3] = infeasible
        # Signal-major staging, then one transposing copy: strided writes are slower.
        column = 0
        for signal in _recorded(p, v, halted, out):
            stage[column] = signal
            column += 1
        rec[k, :, :, :RECORDED_PER_ROBOT] = stage.transpose(1, 2, 0)
        if k + 1 < n_t:
            applied = _actuate(loop.actuators, out.acceleration, stage_states)
            if loop.disturbance is not None:
                applied = applied + loop.disturbance[k]
            p, v, halts = halting_step(p, v, applied, loop.h, out.halt_at)
            halted = halted | halts
            if twist is not None:
                twist = twist + loop.h * out.twisting_rate
    return rec


__all__ = ["reference_advance"]
