"""The point-mass robot's exact sampled-data step (zero-order hold), and halting.

A robot halts when it touches an obstacle (a crash) or diverges: it stops
where its path met the obstacle, its velocity is zero, and it stays there
for the rest of the run, still an obstacle to the others. The controller
decides where in the coming step that happens (``halt_at``, see
:func:`tsm_analysis.core.tsm.tsm_controller`); :func:`halting_step` applies it.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


def zoh_step(position: NDArray, velocity: NDArray, acceleration: NDArray, h: float) -> tuple[NDArray, NDArray]:
    """Exact zero-order-hold step of a double integrator.

    ``p+ = p + h v + h^2 a / 2``, ``v+ = v + h a``: the plant integrated
    exactly over one sample under the held command.

    Parameters
    ----------
    position, velocity, acceleration : ndarray
        State and the held input, ``(..., 2)``.
    h : float
        Sample time.

    Returns
    -------
    position, velocity : ndarray
        The state one step later.
    """
    return position + h * velocity + 0.5 * h * h * acceleration, velocity + h * acceleration


def halting_step(
    position: NDArray, velocity: NDArray, acceleration: NDArray, h: float, halt_at: NDArray
) -> tuple[NDArray, NDArray, NDArray]:
    """One zero-order-hold step that stops where the controller says.

    Where ``halt_at <= 1`` the robot moves the fraction ``max(halt_at, 0)``
    of the way along the chord of its step and stops there (velocity 0);
    elsewhere it takes the :func:`zoh_step`.

    Parameters
    ----------
    position, velocity, acceleration : ndarray
        State and the held input, ``(..., 2)``.
    h : float
        Sample time.
    halt_at : ndarray
        ``(...)``: the controller's ``halt_at``.

    Returns
    -------
    position, velocity : ndarray
        The state one step later.
    halts : ndarray of bool
        ``(...)``: where the robot stopped during this step.
    """
    p1, v1 = zoh_step(position, velocity, acceleration, h)
    halt_at = np.asarray(halt_at, dtype=float)
    halts = halt_at <= 1.0
    s = np.maximum(halt_at, 0.0)[..., None]
    stop = halts[..., None]
    return np.where(stop, position + s * (p1 - position), p1), np.where(stop, 0.0, v1), halts


__all__ = ["halting_step", "zoh_step"]
