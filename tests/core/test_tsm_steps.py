"""``core.tsm.with_others_steps`` redoes a contact found along the robot's own step."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from tsm_analysis.core.contact import NO_CONTACT
from tsm_analysis.core.direction import Directionless
from tsm_analysis.core.obstacles import Obstacles
from tsm_analysis.core.tsm import ControlInput, ControlOutput, TSMGains, tsm_controller, with_others_steps


def test_a_contact_within_the_step_is_redone_with_the_others_true_steps():
    """halt_at = 0.5 (the other assumed to keep its velocity) becomes NO_CONTACT when the other turns away."""
    z = np.array(0.0)
    out = ControlOutput(np.zeros(2), z, z, z, z, z, z, z, z, z, z, np.array(0.5))
    mobile = Obstacles(mobile_radii=[1.0], mobile_lambda=1.0)
    got = with_others_steps(out, [-3.0, 0.0], [0.0, 0.0], [[0.0, 0.0]], [[-40.0, 0.0]], [[800.0, 0.0]], mobile,
                            TSMGains(sample_time=0.1))  # fmt: skip
    assert float(got.halt_at) == NO_CONTACT


DEFERRED_SCENE = Obstacles(
    wall_points=[[0.0, -3.0]],
    wall_normals=[[0.0, 1.0]],
    wall_power=1.0,
    wall_lambda=1.0,
    disc_centres=[[0.0, 0.0]],
    disc_radii=[1.0],
    disc_lambda=1.0,
    mobile_radii=[0.5],
    mobile_lambda=1.0,
)
coord = st.floats(-4.0, 4.0)


@settings(max_examples=200, deadline=None)
@given(
    st.lists(st.tuples(coord, coord, coord, coord, coord, coord, coord, coord, coord, coord), min_size=1, max_size=8),
    st.sampled_from([0.05, 0.2, 0.5]),
)
def test_a_deferred_contact_test_gives_the_same_halt_at(rows, h):
    """tsm_controller(defer_contact=True) then with_others_steps halts where the two full tests do.

    Robots drawn anywhere (in contact now included: inside the disc, the other robot or
    past the wall), with fast steps so that many touch an obstacle within the step.
    """
    x = np.array(rows)
    p, v, tp, c, cv = x[:, 0:2], 20 * x[:, 2:4], x[:, 4:6], x[:, None, 6:8], 20 * x[:, None, 8:10]
    ca = 400 * x[:, None, 0:2]  # the others' commands: their true steps differ from constant velocity
    gains = TSMGains(sample_time=h, divergence_limit=1e6)
    field = Directionless(1.0)
    zero = np.zeros_like(p)

    def halts(defer):
        out = tsm_controller(
            ControlInput(p, v, tp, zero, zero, c, cv), field, DEFERRED_SCENE, gains, defer_contact=defer
        )
        return with_others_steps(out, p, v, c, cv, ca, DEFERRED_SCENE, gains).halt_at

    np.testing.assert_array_equal(halts(True), halts(False))
