"""Direction fields: where the sliding parameters ``beta_r, beta_theta`` come from.

A direction field maps the configuration to ``(beta_r, beta_theta)`` and their
time derivatives, which the control law needs (docs/method.md section 5)::

    l = -g / |g| = l_r e_r + l_theta e_theta,  beta_r = -l_r,  beta_theta = l_theta
    l' = -(I - l l^T) g' / |g|
    beta_r'     = -(l' . e_r + theta' l_theta)
    beta_theta' =   l' . e_theta - theta' l_r

:class:`Directionless` is the paper's section 4 (constant ``beta_r``,
``beta_theta = 0``); :class:`SteepestDescent` is section 5 on any
:class:`~tsm_analysis.core.potential.Potential`. A user's own field subclasses
:class:`DirectionField`; the controller only calls it.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tsm_analysis.core.polar import PolarState, norm2
from tsm_analysis.core.potential import Potential, gradient_rate


class Direction(NamedTuple):
    """Sliding parameters and what they came from.

    Attributes
    ----------
    beta_r, beta_theta, beta_r_dot, beta_theta_dot : ndarray
        Sliding parameters and their time derivatives, shape ``(...)``.
    L : ndarray
        The potential ``L`` at the robot (0 for a field without one).
    grad_L : ndarray
        ``|grad L|`` (0 for a field without a potential).
    clearance : ndarray or None
        Smallest clearance to the obstacles, when the field computed it on
        the way (steepest descent of a built-in potential does); None
        otherwise, and then the controller computes it.
    """

    beta_r: NDArray
    beta_theta: NDArray
    beta_r_dot: NDArray
    beta_theta_dot: NDArray
    L: NDArray
    grad_L: NDArray
    clearance: NDArray | None = None


class DirectionField(ABC):
    """Interface: the map from a configuration to :class:`Direction`."""

    @abstractmethod
    def __call__(
        self,
        polar: PolarState,
        position: NDArray,
        velocity: NDArray,
        target_position: NDArray,
        target_velocity: NDArray,
        mobile_centres: NDArray,
        mobile_velocities: NDArray,
    ) -> Direction:
        """Evaluate the field.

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
            The sliding parameters and their rates.
        """


class Directionless(DirectionField):
    """Directionless tracking (paper section 4): ``beta_r`` constant, ``beta_theta = 0``.

    Parameters
    ----------
    beta_r : float or array_like
        Terminal sliding parameter, > 0 (an array broadcasts over the batch axes).
    """

    def __init__(self, beta_r: ArrayLike = 1.0) -> None:
        self.beta_r = np.asarray(beta_r, dtype=float)

    def __call__(self, polar, position, velocity, target_position, target_velocity, mobile_centres, mobile_velocities):
        """Return constant parameters with zero rates.

        Parameters
        ----------
        polar : PolarState
            Relative polar state (sets the output shape).
        position, velocity, target_position, target_velocity : ndarray
            Unused.
        mobile_centres, mobile_velocities : ndarray
            Unused.

        Returns
        -------
        Direction
            ``(beta_r, 0, 0, 0)``; ``L`` and ``grad_L`` 0 (no potential).
        """
        zero = np.zeros_like(polar.r)
        return Direction(zero + self.beta_r, zero, zero, zero, zero, zero)


def steepest_descent_direction(
    gradient: ArrayLike,
    gradient_dot: ArrayLike,
    polar: PolarState,
    grad_tolerance: float = 0.0,
) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """``beta_r, beta_theta`` and their rates from ``g`` and ``g'`` (docs/method.md section 5).

    Parameters
    ----------
    gradient, gradient_dot : array_like
        ``g = grad L`` and its time derivative, ``(..., 2)``.
    polar : PolarState
        Relative polar state of the robot about its target.
    grad_tolerance : float
        Where ``|g| <= grad_tolerance * r`` the robot is taken to be at a
        critical point of L away from the target (a minimum, saddle or the
        paper potential's offset minimum): there all four outputs are 0, so
        the law holds the robot still relative to its target (``S1 = r'``,
        ``S2 = theta'``) instead of chasing a direction that turns without
        bound (``l'`` grows like ``1/|g|``). Relative to the range ``r``
        because near the target a potential whose minimum is the target has
        ``|g| ~ r``, which must not count as critical.

    Returns
    -------
    beta_r, beta_theta, beta_r_dot, beta_theta_dot : ndarray
        Shape ``(...)``; ``beta_r, beta_theta`` lie in ``[-1, 1]``.
    """
    return _steepest_descent(gradient, gradient_dot, polar, grad_tolerance)[:4]


def _steepest_descent(
    gradient: ArrayLike, gradient_dot: ArrayLike, polar: PolarState, grad_tolerance: ArrayLike
) -> tuple[NDArray, NDArray, NDArray, NDArray, NDArray]:
    # steepest_descent_direction's outputs and |g|, which SteepestDescent reports.
    g = np.asarray(gradient, dtype=float)
    gd = np.asarray(gradient_dot, dtype=float)
    # By components: products of a vector with a per-robot factor would
    # otherwise broadcast over a length-2 axis, numpy's slowest case.
    gx, gy, gdx, gdy = g[..., 0], g[..., 1], gd[..., 0], gd[..., 1]
    erx, ery = polar.e_r[..., 0], polar.e_r[..., 1]
    etx, ety = polar.e_theta[..., 0], polar.e_theta[..., 1]
    gnorm = norm2(gx, gy)
    defined = gnorm > grad_tolerance * polar.r
    inv = np.where(defined, 1.0 / np.where(defined, gnorm, 1.0), 0.0)
    lx, ly = gx * -inv, gy * -inv
    # l' = -(I - l l^T) g' / |g|: removing the component along l keeps |l| = 1.
    l_gd = lx * gdx + ly * gdy
    ldx, ldy = (lx * l_gd - gdx) * inv, (ly * l_gd - gdy) * inv
    l_r = lx * erx + ly * ery
    l_th = lx * etx + ly * ety
    beta_r_dot = np.where(defined, -(ldx * erx + ldy * ery + polar.theta_dot * l_th), 0.0)
    beta_theta_dot = np.where(defined, ldx * etx + ldy * ety - polar.theta_dot * l_r, 0.0)
    return -l_r, l_th, beta_r_dot, beta_theta_dot, gnorm


class SteepestDescent(DirectionField):
    """Steepest descent of a potential (paper section 5, eqs. 13-15).

    Parameters
    ----------
    potential : Potential
        The terrain's Liapunov function ``L``.
    grad_tolerance : float or array_like
        ``|grad L| / r`` at or below which the robot counts as at a critical
        point and is held; see :func:`~tsm_analysis.core.direction.steepest_descent_direction` (an array
        broadcasts over the batch axes).
    """

    def __init__(self, potential: Potential, grad_tolerance: ArrayLike = 0.0) -> None:
        self.potential = potential
        self.grad_tolerance = np.asarray(grad_tolerance, dtype=float)

    def __call__(self, polar, position, velocity, target_position, target_velocity, mobile_centres, mobile_velocities):
        """Evaluate the steepest-descent direction and its rate.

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
            ``beta`` from ``l = -grad L / |grad L|`` and the analytic rates.
        """
        fast = getattr(self.potential, "gradient_and_rate", None)
        if fast is not None:  # the built-in potentials: Hessian-vector products
            rate = fast(position, velocity, target_position, target_velocity, mobile_centres, mobile_velocities)
            value, g, g_dot = rate[0], rate[1], rate[2]
            gap = getattr(rate, "clearance", None)
        else:
            ev = self.potential.evaluate(position, target_position, mobile_centres)
            value, g, gap = ev.value, ev.gradient, None
            g_dot = gradient_rate(ev, velocity, target_velocity, mobile_velocities)
        b_r, b_th, b_r_dot, b_th_dot, grad_L = _steepest_descent(g, g_dot, polar, self.grad_tolerance)
        return Direction(b_r, b_th, b_r_dot, b_th_dot, value, grad_L, gap)
