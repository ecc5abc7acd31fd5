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
