"""Consistency of the Kalman filter on its own model: NEES and NIS by Monte Carlo.

A consistent filter's normalised estimation error squared (NEES) of the
state, averaged over ``N`` runs, lies inside Bar-Shalom's chi-square bounds,
and so does its normalised innovation squared (NIS). The runs use the
vectorised :mod:`tsm_analysis.core.kalman` steps, the same as the batch engine.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from scipy.stats import chi2

from tsm_analysis.core.kalman import (
    initial_covariance,
    initial_mean,
    innovation,
    kf_predict,
    kf_update,
    motion_model,
    normalised_error,
)
from tsm_analysis.core.sensor import in_windows, windows_array


class ConsistencyRun(NamedTuple):
    """Normalised errors of a Monte Carlo run of a filter on its own model.

    Attributes
    ----------
    nees : ndarray
        ``(T, N)`` normalised estimation error squared of the posterior at
        every step of every run (``n`` degrees of freedom when consistent).
    nis : ndarray
        ``(T', N)`` normalised innovation squared at the steps with a
        measurement (2 degrees of freedom).
    n : int
        State dimension.
    """

    nees: np.ndarray
    nis: np.ndarray
    n: int


class MonteCarlo(NamedTuple):
    """The size and seed of a Monte Carlo run.

    Attributes
    ----------
    n_runs : int
        Runs, each an independent target and filter.
    n_steps : int
        Steps per run.
    seed : int
        Seed of all random draws.
    """

    n_runs: int = 100
    n_steps: int = 200
    seed: int = 0


def filter_monte_carlo(
    kind: str,
    h: float,
    process_noise: float,
    measurement_std: float,
    runs: MonteCarlo | None = None,
    windows: tuple = (),
    velocity_std: float = 1.0,
    acceleration_std: float = 1.0,
    filter_scale: tuple[float, float] = (1.0, 1.0),
) -> ConsistencyRun:
    """Run many filters (`runs`) on targets that move as the model assumes.

    Truth: ``x_0`` with position arbitrary (0), velocity and acceleration
    drawn from the initialisation prior, then ``x_{k+1} = F x_k + w_k``,
    ``w_k ~ N(0, Q)``; measurements ``z_k = H x_k + nu_k``. Filter: the
    vectorised ``core.kalman`` steps, initialised from ``z_0`` as the block
    is, coasting through the drop-out `windows`.

    Parameters
    ----------
    kind : {'kf-cv', 'kf-ca'}
        Model (of both the truth and the filter).
    h, process_noise, measurement_std : float
        Sample time, intensity ``q``, ``sigma_z``.
    runs : MonteCarlo, optional
        Monte Carlo runs, steps per run and the seed of all random draws;
        default ``MonteCarlo()``, 100 runs of 200 steps with seed 0.
    windows : tuple of (start, stop)
        Drop-out windows.
    velocity_std, acceleration_std : float
        Initialisation prior.
    filter_scale : tuple of float
        Factors on the filter's ``q`` and ``sigma_z^2`` (1, 1: matched); a
        mismatched filter shows what inconsistency looks like.

    Returns
    -------
    ConsistencyRun
        NEES and NIS arrays.
    """
    n_runs, n_steps, seed = MonteCarlo() if runs is None else runs
    truth = motion_model(kind, h, process_noise, measurement_std)
    model = motion_model(kind, h, process_noise * filter_scale[0], measurement_std * float(np.sqrt(filter_scale[1])))
    n = truth.F.shape[0]
    P0 = initial_covariance(kind, measurement_std, velocity_std, acceleration_std)
    eig, vec = np.linalg.eigh(truth.Q)
    root_q = vec * np.sqrt(np.clip(eig, 0.0, None))
    rng = np.random.default_rng(seed)
    x = np.zeros((n_runs, n))
    x[:, 2:] = rng.standard_normal((n_runs, n - 2)) * np.sqrt(np.diag(P0)[2:])
    z = x[:, :2] + measurement_std * rng.standard_normal((n_runs, 2))
    xh, P = initial_mean(z, n), np.broadcast_to(P0, (n_runs, n, n)).copy()
    win = windows_array(windows)
    nees, nis = [normalised_error(x - xh, P)], []
    for k in range(1, n_steps):
        x = x @ truth.F.T + rng.standard_normal((n_runs, n)) @ root_q.T
        z = x[:, :2] + measurement_std * rng.standard_normal((n_runs, 2))
        xh, P = kf_predict(xh, P, model.F, model.Q)
        valid = not bool(in_windows(k * h, win))
        if valid:
            y, S = innovation(xh, P, z, model.H, model.R)
            nis.append(normalised_error(y, S))
        xh, P = kf_update(xh, P, z, model.H, model.R, valid=np.full(n_runs, valid))
        nees.append(normalised_error(x - xh, P))
    return ConsistencyRun(np.array(nees), np.array(nis).reshape(-1, n_runs), n)


def chi2_interval(dof: int, n_runs: int, level: float = 0.95) -> tuple[float, float]:
    """Two-sided interval of an average of `n_runs` chi-square(`dof`) values.

    ``[chi2.ppf(a/2, N dof), chi2.ppf(1 - a/2, N dof)] / N`` (Bar-Shalom's
    bounds on the average NEES or NIS over ``N`` independent runs).

    Parameters
    ----------
    dof : int
        Degrees of freedom of one value.
    n_runs : int
        ``N``.
    level : float
        Coverage, e.g. 0.95.

    Returns
    -------
    tuple of float
        ``(low, high)``.
    """
    alpha = 1.0 - level
    lo, hi = chi2.ppf([alpha / 2, 1 - alpha / 2], n_runs * dof) / n_runs
    return float(lo), float(hi)


__all__ = ["ConsistencyRun", "MonteCarlo", "chi2_interval", "filter_monte_carlo"]
