"""Direction fields (``core.direction``): beta from the gradient, its rates by differences, the critical-point rule."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from tsm_analysis.core.direction import Directionless, steepest_descent_direction
from tsm_analysis.core.polar import polar_state

TARGET = np.array([0.5, -0.5])


def _beta_at(t, p0, v, g0, gd):
    # The robot moves at v, the target stands still, the gradient changes at gd: beta at time t.
    polar = polar_state(p0 + v * t, v, TARGET, np.zeros(2))
    return steepest_descent_direction(g0 + gd * t, gd, polar)


def test_beta_is_the_descent_direction_in_polar_components():
    """beta_r = -l . e_r and beta_theta = l . e_theta with l = -g / |g|."""
    # Robot at (1.5, -0.5): e_r = (1, 0), e_theta = (0, 1). g = (3, -4): l = (-0.6, 0.8).
    polar = polar_state([1.5, -0.5], [0.0, 0.0], TARGET, [0.0, 0.0])
    b_r, b_th, b_r_dot, b_th_dot = steepest_descent_direction([3.0, -4.0], [0.0, 0.0], polar)
    assert (float(b_r), float(b_th)) == pytest.approx((0.6, 0.8))
    assert (float(b_r_dot), float(b_th_dot)) == (0.0, 0.0)


@given(
    st.floats(-3, 3),
    st.floats(-3, 3),
    st.floats(-2, 2),
    st.floats(-2, 2),
    st.floats(0.5, 3),
    st.floats(-3, 3),
    st.floats(-2, 2),
    st.floats(-2, 2),
)
def test_beta_rates_are_the_time_derivatives(px, py, vx, vy, gmag, gang, gdx, gdy):
    """beta_r' and beta_theta' match central differences of beta along the motion (robot and gradient moving)."""
    p0 = TARGET + np.array([px, py])
    if np.hypot(px, py) < 0.5:
        p0 = TARGET + np.array([0.5 + abs(px), py])
    v, gd = np.array([vx, vy]), np.array([gdx, gdy])
    g0 = gmag * np.array([np.cos(gang), np.sin(gang)])
    _, _, b_r_dot, b_th_dot = _beta_at(0.0, p0, v, g0, gd)
    dt = 1e-6
    ahead, behind = _beta_at(dt, p0, v, g0, gd), _beta_at(-dt, p0, v, g0, gd)
    assert float(b_r_dot) == pytest.approx(float(ahead[0] - behind[0]) / (2 * dt), abs=2e-5)
    assert float(b_th_dot) == pytest.approx(float(ahead[1] - behind[1]) / (2 * dt), abs=2e-5)


def test_at_a_critical_point_everything_is_zero():
    """Where |g| <= grad_tolerance r the four outputs are 0; just above it they are not."""
    polar = polar_state([2.5, -0.5], [0.3, 0.7], TARGET, [0.0, 0.0])  # r = 2
    at = steepest_descent_direction([0.3, 0.4], [1.0, 1.0], polar, grad_tolerance=0.25)  # |g| = 0.25 r
    assert [float(x) for x in at] == [0.0, 0.0, 0.0, 0.0]
    above = steepest_descent_direction([0.3, 0.4], [1.0, 1.0], polar, grad_tolerance=0.24)
    assert (float(above[0]), float(above[1])) == pytest.approx((0.6, -0.8))
    assert float(above[2]) != 0.0 and float(above[3]) != 0.0
    zero = steepest_descent_direction([0.0, 0.0], [1.0, 1.0], polar)  # |g| = 0 <= 0: the default tolerance
    assert [float(x) for x in zero] == [0.0, 0.0, 0.0, 0.0]


def test_a_stack_gets_one_direction_per_robot():
    """Stacked gradients and states give per-robot betas, the critical rule applied robot by robot."""
    polar = polar_state([[1.5, -0.5], [0.5, 1.5]], np.zeros((2, 2)), TARGET, np.zeros(2))
    b_r, b_th, _, _ = steepest_descent_direction([[-2.0, 0.0], [0.0, 0.0]], np.zeros((2, 2)), polar, 0.1)
    np.testing.assert_allclose(b_r, [-1.0, 0.0])
    np.testing.assert_allclose(b_th, [0.0, 0.0], atol=1e-15)


def test_directionless_is_constant_beta_r_and_nothing_else():
    """Directionless gives beta_r everywhere (1 by default), zero beta_theta, rates, L and |grad L|."""
    polar = polar_state(np.zeros((3, 2)) + [1.0, 0.0], np.zeros((3, 2)), np.zeros(2), np.zeros(2))
    d = Directionless(2.5)(polar, None, None, None, None, None, None)
    np.testing.assert_array_equal(d.beta_r, [2.5, 2.5, 2.5])
    for x in (d.beta_theta, d.beta_r_dot, d.beta_theta_dot, d.L, d.grad_L):
        np.testing.assert_array_equal(x, np.zeros(3))
    assert d.clearance is None
    np.testing.assert_array_equal(Directionless()(polar, None, None, None, None, None, None).beta_r, [1.0] * 3)
