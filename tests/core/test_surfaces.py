"""Each surface's law gives its own S' along the motion it commands: checked by finite differences."""

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st
from plain_laws import cartesian_law, polar_law

from tsm_analysis.core.polar import R_FLOOR
from tsm_analysis.core.surfaces import NTSM_BETA_FLOOR, ntsm_radial_control, signed_power
from tsm_analysis.theory.family import SURFACES, check_surface, surface_exponent

M, N = 3, 5
DT = 1e-5


def polar_s1(surface, r, r_dot, beta_r, alpha):
    # The surfaces written out independently of the package.
    q = M / N
    if surface == "tsm":
        return r_dot + beta_r * r**q
    if surface == "fast-tsm":
        return r_dot + alpha * r + beta_r * r**q
    if surface == "linear":
        return r_dot + beta_r * r
    raise AssertionError(surface)


def along(t, r, r_dot, u_r, beta_r, beta_r_dot):
    # The state after t under r'' = u_r held, beta_r(t) = beta_r + beta_r' t.
    return r + r_dot * t + 0.5 * u_r * t * t, r_dot + u_r * t, beta_r + beta_r_dot * t


states = dict(
    r=st.floats(0.05, 10),
    r_dot=st.floats(-3, 3),
    th_dot=st.floats(-2, 2),
    beta_r=st.floats(0.05, 2),
    beta_r_dot=st.floats(-1, 1),
    beta_th=st.floats(-1, 1),
    beta_th_dot=st.floats(-1, 1),
    K=st.floats(0.1, 5),
    alpha=st.floats(0.1, 3),
)


@pytest.mark.parametrize("surface", ["tsm", "fast-tsm", "linear"])
@given(**states)
def test_polar_law_gives_minus_k_sign_by_finite_differences(
    surface, r, r_dot, th_dot, beta_r, beta_r_dot, beta_th, beta_th_dot, K, alpha
):
    s1, s2, u_r, u_th = polar_law(
        surface, r, r_dot, th_dot, beta_r, beta_th, beta_r_dot, beta_th_dot, K, M, N, alpha=alpha
    )
    assert s1 == pytest.approx(polar_s1(surface, r, r_dot, beta_r, alpha), rel=1e-12, abs=1e-12)
    if abs(s1) < 1e-3:
        return  # the sign flips within the difference step
    ahead = polar_s1(surface, *along(DT, r, r_dot, u_r, beta_r, beta_r_dot), alpha)
    behind = polar_s1(surface, *along(-DT, r, r_dot, u_r, beta_r, beta_r_dot), alpha)
    scale = 1 + abs(u_r) + abs(r_dot) * r ** (M / N - 1)
    assert (ahead - behind) / (2 * DT) == pytest.approx(-K * np.sign(s1), abs=1e-6 * scale)
    # S2 = theta' - beta_theta with theta'' = u_theta:
    assert u_th - beta_th_dot == pytest.approx(-K * np.sign(s2), abs=1e-12)


def feng_s(r, r_dot, beta_r):
    g = N / M
    return r + np.sign(r_dot) * abs(r_dot) ** g / beta_r**g


@given(**states)
@example(r=1.0, r_dot=0.0, th_dot=0.0, beta_r=1.0, beta_r_dot=0.5, beta_th=0.0, beta_th_dot=0.0, K=1.0, alpha=1.0)
def test_ntsm_law_gives_fengs_reaching_law(r, r_dot, th_dot, beta_r, beta_r_dot, beta_th, beta_th_dot, K, alpha):
    """s = r + sig(r')^(n/m) / beta_r^(n/m) obeys s' = -(g K / b) |r'|^(g-1) sgn(S1), and s has S1's sign."""
    s1, s, u_r = ntsm_radial_control(r, r_dot, beta_r, beta_r_dot, K, M, N)
    assert s == pytest.approx(feng_s(r, r_dot, beta_r), rel=1e-12)
    assert np.sign(s) == np.sign(s1)
    g, b = N / M, beta_r ** (N / M)
    if abs(s1) < 1e-3:
        return
    ahead = feng_s(*along(DT, r, r_dot, u_r, beta_r, beta_r_dot))
    behind = feng_s(*along(-DT, r, r_dot, u_r, beta_r, beta_r_dot))
    expected = -(g * K / b) * abs(r_dot) ** (g - 1) * np.sign(s1)
    # Near r' = 0 the difference also sees sig(u_r t)^g over the step: |u_r DT|^g / (b DT).
    kink = 2 * abs(u_r * DT) ** g / (b * DT) if abs(r_dot) < 10 * abs(u_r) * DT else 0.0
    assert (ahead - behind) / (2 * DT) == pytest.approx(expected, abs=1e-5 * (1 + abs(u_r)) / b + kink)


def test_ntsm_law_has_no_negative_power_of_r():
    """Off the surface the TSM's u_r grows like r^((m-n)/n) as r -> 0; the NTSM's stays below K + its finite terms."""
    r = np.logspace(-8, -1, 8)  # above R_FLOOR, where the TSM term is floored
    _, _, u_ntsm = ntsm_radial_control(r, -0.5, 1.0, 0.0, 1.0, M, N)
    _, _, u_tsm, _ = polar_law("tsm", r, -0.5, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, M, N)
    bound = 1.0 + (1.0 / (N / M)) * 0.5 ** (2 - N / M)
    assert np.all(np.abs(u_ntsm) <= bound + 1e-12)
    slope = np.polyfit(np.log(r[:-4]), np.log(np.abs(u_tsm[:-4])), 1)[0]
    assert slope == pytest.approx((M - N) / N, abs=0.02)


@pytest.mark.parametrize("beta_r", [0.0, -0.7, NTSM_BETA_FLOOR])
def test_ntsm_without_direction_holds_the_range(beta_r):
    """Where beta_r does not point at the target the NTSM is the directionless law S1 = r', u_r = -K sgn(r')."""
    s1, s, u_r = ntsm_radial_control(2.0, 0.3, beta_r, 5.0, 1.5, M, N)
    assert (s1, s, u_r) == (0.3, 0.3, -1.5)


def cart_s(d, w, beta_r, beta_th):
    q = M / N
    jd = np.array([-d[1], d[0]])
    return w + beta_r * np.sign(d) * np.abs(d) ** q - beta_th * jd


@given(
    dx=st.floats(0.05, 5) | st.floats(-5, -0.05),
    dy=st.floats(0.05, 5) | st.floats(-5, -0.05),
    wx=st.floats(-2, 2),
    wy=st.floats(-2, 2),
    beta_r=st.floats(0.05, 2),
    beta_r_dot=st.floats(-1, 1),
    beta_th=st.floats(-1, 1),
    beta_th_dot=st.floats(-1, 1),
    K=st.floats(0.1, 5),
)
def test_cartesian_law_gives_minus_k_sign_per_axis(dx, dy, wx, wy, beta_r, beta_r_dot, beta_th, beta_th_dot, K):
    d, w = np.array([dx, dy]), np.array([wx, wy])
    sx, sy, a = cartesian_law(d, w, beta_r, beta_th, beta_r_dot, beta_th_dot, K, M, N)
    np.testing.assert_allclose([sx, sy], cart_s(d, w, beta_r, beta_th), rtol=1e-12, atol=1e-12)

    def at(t):
        return cart_s(d + w * t + 0.5 * a * t * t, w + a * t, beta_r + beta_r_dot * t, beta_th + beta_th_dot * t)

    rate = (at(DT) - at(-DT)) / (2 * DT)
    scale = 1 + np.abs(a) + np.abs(w) * np.abs(d) ** (M / N - 1)
    for j, s in enumerate((sx, sy)):
        if abs(s) > 1e-3:
            assert rate[j] == pytest.approx(-K * np.sign(s), abs=1e-6 * scale[j])


def test_cartesian_law_is_singular_on_the_targets_axes():
    """The reconstruction's discontinuity: starting on an axis of the target (d_x = 0, w_x != 0) the command is huge."""
    on_axis = cartesian_law([0.0, 3.0], [0.5, 0.0], 1.0, 0.0, 0.0, 0.0, 1.0, M, N)[2]
    near_axis = cartesian_law([1e-6, 3.0], [0.5, 0.0], 1.0, 0.0, 0.0, 0.0, 1.0, M, N)[2]
    off_axis = cartesian_law([2.0, 3.0], [0.5, 0.0], 1.0, 0.0, 0.0, 0.0, 1.0, M, N)[2]
    q = M / N
    assert abs(on_axis[0]) == pytest.approx(1.0 + q * 0.5 * R_FLOOR ** (q - 1), rel=1e-9)
    assert abs(near_axis[0]) > 50 and abs(off_axis[0]) < 2.0
    # The polar TSM at the same state is finite: the singularity is the Cartesian frame's.
    r, r_dot = 3.0, 0.0
    assert abs(polar_law("tsm", r, r_dot, 0.5 / 3, 1.0, 0.0, 0.0, 0.0)[2]) < 2.0


def test_names_and_exponents():
    assert SURFACES[0] == "tsm"
    assert surface_exponent("linear", M, N) == 1.0 and surface_exponent("ntsm", M, N) == M / N
    with pytest.raises(ValueError, match="surface: expected one of"):
        check_surface("sliding")
    with pytest.raises(ValueError, match="surface: expected one of"):
        polar_law("cartesian-tsm", 1, 0, 0, 1, 0, 0, 0)
    np.testing.assert_array_equal(signed_power([-8.0, 0.0, 8.0], 1 / 3), np.cbrt([-8.0, 0.0, 8.0]))
