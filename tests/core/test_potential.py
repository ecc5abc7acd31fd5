"""Analytic gradients, Hessians and beta' against central finite differences."""

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from tsm_analysis.core.direction import SteepestDescent
from tsm_analysis.core.obstacles import Obstacles, clearance, obstacle_terms
from tsm_analysis.core.polar import polar_state
from tsm_analysis.core.potential import CorrectedPotential, PaperPotential, gradient_rate, make_potential


def scene(power: float) -> Obstacles:
    # Square window |x|, |y| < 6, a disc at the origin, two mobile discs.
    normals = np.array([[-1.0, 0], [1.0, 0], [0, -1.0], [0, 1.0]])
    points = -6.0 * normals
    return Obstacles(
        wall_points=points,
        wall_normals=normals,
        wall_power=np.full(4, power),
        disc_centres=np.array([[0.0, 0.0]]),
        disc_radii=np.array([0.5]),
        mobile_radii=np.array([0.3, 0.2]),
        wall_lambda=np.full(4, 0.1),
        disc_lambda=np.array([0.1]),
        mobile_lambda=np.array([0.1, 0.2]),
    )


coord = st.floats(-4.5, 4.5)


def draw_configuration(data):
    p = np.array([data.draw(coord), data.draw(coord)])
    t = np.array([data.draw(coord), data.draw(coord)])
    c = np.array([[data.draw(coord), data.draw(coord)], [data.draw(coord), data.draw(coord)]])
    return p, t, c


def far_enough(p, c, obs):
    return clearance(obstacle_terms(p, c, obs)) > 0.4


@pytest.mark.parametrize("name", ["paper", "corrected"])
@pytest.mark.parametrize("power", [1.0, 2.0])
@given(data=st.data())
def test_gradient_and_hessians_match_finite_differences(name, power, data):
    obs = scene(power)
    p, t, c = draw_configuration(data)
    assume(far_enough(p, c, obs))
    pot = make_potential(name, obs)
    ev = pot.evaluate(p, t, c)
    h = 1e-6
    eye = np.eye(2)
    grad_fd = np.array(
        [(pot.evaluate(p + h * e, t, c).value - pot.evaluate(p - h * e, t, c).value) / (2 * h) for e in eye]
    )
    scale = 1 + np.abs(ev.gradient).max()
    np.testing.assert_allclose(ev.gradient, grad_fd, atol=1e-5 * scale)
    # Columns of the Hessian blocks: derivative of g along each coordinate.
    for j, e in enumerate(eye):
        dp = (pot.evaluate(p + h * e, t, c).gradient - pot.evaluate(p - h * e, t, c).gradient) / (2 * h)
        dt = (pot.evaluate(p, t + h * e, c).gradient - pot.evaluate(p, t - h * e, c).gradient) / (2 * h)
        hs = 1 + np.abs(ev.hess_p).max()
        np.testing.assert_allclose(ev.hess_p[:, j], dp, atol=1e-4 * hs)
        np.testing.assert_allclose(ev.hess_t[:, j], dt, atol=1e-4 * hs)
        for k in range(2):
            ck_plus, ck_minus = c.copy(), c.copy()
            ck_plus[k] += h * e
            ck_minus[k] -= h * e
            dc = (pot.evaluate(p, t, ck_plus).gradient - pot.evaluate(p, t, ck_minus).gradient) / (2 * h)
            np.testing.assert_allclose(ev.hess_c[k][:, j], dc, atol=1e-4 * hs)
    np.testing.assert_allclose(ev.hess_p, np.swapaxes(ev.hess_p, -1, -2), atol=1e-9 * hs)


@pytest.mark.parametrize("name", ["paper", "corrected"])
@given(data=st.data())
def test_beta_rates_match_finite_differences(name, data):
    """beta_r', beta_theta' (docs/method.md section 5) against d/ds of beta along straight-line motion of everything."""
    obs = scene(1.0)
    p, t, c = draw_configuration(data)
    speed = st.floats(-1.5, 1.5)
    v = np.array([data.draw(speed), data.draw(speed)])
    tv = np.array([data.draw(speed), data.draw(speed)])
    cv = np.array([[data.draw(speed), data.draw(speed)], [data.draw(speed), data.draw(speed)]])
    assume(far_enough(p, c, obs) and np.hypot(*(p - t)) >= 0.3)
    field = SteepestDescent(make_potential(name, obs))

    def at(s):
        ps, ts, cs = p + s * v, t + s * tv, c + s * cv
        return field(polar_state(ps, v, ts, tv), ps, v, ts, tv, cs, cv)

    now = at(0.0)
    assume(now.grad_L >= 0.05)  # near a critical point the direction turns too fast for differences
    h = 1e-6
    b_r_fd = (at(h).beta_r - at(-h).beta_r) / (2 * h)
    b_th_fd = (at(h).beta_theta - at(-h).beta_theta) / (2 * h)
    scale = 1 + abs(now.beta_r_dot) + abs(now.beta_theta_dot)
    assert now.beta_r_dot == pytest.approx(b_r_fd, abs=1e-4 * scale)
    assert now.beta_theta_dot == pytest.approx(b_th_fd, abs=1e-4 * scale)
    assert -1 <= now.beta_r <= 1 and -1 <= now.beta_theta <= 1


def test_paper_minimum_is_off_target_and_corrected_is_on_it():
    obs = scene(1.0)
    t = np.array([2.0, 0.0])
    c = np.array([[-3.0, 3.0], [-3.0, -3.0]])
    paper = PaperPotential(obs).evaluate(t, t, c)
    corrected = CorrectedPotential(obs).evaluate(t, t, c)
    assert np.hypot(*paper.gradient) > 1e-3
    np.testing.assert_allclose(corrected.gradient, 0.0, atol=1e-15)
    assert corrected.value == 0.0


def test_gradient_rate_combines_all_motions():
    obs = scene(2.0)
    pot = PaperPotential(obs)
    p, t, c = np.array([1.0, 2.0]), np.array([-1.0, 0.5]), np.array([[3.0, -2.0], [-3.0, 3.0]])
    v, tv, cv = np.array([0.2, -0.1]), np.array([0.3, 0.4]), np.array([[0.1, 0.0], [0.0, -0.2]])
    h = 1e-6
    fd = (
        pot.evaluate(p + h * v, t + h * tv, c + h * cv).gradient
        - pot.evaluate(p - h * v, t - h * tv, c - h * cv).gradient
    ) / (2 * h)
    np.testing.assert_allclose(gradient_rate(pot.evaluate(p, t, c), v, tv, cv), fd, atol=1e-6)


def test_vectorised_over_a_batch():
    obs = scene(1.0)
    rng = np.random.default_rng(1)
    p = rng.uniform(2, 4, size=(7, 2))
    c = np.broadcast_to([[-3.0, 3.0], [-3.0, -3.0]], (7, 2, 2))
    ev = CorrectedPotential(obs).evaluate(p, np.zeros(2), c)
    assert ev.gradient.shape == (7, 2) and ev.hess_c.shape == (7, 2, 2, 2)
    single = CorrectedPotential(obs).evaluate(p[3], np.zeros(2), c[3])
    np.testing.assert_allclose(ev.gradient[3], single.gradient)


def test_unknown_potential_name():
    with pytest.raises(ValueError, match="potential"):
        make_potential("harmonic", scene(1.0))


@pytest.mark.parametrize("name", ["paper", "corrected"])
@pytest.mark.parametrize("power", [1.0, 2.0])
@given(data=st.data())
def test_hessian_vector_path_equals_the_hessian_blocks(name, power, data):
    """gradient_and_rate (what the controller uses) equals evaluate + gradient_rate."""
    obs = scene(power)
    p, t, c = draw_configuration(data)
    assume(far_enough(p, c, obs))
    speed = st.floats(-2, 2)
    v, tv = np.array([data.draw(speed), data.draw(speed)]), np.array([data.draw(speed), data.draw(speed)])
    cv = np.array([[data.draw(speed), data.draw(speed)], [data.draw(speed), data.draw(speed)]])
    pot = make_potential(name, obs)
    ev = pot.evaluate(p, t, c)
    fast = pot.gradient_and_rate(p, v, t, tv, c, cv)
    assert fast.value == pytest.approx(float(ev.value), rel=1e-12)
    np.testing.assert_allclose(fast.gradient, ev.gradient, rtol=1e-12, atol=1e-12)
    reference = gradient_rate(ev, v, tv, cv)
    np.testing.assert_allclose(fast.gradient_rate, reference, rtol=1e-10, atol=1e-10 * (1 + np.abs(reference).max()))
