"""``core.scaling.clearance_rate`` on a stack of robots against moving discs, by central differences."""

from __future__ import annotations

import numpy as np

from tsm_analysis.core.obstacles import CLEARANCE_FAR, Obstacles, nearest_clearance
from tsm_analysis.core.scaling import clearance_rate

OBS = Obstacles(
    wall_points=[[0.0, -5.0]],
    wall_normals=[[0.0, 1.0]],
    wall_power=1.0,
    wall_lambda=1.0,
    mobile_radii=[0.5, 0.25],
    mobile_lambda=1.0,
)


def test_stacked_robots_against_moving_discs():
    """Each robot's clearance and its rate match the nearest clearance and its central difference in time."""
    p = np.array([[0.0, 0.0], [3.0, -4.0], [1.0, 1.0]])
    v = np.array([[1.0, 0.5], [0.0, -1.0], [-0.5, 0.0]])
    mc = np.array([[[2.0, 1.0], [-3.0, 0.0]], [[3.0, 0.0], [9.0, 9.0]], [[1.0, 2.0], [4.0, 1.0]]])
    mv = np.array([[[-1.0, 0.0], [0.0, 2.0]], [[0.5, 0.5], [0.0, 0.0]], [[0.0, -1.0], [1.0, 1.0]]])
    gap, rate = clearance_rate(p, v, mc, mv, OBS)
    assert gap.shape == rate.shape == (3,)
    np.testing.assert_allclose(gap, nearest_clearance(p, mc, OBS))
    dt = 1e-6
    ahead = nearest_clearance(p + dt * v, mc + dt * mv, OBS)
    behind = nearest_clearance(p - dt * v, mc - dt * mv, OBS)
    np.testing.assert_allclose(rate, (ahead - behind) / (2 * dt), atol=1e-6)


def test_without_obstacles_far_and_still():
    """No obstacle: CLEARANCE_FAR and a zero rate, one per robot of the stack."""
    gap, rate = clearance_rate(np.zeros((4, 2)), np.ones((4, 2)), np.zeros((4, 0, 2)), np.zeros((4, 0, 2)), Obstacles())
    assert gap.shape == rate.shape == (4,)
    assert np.all(gap == CLEARANCE_FAR) and np.all(rate == 0.0)
    one = Obstacles(disc_centres=[[3.0, 4.0]], disc_radii=[1.0], disc_lambda=1.0)
    gap, rate = clearance_rate([0.0, 0.0], [0.6, 0.8], np.zeros((0, 2)), np.zeros((0, 2)), one)
    assert float(gap) == 4.0 and float(rate) == -1.0
