"""The laws a researcher would use instead: PD tracking and Khatib's artificial potential field.

Both command the point mass ``p'' = a`` directly in the fixed frame, with the
target's acceleration fed forward (as the TSM law's Cartesian map does), and
both end in the same stops as the TSM law (:func:`~tsm_analysis.core.tsm.halt_outcome`:
contact along the step, divergence, capture), so the engines treat every
method alike and the metrics mean the same.

``pd`` (PD tracking)
    ``a = t'' - k_p (p - t) - k_d (v - t')``: the error ``d = p - t`` obeys
    ``d'' + k_d d' + k_p d = 0``, exponentially stable for ``k_p, k_d > 0``
    (critically damped at ``k_d^2 = 4 k_p``). It knows no obstacle: put a
    safety filter (:mod:`tsm_analysis.core.cbf`) between it and the plant.
``khatib`` (Khatib 1986)
    ``a = t'' - grad U - k_d (v - t')`` on ``U = k_p |p - t|^2 / 2 + sum_i U_i``
    with the FIRAS repulsion of each obstacle within the influence distance
    ``rho_0`` of it (``rho_i`` its clearance in configuration space)::

        U_i = eta (1 / rho_i - 1 / rho_0)^2 / 2   for rho_i < rho_0, 0 beyond
        grad U_i = -eta (1 / rho_i - 1 / rho_0) grad rho_i / rho_i^2

    Its known failures are shown, not hidden: a target behind an obstacle
    leaves the robot at a local minimum of ``U`` (the attraction and the
    repulsion balance), and a target within ``rho_0`` of an obstacle is not
    a minimum of ``U`` at all (the repulsion pushes the robot off it: goals
    non-reachable with obstacles nearby).

The diagnostics follow :class:`~tsm_analysis.core.tsm.ControlOutput`: ``u_r``,
``u_theta`` are the polar components ``(r'', theta'')`` of the relative
command; there is no sliding surface, so ``S1 = S2 = 0`` and the betas are 0;
``L`` and ``grad_L`` are the law's own potential (``k_p |d|^2 / 2``, or ``U``)
and the size of its gradient.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tsm_analysis.core.obstacles import V_FLOOR, Obstacles, nearest_clearance, obstacle_terms
from tsm_analysis.core.polar import polar_acceleration, polar_state
from tsm_analysis.core.tsm import ControlInput, ControlOutput, TSMGains, halt_outcome


@dataclass(frozen=True)
class PDGains:
    """Gains of the PD tracking law.

    Parameters
    ----------
    kp : float
        Stiffness ``k_p``, > 0.
    kd : float
        Damping ``k_d``, > 0.
    """

    kp: float = 1.0
    kd: float = 2.0


@dataclass(frozen=True)
class KhatibGains:
    """Gains of Khatib's potential field.

    Parameters
    ----------
    kp : float
        The attraction's stiffness ``k_p``, > 0.
    kd : float
        Damping ``k_d``, > 0.
    eta : float
        The repulsion's gain ``eta``, > 0.
    influence : float
        The influence distance ``rho_0``, > 0: obstacles farther away exert nothing.
    """

    kp: float = 1.0
    kd: float = 2.0
    eta: float = 0.05
    influence: float = 1.0


def _states(position, velocity, target_position, target_velocity, target_acceleration, gains: TSMGains):
    p = np.asarray(position, dtype=float)
    v = np.asarray(velocity, dtype=float)
    tp = np.asarray(target_position, dtype=float)
    tv = np.asarray(target_velocity, dtype=float)
    ta = np.broadcast_to(np.asarray(target_acceleration, dtype=float), p.shape)
    return p, v, tp, tv, ta, ta if gains.feedforward else np.zeros_like(p)


def command_output(
    command: NDArray,
    potential: NDArray,
    gradient_size: NDArray,
    gap: NDArray,
    inputs: ControlInput,
    obstacles: Obstacles,
    gains: TSMGains,
    halted: ArrayLike,
    defer_contact: bool = False,
) -> ControlOutput:
    """The :class:`~tsm_analysis.core.tsm.ControlOutput` of a law without a sliding surface.

    The polar components of the relative command, zero sliding components and
    betas, the law's potential and gradient size, then the stops every law
    shares (:func:`~tsm_analysis.core.tsm.halt_outcome`).

    Parameters
    ----------
    command : ndarray
        The law's Cartesian command, ``(..., 2)``.
    potential, gradient_size : ndarray
        ``L`` and ``grad_L`` to report, ``(...)``.
    gap : ndarray
        The smallest clearance, ``(...)``.
    inputs : ControlInput
        What the law read, as arrays (the target's acceleration as the controller sees it).
    obstacles : Obstacles
        What the robot sees.
    gains : TSMGains
        The loop's settings.
    halted : array_like of bool
        Stopped earlier in the run.
    defer_contact : bool
        As for :func:`~tsm_analysis.core.tsm.tsm_controller`.

    Returns
    -------
    ControlOutput
        Without super-twisting rates.
    """
    p, v, tp, tv, ta = inputs[:5]
    polar = polar_state(p, v, tp, tv)
    u_r, u_theta = polar_acceleration(command, polar, ta)
    zero = np.zeros_like(polar.r)
    diagnostics = (polar.r, zero, zero, u_r, u_theta, zero, zero, potential, gradient_size)
    accel, diagnostics, gap, halt_at, _ = halt_outcome(
        command[..., 0], command[..., 1], diagnostics, gap, inputs, obstacles, halted, gains, defer_contact
    )
    return ControlOutput(accel, *diagnostics, gap, halt_at, None)


def pd_controller(
    inputs: ControlInput,
    obstacles: Obstacles,
    pd: PDGains,
    gains: TSMGains,
    halted: ArrayLike = False,
    defer_contact: bool = False,
) -> ControlOutput:
    """PD tracking with the target's acceleration fed forward (see the module docstring).

    Parameters
    ----------
    inputs : ControlInput
        The robot's state, its target's motion and the other robots (for the clearance and the contact test).
    obstacles : Obstacles
        What the robot sees.
    pd : PDGains
        ``k_p``, ``k_d``.
    gains : TSMGains
        The loop's settings the stops use (``feedforward``, ``sample_time``,
        ``divergence_limit``, ``stop_radius``); the sliding gains are unused.
    halted : array_like of bool
        Stopped earlier in the run.
    defer_contact : bool
        As for :func:`~tsm_analysis.core.tsm.tsm_controller`.

    Returns
    -------
    ControlOutput
        The command and the diagnostics.
    """
    p, v, tp, tv, ta, ff = _states(*inputs[:5], gains)
    centres, cvel = np.asarray(inputs.mobile_centres, dtype=float), np.asarray(inputs.mobile_velocities, dtype=float)
    seen = ControlInput(p, v, tp, tv, ta, centres, cvel)
    d, w = p - tp, v - tv
    command = ff - pd.kp * d - pd.kd * w
    size2 = np.sum(d * d, axis=-1)
    gap = nearest_clearance(p, centres, obstacles)
    return command_output(
        command, 0.5 * pd.kp * size2, pd.kp * np.sqrt(size2), gap, seen, obstacles, gains, halted, defer_contact
    )


def khatib_repulsion(
    position: ArrayLike, mobile_centres: ArrayLike, obstacles: Obstacles, khatib: KhatibGains
) -> tuple[NDArray, NDArray, NDArray]:
    """The FIRAS repulsion ``sum_i U_i``, its gradient and the smallest clearance.

    Parameters
    ----------
    position : array_like
        ``(..., 2)``.
    mobile_centres : array_like
        The other robots, ``(..., nm, 2)``.
    obstacles : Obstacles
        What the robot sees.
    khatib : KhatibGains
        ``eta`` and ``influence``.

    Returns
    -------
    value : ndarray
        ``(...)``.
    gradient : ndarray
        ``(..., 2)``.
    clearance : ndarray
        ``(...)``.
    """
    terms = obstacle_terms(position, mobile_centres, obstacles)
    rho = np.maximum(terms.distance, V_FLOOR)
    # grad rho: a wall's normal, a disc's unit radial (obstacle_terms' gradient of V = |s| is sign(s) n).
    grad = terms.grad
    nw = obstacles.wall_points.shape[-2]
    if nw:
        normals = np.broadcast_to(obstacles.wall_normals, grad.shape[:-2] + (nw, 2))
        grad = np.concatenate([normals, grad[..., nw:, :]], axis=-2)
    inside = terms.distance < khatib.influence
    excess = np.where(inside, 1.0 / rho - 1.0 / khatib.influence, 0.0)
    value = np.sum(0.5 * khatib.eta * excess**2, axis=-1)
    gradient = np.sum((-khatib.eta * excess / rho**2)[..., None] * grad, axis=-2)
    gap = np.min(terms.distance, axis=-1, initial=np.inf) if terms.distance.shape[-1] else None
    if gap is None:
        gap = nearest_clearance(position, mobile_centres, obstacles)
    return value, gradient, gap


def khatib_controller(
    inputs: ControlInput,
    obstacles: Obstacles,
    khatib: KhatibGains,
    gains: TSMGains,
    halted: ArrayLike = False,
    defer_contact: bool = False,
) -> ControlOutput:
    """Khatib's potential field with PD on its gradient (see the module docstring).

    Parameters
    ----------
    inputs : ControlInput
        The robot's state, its target's motion and the other robots (discs of the repulsion).
    obstacles : Obstacles
        What the robot sees.
    khatib : KhatibGains
        ``k_p``, ``k_d``, ``eta``, ``rho_0``.
    gains : TSMGains
        The loop's settings the stops use (as for :func:`pd_controller`).
    halted : array_like of bool
        Stopped earlier in the run.
    defer_contact : bool
        As for :func:`~tsm_analysis.core.tsm.tsm_controller`.

    Returns
    -------
    ControlOutput
        The command and the diagnostics (``L = U``, ``grad_L = |grad U|``).
    """
    p, v, tp, tv, ta, ff = _states(*inputs[:5], gains)
    centres, cvel = np.asarray(inputs.mobile_centres, dtype=float), np.asarray(inputs.mobile_velocities, dtype=float)
    seen = ControlInput(p, v, tp, tv, ta, centres, cvel)
    d, w = p - tp, v - tv
    rep, rep_grad, gap = khatib_repulsion(p, centres, obstacles, khatib)
    grad = khatib.kp * d + rep_grad
    command = ff - grad - khatib.kd * w
    potential = 0.5 * khatib.kp * np.sum(d * d, axis=-1) + rep
    return command_output(
        command, potential, np.hypot(grad[..., 0], grad[..., 1]), gap, seen, obstacles, gains, halted, defer_contact
    )


__all__ = ["KhatibGains", "PDGains", "command_output", "khatib_controller", "khatib_repulsion", "pd_controller"]
