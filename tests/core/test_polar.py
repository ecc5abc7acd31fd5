import numpy as np
from hypothesis import assume, given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from tsm_analysis.core.polar import (
    cartesian_acceleration,
    cartesian_state,
    polar_acceleration,
    polar_basis,
    polar_state,
)

vec = arrays(float, 2, elements=st.floats(-10, 10))


@given(vec, vec, vec, vec)
def test_polar_round_trip(p, v, t, tv):
    d = np.hypot(*(p - t))
    assume(d >= 1e-3)
    pol = polar_state(p, v, t, tv)
    p2, v2 = cartesian_state(pol.r, pol.theta, pol.r_dot, pol.theta_dot, t, tv)
    np.testing.assert_allclose(p2, p, atol=1e-9)
    np.testing.assert_allclose(v2, v, atol=1e-9)


@given(vec, vec, vec, vec, st.floats(-20, 20), st.floats(-20, 20), vec)
def test_cartesian_acceleration_inverts_polar_kinematics(p, v, t, tv, u_r, u_th, ta):
    assume(np.hypot(*(p - t)) >= 1e-2)
    pol = polar_state(p, v, t, tv)
    a = cartesian_acceleration(u_r, u_th, pol, ta)
    r_dd, th_dd = polar_acceleration(a, pol, ta)
    assert abs(r_dd - u_r) <= 1e-8 * (1 + abs(u_r) + np.abs(a).max())
    assert abs(th_dd - u_th) <= 1e-6 * (1 + abs(u_th) + np.abs(a).max())


def test_polar_kinematics_against_finite_differences():
    # Integrate a known Cartesian path and check r'' and theta'' from the map.
    t = np.array([0.3, 0.2])
    p0, v0, a = np.array([2.0, 1.0]), np.array([-0.4, 0.7]), np.array([0.3, -0.2])
    eps = 1e-4

    def state(s):
        p = p0 + v0 * s + 0.5 * a * s * s
        v = v0 + a * s
        return polar_state(p, v, t, np.zeros(2))

    mid, lo, hi = state(0.0), state(-eps), state(eps)
    r_dd, th_dd = polar_acceleration(a, mid)
    assert abs((hi.r_dot - lo.r_dot) / (2 * eps) - r_dd) < 1e-6
    assert abs((hi.theta_dot - lo.theta_dot) / (2 * eps) - th_dd) < 1e-6


def test_basis_is_orthonormal_and_vectorised():
    th = np.linspace(-4, 4, 17).reshape(17, 1)
    e_r, e_th = polar_basis(th)
    assert e_r.shape == (17, 1, 2)
    np.testing.assert_allclose(np.sum(e_r * e_th, axis=-1), 0.0, atol=1e-15)
    np.testing.assert_allclose(np.hypot(e_r[..., 0], e_r[..., 1]), 1.0)


def test_zero_relative_state_is_finite():
    with np.errstate(all="raise"):
        pol = polar_state(np.zeros(2), np.ones(2), np.zeros(2), np.zeros(2))
    assert pol.r == 0.0
    np.testing.assert_array_equal(pol.e_r, [1.0, 0.0])
    assert np.isfinite(pol.theta_dot)


def test_batch_broadcasting():
    p = np.random.default_rng(0).normal(size=(5, 3, 2))
    pol = polar_state(p, p, np.zeros(2), np.zeros(2))
    assert pol.r.shape == (5, 3)
    np.testing.assert_allclose(pol.r_dot, pol.r)
