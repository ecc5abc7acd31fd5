import numpy as np
import pytest

from tsm_analysis.core.sensor import in_windows, is_dropout, line_of_sight_blocked, measure, noise_sequence, step_index


def test_line_of_sight():
    centres, radii = np.array([[0.0, 0.0]]), np.array([1.0])
    observers = np.array([[-3.0, 0.0], [-3.0, 1.5], [-3.0, 0.0], [2.0, 0.0]])
    targets = np.array([[3.0, 0.0], [3.0, 1.5], [-1.5, 0.0], [3.0, 0.0]])
    # through the disc; passes above it; stops short of it; behind the observer.
    np.testing.assert_array_equal(
        line_of_sight_blocked(observers, targets, centres, radii), [True, False, False, False]
    )
    assert not line_of_sight_blocked([0.0, 5.0], [0.0, 6.0], np.zeros((0, 2)), np.zeros(0))
    assert line_of_sight_blocked([-3.0, 0.0], [3.0, 0.0], [[5.0, 5.0], [0.0, 0.9]], [0.5, 1.0])


def test_dropout_rules():
    t = np.array([0.0, 1.0, 1.5, 2.0, 3.0])
    windows = [[1.0, 2.0]]
    np.testing.assert_array_equal(in_windows(t, windows), [False, True, True, False, False])
    z = np.array([[0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [np.nan, 0.0], [0.0, 0.0]])
    blocked = np.array([False, False, False, False, True])
    np.testing.assert_array_equal(is_dropout(t, z, windows, blocked), [False, True, True, True, True])
    assert not in_windows(1.0, np.zeros((0, 2)))


def test_noise_sequence_is_reproducible_and_indexed_by_step():
    a = noise_sequence(7, 100)
    np.testing.assert_array_equal(a, np.random.default_rng(7).standard_normal((101, 2)))
    np.testing.assert_array_equal(a, noise_sequence(7, 100))
    assert not np.array_equal(a, noise_sequence(8, 100))
    np.testing.assert_array_equal(step_index([0.0, 0.0099999, 0.03, 5.0], 0.01, 100), [0, 1, 3, 100])
    z = measure([[1.0, 2.0], [1.0, 2.0]], a[:2], 0.1, [False, True])
    np.testing.assert_allclose(z[0], [1.0, 2.0] + 0.1 * a[0])
    assert np.all(np.isnan(z[1]))
    with pytest.raises(ValueError, match="n_steps"):
        noise_sequence(0, -1)
