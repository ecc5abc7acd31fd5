"""Scaling ``beta`` down near obstacles: the remedy of paper section 6 (docs/method.md section 6).

The paper proposes, against collisions before the tracking mode, "scaling the
b parameters down as an obstacle gets near". :class:`ClearanceScaling` wraps
any :class:`~tsm_analysis.core.direction.DirectionField` and multiplies both
sliding parameters by a smooth factor of the clearance ``c`` (the distance to
the nearest obstacle surface, ``core.obstacles.clearance``)::

    x = clip(c / D, 0, 1),   sigma(c) = x^2 (3 - 2 x)        (smoothstep, C^1)
    beta_r~ = sigma beta_r,  beta_theta~ = sigma beta_theta

so the field is untouched beyond the scaling distance ``D`` and vanishes at
contact. The control law needs the rates; by the product rule

    beta_r~'     = sigma'(c) c' beta_r     + sigma beta_r'
    beta_theta~' = sigma'(c) c' beta_theta + sigma beta_theta'
    sigma'(c)    = 6 x (1 - x) / D   (0 outside 0 < c < D)

and the clearance rate follows the nearest obstacle ``j``:

    c' = grad_p dist_j . v - [j mobile] grad_p dist_j . c_j'

with ``grad_p dist_j`` the wall's inward normal ``n`` for a wall (``dist = (p -
q) . n``) and the unit vector ``(p - c_j) / |p - c_j|`` for a disc; a mobile
disc's distance depends on ``p - c_j``, hence the minus sign on its centre's
velocity. Where two obstacles are equally near, ``c`` has a kink and ``c'`` is
the one-sided rate of the first of them.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tsm_analysis.core.direction import Direction, DirectionField
from tsm_analysis.core.obstacles import CLEARANCE_FAR, Obstacles, obstacle_terms

#: The values of ``field.b_scaling``: ``none`` leaves the field as it is, ``clearance`` wraps it in
#: :class:`~tsm_analysis.core.scaling.ClearanceScaling`.
SCALING_RULES: tuple[str, ...] = ("none", "clearance")


def scaling_factor(clearance: ArrayLike, distance: ArrayLike) -> tuple[NDArray, NDArray]:
    """The smoothstep factor ``sigma(c)`` and its derivative ``d sigma / d c``.

    Parameters
    ----------
    clearance : array_like
        Clearance ``c`` to the nearest obstacle, ``(...)``.
    distance : array_like
        Scaling distance ``D > 0`` (broadcasts against `clearance`).

    Returns
    -------
    sigma, sigma_prime : ndarray
        ``sigma = x^2 (3 - 2x)`` with ``x = clip(c / D, 0, 1)``, and
        ``6 x (1 - x) / D``.
    """
    c = np.asarray(clearance, dtype=float)
    D = np.asarray(distance, dtype=float)
    x = np.clip(c / D, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x), 6.0 * x * (1.0 - x) / D


def clearance_rate(
    position: ArrayLike,
    velocity: ArrayLike,
    mobile_centres: ArrayLike,
    mobile_velocities: ArrayLike,
    obstacles: Obstacles,
) -> tuple[NDArray, NDArray]:
    """Clearance to the nearest obstacle and its time derivative.

    Parameters
    ----------
    position, velocity : array_like
        Robot state, ``(..., 2)``.
    mobile_centres, mobile_velocities : array_like
        Mobile disc centres and velocities, ``(..., nm, 2)``.
    obstacles : Obstacles
        The obstacles the robot sees.

    Returns
    -------
    clearance, clearance_dot : ndarray
        ``c`` and ``c'``, shape ``(...)``; ``CLEARANCE_FAR`` and 0 without
        obstacles.
    """
    p = np.asarray(position, dtype=float)
    v = np.asarray(velocity, dtype=float)
    terms = obstacle_terms(p, mobile_centres, obstacles)
    n_terms = terms.distance.shape[-1]
    if n_terms == 0:
        lead = p.shape[:-1]
        return np.full(lead, CLEARANCE_FAR), np.zeros(lead)
    nw = obstacles.wall_points.shape[-2]
    nm = terms.n_mobile
    # grad_p of each signed distance: the normal for walls, the unit radial for discs.
    grad = terms.grad
    if nw:
        normals = np.broadcast_to(obstacles.wall_normals, grad.shape[:-2] + (nw, 2))
        grad = np.concatenate([normals, grad[..., nw:, :]], axis=-2)
    rate = np.sum(grad * v[..., None, :], axis=-1)
    if nm:
        cv = np.asarray(mobile_velocities, dtype=float).reshape(np.shape(mobile_velocities)[:-2] + (nm, 2))
        mobile_rate = np.sum(grad[..., n_terms - nm :, :] * cv, axis=-1)
        rate = np.concatenate([rate[..., : n_terms - nm], rate[..., n_terms - nm :] - mobile_rate], axis=-1)
    nearest = np.argmin(terms.distance, axis=-1)[..., None]
    gap = np.take_along_axis(terms.distance, nearest, axis=-1)[..., 0]
    gap_dot = np.take_along_axis(np.broadcast_to(rate, terms.distance.shape), nearest, axis=-1)[..., 0]
    return gap, gap_dot


class ClearanceScaling(DirectionField):
    """A direction field whose ``beta`` is scaled down near obstacles.

    Parameters
    ----------
    field : DirectionField
        The field to scale (usually :class:`~tsm_analysis.core.direction.SteepestDescent`).
    obstacles : Obstacles
        The obstacles the robot sees (their clearance sets the factor).
    distance : float or array_like
        Scaling distance ``D > 0``: beyond it the field is unchanged. An
        array broadcasts over the batch axes.

    Raises
    ------
    ValueError
        If `distance` is not positive and finite.
    """

    def __init__(self, field: DirectionField, obstacles: Obstacles, distance: ArrayLike = 1.0) -> None:
        D = np.asarray(distance, dtype=float)
        if not (np.all(np.isfinite(D)) and np.all(D > 0)):
            raise ValueError(f"distance: expected a scaling distance > 0, got {distance!r}")
        self.field = field
        self.obstacles = obstacles
        self.distance = D

    def __call__(self, polar, position, velocity, target_position, target_velocity, mobile_centres, mobile_velocities):
        """Evaluate the wrapped field and scale it by ``sigma(c)``.

        Parameters
        ----------
        polar : PolarState
            Relative polar state of the robot about its target.
        position, velocity, target_position, target_velocity : ndarray
            Cartesian states, ``(..., 2)``.
        mobile_centres, mobile_velocities : ndarray
            Mobile obstacles, ``(..., nm, 2)``.

        Returns
        -------
        Direction
            Scaled ``beta`` and their product-rule rates; ``L`` and
            ``grad_L`` of the wrapped field; the clearance it scaled by.
        """
        d = self.field(polar, position, velocity, target_position, target_velocity, mobile_centres, mobile_velocities)
        gap, gap_dot = clearance_rate(position, velocity, mobile_centres, mobile_velocities, self.obstacles)
        sigma, sigma_prime = scaling_factor(gap, self.distance)
        sigma_dot = sigma_prime * gap_dot
        return Direction(
            sigma * d.beta_r,
            sigma * d.beta_theta,
            sigma_dot * d.beta_r + sigma * d.beta_r_dot,
            sigma_dot * d.beta_theta + sigma * d.beta_theta_dot,
            d.L,
            d.grad_L,
            gap,
        )


__all__ = ["SCALING_RULES", "ClearanceScaling", "clearance_rate", "scaling_factor"]
