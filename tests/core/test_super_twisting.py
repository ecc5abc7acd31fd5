"""Levant's super-twisting law: its switching term, its integrator, and what the sampled loop makes of it."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from plain_laws import cartesian_law, polar_law

from tsm_analysis import theory
from tsm_analysis.core.sliding import super_twisting_rate, super_twisting_switch
from tsm_analysis.engines import simulate_batch
from tsm_analysis.scenario import load_scenario
from tsm_analysis.scenario.edit import with_settings

M, N = 3, 5


@given(st.floats(-5, 5), st.floats(-3, 3), st.floats(0.1, 5), st.floats(0.1, 5))
def test_the_switching_term_is_levants(s, z, K, gain):
    sw = super_twisting_switch(s, z, K, gain)
    assert -K * sw == pytest.approx(-gain * np.sqrt(abs(s)) * np.sign(s) + z, abs=1e-12)
    assert super_twisting_rate(s, K) == -K * np.sign(s)


@given(
    st.floats(0.05, 10),
    st.floats(-3, 3),
    st.floats(-2, 2),
    st.floats(0.05, 2),
    st.floats(-1, 1),
    st.floats(-2, 2),
    st.floats(0.1, 3),
)
def test_the_polar_law_gives_s_dot_equal_to_the_twisting_term(r, r_dot, th_dot, beta_r, beta_r_dot, z, gain):
    """S1' along r'' = u_r is -gain |S1|^(1/2) sgn(S1) + z (the chain rule written out)."""
    s1, s2, u_r, u_th = polar_law(
        "tsm",
        r,
        r_dot,
        th_dot,
        beta_r,
        0.0,
        beta_r_dot,
        0.0,
        1.0,
        M,
        N,
        "super-twisting",
        twisting=(z, -z),
        twisting_gain=gain,
    )
    s1_dot = u_r + beta_r_dot * r ** (M / N) + beta_r * (M / N) * r ** (M / N - 1) * r_dot
    assert s1_dot == pytest.approx(-gain * np.sqrt(abs(s1)) * np.sign(s1) + z, abs=1e-9 * (1 + abs(u_r)))
    assert u_th == pytest.approx(-gain * np.sqrt(abs(s2)) * np.sign(s2) - z, abs=1e-12)


def test_the_cartesian_law_takes_it_per_axis_and_the_ntsm_refuses_it():
    d, w = np.array([1.0, 2.0]), np.array([0.3, -0.2])
    sx, sy, a = cartesian_law(d, w, 1.0, 0.0, 0.0, 0.0, 1.0, M, N, "super-twisting", twisting=(0.1, 0.2))
    _, _, a0 = cartesian_law(d, w, 1.0, 0.0, 0.0, 0.0, 1.0, M, N, switch=(0.0, 0.0))
    np.testing.assert_allclose(
        a - a0, [-1.5 * np.sqrt(abs(sx)) * np.sign(sx) + 0.1, -1.5 * np.sqrt(abs(sy)) * np.sign(sy) + 0.2]
    )
    with pytest.raises(ValueError, match="NTSM"):
        polar_law("ntsm", 1, 0, 0, 1, 0, 0, 0, law="super-twisting", twisting=(0, 0))
    with pytest.raises(ValueError, match="twisting"):
        polar_law("tsm", 1, 0, 0, 1, 0, 0, 0, law="super-twisting")


def test_levants_condition():
    assert theory.super_twisting_gains_suffice(1.0, 0.1)  # no perturbation: any positive gains
    assert theory.super_twisting_gains_suffice(1.1, 1.5 * np.sqrt(4 * 0.5 * 1.6 / 0.6) / 1.5, 0.5)
    assert not theory.super_twisting_gains_suffice(1.0, 10.0, 1.0)  # K must exceed C
    assert not theory.super_twisting_gains_suffice(2.0, 1.0, 0.5)  # 1 < 4 * 0.5 * 2.5 / 1.5


def test_sampled_super_twisting_holds_the_surface_to_order_h_squared():
    """The sign law chatters in a band O(K h); the super-twisting law's is O(h^2), and halves as h halves twice over."""
    bands = {}
    for law in ("sign", "super-twisting"):
        for h in (1e-3, 5e-4):
            sc = with_settings(load_scenario("directionless"), switching=law, h=h, horizon=3.5)
            tr = simulate_batch([sc])[0].robot("robot1")
            window = (tr.time > 3.0) & (tr.r > 0.01)
            bands[(law, h)] = float(np.max(np.abs(tr.S1[window])))
    assert bands[("super-twisting", 1e-3)] < 1e-2 * bands[("sign", 1e-3)]
    assert bands[("sign", 1e-3)] / bands[("sign", 5e-4)] == pytest.approx(2.0, rel=0.35)
    assert bands[("super-twisting", 1e-3)] / bands[("super-twisting", 5e-4)] == pytest.approx(4.0, rel=0.35)
