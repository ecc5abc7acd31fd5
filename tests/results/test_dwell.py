"""The dwell: a capture that began in the run's last instants is not ``converged``."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import tsm_analysis as ta
from tsm_analysis.core.obstacles import CLEARANCE_FAR
from tsm_analysis.core.tsm import CAPTURED
from tsm_analysis.results.metrics import MetricSignals, held, robot_metrics
from tsm_analysis.scenario import DWELL_FRACTION
from tsm_analysis.scenario.edit import with_settings

H = 0.01
T = np.arange(0.0, 2.0 + H / 2, H)


def run(r, dwell, grad=None, halt=None, trap=0.05):
    n = len(T)
    z = np.zeros(n)
    grad = np.ones(n) if grad is None else np.asarray(grad, float)
    signals = MetricSignals(
        T, np.asarray(r, float), z, z, z, z, np.zeros((n, 2)), np.full(n, CLEARANCE_FAR), grad, halt
    )
    return robot_metrics(signals, 0.1, 0.02, trap, True, dwell=dwell)


@given(st.floats(0.05, 1.95), st.floats(0.0, 2.0))
def test_converged_exactly_when_the_last_stay_lasted_the_dwell(entry, dwell):
    # r falls linearly through the capture radius 0.1 at `entry` and stays below it.
    r = np.maximum(0.1 - 0.5 * (T - entry), 0.0)
    m = run(r, dwell)
    first = int(np.flatnonzero(r <= 0.1)[0])
    # The entry time read off the samples: interpolated between the two that straddle 0.1.
    expected = T[first - 1] + (r[first - 1] - 0.1) / (r[first - 1] - r[first]) * H
    stay = T[-1] - expected
    assert (m["status"] == "converged") == (stay >= dwell)
    if stay >= dwell:
        assert m["convergence_time"] == pytest.approx(expected, abs=1e-12)
    else:
        assert m["convergence_time"] is None and m["status"] == "timeout"
        # What happened is still measured: the capture's range and the tracking error after it.
        assert m["final_range"] <= 0.1 and m["tracking_error"] == pytest.approx(0.1, abs=0.5 * H + 1e-12)


def test_a_late_capture_at_a_critical_point_is_trapped_not_converged():
    r = np.interp(T, [0.0, 1.98, 2.0], [1.0, 0.1, 0.05])
    assert run(r, 0.0)["status"] == "converged"
    assert run(r, 0.04)["status"] == "timeout"
    assert run(r, 0.04, grad=np.zeros(len(T)))["status"] == "trapped"


def test_a_robot_that_stops_at_capture_is_converged_whatever_the_dwell():
    r = np.interp(T, [0.0, 1.99, 2.0], [1.0, 0.1, 0.05])
    halt = np.full(len(T), 2.0)
    halt[-1] = CAPTURED
    m = run(r, dwell=1.0, halt=halt)
    assert m["status"] == "converged" and m["convergence_time"] == pytest.approx(1.99, abs=1e-9)


def test_held_is_the_stay_against_the_dwell():
    assert held(1.0, 2.0, 1.0) and not held(1.0, 2.0, 1.0 + 1e-9) and not held(None, 2.0, 0.0)


def test_the_scenes_dwell_is_a_fraction_of_its_horizon_unless_set():
    sc = ta.load_scenario("disc")
    assert sc.dwell == DWELL_FRACTION * 15.0 == pytest.approx(0.3)
    assert with_settings(sc, horizon=10.0).dwell == pytest.approx(0.2)
    own = sc.replace(simulation={"dwell": 0.5})
    assert own.dwell == 0.5 and sc.replace(simulation={"dwell": 0.0}).dwell == 0.0
    for bad, message in ((-0.1, "simulation.dwell: expected a number >= 0"), (20.0, "at most the horizon 15")):
        with pytest.raises(ValueError, match=message):
            sc.replace(simulation={"dwell": bad})


def _late(mode: str) -> ta.Scenario:
    # directionless: the robot at rest 5 from its stationary target converges at about 6.01 s.
    return with_settings(ta.load_scenario("directionless"), horizon=6.06, mode=mode)


@pytest.mark.parametrize("mode", ["sampled", "ideal"])
def test_a_run_that_ends_just_after_the_capture_is_not_converged_in_either_engine(mode):
    sc = _late(mode)
    assert sc.dwell == pytest.approx(0.1212)
    late = ta.simulate(sc).metrics["robot1"]
    assert late["status"] == "timeout" and late["convergence_time"] is None
    assert late["final_range"] <= sc.simulation.capture_radius
    # With the old rule (no dwell) it is converged, within the dwell of the end.
    kept = ta.simulate(sc.replace(simulation={"dwell": 0.0})).metrics["robot1"]
    assert kept["status"] == "converged"
    assert 6.06 - sc.dwell < kept["convergence_time"] < 6.06
    # A longer horizon holds it: converged at the same time.
    longer = ta.simulate(with_settings(sc, horizon=7.06)).metrics["robot1"]
    assert longer["status"] == "converged"
    assert longer["convergence_time"] == pytest.approx(kept["convergence_time"], rel=1e-6)


def test_the_paper_examples_converge_well_before_their_dwell():
    # Every robot of the built-in paper scenes converges, if it does, long before horizon - dwell.
    for name in ta.builtin_scenarios():
        sc = ta.load_scenario(name)
        res = ta.simulate_batch([sc])[0]
        without = ta.simulate_batch([sc.replace(simulation={"dwell": 0.0})])[0]
        for robot in sc.robot_names:
            assert res.metrics[robot] == without.metrics[robot], (name, robot)
            conv = res.metrics[robot]["convergence_time"]
            assert conv is None or conv < sc.simulation.horizon - 5 * sc.dwell, (name, robot)


def test_the_kalman_filter_scene_of_the_issue_is_not_converged():
    # The disc scene, its target tracked through a constant-acceleration Kalman filter, a saturated
    # actuator and a random disturbance, the corrected potential and a 1 mm capture radius: inside
    # only for the last 0.02 s of 15 s, the noisy estimate flickering about the disc.
    sc = ta.load_scenario("disc").replace(
        field={"kind": "corrected"},
        robots={
            "robot1": {
                "estimator": {"kind": "kf-ca", "process_noise": 0.001, "measurement_std": 0.01, "seed": 1},
                "actuator": {"u_max": 3.0},
                "disturbance": {"kind": "random", "bound": 0.3, "hold": 0.5, "seed": 7},
            }
        },
    )
    res = ta.simulate_batch([sc])[0]
    m = res.metrics["robot1"]
    assert m["status"] == "timeout" and m["convergence_time"] is None
    # It did end inside, after a capture 2 % of the horizon could not hold.
    r = res.robot("robot1").r
    assert r[-1] <= 1e-3 and np.any(r[res.time > 15.0 - sc.dwell] > 1e-3)
    assert m["tracking_error"] > 1e-3
    kept = ta.simulate_batch([sc.replace(simulation={"dwell": 0.0})])[0].metrics["robot1"]
    assert kept["status"] == "converged" and kept["convergence_time"] > 14.9
