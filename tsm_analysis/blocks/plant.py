"""The point-mass robot as a python-control system (the math: :mod:`tsm_analysis.core.plant`)."""

from __future__ import annotations

import control as ct
import numpy as np

from tsm_analysis.core.plant import halting_step

POSITION = ["p[0]", "p[1]"]
VELOCITY = ["v[0]", "v[1]"]
ACCELERATION = ["a[0]", "a[1]"]


DISTURBANCE = ["d[0]", "d[1]"]


def point_mass(name: str = "robot", dt: float = 0.0, disturbance: bool = False) -> ct.NonlinearIOSystem:
    """A planar point mass with acceleration input, which halts where it is told.

    Parameters
    ----------
    name : str
        System name (use the robot's name).
    dt : float
        0 for continuous time (``p' = v``, ``v' = a``); ``h > 0`` for the
        exact zero-order-hold update, stopping where the input ``halt_at``
        says (:func:`~tsm_analysis.core.plant.halting_step`).
    disturbance : bool
        Add inputs ``d[0], d[1]``: an acceleration disturbance in the fixed
        frame, added to the command (``v' = a + d``), held over each step
        in sampled time. The controller does not see it. A halted robot
        stays where it stopped whatever ``d`` is.

    Returns
    -------
    control.NonlinearIOSystem
        Inputs ``a[0], a[1], halt_at`` (then ``d[0], d[1]``); states ``p[0],
        p[1], v[0], v[1], halted``; outputs the states. ``halted`` becomes 1
        at the first step with ``halt_at <= 1`` and stays 1 (with ``halt_at =
        0`` from the controller the robot then stays where it stopped). In
        continuous time python-control has no events, so ``halt_at`` is
        ignored there: the controller's zero command in contact is all that acts.
    """

    def drive(u: np.ndarray) -> np.ndarray:
        # At d = 0 the command itself, so the undisturbed loop is exactly the one without inputs.
        return u[:2] + u[3:5] if disturbance and (u[3] != 0.0 or u[4] != 0.0) else u[:2]

    if dt:
        h = float(dt)

        def update(t, x, u, params):
            p, v, halts = halting_step(x[:2], x[2:4], drive(u), h, u[2])
            return np.concatenate([p, v, [max(x[4], float(halts))]])
    else:

        def update(t, x, u, params):
            return np.concatenate([x[2:4], drive(u), [0.0]])

    states = POSITION + VELOCITY + ["halted"]
    inputs = ACCELERATION + ["halt_at"] + (DISTURBANCE if disturbance else [])
    return ct.nlsys(update, None, inputs=inputs, states=states, outputs=states, dt=dt, name=name)
