"""Target motions (``core.targets``) at hand-picked times: positions, velocities and accelerations."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from tsm_analysis.core.targets import CircleTarget, LineTarget, StationaryTarget, WaypointTarget


def test_a_stationary_target_stands_still():
    """Constant position, zero velocity and acceleration, one row per time."""
    s = StationaryTarget((2.0, -1.0))(np.array([0.0, 1.0, 5.0]))
    np.testing.assert_array_equal(s.position, [[2.0, -1.0]] * 3)
    np.testing.assert_array_equal(s.velocity, np.zeros((3, 2)))
    np.testing.assert_array_equal(s.acceleration, np.zeros((3, 2)))
    assert StationaryTarget((2.0, -1.0))(0.0).position.shape == (2,)


def test_a_circle_target_at_quarter_turns():
    """Radius 2 round (1, 1) at 0.5 rad/s from phase pi/2: at t = pi it has turned a quarter, anticlockwise."""
    target = CircleTarget((1.0, 1.0), 2.0, 0.5, np.pi / 2)
    s = target(0.0)
    np.testing.assert_allclose(s.position, [1.0, 3.0], atol=1e-12)
    np.testing.assert_allclose(s.velocity, [-1.0, 0.0], atol=1e-12)  # R w along -x
    np.testing.assert_allclose(s.acceleration, [0.0, -0.5], atol=1e-12)  # R w^2 towards the centre
    s = target(np.pi)
    np.testing.assert_allclose(s.position, [-1.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(s.velocity, [0.0, -1.0], atol=1e-12)
    np.testing.assert_allclose(s.acceleration, [0.5, 0.0], atol=1e-12)
    np.testing.assert_allclose(CircleTarget((0.0, 0.0), 1.0, 1.0)(0.0).position, [1.0, 0.0])  # phase 0 by default


def test_a_line_target_moves_at_its_velocity():
    """start + velocity t, the velocity itself, zero acceleration."""
    s = LineTarget((1.0, 2.0), (0.5, -1.0))(np.array([0.0, 2.0]))
    np.testing.assert_allclose(s.position, [[1.0, 2.0], [2.0, 0.0]])
    np.testing.assert_allclose(s.velocity, [[0.5, -1.0], [0.5, -1.0]])
    np.testing.assert_array_equal(s.acceleration, np.zeros((2, 2)))


WAY = WaypointTarget(((0.0, 0.0), (2.0, 0.0), (2.0, 4.0)), (1.0, 2.0, 4.0))


@pytest.mark.parametrize(
    ("t", "position", "velocity"),
    [
        (0.0, (0.0, 0.0), (0.0, 0.0)),  # waits at the first point before its time
        (1.0, (0.0, 0.0), (2.0, 0.0)),  # leaves it at its time
        (1.5, (1.0, 0.0), (2.0, 0.0)),
        (2.0, (2.0, 0.0), (0.0, 2.0)),  # the next segment's velocity from the waypoint on
        (3.0, (2.0, 2.0), (0.0, 2.0)),
        (4.0, (2.0, 4.0), (0.0, 0.0)),  # arrived: waits
        (9.0, (2.0, 4.0), (0.0, 0.0)),
    ],
)
def test_waypoints_are_joined_by_straight_segments(t, position, velocity):
    """Piecewise-linear position, the segment's velocity, 0 before the first and from the last time on."""
    s = WAY(t)
    np.testing.assert_allclose(s.position, position)
    np.testing.assert_allclose(s.velocity, velocity)
    np.testing.assert_array_equal(s.acceleration, [0.0, 0.0])


@given(st.floats(-5.0, 5.0), st.floats(0.1, 3.0), st.floats(-2.0, 2.0), st.floats(-3.0, 3.0))
def test_circle_velocity_and_acceleration_are_the_derivatives(t, radius, omega, phase):
    """The circle's velocity and acceleration match central differences of its position and velocity."""
    target, dt = CircleTarget((0.5, -0.5), radius, omega, phase), 1e-6
    ahead, behind = target(t + dt), target(t - dt)
    np.testing.assert_allclose(target(t).velocity, (ahead.position - behind.position) / (2 * dt), atol=1e-6)
    np.testing.assert_allclose(target(t).acceleration, (ahead.velocity - behind.velocity) / (2 * dt), atol=1e-6)


@given(
    t=st.floats(-5.0, 50.0),
    kind=st.sampled_from(["stationary", "circle", "line", "waypoints"]),
    a=st.floats(-3.0, 3.0),
    b=st.floats(0.1, 3.0),
)
def test_the_motion_at_one_time_equals_the_vectorised_motion_bit_for_bit(t, kind, a, b):
    """Target.at, the ideal engine's one-time form, gives the values of target(t) exactly."""
    target = {
        "stationary": StationaryTarget((a, b)),
        "circle": CircleTarget((a, -b), b, a / 3, b),
        "line": LineTarget((a, b), (b, -a)),
        "waypoints": WaypointTarget(((0.0, 0.0), (a, b), (b, a)), (0.0, b, 2 * b)),
    }[kind]
    state = target(t)
    expected = np.concatenate([state.position, state.velocity, state.acceleration])
    got = np.array(target.at(t))
    np.testing.assert_array_equal(got, expected)
