"""Contact along a step (``core.contact``) on hand-built segments, walls and discs."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from tsm_analysis.core.contact import NO_CONTACT, closest_approach, step_contact
from tsm_analysis.core.obstacles import Obstacles

FLOOR = Obstacles(wall_points=[[0.0, 0.0]], wall_normals=[[0.0, 1.0]], wall_power=1.0, wall_lambda=1.0)
DISC = Obstacles(disc_centres=[[0.0, 0.0]], disc_radii=[1.0], disc_lambda=1.0)
MOBILE = Obstacles(mobile_radii=[1.0], mobile_lambda=1.0)
NONE = np.zeros((0, 2))
# A wall 10 below the origin and a unit disc at it; the second adds a mobile disc of radius 0.5.
WALL_AND_DISC = Obstacles(
    wall_points=[[0.0, -10.0]],
    wall_normals=[[0.0, 1.0]],
    wall_power=1.0,
    wall_lambda=1.0,
    disc_centres=[[0.0, 0.0]],
    disc_radii=[1.0],
    disc_lambda=1.0,
)
WALL_DISC_MOBILE = dataclasses.replace(WALL_AND_DISC, mobile_radii=[0.5], mobile_lambda=1.0)


def contact(obstacles, p, step, centres=NONE, steps=NONE):
    return float(step_contact(p, step, centres, steps, obstacles))


def test_no_contact_is_a_fraction_above_one():
    """NO_CONTACT is 2: any value above 1 means the step is clear."""
    assert NO_CONTACT == 2.0


@pytest.mark.parametrize(
    ("p", "step", "s"),
    [
        ((0.0, 1.0), (0.0, -2.0), 0.5),  # crosses the wall half-way
        ((0.0, 1.0), (3.0, -4.0), 0.25),  # slanting: only the normal part counts
        ((0.0, 1.0), (0.0, -1.0), 1.0),  # reaches it at the end of the step
        ((0.0, 1.0), (0.0, -0.5), NO_CONTACT),  # stops short
        ((0.0, 1.0), (0.0, 5.0), NO_CONTACT),  # moves away
        ((0.0, 0.0), (0.0, 1.0), 0.0),  # on the wall already
        ((0.0, -1.0), (0.0, 5.0), 0.0),  # behind it
    ],
)
def test_wall_contact_is_where_the_signed_distance_reaches_zero(p, step, s):
    """For a wall, s = f(p) / (f(p) - f(p + step)) when the step ends at or past it, 0 in contact."""
    assert contact(FLOOR, p, step) == pytest.approx(s)


@pytest.mark.parametrize(
    ("p", "step", "s"),
    [
        ((-3.0, 0.0), (4.0, 0.0), 0.5),  # |-3 + 4 s| = 1 at s = 1/2
        ((-3.0, 0.0), (2.0, 0.0), 1.0),  # touches at the end
        ((-3.0, 0.0), (1.0, 0.0), NO_CONTACT),  # stops short
        ((-3.0, 1.0), (6.0, 0.0), 0.5),  # grazes: touching is contact
        ((-3.0, 1.01), (6.0, 0.0), NO_CONTACT),  # passes just clear
        ((2.0, 0.0), (1.0, 0.0), NO_CONTACT),  # the disc lies behind
        ((2.0, 0.0), (0.0, 0.0), NO_CONTACT),  # no step outside
        ((0.5, 0.0), (0.0, 0.0), 0.0),  # inside already
        ((1.0, 0.0), (1.0, 0.0), 0.0),  # on the rim already
    ],
)
def test_disc_contact_is_the_first_root_on_the_step(p, step, s):
    """For a disc, the smaller root of |p + s step - c| = rho in [0, 1]; 0 inside; NO_CONTACT otherwise."""
    assert contact(DISC, p, step) == pytest.approx(s)


def test_a_mobile_disc_is_met_along_the_relative_step():
    """A mobile disc moving towards a still robot meets it where the relative segment reaches its radius."""
    assert contact(MOBILE, (-3.0, 0.0), (0.0, 0.0), [[0.0, 0.0]], [[-4.0, 0.0]]) == pytest.approx(0.5)
    # Both move the same way: no relative motion, no contact.
    assert contact(MOBILE, (-3.0, 0.0), (4.0, 0.0), [[0.0, 0.0]], [[4.0, 0.0]]) == NO_CONTACT
    # Moving apart.
    assert contact(MOBILE, (-3.0, 0.0), (-1.0, 0.0), [[0.0, 0.0]], [[1.0, 0.0]]) == NO_CONTACT
    # A robot moving into a still mobile disc.
    assert contact(MOBILE, (-3.0, 0.0), (4.0, 0.0), [[0.0, 0.0]], [[0.0, 0.0]]) == pytest.approx(0.5)


def test_the_first_obstacle_met_counts():
    """With a wall, a disc and a mobile disc, the smallest fraction over all of them is reported."""
    obs = WALL_DISC_MOBILE
    # Towards the disc at (0, 0) (entry at s = 0.5) with the mobile disc far away.
    assert contact(obs, (-3.0, 0.0), (4.0, 0.0), [[50.0, 50.0]], [[0.0, 0.0]]) == pytest.approx(0.5)
    # The mobile disc sits in the way first: |(-3 + 4 s) + 2| = 0.5 at s = 0.125.
    assert contact(obs, (-3.0, 0.0), (4.0, 0.0), [[-2.0, 0.0]], [[0.0, 0.0]]) == pytest.approx(0.125)
    # Straight down onto the wall 10 below: s = 10 / 20.
    assert contact(obs, (5.0, 0.0), (0.0, -20.0), [[50.0, 50.0]], [[0.0, 0.0]]) == pytest.approx(0.5)
    # Two walls: the nearer one.
    walls = Obstacles(
        wall_points=[[0.0, 0.0], [0.0, 0.0]], wall_normals=[[0.0, 1.0], [1.0, 0.0]], wall_power=1.0, wall_lambda=1.0
    )
    assert contact(walls, (1.0, 1.0), (-4.0, -2.0), NONE, NONE) == pytest.approx(0.25)


def test_without_obstacles_nothing_is_met_and_shapes_follow_the_robots():
    """No obstacle: NO_CONTACT, one value per robot of a stack; a stack gets each robot's own fraction."""
    out = step_contact(np.zeros((3, 2)), np.ones((3, 2)), np.zeros((3, 0, 2)), np.zeros((3, 0, 2)), Obstacles())
    assert out.shape == (3,) and np.all(out == NO_CONTACT)
    p = np.array([[-3.0, 0.0], [-3.0, 0.0], [0.5, 0.0]])
    steps = np.array([[4.0, 0.0], [1.0, 0.0], [0.0, 0.0]])
    np.testing.assert_allclose(step_contact(p, steps, NONE, NONE, DISC), [0.5, NO_CONTACT, 0.0])
    assert step_contact(p, steps, NONE, NONE, DISC).shape == (3,)


@given(st.floats(-5, 5), st.floats(-5, 5), st.floats(-5, 5), st.floats(-5, 5))
def test_closest_approach_against_a_dense_sampling(dx, dy, sx, sy):
    """min over s in [0, 1] of |d + s step| agrees with the same minimum over 2001 points of the segment."""
    s = np.linspace(0.0, 1.0, 2001)
    sampled = np.min(np.hypot(dx + s * sx, dy + s * sy))
    got = float(closest_approach([dx, dy], [sx, sy]))
    assert got <= sampled + 1e-12
    assert got == pytest.approx(sampled, abs=(abs(sx) + abs(sy)) / 2000 + 1e-12)  # the grid is 1/2000 of the step


@pytest.mark.parametrize(
    ("offset", "step", "gap"),
    [
        ((-3.0, 1.0), (6.0, 0.0), 1.0),  # passes the point
        ((1.0, 1.0), (1.0, 0.0), np.sqrt(2.0)),  # moves away: the start is nearest
        ((-3.0, 0.0), (1.0, 0.0), 2.0),  # stops short: the end is nearest
        ((3.0, 4.0), (0.0, 0.0), 5.0),  # no step
    ],
)
def test_closest_approach_on_hand_built_segments(offset, step, gap):
    """The nearest point of a segment to the origin: inside it, at its start, at its end, or the point itself."""
    assert float(closest_approach(offset, step)) == pytest.approx(gap)


def _first_touch(clearance, n=20001):
    # The first s on a fine grid of [0, 1] where the clearance is <= 0, NO_CONTACT if none (the brute force).
    s = np.linspace(0.0, 1.0, n)
    inside = clearance(s) <= 0.0
    return float(s[np.argmax(inside)]) if inside.any() else NO_CONTACT


def _assert_first_touch(got: float, gap) -> None:
    # The reported fraction against a fine search of the segment's gap, grazing cases left out.
    assume(abs(float(np.min(gap(np.linspace(0.0, 1.0, 2001))))) > 1e-6)  # no grazing: either answer is right
    want = _first_touch(gap)
    if want == NO_CONTACT:
        # A touch at the very end, or a tangent touch, can fall between the grid's points.
        assert got == NO_CONTACT or got >= 1.0 - 1e-3 or gap(got) <= 1e-9
    else:
        assert got == pytest.approx(want, abs=1e-3)


coord = st.floats(-3.0, 3.0)


@given(coord, coord, coord, coord, coord, coord, st.floats(0.05, 2.0))
def test_disc_contact_against_a_brute_force_search(px, py, sx, sy, cx, cy, rho):
    """Anywhere in the plane, the reported fraction is where a fine search of the segment first meets the disc."""
    disc = Obstacles(disc_centres=[[cx, cy]], disc_radii=[rho], disc_lambda=1.0)
    got = contact(disc, (px, py), (sx, sy))
    gap = lambda s: np.hypot(px + s * sx - cx, py + s * sy - cy) - rho  # noqa: E731
    _assert_first_touch(got, gap)


@given(coord, coord, coord, coord, coord, coord, st.floats(0.05, 2.0), coord, coord)
def test_mobile_contact_against_a_brute_force_search(px, py, sx, sy, cx, cy, rho, mx, my):
    """A moving disc is met where the relative segment first reaches its radius, off the axes too."""
    mobile = Obstacles(mobile_radii=[rho], mobile_lambda=1.0)
    got = contact(mobile, (px, py), (sx, sy), [[cx, cy]], [[mx, my]])
    gap = lambda s: np.hypot(px + s * sx - cx - s * mx, py + s * sy - cy - s * my) - rho  # noqa: E731
    _assert_first_touch(got, gap)


@given(coord, coord, coord, coord, st.floats(0.0, 2 * np.pi), coord)
def test_wall_contact_against_the_signed_distance(px, py, sx, sy, angle, offset):
    """A wall in any direction is met where f(p) + s (step . n) first reaches 0."""
    n = np.array([np.cos(angle), np.sin(angle)])
    wall = Obstacles(wall_points=[offset * n], wall_normals=[n], wall_power=1.0, wall_lambda=1.0)
    got = contact(wall, (px, py), (sx, sy))
    f0 = (px - offset * n[0]) * n[0] + (py - offset * n[1]) * n[1]
    assume(abs(f0) > 1e-9 and abs(f0 + sx * n[0] + sy * n[1]) > 1e-9)  # on the wall up to rounding: either answer
    want = _first_touch(lambda s: f0 + s * (sx * n[0] + sy * n[1]))
    if want == NO_CONTACT:
        assert got == NO_CONTACT or got >= 1.0 - 1e-3
    else:
        assert got == pytest.approx(want, abs=1e-3)


@pytest.mark.parametrize(
    ("obstacles", "p", "step", "s"),
    [
        (DISC, (-1.1, 0.0), (0.2, 0.0), 0.5),  # a short step: |-1.1 + 0.2 s| = 1 at s = 1/2
        (DISC, (0.0, -1.2), (0.0, 0.25), 0.8),  # along y
        (DISC, (-3.0, 0.0), (1.5, 0.0), NO_CONTACT),  # the disc is 4/3 of a step away: no contact, not 4/3
        (FLOOR, (0.0, 0.1), (0.0, -0.2), 0.5),  # a short step onto the wall
        (FLOOR, (0.0, 1.0), (0.0, -0.25), NO_CONTACT),  # ends 0.75 above: not 4 steps
    ],
)
def test_short_steps_and_near_misses(obstacles, p, step, s):
    """Steps shorter than a unit and obstacles beyond the step's end give the exact fraction or NO_CONTACT."""
    assert contact(obstacles, p, step) == pytest.approx(s)


def test_a_wall_and_a_disc_take_the_nearer():
    """With two families the smaller fraction wins, whichever family comes first in the layout."""
    obs = WALL_AND_DISC
    assert contact(obs, (-3.0, 0.0), (4.0, 0.0)) == pytest.approx(0.5)  # the disc (the wall is never met)
    assert contact(obs, (5.0, 0.0), (0.0, -20.0)) == pytest.approx(0.5)  # the wall


def test_degenerate_steps_raise_no_floating_point_warnings():
    """A zero step beside a disc and a step along a wall are computed without a division by zero."""
    with np.errstate(all="raise"):
        assert contact(DISC, (2.0, 0.0), (0.0, 0.0)) == NO_CONTACT
        assert contact(FLOOR, (0.0, 0.0), (1.0, 0.0)) == 0.0
        assert contact(FLOOR, (0.0, -1.0), (1.0, 0.0)) == 0.0
