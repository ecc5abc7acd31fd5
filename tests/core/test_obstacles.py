"""Clearances of ``core.obstacles`` on hand-built scenes: walls, discs and mobile discs."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from tsm_analysis.core.obstacles import CLEARANCE_FAR, Obstacles, clearance, nearest_clearance, obstacle_terms

# A floor y >= 0, a wall x <= 10, a disc of radius 1 at (5, 5) and one mobile disc of radius 0.5.
SCENE = Obstacles(
    wall_points=[[0.0, 0.0], [10.0, 0.0]],
    wall_normals=[[0.0, 1.0], [-1.0, 0.0]],
    wall_power=1.0,
    wall_lambda=1.0,
    disc_centres=[[5.0, 5.0]],
    disc_radii=[1.0],
    disc_lambda=1.0,
    mobile_radii=[0.5],
    mobile_lambda=1.0,
)
FAR = [[100.0, 100.0]]


def hand_clearance(p, mobile):
    # Each obstacle's clearance written out: y, 10 - x, |p - (5, 5)| - 1, |p - m| - 0.5.
    x, y = p
    return min(y, 10.0 - x, np.hypot(x - 5.0, y - 5.0) - 1.0, np.hypot(x - mobile[0], y - mobile[1]) - 0.5)


@pytest.mark.parametrize(
    ("p", "mobile", "gap"),
    [
        ((1.0, 2.0), (1.0, 4.0), 1.5),  # the mobile disc is nearest
        ((1.0, 2.0), FAR[0], 2.0),  # the floor
        ((9.0, 5.0), FAR[0], 1.0),  # the side wall
        ((5.0, 3.5), FAR[0], 0.5),  # the disc
        ((5.0, 5.5), FAR[0], -0.5),  # inside the disc: negative
        ((5.0, -1.0), FAR[0], -1.0),  # below the floor
    ],
)
def test_nearest_clearance_is_the_smallest_over_every_family(p, mobile, gap):
    """The smallest signed clearance over walls, discs and the mobile discs, as written out by hand."""
    assert float(nearest_clearance(p, [mobile], SCENE)) == pytest.approx(gap)


@given(st.floats(-2.0, 12.0), st.floats(-2.0, 12.0), st.floats(-2.0, 12.0), st.floats(-2.0, 12.0))
def test_nearest_clearance_matches_the_full_terms_and_the_hand_formula(x, y, mx, my):
    """nearest_clearance equals clearance(obstacle_terms(...)) and the hand-written minimum."""
    fast = float(nearest_clearance([x, y], [[mx, my]], SCENE))
    assert fast == pytest.approx(hand_clearance((x, y), (mx, my)), abs=1e-12)
    assert fast == pytest.approx(float(clearance(obstacle_terms([x, y], [[mx, my]], SCENE))), abs=1e-12)


def test_nearest_clearance_of_one_family_at_a_time():
    """Walls only, discs only and mobile discs only each give their own minimum."""
    walls = Obstacles(wall_points=[[0.0, 0.0]], wall_normals=[[0.0, 1.0]], wall_power=2.0, wall_lambda=1.0)
    assert float(nearest_clearance([3.0, 2.0], np.zeros((0, 2)), walls)) == pytest.approx(2.0)
    discs = Obstacles(disc_centres=[[0.0, 0.0], [4.0, 0.0]], disc_radii=[1.0, 0.5], disc_lambda=1.0)
    assert float(nearest_clearance([2.0, 0.0], np.zeros((0, 2)), discs)) == pytest.approx(1.0)
    assert float(nearest_clearance([3.0, 0.0], np.zeros((0, 2)), discs)) == pytest.approx(0.5)
    mobiles = Obstacles(mobile_radii=[1.0, 2.0], mobile_lambda=1.0)
    assert float(nearest_clearance([0.0, 0.0], [[3.0, 0.0], [0.0, 4.0]], mobiles)) == pytest.approx(2.0)
    assert float(nearest_clearance([0.0, 0.0], [[3.0, 0.0], [0.0, 2.5]], mobiles)) == pytest.approx(0.5)


def test_nearest_clearance_without_obstacles_and_on_a_stack():
    """No obstacle: CLEARANCE_FAR per robot; a stack of robots gets one clearance each."""
    out = nearest_clearance(np.zeros((4, 2)), np.zeros((4, 0, 2)), Obstacles())
    assert out.shape == (4,) and np.all(out == CLEARANCE_FAR)
    p = np.array([[1.0, 2.0], [9.0, 5.0], [5.0, 3.5]])
    m = np.array([[[1.0, 4.0]], FAR, FAR])
    np.testing.assert_allclose(nearest_clearance(p, m, SCENE), [1.5, 1.0, 0.5])
    assert float(clearance(obstacle_terms([0.0, 0.0], np.zeros((0, 2)), Obstacles()))) == CLEARANCE_FAR


def test_a_family_whose_arrays_do_not_broadcast_is_named():
    """Mismatched per-term arrays raise a ValueError naming the array and its family's reference."""
    with pytest.raises(ValueError, match="^disc_radii: shape \\(3,\\) does not broadcast with disc_centres"):
        Obstacles(disc_centres=[[0.0, 0.0], [1.0, 1.0]], disc_radii=[1.0, 1.0, 1.0])
    with pytest.raises(ValueError, match="^mobile_lambda: shape"):
        Obstacles(mobile_radii=[1.0, 1.0], mobile_lambda=[1.0, 1.0, 1.0])
    with pytest.raises(ValueError, match="^wall_normals: shape"):
        Obstacles(wall_points=[[0.0, 0.0], [1.0, 0.0]], wall_normals=[[0.0, 1.0], [1.0, 0.0], [1.0, 0.0]])


def test_a_family_given_no_values_for_its_terms_is_named():
    """One wall or disc with an empty per-term array (the default) is refused, not broadcast to no terms."""
    with pytest.raises(ValueError, match="^wall_power: expected one value per term of wall_points"):
        Obstacles(wall_points=[[1.0, 0.0]], wall_normals=[[-1.0, 0.0]])
    with pytest.raises(ValueError, match="^disc_lambda: expected one value per term of disc_centres"):
        Obstacles(disc_centres=[[0.0, 0.0]], disc_radii=[0.5])
    with pytest.raises(ValueError, match="^mobile_lambda: expected"):
        Obstacles(mobile_radii=[0.5])
    one = Obstacles(wall_points=[[1.0, 0.0]], wall_normals=[[-1.0, 0.0]], wall_power=[1.0], wall_lambda=[1.0])
    assert one.n_terms == 1 and one.front.walls.nx.shape[-1] == 1


def test_term_counts():
    """n_terms counts walls, discs and mobile discs; n_mobile the mobile ones."""
    assert SCENE.n_terms == 4 and SCENE.n_mobile == 1
    assert Obstacles().n_terms == 0 and Obstacles().n_mobile == 0
