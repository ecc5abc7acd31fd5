"""The surface family's closed forms on hand-derived cases, and every argument check naming its argument."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from tsm_analysis import theory

M, N = 3, 5
K_EXP = (N - M) / N  # 0.4


def test_cartesian_time_to_zero_is_the_slowest_axis():
    """With eps = 0 both axes are at 0 when the larger one is: n / (n - m) max|d_j|^k / beta."""
    assert theory.cartesian_convergence_time([3.0, -4.0], 2.0, M, N) == pytest.approx(4.0**0.4 / (0.4 * 2.0))
    # Other exponents: m/n = 1/3, k = 2/3.
    assert theory.cartesian_convergence_time([1.0, 8.0], 1.0, 1, 3) == pytest.approx(8.0 ** (2 / 3) * 1.5)


@given(st.floats(0.5, 10.0), st.floats(0.2, 3.0), st.floats(0.01, 0.9))
def test_cartesian_time_on_one_axis_is_the_scalar_curve(r0, beta, frac):
    """On one axis the range is |d|: |d|^k = |d0|^k - k beta t reaches eps at (|d0|^k - eps^k) / (k beta)."""
    eps = frac * r0
    expected = (r0**K_EXP - eps**K_EXP) / (K_EXP * beta)
    assert theory.cartesian_convergence_time([0.0, r0], beta, M, N, eps) == pytest.approx(expected, rel=1e-9)
    assert theory.cartesian_convergence_time([-r0, 0.0], beta, M, N, eps) == pytest.approx(expected, rel=1e-9)


def test_cartesian_time_on_the_diagonal():
    """Equal axes shrink together: the range sqrt(2) a(t) reaches eps where a = eps / sqrt(2)."""
    eps = 0.3
    expected = (1.0 - (eps / np.sqrt(2.0)) ** K_EXP) / (K_EXP * 1.5)
    assert theory.cartesian_convergence_time([1.0, 1.0], 1.5, M, N, eps) == pytest.approx(expected, rel=1e-9)


@pytest.mark.parametrize(
    ("kwargs", "arg"),
    [
        ({"offset": [1.0, 2.0, 3.0]}, "offset: expected a finite"),
        ({"offset": [np.nan, 1.0]}, "offset: expected a finite"),
        ({"offset": [np.inf, 1.0]}, "offset: expected a finite"),
        ({"offset": [1.0, 0.0], "beta_r": 0.0}, "beta_r: expected > 0"),
        ({"offset": [1.0, 0.0], "eps": -0.1}, "eps: expected >= 0"),
        ({"offset": [3.0, 4.0], "eps": 5.0}, "eps: expected a capture radius below"),
        ({"offset": [3.0, 4.0], "m": 5, "n": 3}, "n: expected an integer greater than m"),
    ],
)
def test_cartesian_time_rejects_bad_arguments_by_name(kwargs, arg):
    """Each bad argument of cartesian_convergence_time raises a ValueError naming it."""
    with pytest.raises(ValueError, match="^" + arg):
        theory.cartesian_convergence_time(**kwargs)


def test_cartesian_time_just_inside_the_start_range():
    """eps just below |d(0)| is a valid capture radius with a near-zero time."""
    t = theory.cartesian_convergence_time([3.0, 4.0], 1.0, M, N, 5.0 - 1e-9)
    assert 0.0 <= t < 1e-6


def test_slide_time_of_the_cartesian_surface_uses_the_bearing():
    """cartesian-tsm starts at r0 (cos b, sin b): on an axis it is the scalar curve, on the diagonal the axes tie."""
    eps = 0.2
    on_axis = (2.0**K_EXP - eps**K_EXP) / (K_EXP * 1.5)
    assert theory.surface_slide_time("cartesian-tsm", 2.0, np.pi / 2, 1.5, M, N, eps) == pytest.approx(on_axis)
    assert theory.surface_slide_time("cartesian-tsm", 2.0, 0.0, 1.5, M, N, eps) == pytest.approx(on_axis)
    assert theory.surface_slide_time("cartesian-tsm", 2.0, beta_r=1.5, m=M, n=N, eps=eps) == pytest.approx(on_axis)
    diagonal = (np.sqrt(2.0) ** K_EXP) / K_EXP  # eps = 0: each axis from sqrt(2), beta = 1
    assert theory.surface_slide_time("cartesian-tsm", 2.0, np.pi / 4) == pytest.approx(diagonal)


def test_slide_time_of_the_polar_surfaces_ignores_the_bearing():
    """The polar surfaces' time is the closed form of their curve, whatever the bearing, with each argument used."""
    # tsm with m/n = 1/3 (k = 2/3), beta 2, from 8 to 1: (8^(2/3) - 1) * 1.5 / 2.
    assert theory.surface_slide_time("tsm", 8.0, 1.0, 2.0, 1, 3, eps=1.0) == pytest.approx(3.0 * 1.5 / 2.0)
    assert theory.surface_slide_time("ntsm", 8.0, 2.0, 2.0, 1, 3) == pytest.approx(4.0 * 1.5 / 2.0)
    # linear: ln(r0 / eps) / beta.
    assert theory.surface_slide_time("linear", 4.0, 0.3, 2.0, eps=0.5) == pytest.approx(np.log(8.0) / 2.0)
    # fast-tsm: n / (alpha (n - m)) ln((alpha r0^k + beta) / (alpha eps^k + beta)), k = 2/3.
    expected = 3.0 / (0.5 * 2.0) * np.log((0.5 * 8.0 ** (2 / 3) + 2.0) / (0.5 * 1.0 + 2.0))
    assert theory.surface_slide_time("fast-tsm", 8.0, 0.0, 2.0, 1, 3, eps=1.0, alpha=0.5) == pytest.approx(expected)
    # alpha defaults to 1.
    expected = 3.0 / 2.0 * np.log((8.0 ** (2 / 3) + 2.0) / (1.0 + 2.0))
    assert theory.surface_slide_time("fast-tsm", 8.0, 0.0, 2.0, 1, 3, eps=1.0) == pytest.approx(expected)


def test_slide_time_rejects_an_unknown_surface():
    """An unknown surface name raises naming the surface."""
    with pytest.raises(ValueError, match="^surface:"):
        theory.surface_slide_time("integral", 1.0)


def test_convergence_time_closed_forms_and_defaults():
    """surface_convergence_time: the paper form of tsm, the logarithms of linear and fast-tsm, default gains 1."""
    assert theory.surface_convergence_time("tsm", 5.0) == pytest.approx(2.5 * 5.0**0.4)
    assert theory.surface_convergence_time("linear", np.e**2, eps=1.0) == pytest.approx(2.0)
    fast = 2.5 * np.log((5.0**0.4 + 1.0) / 1.0)
    assert theory.surface_convergence_time("fast-tsm", 5.0) == pytest.approx(fast)
    got = theory.surface_convergence_time("linear", np.array([np.e, np.e**3]), 1.0, eps=1.0)
    assert isinstance(got, np.ndarray) and got == pytest.approx([1.0, 3.0])


@pytest.mark.parametrize(
    ("surface", "kwargs", "arg"),
    [
        ("cartesian-tsm", {"r0": 1.0}, "surface: the Cartesian reconstruction"),
        ("linear", {"r0": 1.0}, "eps: expected > 0"),  # eps = 0 is no capture radius for an asymptotic curve
        ("linear", {"r0": 1.0, "eps": 1.0}, "eps: expected a capture radius below"),
        ("fast-tsm", {"r0": 1.0, "eps": 2.0}, "eps: expected a capture radius below"),
        ("fast-tsm", {"r0": 0.0}, "r0: expected > 0"),
        ("fast-tsm", {"r0": 1.0, "beta_r": -1.0}, "beta_r: expected > 0"),
        ("fast-tsm", {"r0": 1.0, "alpha": 0.0}, "alpha: expected > 0"),
        ("fast-tsm", {"r0": 1.0, "m": 0}, "m: expected an integer >= 1"),
        ("integral", {"r0": 1.0}, "surface: expected one of"),
    ],
)
def test_convergence_time_rejects_bad_arguments_by_name(surface, kwargs, arg):
    """Each bad argument of surface_convergence_time raises a ValueError naming it."""
    with pytest.raises(ValueError, match="^" + arg):
        theory.surface_convergence_time(surface, **kwargs)


def test_fast_tsm_accepts_a_zero_capture_radius():
    """fast-tsm reaches r = 0 in finite time, so eps = 0 is allowed (unlike linear)."""
    assert np.isfinite(theory.surface_convergence_time("fast-tsm", 2.0, eps=0.0))


def test_reaching_time_of_the_surfaces_with_a_sign_law():
    """max(|S1|, |S2|) / K for every surface but the NTSM, which raises naming the surface."""
    for surface in ("tsm", "fast-tsm", "linear", "cartesian-tsm"):
        assert theory.surface_reaching_time(surface, 3.0, -4.0, 2.0) == pytest.approx(2.0)
    with pytest.raises(ValueError, match="^surface: the reaching speed of 'ntsm' depends on r'"):
        theory.surface_reaching_time("ntsm", 3.0, -4.0, 2.0)


def test_levant_condition_either_side_of_its_floor():
    """K = 2, C = 0.5: gain^2 >= 4 C (K + C) / (K - C) = 10/3 suffices, just below does not, K <= C never."""
    floor = 4 * 0.5 * 2.5 / 1.5
    assert theory.levant_gain_floor(2.0, 0.5) == pytest.approx(floor)
    assert theory.super_twisting_gains_suffice(2.0, np.sqrt(floor) * (1 + 1e-9), 0.5)
    assert not theory.super_twisting_gains_suffice(2.0, np.sqrt(floor) * (1 - 1e-6), 0.5)
    assert not theory.super_twisting_gains_suffice(0.5, 100.0, 0.5)
    assert not theory.super_twisting_gains_suffice(0.4, 100.0, 0.5)
    # Without a perturbation any positive gains do (and the default bound is 0).
    assert theory.super_twisting_gains_suffice(1e-3, 1e-3, 0.0)
    assert theory.super_twisting_gains_suffice(1e-3, 1e-3)
    assert theory.levant_gain_floor(1.0, 0.0) == 0.0


@pytest.mark.parametrize(
    ("call", "arg"),
    [
        (lambda: theory.super_twisting_gains_suffice(0.0, 1.0), "K:"),
        (lambda: theory.super_twisting_gains_suffice(1.0, 0.0), "gain:"),
        (lambda: theory.super_twisting_gains_suffice(1.0, 1.0, -0.1), "bound:"),
        (lambda: theory.levant_gain_floor(0.5, 0.5), "K: expected a gain above bound"),
        (lambda: theory.levant_gain_floor(-1.0, 0.0), "K:"),
        (lambda: theory.levant_gain_floor(1.0, -0.5), "bound:"),
    ],
)
def test_levant_functions_name_a_bad_argument(call, arg):
    """The super-twisting gain checks raise ValueErrors naming the argument."""
    with pytest.raises(ValueError, match="^" + arg):
        call()


def test_singularity_exponents_of_every_surface():
    """tsm: (m - n)/n off the surface, (2m - n)/n on it; ntsm 0 off; linear 0 off and 1 on; defaults m, n = 3, 5."""
    assert theory.surface_singularity_exponent("tsm") == pytest.approx(0.2)
    assert theory.surface_singularity_exponent("tsm", 1, 4, on_surface=True) == pytest.approx(-0.5)
    assert theory.surface_singularity_exponent("cartesian-tsm", 1, 4, on_surface=False) == pytest.approx(-0.75)
    assert theory.surface_singularity_exponent("ntsm", 1, 4, on_surface=True) == pytest.approx(-0.5)
    assert theory.surface_singularity_exponent("ntsm", 1, 4, on_surface=False) == 0.0
    assert theory.surface_singularity_exponent("linear", on_surface=False) == 0.0
    assert theory.surface_singularity_exponent("linear", 1, 4) == 1.0
    with pytest.raises(ValueError, match="n: expected an integer greater than m"):
        theory.surface_singularity_exponent("tsm", 4, 4)


def test_ntsm_bound_with_every_argument():
    """beta^g |s0| / (g K v^(g - 1)) with g = n/m, each argument distinct; 2m <= n and bad gains raise by name."""
    g = 5 / 3
    expected = 2.0**g * 3.0 / (g * 4.0 * 0.5 ** (g - 1))
    assert theory.ntsm_reaching_time_bound(-3.0, 4.0, 2.0, 3, 5, speed_floor=0.5) == pytest.approx(expected)
    assert theory.ntsm_reaching_time_bound(3.0, 1.0, 1.0) == pytest.approx(3.0 / g)
    with pytest.raises(ValueError, match="n: expected 1 < n/m < 2"):
        theory.ntsm_reaching_time_bound(1.0, 1.0, 1.0, 2, 4)
    with pytest.raises(ValueError, match="^K:"):
        theory.ntsm_reaching_time_bound(1.0, 0.0, 1.0)
    with pytest.raises(ValueError, match="^speed_floor:"):
        theory.ntsm_reaching_time_bound(1.0, 1.0, 1.0, speed_floor=-1.0)
    with pytest.raises(ValueError, match="^beta_r:"):
        theory.ntsm_reaching_time_bound(1.0, 1.0, 0.0)
