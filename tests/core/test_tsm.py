"""The whole controller (``core.tsm.tsm_controller``) and the plant's step on hand-computed cases."""

from __future__ import annotations

import numpy as np
import pytest

from tsm_analysis.core.contact import NO_CONTACT
from tsm_analysis.core.direction import Direction, DirectionField, Directionless
from tsm_analysis.core.obstacles import CLEARANCE_FAR, Obstacles
from tsm_analysis.core.plant import halting_step, zoh_step
from tsm_analysis.core.tsm import (
    CAPTURED,
    DIVERGED,
    ControlInput,
    ControlOutput,
    TSMGains,
    hold_acceleration,
    tsm_controller,
    with_others_steps,
)

NONE = np.zeros((0, 2))
FREE = Obstacles()
E_R, E_TH = np.array([0.6, 0.8]), np.array([-0.8, 0.6])  # the robot at (3, 4) from a target at the origin
P = np.array([3.0, 4.0])
Q = 5.0**0.6  # r^(m/n) at r = 5


def control(p=P, v=(0.0, 0.0), tp=(0.0, 0.0), tv=(0.0, 0.0), ta=(0.0, 0.0), gains=None, field=None, obs=FREE, **kw):
    gains = TSMGains() if gains is None else gains
    field = Directionless(1.0) if field is None else field
    return tsm_controller(ControlInput(p, v, tp, tv, ta, NONE, NONE), field, obs, gains, **kw)


def test_at_rest_the_command_points_at_the_target():
    """r = 5, r' = 0: S1 = r^(3/5), S2 = 0, u_r = -K, u_theta = 0, so a = -K e_r plus the target's acceleration."""
    out = control(ta=(0.1, 0.2))
    assert float(out.r) == pytest.approx(5.0)
    assert (float(out.S1), float(out.S2)) == pytest.approx((Q, 0.0))
    assert (float(out.u_r), float(out.u_theta)) == pytest.approx((-1.0, 0.0))
    np.testing.assert_allclose(out.acceleration, -E_R + [0.1, 0.2])
    assert (float(out.beta_r), float(out.beta_theta), float(out.L), float(out.grad_L)) == (1.0, 0.0, 0.0, 0.0)
    assert float(out.clearance) == CLEARANCE_FAR and float(out.halt_at) == NO_CONTACT
    assert out.twisting_rate is None
    # Without feed-forward the target's acceleration is left out.
    np.testing.assert_allclose(control(ta=(0.1, 0.2), gains=TSMGains(feedforward=False)).acceleration, -E_R)


def test_a_turning_robot_gets_the_polar_kinematics():
    """r' = 0, theta' = 0.2 (moving target): a = t'' + (u_r - r theta'^2) e_r + (r u_theta + 2 r' theta') e_theta."""
    tv = np.array([0.5, -0.5])
    out = control(v=tv + E_TH, tv=tv, ta=(0.0, 1.0), gains=TSMGains(K=2.0))
    assert (float(out.S1), float(out.S2)) == pytest.approx((Q, 0.2))
    assert (float(out.u_r), float(out.u_theta)) == pytest.approx((-2.0, -2.0))
    want = np.array([0.0, 1.0]) + (-2.0 - 5.0 * 0.04) * E_R + (5.0 * -2.0) * E_TH
    np.testing.assert_allclose(out.acceleration, want)


def test_the_law_cancels_r_dot_and_its_power_of_r():
    """r' = -1: u_r = -K sgn(S1) - beta_r (m/n) r^((m-n)/n) r' with S1 = -1 + r^(m/n)."""
    out = control(v=-E_R)
    assert float(out.S1) == pytest.approx(-1.0 + Q)
    assert float(out.u_r) == pytest.approx(-1.0 + 0.6 * 5.0 ** (-0.4))


def test_given_switch_values_replace_the_switching_function():
    """switch = (sw1, sw2) is used as given: u_r = -K sw1, u_theta = -K sw2 at rest."""
    out = control(gains=TSMGains(K=3.0), switch=(0.5, -0.25))
    assert (float(out.u_r), float(out.u_theta)) == pytest.approx((-1.5, 0.75))


class Fixed(DirectionField):
    """A field with given parameters and rates (and no clearance of its own)."""

    def __init__(self, b_r, b_th, b_r_dot, b_th_dot):
        self.values = (b_r, b_th, b_r_dot, b_th_dot)

    def __call__(self, polar, *args):
        z = np.zeros_like(polar.r)
        return Direction(*(z + x for x in self.values), z + 7.0, z + 0.5)


def test_the_fields_parameters_and_rates_enter_the_law():
    """beta_r' r^(m/n) is subtracted from u_r and beta_theta' added to u_theta; L and |grad L| are reported."""
    out = control(field=Fixed(2.0, 0.25, 0.5, 0.125))
    assert (float(out.S1), float(out.S2)) == pytest.approx((2.0 * Q, -0.25))
    assert float(out.u_r) == pytest.approx(-1.0 - 0.5 * Q)
    assert float(out.u_theta) == pytest.approx(1.0 + 0.125)
    assert (float(out.beta_r), float(out.beta_theta), float(out.L), float(out.grad_L)) == (2.0, 0.25, 7.0, 0.5)


def test_the_other_surfaces_report_their_own_components():
    """linear: S1 = r' + beta_r r; fast-tsm adds alpha r; cartesian-tsm reports S_x, S_y and its polar r'', theta''."""
    assert float(control(gains=TSMGains(surface="linear")).S1) == pytest.approx(5.0)
    fast = control(gains=TSMGains(surface="fast-tsm", alpha=0.5))
    assert float(fast.S1) == pytest.approx(2.5 + Q)
    cart = control(ta=(0.1, 0.0), gains=TSMGains(surface="cartesian-tsm"))
    assert (float(cart.S1), float(cart.S2)) == pytest.approx((3.0**0.6, 4.0**0.6))
    # Both axes above their surface: d'' = (-K, -K), then r'' = d'' . e_r and theta'' = d'' . e_theta / r.
    np.testing.assert_allclose(cart.acceleration, [-0.9, -1.0])
    assert (float(cart.u_r), float(cart.u_theta)) == pytest.approx((-1.4, 0.2 / 5.0))


def test_inside_the_hold_radius_the_hold_law_acts():
    """r < hold_radius: the command is the hold law's plus t''; u_r is its radial part and u_theta 0."""
    gains = TSMGains(hold_radius=0.5)
    p, v = np.array([0.15, 0.2]), np.array([0.1, -0.3])
    out = control(p=p, v=v, ta=(0.0, 2.0), gains=gains)
    hold = hold_acceleration(p, v, 1.0, gains)
    np.testing.assert_allclose(out.acceleration, hold + [0.0, 2.0])
    assert float(out.u_r) == pytest.approx(hold @ (p / 0.25))
    assert float(out.u_theta) == 0.0
    no_ff = control(p=p, v=v, ta=(0.0, 2.0), gains=TSMGains(hold_radius=0.5, feedforward=False))
    np.testing.assert_allclose(no_ff.acceleration, hold)
    # At the hold radius itself the polar law acts.
    assert float(control(p=np.array([0.3, 0.4]), gains=gains).u_r) == pytest.approx(-1.0)


def test_a_sampled_step_through_the_target_is_held():
    """With h > 0 the hold law also acts where the coming step passes within the hold radius of the target."""
    gains = TSMGains(hold_radius=0.01, sample_time=0.1)
    through = control(p=np.array([1.0, 0.0]), v=np.array([-20.0, 0.0]), gains=gains)
    assert float(through.u_theta) == 0.0
    np.testing.assert_allclose(through.acceleration, hold_acceleration([1.0, 0.0], [-20.0, 0.0], 1.0, gains))
    # Continuous time: only the range counts, so the polar law acts.
    cont = control(p=np.array([1.0, 0.0]), v=np.array([-20.0, 0.0]), gains=TSMGains(hold_radius=0.01))
    assert float(cont.u_r) == pytest.approx(1.0 + 0.6 * 20.0)  # S1 = -20 + 1 < 0: -K sgn(S1) = +1


def test_a_sampled_command_is_the_end_of_step_velocity_match():
    """h > 0, r' = 0, theta' = 0.2: a = (w_h - w) / h for the polar motion held over the step."""
    h = 0.1
    out = control(v=E_TH, gains=TSMGains(sample_time=h))
    u_r, u_th = -1.0, -1.0
    r_h, r_dot_h = 5.0 + 0.5 * h * h * u_r, h * u_r
    turn = h * 0.2 + 0.5 * h * h * u_th
    theta = np.arctan2(4.0, 3.0) + turn
    w_h = r_dot_h * np.array([np.cos(theta), np.sin(theta)]) + r_h * (0.2 + h * u_th) * np.array(
        [-np.sin(theta), np.cos(theta)]
    )
    np.testing.assert_allclose(out.acceleration, (w_h - E_TH) / h, rtol=1e-12)
    assert float(out.halt_at) == NO_CONTACT


DISC = Obstacles(disc_centres=[[0.0, 0.0]], disc_radii=[1.0], disc_lambda=1.0)


def test_clearance_and_contact_with_an_obstacle():
    """The clearance is computed from the obstacles; in contact (<= 0) the command is zero and halt_at 0."""
    free = control(p=np.array([-3.0, 0.0]), tp=(3.0, 0.0), obs=DISC)
    assert float(free.clearance) == pytest.approx(2.0) and float(free.halt_at) == NO_CONTACT
    for p in ((-0.5, 0.0), (-1.0, 0.0)):  # inside, and on the rim
        hit = control(p=np.array(p), tp=(3.0, 0.0), obs=DISC)
        np.testing.assert_array_equal(hit.acceleration, [0.0, 0.0])
        assert float(hit.halt_at) == 0.0


def test_a_sampled_step_into_an_obstacle_halts_where_it_enters():
    """h > 0: halt_at is the fraction of the step h v + h^2 a / 2 at which the path reaches the disc."""
    h = 0.1
    out = control(
        p=np.array([-3.0, 0.0]), v=np.array([40.0, 0.0]), tp=(3.0, 0.0), obs=DISC, gains=TSMGains(sample_time=h)
    )
    step = h * np.array([40.0, 0.0]) + 0.5 * h * h * out.acceleration
    # |(-3, 0) + s step| = 1: the smaller root of |step|^2 s^2 - 6 step_x s + 8 = 0.
    a, b, c = step @ step, -6.0 * step[0], 8.0
    assert float(out.halt_at) == pytest.approx((-b - np.sqrt(b * b - 4 * a * c)) / (2 * a))
    assert float(out.halt_at) == pytest.approx(0.5, abs=0.01)


def test_a_halted_robot_gets_no_command():
    """halted: zero command, halt_at 0 (not diverged, not captured), diagnostics still reported."""
    out = control(halted=True, gains=TSMGains(stop_radius=10.0))
    np.testing.assert_array_equal(out.acceleration, [0.0, 0.0])
    assert float(out.halt_at) == 0.0 and float(out.r) == pytest.approx(5.0)


@pytest.mark.parametrize(
    ("p", "v", "diverged"),
    [
        ((3.0, 4.0), (0.0, 0.0), False),  # r = 5 = the limit: not beyond it
        ((3.0, 4.1), (0.0, 0.0), True),  # r > 5
        ((0.3, 0.4), (3.0, 4.0), False),  # relative speed 5 = the limit
        ((0.3, 0.4), (3.0, 4.1), True),
        ((np.nan, 0.4), (0.0, 0.0), True),  # not finite
    ],
)
def test_divergence_beyond_the_limit(p, v, diverged):
    """Range or relative speed above divergence_limit (or NaN) is DIVERGED with a zero command; at it, not."""
    out = control(p=np.array(p), v=np.array(v), gains=TSMGains(divergence_limit=5.0))
    assert (float(out.halt_at) == DIVERGED) is diverged
    assert bool(np.all(out.acceleration == 0.0)) is diverged


def test_an_overflowing_law_reports_finite_stand_ins():
    """Where the law overflows the robot counts as diverged and its diagnostics are 0, its clearance CLEARANCE_FAR."""
    out = control(p=np.array([3e300, 4e300]), v=np.array([1e300, 0.0]), gains=TSMGains(divergence_limit=np.inf))
    assert float(out.halt_at) == DIVERGED
    np.testing.assert_array_equal(out.acceleration, [0.0, 0.0])
    assert [float(x) for x in out[1:10]] == [0.0] * 9
    assert float(out.clearance) == CLEARANCE_FAR


def test_a_stop_radius_captures_inside_it():
    """r < stop_radius: CAPTURED and a zero command; at the radius it goes on; contact takes precedence."""
    inside = control(gains=TSMGains(stop_radius=5.001))
    assert float(inside.halt_at) == CAPTURED
    np.testing.assert_array_equal(inside.acceleration, [0.0, 0.0])
    assert float(control(gains=TSMGains(stop_radius=5.0)).halt_at) == NO_CONTACT
    hit = control(p=np.array([-0.5, 0.0]), tp=(0.0, 0.5), obs=DISC, gains=TSMGains(stop_radius=10.0))
    assert float(hit.halt_at) == 0.0


def test_super_twisting_rates_and_switch():
    """sw = (gain |S|^(1/2) sgn S - z) / K; the integrators' rate is -K sgn(S), 0 while held or stopped."""
    gains = TSMGains(K=2.0, switching="super-twisting", twisting_gain=1.5)
    out = control(v=E_TH, gains=gains, twisting=(0.5, -0.25))
    assert float(out.u_r) == pytest.approx(-(1.5 * np.sqrt(Q) - 0.5))
    assert float(out.u_theta) == pytest.approx(-(1.5 * np.sqrt(0.2) + 0.25))
    np.testing.assert_allclose(out.twisting_rate, [-2.0, -2.0])
    stopped = control(v=E_TH, gains=gains, twisting=(0.5, -0.25), halted=True)
    np.testing.assert_array_equal(stopped.twisting_rate, [0.0, 0.0])
    held = control(v=E_TH, gains=TSMGains(K=2.0, switching="super-twisting", hold_radius=6.0), twisting=(0.0, 0.0))
    np.testing.assert_array_equal(held.twisting_rate, [0.0, 0.0])
    with pytest.raises(ValueError, match="^twisting: the super-twisting law needs"):
        control(gains=gains)


def test_a_stack_of_robots_is_one_call():
    """Robots stacked on a leading axis get what each gets alone."""
    p = np.array([[3.0, 4.0], [-0.5, 0.0], [3.0, 4.1]])
    v = np.array([[0.0, 0.0], [0.0, 0.0], [1.0, 0.0]])
    gains = TSMGains(divergence_limit=5.0)
    both = tsm_controller(
        ControlInput(p, v, np.zeros(2), np.zeros(2), np.zeros(2), np.zeros((3, 0, 2)), np.zeros((3, 0, 2))),
        Directionless(1.0),
        DISC,
        gains,
    )
    for k in range(3):
        one = control(p=p[k], v=v[k], obs=DISC, gains=gains)
        np.testing.assert_allclose(both.acceleration[k], one.acceleration)
        assert float(both.halt_at[k]) == float(one.halt_at)
    np.testing.assert_array_equal(both.halt_at, [NO_CONTACT, 0.0, DIVERGED])


MOBILE = Obstacles(mobile_radii=[1.0], mobile_lambda=1.0)


def _out(halt_at: float, acceleration=(0.0, 0.0)) -> ControlOutput:
    z = np.array(0.0)
    return ControlOutput(np.array(acceleration), z, z, z, z, z, z, z, z, z, z, np.array(halt_at))


@pytest.mark.parametrize(
    ("v", "acc", "mv", "ma", "s"),
    [
        ((0.0, 0.0), (0.0, 0.0), (-40.0, 0.0), (0.0, 0.0), 0.5),  # the other's step h v' = (-4, 0)
        ((0.0, 0.0), (0.0, 0.0), (-40.0, 0.0), (-400.0, 0.0), 1 / 3),  # plus h^2 v'' / 2 = (-2, 0)
        ((10.0, 0.0), (0.0, 0.0), (-40.0, 0.0), (0.0, 0.0), 0.4),  # the robot's own step adds (1, 0)
        ((10.0, 0.0), (100.0, 0.0), (-40.0, 0.0), (0.0, 0.0), 2 / 5.5),  # and h^2 a / 2 = (0.5, 0)
        ((0.0, 0.0), (0.0, 0.0), (40.0, 0.0), (0.0, 0.0), NO_CONTACT),  # the other moves away
    ],
)
def test_contact_is_redone_along_the_others_true_steps(v, acc, mv, ma, s):
    """with_others_steps: contact along h v + h^2 a / 2 of the robot against the others' h c' + h^2 c'' / 2."""
    gains = TSMGains(sample_time=0.1)
    out = with_others_steps(_out(NO_CONTACT, acc), [-3.0, 0.0], v, [[0.0, 0.0]], [mv], [ma], MOBILE, gains)
    assert float(out.halt_at) == pytest.approx(s)


def test_a_stopping_robot_keeps_its_verdict_and_continuous_time_has_nothing_to_redo():
    """halt_at <= 0 stays; with h = 0 or no mobile disc the output is returned as it is."""
    gains = TSMGains(sample_time=0.1)
    for verdict in (0.0, DIVERGED, CAPTURED):
        out = with_others_steps(_out(verdict), [-3.0, 0.0], [0, 0], [[0.0, 0.0]], [[-40.0, 0]], [[0, 0]], MOBILE, gains)
        assert float(out.halt_at) == verdict
    same = _out(NO_CONTACT)
    assert (
        with_others_steps(same, [-3.0, 0.0], [0, 0], [[0.0, 0.0]], [[-40.0, 0]], [[0, 0]], MOBILE, TSMGains()) is same
    )
    assert with_others_steps(same, [-3.0, 0.0], [0, 0], NONE, NONE, NONE, FREE, gains) is same


def test_zoh_step_is_exact_for_a_held_command():
    """p + h v + h^2 a / 2 and v + h a."""
    p, v = zoh_step(np.array([1.0, 2.0]), np.array([3.0, -1.0]), np.array([2.0, 4.0]), 0.5)
    np.testing.assert_allclose(p, [1.0 + 1.5 + 0.25, 2.0 - 0.5 + 0.5])
    np.testing.assert_allclose(v, [4.0, 1.0])


@pytest.mark.parametrize(
    ("halt_at", "position", "halts"),
    [
        (NO_CONTACT, (2.75, 2.0), False),  # goes on: the full step
        (1.5, (2.75, 2.0), False),
        (1.0, (2.75, 2.0), True),  # stops at the end of its step
        (0.5, (1.875, 2.0), True),  # half-way along the chord
        (0.0, (1.0, 2.0), True),
        (DIVERGED, (1.0, 2.0), True),  # where it is
        (CAPTURED, (1.0, 2.0), True),
    ],
)
def test_halting_step_stops_along_the_chord(halt_at, position, halts):
    """halt_at <= 1 stops the robot the fraction max(halt_at, 0) along its step's chord with zero velocity."""
    p, v, h = halting_step(np.array([1.0, 2.0]), np.array([3.0, -1.0]), np.array([2.0, 4.0]), 0.5, np.array(halt_at))
    np.testing.assert_allclose(p, position)
    np.testing.assert_allclose(v, [0.0, 0.0] if halts else [4.0, 1.0])
    assert bool(h) is halts
