"""Terminal sliding surface and the TSM control law (paper section 3).

Notation of the paper (eqs. 1-5)::

    S1 = r' + beta_r r^(m/n)          terminal sliding component
    S2 = theta' - beta_theta          angular tracking component
    S  = (S1^2 + S2^2) / 2            sliding Liapunov function

    u_r     = -K sw(S1) - beta_r' r^(m/n) - beta_r (m/n) r^((m-n)/n) r'
    u_theta = -K sw(S2) + beta_theta'

The extracted text prints ``- beta_theta`` in ``u_theta``; ``S2' = u_theta -
beta_theta'`` shows the term is ``+ beta_theta'`` (docs/method.md section 9).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tsm_analysis.core.polar import R_FLOOR, polar_state

SwitchingLaw = Literal["sign", "sat", "tanh"]


def _sign(s: NDArray, phi: ArrayLike) -> NDArray:
    return np.sign(s)


def _sat(s: NDArray, phi: ArrayLike) -> NDArray:
    return np.clip(s / phi, -1.0, 1.0)


def _tanh(s: NDArray, phi: ArrayLike) -> NDArray:
    return np.tanh(s / phi)


@dataclass(frozen=True)
class Switching:
    """One switching law: what replaces ``sgn(S)`` in the reaching term, and what it needs.

    Parameters
    ----------
    name : str
        The name a scene gives as ``controller.switching``.
    function : callable or None
        ``function(s, phi)`` with values in ``[-1, 1]``; None for a law with a
        state of its own (super-twisting: :func:`super_twisting_switch`).
    boundary_layer : bool
        It reads the boundary-layer width ``phi`` and is continuous in ``S``
        (the continuous mode needs one; a sampled loop's band is at least ``phi``).
    integrator : bool
        The controller carries its integrator ``z`` (one per component).
    code : int
        The compiled step's branch for it (``tsm_analysis.kernels``).
    """

    name: str
    function: Callable[[NDArray, ArrayLike], NDArray] | None
    boundary_layer: bool
    integrator: bool
    code: int


#: Every ``controller.switching`` by name: the static laws, and Levant's
#: super-twisting (second-order sliding mode), whose controller carries an integrator state.
SWITCHING: dict[str, Switching] = {
    e.name: e
    for e in (
        Switching("sign", _sign, boundary_layer=False, integrator=False, code=0),
        Switching("sat", _sat, boundary_layer=True, integrator=False, code=1),
        Switching("tanh", _tanh, boundary_layer=True, integrator=False, code=2),
        Switching("super-twisting", None, boundary_layer=False, integrator=True, code=3),
    )
}

#: The static switching laws by name: ``law(s, phi)`` with values in ``[-1, 1]``.
SWITCHING_LAWS: dict[str, Callable[[NDArray, ArrayLike], NDArray]] = {
    name: e.function for name, e in SWITCHING.items() if e.function is not None
}

#: Every ``controller.switching`` name.
SWITCHING_CHOICES = tuple(SWITCHING)


def has_integrator(switching: str) -> bool:
    """Whether a switching law carries an integrator state in the controller.

    Parameters
    ----------
    switching : str
        A name of :data:`SWITCHING` (another name has none).

    Returns
    -------
    bool
        True for super-twisting.
    """
    entry = SWITCHING.get(switching)
    return entry is not None and entry.integrator


def super_twisting_switch(s: ArrayLike, integral: ArrayLike, K: ArrayLike, gain: ArrayLike) -> NDArray:
    """The switching value that makes ``-K sw`` Levant's super-twisting term.

    Super-twisting replaces ``-K sgn(S)`` by ``-gain |S|^(1/2) sgn(S) + z`` with
    the integrator ``z' = -K sgn(S)`` (:func:`super_twisting_rate`): the
    command is continuous, and ``S`` and ``S'`` reach 0 in finite time where
    the law's other terms cancel the rest of ``S'`` (Levant 1993). So
    ``sw = (gain |S|^(1/2) sgn(S) - z) / K``.

    Parameters
    ----------
    s : array_like
        Sliding variable.
    integral : array_like
        The integrator's state ``z``.
    K : array_like
        Gain of the integrator, > 0.
    gain : array_like
        Gain of the square-root term, > 0.

    Returns
    -------
    ndarray
        ``sw``, not bounded by 1.
    """
    s = np.asarray(s, dtype=float)
    K = np.asarray(K, dtype=float)
    return (np.asarray(gain, dtype=float) * np.sqrt(np.abs(s)) * np.sign(s) - np.asarray(integral, dtype=float)) / K


def super_twisting_rate(s: ArrayLike, K: ArrayLike) -> NDArray:
    """The super-twisting integrator's rate, ``z' = -K sgn(S)``.

    Parameters
    ----------
    s : array_like
        Sliding variable.
    K : array_like
        Gain of the integrator.

    Returns
    -------
    ndarray
        ``-K sgn(S)``.
    """
    return -np.asarray(K, dtype=float) * np.sign(np.asarray(s, dtype=float))


def switching_function(s: ArrayLike, law: SwitchingLaw = "sign", phi: ArrayLike = 0.0) -> NDArray:
    """The switching function that replaces ``sgn`` in the reaching law.

    Parameters
    ----------
    s : array_like
        Sliding variable.
    law : {'sign', 'sat', 'tanh'}
        A name of :data:`~tsm_analysis.core.sliding.SWITCHING_LAWS`. ``sign``: ``sgn(s)``; ``sat``:
        ``clip(s / phi, -1, 1)`` (boundary layer of half-width `phi`);
        ``tanh``: ``tanh(s / phi)``.
    phi : float or array_like
        Boundary-layer width, used by ``sat`` and ``tanh`` (must be > 0 there).

    Returns
    -------
    ndarray
        Values in ``[-1, 1]``.
    """
    try:
        rule = SWITCHING_LAWS[law]
    except KeyError:
        raise ValueError(f"law: expected one of {tuple(SWITCHING_LAWS)}, got {law!r}") from None
    return rule(np.asarray(s, dtype=float), phi)


def sliding_surface(
    r: ArrayLike,
    r_dot: ArrayLike,
    theta_dot: ArrayLike,
    beta_r: ArrayLike,
    beta_theta: ArrayLike,
    m: int = 3,
    n: int = 5,
    *,
    r_power: ArrayLike | None = None,
) -> tuple[NDArray, NDArray]:
    """Sliding components ``S1 = r' + beta_r r^(m/n)``, ``S2 = theta' - beta_theta``.

    Parameters
    ----------
    r, r_dot, theta_dot : array_like
        Relative polar state.
    beta_r, beta_theta : array_like
        Terminal sliding and angular tracking parameters.
    m, n : int
        Exponent ``m/n`` of the terminal attractor, ``n > m >= 1``.
    r_power : array_like, optional
        ``r^(m/n)``, when the caller has computed it already (the controller
        computes it once for this and :func:`tsm_control`).

    Returns
    -------
    S1, S2 : ndarray
        The terminal sliding and angular tracking components.
    """
    r = np.asarray(r, dtype=float)
    rp = r ** (m / n) if r_power is None else np.asarray(r_power, dtype=float)
    s1 = np.asarray(r_dot, dtype=float) + np.asarray(beta_r, dtype=float) * rp
    s2 = np.asarray(theta_dot, dtype=float) - np.asarray(beta_theta, dtype=float)
    return s1, s2


def sliding_state(
    position: ArrayLike,
    velocity: ArrayLike,
    target_position: ArrayLike,
    target_velocity: ArrayLike,
    beta_r: ArrayLike,
    beta_theta: ArrayLike = 0.0,
    m: int = 3,
    n: int = 5,
) -> tuple[NDArray, NDArray]:
    """``S1``, ``S2`` of a robot's Cartesian state, e.g. at ``t = 0``.

    :func:`~tsm_analysis.core.polar.polar_state` then :func:`sliding_surface`:
    ``S1 = w . e_r + beta_r r^(m/n)``, ``S2 = (w . e_theta) / r - beta_theta``
    with ``w = v - t'``.

    Parameters
    ----------
    position, velocity, target_position, target_velocity : array_like
        Robot and target, ``(..., 2)``.
    beta_r, beta_theta : array_like
        Sliding parameters at that state.
    m, n : int
        Terminal exponent.

    Returns
    -------
    S1, S2 : ndarray
        The sliding components.
    """
    polar = polar_state(position, velocity, target_position, target_velocity)
    return sliding_surface(polar.r, polar.r_dot, polar.theta_dot, beta_r, beta_theta, m, n)


def sliding_lyapunov(s1: ArrayLike, s2: ArrayLike) -> NDArray:
    """Sliding Liapunov function ``S = (S1^2 + S2^2) / 2`` (paper eq. 2).

    Parameters
    ----------
    s1, s2 : array_like
        Sliding components from :func:`sliding_surface`.

    Returns
    -------
    ndarray
        ``S >= 0``; zero exactly in tracking mode.
    """
    s1 = np.asarray(s1, dtype=float)
    s2 = np.asarray(s2, dtype=float)
    return 0.5 * (s1**2 + s2**2)


class SlidingRates(Protocol):
    """What :func:`tsm_control` reads of the direction field's output."""

    beta_r: ArrayLike
    beta_r_dot: ArrayLike
    beta_theta_dot: ArrayLike


class LawGains(Protocol):
    """What :func:`tsm_control` reads of the gains (``core.tsm.TSMGains`` has it all)."""

    K: float
    m: int
    n: int
    switching: str
    phi: float


def tsm_control(
    r: ArrayLike,
    r_dot: ArrayLike,
    s1: ArrayLike,
    s2: ArrayLike,
    beta: SlidingRates,
    gains: LawGains,
    *,
    exponent: tuple[int, int] | None = None,
    r_power: ArrayLike | None = None,
    switch: tuple[ArrayLike, ArrayLike] | None = None,
) -> tuple[NDArray, NDArray]:
    """The terminal sliding mode control law (paper eq. 4).

    Parameters
    ----------
    r, r_dot : array_like
        Range and range rate to the target.
    s1, s2 : array_like
        Sliding components.
    beta : SlidingRates
        ``beta_r`` and the rates ``beta_r_dot``, ``beta_theta_dot`` (a
        ``core.direction.Direction`` or ``core.surfaces.SlidingParameters``).
    gains : LawGains
        ``K > 0``, the terminal exponent ``m/n``, the switching function
        ``switching`` (:func:`switching_function`) and its boundary layer ``phi``.
    exponent : tuple of int, optional
        ``(m, n)`` in place of the gains' (linear sliding uses ``(1, 1)``).
    r_power : array_like, optional
        ``r^(m/n)``, when the caller has computed it already.
    switch : tuple of array_like, optional
        The values of ``sw(S1)``, ``sw(S2)`` to use instead of evaluating the
        switching function: the ideal engine passes a component's sign while
        it reaches and its equivalent value while it slides (Filippov).

    Returns
    -------
    u_r, u_theta : ndarray
        Radial and angular relative accelerations. With ``switching='sign'``,
        ``S1' = -K sgn(S1)`` and ``S2' = -K sgn(S2)``.

    Notes
    -----
    The term ``beta_r (m/n) r^((m-n)/n) r'`` is singular at ``r = 0``; it is
    evaluated with ``r`` floored at ``R_FLOOR`` so that the law stays finite.
    On the sliding surface it behaves like ``r^((2m-n)/n)`` (bounded only for
    ``2m >= n``); off the surface it grows like ``r^((m-n)/n)`` whatever
    ``m, n`` (docs/method.md section 3).
    """
    m, n = (gains.m, gains.n) if exponent is None else exponent
    K, law, phi = gains.K, gains.switching, gains.phi
    beta_r_dot, beta_theta_dot = beta.beta_r_dot, beta.beta_theta_dot
    r = np.asarray(r, dtype=float)
    beta_r = np.asarray(beta.beta_r, dtype=float)
    r_safe = np.maximum(r, R_FLOOR)
    rp = r ** (m / n) if r_power is None else np.asarray(r_power, dtype=float)
    sw1, sw2 = (switching_function(s1, law, phi), switching_function(s2, law, phi)) if switch is None else switch
    u_r = (
        -K * sw1
        - np.asarray(beta_r_dot, dtype=float) * rp
        - beta_r * (m / n) * r_safe ** ((m - n) / n) * np.asarray(r_dot, dtype=float)
    )
    u_theta = -K * np.asarray(sw2, dtype=float) + np.asarray(beta_theta_dot, dtype=float)
    return u_r, u_theta
