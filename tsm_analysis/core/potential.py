"""The terrain's Liapunov function ``L`` with analytic derivatives (paper section 5; docs/method.md sections 5, 8).

Two potentials, chosen by name (:func:`make_potential`):

``paper``
    ``L = |p - t|^2 / 2 + R``, ``R = sum_i lambda_i / V_i`` (paper section 5).
    Its minimum is *not* at the target: ``grad L(t) = grad R(t) != 0``.
``corrected``
    ``L = q (1 + R)`` with ``q = |p - t|^2 / 2``: the repulsion is scaled by
    the squared range (after Ge & Cui 2000), so ``grad L(t) = 0`` and the
    target is the minimum.

A potential is any object with an :meth:`Potential.evaluate` method returning
:class:`PotentialEval`: the value, the gradient in ``p`` and the three
Hessian blocks the time derivative of the gradient needs,

    g' = H_pp v + H_pt t' + sum_i H_pc_i c_i'

(``t`` the target, ``c_i`` the mobile obstacle centres). Users may supply
their own. A potential may also offer ``gradient_and_rate(p, v, t, t', c,
c')`` returning :class:`PotentialRate` (``L``, ``g``, ``g'``) computed by
Hessian-vector products; :class:`~tsm_analysis.core.direction.SteepestDescent`
uses it when present (the built-in potentials do, because it avoids forming
the Hessians; a test holds it equal to ``evaluate`` + :func:`gradient_rate`)
and falls back to ``evaluate`` otherwise.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tsm_analysis.core.obstacles import Obstacles, obstacle_terms, repulsion, repulsion_rate
from tsm_analysis.core.polar import dot2


class PotentialEval(NamedTuple):
    """A potential and its derivatives at one configuration.

    Attributes
    ----------
    value : ndarray
        ``L``, shape ``(...)``.
    gradient : ndarray
        ``g = dL/dp``, shape ``(..., 2)``.
    hess_p : ndarray
        ``dg/dp``, shape ``(..., 2, 2)``.
    hess_t : ndarray
        ``dg/dt`` (target position), shape ``(..., 2, 2)``.
    hess_c : ndarray
        ``dg/dc_i`` for each mobile obstacle, shape ``(..., nm, 2, 2)``.
    """

    value: NDArray
    gradient: NDArray
    hess_p: NDArray
    hess_t: NDArray
    hess_c: NDArray


def gradient_rate(
    ev: PotentialEval,
    velocity: ArrayLike,
    target_velocity: ArrayLike,
    mobile_velocities: ArrayLike,
) -> NDArray:
    """Total time derivative of the gradient along the motion.

    ``g' = H_pp v + H_pt t' + sum_i H_pc_i c_i'`` (docs/method.md section 5).

    Parameters
    ----------
    ev : PotentialEval
        The potential's derivatives at the current configuration.
    velocity, target_velocity : array_like
        Robot and target velocities, ``(..., 2)``.
    mobile_velocities : array_like
        Mobile obstacle velocities, ``(..., nm, 2)``.

    Returns
    -------
    ndarray
        ``g'``, shape ``(..., 2)``.
    """
    v = np.asarray(velocity, dtype=float)
    tv = np.asarray(target_velocity, dtype=float)
    cv = np.asarray(mobile_velocities, dtype=float)
    rate = np.einsum("...ij,...j->...i", ev.hess_p, v) + np.einsum("...ij,...j->...i", ev.hess_t, tv)
    if ev.hess_c.shape[-3] > 0:
        rate = rate + np.einsum("...kij,...kj->...i", ev.hess_c, cv)
    return rate


class Potential(ABC):
    """Interface of a potential: implement :meth:`~tsm_analysis.core.potential.Potential.evaluate`."""

    @abstractmethod
    def evaluate(self, position: ArrayLike, target: ArrayLike, mobile_centres: ArrayLike) -> PotentialEval:
        """Evaluate ``L`` and its derivatives.

        Parameters
        ----------
        position, target : array_like
            Robot and target positions, ``(..., 2)``.
        mobile_centres : array_like
            Mobile obstacle centres, ``(..., nm, 2)``.

        Returns
        -------
        PotentialEval
            Value, gradient and Hessian blocks.
        """


def _outer(a: NDArray, b: NDArray) -> NDArray:
    return a[..., :, None] * b[..., None, :]


class PotentialRate(NamedTuple):
    """A potential, its gradient and the gradient's time derivative.

    Attributes
    ----------
    value : ndarray
        ``L``, ``(...)``.
    gradient, gradient_rate : ndarray
        ``g = grad L`` and ``g'`` along the motion, ``(..., 2)``.
    clearance : ndarray or None
        Smallest clearance to the obstacles, ``(...)``, when the potential
        computed it on the way (the built-in ones do); None otherwise.
    """

    value: NDArray
    gradient: NDArray
    gradient_rate: NDArray
    clearance: NDArray | None = None


class PaperPotential(Potential):
    """``L = |p - t|^2 / 2 + sum_i lambda_i / V_i`` (paper section 5).

    Parameters
    ----------
    obstacles : Obstacles
        The obstacles the robot sees.
    """

    def __init__(self, obstacles: Obstacles) -> None:
        self.obstacles = obstacles

    def evaluate(self, position: ArrayLike, target: ArrayLike, mobile_centres: ArrayLike) -> PotentialEval:
        """Evaluate ``L`` and its derivatives.

        ``g = d + grad R``, ``H_pp = I + hess R``, ``H_pt = -I`` and
        ``H_pc_i = -hess(lambda_i / V_i)``.

        Parameters
        ----------
        position, target : array_like
            Robot and target positions, ``(..., 2)``.
        mobile_centres : array_like
            Mobile obstacle centres, ``(..., nm, 2)``.

        Returns
        -------
        PotentialEval
            Value, gradient and Hessian blocks.
        """
        p = np.asarray(position, dtype=float)
        d = p - np.asarray(target, dtype=float)
        rep = repulsion(obstacle_terms(p, mobile_centres, self.obstacles))
        eye = np.eye(2)
        nm = self.obstacles.n_mobile
        d, rep_grad = np.broadcast_arrays(d, rep.grad)
        return PotentialEval(
            value=0.5 * dot2(d, d) + rep.value,
            gradient=d + rep_grad,
            hess_p=eye + rep.hess,
            hess_t=np.broadcast_to(-eye, rep.hess.shape),
            hess_c=-rep.term_hess[..., rep.term_hess.shape[-3] - nm :, :, :],
        )

    def gradient_and_rate(self, position, velocity, target, target_velocity, mobile_centres, mobile_velocities):
        """``L``, ``g`` and ``g' = w + (grad R)'`` by Hessian-vector products.

        The same as :meth:`evaluate` followed by :func:`~tsm_analysis.core.potential.gradient_rate`, to
        rounding, without forming the Hessian blocks.

        Parameters
        ----------
        position, velocity, target, target_velocity : array_like
            Robot and target, ``(..., 2)``.
        mobile_centres, mobile_velocities : array_like
            Mobile obstacles, ``(..., nm, 2)``.

        Returns
        -------
        PotentialRate
            ``L``, ``g`` and ``g'``.
        """
        p = np.asarray(position, dtype=float)
        d = p - np.asarray(target, dtype=float)
        w = np.asarray(velocity, dtype=float) - np.asarray(target_velocity, dtype=float)
        rep = repulsion_rate(p, velocity, mobile_centres, mobile_velocities, self.obstacles)
        return PotentialRate(0.5 * dot2(d, d) + rep.value, d + rep.grad, w + rep.grad_rate, rep.clearance)


class CorrectedPotential(Potential):
    """``L = q (1 + R)``, ``q = |p - t|^2 / 2``: minimum exactly at the target.

    Parameters
    ----------
    obstacles : Obstacles
        The obstacles the robot sees.

    Notes
    -----
    ``g = d (1 + R) + q grad R``;
    ``H_pp = (1 + R) I + d grad R^T + grad R d^T + q hess R``;
    ``H_pt = -(1 + R) I - grad R d^T``;
    ``H_pc_i = -(d grad R_i^T + q hess R_i)`` with ``R_i = lambda_i / V_i``.
    """

    def __init__(self, obstacles: Obstacles) -> None:
        self.obstacles = obstacles

    def evaluate(self, position: ArrayLike, target: ArrayLike, mobile_centres: ArrayLike) -> PotentialEval:
        """Evaluate ``L = q (1 + R)`` and its derivatives.

        Parameters
        ----------
        position, target : array_like
            Robot and target positions, ``(..., 2)``.
        mobile_centres : array_like
            Mobile obstacle centres, ``(..., nm, 2)``.

        Returns
        -------
        PotentialEval
            Value, gradient and Hessian blocks.
        """
        p = np.asarray(position, dtype=float)
        d = p - np.asarray(target, dtype=float)
        rep = repulsion(obstacle_terms(p, mobile_centres, self.obstacles))
        d, rep_grad = np.broadcast_arrays(d, rep.grad)
        q = 0.5 * dot2(d, d)
        one_r = 1.0 + rep.value
        eye = np.eye(2)
        nm = self.obstacles.n_mobile
        mob_grad = rep.term_grad[..., rep.term_grad.shape[-2] - nm :, :]
        mob_hess = rep.term_hess[..., rep.term_hess.shape[-3] - nm :, :, :]
        return PotentialEval(
            value=q * one_r,
            gradient=d * one_r[..., None] + q[..., None] * rep_grad,
            hess_p=one_r[..., None, None] * eye
            + _outer(d, rep_grad)
            + _outer(rep_grad, d)
            + q[..., None, None] * rep.hess,
            hess_t=-one_r[..., None, None] * eye - _outer(rep_grad, d),
            hess_c=-(_outer(d[..., None, :], mob_grad) + q[..., None, None, None] * mob_hess),
        )

    def gradient_and_rate(self, position, velocity, target, target_velocity, mobile_centres, mobile_velocities):
        """``L``, ``g`` and ``g'`` by Hessian-vector products.

        ``g' = (1 + R) w + R' d + (d . w) grad R + q (grad R)'``: the same as
        :meth:`evaluate` followed by :func:`~tsm_analysis.core.potential.gradient_rate`, to rounding.

        Parameters
        ----------
        position, velocity, target, target_velocity : array_like
            Robot and target, ``(..., 2)``.
        mobile_centres, mobile_velocities : array_like
            Mobile obstacles, ``(..., nm, 2)``.

        Returns
        -------
        PotentialRate
            ``L``, ``g`` and ``g'``.
        """
        p = np.asarray(position, dtype=float)
        d = p - np.asarray(target, dtype=float)
        w = np.asarray(velocity, dtype=float) - np.asarray(target_velocity, dtype=float)
        rep = repulsion_rate(p, velocity, mobile_centres, mobile_velocities, self.obstacles)
        q = 0.5 * dot2(d, d)
        one_r = 1.0 + rep.value
        gradient = d * one_r[..., None] + q[..., None] * rep.grad
        rate = (
            one_r[..., None] * w
            + rep.value_rate[..., None] * d
            + dot2(d, w)[..., None] * rep.grad
            + q[..., None] * rep.grad_rate
        )
        return PotentialRate(q * one_r, gradient, rate, rep.clearance)


#: The potentials by name (the scenario's ``field.kind``).
POTENTIALS: dict[str, type[Potential]] = {"paper": PaperPotential, "corrected": CorrectedPotential}


def make_potential(name: str, obstacles: Obstacles) -> Potential:
    """Build a potential by name.

    Parameters
    ----------
    name : {'paper', 'corrected'}
        A name of :data:`~tsm_analysis.core.potential.POTENTIALS`.
    obstacles : Obstacles
        The obstacles the robot sees.

    Returns
    -------
    Potential
        The potential object.
    """
    try:
        cls = POTENTIALS[name]
    except KeyError:
        raise ValueError(f"potential: expected one of {tuple(POTENTIALS)}, got {name!r}") from None
    return cls(obstacles)
