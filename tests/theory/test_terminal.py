import numpy as np
import pytest

from tsm_analysis import theory


def test_paper_value_of_convergence_time():
    assert theory.convergence_time(5.0) == pytest.approx(4.7591, abs=1e-4)
    assert theory.convergence_time(5.0, beta_r=2.0) == pytest.approx(4.7591 / 2, abs=1e-4)


def test_capture_radius_shortens_time():
    full = theory.convergence_time(5.0)
    assert theory.convergence_time(5.0, eps=1e-3) < full
    k = 2 / 5
    assert theory.convergence_time(5.0, eps=1e-3) == pytest.approx(2.5 * (5**k - 1e-3**k))


def test_vectorised():
    out = theory.convergence_time(np.array([1.0, 2.0]), beta_r=np.array([1.0, 2.0]))
    assert out.shape == (2,)


def test_ideal_sliding_range_inverts_convergence_time():
    tf = theory.convergence_time(3.0, 0.7, 2, 3)
    assert theory.ideal_sliding_range(tf, 3.0, 0.7, 2, 3) == pytest.approx(0.0, abs=1e-12)
    assert theory.ideal_sliding_range(0.0, 3.0, 0.7, 2, 3) == pytest.approx(3.0)


def test_reaching_times():
    assert theory.reaching_time(2.0, -3.0, 1.5) == pytest.approx(2.0)
    S0 = 0.5 * (2.0**2 + 3.0**2)
    assert theory.reaching_time_bound(S0, 1.5) == pytest.approx(np.sqrt(13) / 1.5)
    assert theory.reaching_time(2.0, -3.0, 1.5) <= theory.reaching_time_bound(S0, 1.5)


def test_singularity():
    assert theory.singularity_exponent(3, 5) == pytest.approx(0.2)
    assert theory.is_nonsingular(3, 5)
    assert not theory.is_nonsingular(2, 4)
    assert not theory.is_nonsingular(1, 3)


@pytest.mark.parametrize(
    "call, arg",
    [
        (lambda: theory.convergence_time(-1.0), "r0"),
        (lambda: theory.convergence_time(1.0, beta_r=0.0), "beta_r"),
        (lambda: theory.convergence_time(1.0, m=5, n=5), "n"),
        (lambda: theory.convergence_time(1.0, m=0, n=5), "m"),
        (lambda: theory.convergence_time(1.0, m=2.5, n=5), "m"),
        (lambda: theory.convergence_time(1.0, eps=2.0), "eps"),
        (lambda: theory.convergence_time(np.nan), "r0"),
        (lambda: theory.reaching_time(1.0, 1.0, 0.0), "K"),
        (lambda: theory.reaching_time(np.inf, 1.0, 1.0), "s1_0"),
        (lambda: theory.reaching_time_bound(-1.0, 1.0), "S0"),
        (lambda: theory.reaching_time_bound(1.0, -1.0), "K"),
        (lambda: theory.singularity_exponent(3, 2), "n"),
        (lambda: theory.is_nonsingular(3.0, 5), "m"),
    ],
)
def test_bad_arguments_name_the_argument(call, arg):
    with pytest.raises(ValueError, match=rf"^{arg}:"):
        call()


@pytest.mark.parametrize(("r0", "beta_r", "m", "n"), [(5.0, 1.0, 3, 5), (2.0, 0.7, 2, 3), (0.5, 2.0, 5, 7)])
def test_ideal_sliding_range_at_interior_times_against_an_integrated_ode(r0, beta_r, m, n):
    # Independent of the closed form: integrate r' = -beta_r r^(m/n) numerically.
    from scipy.integrate import solve_ivp

    tf = theory.convergence_time(r0, beta_r, m, n)
    times = np.array([0.1, 0.3, 0.5, 0.7, 0.9]) * tf
    sol = solve_ivp(
        lambda t, r: -beta_r * np.maximum(r, 0.0) ** (m / n), (0, times[-1]), [r0], t_eval=times, rtol=1e-11, atol=1e-13
    )
    assert np.allclose(theory.ideal_sliding_range(times, r0, beta_r, m, n), sol.y[0], rtol=1e-8, atol=1e-10)


def test_wilson_interval_against_published_values():
    from tsm_analysis.studies.stats import wilson_interval

    # 95 % Wilson score intervals (Newcombe 1998, Table I, and the standard textbook cases).
    lo, hi = wilson_interval([0, 5, 81, 10], [10, 10, 263, 10])
    assert np.allclose(lo, [0.0, 0.2366, 0.2553, 0.7225], atol=1e-4)
    assert np.allclose(hi, [0.2775, 0.7634, 0.3662, 1.0], atol=1e-4)


def test_smoothstep_scaling_at_known_values():
    from tsm_analysis.core.scaling import scaling_factor

    c = np.array([-0.1, 0.0, 0.25, 0.5, 0.75, 1.0, 2.0])
    sigma, dsigma = scaling_factor(c, 1.0)
    # x^2 (3 - 2x) and 6 x (1 - x) / D by hand at x = 0.25, 0.5, 0.75.
    assert np.allclose(sigma, [0, 0, 0.15625, 0.5, 0.84375, 1, 1])
    assert np.allclose(dsigma, [0, 0, 1.125, 1.5, 1.125, 0, 0])
    sigma2, dsigma2 = scaling_factor(np.array([1.0]), 2.0)
    assert np.allclose([sigma2[0], dsigma2[0]], [0.5, 0.75])
