"""Line of sight (``core.sensor.line_of_sight_blocked``) off the axes, at tangency, on short segments and stacks."""

from __future__ import annotations

import numpy as np
import pytest

from tsm_analysis.core.sensor import line_of_sight_blocked


@pytest.mark.parametrize(
    ("observer", "target", "centre", "radius", "blocked"),
    [
        ((0.0, 0.0), (4.0, 4.0), (2.0, 2.5), 0.5, True),  # nearest point (2.25, 2.25), 0.354 from the centre
        ((0.0, 0.0), (4.0, 4.0), (2.0, 2.5), 0.3, False),
        ((-2.0, 1.0), (2.0, 1.0), (0.0, 0.0), 1.0, False),  # tangent to the unit disc
        ((0.0, 0.0), (0.5, 0.0), (0.25, 0.2), 0.25, True),  # a short segment: nearest at its middle
        ((0.0, 0.0), (1.0, 0.0), (3.0, 0.0), 1.5, False),  # the disc lies beyond the target
    ],
)
def test_blocked_when_the_segment_enters_a_disc(observer, target, centre, radius, blocked):
    """Blocked iff the segment's nearest point to the centre lies strictly inside the disc."""
    assert bool(line_of_sight_blocked(observer, target, [centre], [radius])) is blocked


def test_stacks_of_observers_and_no_discs():
    """A stack of observers gets one flag each over several discs; with no disc, all False of the stack's shape."""
    obs = np.array([[0.0, 0.0], [0.0, 3.0], [10.0, 10.0]])
    tgt = np.array([[4.0, 4.0], [4.0, 3.0], [10.0, 12.0]])
    got = line_of_sight_blocked(obs, tgt, [[2.0, 2.5], [2.0, 3.2]], [0.5, 0.1])
    np.testing.assert_array_equal(got, [True, False, False])
    got = line_of_sight_blocked(obs, tgt, [[2.0, 2.5], [2.0, 3.05]], [0.5, 0.1])
    np.testing.assert_array_equal(got, [True, True, False])
    none = line_of_sight_blocked(obs, tgt, np.zeros((0, 2)), np.zeros(0))
    assert none.shape == (3,) and none.dtype == bool and not none.any()
