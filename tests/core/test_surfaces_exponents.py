"""A polar surface's components at a Cartesian state use the given exponent ``m/n``, not the default."""

from __future__ import annotations

import numpy as np
import pytest

from tsm_analysis.theory.family import surface_state


@pytest.mark.parametrize("surface", ["tsm", "fast-tsm"])
def test_polar_components_with_m_over_n_one_third(surface):
    """At rest 8 from the target, S1 = (alpha r +) beta_r r^(1/3) = (0.5 * 8 +) 2 * 2."""
    s1, s2 = surface_state(surface, (8.0, 0.0), (0.0, 0.0), (0.0, 0.0), (0.0, 0.0), 2.0, 0.0, 1, 3, alpha=0.5)
    assert float(s1) == pytest.approx(4.0 + (4.0 if surface == "fast-tsm" else 0.0))
    assert float(s2) == 0.0
    np.testing.assert_allclose(
        surface_state(surface, [(8.0, 0.0), (0.0, 1.0)], np.zeros((2, 2)), (0.0, 0.0), (0.0, 0.0), 1.0, 0.0, 1, 3)[0],
        [2.0 + (8.0 if surface == "fast-tsm" else 0.0), 1.0 + (1.0 if surface == "fast-tsm" else 0.0)],
    )
