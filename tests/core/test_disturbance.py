"""Disturbance signals on the grid: kinds, bound, pieces and seeds."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from tsm_analysis.core.disturbance import disturbance_signal, random_pieces

T = np.arange(0, 2001) * 1e-3  # 2 s at h = 1e-3


def test_none_and_constant():
    assert np.array_equal(disturbance_signal("none", T), np.zeros((T.size, 2)))
    d = disturbance_signal("constant", T, value=(0.3, -0.1))
    assert d.shape == (T.size, 2) and np.all(d == [0.3, -0.1])
    with pytest.raises(ValueError, match="kind"):
        disturbance_signal("white", T)


@given(st.floats(0.0, 3.0), st.sampled_from([0.1, 0.25, 0.5]), st.integers(0, 2**32 - 1))
def test_random_is_piecewise_constant_bounded_and_seeded(D, hold, seed):
    d = disturbance_signal("random", T, bound=D, hold=hold, seed=seed)
    assert np.all(np.hypot(d[:, 0], d[:, 1]) <= D * (1 + 1e-12))
    # Constant within each piece [j hold, (j + 1) hold), as the pieces say.
    pieces = random_pieces(D, hold, seed, float(T[-1]))
    assert len(pieces) == int(np.floor(2.0 / hold)) + 1
    np.testing.assert_array_equal(d[T < hold * 0.999], np.broadcast_to(pieces[0], d[T < hold * 0.999].shape))
    np.testing.assert_array_equal(d, disturbance_signal("random", T, bound=D, hold=hold, seed=seed))


def test_random_fills_the_disc():
    # Uniform over the disc's area: a quarter of the pieces inside half the radius (binomial 3-sigma).
    pieces = random_pieces(1.0, 1e-3, 7, 10.0)
    inside = np.mean(np.hypot(pieces[:, 0], pieces[:, 1]) < 0.5)
    assert abs(inside - 0.25) < 3 * np.sqrt(0.25 * 0.75 / len(pieces))
