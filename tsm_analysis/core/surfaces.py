"""The sliding-surface family: the paper's TSM and the surfaces it cites.

Every polar surface drives the range to 0 along a curve ``r' = r'_s(r)``
and the bearing rate to ``beta_theta``; each law is derived the way the
paper derives eq. 4, so that ``S1' = -K sw(S1)`` where the surface allows
it. ``S1`` is reported, for every polar surface, as the velocity offset
from its curve, so the sliding band of a sampled loop (``2 K h``) means the
same for all of them:

``tsm`` (paper eq. 1, 4)
    ``S1 = r' + beta_r r^q`` with ``q = m/n``;
    ``u_r = -K sw(S1) - beta_r' r^q - beta_r q r^(q-1) r'``.
``fast-tsm`` (Yu and Man 2002, the paper's ref. [3])
    ``S1 = r' + alpha r + beta_r r^q``: the linear term ``alpha r``
    dominates far from the target, where ``r^q`` grows more slowly;
    ``u_r`` of ``tsm`` minus ``alpha r'``.
``linear`` (asymptotic sliding, the baseline the introduction contrasts)
    ``S1 = r' + beta_r r``: ``tsm`` with ``q = 1``; on the surface ``r``
    decays like ``exp(-beta_r t)`` and never reaches 0.
``ntsm`` (Feng, Yu and Man 2002, the paper's ref. [2])
    see :func:`ntsm_radial_control`: the same curve as ``tsm`` written
    without negative powers of ``r``.

The angular component is the paper's for all of them: ``S2 = theta' -
beta_theta``, ``u_theta = -K sw(S2) + beta_theta'``. The Cartesian
reconstruction of the authors' earlier method is
:func:`cartesian_surface_control`.
"""

from __future__ import annotations

from typing import NamedTuple, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tsm_analysis.core.polar import R_FLOOR, PolarState, polar_acceleration
from tsm_analysis.core.sliding import (
    SwitchingLaw,
    has_integrator,
    sliding_surface,
    super_twisting_switch,
    switching_function,
    tsm_control,
)

#: ``beta_r`` at or below which the NTSM has no direction towards the target
#: (its gain ``beta_r^(n/m)`` divides): the law is then the directionless one.
NTSM_BETA_FLOOR = 1e-6


def _switch_values(
    s1: NDArray,
    s2: NDArray,
    law: str,
    phi: ArrayLike,
    K: ArrayLike,
    switch: tuple[ArrayLike, ArrayLike] | None,
    twisting: tuple[ArrayLike, ArrayLike] | None,
    twisting_gain: ArrayLike,
) -> tuple[NDArray, NDArray]:
    # sw of both components: given, super-twisting's, or the static law's.
    if switch is not None:
        return np.asarray(switch[0], dtype=float), np.asarray(switch[1], dtype=float)
    if has_integrator(law):
        if twisting is None:
            raise ValueError("twisting: the super-twisting law needs its integrator states (z1, z2)")
        z1, z2 = twisting
        return super_twisting_switch(s1, z1, K, twisting_gain), super_twisting_switch(s2, z2, K, twisting_gain)
    return switching_function(s1, law, phi), switching_function(s2, law, phi)


def signed_power(x: ArrayLike, p: float) -> NDArray:
    """``sig(x)^p = |x|^p sgn(x)``, the odd power of a real number.

    Parameters
    ----------
    x : array_like
        Base.
    p : float
        Exponent, >= 0.

    Returns
    -------
    ndarray
        Same sign as `x`.
    """
    x = np.asarray(x, dtype=float)
    return np.sign(x) * np.abs(x) ** p


def ntsm_radial_control(
    r: ArrayLike,
    r_dot: ArrayLike,
    beta_r: ArrayLike,
    beta_r_dot: ArrayLike,
    K: ArrayLike = 1.0,
    m: int = 3,
    n: int = 5,
    law: SwitchingLaw = "sign",
    phi: ArrayLike = 0.0,
    *,
    switch: ArrayLike | None = None,
) -> tuple[NDArray, NDArray, NDArray]:
    """Radial component of the non-singular TSM (Feng, Yu and Man 2002) with the paper's ``beta_r``.

    Derivation. The paper's curve ``r' = -beta_r r^q`` (``q = m/n``) is, solved
    for ``r``, ``r = (-r')^(1/q) / b`` with ``b = beta_r^(1/q)``. Feng's
    non-singular surface is that relation with ``g = n/m = 1/q``::

        s = r + sig(r')^g / b

    and ``s' = r' + (g / b) |r'|^(g-1) r'' - (b' / b^2) sig(r')^g``. Their
    law cancels the first and last terms instead of dividing by
    ``|r'|^(g-1)``::

        u_r = -(b / g) sig(r')^(2-g) + (beta_r' / beta_r) r' - K sw(S1)

    (``b' / (g b) = beta_r' / beta_r``), which leaves
    ``s' = -(g K / b) |r'|^(g-1) sw(S1)``: ``s s' <= 0``, and ``r' = 0`` is
    not an attractor off the surface, since there ``r'' = -K sw``. No
    negative power of ``r`` appears, so the law is finite as ``r -> 0`` on
    the surface and off it; it needs ``1 < g < 2`` (``2m > n``) to be finite
    at ``r' = 0``. ``s`` has the sign of the TSM's ``S1 = r' + beta_r r^q``
    (``s > 0`` exactly where ``r' > -beta_r r^q``), so the switching acts on
    that ``S1``, in velocity units like the other surfaces.

    Where ``beta_r <= NTSM_BETA_FLOOR`` the direction does not point at the
    target and ``1 / b`` has no finite value: the law is then the directionless
    one the toolkit uses at a critical point of L, ``S1 = r'``,
    ``u_r = -K sw(r')`` (the limit of the surface as ``b -> 0``): the robot
    holds its range while ``u_theta`` turns it.

    Parameters
    ----------
    r, r_dot : array_like
        Range and range rate.
    beta_r, beta_r_dot : array_like
        Terminal sliding parameter and its rate.
    K : float or array_like
        Reaching gain.
    m, n : int
        Terminal exponent, ``n/m`` in ``(1, 2)``.
    law : {'sign', 'sat', 'tanh'}
        Switching function.
    phi : float or array_like
        Boundary-layer width.
    switch : array_like, optional
        ``sw(S1)`` given instead of evaluated (the ideal engine's equivalent value).

    Returns
    -------
    S1, s, u_r : ndarray
        The velocity offset from the curve, Feng's ``s`` (range units; ``r'``
        in the directionless case), and the radial control.
    """
    r = np.asarray(r, dtype=float)
    r_dot = np.asarray(r_dot, dtype=float)
    beta_r = np.asarray(beta_r, dtype=float)
    q, g = m / n, n / m
    directed = beta_r > NTSM_BETA_FLOOR
    beta = np.where(directed, beta_r, 1.0)
    b = beta**g
    s1 = np.where(directed, r_dot + beta * r**q, r_dot)
    s = np.where(directed, r + signed_power(r_dot, g) / b, r_dot)
    sw = switching_function(s1, law, phi) if switch is None else np.asarray(switch, dtype=float)
    K = np.asarray(K, dtype=float)
    equivalent = -(b / g) * signed_power(r_dot, 2.0 - g) + (np.asarray(beta_r_dot, dtype=float) / beta) * r_dot
    u_r = np.where(directed, equivalent, 0.0) - K * sw
    return s1, s, u_r


class SlidingParameters(NamedTuple):
    """The direction field's sliding parameters at a state, as a law reads them.

    :class:`~tsm_analysis.core.direction.Direction` has the same fields, so a
    field's output can be passed where this is asked for.

    Attributes
    ----------
    beta_r, beta_theta : array_like
        Terminal sliding and angular tracking parameters.
    beta_r_dot, beta_theta_dot : array_like
        Their time derivatives.
    """

    beta_r: ArrayLike
    beta_theta: ArrayLike = 0.0
    beta_r_dot: ArrayLike = 0.0
    beta_theta_dot: ArrayLike = 0.0


class SurfaceGains(Protocol):
    """What a surface's law reads of the gains (:class:`~tsm_analysis.core.tsm.TSMGains` has it all)."""

    K: float
    m: int
    n: int
    switching: str
    phi: float
    alpha: float
    twisting_gain: float


class SurfaceControl(NamedTuple):
    """One evaluation of a surface's law.

    Attributes
    ----------
    S1, S2 : ndarray
        The surface's two components (polar ``S1, S2``, or ``S_x, S_y`` of ``cartesian-tsm``).
    u_r, u_theta : ndarray
        The polar controls ``(r'', theta'')`` the law asks for.
    relative_acceleration : ndarray or None
        ``d''``, ``(..., 2)``, for a law written in Cartesian axes (the command is
        then ``d'' + t''``, held as it is); None for a polar law, whose command is
        :func:`~tsm_analysis.core.polar.cartesian_acceleration` of ``u_r, u_theta``.
    """

    S1: NDArray
    S2: NDArray
    u_r: NDArray
    u_theta: NDArray
    relative_acceleration: NDArray | None = None


def _terminal_polar_law(
    gains: SurfaceGains,
    polar: PolarState,
    beta: SlidingParameters,
    exponent: tuple[int, int],
    r_power: ArrayLike | None,
    alpha: ArrayLike | None,
    switch: tuple[ArrayLike, ArrayLike] | None,
    twisting: tuple[ArrayLike, ArrayLike] | None,
) -> SurfaceControl:
    # tsm, linear (exponent 1) and fast-tsm (plus alpha r): one derivation, paper eq. 4.
    r = np.asarray(polar.r, dtype=float)
    r_dot = np.asarray(polar.r_dot, dtype=float)
    s1, s2 = sliding_surface(r, r_dot, polar.theta_dot, beta.beta_r, beta.beta_theta, *exponent, r_power=r_power)
    if alpha is not None:
        s1 = s1 + np.asarray(alpha, dtype=float) * r
    if alpha is not None or has_integrator(gains.switching):
        switch = _switch_values(s1, s2, gains.switching, gains.phi, gains.K, switch, twisting, gains.twisting_gain)
    u_r, u_theta = tsm_control(r, r_dot, s1, s2, beta, gains, exponent=exponent, r_power=r_power, switch=switch)
    if alpha is not None:
        u_r = u_r - np.asarray(alpha, dtype=float) * r_dot
    return SurfaceControl(s1, s2, u_r, u_theta)


def tsm_surface_law(
    gains: SurfaceGains,
    polar: PolarState,
    beta: SlidingParameters,
    *,
    offset: tuple[ArrayLike, ArrayLike] | None = None,
    switch: tuple[ArrayLike, ArrayLike] | None = None,
    twisting: tuple[ArrayLike, ArrayLike] | None = None,
) -> SurfaceControl:
    """The paper's TSM (eqs. 1, 4): ``S1 = r' + beta_r r^(m/n)``, ``S2 = theta' - beta_theta``.

    Parameters
    ----------
    gains : SurfaceGains
        ``K``, ``m``, ``n``, ``switching`` (sign, sat, tanh, super-twisting), ``phi``, ``twisting_gain``.
    polar : PolarState
        The relative polar state (``r``, ``r_dot``, ``theta_dot`` are read; and
        ``e_r``, ``e_theta`` by the Cartesian law).
    beta : SlidingParameters
        The sliding parameters and their rates (a ``Direction`` will do).
    offset : tuple of array_like, optional
        ``d = p - t``, ``w = v - t'``: read by the Cartesian law only, so that every law is called alike.
    switch : tuple of array_like, optional
        ``sw(S1)``, ``sw(S2)`` given instead of evaluated (the ideal engine's equivalent values).
    twisting : tuple of array_like, optional
        The super-twisting integrators ``z1, z2`` (:func:`~tsm_analysis.core.sliding.super_twisting_switch`).

    Returns
    -------
    SurfaceControl
        With ``switching='sign'``: ``S1' = -K sgn(S1)``, ``S2' = -K sgn(S2)``.
    """
    r_power = np.asarray(polar.r, dtype=float) ** (gains.m / gains.n)
    return _terminal_polar_law(gains, polar, beta, (gains.m, gains.n), r_power, None, switch, twisting)


def fast_tsm_surface_law(
    gains: SurfaceGains,
    polar: PolarState,
    beta: SlidingParameters,
    *,
    offset: tuple[ArrayLike, ArrayLike] | None = None,
    switch: tuple[ArrayLike, ArrayLike] | None = None,
    twisting: tuple[ArrayLike, ArrayLike] | None = None,
) -> SurfaceControl:
    """The fast TSM (Yu and Man 2002): ``S1 = r' + alpha r + beta_r r^(m/n)``; ``u_r`` of the TSM minus ``alpha r'``.

    Parameters
    ----------
    gains : SurfaceGains
        As :func:`tsm_surface_law`, and ``alpha > 0``.
    polar : PolarState
        The relative polar state.
    beta : SlidingParameters
        The sliding parameters and their rates.
    offset, switch, twisting : tuple of array_like, optional
        As :func:`tsm_surface_law`.

    Returns
    -------
    SurfaceControl
        With ``switching='sign'``: ``S1' = -K sgn(S1)``, ``S2' = -K sgn(S2)``.
    """
    r_power = np.asarray(polar.r, dtype=float) ** (gains.m / gains.n)
    return _terminal_polar_law(gains, polar, beta, (gains.m, gains.n), r_power, gains.alpha, switch, twisting)


def linear_surface_law(
    gains: SurfaceGains,
    polar: PolarState,
    beta: SlidingParameters,
    *,
    offset: tuple[ArrayLike, ArrayLike] | None = None,
    switch: tuple[ArrayLike, ArrayLike] | None = None,
    twisting: tuple[ArrayLike, ArrayLike] | None = None,
) -> SurfaceControl:
    """Linear (asymptotic) sliding: ``S1 = r' + beta_r r``, the TSM with exponent 1.

    Parameters
    ----------
    gains : SurfaceGains
        As :func:`tsm_surface_law` (``m``, ``n`` unused).
    polar : PolarState
        The relative polar state.
    beta : SlidingParameters
        The sliding parameters and their rates.
    offset, switch, twisting : tuple of array_like, optional
        As :func:`tsm_surface_law`.

    Returns
    -------
    SurfaceControl
        With ``switching='sign'``: ``S1' = -K sgn(S1)``, ``S2' = -K sgn(S2)``.
    """
    return _terminal_polar_law(gains, polar, beta, (1, 1), polar.r, None, switch, twisting)


def ntsm_surface_law(
    gains: SurfaceGains,
    polar: PolarState,
    beta: SlidingParameters,
    *,
    offset: tuple[ArrayLike, ArrayLike] | None = None,
    switch: tuple[ArrayLike, ArrayLike] | None = None,
    twisting: tuple[ArrayLike, ArrayLike] | None = None,
) -> SurfaceControl:
    """The non-singular TSM: :func:`ntsm_radial_control` and the paper's angular component.

    Parameters
    ----------
    gains : SurfaceGains
        As :func:`tsm_surface_law`; ``switching`` not super-twisting.
    polar : PolarState
        The relative polar state.
    beta : SlidingParameters
        The sliding parameters and their rates.
    offset, switch : tuple of array_like, optional
        As :func:`tsm_surface_law`.
    twisting : None
        Not used: the NTSM has no super-twisting form.

    Returns
    -------
    SurfaceControl
        ``S2' = -K sgn(S2)``; the radial reaching speed depends on ``r'``.
    """
    law, phi = gains.switching, gains.phi
    if has_integrator(law):
        raise ValueError("law: super-twisting needs S' = u + ..., and the NTSM's s' is scaled by |r'|^(n/m - 1)")
    sw1 = None if switch is None else switch[0]
    s1, _, u_r = ntsm_radial_control(
        polar.r, polar.r_dot, beta.beta_r, beta.beta_r_dot, gains.K, gains.m, gains.n, law, phi, switch=sw1
    )
    s2 = np.asarray(polar.theta_dot, dtype=float) - np.asarray(beta.beta_theta, dtype=float)
    sw2 = switching_function(s2, law, phi) if switch is None else np.asarray(switch[1], dtype=float)
    u_theta = -np.asarray(gains.K, dtype=float) * sw2 + np.asarray(beta.beta_theta_dot, dtype=float)
    return SurfaceControl(s1, s2, u_r, u_theta)


def cartesian_surface_control(
    gains: SurfaceGains,
    relative_position: ArrayLike,
    relative_velocity: ArrayLike,
    beta: SlidingParameters,
    *,
    switch: tuple[ArrayLike, ArrayLike] | None = None,
    twisting: tuple[ArrayLike, ArrayLike] | None = None,
) -> tuple[NDArray, NDArray, NDArray]:
    """One terminal sliding mode per Cartesian axis: a reconstruction of the authors' earlier method.

    The paper (section 3) describes its ref. [5] only as "Cartesian-based
    modes" with "discontinuities that occurred if initial placement of the
    robots coincided with the target axes". This is a reconstruction from
    that description, not the published law: with ``d = p - t``,
    ``w = v - t'`` and ``J`` the quarter turn (``J d = r e_theta``), each
    axis ``j`` slides on::

        S_j = w_j + beta_r sig(d_j)^q - beta_theta (J d)_j

    the terminal attractor per axis plus the direction field's turning
    part, so ``beta_r, beta_theta`` come from the same gradient method as
    the paper's. The law that gives ``S_j' = -K sw(S_j)``::

        d''_j = -K sw(S_j) - beta_r' sig(d_j)^q - beta_r q |d_j|^(q-1) w_j
                + beta_theta' (J d)_j + beta_theta (J w)_j

    The term ``|d_j|^(q-1) w_j`` is singular wherever ``d_j = 0`` with
    ``w_j != 0``: on the target's axes, at any range. That is the
    discontinuity the paper reports; ``|d_j|`` is floored at ``R_FLOOR``
    so the law stays finite (and very large) there.

    Parameters
    ----------
    gains : SurfaceGains
        ``K``, ``m``, ``n``, ``switching`` (sign, sat, tanh, super-twisting), ``phi``, ``twisting_gain``.
    relative_position, relative_velocity : array_like
        ``d`` and ``w``, ``(..., 2)``.
    beta : SlidingParameters
        Sliding parameters and rates, ``(...)`` each.
    switch : tuple of array_like, optional
        ``sw(S_x)``, ``sw(S_y)`` given instead of evaluated.
    twisting : tuple of array_like, optional
        The super-twisting integrators of the two axes.

    Returns
    -------
    S_x, S_y, relative_acceleration : ndarray
        The two components and ``d''`` (add ``t''`` for the command), ``(..., 2)``.
    """
    d = np.asarray(relative_position, dtype=float)
    w = np.asarray(relative_velocity, dtype=float)
    q = gains.m / gains.n
    br = np.asarray(beta.beta_r, dtype=float)
    bt = np.asarray(beta.beta_theta, dtype=float)
    brd = np.asarray(beta.beta_r_dot, dtype=float)
    btd = np.asarray(beta.beta_theta_dot, dtype=float)
    K = np.asarray(gains.K, dtype=float)
    dx, dy, wx, wy = d[..., 0], d[..., 1], w[..., 0], w[..., 1]
    # J d = (-d_y, d_x), J w = (-w_y, w_x).
    sx = wx + br * signed_power(dx, q) + bt * dy
    sy = wy + br * signed_power(dy, q) - bt * dx
    swx, swy = _switch_values(sx, sy, gains.switching, gains.phi, K, switch, twisting, gains.twisting_gain)
    gx = np.maximum(np.abs(dx), R_FLOOR) ** (q - 1.0)
    gy = np.maximum(np.abs(dy), R_FLOOR) ** (q - 1.0)
    ax = -K * swx - brd * signed_power(dx, q) - br * q * gx * wx - btd * dy - bt * wy
    ay = -K * swy - brd * signed_power(dy, q) - br * q * gy * wy + btd * dx + bt * wx
    return sx, sy, np.stack([ax, ay], axis=-1)


def cartesian_surface_law(
    gains: SurfaceGains,
    polar: PolarState,
    beta: SlidingParameters,
    *,
    offset: tuple[ArrayLike, ArrayLike],
    switch: tuple[ArrayLike, ArrayLike] | None = None,
    twisting: tuple[ArrayLike, ArrayLike] | None = None,
) -> SurfaceControl:
    """:func:`cartesian_surface_control` as a surface law: its command is held as it is.

    Parameters
    ----------
    gains : SurfaceGains
        As :func:`cartesian_surface_control`.
    polar : PolarState
        The relative polar state, in which ``u_r, u_theta`` report the command.
    beta : SlidingParameters
        Sliding parameters and rates.
    offset : tuple of array_like
        ``d = p - t`` and ``w = v - t'``, ``(..., 2)`` each.
    switch, twisting : tuple of array_like, optional
        As :func:`cartesian_surface_control`.

    Returns
    -------
    SurfaceControl
        ``S_x, S_y``, the ``(r'', theta'')`` the command asks for, and ``d''``.
    """
    sx, sy, rel = cartesian_surface_control(gains, offset[0], offset[1], beta, switch=switch, twisting=twisting)
    u_r, u_theta = polar_acceleration(rel, polar)
    return SurfaceControl(sx, sy, u_r, u_theta, rel)


__all__ = [
    "NTSM_BETA_FLOOR",
    "SlidingParameters",
    "SurfaceControl",
    "SurfaceGains",
    "cartesian_surface_control",
    "cartesian_surface_law",
    "fast_tsm_surface_law",
    "linear_surface_law",
    "ntsm_radial_control",
    "ntsm_surface_law",
    "signed_power",
    "tsm_surface_law",
]
