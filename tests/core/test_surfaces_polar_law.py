"""The polar surface laws of ``core.surfaces`` and the NTSM law with every argument used, and their defaults."""

from __future__ import annotations

import numpy as np
import pytest

from tsm_analysis.core.polar import PolarState
from tsm_analysis.core.sliding import tsm_control
from tsm_analysis.core.surfaces import SlidingParameters, ntsm_radial_control
from tsm_analysis.core.tsm import TSMGains
from tsm_analysis.theory.family import surface_control

G = 5 / 3  # n/m for m, n = 3, 5
B = 2.0**G  # beta_r^(n/m) for beta_r = 2


def law(surface, r, r_dot, theta_dot, beta, *, switch=None, twisting=None, **gains):
    """One evaluation of a polar surface's law from plain numbers (the polar laws read r, r', theta')."""
    polar = PolarState(np.float64(r), 0.0, np.float64(r_dot), np.float64(theta_dot), None, None)
    g = TSMGains(surface=surface, **gains)
    return surface_control(g, surface, polar, SlidingParameters(*beta), switch=switch, twisting=twisting)


def test_the_ntsm_law_with_given_switch_values():
    """u_r = -(b/g) sig(r')^(2-g) + (beta_r'/beta_r) r' - K sw1, u_theta = -K sw2 + beta_theta'."""
    s1, s2, u_r, u_th, rel = law("ntsm", 4.0, -1.0, 0.3, (2.0, 0.1, 0.5, 0.25), K=3.0, switch=(0.5, -0.25))
    assert rel is None
    assert float(s1) == pytest.approx(-1.0 + 2.0 * 4.0**0.6)
    assert float(s2) == pytest.approx(0.2)
    assert float(u_r) == pytest.approx(B / G - 0.25 - 1.5)
    assert float(u_th) == pytest.approx(0.75 + 0.25)


def test_the_ntsm_law_with_a_boundary_layer_and_its_defaults():
    """sat with phi = 10: sw = S / phi; the NTSM's own defaults are K = 1, m/n = 3/5, phi 0 (sign)."""
    s1, _, u_r, u_th, _ = law("ntsm", 4.0, -1.0, 0.3, (2.0, 0.1), K=3.0, switching="sat", phi=10.0)
    assert float(u_r) == pytest.approx(B / G - 3.0 * float(s1) / 10.0)
    assert float(u_th) == pytest.approx(-3.0 * 0.2 / 10.0)
    s1, s, u_r = ntsm_radial_control(4.0, -1.0, 2.0, 0.5)
    assert float(u_r) == pytest.approx(B / G - 0.25 - 1.0)
    assert float(s) == pytest.approx(4.0 - 1.0 / B)
    _, _, u_r = ntsm_radial_control(4.0, -1.0, 2.0, 0.5, 3.0, switch=0.5)
    assert float(u_r) == pytest.approx(B / G - 0.25 - 1.5)
    with pytest.raises(ValueError, match=r"^law: super-twisting needs"):
        law("ntsm", 4.0, -1.0, 0.3, (2.0, 0.1), switching="super-twisting")


def test_the_polar_laws_defaults():
    """Gains K = 1, m/n = 3/5, sign: tsm at rest gives u_r = -1; fast-tsm adds alpha r to S1."""
    s1, _, u_r, _, _ = law("tsm", 32.0, 0.0, 0.0, (1.0,), switching="sign")
    assert float(s1) == pytest.approx(8.0) and float(u_r) == -1.0
    s1, _, u_r, _, _ = law("fast-tsm", 32.0, -2.0, 0.0, (1.0,), switching="sign", alpha=1.0)
    assert float(s1) == pytest.approx(-2.0 + 32.0 + 8.0)
    assert float(u_r) == pytest.approx(-1.0 - 0.6 * 32.0**-0.4 * -2.0 + 2.0)
    # super-twisting: sw = (gain |S|^(1/2) sgn S - z) / K, gain 1.5 by default.
    _, _, u_r, _, _ = law("tsm", 32.0, 0.0, 0.0, (1.0,), K=2.0, switching="super-twisting", twisting=(0.5, 0.0))
    assert float(u_r) == pytest.approx(-(1.5 * np.sqrt(8.0) - 0.5))
    gains = TSMGains(switching="sign")
    u_r, u_th = tsm_control(32.0, 0.0, 1.0, -1.0, SlidingParameters(1.0), gains)
    assert (float(u_r), float(u_th)) == (-1.0, 1.0)
    u_r, _ = tsm_control(32.0, -1.0, 1.0, -1.0, SlidingParameters(1.0), gains)
    assert float(u_r) == pytest.approx(-1.0 + 0.6 * 32.0**-0.4)
    # A given power and exponent replace the gains' (linear sliding passes (1, 1)).
    u_r, _ = tsm_control(32.0, -1.0, 1.0, -1.0, SlidingParameters(1.0, 0.0, 2.0), gains, exponent=(1, 1), r_power=3.0)
    assert float(u_r) == pytest.approx(-1.0 - 2.0 * 3.0 + 1.0)


def test_linear_slides_on_r_and_fast_tsm_uses_phi():
    """linear's S1 = r' + beta_r r whatever m, n; fast-tsm's boundary layer divides by phi."""
    s1, _, _, _, _ = law("linear", 4.0, -1.0, 0.0, (2.0,), m=1, n=3)
    assert float(s1) == pytest.approx(7.0)
    s1, _, u_r, _, _ = law("fast-tsm", 4.0, 0.0, 0.0, (1.0,), K=2.0, switching="sat", phi=100.0, alpha=0.5)
    assert float(s1) == pytest.approx(2.0 + 4.0**0.6)
    assert float(u_r) == pytest.approx(-2.0 * float(s1) / 100.0)
