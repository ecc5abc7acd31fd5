"""Target generators as static python-control systems of time."""

from __future__ import annotations

import control as ct
import numpy as np

from tsm_analysis.core.targets import Target

TARGET_OUTPUTS = ["p[0]", "p[1]", "v[0]", "v[1]", "a[0]", "a[1]"]


def target_generator(target: Target, name: str = "target", dt: float = 0.0) -> ct.NonlinearIOSystem:
    """A block with no inputs whose outputs are the target's motion.

    Parameters
    ----------
    target : Target
        A ``core.targets`` motion (stationary, circle, line, waypoints).
    name : str
        System name.
    dt : float
        Time base of the loop it joins (0 continuous, ``h`` sampled).

    Returns
    -------
    control.NonlinearIOSystem
        Outputs ``p[0], p[1], v[0], v[1], a[0], a[1]`` at time t (memoised
        for the last t evaluated).
    """
    # python-control evaluates each block several times per step at the same t.
    memo: dict[float, np.ndarray] = {}

    def output(t, x, u, params):
        t = float(t)
        y = memo.get(t)
        if y is None:
            state = target(t)
            y = np.concatenate([state.position, state.velocity, state.acceleration])
            memo.clear()
            memo[t] = y
        return y.copy()

    return ct.nlsys(None, output, inputs=0, outputs=TARGET_OUTPUTS, dt=dt, name=name)
