"""Steepest descent (``core.direction.SteepestDescent``) by the general path agrees with the fast path."""

from __future__ import annotations

import numpy as np
import pytest

from tsm_analysis.core.direction import SteepestDescent
from tsm_analysis.core.obstacles import Obstacles
from tsm_analysis.core.polar import polar_state
from tsm_analysis.core.potential import Potential, make_potential

OBS = Obstacles(
    wall_points=[[0.0, -3.0]],
    wall_normals=[[0.0, 1.0]],
    wall_power=2.0,
    wall_lambda=0.2,
    disc_centres=[[1.0, 1.0]],
    disc_radii=[0.5],
    disc_lambda=0.3,
    mobile_radii=[0.4],
    mobile_lambda=0.1,
)


class EvaluateOnly(Potential):
    """A user's potential: only evaluate(), so the field takes the general path (gradient_rate)."""

    def __init__(self, inner):
        self.inner = inner

    def evaluate(self, position, target, mobile_centres):
        return self.inner.evaluate(position, target, mobile_centres)


@pytest.mark.parametrize("kind", ["paper", "corrected"])
def test_the_general_path_gives_the_fast_paths_direction(kind):
    """beta, its rates, L and |grad L| are the same by evaluate + gradient_rate as by gradient_and_rate."""
    inner = make_potential(kind, OBS)
    p, v = np.array([3.0, 2.0]), np.array([-0.5, 0.3])
    tp, tv = np.array([-2.0, 0.5]), np.array([0.2, -0.1])
    mc, mv = np.array([[2.0, -1.0]]), np.array([[0.4, 0.6]])
    polar = polar_state(p, v, tp, tv)
    fast = SteepestDescent(inner)(polar, p, v, tp, tv, mc, mv)
    general = SteepestDescent(EvaluateOnly(inner))(polar, p, v, tp, tv, mc, mv)
    for name in ("beta_r", "beta_theta", "beta_r_dot", "beta_theta_dot", "L", "grad_L"):
        np.testing.assert_allclose(getattr(general, name), getattr(fast, name), rtol=1e-9, atol=1e-12, err_msg=name)
    assert general.clearance is None and fast.clearance is not None
