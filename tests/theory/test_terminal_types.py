"""The closed forms return floats for scalars, take their defaults, and check eps against r0 by name."""

from __future__ import annotations

import numpy as np
import pytest

from tsm_analysis import theory


def test_scalars_give_python_floats_and_arrays_arrays():
    """A scalar input gives a float, an array input an ndarray."""
    assert type(theory.reaching_time(1.0, 2.0, 1.0)) is float
    assert type(theory.convergence_time(5.0)) is float
    assert isinstance(theory.convergence_time(np.array([5.0, 4.0])), np.ndarray)


def test_convergence_time_checks_eps_by_name():
    """eps < 0 or eps >= r0 raises naming eps; eps just below r0 is valid."""
    with pytest.raises(ValueError, match=r"^eps: expected >= 0"):
        theory.convergence_time(5.0, eps=-1.0)
    with pytest.raises(ValueError, match=r"^eps: expected a capture radius below"):
        theory.convergence_time(5.0, eps=5.0)
    assert theory.convergence_time(5.0, eps=5.0 - 1e-9) < 1e-6


def test_cartesian_time_defaults_and_a_unit_capture_radius():
    """Defaults beta_r = 1, m/n = 3/5; eps = 1 is solved for like any other radius."""
    assert theory.cartesian_convergence_time([0.0, 32.0]) == pytest.approx(32.0**0.4 / 0.4)
    assert theory.cartesian_convergence_time([0.0, 32.0], eps=1.0) == pytest.approx((32.0**0.4 - 1.0) / 0.4)
