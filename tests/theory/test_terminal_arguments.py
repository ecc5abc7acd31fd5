"""The terminal-mode closed forms of ``theory.terminal``: each argument named when wrong, zero where it is allowed."""

from __future__ import annotations

import numpy as np
import pytest

from tsm_analysis import theory


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: theory.reaching_time(np.nan, 1.0, 1.0), r"^s1_0: expected finite numbers"),
        (lambda: theory.reaching_time(1.0, np.inf, 1.0), r"^s2_0: expected finite numbers"),
        (lambda: theory.reaching_time(1.0, 1.0, 0.0), r"^K: expected > 0"),
        (lambda: theory.reaching_time_bound(-1.0, 1.0), r"^S0: expected >= 0"),
        (lambda: theory.reaching_time_bound(1.0, -1.0), r"^K: expected > 0"),
        (lambda: theory.rejects_disturbance(0.0, 0.5), r"^K: expected > 0"),
        (lambda: theory.rejects_disturbance(1.0, -0.5), r"^D: expected >= 0"),
        (lambda: theory.rejects_disturbance(np.nan, 0.5), r"^K: expected finite numbers"),
        (lambda: theory.disturbed_reaching_time_bound(1.0, 0.0, 0.5), r"^K: expected > 0"),
        (lambda: theory.disturbed_reaching_time_bound(1.0, 1.0, -0.5), r"^D: expected >= 0"),
        (lambda: theory.disturbed_reaching_time_bound(1.0, 1.0, np.nan), r"^D: expected finite numbers"),
        (lambda: theory.disturbed_reaching_time_bound(1.0, 1.0, 1.0), r"^D: expected a disturbance bound below K"),
        (lambda: theory.angular_sliding_range(-1.0, 0.5), r"^K: expected > 0"),
        (lambda: theory.angular_sliding_range(1.0, -0.5), r"^D: expected >= 0"),
        (lambda: theory.angular_sliding_range(1.0, np.nan), r"^D: expected finite numbers"),
    ],
)
def test_each_bad_argument_is_named_with_what_was_expected(call, message):
    """A bad gain, bound or initial value raises a ValueError starting with the argument's name."""
    with pytest.raises(ValueError, match=message):
        call()


def test_zero_is_allowed_for_a_bound_and_an_initial_value():
    """S0 = 0, D = 0 are valid (the robot on its surface, no disturbance); the results are the closed forms."""
    assert theory.reaching_time_bound(0.0, 2.0) == 0.0
    assert theory.reaching_time_bound(8.0, 2.0) == pytest.approx(2.0)  # sqrt(2 S0) / K
    assert theory.rejects_disturbance(1.0, 0.0) is True
    assert theory.disturbed_reaching_time_bound(3.0, 2.0, 0.0) == pytest.approx(1.5)
    assert theory.disturbed_reaching_time_bound(-3.0, 2.0, 0.5) == pytest.approx(2.0)  # |s0| / (K - D)
    assert theory.angular_sliding_range(2.0, 0.0) == 0.0
    assert theory.angular_sliding_range(2.0, 3.0) == pytest.approx(1.5)  # D / K


def test_rejection_is_strict_and_a_python_bool_for_scalars():
    """D < K rejects, D = K does not; scalars give a bool, arrays an array of them."""
    assert theory.rejects_disturbance(1.0, 0.999) is True
    assert theory.rejects_disturbance(1.0, 1.0) is False
    got = theory.rejects_disturbance(1.0, np.array([0.5, 1.0, 2.0]))
    assert isinstance(got, np.ndarray)
    np.testing.assert_array_equal(got, [True, False, False])


def test_reaching_time_takes_the_slower_component():
    """max(|S1(0)|, |S2(0)|) / K, elementwise over arrays."""
    assert theory.reaching_time(-3.0, 2.0, 1.5) == pytest.approx(2.0)
    np.testing.assert_allclose(theory.reaching_time([1.0, -4.0], [2.0, 1.0], 2.0), [1.0, 2.0])
