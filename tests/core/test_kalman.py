import numpy as np
import pytest
from filterpy.common import Q_discrete_white_noise
from filterpy.kalman import predict, update
from hypothesis import given
from hypothesis import strategies as st

from tsm_analysis.core.kalman import (
    KF_MODELS,
    initial_covariance,
    initial_mean,
    innovation,
    kf_predict,
    kf_update,
    motion_model,
    normalised_error,
    state_dim,
)


def _spd(rng, n):
    A = rng.standard_normal((n, n))
    return A @ A.T + 0.1 * np.eye(n)


@pytest.mark.parametrize("kind", KF_MODELS)
def test_motion_model_structure(kind):
    h, q, sz = 0.02, 0.7, 0.05
    m = motion_model(kind, h, q, sz)
    n = state_dim(kind)
    assert m.F.shape == (n, n) and m.H.shape == (2, n) and m.Q.shape == (n, n)
    # F integrates exactly: a constant-velocity (or constant-acceleration) state moves on it.
    x = np.arange(1.0, n + 1)
    t = 5 * h
    xt = np.linalg.matrix_power(m.F, 5) @ x
    acc = x[4:6] if n == 6 else np.zeros(2)
    np.testing.assert_allclose(xt[:2], x[:2] + x[2:4] * t + 0.5 * acc * t * t, atol=1e-12)
    # Q is filterpy's discrete white noise, and its top-derivative block is q h.
    order = n // 2
    var = q / h if order == 2 else q * h
    np.testing.assert_array_equal(m.Q, Q_discrete_white_noise(order, h, var, block_size=2, order_by_dim=False))
    np.testing.assert_allclose(np.diag(m.Q)[-2:], q * h, rtol=1e-12)
    np.testing.assert_array_equal(m.R, sz**2 * np.eye(2))
    np.testing.assert_array_equal(m.H @ x, x[:2])


def test_motion_model_rejects_bad_arguments():
    with pytest.raises(ValueError, match="kind"):
        motion_model("kf-xx", 0.1, 1.0, 0.1)
    with pytest.raises(ValueError, match="h"):
        motion_model("kf-cv", 0.0, 1.0, 0.1)
    with pytest.raises(ValueError, match="process_noise"):
        motion_model("kf-cv", 0.1, -1.0, 0.1)
    with pytest.raises(ValueError, match="measurement_std"):
        motion_model("kf-ca", 0.1, 1.0, -0.1)


@given(seed=st.integers(0, 2**32 - 1), kind=st.sampled_from(KF_MODELS), valid=st.booleans())
def test_vectorised_steps_equal_filterpy(seed, kind, valid):
    rng = np.random.default_rng(seed)
    n = state_dim(kind)
    m = motion_model(kind, rng.uniform(1e-3, 0.1), rng.uniform(0.0, 5.0), rng.uniform(1e-3, 1.0))
    batch = 3
    x = rng.standard_normal((batch, n))
    P = np.stack([_spd(rng, n) for _ in range(batch)])
    z = rng.standard_normal((batch, 2))
    xp, Pp = kf_predict(x, P, m.F, m.Q)
    xu, Pu = kf_update(xp, Pp, z, m.H, m.R, valid=np.full(batch, valid))
    for b in range(batch):
        fx, fP = predict(x[b], P[b], m.F, m.Q)
        np.testing.assert_allclose(xp[b], fx, rtol=0, atol=1e-12)
        np.testing.assert_allclose(Pp[b], fP, rtol=0, atol=1e-12 * max(1.0, np.abs(fP).max()))
        if valid:
            fx, fP = update(fx, fP, z[b], m.R, m.H)
        np.testing.assert_allclose(xu[b], fx, rtol=0, atol=1e-12 * max(1.0, np.abs(fx).max()))
        np.testing.assert_allclose(Pu[b], fP, rtol=0, atol=1e-12 * max(1.0, np.abs(fP).max()))


def test_update_skips_nan_measurements_and_broadcasts():
    m = motion_model("kf-cv", 0.1, 1.0, 0.1)
    x = np.zeros((2, 4))
    P = np.broadcast_to(np.eye(4), (2, 4, 4))
    z = np.array([[1.0, 1.0], [np.nan, 0.5]])
    xu, Pu = kf_update(x, P, z, m.H, m.R)
    np.testing.assert_array_equal(xu[1], x[1])
    np.testing.assert_array_equal(Pu[1], P[1])
    assert np.all(np.isfinite(xu)) and xu[0, 0] > 0.9 and Pu[0, 0, 0] < 0.011


def test_normalised_error_and_innovation():
    rng = np.random.default_rng(3)
    C = _spd(rng, 4)
    e = rng.standard_normal((5, 4))
    np.testing.assert_allclose(normalised_error(e, C), [v @ np.linalg.solve(C, v) for v in e], rtol=1e-12)
    m = motion_model("kf-ca", 0.1, 1.0, 0.2)
    x, P, z = rng.standard_normal(6), _spd(rng, 6), rng.standard_normal(2)
    y, S = innovation(x, P, z, m.H, m.R)
    np.testing.assert_allclose(y, z - x[:2])
    np.testing.assert_allclose(S, P[:2, :2] + 0.04 * np.eye(2))


def test_initialisation():
    P0 = initial_covariance("kf-ca", 0.1, 2.0, 3.0)
    np.testing.assert_allclose(np.diag(P0), [0.01, 0.01, 4.0, 4.0, 9.0, 9.0], rtol=1e-15)
    assert initial_covariance("kf-cv", 0.1, 2.0, 3.0).shape == (4, 4)
    np.testing.assert_array_equal(initial_mean([[1.0, 2.0]], 4), [[1.0, 2.0, 0.0, 0.0]])
