"""The other methods as python-control blocks: PD tracking, Khatib's field, MPC, and the safety filter.

The controllers have the TSM controller block's inputs and outputs
(:func:`~tsm_analysis.blocks.controller.controller_inputs`,
:data:`~tsm_analysis.blocks.controller.CONTROLLER_OUTPUTS`), so any of them
drops into the same diagram. The safety filter sits between a controller
and the plant::

    R_filter.u      <- R_ctrl.a           (the nominal command)
    R_filter.p, .v  <- R.p, R.v
    R_filter.halt_at <- R_ctrl.halt_at
    R_filter.obs{k}_p, _v, _a <- the other robots' p, v and safe commands
    R.a, R.halt_at  <- R_filter.a, R_filter.halt_at

and solves its programme with Clarabel (:func:`~tsm_analysis.core.cbf.clarabel_safe_command`).
"""

from __future__ import annotations

from collections.abc import Callable

import control as ct
import numpy as np

from tsm_analysis.blocks.controller import CONTROLLER_OUTPUTS, controller_inputs
from tsm_analysis.core.baselines import KhatibGains, PDGains, command_output, khatib_controller, pd_controller
from tsm_analysis.core.cbf import CBFGains, FilterSettings, clarabel_safe_command, filter_output
from tsm_analysis.core.mpc import MPCPlanner, MPCSettings
from tsm_analysis.core.obstacles import Obstacles, nearest_clearance
from tsm_analysis.core.signals import CONTROLLER, FILTER, expand
from tsm_analysis.core.tsm import ControlInput, ControlOutput, TSMGains, with_others_steps

#: Outputs of the safety filter: the safe command and its step's contact test, then the signal
#: table's filter group (the nominal command passed through, the slack, the infeasible flag).
FILTER_OUTPUTS = ["a[0]", "a[1]", "halt_at", *expand(FILTER, "port")]


def _split(u: np.ndarray, n_others: int):
    # The controller inputs as (p, v, halted, tp, tv, ta, centres, velocities, commands), batch of one.
    u1 = u[None, :]
    obs = u1[:, 11:].reshape(1, n_others, 3, 2)
    return (u1[:, 0:2], u1[:, 2:4], u1[:, 4] > 0.5, u1[:, 5:7], u1[:, 7:9], u1[:, 9:11], obs[:, :, 0], obs[:, :, 1],
            obs[:, :, 2])  # fmt: skip


def _outputs(out: ControlOutput) -> np.ndarray:
    return np.concatenate([np.asarray(getattr(out, s.attribute), dtype=float).reshape(-1) for s in CONTROLLER])


def _law_block(law: Callable, obstacles: Obstacles, gains: TSMGains, name: str, dt: float) -> ct.NonlinearIOSystem:
    # A static law of (p, v, tp, tv, ta, centres, velocities, halted), with the contact test along the others'
    # true steps, memoised by input over its two latest evaluations (python-control settles each step in passes).
    n_others = obstacles.n_mobile
    memo: dict[bytes, np.ndarray] = {}

    def output(t, x, u, params):
        u = np.asarray(u, dtype=float)
        key = u.tobytes()
        hit = memo.pop(key, None)
        if hit is None:
            p, v, halted, tp, tv, ta, c, cv, ca = _split(u, n_others)
            out = law(p, v, tp, tv, ta, c, cv, halted)
            if n_others:
                out = with_others_steps(out, p, v, c, cv, ca, obstacles, gains)
            hit = _outputs(out)
            if len(memo) >= 2:
                memo.pop(next(iter(memo)))
        memo[key] = hit
        return hit

    return ct.nlsys(None, output, inputs=controller_inputs(n_others), outputs=CONTROLLER_OUTPUTS, dt=dt, name=name)


def pd_controller_block(
    obstacles: Obstacles, pd: PDGains, gains: TSMGains, name: str = "ctrl", dt: float = 0.0
) -> ct.NonlinearIOSystem:
    """PD tracking (:func:`~tsm_analysis.core.baselines.pd_controller`) as a controller block.

    Parameters
    ----------
    obstacles : Obstacles
        What the robot sees (for the clearance and the contact test).
    pd : PDGains
        ``k_p``, ``k_d``.
    gains : TSMGains
        The loop's settings (feed-forward, sample time, limits).
    name : str
        System name.
    dt : float
        Time base of the loop.

    Returns
    -------
    control.NonlinearIOSystem
        Static; the TSM controller block's inputs and outputs.
    """

    def law(p, v, tp, tv, ta, c, cv, halted):
        return pd_controller(ControlInput(p, v, tp, tv, ta, c, cv), obstacles, pd, gains, halted)

    return _law_block(law, obstacles, gains, name, dt)


def khatib_controller_block(
    obstacles: Obstacles, khatib: KhatibGains, gains: TSMGains, name: str = "ctrl", dt: float = 0.0
) -> ct.NonlinearIOSystem:
    """Khatib's potential field (:func:`~tsm_analysis.core.baselines.khatib_controller`) as a controller block.

    Parameters
    ----------
    obstacles : Obstacles
        What the robot sees.
    khatib : KhatibGains
        ``k_p``, ``k_d``, ``eta``, ``rho_0``.
    gains : TSMGains
        The loop's settings.
    name : str
        System name.
    dt : float
        Time base of the loop.

    Returns
    -------
    control.NonlinearIOSystem
        Static; the TSM controller block's inputs and outputs.
    """

    def law(p, v, tp, tv, ta, c, cv, halted):
        return khatib_controller(ControlInput(p, v, tp, tv, ta, c, cv), obstacles, khatib, gains, halted)

    return _law_block(law, obstacles, gains, name, dt)


def mpc_controller_block(
    obstacles: Obstacles,
    settings: MPCSettings,
    gains: TSMGains,
    u_max: float | None = None,
    bound: str = "norm",
    name: str = "ctrl",
    dt: float = 1e-3,
) -> ct.NonlinearIOSystem:
    """Nonlinear MPC (:class:`~tsm_analysis.core.mpc.MPCPlanner`) as a sampled controller block.

    The planner solves at every multiple of ``settings.step`` from the state
    the block sees then, and the block holds that command (its states
    ``u[0], u[1]``) from the next sample on: one sample ``dt`` of
    computation delay, as a controller on a real machine has, so the loop's
    step may be finer than the planner's. The stops and the contact test of
    the coming step are the other laws' (``core.tsm.halt_outcome``).

    Parameters
    ----------
    obstacles : Obstacles
        What the robot sees.
    settings : MPCSettings
        Horizon, weights, margin.
    gains : TSMGains
        The loop's settings (sample time, limits).
    u_max : float, optional
        The actuator bound the planner respects.
    bound : {'norm', 'axis'}
        Its shape.
    name : str
        System name.
    dt : float
        The loop's sample time, > 0.

    Returns
    -------
    control.NonlinearIOSystem
        The controller inputs and outputs, states ``u[0], u[1]`` (the held
        command, 0 until the first solve takes effect); ``planner_stats``
        counts the solves and those that failed.

    Notes
    -----
    The solve is in the block's update, which python-control calls once per
    step with the settled inputs; the output, evaluated several times per
    step while the loop settles, only reads the held command. The planner's
    warm start makes a solve depend on the one before: a run is
    deterministic, a block reused for a second run is not the same block
    (build a new one).
    """
    if not dt:
        raise ValueError("dt: the MPC controller is a sampled-data block; expected dt > 0")
    n_others = obstacles.n_mobile
    planner = MPCPlanner(obstacles, settings, u_max, bound)
    every = max(1, int(round(settings.step / dt)))
    # Statistics of the solves, for the study's compute-time column.
    planner_stats = {"solves": 0, "failed": 0}

    def update(t, x, u, params):
        if int(round(t / dt)) % every:
            return np.asarray(x, dtype=float)
        p, v, halted, tp, tv, ta, c, cv, _ = _split(np.asarray(u, dtype=float), n_others)
        sol = planner.solve(p[0], v[0], tp[0], tv[0], ta[0], c[0], cv[0])
        planner_stats["solves"] += 1
        planner_stats["failed"] += not sol.converged
        return sol.command

    def evaluate(t, x, u) -> ControlOutput:
        u = np.asarray(u, dtype=float)
        p, v, halted, tp, tv, ta, c, cv, ca = _split(u, n_others)
        a = np.asarray(x, dtype=float)
        ff = ta if gains.feedforward else np.zeros_like(ta)
        gap = nearest_clearance(p, c, obstacles)
        out = command_output(
            a[None, :], np.zeros(1), np.zeros(1), gap, ControlInput(p, v, tp, tv, ff, c, cv), obstacles, gains, halted
        )
        if n_others:
            out = with_others_steps(out, p, v, c, cv, ca, obstacles, gains)
        return out

    def output(t, x, u, params):
        return _outputs(evaluate(t, x, u))

    block = ct.nlsys(
        update,
        output,
        inputs=controller_inputs(n_others),
        outputs=CONTROLLER_OUTPUTS,
        states=["u[0]", "u[1]"],
        dt=dt,
        name=name,
    )
    block.planner_stats = planner_stats
    return block


def cbf_filter_block(
    obstacles: Obstacles,
    cbf: CBFGains,
    gains: TSMGains,
    u_max: float | None = None,
    bound: str = "norm",
    name: str = "filter",
    dt: float = 0.0,
    solver: str = "clarabel",
) -> ct.NonlinearIOSystem:
    """The safety filter (:func:`~tsm_analysis.core.cbf.filter_output`) as a block between controller and plant.

    Parameters
    ----------
    obstacles : Obstacles
        What the robot sees (the other robots are the ``obs{k}`` inputs).
    cbf : CBFGains
        ``k0``, ``k1``, the slack weight.
    gains : TSMGains
        The loop's sample time (the contact test of the filtered step).
    u_max : float, optional
        The actuator bound the filter respects.
    bound : {'norm', 'axis'}
        Its shape.
    name : str
        System name.
    dt : float
        Time base of the loop.
    solver : {'clarabel', 'exact'}
        The programme's solver: Clarabel's interior point
        (:func:`~tsm_analysis.core.cbf.clarabel_safe_command`, default) or
        the exact enumeration the batch engine runs
        (:func:`~tsm_analysis.core.cbf.safe_command`); they agree to 1e-8.

    Returns
    -------
    control.NonlinearIOSystem
        Static. Inputs ``u[0], u[1]`` (the nominal command), ``p[0], p[1],
        v[0], v[1]``, ``halt_at`` (the controller's), then per other robot
        ``obs{k}_p, obs{k}_v, obs{k}_a`` (its position, velocity and safe
        command); outputs :data:`~tsm_analysis.blocks.baselines.FILTER_OUTPUTS`: the safe command, its
        step's ``halt_at``, the nominal command, the slack and 1 where the
        programme was infeasible.
    """
    solvers = {"clarabel": clarabel_safe_command, "exact": None}
    if solver not in solvers:
        raise ValueError(f"solver: expected one of {tuple(solvers)}, got {solver!r}")
    n_others = obstacles.n_mobile
    inputs = ["u[0]", "u[1]", "p[0]", "p[1]", "v[0]", "v[1]", "halt_at"]
    for k in range(1, n_others + 1):
        inputs += [f"obs{k}_{s}[{i}]" for s in "pva" for i in (0, 1)]
    memo: dict[bytes, np.ndarray] = {}

    def output(t, x, u, params):
        u = np.asarray(u, dtype=float)
        key = u.tobytes()
        hit = memo.pop(key, None)
        if hit is None:
            obs = u[7:].reshape(1, n_others, 3, 2)
            zero = np.zeros(1)
            nominal = ControlOutput(u[None, 0:2], *(zero for _ in range(10)), u[None, 6], None)
            res = filter_output(
                nominal, u[None, 2:4], u[None, 4:6], obs[:, :, 0], obs[:, :, 1], obs[:, :, 2], obstacles,
                FilterSettings(cbf, u_max, bound, solvers[solver]), gains.sample_time,
            )  # fmt: skip
            hit = np.array([*res.out.acceleration[0], float(res.out.halt_at[0]), *u[0:2], float(res.slack[0]),
                            float(res.infeasible[0])])  # fmt: skip
            if len(memo) >= 2:
                memo.pop(next(iter(memo)))
        memo[key] = hit
        return hit

    return ct.nlsys(None, output, inputs=inputs, outputs=FILTER_OUTPUTS, dt=dt, name=name)


__all__ = [
    "FILTER_OUTPUTS",
    "cbf_filter_block",
    "khatib_controller_block",
    "mpc_controller_block",
    "pd_controller_block",
]
