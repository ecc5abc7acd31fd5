"""The point-mass robot's exact sampled-data step (zero-order hold)."""

from __future__ import annotations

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


__all__ = ["zoh_step"]
