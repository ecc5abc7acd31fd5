"""The TSM controller of one robot as a static python-control system."""

from __future__ import annotations

import control as ct
import numpy as np

from tsm_analysis.core.direction import DirectionField
from tsm_analysis.core.obstacles import Obstacles
from tsm_analysis.core.signals import CONTROLLER, expand
from tsm_analysis.core.tsm import TSMGains, tsm_controller

#: Output labels of the controller block, from the signal table: ``a[0], a[1]``
#: and the diagnostics ``r, S1, S2, u_r, u_theta, beta_r, beta_theta, L, grad_L, clearance``.
CONTROLLER_OUTPUTS = expand(CONTROLLER, "port")


def controller_inputs(n_others: int) -> list[str]:
    """Input names of a controller that sees `n_others` other robots.

    Parameters
    ----------
    n_others : int
        Number of mobile obstacles.

    Returns
    -------
    list of str
        ``p, v, halted`` (own), ``tp, tv, ta`` (target), then ``obs{k}_p, obs{k}_v``.
    """
    names = ["p[0]", "p[1]", "v[0]", "v[1]", "halted"]
    names += [f"t{s}[{i}]" for s in "pva" for i in (0, 1)]
    for k in range(1, n_others + 1):
        names += [f"obs{k}_{s}[{i}]" for s in "pv" for i in (0, 1)]
    return names


def tsm_controller_block(
    field: DirectionField,
    obstacles: Obstacles,
    gains: TSMGains,
    name: str = "ctrl",
    dt: float = 0.0,
) -> ct.NonlinearIOSystem:
    """Wrap :func:`~tsm_analysis.core.tsm.tsm_controller` as a static block.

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
        Inputs from :func:`controller_inputs`; outputs :data:`CONTROLLER_OUTPUTS`.

    Notes
    -----
    The output function is pure and finite for all-zero inputs (python-control
    evaluates every block with zero inputs on its first pass); the gains are
    closed over rather than passed as ``params``, because parameters share one
    flat namespace across an interconnect. The two most recently used
    evaluations are memoised by input value (the law depends on neither t nor
    any state), so python-control's repeated settling passes, the first of
    them with all-zero inputs, cost one evaluation of the law per step.
    """
    n_others = obstacles.n_mobile
    memo: dict[bytes, np.ndarray] = {}

    def output(t, x, u, params):
        u = np.asarray(u, dtype=float)
        key = u.tobytes()
        hit = memo.pop(key, None)
        if hit is not None:
            memo[key] = hit  # now the most recently used
            return hit.copy()
        # A batch of one: numpy's power of a 0-d scalar can differ in the last
        # bit from an array's, and the batch engine must reproduce this block.
        u1 = u[None, :]
        obs = u1[:, 11:].reshape(1, n_others, 2, 2)
        out = tsm_controller(
            u1[:, 0:2],
            u1[:, 2:4],
            u1[:, 5:7],
            u1[:, 7:9],
            u1[:, 9:11],
            obs[:, :, 0, :],
            obs[:, :, 1, :],
            field,
            obstacles,
            gains,
            halted=u1[:, 4] > 0.5,
        )
        y = np.concatenate([np.asarray(getattr(out, s.attribute), dtype=float).reshape(-1) for s in CONTROLLER])
        if len(memo) >= 2:
            memo.pop(next(iter(memo)))
        memo[key] = y
        return y.copy()

    return ct.nlsys(None, output, inputs=controller_inputs(n_others), outputs=CONTROLLER_OUTPUTS, dt=dt, name=name)
