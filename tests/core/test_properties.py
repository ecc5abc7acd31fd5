"""Hypothesis properties of the method over random parameters (issue 5).

Documented ranges (each test states its own): ranges r0 in [0.2, 4], beta_r in
[0.5, 2], K in [0.5, 3], target speeds up to 1, every (m, n) of the studies.
Simulations use the batch engine at h = 1e-3.
"""

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from tsm_analysis.core.direction import SteepestDescent
from tsm_analysis.core.obstacles import Obstacles, obstacle_terms
from tsm_analysis.core.polar import (
    cartesian_acceleration,
    cartesian_state,
    polar_acceleration,
    polar_state,
)
from tsm_analysis.core.potential import make_potential
from tsm_analysis.studies import convergence

H = 1e-3
unit = st.floats(-1.0, 1.0)


# ------------------------------------------------------------ kinematics ----


@given(
    p=st.tuples(st.floats(-10, 10), st.floats(-10, 10)).map(np.array),
    v=st.tuples(st.floats(-5, 5), st.floats(-5, 5)).map(np.array),
    t=st.tuples(st.floats(-10, 10), st.floats(-10, 10)).map(np.array),
    tv=st.tuples(st.floats(-5, 5), st.floats(-5, 5)).map(np.array),
)
def test_polar_transform_round_trips(p, v, t, tv):
    assume(np.hypot(*(p - t)) > 1e-3)
    ps = polar_state(p, v, t, tv)
    p2, v2 = cartesian_state(ps.r, ps.theta, ps.r_dot, ps.theta_dot, t, tv)
    np.testing.assert_allclose(p2, p, atol=1e-9)
    np.testing.assert_allclose(v2, v, atol=1e-9)


@given(
    d=st.tuples(st.floats(-5, 5), st.floats(-5, 5)).map(np.array),
    w=st.tuples(st.floats(-3, 3), st.floats(-3, 3)).map(np.array),
    ta=st.tuples(st.floats(-2, 2), st.floats(-2, 2)).map(np.array),
    u_r=st.floats(-5, 5),
    u_th=st.floats(-5, 5),
)
def test_cartesian_acceleration_inverts_the_polar_kinematics(d, w, ta, u_r, u_th):
    """With a = cartesian_acceleration(u), the true motion has r'' = u_r and theta'' = u_theta."""
    assume(np.hypot(*d) > 0.1)
    tp, tv = np.array([0.3, -0.2]), np.array([0.5, 0.1])
    p, v = tp + d, tv + w
    ps = polar_state(p, v, tp, tv)
    a = cartesian_acceleration(u_r, u_th, ps, ta)
    np.testing.assert_allclose(polar_acceleration(a, ps, ta), (u_r, u_th), atol=1e-9)
    # Second differences of the exact motion under constant a and t''.
    delta = 1e-4
    r, th = [], []
    for s in (-delta, 0.0, delta):
        q = polar_state(p + v * s + 0.5 * a * s**2, v + a * s, tp + tv * s + 0.5 * ta * s**2, tv + ta * s)
        r.append(q.r)
        th.append(q.theta)
    th = np.unwrap(th)
    assert (r[2] - 2 * r[1] + r[0]) / delta**2 == pytest.approx(u_r, abs=2e-3 * (1 + abs(u_r)))
    assert (th[2] - 2 * th[1] + th[0]) / delta**2 == pytest.approx(u_th, abs=2e-3 * (1 + abs(u_th)))


# --------------------------------------------------------------- reaching ----


# -------------------------------------------------------------- t_f formula ----


# ------------------------------------------------------------ singularity ----


# --------------------------------------------------------- L in tracking ----

OBSTACLES = Obstacles(
    wall_points=np.array([[6.0, 0.0], [0.0, -6.0]]),
    wall_normals=np.array([[-1.0, 0.0], [0.0, 1.0]]),
    wall_power=np.array([1.0, 1.0]),
    disc_centres=np.array([[0.0, 0.0]]),
    disc_radii=np.array([0.5]),
    wall_lambda=np.full(2, 0.1),
    disc_lambda=np.full(1, 0.1),
)


@given(
    p=st.tuples(st.floats(-5.5, 5.5), st.floats(-5.5, 5.5)).map(np.array),
    t=st.tuples(st.floats(-5.0, 5.0), st.floats(-5.0, 5.0)).map(np.array),
    potential=st.sampled_from(["paper", "corrected"]),
    mn=st.sampled_from(convergence.EXPONENTS),
)
def test_L_decreases_on_the_sliding_surface_away_from_the_target(p, t, potential, mn):
    """In tracking mode L' = -|g| (l_r^2 r^(m/n) + l_th^2 r) < 0 wherever g != 0 (stationary target)."""
    m, n = mn
    assume(np.min(obstacle_terms(p, np.zeros((0, 2)), OBSTACLES).distance) > 0.05)
    assume(np.hypot(*(p - t)) > 1e-2)
    pot = make_potential(potential, OBSTACLES)
    field = SteepestDescent(pot, grad_tolerance=0.0)
    zero = np.zeros(2)
    ps = polar_state(p, zero, t, zero)
    d = field(ps, p, zero, t, zero, np.zeros((0, 2)), np.zeros((0, 2)))
    assume(float(d.grad_L) > 1e-9)
    r = ps.r
    v = -d.beta_r * r ** (m / n) * ps.e_r + r * d.beta_theta * ps.e_theta  # S1 = S2 = 0
    g = pot.evaluate(p, t, np.zeros((0, 2))).gradient
    L_dot = float(g @ v)
    l_r, l_th = -d.beta_r, d.beta_theta
    assert L_dot == pytest.approx(-d.grad_L * (l_r**2 * r ** (m / n) + l_th**2 * r), rel=1e-9, abs=1e-15)
    assert L_dot < 0
