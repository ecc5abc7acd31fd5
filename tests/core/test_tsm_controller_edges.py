"""``core.tsm.tsm_controller`` with other robots, a moving target, boundary layers and clearances at the edges."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from tsm_analysis.core.contact import NO_CONTACT
from tsm_analysis.core.direction import Direction, DirectionField, Directionless
from tsm_analysis.core.obstacles import CLEARANCE_FAR, Obstacles
from tsm_analysis.core.tsm import CAPTURED, DIVERGED, ControlInput, TSMGains, hold_acceleration, tsm_controller

E_R, E_TH = np.array([0.6, 0.8]), np.array([-0.8, 0.6])
MOBILE = Obstacles(mobile_radii=[1.0], mobile_lambda=1.0)
DISC = Obstacles(disc_centres=[[0.0, 0.0]], disc_radii=[1.0], disc_lambda=1.0)


def control(p, v=(0.0, 0.0), tp=(0.0, 0.0), tv=(0.0, 0.0), ta=(0.0, 0.0), mc=None, mv=None, obs=None, gains=None,
            field=None, **kw):  # fmt: skip
    mc = np.zeros((0, 2)) if mc is None else np.asarray(mc, float)
    mv = np.zeros_like(mc) if mv is None else np.asarray(mv, float)
    field, obs, gains = field or Directionless(1.0), obs or Obstacles(), gains or TSMGains()
    return tsm_controller(ControlInput(p, v, tp, tv, ta, mc, mv), field, obs, gains, **kw)


def test_the_clearance_counts_the_other_robots():
    """With a field that reports no clearance, the other robots' discs enter it at their current centres."""
    out = control((-3.0, 0.0), tp=(5.0, 0.0), mc=[[0.0, 0.0]], obs=MOBILE)
    assert float(out.clearance) == pytest.approx(2.0)
    touching = control((-3.0, 0.0), tp=(5.0, 0.0), mc=[[-2.5, 0.0]], obs=MOBILE)
    assert float(touching.halt_at) == 0.0 and np.all(touching.acceleration == 0.0)


def test_a_sampled_step_towards_another_robot_halts_on_the_relative_segment():
    """h = 0.1, the other robot at (0, 0) coming at (-20, 0): contact where the relative segment reaches radius 1."""
    h, gains = 0.1, TSMGains(sample_time=0.1)
    out = control((-3.0, 0.0), (20.0, 0.0), (5.0, 0.0), mc=[[0.0, 0.0]], mv=[[-20.0, 0.0]], obs=MOBILE, gains=gains)
    rel = h * np.array([20.0, 0.0]) + 0.5 * h * h * out.acceleration - h * np.array([-20.0, 0.0])
    # |(-3, 0) + s rel| = 1: |rel|^2 s^2 - 6 rel_x s + 8 = 0, the smaller root.
    a, b = rel @ rel, -6.0 * rel[0]
    assert float(out.halt_at) == pytest.approx((-b - np.sqrt(b * b - 32.0 * a)) / (2 * a))
    assert 0.4 < float(out.halt_at) < 0.6


class Reporting(DirectionField):
    """A field with constant beta that reports its own clearance."""

    def __init__(self, clearance):
        self.clearance = clearance

    def __call__(self, polar, *args):
        z = np.zeros_like(polar.r)
        return Direction(z + 1.0, z, z, z, z, z, z + self.clearance)


def test_a_clearance_the_field_reports_is_used_as_it_is():
    """The controller takes the field's clearance rather than computing its own; 0.5 is free, 0 is contact."""
    out = control((3.0, 4.0), field=Reporting(0.5), obs=DISC)
    assert float(out.clearance) == 0.5 and float(out.halt_at) == NO_CONTACT
    assert float(control((3.0, 4.0), field=Reporting(0.0)).halt_at) == 0.0


def test_capture_needs_a_free_robot_and_a_positive_clearance():
    """Inside the stop radius with clearance 0.5 it is captured; on an obstacle's rim (clearance 0) contact wins."""
    gains = TSMGains(stop_radius=10.0)
    assert float(control((3.0, 4.0), field=Reporting(0.5), gains=gains).halt_at) == CAPTURED
    assert float(control((3.0, 4.0), field=Reporting(0.0), gains=gains).halt_at) == 0.0


def test_the_hold_law_with_a_moving_target_and_both_feed_forward_axes():
    """Held: the command is the hold law on d = p - t, w = v - t', plus both components of t''."""
    gains = TSMGains(hold_radius=0.5)
    p, v, tp, tv = np.array([1.15, 1.2]), np.array([0.6, -0.8]), np.array([1.0, 1.0]), np.array([0.5, -0.5])
    out = control(p, v, tp, tv, ta=(0.3, -0.7), gains=gains)
    np.testing.assert_allclose(out.acceleration, hold_acceleration(p - tp, v - tv, 1.0, gains) + [0.3, -0.7])


@pytest.mark.parametrize("surface", ["tsm", "cartesian-tsm"])
def test_a_boundary_layer_uses_phi(surface):
    """sat with phi = 2 (S inside the layer) gives -K S / phi, not -K sgn(S)."""
    gains = TSMGains(switching="sat", phi=10.0, surface=surface)
    out = control((3.0, 4.0), gains=gains)
    assert float(out.S1) == pytest.approx(5.0**0.6 if surface == "tsm" else 3.0**0.6)
    if surface == "tsm":
        assert float(out.u_r) == pytest.approx(-(5.0**0.6) / 10.0)
    else:
        np.testing.assert_allclose(out.acceleration, [-(3.0**0.6) / 10.0, -(4.0**0.6) / 10.0])


def test_the_cartesian_surface_takes_given_switch_values_and_super_twisting():
    """cartesian-tsm: switch = (0.5, -0.5) at rest gives d'' = (-K/2, K/2); super-twisting uses its integrators."""
    out = control((3.0, 4.0), gains=TSMGains(surface="cartesian-tsm", K=2.0), switch=(0.5, -0.5))
    np.testing.assert_allclose(out.acceleration, [-1.0, 1.0])
    st = control((3.0, 4.0), gains=TSMGains(surface="cartesian-tsm", switching="super-twisting", twisting_gain=0.5),
                 twisting=(0.25, -0.25))  # fmt: skip
    np.testing.assert_allclose(st.acceleration, [-(0.5 * 3.0**0.3 - 0.25), -(0.5 * 4.0**0.3 + 0.25)])


def test_each_integrator_rate_follows_its_own_component():
    """S1 > 0 and S2 < 0: the rates are -K sgn(S1) = -K and -K sgn(S2) = +K."""
    out = control((3.0, 4.0), v=-E_TH, gains=TSMGains(K=2.0, switching="super-twisting"), twisting=(0.0, 0.0))
    assert float(out.S1) > 0 > float(out.S2)
    np.testing.assert_allclose(out.twisting_rate, [-2.0, 2.0])


def test_a_clearance_below_one_is_free_in_continuous_time():
    """A robot 0.5 from a disc goes on (NO_CONTACT): only a clearance <= 0 stops it."""
    out = control((1.5, 0.0), tp=(5.0, 0.0), obs=DISC)
    assert float(out.clearance) == pytest.approx(0.5)
    assert float(out.halt_at) == NO_CONTACT and not np.all(out.acceleration == 0.0)


def test_overflow_in_one_robot_of_a_stack_leaves_the_other_and_warns_nothing():
    """One robot's absurd state is diverged with zeroed diagnostics; the other's are kept; no float warnings."""
    p = np.array([[3e300, 4e300], [3.0, 4.0]])
    v = np.array([[1e300, 0.0], [0.0, 0.0]])
    gains = TSMGains(divergence_limit=np.inf)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        out = tsm_controller(
            ControlInput(p, v, np.zeros(2), np.zeros(2), np.zeros(2), np.zeros((2, 0, 2)), np.zeros((2, 0, 2))),
            Directionless(1.0),
            DISC,
            gains,
        )
    np.testing.assert_array_equal(out.halt_at, [DIVERGED, NO_CONTACT])
    assert float(out.r[0]) == 0.0 and float(out.r[1]) == pytest.approx(5.0)
    assert float(out.clearance[0]) == CLEARANCE_FAR and float(out.clearance[1]) == pytest.approx(4.0)
