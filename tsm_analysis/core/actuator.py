"""Actuator realism between the controller's command and the plant: delay, lag, rate limit, saturation.

The paper's section 6 asks for "a realistic bound on a control in a
practical environment"; the law itself commands any acceleration. These
are the stages an actuator adds, each a pure function of the stage's state
and its input, vectorised over leading axes, applied in this order:

1. a **delay** of ``k`` samples: ``y_j = u_{j-k}`` (``u_j = 0`` for ``j < 0``);
2. a first-order **lag** of time constant ``tau``: in sampled time the
   discrete pole ``f = exp(-h / tau)`` of the continuous lag,
   ``x_{j+1} = f x_j + (1 - f) u_j``, output ``y_j = x_j`` held over the
   step (``x_0 = 0``); in continuous time ``x' = (u - x) / tau``;
3. a **rate limit** ``|y_j - y_{j-1}| <= rate_max h`` (``y_{-1} = 0``);
4. a **saturation** ``|y| <= u_max`` (of the vector's norm, or of each axis).

Saturation comes last, so the applied acceleration never exceeds ``u_max``.
The controller does not know the actuator: it commands as if its command
were applied, and decides where a step meets an obstacle (``halt_at``) from
its command, so with an actuator the contact point is off by ``O(|a - u| h^2)``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

#: Saturation shapes: of the acceleration's norm, or of each Cartesian axis.
SATURATION_KINDS = ("norm", "axis")

#: The order the stages are applied in, by the scenario's field names.
ACTUATOR_STAGES = ("delay", "lag", "rate_max", "u_max")


def saturate(command: ArrayLike, u_max: ArrayLike, kind: str = "norm") -> NDArray:
    """Bound an acceleration command.

    Parameters
    ----------
    command : array_like
        ``(..., 2)``.
    u_max : array_like
        The bound, > 0, broadcast against ``command[..., 0]``.
    kind : {'norm', 'axis'}
        Scale the vector back to ``|a| = u_max`` (keeps its direction), or
        clip each axis to ``[-u_max, u_max]``.

    Returns
    -------
    ndarray
        ``(..., 2)``; equal to `command`, bit for bit, where it is within the bound.
    """
    a = np.asarray(command, dtype=float)
    bound = np.asarray(u_max, dtype=float)
    if kind == "axis":
        return np.clip(a, -bound[..., None], bound[..., None])
    if kind != "norm":
        raise ValueError(f"kind: expected one of {SATURATION_KINDS}, got {kind!r}")
    size = np.hypot(a[..., 0], a[..., 1])
    # u_max / max(|a|, u_max) is exactly 1.0 inside the bound, and never divides by 0.
    return a * (bound / np.maximum(size, bound))[..., None]


def rate_limit(command: ArrayLike, previous: ArrayLike, max_step: ArrayLike) -> NDArray:
    """Limit how far the applied acceleration moves in one sample.

    Parameters
    ----------
    command : array_like
        The stage's input, ``(..., 2)``.
    previous : array_like
        Its output one sample earlier, ``(..., 2)``.
    max_step : array_like
        ``rate_max * h``, > 0, broadcast against ``command[..., 0]``.

    Returns
    -------
    ndarray
        ``previous`` moved towards ``command`` by at most `max_step` (in
        norm); `command` itself where it is within reach.
    """
    u, y = np.asarray(command, dtype=float), np.asarray(previous, dtype=float)
    step = np.asarray(max_step, dtype=float)
    delta = u - y
    size = np.hypot(delta[..., 0], delta[..., 1])
    reach = (size <= step)[..., None]
    return np.where(reach, u, y + delta * (step / np.maximum(size, step))[..., None])


def lag_factor(tau: ArrayLike, h: float) -> NDArray:
    """The discrete pole ``exp(-h / tau)`` of a first-order lag sampled at ``h``.

    Parameters
    ----------
    tau : array_like
        Time constant, > 0.
    h : float
        Sample time.

    Returns
    -------
    ndarray
        In ``(0, 1)``.
    """
    return np.exp(-h / np.asarray(tau, dtype=float))


def lag_step(state: ArrayLike, command: ArrayLike, factor: ArrayLike) -> NDArray:
    """One sample of the lag: ``x+ = f x + (1 - f) u``.

    Parameters
    ----------
    state : array_like
        The lag's output now, ``(..., 2)``.
    command : array_like
        Its input, ``(..., 2)``.
    factor : array_like
        :func:`lag_factor`, broadcast against ``state[..., 0]``.

    Returns
    -------
    ndarray
        The output one sample later.
    """
    x, u = np.asarray(state, dtype=float), np.asarray(command, dtype=float)
    f = np.asarray(factor, dtype=float)[..., None]
    return f * x + (1.0 - f) * u


def lag_rate(state: ArrayLike, command: ArrayLike, tau: ArrayLike) -> NDArray:
    """The continuous lag's ``x' = (u - x) / tau``.

    Parameters
    ----------
    state, command : array_like
        ``(..., 2)``.
    tau : array_like
        Time constant, > 0, broadcast against ``state[..., 0]``.

    Returns
    -------
    ndarray
        ``(..., 2)``.
    """
    x, u = np.asarray(state, dtype=float), np.asarray(command, dtype=float)
    return (u - x) / np.asarray(tau, dtype=float)[..., None]


def delay_shift(buffer: ArrayLike, command: ArrayLike) -> tuple[NDArray, NDArray]:
    """A delay line of ``k`` samples: the oldest command out, the new one in.

    Parameters
    ----------
    buffer : array_like
        ``(..., k, 2)``: the last ``k`` commands, oldest first.
    command : array_like
        This sample's command, ``(..., 2)``.

    Returns
    -------
    output : ndarray
        ``buffer[..., 0, :]``, the command of ``k`` samples ago.
    buffer : ndarray
        The line one sample later.
    """
    b, u = np.asarray(buffer, dtype=float), np.asarray(command, dtype=float)
    return b[..., 0, :], np.concatenate([b[..., 1:, :], u[..., None, :]], axis=-2)


__all__ = [
    "ACTUATOR_STAGES",
    "SATURATION_KINDS",
    "delay_shift",
    "lag_factor",
    "lag_rate",
    "lag_step",
    "rate_limit",
    "saturate",
]
