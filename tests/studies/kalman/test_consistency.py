import numpy as np
import pytest

from tsm_analysis.core.kalman import (
    KF_MODELS,
)
from tsm_analysis.studies.kalman.consistency import MonteCarlo, chi2_interval, filter_monte_carlo


@pytest.mark.parametrize("kind", KF_MODELS)
def test_filter_is_consistent_on_its_own_model(kind):
    """Time-averaged NEES and NIS over 100 seeded runs lie in the two-sided 95 % chi-square interval.

    The bounds are those of one step's average over N runs (chi-square with N n
    degrees of freedom, divided by N); averaging correlated steps in time can only
    narrow the spread, so they hold for the time average too. Each step's ANEES,
    which is exactly chi-square distributed, must also fall inside in ~95 % of steps.
    A drop-out window makes the filter coast for 1 s of the 10 s.
    """
    n_runs = 100
    run = filter_monte_carlo(kind, 0.05, 0.5, 0.1, MonteCarlo(n_runs, n_steps=200, seed=11), windows=((4.0, 5.0),))
    lo, hi = chi2_interval(run.n, n_runs)
    anees = run.nees.mean(axis=1)
    assert lo < anees.mean() < hi
    assert np.mean((anees > lo) & (anees < hi)) >= 0.9
    lo2, hi2 = chi2_interval(2, n_runs)
    anis = run.nis.mean(axis=1)
    assert run.nis.shape[0] == 200 - 1 - 20
    assert lo2 < anis.mean() < hi2
    assert np.mean((anis > lo2) & (anis < hi2)) >= 0.9


@pytest.mark.parametrize("scale", [(0.25, 1.0), (4.0, 1.0), (1.0, 0.25)])
def test_mismatched_filter_fails_the_consistency_check(scale):
    n_runs = 100
    run = filter_monte_carlo("kf-cv", 0.05, 0.5, 0.1, MonteCarlo(n_runs, n_steps=200, seed=11), filter_scale=scale)
    lo, hi = chi2_interval(run.n, n_runs)
    assert not lo < run.nees.mean() < hi
