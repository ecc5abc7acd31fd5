"""Small statistics shared by the studies: power-law fits, binomial intervals and bootstrap means."""

from __future__ import annotations

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike
from scipy import stats


def loglog_fit(x: ArrayLike, y: ArrayLike) -> tuple[float, float]:
    """Least-squares fit of ``log y = slope log x + intercept``.

    Parameters
    ----------
    x, y : array_like
        Positive samples of equal length (at least two distinct ``x``).

    Returns
    -------
    slope, intercept : float
        The power-law exponent and ``log`` of its prefactor.

    Raises
    ------
    ValueError
        If the samples are not positive, finite and at least two distinct ``x``.
    """
    x = np.asarray(x, dtype=float).ravel()
    y = np.asarray(y, dtype=float).ravel()
    if x.shape != y.shape:
        raise ValueError(f"y: expected as many samples as x ({x.size}), got {y.size}")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y)) and np.all(x > 0) and np.all(y > 0)):
        raise ValueError("x, y: expected positive finite samples for a log-log fit")
    if np.unique(x).size < 2:
        raise ValueError("x: expected at least two distinct abscissae for a log-log fit")
    slope, intercept = np.polyfit(np.log(x), np.log(y), 1)
    return float(slope), float(intercept)


def seeded_rng(*key: int) -> np.random.Generator:
    """A generator seeded by a tuple of integers (a study's seed and a case's indices).

    Parameters
    ----------
    *key : int
        The seed's entries.

    Returns
    -------
    numpy.random.Generator
        ``default_rng`` of the key: the same key, the same draws.
    """
    return np.random.default_rng([int(k) for k in key])


def wilson_interval(successes: ArrayLike, trials: ArrayLike, confidence: float = 0.95) -> tuple[np.ndarray, np.ndarray]:
    """Wilson score interval for a binomial success probability.

    With ``p = k / N`` and ``z`` the two-sided normal quantile::

        centre = (p + z^2 / 2N) / (1 + z^2 / N)
        half   = z sqrt(p (1 - p) / N + z^2 / 4N^2) / (1 + z^2 / N)

    Parameters
    ----------
    successes : array_like
        Successes ``k``, ``0 <= k <= N``.
    trials : array_like
        Trials ``N >= 1``.
    confidence : float
        Coverage, in ``(0, 1)``.

    Returns
    -------
    low, high : ndarray
        Interval bounds in ``[0, 1]``.
    """
    k = np.asarray(successes, dtype=float)
    N = np.asarray(trials, dtype=float)
    if np.any(N < 1):
        raise ValueError(f"trials: expected at least one trial, got {trials!r}")
    if np.any((k < 0) | (k > N)):
        raise ValueError(f"successes: expected 0 <= successes <= trials, got {successes!r}")
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence: expected a level in (0, 1), got {confidence!r}")
    z = stats.norm.ppf(0.5 + confidence / 2.0)
    p = k / N
    denom = 1.0 + z**2 / N
    centre = (p + z**2 / (2 * N)) / denom
    half = z * np.sqrt(p * (1 - p) / N + z**2 / (4 * N**2)) / denom
    # The interval contains p exactly; clip the rounding at k = 0 and k = N.
    return np.clip(np.minimum(centre - half, p), 0.0, 1.0), np.clip(np.maximum(centre + half, p), 0.0, 1.0)


def mean_interval(values: np.ndarray, confidence: float = 0.95, seed: int = 2004) -> tuple[float, float, float]:
    """Mean of the finite values and its bootstrap percentile interval.

    The peaks and efforts are heavy-tailed (a few robots that touch an
    obstacle), where a Student-t interval would reach below 0; the bootstrap
    (``scipy.stats.bootstrap``, 2000 resamples, seeded) stays inside the data.

    Parameters
    ----------
    values : ndarray
        Samples (NaN and None are left out).
    confidence : float
        Two-sided confidence level.
    seed : int
        Seed of the resampling.

    Returns
    -------
    mean, low, high : float
        NaN bounds where fewer than two samples remain.
    """
    x = pd.to_numeric(pd.Series(values), errors="coerce").to_numpy(float)
    x = x[np.isfinite(x)]
    if x.size < 2:
        return (float(x[0]) if x.size else float("nan"), float("nan"), float("nan"))
    if np.ptp(x) == 0.0:
        return float(x[0]), float(x[0]), float(x[0])
    boot = stats.bootstrap(
        (x,), np.mean, confidence_level=confidence, n_resamples=2000, method="percentile", random_state=seed
    )
    return float(x.mean()), float(boot.confidence_interval.low), float(boot.confidence_interval.high)


def interval_text(value: float, low: float, high: float, percent: bool = False) -> str:
    """A value and its interval as a report's table cell: ``0.6 (0.231-0.882)``, ``60 % (23.1-88.2)``.

    Parameters
    ----------
    value, low, high : float
        The estimate and its interval's bounds (NaN bounds: the value alone; a NaN value: ``-``).
    percent : bool
        Whether to show shares as percentages.

    Returns
    -------
    str
        Three significant digits each.
    """
    if not np.isfinite(value):
        return "-"
    scale, unit = (100.0, " %") if percent else (1.0, "")
    if not (np.isfinite(low) and np.isfinite(high)):
        return f"{scale * value:.3g}{unit}"
    return f"{scale * value:.3g}{unit} ({scale * low:.3g}-{scale * high:.3g})"
