import control as ct
import numpy as np
import pytest
from filterpy.kalman import predict, update

from tsm_analysis.blocks.estimator import estimator_initial_state, kalman_estimator
from tsm_analysis.core.kalman import (
    KF_MODELS,
    filter_step,
    initial_covariance,
    kf_predict,
    kf_update,
    motion_model,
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


@pytest.mark.parametrize("kind", KF_MODELS)
def test_block_is_filterpy_and_equals_vectorised_core(kind):
    h, q, sz = 0.01, 0.3, 0.05
    rng = np.random.default_rng(5)
    steps = 60
    t = np.arange(steps) * h
    z = np.stack([np.cos(t), np.sin(t)], axis=-1) + sz * rng.standard_normal((steps, 2))
    valid = np.ones(steps, dtype=bool)
    valid[20:30] = False
    resp, n, P0 = _run_block(kind, h, q, sz, z, valid)
    m = motion_model(kind, h, q, sz)
    # Reference 1: filterpy's functions, step by step. Reference 2: the vectorised core.
    x, P = np.r_[z[0], np.zeros(n - 2)], P0
    xc, Pc = x.copy(), P.copy()
    np.testing.assert_allclose(resp.outputs[:2, 0], z[0], atol=1e-15)
    for k in range(steps - 1):
        if k > 0:
            if valid[k]:
                x, P = update(x, P, z[k], m.R, m.H)
            xc, Pc = kf_update(xc, Pc, z[k], m.H, m.R, valid=valid[k])
        x, P = predict(x, P, m.F, m.Q)
        xc, Pc = kf_predict(xc, Pc, m.F, m.Q)
        state = resp.states[:, k + 1]
        np.testing.assert_array_equal(state[:n], x)
        np.testing.assert_array_equal(state[n : n + n * n].reshape(n, n), P)
        np.testing.assert_allclose(xc, x, rtol=0, atol=1e-12)
        np.testing.assert_allclose(Pc, P, rtol=0, atol=1e-12)
        # output at k+1 is that prior: p, v, (a) and the covariance diagonal.
        y = resp.outputs[:, k + 1]
        np.testing.assert_array_equal(y[:n], x)
        np.testing.assert_array_equal(y[6 : 6 + n], np.diag(P))
    assert resp.states[-1, -1] == 1.0


@pytest.mark.parametrize("kind", KF_MODELS)
def test_vectorised_filter_step_reproduces_the_block(kind):
    h, q, sz, steps = 0.01, 0.3, 0.05, 40
    rng = np.random.default_rng(9)
    z = rng.standard_normal((3, steps, 2))
    valid = np.ones((3, steps), dtype=bool)
    valid[0, 10:20] = False
    valid[1, :5] = False  # no measurement at first: the filter waits
    valid[2, ::3] = False
    m = motion_model(kind, h, q, sz)
    n = state_dim(kind)
    P0 = initial_covariance(kind, sz, 1.0, 1.0)
    x, P, init = np.zeros((3, n)), np.broadcast_to(P0, (3, n, n)).copy(), np.zeros(3, dtype=bool)
    outs = []
    for k in range(steps):
        step = filter_step(x, P, init, z[:, k], valid[:, k], m, P0)
        outs.append(np.concatenate([step.mean, np.diagonal(step.covariance, axis1=-2, axis2=-1)], axis=-1))
        x, P, init = step.next_mean, step.next_covariance, step.next_init
    outs = np.stack(outs, axis=1)  # (3, steps, 2n)
    for b in range(3):
        resp, _, _ = _run_block(kind, h, q, sz, z[b], valid[b])
        np.testing.assert_allclose(resp.outputs[:n].T, outs[b, :, :n], rtol=0, atol=1e-12)
        np.testing.assert_allclose(resp.outputs[6 : 6 + n].T, outs[b, :, n:], rtol=0, atol=1e-12)
    # NaN in z is a drop-out as well as valid = False.
    nan_z = np.where(valid[:, :, None], z, np.nan)
    step_a = filter_step(np.zeros((3, n)), np.broadcast_to(P0, (3, n, n)), np.ones(3, bool), nan_z[:, 2], True, m, P0)
    step_b = filter_step(
        np.zeros((3, n)), np.broadcast_to(P0, (3, n, n)), np.ones(3, bool), z[:, 2], valid[:, 2], m, P0
    )
    np.testing.assert_array_equal(step_a.next_mean, step_b.next_mean)
