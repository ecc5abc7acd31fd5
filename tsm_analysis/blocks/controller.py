"""The TSM controller of one robot as a static python-control system."""

from __future__ import annotations

import control as ct
import numpy as np

from tsm_analysis.core.direction import DirectionField
from tsm_analysis.core.obstacles import Obstacles
from tsm_analysis.core.tsm import TSMGains, tsm_controller

#: Diagnostic outputs after the two acceleration components.
DIAGNOSTICS = ["r", "S1", "S2", "u_r", "u_th", "b_r", "b_th", "L", "grad_L", "clearance"]


def controller_inputs(n_others: int) -> list[str]:
    """Input names of a controller that sees `n_others` other robots.

    Parameters
    ----------
    n_others : int
        Number of mobile obstacles.

    Returns
    -------
    list of str
        ``p, v`` (own), ``tp, tv, ta`` (target), then ``obs{k}_p, obs{k}_v``.
    """
    names = ["p[0]", "p[1]", "v[0]", "v[1]"]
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
        Inputs from :func:`controller_inputs`; outputs ``a[0], a[1]`` and the
        diagnostics ``r, S1, S2, u_r, u_th, b_r, b_th, L, grad_L, clearance``.

    Notes
    -----
    The output function is pure and finite for all-zero inputs (python-control
    evaluates every block with zero inputs on its first pass); the gains are
    closed over rather than passed as ``params``, because parameters share one
    flat namespace across an interconnect. The two most recently used
    evaluations are memoised by input value (the law does not depend on t or
    on any state).
    """
    n_others = obstacles.n_mobile
    # The law is time-invariant, so its output depends on u alone. python-control
    # re-evaluates every block several times per step: first with all-zero
    # inputs, then with the step's inputs, repeatedly. A two-entry memo, least
    # recently used out, keeps both, so each step evaluates the law once and
    # no value changes. (Evicting the oldest insertion instead dropped the
    # zero-input entry every other step: 1.5 evaluations per step.)
    memo: dict[bytes, np.ndarray] = {}

    def output(t, x, u, params):
        u = np.asarray(u, dtype=float)
        key = u.tobytes()
        hit = memo.pop(key, None)
        if hit is not None:
            memo[key] = hit  # now the most recently used
            return hit.copy()
        # Evaluate as a batch of one: numpy computes powers of a 0-d scalar
        # and of an array differently in the last bit, and the batch engine
        # (tsm_analysis.batch) must reproduce this block exactly.
        u1 = u[None, :]
        obs = u1[:, 10:].reshape(1, n_others, 2, 2)
        out = tsm_controller(
            u1[:, 0:2],
            u1[:, 2:4],
            u1[:, 4:6],
            u1[:, 6:8],
            u1[:, 8:10],
            obs[:, :, 0, :],
            obs[:, :, 1, :],
            field,
            obstacles,
            gains,
        )
        y = np.concatenate([out.acceleration[0], np.array([item[0] for item in out[1:]], dtype=float)])
        if len(memo) >= 2:
            memo.pop(next(iter(memo)))
        memo[key] = y
        return y.copy()

    return ct.nlsys(
        None,
        output,
        inputs=controller_inputs(n_others),
        outputs=["a[0]", "a[1]", *DIAGNOSTICS],
        dt=dt,
        name=name,
    )
