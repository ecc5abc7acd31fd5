"""Closed forms of the sliding surfaces of ``tsm_analysis.core.surfaces``, one function per result.

Each surface's entry in :data:`tsm_analysis.theory.family.SURFACE_FAMILY`
names the forms that hold for it; the functions keyed by a surface's name
(``surface_convergence_time`` and the rest) are there.

* :func:`fast_tsm_convergence_time`, :func:`linear_convergence_time`,
  :func:`cartesian_convergence_time`: time to slide to a capture radius with
  ``beta_r`` constant (the TSM's and the NTSM's: ``theory.terminal.convergence_time``).
* :func:`ntsm_reaching_time_bound`: the NTSM's reaching time while ``|r'|`` is
  bounded below (its reaching speed depends on ``r'``).
* :func:`terminal_singularity_exponent`, :func:`ntsm_singularity_exponent`,
  :func:`linear_singularity_exponent`: how ``sup |u_r|`` scales with ``r`` as
  ``r -> 0``, on the surface and off it.
* :func:`super_twisting_gains_suffice`: Levant's sufficient condition on the
  super-twisting gains.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import brentq

from tsm_analysis.theory.terminal import (
    _check_exponents,
    _check_positive,
    _scalar_or_array,
)


def fast_tsm_convergence_time(
    r0: ArrayLike, beta_r: ArrayLike = 1.0, m: int = 3, n: int = 5, eps: ArrayLike = 0.0, alpha: ArrayLike = 1.0
) -> float | np.ndarray:
    """Time to slide from `r0` to `eps` on the fast TSM's curve ``r' = -alpha r - beta_r r^(m/n)``.

    With ``k = (n - m) / n``, ``y = r^k`` obeys ``y' = -k (alpha y + beta_r)``, so the time is
    ``n / (alpha (n - m)) ln((alpha r0^k + beta_r) / (alpha eps^k + beta_r))``: it tends to the
    TSM's as ``alpha -> 0`` and grows only like ``ln r0`` far from the target.

    Parameters
    ----------
    r0 : array_like
        Range at the start of sliding, > 0.
    beta_r : array_like
        Constant terminal sliding parameter, > 0.
    m, n : int
        Terminal exponent, ``n > m >= 1``.
    eps : array_like
        Capture radius, ``0 <= eps < r0``.
    alpha : array_like
        Linear gain, > 0.

    Returns
    -------
    float or ndarray
        Time (s).
    """
    r0_, beta, eps_ = _check_slide("r0", r0, beta_r, eps, allow_zero=True)
    m, n = _check_exponents(m, n)
    a = _check_positive("alpha", alpha)
    k = (n - m) / n
    return _scalar_or_array(np.log((a * r0_**k + beta) / (a * eps_**k + beta)) / (a * k))


def linear_convergence_time(r0: ArrayLike, beta_r: ArrayLike = 1.0, eps: ArrayLike = 0.05) -> float | np.ndarray:
    """Time ``ln(r0 / eps) / beta_r`` to slide from `r0` to `eps` on the linear curve ``r' = -beta_r r``.

    Infinite for ``eps = 0``: the convergence is only asymptotic, so `eps` must be > 0.

    Parameters
    ----------
    r0 : array_like
        Range at the start of sliding, > 0.
    beta_r : array_like
        Constant sliding parameter, > 0.
    eps : array_like
        Capture radius, ``0 < eps < r0``.

    Returns
    -------
    float or ndarray
        Time (s).

    Examples
    --------
    >>> round(linear_convergence_time(5.0, eps=0.05), 3)
    4.605
    """
    r0_, beta, eps_ = _check_slide("r0", r0, beta_r, eps, allow_zero=False)
    return _scalar_or_array(np.log(r0_ / eps_) / beta)


def _check_slide(
    name: str, r0: ArrayLike, beta_r: ArrayLike, eps: ArrayLike, allow_zero: bool
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    # The checks every slide time makes, in the order they name their argument.
    r0_ = _check_positive(name, r0)
    beta = _check_positive("beta_r", beta_r)
    eps_ = _check_positive("eps", eps, allow_zero=allow_zero)
    if np.any(eps_ >= r0_):
        raise ValueError(f"eps: expected a capture radius below r0={r0!r}, got {eps!r}")
    return r0_, beta, eps_


def terminal_singularity_exponent(m: int = 3, n: int = 5, on_surface: bool = True) -> float:
    """Exponent ``e`` of ``sup |u_r| ~ r^e`` as ``r -> 0`` for ``tsm``, ``fast-tsm`` and ``cartesian-tsm``.

    Off the surface the term ``beta_r (m/n) r^((m-n)/n) r'`` gives ``(m - n) / n``
    whatever ``m, n``; on it ``r' = -beta_r r^(m/n)`` gives ``(2m - n) / n`` (paper
    eq. 7). For ``cartesian-tsm`` read ``|d_j|`` for ``r``: off the surface the law
    is singular on the target's axes at any range.

    Parameters
    ----------
    m, n : int
        Terminal exponent.
    on_surface : bool
        On the sliding surface (True) or off it with ``r' != 0``.

    Returns
    -------
    float
        The exponent (< 0: unbounded; 0: bounded; > 0: vanishing).
    """
    m, n = _check_exponents(m, n)
    return (2 * m - n) / n if on_surface else (m - n) / n


def ntsm_singularity_exponent(m: int = 3, n: int = 5, on_surface: bool = True) -> float:
    """Exponent ``e`` of ``sup |u_r| ~ r^e`` as ``r -> 0`` for the NTSM.

    No negative power of ``r``: 0 off the surface (the ``-K sw`` term),
    ``(2m - n) / n`` on it (``sig(r')^(2 - n/m)`` along the TSM's curve).

    Parameters
    ----------
    m, n : int
        Terminal exponent.
    on_surface : bool
        On the sliding surface (True) or off it with ``r' != 0``.

    Returns
    -------
    float
        The exponent.
    """
    m, n = _check_exponents(m, n)
    return (2 * m - n) / n if on_surface else 0.0


def linear_singularity_exponent(m: int = 3, n: int = 5, on_surface: bool = True) -> float:
    """Exponent ``e`` of ``sup |u_r| ~ r^e`` as ``r -> 0`` for linear sliding: 1 on the surface, 0 off it.

    On the surface ``u_r = beta_r^2 r``; off it the ``-K sw`` term stays.

    Parameters
    ----------
    m, n : int
        Terminal exponent (checked, unused).
    on_surface : bool
        On the sliding surface (True) or off it.

    Returns
    -------
    float
        The exponent.
    """
    _check_exponents(m, n)
    return 1.0 if on_surface else 0.0


def cartesian_convergence_time(
    offset: ArrayLike, beta_r: float = 1.0, m: int = 3, n: int = 5, eps: float = 0.0
) -> float:
    """Time to slide to range `eps` on the Cartesian reconstruction's surfaces.

    With ``beta_theta = 0`` and ``beta_r`` constant each axis slides on
    ``d_j' = -beta_r sig(d_j)^(m/n)`` on its own, so
    ``|d_j(t)|^k = |d_j(0)|^k - k beta_r t`` (``k = (n-m)/n``) and the axes
    reach 0 one after the other; the range ``sqrt(d_x^2 + d_y^2)`` reaches
    `eps` at the root this function finds (``brentq``), and 0 at
    ``n / (n - m) max_j |d_j(0)|^k / beta_r``.

    Parameters
    ----------
    offset : array_like
        ``d(0) = p(0) - t(0)``, shape ``(2,)``, not 0.
    beta_r : float
        Terminal sliding parameter, > 0.
    m, n : int
        Terminal exponent.
    eps : float
        Capture radius, ``0 <= eps < |d(0)|``.

    Returns
    -------
    float
        Time (s).
    """
    m, n = _check_exponents(m, n)
    d0 = np.abs(np.asarray(offset, dtype=float))
    if d0.shape != (2,) or not np.all(np.isfinite(d0)):
        raise ValueError(f"offset: expected a finite (2,) vector, got {offset!r}")
    r0 = float(np.hypot(*d0))
    beta = float(_check_positive("beta_r", beta_r))
    e = float(_check_positive("eps", eps, allow_zero=True))
    if not e < r0:
        raise ValueError(f"eps: expected a capture radius below |offset|={r0!r}, got {eps!r}")
    k = (n - m) / n
    t_end = float(np.max(d0) ** k / (k * beta))
    if e == 0.0:
        return t_end

    def gap(t: float) -> float:
        axes = np.maximum(d0**k - k * beta * t, 0.0) ** (1.0 / k)
        return float(np.hypot(*axes)) - e

    return float(brentq(gap, 0.0, t_end, xtol=1e-13, rtol=1e-13))


def ntsm_reaching_time_bound(
    s0: ArrayLike, K: ArrayLike, beta_r: ArrayLike, m: int = 3, n: int = 5, speed_floor: ArrayLike = 1.0
) -> float | np.ndarray:
    """Bound on the NTSM's radial reaching time while ``|r'| >= speed_floor``.

    Feng's variable ``s = r + sig(r')^g / b`` (``g = n/m``,
    ``b = beta_r^g``) obeys ``|s'| = (g K / b) |r'|^(g-1)``, so while
    ``|r'| >= v`` it falls at least at ``(g K / b) v^(g-1)`` and reaches 0
    within ``b |s(0)| / (g K v^(g-1))``. No bound holds uniformly: at
    ``r' = 0`` the speed is 0 (but ``r'' = -K sw`` moves the robot off it).

    Parameters
    ----------
    s0 : array_like
        Feng's ``s`` at ``t = 0``.
    K, beta_r : array_like
        Reaching gain and (constant) terminal sliding parameter, > 0.
    m, n : int
        Terminal exponent with ``1 < n/m < 2``.
    speed_floor : array_like
        A lower bound ``v`` on ``|r'|`` over the reaching phase, > 0.

    Returns
    -------
    float or ndarray
        Upper bound on the reaching time (s).
    """
    m, n = _check_exponents(m, n)
    if not 2 * m > n:
        raise ValueError(f"n: expected 1 < n/m < 2 for the NTSM, got m={m}, n={n}")
    k = _check_positive("K", K)
    beta = _check_positive("beta_r", beta_r)
    v = _check_positive("speed_floor", speed_floor)
    g = n / m
    s = np.abs(np.asarray(s0, dtype=float))
    return _scalar_or_array(beta**g * s / (g * k * v ** (g - 1.0)))


def super_twisting_gains_suffice(K: float, gain: float, bound: float = 0.0) -> bool:
    """Levant's sufficient condition for the super-twisting law to reach ``S = S' = 0`` in finite time.

    With ``S' = -gain |S|^(1/2) sgn(S) + z + d``, ``z' = -K sgn(S)`` and a
    perturbation whose rate is bounded, ``|d'| <= C`` (``bound``), the
    conditions ``K > C`` and ``gain^2 >= 4 C (K + C) / (K - C)`` suffice
    (Levant 1998). With ``C = 0`` any ``K, gain > 0`` do.

    Parameters
    ----------
    K : float
        Gain of the integrator, > 0.
    gain : float
        Gain of the square-root term, > 0.
    bound : float
        ``C >= 0``.

    Returns
    -------
    bool
        Whether the condition holds.
    """
    k = float(_check_positive("K", K))
    g = float(_check_positive("gain", gain))
    c = float(_check_positive("bound", bound, allow_zero=True))
    if c == 0.0:
        return True
    return k > c and g * g >= levant_gain_floor(k, c)


def levant_gain_floor(K: float, bound: float) -> float:
    """The least ``gain^2`` of Levant's condition, ``4 C (K + C) / (K - C)``.

    Parameters
    ----------
    K : float
        Gain of the integrator, > ``bound``.
    bound : float
        ``C >= 0``.

    Returns
    -------
    float
        The floor of ``gain^2``.
    """
    k = float(_check_positive("K", K))
    c = float(_check_positive("bound", bound, allow_zero=True))
    if not k > c:
        raise ValueError(f"K: expected a gain above bound={bound!r}, got {K!r}")
    return 4.0 * c * (k + c) / (k - c)


__all__ = [
    "cartesian_convergence_time",
    "fast_tsm_convergence_time",
    "levant_gain_floor",
    "linear_convergence_time",
    "linear_singularity_exponent",
    "ntsm_reaching_time_bound",
    "ntsm_singularity_exponent",
    "super_twisting_gains_suffice",
    "terminal_singularity_exponent",
]
