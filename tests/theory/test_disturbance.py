"""The disturbance results of theory.terminal, by hand."""

from __future__ import annotations

import numpy as np
import pytest

from tsm_analysis import theory


def test_rejection_and_the_reaching_bound():
    assert theory.rejects_disturbance(1.0, 0.99) and not theory.rejects_disturbance(1.0, 1.0)
    np.testing.assert_array_equal(theory.rejects_disturbance(1.0, np.array([0.5, 1.5])), [True, False])
    # |S(0)| / (K - D): 2 / (1 - 0.5) = 4, and the sign of S(0) does not matter.
    assert theory.disturbed_reaching_time_bound(-2.0, 1.0, 0.5) == pytest.approx(4.0)
    with pytest.raises(ValueError, match="D"):
        theory.disturbed_reaching_time_bound(1.0, 1.0, 1.0)
    with pytest.raises(ValueError, match="D"):
        theory.rejects_disturbance(1.0, -0.1)


def test_angular_sliding_range_is_d_over_k():
    assert theory.angular_sliding_range(2.0, 0.5) == pytest.approx(0.25)
    np.testing.assert_allclose(theory.angular_sliding_range(1.0, np.array([0.0, 0.3])), [0.0, 0.3])
    with pytest.raises(ValueError, match="K"):
        theory.angular_sliding_range(0.0, 0.5)
