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

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tsm_analysis.core.polar import R_FLOOR, polar_state
from tsm_analysis.core.sliding import (
    SwitchingLaw,
    sliding_surface,
    super_twisting_switch,
    switching_function,
    tsm_control,
)

#: Surface names, the paper's first.
SURFACES = ("tsm", "ntsm", "fast-tsm", "linear", "cartesian-tsm")
#: Surfaces whose components are the polar ``S1``, ``S2``.
POLAR_SURFACES = ("tsm", "ntsm", "fast-tsm", "linear")
#: Surfaces whose law needs ``2m > n`` to stay finite (``ntsm``: at ``r' = 0``;
#: the others: on the surface as ``r -> 0``).
NEEDS_2M_GT_N = ("tsm", "ntsm", "fast-tsm", "cartesian-tsm")
#: ``beta_r`` at or below which the NTSM has no direction towards the target
#: (its gain ``beta_r^(n/m)`` divides): the law is then the directionless one.
NTSM_BETA_FLOOR = 1e-6


def surface_exponent(surface: str, m: int, n: int) -> float:
    """The exponent ``q`` of the range in a surface's curve ``r' = -beta_r r^q``.

    Parameters
    ----------
    surface : str
        A name of :data:`SURFACES`.
    m, n : int
        Terminal exponent of the terminal surfaces.

    Returns
    -------
    float
        1 for ``linear``, ``m / n`` otherwise.
    """
    check_surface(surface)
    return 1.0 if surface == "linear" else m / n


def check_surface(surface: object) -> str:
    """Return `surface` if it names a surface of :data:`SURFACES`.

    Parameters
    ----------
    surface : object
        The name to check.

    Returns
    -------
    str
        `surface`.

    Raises
    ------
    ValueError
        Naming the argument and the choices.
    """
    if surface not in SURFACES:
        raise ValueError(f"surface: expected one of {SURFACES}, got {surface!r}")
    return surface  # type: ignore[return-value]


def curve_rate(
    surface: str, r: ArrayLike, beta_r: ArrayLike, m: int, n: int, alpha: ArrayLike = 1.0
) -> NDArray | float:
    """The range rate ``r'_s(r)`` on a polar surface's curve (``S1 = 0``), constant ``beta_r``.

    Parameters
    ----------
    surface : str
        A name of :data:`POLAR_SURFACES`.
    r : array_like
        Range.
    beta_r : array_like
        Terminal sliding parameter.
    m, n : int
        Terminal exponent.
    alpha : array_like
        Linear gain of ``fast-tsm``.

    Returns
    -------
    ndarray or float
        ``-beta_r r^q`` (``q`` of :func:`surface_exponent`), minus ``alpha r``
        for ``fast-tsm``.
    """
    # No asarray: a Python float's power can differ in the last bit from a numpy 0-d one.
    speed = beta_r * r ** surface_exponent(surface, m, n)
    if surface == "fast-tsm":
        speed = speed + alpha * r
    return -speed


def surface_state(
    surface: str,
    position: ArrayLike,
    velocity: ArrayLike,
    target_position: ArrayLike,
    target_velocity: ArrayLike,
    beta_r: ArrayLike,
    beta_theta: ArrayLike = 0.0,
    m: int = 3,
    n: int = 5,
    alpha: ArrayLike = 1.0,
) -> tuple[NDArray, NDArray]:
    """A surface's two components at a robot's Cartesian state, e.g. at ``t = 0``.

    The family's form of :func:`~tsm_analysis.core.sliding.sliding_state`:
    ``S1, S2`` of a polar surface, or ``S_x, S_y`` of ``cartesian-tsm``.

    Parameters
    ----------
    surface : str
        A name of :data:`SURFACES`.
    position, velocity, target_position, target_velocity : array_like
        Robot and target, ``(..., 2)``.
    beta_r, beta_theta : array_like
        Sliding parameters at that state.
    m, n : int
        Terminal exponent.
    alpha : array_like
        Linear gain of ``fast-tsm``.

    Returns
    -------
    S1, S2 : ndarray
        The components.
    """
    if check_surface(surface) == "cartesian-tsm":
        d = np.asarray(position, dtype=float) - np.asarray(target_position, dtype=float)
        w = np.asarray(velocity, dtype=float) - np.asarray(target_velocity, dtype=float)
        sx, sy, _ = cartesian_surface_control(d, w, beta_r, beta_theta, 0.0, 0.0, 1.0, m, n)
        return sx, sy
    polar = polar_state(position, velocity, target_position, target_velocity)
    s1, s2, _, _ = polar_surface_control(
        surface, polar.r, polar.r_dot, polar.theta_dot, beta_r, beta_theta, 0.0, 0.0, 1.0, m, n, alpha=alpha
    )
    return s1, s2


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
    if law == "super-twisting":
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


def polar_surface_control(
    surface: str,
    r: ArrayLike,
    r_dot: ArrayLike,
    theta_dot: ArrayLike,
    beta_r: ArrayLike,
    beta_theta: ArrayLike,
    beta_r_dot: ArrayLike,
    beta_theta_dot: ArrayLike,
    K: ArrayLike = 1.0,
    m: int = 3,
    n: int = 5,
    law: SwitchingLaw = "sign",
    phi: ArrayLike = 0.0,
    alpha: ArrayLike = 1.0,
    *,
    r_power: ArrayLike | None = None,
    switch: tuple[ArrayLike, ArrayLike] | None = None,
    twisting: tuple[ArrayLike, ArrayLike] | None = None,
    twisting_gain: ArrayLike = 1.5,
) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """Sliding components and polar controls of a polar surface.

    Parameters
    ----------
    surface : {'tsm', 'ntsm', 'fast-tsm', 'linear'}
        A name of :data:`POLAR_SURFACES` (see the module docstring).
    r, r_dot, theta_dot : array_like
        Relative polar state.
    beta_r, beta_theta, beta_r_dot, beta_theta_dot : array_like
        Sliding parameters and their rates.
    K : float or array_like
        Reaching gain.
    m, n : int
        Terminal exponent.
    law : {'sign', 'sat', 'tanh', 'super-twisting'}
        Switching function (super-twisting: not with ``ntsm``).
    phi : float or array_like
        Boundary-layer width.
    alpha : float or array_like
        Linear gain of ``fast-tsm``, > 0 (unused by the others).
    r_power : array_like, optional
        ``r^(m/n)`` when the caller has it (``tsm``, ``fast-tsm``).
    switch : tuple of array_like, optional
        ``sw(S1)``, ``sw(S2)`` given instead of evaluated.
    twisting : tuple of array_like, optional
        The super-twisting integrators ``z1, z2`` (``core.sliding.super_twisting_switch``).
    twisting_gain : float or array_like
        Gain of super-twisting's square-root term.

    Returns
    -------
    S1, S2, u_r, u_theta : ndarray
        With ``law='sign'``: ``S1' = -K sgn(S1)`` for ``tsm``, ``fast-tsm`` and
        ``linear``; ``S2' = -K sgn(S2)`` for all.
    """
    if surface not in POLAR_SURFACES:
        raise ValueError(f"surface: expected one of {POLAR_SURFACES}, got {surface!r}")
    r = np.asarray(r, dtype=float)
    r_dot = np.asarray(r_dot, dtype=float)
    if surface == "ntsm":
        if law == "super-twisting":
            raise ValueError("law: super-twisting needs S' = u + ..., and the NTSM's s' is scaled by |r'|^(n/m - 1)")
        sw1 = None if switch is None else switch[0]
        s1, _, u_r = ntsm_radial_control(r, r_dot, beta_r, beta_r_dot, K, m, n, law, phi, switch=sw1)
        s2 = np.asarray(theta_dot, dtype=float) - np.asarray(beta_theta, dtype=float)
        sw2 = switching_function(s2, law, phi) if switch is None else np.asarray(switch[1], dtype=float)
        u_theta = -np.asarray(K, dtype=float) * sw2 + np.asarray(beta_theta_dot, dtype=float)
        return s1, s2, u_r, u_theta
    mm, nn = (1, 1) if surface == "linear" else (m, n)
    rp = r_power if surface != "linear" else r
    s1, s2 = sliding_surface(r, r_dot, theta_dot, beta_r, beta_theta, mm, nn, r_power=rp)
    if surface == "fast-tsm":
        s1 = s1 + np.asarray(alpha, dtype=float) * r
    if surface == "fast-tsm" or law == "super-twisting":
        switch = _switch_values(s1, s2, law, phi, K, switch, twisting, twisting_gain)
        law = "sign"  # unused: the switch values are given
    u_r, u_theta = tsm_control(
        r, r_dot, s1, s2, beta_r, beta_r_dot, beta_theta_dot, K, mm, nn, law, phi, r_power=rp, switch=switch
    )
    if surface == "fast-tsm":
        u_r = u_r - np.asarray(alpha, dtype=float) * r_dot
    return s1, s2, u_r, u_theta


def cartesian_surface_control(
    relative_position: ArrayLike,
    relative_velocity: ArrayLike,
    beta_r: ArrayLike,
    beta_theta: ArrayLike,
    beta_r_dot: ArrayLike,
    beta_theta_dot: ArrayLike,
    K: ArrayLike = 1.0,
    m: int = 3,
    n: int = 5,
    law: SwitchingLaw = "sign",
    phi: ArrayLike = 0.0,
    *,
    switch: tuple[ArrayLike, ArrayLike] | None = None,
    twisting: tuple[ArrayLike, ArrayLike] | None = None,
    twisting_gain: ArrayLike = 1.5,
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
    relative_position, relative_velocity : array_like
        ``d`` and ``w``, ``(..., 2)``.
    beta_r, beta_theta, beta_r_dot, beta_theta_dot : array_like
        Sliding parameters and rates, ``(...)``.
    K : float or array_like
        Reaching gain.
    m, n : int
        Terminal exponent.
    law : {'sign', 'sat', 'tanh', 'super-twisting'}
        Switching function.
    phi : float or array_like
        Boundary-layer width.
    switch : tuple of array_like, optional
        ``sw(S_x)``, ``sw(S_y)`` given instead of evaluated.
    twisting : tuple of array_like, optional
        The super-twisting integrators of the two axes.
    twisting_gain : float or array_like
        Gain of super-twisting's square-root term.

    Returns
    -------
    S_x, S_y, relative_acceleration : ndarray
        The two components and ``d''`` (add ``t''`` for the command), ``(..., 2)``.
    """
    d = np.asarray(relative_position, dtype=float)
    w = np.asarray(relative_velocity, dtype=float)
    q = m / n
    br = np.asarray(beta_r, dtype=float)
    bt = np.asarray(beta_theta, dtype=float)
    brd = np.asarray(beta_r_dot, dtype=float)
    btd = np.asarray(beta_theta_dot, dtype=float)
    K = np.asarray(K, dtype=float)
    dx, dy, wx, wy = d[..., 0], d[..., 1], w[..., 0], w[..., 1]
    # J d = (-d_y, d_x), J w = (-w_y, w_x).
    sx = wx + br * signed_power(dx, q) + bt * dy
    sy = wy + br * signed_power(dy, q) - bt * dx
    swx, swy = _switch_values(sx, sy, law, phi, K, switch, twisting, twisting_gain)
    gx = np.maximum(np.abs(dx), R_FLOOR) ** (q - 1.0)
    gy = np.maximum(np.abs(dy), R_FLOOR) ** (q - 1.0)
    ax = -K * swx - brd * signed_power(dx, q) - br * q * gx * wx - btd * dy - bt * wy
    ay = -K * swy - brd * signed_power(dy, q) - br * q * gy * wy + btd * dx + bt * wx
    return sx, sy, np.stack([ax, ay], axis=-1)


__all__ = [
    "NEEDS_2M_GT_N",
    "NTSM_BETA_FLOOR",
    "POLAR_SURFACES",
    "SURFACES",
    "cartesian_surface_control",
    "check_surface",
    "curve_rate",
    "ntsm_radial_control",
    "polar_surface_control",
    "signed_power",
    "surface_exponent",
    "surface_state",
]
