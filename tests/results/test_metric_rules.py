"""Every status and metric rule of ``results.metrics`` on hand-built signals, either side of each threshold."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from tsm_analysis.core.obstacles import CLEARANCE_FAR
from tsm_analysis.core.tsm import CAPTURED
from tsm_analysis.results.metrics import robot_metrics, sliding_band

H = 0.01
T = np.arange(0.0, 2.0 + H / 2, H)


def run(r, S=None, acc=None, clearance=None, grad=None, halt=None, capture=0.1, band=0.02, trap=0.05, sampled=True):
    n = len(T)
    S = np.zeros(n) if S is None else np.asarray(S, float)
    acc = np.zeros((n, 2)) if acc is None else np.asarray(acc, float)
    clearance = np.full(n, CLEARANCE_FAR) if clearance is None else np.asarray(clearance, float)
    grad = np.ones(n) if grad is None else np.asarray(grad, float)
    return robot_metrics(
        T,
        np.asarray(r, float),
        S,
        S,
        np.zeros(n),
        np.zeros(n),
        acc,
        clearance,
        grad,
        capture,
        band,
        trap,
        sampled,
        halt,
    )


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
