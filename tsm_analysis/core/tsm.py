"""One evaluation of a robot's TSM controller: the whole law in one function.

This is the single source of truth for the control law: the python-control
controller block and the batch engine both call :func:`tsm_controller`.
Pipeline (docs/method.md sections 1, 2, 5): polar state -> direction field ``beta`` ->
sliding surface -> control law -> Cartesian acceleration with feed-forward.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

# A module, not its names: the registry imports core.surfaces, which core/__init__ reaches through this module.
import tsm_analysis.theory.family as family
from tsm_analysis.core.contact import NO_CONTACT, closest_approach, step_contact
from tsm_analysis.core.direction import DirectionField
from tsm_analysis.core.obstacles import CLEARANCE_FAR, Obstacles, nearest_clearance
from tsm_analysis.core.polar import cartesian_acceleration, norm2, polar_state, vec2
from tsm_analysis.core.sliding import has_integrator, super_twisting_rate, switching_function


@dataclass(frozen=True)
class TSMGains:
    """Gains and options of the TSM law.

    Parameters
    ----------
    K : float
        Reaching gain.
    m, n : int
        Terminal exponent ``m/n``.
    switching : {'sign', 'sat', 'tanh', 'super-twisting'}
        Switching function; ``super-twisting`` is Levant's second-order
        sliding mode, ``-K sgn(S)`` replaced by
        ``-twisting_gain |S|^(1/2) sgn(S) + z`` with ``z' = -K sgn(S)``
        (the controller then has the state ``z``, one per component).
    phi : float
        Boundary-layer width for ``sat`` and ``tanh``.
    feedforward : bool
        Add the target's acceleration to the command (docs/method.md section 1).
    hold_radius : float
        Range below which the polar law gives way to the hold law
        (:func:`~tsm_analysis.core.tsm.hold_acceleration`), because the polar frame is singular at
        ``r = 0``.
    sample_time : float
        The loop's sample time ``h`` (0 in continuous time). With ``h > 0``
        the polar controls are mapped to the Cartesian command held over
        the step (:func:`~tsm_analysis.core.polar.cartesian_acceleration`),
        the hold law also takes over where the coming step passes within
        the hold radius of the target, and the coming step is tested for
        contact along its path (:func:`~tsm_analysis.core.contact.step_contact`).
    divergence_limit : float
        Range or relative speed beyond which the robot counts as diverged:
        its command is zero and it halts (no number grows without bound).
    stop_radius : float
        Range below which a robot stops where it is for good (it has
        captured its target and does not go on tracking it; it stays an
        obstacle to the others): ``halt_at`` is :data:`~tsm_analysis.core.tsm.CAPTURED`. 0, the
        default, never stops: a captured robot keeps tracking.
    surface : {'tsm', 'ntsm', 'fast-tsm', 'linear', 'cartesian-tsm'}
        The sliding surface (:mod:`tsm_analysis.core.surfaces`); ``tsm`` is the paper's.
    alpha : float
        Linear gain of ``fast-tsm``, ``S1 = r' + alpha r + beta_r r^(m/n)``.
    twisting_gain : float
        Gain of super-twisting's square-root term.
    """

    K: float = 1.0
    m: int = 3
    n: int = 5
    switching: str = "sign"
    phi: float = 0.05
    feedforward: bool = True
    hold_radius: float = 1e-6
    sample_time: float = 0.0
    divergence_limit: float = 1e6
    stop_radius: float = 0.0
    surface: str = "tsm"
    alpha: float = 1.0
    twisting_gain: float = 1.5

    @property
    def exponent(self) -> float:
        """The exponent ``q`` of the surface's curve ``r' = -beta_r r^q`` (1 for ``linear``)."""
        return family.surface_entry(self.surface).exponent(self.m, self.n)


#: ``halt_at`` of a robot that diverged: it stops where it is.
DIVERGED = -1.0
#: ``halt_at`` of a robot that captured its target with a ``stop_radius``: it stops where it is.
CAPTURED = -2.0


class ControlInput(NamedTuple):
    """What a robot's controller reads at a sample: its own state, its target's motion and the other robots.

    Every law of the toolkit takes one (:func:`tsm_controller`,
    ``core.baselines.pd_controller``, ``core.baselines.khatib_controller``).

    Attributes
    ----------
    position, velocity : array_like
        The robot's state, ``(..., 2)``.
    target_position, target_velocity, target_acceleration : array_like
        The target's motion (true or estimated), ``(..., 2)``.
    mobile_centres, mobile_velocities : array_like
        The other robots, ``(..., nm, 2)``.
    """

    position: ArrayLike
    velocity: ArrayLike
    target_position: ArrayLike
    target_velocity: ArrayLike
    target_acceleration: ArrayLike
    mobile_centres: ArrayLike
    mobile_velocities: ArrayLike


class ControlOutput(NamedTuple):
    """What the controller computes in one evaluation (all ``(...)`` unless noted).

    Attributes
    ----------
    acceleration : ndarray
        Cartesian command, ``(..., 2)``; zero once in contact with an obstacle.
    r, S1, S2, u_r, u_theta, beta_r, beta_theta : ndarray
        Range, sliding components, polar controls and sliding parameters.
    L, grad_L : ndarray
        The potential ``L`` and ``|grad L|`` at the robot (from the direction field).
    clearance : ndarray
        Smallest clearance to an obstacle (``CLEARANCE_FAR`` with none).
    halt_at : ndarray
        Where the robot stops during the coming step: the fraction ``s`` in
        ``[0, 1]`` of the step at which its path touches an obstacle (0 in
        contact now, or halted already), :data:`~tsm_analysis.core.tsm.DIVERGED` when it diverged,
        :data:`~tsm_analysis.core.tsm.CAPTURED` when it stops at its target (``stop_radius``),
        :data:`~tsm_analysis.core.contact.NO_CONTACT` when it goes on.
    twisting_rate : ndarray or None
        ``(..., 2)``: the rate ``z'`` of the super-twisting integrators
        (``-K sgn(S_j)``, 0 while the hold law acts or the robot is
        stopped); None for the static switching laws.
    """

    acceleration: NDArray
    r: NDArray
    S1: NDArray
    S2: NDArray
    u_r: NDArray
    u_theta: NDArray
    beta_r: NDArray
    beta_theta: NDArray
    L: NDArray
    grad_L: NDArray
    clearance: NDArray
    halt_at: NDArray
    twisting_rate: NDArray | None = None


def hold_acceleration(
    relative_position: ArrayLike,
    relative_velocity: ArrayLike,
    beta_r: ArrayLike,
    gains: TSMGains,
) -> NDArray:
    """Relative acceleration that holds a captured robot on its moving target.

    Near the target the polar frame degenerates (``theta'`` and the Coriolis
    terms divide by ``r``), so each Cartesian axis ``j`` slides on the surface
    ``s_j = w_j + c d_j`` whose closing speed matches the terminal surface at
    the current range, ``c = |beta_r| max(r, hold_radius)^(m/n - 1)``::

        d''_j = -c w_j - K sw(s_j)

    With ``c`` frozen over a step, ``s_j' = -K sw(s_j)`` up to ``c' d_j``,
    which vanishes like ``r^((2m-n)/n)`` for ``2m > n``; ``d -> 0`` again and
    the law is finite at ``r = 0``.

    Parameters
    ----------
    relative_position, relative_velocity : array_like
        ``d = p - t`` and ``w = v - t'``, ``(..., 2)``.
    beta_r : array_like
        Current terminal sliding parameter (its magnitude sets ``c``).
    gains : TSMGains
        Gains of the law.

    Returns
    -------
    ndarray
        ``d''`` (add ``t''`` for the command), ``(..., 2)``.
    """
    d = np.asarray(relative_position, dtype=float)
    w = np.asarray(relative_velocity, dtype=float)
    dx, dy, wx, wy = d[..., 0], d[..., 1], w[..., 0], w[..., 1]
    # The power of an array, not of a Python float: numpy's array power can
    # differ in the last bit, and the batch engine passes hold_radius as one.
    hold = np.asarray(gains.hold_radius, dtype=float)
    r = np.maximum(norm2(dx, dy), hold)
    c = np.maximum(np.abs(np.asarray(beta_r, dtype=float)), 1e-3) * r ** (gains.exponent - 1.0)
    # K and phi may be arrays over the leading axes (the batch engine's (N, R)
    # arrays): per component they broadcast like c.
    K = np.asarray(gains.K, dtype=float)
    phi = np.asarray(gains.phi, dtype=float)
    # The hold law is static: super-twisting's integrators rest while it acts.
    law = "sign" if has_integrator(gains.switching) else gains.switching
    ax = -c * wx - K * switching_function(wx + c * dx, law, phi)
    ay = -c * wy - K * switching_function(wy + c * dy, law, phi)
    return vec2(ax, ay)


def tsm_controller(
    inputs: ControlInput,
    field: DirectionField,
    obstacles: Obstacles,
    gains: TSMGains,
    *,
    halted: ArrayLike = False,
    switch: tuple[ArrayLike, ArrayLike] | None = None,
    twisting: tuple[ArrayLike, ArrayLike] | None = None,
    defer_contact: bool = False,
) -> ControlOutput:
    """Evaluate the TSM controller of one robot (or a batch).

    Parameters
    ----------
    inputs : ControlInput
        The robot's state, its target's motion (true or estimated) and the other robots.
    field : DirectionField
        Source of ``beta_r, beta_theta`` and their rates.
    obstacles : Obstacles
        The obstacles, for the clearance when the field does not report it
        (``Direction.clearance``; the built-in fields report it from the
        obstacles they were built on, the same set).
    gains : TSMGains
        Gains of the law.
    halted : array_like of bool, optional
        ``(...)``: the robot has stopped (a collision or a divergence earlier
        in the run); its command is then zero.
    switch : tuple of array_like, optional
        ``sw(S1)``, ``sw(S2)`` given instead of evaluated (see
        :func:`~tsm_analysis.core.sliding.tsm_control`).
    twisting : tuple of array_like, optional
        The super-twisting integrators ``z1, z2``, ``(...)`` each (required
        with ``gains.switching = 'super-twisting'``).
    defer_contact : bool, optional
        Leave the contact test along the coming step to
        :func:`~tsm_analysis.core.tsm.with_others_steps`, which the caller then applies: ``halt_at``
        is :data:`~tsm_analysis.core.contact.NO_CONTACT` wherever the robot
        moves on. The final ``halt_at`` is the same (a step touches at
        ``s = 0`` only where the robot is in contact now, whatever the
        others' steps), and one contact test per step is saved.

    Returns
    -------
    ControlOutput
        The command and every diagnostic.

    Notes
    -----
    Defined outcomes of the singular cases (docs/method.md section 10):
    below ``gains.hold_radius``, or where the coming step passes within it of
    the target, the hold law of :func:`~tsm_analysis.core.tsm.hold_acceleration` replaces the polar
    law, so a captured robot keeps tracking its moving target with finite
    commands (there ``u_r`` reports the radial part of the hold command and
    ``u_theta`` is 0); at a critical point of ``L`` the direction is zero
    (``core.direction``); in contact with an obstacle (clearance ``<= 0``),
    halted, or diverged (range or relative speed above
    ``gains.divergence_limit``, or not finite) the command is zero and
    ``halt_at`` tells the plant to stop.
    """
    # Absurd inputs overflow; the outcome is handled below (diverged), not warned about.
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        return _tsm_controller(inputs, field, obstacles, gains, halted, switch, twisting, defer_contact)


def _tsm_controller(inputs, field, obstacles, gains, halted, switch, twisting, defer_contact) -> ControlOutput:
    position, velocity, target_position, target_velocity, target_acceleration, mobile_centres, mobile_velocities = (
        inputs
    )
    p = np.asarray(position, dtype=float)
    v = np.asarray(velocity, dtype=float)
    tp = np.asarray(target_position, dtype=float)
    tv = np.asarray(target_velocity, dtype=float)
    centres = np.asarray(mobile_centres, dtype=float)
    cvel = np.asarray(mobile_velocities, dtype=float)
    polar = polar_state(p, v, tp, tv)
    direction = field(polar, p, v, tp, tv, centres, cvel)
    h = gains.sample_time
    ff = np.asarray(target_acceleration, dtype=float) if gains.feedforward else 0.0
    d, w = p - tp, v - tv
    law = family.surface_entry(gains.surface).law(
        gains, polar, direction, offset=(d, w), switch=switch, twisting=twisting
    )
    s1, s2, u_r, u_theta = law.S1, law.S2, law.u_r, law.u_theta
    if law.relative_acceleration is None:
        polar_accel = cartesian_acceleration(u_r, u_theta, polar, ff, h)
    else:
        # A Cartesian command is held as it is; u_r, u_theta report the (r'', theta'') it asks for.
        polar_accel = law.relative_acceleration + ff
    held = polar.r < gains.hold_radius
    if h:
        # The polar frame is singular at the target: hold where this step passes through it.
        held = held | (closest_approach(d, h * w) < gains.hold_radius)
    hold_rel = hold_acceleration(d, w, direction.beta_r, gains)
    hx, hy = hold_rel[..., 0], hold_rel[..., 1]
    u_r = np.where(held, hx * polar.e_r[..., 0] + hy * polar.e_r[..., 1], u_r)
    u_theta = np.where(held, 0.0, u_theta)
    # The built-in fields report the clearance they computed from the same
    # obstacles; only a field that does not is followed by a second pass.
    gap = direction.clearance if direction.clearance is not None else nearest_clearance(p, centres, obstacles)
    lx = np.where(held, hx + (ff[..., 0] if gains.feedforward else 0.0), polar_accel[..., 0])
    ly = np.where(held, hy + (ff[..., 1] if gains.feedforward else 0.0), polar_accel[..., 1])
    diagnostics = (polar.r, s1, s2, u_r, u_theta, direction.beta_r, direction.beta_theta, direction.L, direction.grad_L)
    seen = ControlInput(p, v, tp, tv, target_acceleration, centres, cvel)
    accel, diagnostics, gap, halt_at, stopped = halt_outcome(
        lx, ly, diagnostics, gap, seen, obstacles, halted, gains, defer_contact
    )
    rate = None
    if has_integrator(gains.switching):
        resting = held | stopped
        K = np.asarray(gains.K, dtype=float)
        rate = vec2(
            np.where(resting, 0.0, super_twisting_rate(diagnostics[1], K)),
            np.where(resting, 0.0, super_twisting_rate(diagnostics[2], K)),
        )
    return ControlOutput(accel, *diagnostics, gap, halt_at, rate)


def halt_outcome(
    ax: NDArray,
    ay: NDArray,
    diagnostics: tuple[NDArray, ...],
    gap: NDArray,
    inputs: ControlInput,
    obstacles: Obstacles,
    halted: ArrayLike,
    gains: TSMGains,
    defer_contact: bool = False,
) -> tuple[NDArray, tuple[NDArray, ...], NDArray, NDArray, NDArray]:
    """What any law's command becomes at a stop, a divergence, a capture or a contact along the step.

    The part of :func:`tsm_controller` after the law proper, which every
    method of the toolkit shares (:mod:`tsm_analysis.core.baselines`).

    Parameters
    ----------
    ax, ay : ndarray
        The law's command, ``(...)`` each.
    diagnostics : tuple of ndarray
        ``r, S1, S2, u_r, u_theta, beta_r, beta_theta, L, grad_L`` (the
        :class:`ControlOutput` fields between the command and the clearance).
    gap : ndarray
        The smallest clearance.
    inputs : ControlInput
        What the law read, as arrays (the target's acceleration is not used).
    obstacles : Obstacles
        What the robot sees.
    halted : array_like of bool
        Stopped earlier in the run.
    gains : TSMGains
        ``sample_time``, ``divergence_limit``, ``stop_radius`` (the rest unused).
    defer_contact : bool
        As for :func:`tsm_controller`.

    Returns
    -------
    acceleration : ndarray
        ``(..., 2)``, zero where the robot stops.
    diagnostics : tuple of ndarray
        Finite stand-ins (0) where the law overflowed.
    gap : ndarray
        ``CLEARANCE_FAR`` where the law overflowed.
    halt_at : ndarray
        As :class:`ControlOutput` defines it.
    stopped : ndarray of bool
        Where the command is zero.
    """
    p, v, tv = inputs.position, inputs.velocity, inputs.target_velocity
    mobile_centres, mobile_velocities = inputs.mobile_centres, inputs.mobile_velocities
    w = v - tv
    r = diagnostics[0]
    h = gains.sample_time
    limit = gains.divergence_limit
    d = diagnostics
    # One sum is non-finite wherever any term is: the law overflowed (absurd inputs).
    overflow = ~np.isfinite(ax + ay + d[1] + d[2] + d[3] + d[4] + d[7] + d[8] + gap)
    # Written so that NaN counts as diverged too.
    diverged = ~((r <= limit) & (norm2(w[..., 0], w[..., 1]) <= limit)) | overflow
    already = np.asarray(halted, dtype=bool)
    # Stopping at capture is the robot's own choice: contact and divergence take precedence.
    captured = (r < gains.stop_radius) & ~already & (gap > 0.0)
    stopped = already | diverged | ~(gap > 0.0) | captured
    # Zero command when stopped; per component (a per-robot mask over a
    # length-2 axis is numpy's slowest broadcast).
    accel = vec2(np.where(stopped, 0.0, ax), np.where(stopped, 0.0, ay))
    if h and defer_contact:
        contact = NO_CONTACT
    elif h:
        step = h * v + (0.5 * h * h) * accel
        # The others taken to keep their velocity; with_others_steps refines it.
        contact = step_contact(p, step, mobile_centres, h * mobile_velocities, obstacles)
    else:
        contact = np.where(gap > 0.0, NO_CONTACT, 0.0)
    halt_at = np.where(diverged, DIVERGED, np.where(captured, CAPTURED, np.where(stopped, 0.0, contact)))
    if np.any(overflow):
        # Finite stand-ins where the law overflowed: python-control cannot settle a
        # NaN output, and the metrics stop before a diverged sample anyway.
        d = tuple(np.where(overflow, 0.0, x) for x in d)
        gap = np.where(overflow, CLEARANCE_FAR, gap)
    return accel, d, gap, halt_at, stopped


def with_others_steps(
    out: ControlOutput,
    position: ArrayLike,
    velocity: ArrayLike,
    mobile_centres: ArrayLike,
    mobile_velocities: ArrayLike,
    mobile_accelerations: ArrayLike,
    obstacles: Obstacles,
    gains: TSMGains,
) -> ControlOutput:
    """The controller's output with its contact test redone along the other robots' true steps.

    :func:`tsm_controller` tests the coming step against the other robots as
    if they kept their velocity; once every robot's command is known, this
    redoes the test with their steps ``h c' + h^2 c'' / 2``. A robot already
    stopping (``halt_at <= 0``) keeps its verdict.

    Parameters
    ----------
    out : ControlOutput
        From :func:`tsm_controller`.
    position, velocity : array_like
        The robot's state, ``(..., 2)``.
    mobile_centres, mobile_velocities, mobile_accelerations : array_like
        The other robots' states and commands, ``(..., nm, 2)``.
    obstacles : Obstacles
        What the robot sees.
    gains : TSMGains
        Gains of the law (``sample_time`` 0: nothing to redo).

    Returns
    -------
    ControlOutput
        `out` with ``halt_at`` refined.
    """
    h = gains.sample_time
    if not h or not obstacles.n_mobile:
        return out
    v = np.asarray(velocity, dtype=float)
    step = h * v + (0.5 * h * h) * out.acceleration
    steps = h * np.asarray(mobile_velocities, dtype=float) + (0.5 * h * h) * np.asarray(
        mobile_accelerations, dtype=float
    )
    contact = step_contact(position, step, mobile_centres, steps, obstacles)
    return out._replace(halt_at=np.where(out.halt_at <= 0.0, out.halt_at, contact))
