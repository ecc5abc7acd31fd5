"""The TSM controller of one robot as a python-control system.

Static for the ``sign``, ``sat`` and ``tanh`` laws; with ``super-twisting``
it has the two integrator states ``z[0], z[1]`` (discrete, at the loop's
sample time), which is what an nlsys's state is for.
"""

from __future__ import annotations

import control as ct
import numpy as np

from tsm_analysis.core.direction import DirectionField
from tsm_analysis.core.obstacles import Obstacles
from tsm_analysis.core.signals import CONTROLLER, expand
from tsm_analysis.core.sliding import has_integrator
from tsm_analysis.core.tsm import ControlInput, ControlOutput, TSMGains, tsm_controller, with_others_steps
from tsm_analysis.kernels import pack_law
from tsm_analysis.kernels.compiled import MOBILE_STATE, WIDTH, block_law

#: Output labels of the controller block, from the signal table: ``a[0], a[1]``
#: and the diagnostics ``r, S1, S2, u_r, u_theta, beta_r, beta_theta, L, grad_L, clearance``.
CONTROLLER_OUTPUTS = expand(CONTROLLER, "port")
#: State labels of a super-twisting controller: the integrators of S1 and S2.
TWISTING_STATES = ["z[0]", "z[1]"]


def controller_inputs(n_others: int) -> list[str]:
    """Input names of a controller that sees `n_others` other robots.

    Parameters
    ----------
    n_others : int
        Number of mobile obstacles.

    Returns
    -------
    list of str
        ``p, v, halted`` (own), ``tp, tv, ta`` (target), then for each
        other robot ``obs{k}_p, obs{k}_v`` and its command ``obs{k}_a``.
    """
    names = ["p[0]", "p[1]", "v[0]", "v[1]", "halted"]
    names += [f"t{s}[{i}]" for s in "pva" for i in (0, 1)]
    for k in range(1, n_others + 1):
        names += [f"obs{k}_{s}[{i}]" for s in "pva" for i in (0, 1)]
    return names


def tsm_controller_block(
    field: DirectionField,
    obstacles: Obstacles,
    gains: TSMGains,
    name: str = "ctrl",
    dt: float = 0.0,
) -> ct.NonlinearIOSystem:
    """Wrap :func:`~tsm_analysis.core.tsm.tsm_controller` as a block (static but for super-twisting).

    Parameters
    ----------
    field : DirectionField
        The robot's direction field.
    obstacles : Obstacles
        The obstacles it sees (mobile ones are the ``obs{k}`` inputs).
    gains : TSMGains
        Gains of the law.
    name : str
        System name.
    dt : float
        Time base of the loop.

    Returns
    -------
    control.NonlinearIOSystem
        Inputs from :func:`controller_inputs`; outputs :data:`~tsm_analysis.blocks.controller.CONTROLLER_OUTPUTS`;
        with ``gains.switching = 'super-twisting'`` the states :data:`~tsm_analysis.blocks.controller.TWISTING_STATES`.

    Notes
    -----
    The output function is pure and finite for all-zero inputs (python-control
    evaluates every block with zero inputs on its first pass); the gains are
    closed over rather than passed as ``params``, because parameters share one
    flat namespace across an interconnect. The law runs in the compiled
    kernel (:func:`tsm_analysis.kernels.compiled.block_law`, the arithmetic
    the batch engine steps), each of python-control's settling passes a
    fresh evaluation; the other robots' commands enter only the contact test
    of the coming step (:func:`~tsm_analysis.core.tsm.with_others_steps`),
    which has no loop back to them. A field of your own (one the kernel
    does not know) runs on the numpy reference,
    :func:`~tsm_analysis.core.tsm.tsm_controller`, memoised by input value
    over the two most recent evaluations.
    """
    n_others = obstacles.n_mobile
    twisting = has_integrator(gains.switching)
    if twisting and not dt:
        raise ValueError("dt: the super-twisting controller is a sampled-data block; expected dt > 0")
    common = {"inputs": controller_inputs(n_others), "outputs": CONTROLLER_OUTPUTS, "dt": dt, "name": name}
    law = pack_law(field, obstacles, gains, defer_contact=n_others > 0)
    if law is None:
        return _reference_block(field, obstacles, gains, common)
    n_out = len(CONTROLLER_OUTPUTS)
    arrays = law.kernel_arguments
    no_state = np.zeros(0)
    others = np.zeros((1, n_others, len(MOBILE_STATE)))  # scratch of block_law

    def compiled(x, u) -> np.ndarray:
        row = np.empty((1, WIDTH))
        z = np.asarray(x, dtype=float).reshape(-1) if twisting else no_state
        # Copies: numba compiles the kernel again for read-only arrays.
        block_law(np.array(u, dtype=float), np.array(z), others, *arrays, row)
        return row

    def output(t, x, u, params):
        return compiled(x, u)[0, :n_out]

    if not twisting:
        return ct.nlsys(None, output, **common)

    def update(t, x, u, params):
        # z[k+1] = z[k] + h z', the rate held over the step (zero-order hold).
        return np.asarray(x, dtype=float) + dt * compiled(x, u)[0, n_out:]

    return ct.nlsys(update, output, states=TWISTING_STATES, **common)


def _reference_block(
    field: DirectionField, obstacles: Obstacles, gains: TSMGains, common: dict
) -> ct.NonlinearIOSystem:
    # The block on the numpy reference, for a field the compiled kernel does not know (one of the user's).
    n_others = obstacles.n_mobile
    memo: dict[bytes, ControlOutput] = {}
    twisting = has_integrator(gains.switching)
    dt = common["dt"]

    def law(u: np.ndarray, z: np.ndarray) -> ControlOutput:
        # The law sees everything but the other robots' commands; memoised by
        # that part of the input and the integrator state (see the Notes).
        key = u.tobytes() + z.tobytes()
        hit = memo.pop(key, None)
        if hit is None:
            # A batch of one: numpy's power of a 0-d scalar can differ in the last
            # bit from an array's, and the batch engine must reproduce this block.
            u1 = u[None, :]
            obs = u1[:, 11:].reshape(1, n_others, 2, 2)
            hit = tsm_controller(
                ControlInput(
                    u1[:, 0:2], u1[:, 2:4], u1[:, 5:7], u1[:, 7:9], u1[:, 9:11], obs[:, :, 0, :], obs[:, :, 1, :]
                ),
                field,
                obstacles,
                gains,
                halted=u1[:, 4] > 0.5,
                twisting=(z[None, 0], z[None, 1]) if twisting else None,
            )
            if len(memo) >= 2:
                memo.pop(next(iter(memo)))
        memo[key] = hit  # now the most recently used
        return hit

    def evaluate(x, u) -> ControlOutput:
        u = np.asarray(u, dtype=float)
        obs = u[11:].reshape(n_others, 3, 2)
        z = np.asarray(x, dtype=float).reshape(-1) if twisting else np.zeros(0)
        out = law(np.concatenate([u[:11], obs[:, :2].reshape(-1)]), z)
        if n_others:
            # The contact test along the others' true steps, once their commands are in.
            out = with_others_steps(
                out, u[None, 0:2], u[None, 2:4], obs[None, :, 0], obs[None, :, 1], obs[None, :, 2], obstacles, gains
            )
        return out

    def output(t, x, u, params):
        out = evaluate(x, u)
        return np.concatenate([np.asarray(getattr(out, s.attribute), dtype=float).reshape(-1) for s in CONTROLLER])

    if not twisting:
        return ct.nlsys(None, output, **common)

    def update(t, x, u, params):
        return np.asarray(x, dtype=float) + dt * evaluate(x, u).twisting_rate.reshape(-1)

    return ct.nlsys(update, output, states=TWISTING_STATES, **common)
