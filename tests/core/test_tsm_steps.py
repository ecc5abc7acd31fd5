"""``core.tsm.with_others_steps`` redoes a contact found along the robot's own step."""

from __future__ import annotations

import numpy as np

from tsm_analysis.core.contact import NO_CONTACT
from tsm_analysis.core.obstacles import Obstacles
from tsm_analysis.core.tsm import ControlOutput, TSMGains, with_others_steps


def test_a_contact_within_the_step_is_redone_with_the_others_true_steps():
    """halt_at = 0.5 (the other assumed to keep its velocity) becomes NO_CONTACT when the other turns away."""
    z = np.array(0.0)
    out = ControlOutput(np.zeros(2), z, z, z, z, z, z, z, z, z, z, np.array(0.5))
    mobile = Obstacles(mobile_radii=[1.0], mobile_lambda=1.0)
    got = with_others_steps(out, [-3.0, 0.0], [0.0, 0.0], [[0.0, 0.0]], [[-40.0, 0.0]], [[800.0, 0.0]], mobile,
                            TSMGains(sample_time=0.1))  # fmt: skip
    assert float(got.halt_at) == NO_CONTACT
