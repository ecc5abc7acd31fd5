import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from tsm_analysis.core.sliding import sliding_lyapunov, sliding_surface, switching_function, tsm_control
from tsm_analysis.core.surfaces import SlidingParameters
from tsm_analysis.core.tsm import TSMGains


def test_switching_functions():
    s = np.array([-1.0, -0.01, 0.0, 0.01, 1.0])
    np.testing.assert_array_equal(switching_function(s, "sign"), np.sign(s))
    np.testing.assert_allclose(switching_function(s, "sat", 0.1), [-1, -0.1, 0, 0.1, 1])
    np.testing.assert_allclose(switching_function(s, "tanh", 0.1), np.tanh(s / 0.1))
    with pytest.raises(ValueError, match="law"):
        switching_function(s, "relay")


@given(
    st.floats(0.05, 10),
    st.floats(-3, 3),
    st.floats(-2, 2),
    st.floats(-2, 2),
    st.floats(-1, 1),
    st.floats(-1, 1),
    st.floats(0.1, 5),
)
def test_law_gives_s1_dot_equal_minus_k_sign(r, r_dot, th_dot, beta_r, beta_r_dot, beta_th_dot, K):
    """Along r'' = u_r with beta_r(t) = beta_r + beta_r' t, S1' = -K sgn(S1)."""
    m, n = 3, 5
    s1, s2 = sliding_surface(r, r_dot, th_dot, beta_r, 0.0, m, n)
    beta = SlidingParameters(beta_r, 0.0, beta_r_dot, beta_th_dot)
    u_r, u_th = tsm_control(r, r_dot, s1, s2, beta, TSMGains(K=K, m=m, n=n, switching="sign"))
    # Analytic S1' from the chain rule, with r'' = u_r:
    s1_dot = u_r + beta_r_dot * r ** (m / n) + beta_r * (m / n) * r ** ((m - n) / n) * r_dot
    assert s1_dot == pytest.approx(-K * np.sign(s1), abs=1e-9 * (1 + abs(u_r)))
    # S2' = theta'' - beta_theta' = u_theta - beta_theta'
    assert u_th - beta_th_dot == pytest.approx(-K * np.sign(s2), abs=1e-12)


def test_lyapunov_is_half_sum_of_squares():
    assert sliding_lyapunov(3.0, 4.0) == 12.5


def test_law_is_finite_at_r_zero():
    with np.errstate(all="raise"):
        u_r, u_th = tsm_control(0.0, 0.0, 0.0, 0.0, SlidingParameters(1.0), TSMGains())
    assert np.isfinite(u_r) and np.isfinite(u_th)
