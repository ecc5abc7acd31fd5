"""The actuator stages against hand-built cases and their defining properties."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from tsm_analysis.core.actuator import delay_shift, lag_factor, lag_rate, lag_step, rate_limit, saturate

vectors = st.tuples(st.floats(-50, 50), st.floats(-50, 50)).map(np.array)


def test_saturation_by_hand():
    # (3, 4) has norm 5: bounded at 2 it becomes (1.2, 1.6); per axis (2, 2).
    np.testing.assert_allclose(saturate([3.0, 4.0], 2.0), [1.2, 1.6])
    np.testing.assert_array_equal(saturate([3.0, -4.0], 2.0, "axis"), [2.0, -2.0])
    np.testing.assert_array_equal(saturate([0.0, 0.0], 2.0), [0.0, 0.0])
    with pytest.raises(ValueError, match="kind"):
        saturate([1.0, 0.0], 1.0, "box")


@given(vectors, st.floats(0.01, 20))
def test_saturation_bounds_the_norm_keeps_the_direction_and_leaves_small_commands_alone(a, u_max):
    y = saturate(a, u_max)
    assert np.hypot(*y) <= u_max * (1 + 1e-12)
    if np.hypot(*a) <= u_max:
        assert np.array_equal(y, a)  # bit for bit: the batch engine relies on it
    else:
        assert a[0] * y[1] - a[1] * y[0] == pytest.approx(0.0, abs=1e-9 * np.hypot(*a) ** 2)
        assert np.dot(a, y) > 0


def test_saturation_is_vectorised_with_a_bound_per_row():
    a = np.array([[3.0, 4.0], [0.3, 0.4]])
    np.testing.assert_allclose(saturate(a, np.array([1.0, 1.0])), [[0.6, 0.8], [0.3, 0.4]])


def test_rate_limit_by_hand():
    # From (0, 0) towards (3, 4) by at most 1: (0.6, 0.8); within reach it is the command itself.
    np.testing.assert_allclose(rate_limit([3.0, 4.0], [0.0, 0.0], 1.0), [0.6, 0.8])
    np.testing.assert_array_equal(rate_limit([0.1, 0.2], [0.0, 0.1], 1.0), [0.1, 0.2])


@given(vectors, vectors, st.floats(0.01, 5))
def test_rate_limit_never_moves_more_than_its_step(u, y, step):
    out = rate_limit(u, y, step)
    assert np.hypot(*(out - y)) <= step * (1 + 1e-9) + 1e-12


def test_lag_step_is_the_exact_discretisation_of_a_constant_input():
    # x' = (u - x) / tau from 0 under a held u: x(t) = u (1 - exp(-t / tau)) at every sample.
    tau, h, u = 0.05, 1e-3, np.array([2.0, -1.0])
    f = lag_factor(tau, h)
    x = np.zeros(2)
    for _ in range(100):
        x = lag_step(x, u, f)
    np.testing.assert_allclose(x, u * (1 - np.exp(-0.1 / tau)), rtol=1e-12)
    np.testing.assert_allclose(lag_rate([1.0, 0.0], [3.0, 0.0], 0.5), [4.0, 0.0])


def test_delay_line_shifts_by_one_sample():
    buf = np.array([[1.0, 1.0], [2.0, 2.0]])
    out, buf = delay_shift(buf, np.array([3.0, 3.0]))
    np.testing.assert_array_equal(out, [1.0, 1.0])
    np.testing.assert_array_equal(buf, [[2.0, 2.0], [3.0, 3.0]])
    out, _ = delay_shift(buf, np.array([4.0, 4.0]))
    np.testing.assert_array_equal(out, [2.0, 2.0])
