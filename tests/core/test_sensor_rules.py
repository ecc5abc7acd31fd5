"""The sensor model's rules at their edges (``core.sensor``): window ends, shapes, dtypes, the grid index."""

from __future__ import annotations

import numpy as np
import pytest

from tsm_analysis.core.sensor import in_windows, is_dropout, measure, noise_sequence, step_index, windows_array


def test_a_window_is_closed_at_its_start_and_open_at_its_end():
    """[start, stop): t = start is inside, t = stop is not; several windows, and none."""
    wins = [(1.0, 2.0), (3, 4)]
    np.testing.assert_array_equal(
        in_windows([0.999, 1.0, 1.5, 2.0, 3, 3.999, 4.0], wins), [False, True, True, False, True, True, False]
    )
    assert not in_windows(1.0, []).any()
    assert in_windows(np.array([[1.5, 2.5]]), wins).shape == (1, 2)


def test_windows_array_is_float_rows_of_two():
    """windows_array gives a (w, 2) float array, (0, 2) for none, from integer pairs too."""
    got = windows_array([(1, 2), (3, 4)])
    assert got.shape == (2, 2) and got.dtype == float
    np.testing.assert_array_equal(got, [[1.0, 2.0], [3.0, 4.0]])
    assert windows_array([]).shape == (0, 2)


def test_a_dropout_is_a_nan_a_window_or_a_blocked_line_of_sight():
    """Any NaN coordinate, a time inside a window, or a blocked flag; one measurement or a stack; bool out."""
    assert bool(is_dropout(0.5, [np.nan, 1.0]))
    assert not bool(is_dropout(0.5, [1.0, 1.0], [(1.0, 2.0)]))
    assert bool(is_dropout(1.0, [1.0, 1.0], [(1.0, 2.0)]))
    z = np.array([[1.0, 1.0], [1.0, np.nan], [1.0, 1.0], [1.0, 1.0]])
    got = is_dropout([0.0, 0.0, 1.5, 0.0], z, [(1.0, 2.0)], blocked=[0, 0, 0, 1])
    assert got.dtype == bool
    np.testing.assert_array_equal(got, [False, True, True, True])
    stack = is_dropout(np.zeros((2, 3)), np.ones((2, 3, 2)))
    assert stack.shape == (2, 3) and not stack.any()


def test_measure_adds_scaled_noise_and_blanks_dropouts():
    """z = true + sigma noise where valid, NaN on drop-outs."""
    z = measure([[1.0, 2.0], [3.0, 4.0]], [[1.0, -1.0], [2.0, 0.5]], 0.1, [False, True])
    np.testing.assert_allclose(z[0], [1.1, 1.9])
    assert np.isnan(z[1]).all()


def test_noise_for_an_empty_grid_and_a_negative_one():
    """n_steps = 0 gives the one sample at t = 0; n_steps < 0 raises naming n_steps."""
    assert noise_sequence(3, 0).shape == (1, 2)
    np.testing.assert_array_equal(noise_sequence(3, 0), noise_sequence(3, 5)[:1])
    with pytest.raises(ValueError, match=r"^n_steps: expected >= 0"):
        noise_sequence(3, -1)


def test_step_index_rounds_and_clips_to_the_grid():
    """k = round(t / h) as integers, clipped to [0, n_steps]."""
    got = step_index([-0.3, 0.0, 0.24, 0.26, 0.5, 9.0], 0.5, 4)
    assert got.dtype.kind == "i"
    np.testing.assert_array_equal(got, [0, 0, 0, 1, 1, 4])
    np.testing.assert_array_equal(step_index([1, 3], 1, 10), [1, 3])
