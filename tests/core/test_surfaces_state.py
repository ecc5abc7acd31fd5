"""A surface's components at a Cartesian state and its curve's rate, on hand-built states."""

from __future__ import annotations

import numpy as np
import pytest

from tsm_analysis.core.sliding import sliding_state
from tsm_analysis.theory.family import curve_rate, surface_state

# The target sits at (1, 1) moving at (1, 0); the robot is 5 away at (4, 5), so e_r = (0.6, 0.8) and
# e_theta = (-0.8, 0.6). Its relative velocity is -2 e_r + 1.5 e_theta: r' = -2, theta' = 1.5 / 5 = 0.3.
TP, TV = (1.0, 1.0), (1.0, 0.0)
P = (4.0, 5.0)
W = -2.0 * np.array([0.6, 0.8]) + 1.5 * np.array([-0.8, 0.6])
V = tuple(W + np.array(TV))


@pytest.mark.parametrize(
    ("surface", "s1"),
    [
        ("tsm", -2.0 + 2.0 * 5.0**0.6),
        ("ntsm", -2.0 + 2.0 * 5.0**0.6),  # reported as the TSM's S1, in velocity units
        ("fast-tsm", -2.0 + 0.5 * 5.0 + 2.0 * 5.0**0.6),
        ("linear", -2.0 + 2.0 * 5.0),
    ],
)
def test_polar_surface_state_is_the_offset_from_its_curve(surface, s1):
    """S1 = r' + (alpha r +) beta_r r^q (q = 1 for linear) and S2 = theta' - beta_theta, with a moving target."""
    got1, got2 = surface_state(surface, P, V, TP, TV, 2.0, 0.1, 3, 5, alpha=0.5)
    assert float(got1) == pytest.approx(s1)
    assert float(got2) == pytest.approx(0.3 - 0.1)


def test_surface_state_defaults():
    """Defaults: beta_theta = 0, m/n = 3/5, alpha = 1."""
    s1, s2 = surface_state("fast-tsm", P, V, TP, TV, 1.0)
    assert float(s1) == pytest.approx(-2.0 + 5.0 + 5.0**0.6)
    assert float(s2) == pytest.approx(0.3)


def test_cartesian_surface_state_per_axis():
    """S_x = w_x + beta_r sig(d_x)^q + beta_theta d_y, S_y = w_y + beta_r sig(d_y)^q - beta_theta d_x."""
    # d = (3, -4), w = (0.5, 1), beta_r = 2, beta_theta = 0.5, q = 1/3.
    sx, sy = surface_state("cartesian-tsm", (4.0, -3.0), (1.5, 1.0), TP, TV, 2.0, 0.5, 1, 3)
    assert float(sx) == pytest.approx(0.5 + 2.0 * 3.0 ** (1 / 3) + 0.5 * -4.0)
    assert float(sy) == pytest.approx(1.0 - 2.0 * 4.0 ** (1 / 3) - 0.5 * 3.0)


def test_surface_state_stacks_and_rejects_an_unknown_surface():
    """A stack of states gives one component per state; an unknown surface raises naming the argument."""
    s1, _ = surface_state("linear", np.array([P, P]), np.array([V, TV]), TP, TV, 1.0)
    np.testing.assert_allclose(s1, [-2.0 + 5.0, 0.0 + 5.0])
    with pytest.raises(ValueError, match="^surface: expected one of"):
        surface_state("integral", P, V, TP, TV, 1.0)


def test_sliding_state_is_the_papers_surface():
    """core.sliding.sliding_state: S1 = w . e_r + beta_r r^(m/n), S2 = (w . e_theta) / r - beta_theta."""
    s1, s2 = sliding_state(P, V, TP, TV, 2.0, 0.1, 1, 3)
    assert float(s1) == pytest.approx(-2.0 + 2.0 * 5.0 ** (1 / 3))
    assert float(s2) == pytest.approx(0.2)
    s1, s2 = sliding_state(P, V, TP, TV, 1.0)
    assert float(s1) == pytest.approx(-2.0 + 5.0**0.6)
    assert float(s2) == pytest.approx(0.3)


@pytest.mark.parametrize(
    ("surface", "rate"),
    [
        ("tsm", -2.0 * 8.0 ** (1 / 3)),
        ("ntsm", -2.0 * 8.0 ** (1 / 3)),
        ("linear", -2.0 * 8.0),
        ("fast-tsm", -(2.0 * 8.0 ** (1 / 3) + 0.5 * 8.0)),
    ],
)
def test_curve_rate_of_each_polar_surface(surface, rate):
    """r'_s = -beta_r r^q (q = m/n, 1 for linear), minus alpha r for fast-tsm."""
    assert curve_rate(surface, 8.0, 2.0, 1, 3, alpha=0.5) == pytest.approx(rate)


def test_curve_rate_defaults_and_arrays():
    """fast-tsm's alpha defaults to 1; arrays of ranges give arrays; an unknown surface raises naming it."""
    assert curve_rate("fast-tsm", 1.0, 1.0, 3, 5) == pytest.approx(-2.0)
    np.testing.assert_allclose(curve_rate("tsm", np.array([1.0, 32.0]), 1.0, 1, 5), [-1.0, -2.0])
    with pytest.raises(ValueError, match="^surface: expected one of"):
        curve_rate("nope", 1.0, 1.0, 3, 5)
