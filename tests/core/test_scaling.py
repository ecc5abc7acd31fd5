"""ClearanceScaling: the paper's section 6 remedy, its beta' terms against finite differences."""

import dataclasses

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from tsm_analysis.core.direction import Directionless, SteepestDescent
from tsm_analysis.core.obstacles import Obstacles, obstacle_terms
from tsm_analysis.core.polar import polar_state
from tsm_analysis.core.potential import make_potential
from tsm_analysis.core.scaling import ClearanceScaling, clearance_rate, scaling_factor
from tsm_analysis.scenario import load_scenario
from tsm_analysis.scenario.plan import robot_field

OBSTACLES = Obstacles(
    wall_points=np.array([[6.0, 0.0], [0.0, -6.0]]),
    wall_normals=np.array([[-1.0, 0.0], [0.0, 1.0]]),
    wall_power=np.array([1.0, 2.0]),
    disc_centres=np.array([[0.0, 0.0]]),
    disc_radii=np.array([0.8]),
    mobile_radii=np.array([0.5]),
    wall_lambda=np.full(2, 0.1),
    disc_lambda=np.full(1, 0.1),
    mobile_lambda=np.full(1, 0.1),
)
DISTANCE = 1.5


def motion(t, p0, v0, a, tp0, tv, c0, cv):
    """Positions and velocities at time t of the robot (constant a), target and mobile disc."""
    p = p0 + v0 * t + 0.5 * a * t**2
    v = v0 + a * t
    tp = tp0 + tv * t + 0.5 * np.array([0.1, -0.2]) * t**2
    tvel = tv + np.array([0.1, -0.2]) * t
    return p, v, tp, tvel, (c0 + cv * t)[None, :], cv[None, :]


def evaluate(field, t, args):
    p, v, tp, tv, c, cv = motion(t, *args)
    return field(polar_state(p, v, tp, tv), p, v, tp, tv, c, cv)


vec = st.tuples(st.floats(-1.0, 1.0), st.floats(-1.0, 1.0)).map(np.array)


@settings(max_examples=80)
@given(
    p0=st.tuples(st.floats(-5.0, 5.5), st.floats(-5.5, 5.0)).map(np.array),
    v0=vec,
    a=vec,
    tp0=st.tuples(st.floats(-4.0, 4.0), st.floats(-4.0, 4.0)).map(np.array),
    tv=vec,
    c0=st.tuples(st.floats(-4.0, 4.0), st.floats(-4.0, 4.0)).map(np.array),
    cv=vec,
    potential=st.sampled_from(["paper", "corrected"]),
)
def test_scaled_beta_rates_match_finite_differences(p0, v0, a, tp0, tv, c0, cv, potential):
    args = (p0, v0, a, tp0, tv, c0, cv)
    p, v, tp, tvel, c, cvel = motion(0.0, *args)
    terms = obstacle_terms(p, c, OBSTACLES)
    dist = np.sort(terms.distance)
    assume(0.05 < dist[0] < DISTANCE - 0.05)  # the scaling is active and smooth
    assume(dist[1] - dist[0] > 0.05)  # one nearest obstacle throughout the difference
    assume(np.hypot(*(p - tp)) > 0.2)
    inner = SteepestDescent(make_potential(potential, OBSTACLES), grad_tolerance=0.0)
    field = ClearanceScaling(inner, OBSTACLES, DISTANCE)
    d0 = evaluate(field, 0.0, args)
    assume(float(d0.grad_L) > 1e-3)
    delta = 1e-5
    plus, minus = evaluate(field, delta, args), evaluate(field, -delta, args)
    fd_r = (plus.beta_r - minus.beta_r) / (2 * delta)
    fd_th = (plus.beta_theta - minus.beta_theta) / (2 * delta)
    scale = 1.0 + abs(fd_r) + abs(fd_th)
    assert abs(d0.beta_r_dot - fd_r) <= 1e-4 * scale
    assert abs(d0.beta_theta_dot - fd_th) <= 1e-4 * scale


@given(c=st.floats(1e-3, 3.0), D=st.floats(0.1, 2.0))
def test_scaling_factor_derivative_and_range(c, D):
    sigma, sigma_prime = scaling_factor(c, D)
    assert 0.0 <= sigma <= 1.0
    delta = 1e-7
    fd = (scaling_factor(c + delta, D)[0] - scaling_factor(c - delta, D)[0]) / (2 * delta)
    assert abs(sigma_prime - fd) <= 1e-6 + 10 * delta / D**2  # sigma'' jumps at c = D
    if c >= D:
        assert sigma == 1.0 and sigma_prime == 0.0


@given(p0=st.tuples(st.floats(-5.0, 5.5), st.floats(-5.5, 5.0)).map(np.array), v0=vec, c0=vec, cv=vec)
def test_clearance_rate_matches_finite_differences(p0, v0, c0, cv):
    c0 = 3.0 * c0
    dist = np.sort(obstacle_terms(p0, c0[None, :], OBSTACLES).distance)
    assume(dist[0] > 0.05 and dist[1] - dist[0] > 0.01)
    gap, gap_dot = clearance_rate(p0, v0, c0[None, :], cv[None, :], OBSTACLES)
    delta = 1e-6

    def gap_at(t):
        return clearance_rate(p0 + v0 * t, v0, (c0 + cv * t)[None, :], cv[None, :], OBSTACLES)[0]

    assert gap == pytest.approx(dist[0])
    assert gap_dot == pytest.approx((gap_at(delta) - gap_at(-delta)) / (2 * delta), abs=1e-6)


def test_far_from_obstacles_the_field_is_unchanged():
    inner = SteepestDescent(make_potential("paper", OBSTACLES), grad_tolerance=0.0)
    field = ClearanceScaling(inner, OBSTACLES, 0.5)
    args = (
        np.array([3.0, 3.0]),
        np.array([0.3, -0.2]),
        np.zeros(2),
        np.array([-2.0, 2.5]),
        np.zeros(2),
        np.array([-3.0, -3.0]),
        np.zeros(2),
    )
    a, b = evaluate(field, 0.0, args), evaluate(inner, 0.0, args)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_allclose(x, y)


def test_scaling_vanishes_at_contact_and_batches():
    field = ClearanceScaling(Directionless(1.0), OBSTACLES, np.array([[1.0], [2.0]]))
    p = np.array([[[1.2, 0.0]], [[1.2, 0.0]]])  # clearance 0.4 from the disc
    zero = np.zeros_like(p)
    mob = np.full((2, 1, 1, 2), 4.0)
    out = field(polar_state(p, zero, zero + 3.0, zero), p, zero, zero + 3.0, zero, mob, np.zeros_like(mob))
    expected = [scaling_factor(0.4, D)[0] for D in (1.0, 2.0)]
    np.testing.assert_allclose(out.beta_r[:, 0], expected)
    p_contact = np.array([0.8, 0.0])
    gap, _ = clearance_rate(p_contact, np.zeros(2), mob[0, 0], np.zeros((1, 2)), OBSTACLES)
    assert scaling_factor(gap, 1.0)[0] == pytest.approx(0.0, abs=1e-12)


def test_distance_is_validated():
    with pytest.raises(ValueError, match="distance"):
        ClearanceScaling(Directionless(), OBSTACLES, 0.0)


def test_scenario_wires_the_scaling():
    sc = load_scenario("disc")
    assert isinstance(robot_field(sc, 0), SteepestDescent)
    scaled = sc.replace(field=dataclasses.replace(sc.field, b_scaling="clearance", scaling_distance=0.7))
    field = robot_field(scaled, 0)
    assert isinstance(field, ClearanceScaling) and float(field.distance) == 0.7
    with pytest.raises(ValueError, match="field.b_scaling"):
        sc.replace(field=dataclasses.replace(sc.field, b_scaling="bogus"))
    with pytest.raises(ValueError, match="field.scaling_distance"):
        sc.replace(field=dataclasses.replace(sc.field, b_scaling="clearance", scaling_distance=-1.0))
