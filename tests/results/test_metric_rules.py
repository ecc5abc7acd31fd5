"""Every status and metric rule of ``results.metrics`` on hand-built signals, either side of each threshold."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from tsm_analysis.core.obstacles import CLEARANCE_FAR
from tsm_analysis.core.tsm import CAPTURED
from tsm_analysis.results.metrics import MetricSignals, robot_metrics, sliding_band

H = 0.01
T = np.arange(0.0, 2.0 + H / 2, H)


def run(r, S=None, acc=None, clearance=None, grad=None, halt=None, capture=0.1, band=0.02, trap=0.05, sampled=True):
    n = len(T)
    S = np.zeros(n) if S is None else np.asarray(S, float)
    acc = np.zeros((n, 2)) if acc is None else np.asarray(acc, float)
    clearance = np.full(n, CLEARANCE_FAR) if clearance is None else np.asarray(clearance, float)
    grad = np.ones(n) if grad is None else np.asarray(grad, float)
    signals = MetricSignals(T, np.asarray(r, float), S, S, np.zeros(n), np.zeros(n), acc, clearance, grad, halt)
    return robot_metrics(signals, capture, band, trap, sampled)


def test_capture_time_is_interpolated_between_the_straddling_samples():
    # r falls linearly from 1 to 0 over 2 s: r = 0.1 at t = 1.8 exactly, between samples only by rounding.
    r = 1.0 - 0.5 * T
    m = run(r)
    assert m["status"] == "converged"
    assert m["convergence_time"] == pytest.approx(1.8, abs=1e-12)
    # Off the grid: r = 0.1 at t = 1.8 + H / 4, so the entry lies a quarter into the step.
    m = run(1.0 - 0.9 / (1.8 + H / 4) * T)
    assert m["convergence_time"] == pytest.approx(1.8 + H / 4, abs=1e-12)


def test_a_fly_through_is_not_converged_and_a_late_entry_is_the_one_counted():
    # In at 0.85 s, out again up to 0.5, back in for good at 1.4 + 0.4 / 0.9 s.
    r = np.interp(T, [0.0, 0.95, 1.4, 1.9, 2.0], [1.0, 0.05, 0.5, 0.05, 0.05])
    m = run(r)
    assert m["status"] == "converged"
    assert m["convergence_time"] == pytest.approx(1.4 + 0.4 / 0.9, abs=1e-9)
    assert m["tracking_error"] == pytest.approx(0.5)
    r2 = np.where(T < 1.0, 1.0 - T, T - 0.95)  # touches 0.05 at 1 s, leaves
    m2 = run(r2)
    assert m2["status"] != "converged" and m2["convergence_time"] is None


@given(st.floats(0.0, 0.06))
@example(0.0199999)  # just inside 2 K h (K = 1, h = 0.01)
@example(0.0200001)  # just outside
def test_reaching_time_is_the_first_sample_inside_the_sliding_band(level):
    band = sliding_band(1.0, H, "sign", 0.5)
    assert band == pytest.approx(0.02)
    S = np.where(T < 1.0, 1.0 - T, level)
    m = run(np.ones(len(T)), S=S, band=band)
    if level <= band:
        assert m["reaching_time"] == pytest.approx(T[np.argmax(S <= band)])
    else:
        assert m["reaching_time"] == pytest.approx(T[np.argmax(S <= band)]) if (S <= band).any() else True
        assert m["reaching_time"] is None or m["reaching_time"] < 1.0 + 1e-9


def test_band_of_the_boundary_layer_laws_is_at_least_phi():
    assert sliding_band(1.0, H, "sat", 0.05) == 0.05
    assert sliding_band(1.0, H, "tanh", 0.001) == pytest.approx(0.02)


def test_timeout_when_nothing_happens():
    m = run(np.full(len(T), 2.0), S=np.full(len(T), 1.0))
    assert m["status"] == "timeout"
    assert m["convergence_time"] is m["reaching_time"] is m["collision_time"] is None
    assert m["min_clearance"] is None  # no obstacle in the scene


def test_trapped_at_the_threshold_of_grad_over_r():
    r = np.full(len(T), 2.0)
    assert run(r, grad=np.full(len(T), 0.099))["status"] == "trapped"  # 0.0495 <= 0.05
    assert run(r, grad=np.full(len(T), 0.101))["status"] == "timeout"


def test_control_effort_is_the_zero_order_hold_integral():
    acc = np.column_stack([np.full(len(T), 3.0), np.full(len(T), 4.0)])
    m = run(np.ones(len(T)), acc=acc)
    assert m["control_effort"] == pytest.approx(25.0 * 2.0)  # |a|^2 = 25 held over 2 s
    assert m["peak_accel"] == pytest.approx(5.0)
    ramp = np.column_stack([T, np.zeros(len(T))])
    cont = run(np.ones(len(T)), acc=ramp, sampled=False)
    assert cont["control_effort"] == pytest.approx(8.0 / 3.0, rel=1e-4)  # trapezoid of t^2 on [0, 2]


def test_metrics_stop_at_a_collision_along_the_step():
    clearance = np.where(T < 1.0, 1.0, -0.1)
    halt = np.full(len(T), 2.0)
    k = int(np.argmax(T >= 1.0)) - 1
    halt[k] = 0.25  # contact a quarter into the step from t_k
    # The robot stands stopped at sample k + 1; what a record holds after that is not read.
    acc = np.column_stack([np.where(np.arange(len(T)) <= k + 1, 1.0, 100.0), np.zeros(len(T))])
    m = run(np.full(len(T), 2.0), acc=acc, clearance=clearance, halt=halt)
    assert m["status"] == "collision"
    assert m["collision_time"] == pytest.approx(T[k] + 0.25 * H)
    assert m["peak_accel"] == pytest.approx(1.0)
    assert m["min_clearance"] == pytest.approx(-0.1)
    assert m["control_effort"] == pytest.approx(1.0 * T[k + 1])


def test_divergence_and_capture_stops():
    halt = np.full(len(T), 2.0)
    halt[50] = -1.0  # DIVERGED
    m = run(np.full(len(T), 2.0), halt=halt)
    assert m["status"] == "diverged" and m["diverged_time"] == pytest.approx(T[50])
    halt = np.full(len(T), 2.0)
    r = 1.0 - 0.5 * T
    k = int(np.argmax(r <= 0.1))
    halt[k] = CAPTURED
    m = run(r, halt=halt)
    assert m["status"] == "converged" and m["convergence_time"] == pytest.approx(1.8, abs=1e-12)


def test_non_finite_signals_are_a_divergence_never_a_nan_metric():
    r = np.ones(len(T))
    r[120:] = np.nan
    m = run(r)
    assert m["status"] == "diverged" and m["diverged_time"] == pytest.approx(T[120])
    assert all(np.isfinite(v) for v in m.values() if isinstance(v, float))


def full(time, r, u_r=None, u_theta=None, acc=None, clearance=None, grad=None, halt=None, sampled=True, S=None):
    n = len(time)
    zero = np.zeros(n)
    signals = MetricSignals(
        np.asarray(time, float),
        np.asarray(r, float),
        zero + 1.0 if S is None else np.asarray(S, float),
        zero + 1.0 if S is None else np.asarray(S, float),
        zero if u_r is None else np.asarray(u_r, float),
        zero if u_theta is None else np.asarray(u_theta, float),
        np.zeros((n, 2)) if acc is None else np.asarray(acc, float),
        np.full(n, CLEARANCE_FAR) if clearance is None else np.asarray(clearance, float),
        np.ones(n) if grad is None else np.asarray(grad, float),
        None if halt is None else np.asarray(halt, float),
    )
    return robot_metrics(signals, 0.1, 0.02, 0.05, sampled)


def test_the_sign_and_super_twisting_bands_are_2_k_h():
    """2 K h for sign and super-twisting (whatever phi), max(2 K h, phi) for the boundary layers."""
    assert sliding_band(2.0, 0.01, "sign", 1.0) == pytest.approx(0.04)
    assert sliding_band(2.0, 0.01, "super-twisting", 1.0) == pytest.approx(0.04)
    assert sliding_band(2.0, 0.01, "sat", 1.0) == 1.0


def test_a_robot_inside_from_the_start_converged_at_the_start():
    """Inside the capture disc throughout: converged at t[0], tracking error the largest range, from a late t[0]."""
    time = 5.0 + np.arange(10) * 0.1
    m = full(time, np.linspace(0.09, 0.01, 10))
    assert m["status"] == "converged" and m["convergence_time"] == pytest.approx(5.0)
    assert m["tracking_error"] == pytest.approx(0.09)
    assert m["final_range"] == pytest.approx(0.01)


def test_an_entry_in_the_first_step_is_interpolated():
    """r = 0.2 then 0.05: the capture radius 0.1 is crossed two thirds into the first step."""
    m = full([0.0, 0.3, 0.6], [0.2, 0.05, 0.04])
    assert m["convergence_time"] == pytest.approx(0.2)


def test_a_range_exactly_at_the_capture_radius_is_inside():
    """r = capture_radius counts as captured, and S exactly at the band as sliding."""
    m = full([0.0, 1.0, 2.0], [1.0, 0.1, 0.1], S=[1.0, 0.02, 0.02])
    assert m["status"] == "converged" and m["convergence_time"] == pytest.approx(1.0)
    assert m["reaching_time"] == pytest.approx(1.0)


def test_a_robot_that_never_entered_has_no_tracking_error_and_its_last_range():
    """Never inside the capture disc: tracking_error None, final_range the last range (not another sample's)."""
    m = full([0.0, 1.0, 2.0, 3.0], [5.0, 4.0, 3.0, 2.5])
    assert m["tracking_error"] is None and m["final_range"] == pytest.approx(2.5)


def test_peaks_are_the_largest_magnitudes_read():
    """peak_u_r, peak_u_theta and peak_accel are the largest |value| up to the end of the record."""
    m = full([0.0, 1.0, 2.0], [5.0, 4.0, 3.0], u_r=[1.0, -3.0, 2.0], u_theta=[-0.5, 0.25, 0.0],
             acc=[[0.0, 0.0], [3.0, 4.0], [1.0, 0.0]])  # fmt: skip
    assert (m["peak_u_r"], m["peak_u_theta"], m["peak_accel"]) == pytest.approx((3.0, 0.5, 5.0))


def test_a_record_non_finite_from_its_first_sample():
    """Diverged at t[0]: only that sample is read, its NaNs stand as 0 and final_range is 0, never NaN."""
    m = full([0.0, 1.0, 2.0], [np.nan, 1.0, 1.0], u_r=[np.nan, 9.0, 9.0], acc=[[np.nan, 0.0], [9.0, 0.0], [9.0, 0.0]])
    assert m["status"] == "diverged" and m["diverged_time"] == 0.0
    assert (m["peak_u_r"], m["peak_accel"], m["control_effort"], m["final_range"]) == (0.0, 0.0, 0.0, 0.0)
    m = full([0.0, 1.0], [1.0, 1.0], clearance=[np.nan, 1.0])
    assert m["status"] == "diverged" and m["min_clearance"] is None


def test_a_nan_command_diverges_at_its_sample():
    """A non-finite acceleration, even with every other signal finite, is a divergence at that sample."""
    acc = np.zeros((5, 2))
    acc[3, 1] = np.inf
    m = full(np.arange(5.0), np.full(5, 2.0), acc=acc)
    assert m["status"] == "diverged" and m["diverged_time"] == 3.0


def test_a_divergence_at_the_second_sample_reads_the_first_only():
    """halt_at = DIVERGED at t[1]: the record read is t[0] alone, so final_range is r[0]."""
    m = full([0.0, 1.0, 2.0], [3.0, 2.0, 1.0], halt=[2.0, -1.0, 2.0])
    assert m["status"] == "diverged" and m["final_range"] == 3.0 and m["control_effort"] == 0.0


@pytest.mark.parametrize(("halt_at", "time"), [(0.0, 1.0), (1.0, 2.0), (0.5, 1.5)])
def test_contact_within_the_step_is_a_collision_never_a_divergence(halt_at, time):
    """halt_at in [0, 1] at t_k = 1 (h = 1) is a collision at t_k + halt_at h; halt_at = 0 is not a divergence."""
    m = full([0.0, 1.0, 2.0, 3.0], [3.0, 3.0, 3.0, 3.0], halt=[2.0, halt_at, 2.0, 2.0])
    assert m["status"] == "collision" and m["collision_time"] == pytest.approx(time)
    assert m["diverged_time"] is None


def test_zero_clearance_is_contact_at_the_sample():
    """Without halt_at, clearance <= 0 halts at the sample (0 into the step); a clearance of 0.5 does not."""
    m = full([0.0, 1.0, 2.0, 3.0], [3.0] * 4, clearance=[1.0, 0.0, 1.0, 1.0])
    assert m["status"] == "collision" and m["collision_time"] == pytest.approx(1.0)
    assert full([0.0, 1.0, 2.0], [3.0] * 3, clearance=[1.0, 0.5, 1.0])["status"] == "timeout"
    # With a halt_at of 2 (no contact along the step) a zero clearance still halts, at the end of the step.
    m = full([0.0, 1.0, 2.0, 3.0], [3.0] * 4, clearance=[1.0, 0.0, 1.0, 1.0], halt=[2.0] * 4)
    assert m["status"] == "collision" and m["collision_time"] == pytest.approx(2.0)


def test_collision_time_at_the_record_ends_and_in_continuous_time():
    """Contact at the last sample has no step to go along; a continuous record has none either."""
    m = full([0.0, 1.0, 2.0], [3.0] * 3, halt=[2.0, 2.0, 0.5])
    assert m["collision_time"] == pytest.approx(2.0)
    m = full([0.0, 1.0, 2.0, 3.0], [3.0] * 4, halt=[2.0, 2.0, 0.5, 2.0])
    assert m["collision_time"] == pytest.approx(2.5)
    m = full([0.0, 1.0, 2.0, 3.0], [3.0] * 4, halt=[2.0, 0.5, 2.0, 2.0], sampled=False)
    assert m["collision_time"] == pytest.approx(1.0)


def test_effort_on_short_records():
    """A record of one sample has no effort; of two, the first command held over the step (or the trapezoid)."""
    acc = [[1.0, 0.0], [2.0, 0.0], [3.0, 0.0]]
    m = full([0.0, 0.5, 1.0], [3.0] * 3, acc=acc, halt=[0.0, 2.0, 2.0])
    assert m["control_effort"] == pytest.approx(1.0 * 0.5)
    m = full([0.0, 0.5, 1.0], [3.0] * 3, acc=acc, halt=[0.0, 2.0, 2.0], sampled=False)
    assert m["control_effort"] == pytest.approx(0.5 * (1.0 + 4.0) * 0.5)
    for sampled in (True, False):
        assert (
            full([0.0, 0.5, 1.0], [3.0] * 3, acc=acc, halt=[-1.0, 2.0, 2.0], sampled=sampled)["control_effort"] == 0.0
        )
    # Three samples held: |a_0|^2 h + |a_1|^2 h.
    assert full([0.0, 0.5, 1.0], [3.0] * 3, acc=acc)["control_effort"] == pytest.approx((1.0 + 4.0) * 0.5)


def test_trapped_is_judged_on_the_last_tenth_of_the_horizon():
    """From t0 = 1 over 25 steps of 0.1 the last tenth holds the samples 23-25 only, whose median decides."""
    time = 1.0 + 0.1 * np.arange(26)
    r = np.ones(26)
    grad = np.full(26, 1.0)  # |grad L| / r = 1: not trapped
    grad[23:25] = 0.01  # samples 23, 24 trapped-like, 22 and 25 not: the median of 23-25 is 0.01
    assert full(time, r + 1.0, grad=grad * 2.0)["status"] == "trapped"
    grad[23:25] = 1.0
    assert full(time, r + 1.0, grad=grad * 2.0)["status"] == "timeout"
    # Exactly at the tolerance counts as trapped.
    assert full(time, r, grad=np.full(26, 0.05))["status"] == "trapped"
