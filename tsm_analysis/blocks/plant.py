"""The point-mass robot as a python-control system (the math: :mod:`tsm_analysis.core.plant`)."""

from __future__ import annotations

import control as ct
import numpy as np

from tsm_analysis.core.plant import zoh_step

POSITION = ["p[0]", "p[1]"]
VELOCITY = ["v[0]", "v[1]"]
ACCELERATION = ["a[0]", "a[1]"]


def point_mass(name: str = "robot", dt: float = 0.0) -> ct.NonlinearIOSystem:
    """A planar point mass with acceleration input.

    Parameters
    ----------
    name : str
        System name (use the robot's name).
    dt : float
        0 for continuous time (``p' = v``, ``v' = a``); ``h > 0`` for the
        exact zero-order-hold update of :func:`~tsm_analysis.core.plant.zoh_step`.

    Returns
    -------
    control.NonlinearIOSystem
        Inputs ``a[0], a[1]``; states and outputs ``p[0], p[1], v[0], v[1]``.
    """
    if dt:
        h = float(dt)

        def update(t, x, u, params):
            p, v = zoh_step(x[:2], x[2:], u[:2], h)
            return np.concatenate([p, v])
    else:

        def update(t, x, u, params):
            return np.concatenate([x[2:], u[:2]])

    return ct.nlsys(
        update,
        None,
        inputs=ACCELERATION,
        states=POSITION + VELOCITY,
        outputs=POSITION + VELOCITY,
        dt=dt,
        name=name,
    )
