"""The studies' shared statistics: the bootstrap mean interval."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from tsm_analysis.studies.stats import mean_interval


def test_mean_interval_is_the_t_interval_on_normal_data_and_stays_positive_on_heavy_tails():
    g = np.random.default_rng(1)
    x = g.normal(2.0, 1.0, 400)
    mean, lo, hi = mean_interval(x)
    t_lo, t_hi = stats.t.interval(0.95, x.size - 1, loc=x.mean(), scale=x.std(ddof=1) / np.sqrt(x.size))
    assert mean == pytest.approx(x.mean()) and (hi - lo) == pytest.approx(t_hi - t_lo, rel=0.1)
    assert (lo + hi) / 2 == pytest.approx((t_lo + t_hi) / 2, abs=0.02)
    heavy = np.concatenate([np.ones(300), [1e4]])
    assert (
        mean_interval(heavy)[1]
        > 0
        > stats.t.interval(0.95, 300, loc=heavy.mean(), scale=heavy.std(ddof=1) / np.sqrt(301))[0]
    )
    assert mean_interval(heavy) == mean_interval(heavy)  # seeded


def test_mean_interval_edges():
    assert mean_interval(np.array([2.0]))[0] == 2.0
    assert np.isnan(mean_interval(np.array([np.nan]))[0])
