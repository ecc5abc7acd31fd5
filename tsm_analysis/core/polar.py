"""Relative polar coordinates of a robot about its target (paper section 2; docs/method.md section 1).

All functions are pure and vectorised: Cartesian vectors carry their two
components on the last axis and any leading axes broadcast, so the same call
serves one robot or a batch of ten thousand.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

#: Radius below which the polar frame is treated as degenerate. The angle of
#: a zero vector is undefined, so ``atan2(0, 0) = 0`` fixes ``e_r = (1, 0)``
#: and rates that divide by ``r`` divide by this floor instead.
R_FLOOR = 1e-9


def dot2(a: NDArray, b: NDArray) -> NDArray:
    """Dot product of planar vectors over the last axis, broadcasting the rest.

    The same value as ``np.sum(a * b, axis=-1)`` (a two-term sum is exact in
    either order) without a reduction's overhead, which dominates on the
    small arrays of a controller step.

    Parameters
    ----------
    a, b : ndarray
        Vectors, ``(..., 2)``.

    Returns
    -------
    ndarray
        ``a_x b_x + a_y b_y``, shape ``(...)``.
    """
    return a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1]


def norm2(x: NDArray, y: NDArray) -> NDArray:
    """Length ``sqrt(x^2 + y^2)`` of planar vectors given by components.

    ``np.hypot`` also guards against overflow and underflow of the squares,
    at a higher cost; the controller's lengths (positions, velocities,
    gradients up to ``lambda / V_FLOOR^2``) are far inside the range where
    the squares are exact to rounding.

    Parameters
    ----------
    x, y : ndarray
        Components, broadcast together.

    Returns
    -------
    ndarray
        The lengths.
    """
    return np.sqrt(x * x + y * y)


def vec2(x: ArrayLike, y: ArrayLike) -> NDArray:
    """Planar vectors ``(..., 2)`` from their components.

    The same as ``np.stack(np.broadcast_arrays(x, y), axis=-1)``, written into
    one allocated array (cheaper than ``np.stack`` on the small arrays of a step).

    Parameters
    ----------
    x, y : array_like
        Components, broadcast together.

    Returns
    -------
    ndarray
        ``(..., 2)`` with ``[..., 0] = x`` and ``[..., 1] = y``.
    """
    # np.broadcast gives the shape alone, in C: vec2 runs several times per step.
    out = np.empty(np.broadcast(x, y).shape + (2,))
    out[..., 0] = x
    out[..., 1] = y
    return out


class PolarState(NamedTuple):
    """Relative state of a robot about its target in polar form.

    Attributes
    ----------
    r, theta, r_dot, theta_dot : ndarray
        Range, bearing (rad), range rate and bearing rate, shape ``(...)``.
    e_r, e_theta : ndarray
        Radial and tangential unit vectors, shape ``(..., 2)``.
    """

    r: NDArray
    theta: NDArray
    r_dot: NDArray
    theta_dot: NDArray
    e_r: NDArray
    e_theta: NDArray


def polar_basis(theta: ArrayLike) -> tuple[NDArray, NDArray]:
    """Return the polar unit vectors ``e_r``, ``e_theta`` at bearing `theta`.

    Parameters
    ----------
    theta : array_like
        Bearing in radians, shape ``(...)``.

    Returns
    -------
    e_r, e_theta : ndarray
        ``e_r = (cos th, sin th)`` and ``e_theta = (-sin th, cos th)``, each of
        shape ``(..., 2)``.
    """
    theta = np.asarray(theta, dtype=float)
    c, s = np.cos(theta), np.sin(theta)
    return np.stack([c, s], axis=-1), np.stack([-s, c], axis=-1)


def polar_state(
    position: ArrayLike,
    velocity: ArrayLike,
    target_position: ArrayLike,
    target_velocity: ArrayLike,
) -> PolarState:
    """Relative polar state of a robot about its target.

    With ``d = p - t`` and ``w = v - t'``::

        r = |d|,  theta = atan2(d_y, d_x),
        r' = w . e_r,  theta' = (w . e_theta) / r

    Parameters
    ----------
    position, velocity : array_like
        Robot position and velocity, shape ``(..., 2)``.
    target_position, target_velocity : array_like
        Target position and velocity, shape ``(..., 2)``.

    Returns
    -------
    PolarState
        ``(r, theta, r_dot, theta_dot, e_r, e_theta)``.

    Notes
    -----
    At ``r = 0`` the bearing is undefined: ``atan2(0, 0) = 0`` gives
    ``e_r = (1, 0)`` (elsewhere ``e_r = d / r``), and ``theta'`` divides by
    ``max(r, R_FLOOR)`` so that the state stays finite (python-control's
    first evaluation pass feeds zeros).
    """
    pos, tgt = np.asarray(position, dtype=float), np.asarray(target_position, dtype=float)
    vel, tvel = np.asarray(velocity, dtype=float), np.asarray(target_velocity, dtype=float)
    # Contiguous components: each is used several times, and strided views are slow operands.
    dx, dy = pos[..., 0] - tgt[..., 0], pos[..., 1] - tgt[..., 1]
    wx, wy = vel[..., 0] - tvel[..., 0], vel[..., 1] - tvel[..., 1]
    r = norm2(dx, dy)
    theta = np.arctan2(dy, dx)
    # e_r = d / r: the same vector as (cos theta, sin theta) to rounding, without
    # the trigonometry; at r = 0 it is atan2's (1, 0).
    inv = 1.0 / np.where(r > 0.0, r, 1.0)
    ex = np.where(r > 0.0, dx * inv, 1.0)
    ey = dy * inv
    r_dot = wx * ex + wy * ey
    theta_dot = (wy * ex - wx * ey) / np.maximum(r, R_FLOOR)
    return PolarState(r, theta, r_dot, theta_dot, vec2(ex, ey), vec2(-ey, ex))


def cartesian_state(
    r: ArrayLike,
    theta: ArrayLike,
    r_dot: ArrayLike,
    theta_dot: ArrayLike,
    target_position: ArrayLike,
    target_velocity: ArrayLike,
) -> tuple[NDArray, NDArray]:
    """Inverse of :func:`polar_state`: robot position and velocity.

    Parameters
    ----------
    r, theta, r_dot, theta_dot : array_like
        Relative polar state, shape ``(...)``.
    target_position, target_velocity : array_like
        Target position and velocity, shape ``(..., 2)``.

    Returns
    -------
    position, velocity : ndarray
        ``p = t + r e_r`` and ``v = t' + r' e_r + r theta' e_theta``, shape
        ``(..., 2)``.
    """
    r = np.asarray(r, dtype=float)[..., None]
    e_r, e_theta = polar_basis(theta)
    r_dot = np.asarray(r_dot, dtype=float)[..., None]
    theta_dot = np.asarray(theta_dot, dtype=float)[..., None]
    position = np.asarray(target_position, dtype=float) + r * e_r
    velocity = np.asarray(target_velocity, dtype=float) + r_dot * e_r + r * theta_dot * e_theta
    return position, velocity


def cartesian_acceleration(
    u_r: ArrayLike,
    u_theta: ArrayLike,
    polar: PolarState,
    target_acceleration: ArrayLike = 0.0,
    h: float = 0.0,
) -> NDArray:
    """Map the polar controls back to the robot's Cartesian acceleration.

    In continuous time (``h = 0``) this is the polar kinematics of
    ``d = r e_r`` (docs/method.md section 1)::

        a = t'' + (u_r - r theta'^2) e_r + (r u_theta + 2 r' theta') e_theta

    so that ``r'' = u_r`` and ``theta'' = u_theta`` hold exactly.

    A sampled loop holds the command over a step ``h > 0`` while the polar
    frame turns by ``theta' h``; the formula above, frozen at the start of
    the step, then gains relative speed ``O((theta' h)^2)`` per step (the
    same error as an explicit step of a circular orbit), which a small ``K``
    cannot dominate when ``theta'`` is large. With ``h > 0`` the command is
    instead the one that makes the *relative velocity at the end of the
    step* equal that of the polar motion with ``r'' = u_r``,
    ``theta'' = u_theta`` held over the step::

        r_h = r + h r' + h^2 u_r / 2,      r'_h = r' + h u_r
        dtheta = h theta' + h^2 u_theta / 2,  theta'_h = theta' + h u_theta
        w_h = r'_h e_r(theta + dtheta) + r_h theta'_h e_theta(theta + dtheta)
        a = t'' + (w_h - w) / h

    which tends to the continuous formula as ``h -> 0`` (and leaves the
    end-of-step position within ``O(h^3 theta'^2 r)`` of the polar motion's).

    Parameters
    ----------
    u_r, u_theta : array_like
        Radial and angular relative accelerations, shape ``(...)``.
    polar : PolarState
        The current relative state, from :func:`polar_state`.
    target_acceleration : array_like, optional
        The target's acceleration ``t''`` (feed-forward), shape ``(..., 2)``;
        0 when it is not known, in which case it acts as a matched
        disturbance.
    h : float, optional
        Sample time of a zero-order hold; 0 (default) for continuous time.

    Returns
    -------
    ndarray
        Cartesian acceleration, shape ``(..., 2)``.
    """
    u_r = np.asarray(u_r, dtype=float)
    u_theta = np.asarray(u_theta, dtype=float)
    ff = np.asarray(target_acceleration, dtype=float)
    fx, fy = (ff[..., 0], ff[..., 1]) if ff.ndim else (ff, ff)
    # By components: a per-robot factor times a vector would broadcast over
    # a length-2 axis, numpy's slowest case.
    erx, ery = polar.e_r[..., 0], polar.e_r[..., 1]
    etx, ety = polar.e_theta[..., 0], polar.e_theta[..., 1]
    r, r_dot, theta_dot = polar.r, polar.r_dot, polar.theta_dot
    if not h:
        radial = u_r - r * theta_dot**2
        tangential = r * u_theta + 2.0 * r_dot * theta_dot
        return vec2(fx + radial * erx + tangential * etx, fy + radial * ery + tangential * ety)
    r_dot_h = r_dot + h * u_r
    r_h = r + h * r_dot + 0.5 * h * h * u_r
    swing = r_h * (theta_dot + h * u_theta)
    turn = h * theta_dot + 0.5 * h * h * u_theta
    c, s = np.cos(turn), np.sin(turn)
    # e_r and e_theta turned by `turn`, then w_h = r'_h e_r + r_h theta'_h e_theta there.
    e1x, e1y = c * erx - s * ery, s * erx + c * ery
    wx = r_dot_h * e1x - swing * e1y - (r_dot * erx + r * theta_dot * etx)
    wy = r_dot_h * e1y + swing * e1x - (r_dot * ery + r * theta_dot * ety)
    return vec2(fx + wx / h, fy + wy / h)


def polar_acceleration(
    acceleration: ArrayLike,
    polar: PolarState,
    target_acceleration: ArrayLike = 0.0,
) -> tuple[NDArray, NDArray]:
    """Inverse of :func:`cartesian_acceleration`: ``(r'', theta'')``.

    Parameters
    ----------
    acceleration : array_like
        Robot's Cartesian acceleration, shape ``(..., 2)``.
    polar : PolarState
        The current relative state.
    target_acceleration : array_like, optional
        The target's acceleration, shape ``(..., 2)``.

    Returns
    -------
    r_ddot, theta_ddot : ndarray
        ``r'' = (a - t'') . e_r + r theta'^2`` and
        ``theta'' = ((a - t'') . e_theta - 2 r' theta') / r``.
    """
    rel = np.asarray(acceleration, dtype=float) - np.asarray(target_acceleration, dtype=float)
    r_ddot = dot2(rel, polar.e_r) + polar.r * polar.theta_dot**2
    theta_ddot = (dot2(rel, polar.e_theta) - 2.0 * polar.r_dot * polar.theta_dot) / np.maximum(polar.r, R_FLOOR)
    return r_ddot, theta_ddot
