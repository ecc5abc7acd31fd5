"""The hold law (core.tsm.hold_acceleration) on hand-computed cases."""

from __future__ import annotations

import numpy as np
import pytest

from tsm_analysis.core.tsm import TSMGains, hold_acceleration

GAINS = TSMGains(K=1.0, m=3, n=5, switching="sign", hold_radius=0.005)


def test_each_axis_slides_on_w_plus_c_d_with_c_from_the_terminal_surface():
    d, w = np.array([0.01, 0.0]), np.array([0.0, 0.02])
    c = 1.0 * 0.01 ** (3 / 5 - 1)  # |beta_r| r^(m/n - 1) at r = 0.01
    got = hold_acceleration(d, w, 1.0, GAINS)
    # d''_x = -c w_x - K sgn(w_x + c d_x) = -1;  d''_y = -c w_y - K sgn(w_y + c d_y) = -0.02 c - 1
    assert got == pytest.approx([-1.0, -0.02 * c - 1.0])


def test_inside_the_hold_radius_c_is_frozen_at_the_hold_radius():
    d, w = np.array([0.001, 0.0]), np.array([-0.001, 0.0])
    c = 0.005 ** (3 / 5 - 1)
    got = hold_acceleration(d, w, 1.0, GAINS)
    assert got == pytest.approx([-c * -0.001 - np.sign(-0.001 + c * 0.001), 0.0])


def test_beta_r_enters_by_its_magnitude_with_a_floor():
    d, w = np.array([0.02, 0.01]), np.array([0.03, -0.01])
    assert hold_acceleration(d, w, -2.0, GAINS) == pytest.approx(hold_acceleration(d, w, 2.0, GAINS))
    tiny = hold_acceleration(d, w, 0.0, GAINS)
    c = 1e-3 * 0.02236068 ** (3 / 5 - 1)
    # s_y = -0.01 + c 0.01 < 0, so -K sgn(s_y) = +1.
    assert tiny == pytest.approx([-c * 0.03 - 1.0, c * 0.01 + 1.0], rel=1e-6)


def test_boundary_layer_law_and_arrays_of_gains():
    sat = TSMGains(K=2.0, m=3, n=5, switching="sat", phi=0.1, hold_radius=0.005)
    d, w = np.array([[0.01, 0.0]]), np.array([[0.0, 0.0]])
    c = 0.01 ** (3 / 5 - 1)
    s = c * 0.01  # 0.0631: inside the layer, sat = s / phi
    np.testing.assert_allclose(hold_acceleration(d, w, 1.0, sat), [[-2.0 * s / 0.1, 0.0]], rtol=1e-12)
