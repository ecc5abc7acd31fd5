"""The filter's model accepts zero noise, and a stack's drop-out in one row leaves the others updated."""

from __future__ import annotations

import numpy as np

from tsm_analysis.core.kalman import filter_step, initial_covariance, motion_model


def test_zero_process_noise_and_a_perfect_sensor_are_valid():
    """process_noise = 0 gives Q = 0; measurement_std = 0 gives R = 0."""
    model = motion_model("kf-ca", 0.1, 0.0, 0.0)
    np.testing.assert_array_equal(model.Q, np.zeros((6, 6)))
    np.testing.assert_array_equal(model.R, np.zeros((2, 2)))


def test_a_nan_in_one_row_of_a_stack_is_that_rows_dropout_only():
    """Two initialised filters, one NaN measurement: that one only predicts, the other updates."""
    model = motion_model("kf-cv", 0.1, 0.5, 0.2)
    x = np.array([[1.0, 2.0, 0.0, 0.0], [1.0, 2.0, 0.0, 0.0]])
    P = np.broadcast_to(np.eye(4), (2, 4, 4))
    z = np.array([[1.5, 2.5], [np.nan, 2.5]])
    out = filter_step(x, P, [True, True], z, [True, True], model, initial_covariance("kf-cv", 0.2, 1.0, 0.0))
    np.testing.assert_allclose(out.next_mean[1], model.F @ x[1])
    assert not np.allclose(out.next_mean[0], model.F @ x[0])
