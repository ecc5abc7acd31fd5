"""The actuator's rate limit (``core.actuator.rate_limit``) from a non-zero previous output, at its reach."""

from __future__ import annotations

import numpy as np

from tsm_analysis.core.actuator import rate_limit


def test_the_output_moves_at_most_max_step_towards_the_command():
    """From (1, 1) towards (4, 5) (5 away) by 2: (1, 1) + 2 (0.6, 0.8); exactly 5 away with a step of 5 reaches it."""
    np.testing.assert_allclose(rate_limit([4.0, 5.0], [1.0, 1.0], 2.0), [2.2, 2.6])
    np.testing.assert_array_equal(rate_limit([4.0, 5.0], [1.0, 1.0], 5.0), [4.0, 5.0])
    np.testing.assert_array_equal(rate_limit([4.0, 5.0], [1.0, 1.0], 9.0), [4.0, 5.0])
    got = rate_limit([[4.0, 5.0], [1.0, 1.0]], [[1.0, 1.0], [1.0, 1.0]], [2.0, 1.0])
    np.testing.assert_allclose(got, [[2.2, 2.6], [1.0, 1.0]])
