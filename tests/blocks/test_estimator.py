import control as ct
import numpy as np
import pytest

from tsm_analysis.blocks.estimator import estimator_initial_state, estimator_states, kalman_estimator
from tsm_analysis.core.kalman import (
    initial_covariance,
    state_dim,
)


def _run_block(kind, h, q, sz, z, valid):
    n = state_dim(kind)
    P0 = initial_covariance(kind, sz, 1.0, 1.0)
    est = kalman_estimator(kind, h, q, sz, P0, name="est")
    T = np.arange(len(z)) * h
    U = np.vstack([z.T, valid[None, :].astype(float)])
    resp = ct.input_output_response(est, T, U, X0=estimator_initial_state(kind, P0), return_x=True)
    return resp, n, P0


def test_block_coasts_through_dropouts():
    h, sz = 0.01, 0.05
    steps = 80
    z = np.zeros((steps, 2))
    valid = np.ones(steps, dtype=bool)
    valid[30:50] = False
    resp, n, _ = _run_block("kf-cv", h, 0.5, sz, z, valid)
    var_p = resp.outputs[6]
    assert np.all(np.diff(var_p[31:51]) > 0)  # grows while coasting
    assert var_p[55] < 0.5 * var_p[50]  # shrinks once measured again


def test_block_interface_and_first_pass():
    P0 = initial_covariance("kf-ca", 0.1, 1.0, 1.0)
    est = kalman_estimator("kf-ca", 0.01, 1.0, 0.1, P0, name="est")
    assert est.isdtime(strict=True) and est.dt == 0.01
    assert est.input_labels == ["z[0]", "z[1]", "valid"]
    assert est.state_labels == estimator_states("kf-ca") and est.nstates == 6 + 36 + 1
    assert est.output_labels[:2] == ["p[0]", "p[1]"] and est.output_labels[-1] == "var_a[1]"
    x0 = estimator_initial_state("kf-ca", P0)
    y = est._out(0.0, x0, np.zeros(3))  # python-control's first pass: zero inputs
    assert np.all(np.isfinite(y)) and np.all(y[:6] == 0.0)
    np.testing.assert_array_equal(est._rhs(0.0, x0, np.zeros(3)), x0)  # nothing to initialise from


def test_block_rejects_bad_arguments():
    with pytest.raises(ValueError, match="P0"):
        kalman_estimator("kf-cv", 0.01, 1.0, 0.1, np.eye(6))
    with pytest.raises(ValueError, match="measurement_std"):
        kalman_estimator("kf-cv", 0.01, 1.0, 0.0, np.eye(4))
    with pytest.raises(ValueError, match="kind"):
        kalman_estimator("kalman", 0.01, 1.0, 0.1, np.eye(4))


# ------------------------------------------------------------ scenarios ----
