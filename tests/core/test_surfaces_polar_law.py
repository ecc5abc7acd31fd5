"""``core.surfaces.polar_surface_control`` and the NTSM law with every argument used, and their defaults."""

from __future__ import annotations

import numpy as np
import pytest

from tsm_analysis.core.sliding import tsm_control
from tsm_analysis.core.surfaces import ntsm_radial_control, polar_surface_control

G = 5 / 3  # n/m for m, n = 3, 5
B = 2.0**G  # beta_r^(n/m) for beta_r = 2


def test_the_ntsm_law_with_given_switch_values():
    """u_r = -(b/g) sig(r')^(2-g) + (beta_r'/beta_r) r' - K sw1, u_theta = -K sw2 + beta_theta'."""
    s1, s2, u_r, u_th = polar_surface_control(
        "ntsm", 4.0, -1.0, 0.3, 2.0, 0.1, 0.5, 0.25, 3.0, 3, 5, switch=(0.5, -0.25)
    )
    assert float(s1) == pytest.approx(-1.0 + 2.0 * 4.0**0.6)
    assert float(s2) == pytest.approx(0.2)
    assert float(u_r) == pytest.approx(B / G - 0.25 - 1.5)
    assert float(u_th) == pytest.approx(0.75 + 0.25)


def test_the_ntsm_law_with_a_boundary_layer_and_its_defaults():
    """sat with phi = 10: sw = S / phi; the NTSM's own defaults are K = 1, m/n = 3/5, phi 0 (sign)."""
    s1, _, u_r, u_th = polar_surface_control("ntsm", 4.0, -1.0, 0.3, 2.0, 0.1, 0.0, 0.0, 3.0, 3, 5, "sat", 10.0)
    assert float(u_r) == pytest.approx(B / G - 3.0 * float(s1) / 10.0)
    assert float(u_th) == pytest.approx(-3.0 * 0.2 / 10.0)
    s1, s, u_r = ntsm_radial_control(4.0, -1.0, 2.0, 0.5)
    assert float(u_r) == pytest.approx(B / G - 0.25 - 1.0)
    assert float(s) == pytest.approx(4.0 - 1.0 / B)
    _, _, u_r = ntsm_radial_control(4.0, -1.0, 2.0, 0.5, 3.0, switch=0.5)
    assert float(u_r) == pytest.approx(B / G - 0.25 - 1.5)
    with pytest.raises(ValueError, match=r"^law: super-twisting needs"):
        polar_surface_control("ntsm", 4.0, -1.0, 0.3, 2.0, 0.1, 0.0, 0.0, law="super-twisting")


def test_the_polar_laws_defaults():
    """Defaults K = 1, m/n = 3/5, sign, alpha = 1: tsm at rest gives u_r = -1; fast-tsm adds alpha r to S1."""
    s1, _, u_r, _ = polar_surface_control("tsm", 32.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, r_power=32.0**0.6)
    assert float(s1) == pytest.approx(8.0) and float(u_r) == -1.0
    s1, _, u_r, _ = polar_surface_control("fast-tsm", 32.0, -2.0, 0.0, 1.0, 0.0, 0.0, 0.0, r_power=8.0)
    assert float(s1) == pytest.approx(-2.0 + 32.0 + 8.0)
    assert float(u_r) == pytest.approx(-1.0 - 0.6 * 32.0**-0.4 * -2.0 + 2.0)
    # super-twisting's gain defaults to 1.5: sw = (1.5 |S|^(1/2) sgn S - z) / K.
    _, _, u_r, _ = polar_surface_control("tsm", 32.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 2.0, law="super-twisting",
                                         r_power=8.0, twisting=(0.5, 0.0))  # fmt: skip
    assert float(u_r) == pytest.approx(-(1.5 * np.sqrt(8.0) - 0.5))
    u_r, u_th = tsm_control(32.0, 0.0, 1.0, -1.0, 1.0, 0.0, 0.0)
    assert (float(u_r), float(u_th)) == (-1.0, 1.0)
    u_r, _ = tsm_control(32.0, -1.0, 1.0, -1.0, 1.0, 0.0, 0.0)
    assert float(u_r) == pytest.approx(-1.0 + 0.6 * 32.0**-0.4)


def test_linear_ignores_a_given_power_and_fast_tsm_uses_phi():
    """linear's S1 = r' + beta_r r whatever r_power says; fast-tsm's boundary layer divides by phi."""
    s1, _, _, _ = polar_surface_control("linear", 4.0, -1.0, 0.0, 2.0, 0.0, 0.0, 0.0, r_power=99.0)
    assert float(s1) == pytest.approx(7.0)
    s1, _, u_r, _ = polar_surface_control("fast-tsm", 4.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 2.0, law="sat", phi=100.0,
                                          alpha=0.5, r_power=4.0**0.6)  # fmt: skip
    assert float(s1) == pytest.approx(2.0 + 4.0**0.6)
    assert float(u_r) == pytest.approx(-2.0 * float(s1) / 100.0)
