"""Closed-form results of the paper, with argument validation.

* :func:`convergence_time`: sliding time to the target (paper section 4,
  eqs. 8-9), ``t_f = n/(n-m) (r0^((n-m)/n) - eps^((n-m)/n)) / beta_r``.
* :func:`reaching_time`, :func:`reaching_time_bound`: time to the tracking
  mode ``S = 0`` under ``S_i' = -K sgn(S_i)`` (paper eq. 5).
* :func:`singularity_exponent`, :func:`is_nonsingular`: the ``2m > n``
  condition of paper section 3.3.
"""

from __future__ import annotations

import numbers

import numpy as np
from numpy.typing import ArrayLike


def _check_exponents(m: object, n: object) -> tuple[int, int]:
    for name, val in (("m", m), ("n", n)):
        if isinstance(val, bool) or not isinstance(val, numbers.Integral):
            raise ValueError(f"{name}: expected a positive integer, got {val!r}")
    m, n = int(m), int(n)  # type: ignore[arg-type]
    if m < 1:
        raise ValueError(f"m: expected an integer >= 1, got {m}")
    if n <= m:
        raise ValueError(f"n: expected an integer greater than m={m}, got {n}")
    return m, n


def _check_positive(name: str, value: ArrayLike, allow_zero: bool = False) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: expected finite numbers, got {value!r}")
    bad = arr < 0 if allow_zero else arr <= 0
    if np.any(bad):
        kind = ">= 0" if allow_zero else "> 0"
        raise ValueError(f"{name}: expected {kind}, got {value!r}")
    return arr


def _scalar_or_array(x: np.ndarray) -> float | np.ndarray:
    return float(x) if x.ndim == 0 else x


def convergence_time(
    r0: ArrayLike, beta_r: ArrayLike = 1.0, m: int = 3, n: int = 5, eps: ArrayLike = 0.0
) -> float | np.ndarray:
    """Time to slide from range `r0` to range `eps` along ``r' = -beta_r r^(m/n)``.

    Integrating the sliding surface ``S1 = 0`` (paper eqs. 8-9)::

        t_f = n / (n - m) * (r0^((n-m)/n) - eps^((n-m)/n)) / beta_r

    Parameters
    ----------
    r0 : array_like
        Range at the start of sliding, > 0.
    beta_r : array_like, optional
        Constant terminal sliding parameter, > 0.
    m, n : int, optional
        Integers ``n > m >= 1``.
    eps : array_like, optional
        Capture radius, ``0 <= eps < r0``.

    Returns
    -------
    float or ndarray
        The convergence time (s).

    Examples
    --------
    >>> round(convergence_time(5.0), 2)
    4.76
    """
    m, n = _check_exponents(m, n)
    r0_ = _check_positive("r0", r0)
    beta = _check_positive("beta_r", beta_r)
    eps_ = _check_positive("eps", eps, allow_zero=True)
    if np.any(eps_ >= r0_):
        raise ValueError(f"eps: expected a capture radius below r0={r0!r}, got {eps!r}")
    k = (n - m) / n
    return _scalar_or_array(n / (n - m) * (r0_**k - eps_**k) / beta)


def reaching_time(s1_0: ArrayLike, s2_0: ArrayLike, K: ArrayLike) -> float | np.ndarray:
    """Exact time to reach the tracking mode ``S1 = S2 = 0``.

    Under ``S_i' = -K sgn(S_i)`` each component reaches 0 at ``|S_i(0)| / K``,
    so tracking mode starts at ``max(|S1(0)|, |S2(0)|) / K``.

    Parameters
    ----------
    s1_0, s2_0 : array_like
        Sliding components at ``t = 0`` (finite).
    K : array_like
        Reaching gain, > 0.

    Returns
    -------
    float or ndarray
        Reaching time (s).
    """
    k = _check_positive("K", K)
    s1 = np.asarray(s1_0, dtype=float)
    s2 = np.asarray(s2_0, dtype=float)
    for name, val in (("s1_0", s1), ("s2_0", s2)):
        if not np.all(np.isfinite(val)):
            raise ValueError(f"{name}: expected finite numbers, got {val!r}")
    return _scalar_or_array(np.maximum(np.abs(s1), np.abs(s2)) / k)


def reaching_time_bound(S0: ArrayLike, K: ArrayLike) -> float | np.ndarray:
    """Liapunov bound on the reaching time, ``sqrt(2 S(0)) / K``.

    From ``S' = -K (|S1| + |S2|) <= -K sqrt(2 S)``.

    Parameters
    ----------
    S0 : array_like
        Sliding Liapunov function at ``t = 0``, >= 0.
    K : array_like
        Reaching gain, > 0.

    Returns
    -------
    float or ndarray
        Upper bound on the reaching time (s).
    """
    s0 = _check_positive("S0", S0, allow_zero=True)
    k = _check_positive("K", K)
    return _scalar_or_array(np.sqrt(2.0 * s0) / k)


def rejects_disturbance(K: ArrayLike, D: ArrayLike) -> bool | np.ndarray:
    """Whether the sliding law dominates a matched disturbance bounded by ``D``: ``D < K``.

    With an acceleration disturbance ``d`` at the plant's input and
    ``|d . e| <= D`` in each sliding direction ``e`` (``e_r`` for ``S1``,
    ``e_theta / r`` for ``S2``), eq. 4 gives ``S_i' = -K sgn(S_i) + delta_i``
    with ``|delta_i| <= D``: ``S_i S_i' <= -(K - D) |S_i|``, which drives
    ``S_i`` to 0 and holds it there iff ``D < K``.

    Parameters
    ----------
    K : array_like
        Reaching gain, > 0.
    D : array_like
        Disturbance bound, >= 0.

    Returns
    -------
    bool or ndarray
        ``D < K``.
    """
    k = _check_positive("K", K)
    d = _check_positive("D", D, allow_zero=True)
    out = d < k
    return bool(out) if np.ndim(out) == 0 else out


def disturbed_reaching_time_bound(s0: ArrayLike, K: ArrayLike, D: ArrayLike) -> float | np.ndarray:
    """Bound on the time for ``S_i`` to reach 0 under a matched disturbance ``|delta_i| <= D < K``.

    From ``S_i S_i' <= -(K - D) |S_i|`` (:func:`rejects_disturbance`):
    ``|S_i(t)| <= |S_i(0)| - (K - D) t``, so ``S_i = 0`` by ``|S_i(0)| / (K - D)``;
    a constant disturbance opposing the law at ``D`` reaches the bound exactly.

    Parameters
    ----------
    s0 : array_like
        ``S_i(0)`` (finite).
    K : array_like
        Reaching gain, > 0.
    D : array_like
        Disturbance bound, ``0 <= D < K``.

    Returns
    -------
    float or ndarray
        The bound (s).

    Raises
    ------
    ValueError
        If ``D >= K``: the law then no longer reaches the surface in general.
    """
    k = _check_positive("K", K)
    d = _check_positive("D", D, allow_zero=True)
    if np.any(d >= k):
        raise ValueError(f"D: expected a disturbance bound below K={K!r}, got {D!r}")
    return _scalar_or_array(np.abs(np.asarray(s0, dtype=float)) / (k - d))


def angular_sliding_range(K: ArrayLike, D: ArrayLike) -> float | np.ndarray:
    """Range below which a fixed-frame disturbance ``|d| <= D`` can break the angular sliding mode.

    ``u_theta`` is an angular acceleration (``a . e_theta = r u_theta``), so
    a disturbance ``d`` in the fixed frame enters ``S2' `` as
    ``d . e_theta / r``: matched with the bound ``D / r``, which exceeds
    ``K`` (:func:`rejects_disturbance` fails for ``S2``) once ``r < D / K``.
    ``S1``'s bound stays ``D`` at every range, so the radial mode, and with
    it the convergence of ``r``, is kept; the bearing may chatter freely.

    Parameters
    ----------
    K : array_like
        Reaching gain, > 0.
    D : array_like
        Bound on ``|d|``, >= 0.

    Returns
    -------
    float or ndarray
        ``D / K``.
    """
    k = _check_positive("K", K)
    d = _check_positive("D", D, allow_zero=True)
    return _scalar_or_array(d / k)


def singularity_exponent(m: int, n: int) -> float:
    """Exponent of ``r`` in the last term of ``u_r`` on the sliding surface.

    On ``S1 = 0``, ``beta_r (m/n) r^((m-n)/n) r' = -beta_r^2 (m/n) r^((2m-n)/n)``
    (paper eq. 7), so the term is bounded as ``r -> 0`` iff the exponent is
    ``>= 0`` and vanishes iff it is ``> 0``.

    Parameters
    ----------
    m, n : int
        Integers ``n > m >= 1``.

    Returns
    -------
    float
        ``(2m - n) / n``.
    """
    m, n = _check_exponents(m, n)
    return (2 * m - n) / n


def is_nonsingular(m: int, n: int) -> bool:
    """Whether ``u_r`` stays bounded and vanishes along the sliding mode (``2m > n``).

    Parameters
    ----------
    m, n : int
        Integers ``n > m >= 1``.

    Returns
    -------
    bool
        ``True`` iff ``2m > n``.
    """
    m, n = _check_exponents(m, n)
    return 2 * m > n


def ideal_sliding_range(t: ArrayLike, r0: float, beta_r: float = 1.0, m: int = 3, n: int = 5) -> np.ndarray:
    """Range along the ideal sliding mode, the inverse of :func:`convergence_time`.

    ``r(t) = max(r0^k - k beta_r t, 0)^(1/k)`` with ``k = (n-m)/n``.

    Parameters
    ----------
    t : array_like
        Times since sliding began, >= 0.
    r0 : float
        Initial range, > 0.
    beta_r : float, optional
        Terminal sliding parameter, > 0.
    m, n : int, optional
        Integers ``n > m >= 1``.

    Returns
    -------
    ndarray
        ``r(t)``.
    """
    m, n = _check_exponents(m, n)
    _check_positive("r0", r0)
    _check_positive("beta_r", beta_r)
    k = (n - m) / n
    return np.maximum(r0**k - k * beta_r * np.asarray(t, dtype=float), 0.0) ** (1.0 / k)


__all__ = [
    "angular_sliding_range",
    "convergence_time",
    "disturbed_reaching_time_bound",
    "ideal_sliding_range",
    "is_nonsingular",
    "reaching_time",
    "reaching_time_bound",
    "rejects_disturbance",
    "singularity_exponent",
]
