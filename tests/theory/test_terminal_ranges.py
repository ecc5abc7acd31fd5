"""The ideal sliding range and Levant's condition at their edges (``theory``), arguments named."""

from __future__ import annotations

import numpy as np
import pytest

from tsm_analysis import theory


def test_ideal_sliding_range_names_its_arguments():
    """A bad r0 or beta_r raises a ValueError starting with its name."""
    with pytest.raises(ValueError, match=r"^r0: expected > 0"):
        theory.ideal_sliding_range([0.0, 1.0], 0.0)
    with pytest.raises(ValueError, match=r"^beta_r: expected > 0"):
        theory.ideal_sliding_range([0.0, 1.0], 1.0, beta_r=-1.0)
    # r(t) = max(r0^k - k beta t, 0)^(1/k), k = 0.4: from 1 it reaches 0 at t = 2.5.
    np.testing.assert_allclose(theory.ideal_sliding_range([0.0, 1.25, 3.0], 1.0), [1.0, 0.5**2.5, 0.0])


def test_levants_condition_holds_at_its_floor():
    """K = 1.5, C = 0.5: the floor 4 C (K + C) / (K - C) is 4, and a gain of exactly 2 meets it."""
    assert theory.levant_gain_floor(1.5, 0.5) == 4.0
    assert theory.super_twisting_gains_suffice(1.5, 2.0, 0.5)
