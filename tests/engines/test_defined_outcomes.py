"""Defined outcomes where a sampled loop used to go wrong: spirals, crashes, fly-throughs, tunnels, overflow."""

import dataclasses
import warnings

import numpy as np
import pytest

from tsm_analysis import load_scenario, simulate, simulate_batch
from tsm_analysis.core.targets import StationaryTarget, WaypointTarget
from tsm_analysis.engines.control import simulate as control_simulate
from tsm_analysis.scenario import ControllerSpec, DiscSpec, FieldSpec, RobotSpec, Scenario, SimulationSpec


def _one(position, velocity, target, discs=(), K=1.0, m=3, n=5, h=1e-3, horizon=4.0, capture=1e-3, **field):
    return Scenario(
        "case",
        (RobotSpec("robot1", position, velocity, target),),
        discs=tuple(discs),
        controller=ControllerSpec(K=K, m=m, n=n),
        field=FieldSpec(kind="directionless", **field),
        simulation=SimulationSpec(h=h, horizon=horizon, capture_radius=capture),
    )


def _both(sc):
    (batch,) = simulate_batch([sc])
    control = simulate(sc)
    np.testing.assert_array_equal(batch.outputs, control.outputs)
    return batch


@pytest.mark.parametrize("h", [4.2e-3, 2e-3])
def test_a_fast_pass_with_a_small_gain_converges_instead_of_spiralling_out(h):
    # Close past the target at 2.8 m/s with K = 0.71: theta' h stays near 0.07 for
    # seconds; the start-of-step command used to gain speed every step (range 1e29).
    sc = _one(
        (0.1, -0.13), (-2.6, -1.1), StationaryTarget((0.0, 0.0)), K=0.71, m=3, n=4, h=h, horizon=10.0, capture=0.01
    )
    res = _both(sc)
    m, tr = res.metrics["robot1"], res.robot("robot1")
    assert m["status"] == "converged" and m["final_range"] < 0.01
    assert np.max(tr.r) < 0.2 and m["peak_accel"] < 100.0


def test_a_waypoint_corner_near_the_robot_stays_bounded():
    target = WaypointTarget(((1.9, -4.7), (2.5, 0.92), (-2.4, -1.5)), (0.35, 4.2, 6.3))
    sc = _one((-1.5, 0.15), (0.0, 0.0), target, K=4.8, h=2.2e-3, horizon=10.0, capture=0.01)
    m = _both(sc).metrics["robot1"]
    assert m["status"] == "converged" and m["final_range"] < 0.01


def test_a_robot_that_hits_a_disc_stays_where_it_hit():
    sc = _one((-3.0, 0.0), (5.0, 0.0), StationaryTarget((3.0, 0.0)), discs=[DiscSpec((0.0, 0.0), 0.3)])
    res = _both(sc)
    m, tr = res.metrics["robot1"], res.robot("robot1")
    assert m["status"] == "collision"
    k = int(np.flatnonzero(tr.halted > 0.5)[0])
    # Where the straight approach along y = 0 meets the disc: x = -0.3.
    np.testing.assert_allclose(tr.position[k:], np.broadcast_to([-0.3, 0.0], tr.position[k:].shape), atol=1e-12)
    np.testing.assert_array_equal(tr.acceleration[k:], 0.0)
    np.testing.assert_array_equal(tr.halt_at[k:], 0.0)


def test_a_fly_through_is_not_converged():
    sc = _one((-1.0, 0.0), (4.0, 0.0), StationaryTarget((0.0, 0.0)), horizon=1.0, capture=0.01)
    res = _both(sc)
    m, tr = res.metrics["robot1"], res.robot("robot1")
    assert np.min(tr.r) <= 0.01 < tr.r[-1]  # it passed through the capture disc
    assert m["status"] == "timeout" and m["convergence_time"] is None
    assert m["tracking_error"] == pytest.approx(np.max(tr.r[np.argmax(tr.r <= 0.01) :]))


def test_a_robot_fast_enough_to_jump_a_disc_in_one_step_is_stopped_at_it():
    # 250 m/s with h = 5 ms: 1.25 per step past a disc of diameter 0.6.
    sc = _one((-0.5, 0.0), (250.0, 0.0), StationaryTarget((3.0, 0.0)), discs=[DiscSpec((0.0, 0.0), 0.3)], h=5e-3)
    res = _both(sc)
    m, tr = res.metrics["robot1"], res.robot("robot1")
    assert m["status"] == "collision"
    # Along the first step's chord, from x = -0.5 to -0.5 + h v + h^2 a / 2, the disc is at x = -0.3.
    h, a = 5e-3, tr.acceleration[0, 0]
    assert m["collision_time"] == pytest.approx(h * 0.2 / (h * 250.0 + 0.5 * h * h * a), rel=1e-12)
    np.testing.assert_allclose(tr.position[-1], [-0.3, 0.0], atol=1e-12)


@pytest.mark.parametrize("change", [{"position": (-1e300, 0.0)}, {"lam": 1e300}])
def test_absurd_values_diverge_at_once_without_warnings_or_nan(change):
    base = load_scenario("disc")
    if "lam" in change:
        sc = base.replace(field=dataclasses.replace(base.field, lam=change["lam"]))
    else:
        sc = base.replace(robots=(dataclasses.replace(base.robots[0], position=change["position"]), base.robots[0])[:1])
        sc = sc.replace(discs=())
    sc = sc.replace(simulation=dataclasses.replace(sc.simulation, horizon=0.05))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        res = _both(sc)
    m = res.metrics["robot1"]
    assert m["status"] == "diverged" and m["diverged_time"] == 0.0
    assert np.all(np.isfinite(res.outputs))
    assert all(v is None or isinstance(v, str) or np.isfinite(v) for v in m.values())


def test_a_simulation_too_long_for_memory_is_refused_before_it_starts():
    sc = load_scenario("disc")
    huge = sc.replace(simulation=dataclasses.replace(sc.simulation, h=1e-9))
    for run in (simulate, lambda s: simulate_batch([s])):
        with pytest.raises(
            ValueError, match=r"simulation\.h, simulation\.horizon: .* GiB .* simulation\.max_memory_mb"
        ):
            run(huge)
    small = sc.replace(simulation=dataclasses.replace(sc.simulation, horizon=0.01, max_memory_mb=1e-6))
    with pytest.raises(ValueError, match="max_memory_mb"):
        simulate(small)


def test_a_run_in_pieces_with_a_progress_bar_gives_the_same_samples():
    sc = load_scenario("paper-7.1")
    sc = sc.replace(simulation=dataclasses.replace(sc.simulation, horizon=0.5))
    np.testing.assert_array_equal(control_simulate(sc, progress=True).outputs, control_simulate(sc).outputs)


def test_a_robot_that_stops_at_capture_stays_where_it_stopped_and_is_converged():
    # Directionless approach along x to a target moving off along y at 0.3 m/s: the
    # robot stops at its first sample inside the capture disc and the target leaves.
    target = WaypointTarget(((0.0, 0.0), (0.0, 3.0)), (0.0, 10.0))
    sc = _one((1.0, 0.0), (0.0, 0.0), target, horizon=6.0, capture=0.05)
    stop = sc.replace(controller=dataclasses.replace(sc.controller, after_capture="stop"))
    res = _both(stop)
    tr, met = res.robot("robot1"), res.metrics["robot1"]
    k = int(np.argmax(tr.r < 0.05))
    # From the stop on: the same position, zero velocity, halted, whatever the target does.
    np.testing.assert_array_equal(tr.position[k:], np.broadcast_to(tr.position[k], tr.position[k:].shape))
    assert np.all(tr.velocity[k + 1 :] == 0.0) and np.all(tr.halted[k + 1 :] == 1.0)
    assert tr.r[-1] > 1.0  # the target went on
    assert met["status"] == "converged" and met["collision_time"] is None
    assert tr.time[k - 1] < met["convergence_time"] <= tr.time[k]
    tracking = _both(sc)
    assert tracking.metrics["robot1"]["status"] == "converged" and tracking.robot("robot1").r[-1] < 0.05
    ideal = simulate(stop.replace(simulation=dataclasses.replace(stop.simulation, mode="ideal")))
    assert ideal.metrics["robot1"]["status"] == "converged"
    assert ideal.metrics["robot1"]["convergence_time"] == pytest.approx(met["convergence_time"], abs=2e-2)
    np.testing.assert_allclose(ideal.robot("robot1").position[-1], tr.position[-1], atol=2e-2)


def test_contact_takes_precedence_over_a_stop_at_capture():
    from tsm_analysis.core.tsm import CAPTURED, ControlInput, TSMGains, tsm_controller
    from tsm_analysis.scenario.plan import build_plan

    sc = _one((1.0, 0.0), (0.0, 0.0), StationaryTarget((0.0, 0.0)), discs=[DiscSpec((1.0, 0.3), 0.2)])
    robot = build_plan(sc).robots[0]
    field, obstacles = robot.field, robot.obstacles
    gains = TSMGains(stop_radius=0.5, sample_time=1e-3)
    none = np.zeros((0, 2))
    # Inside the stop radius and clear of the disc: CAPTURED; touching the disc: contact (0).
    clear = tsm_controller(
        ControlInput((0.3, 0.0), (0.0, 0.0), (0.0, 0.0), (0, 0), (0, 0), none, none), field, obstacles, gains
    )
    touching = tsm_controller(
        ControlInput((0.9, 0.2), (0.0, 0.0), (1.2, 0.0), (0, 0), (0, 0), none, none), field, obstacles, gains
    )
    assert clear.halt_at == CAPTURED and np.all(clear.acceleration == 0.0)
    assert touching.halt_at == 0.0


def test_after_capture_must_be_track_or_stop():
    sc = _one((1.0, 0.0), (0.0, 0.0), StationaryTarget((0.0, 0.0)))
    with pytest.raises(ValueError, match="controller.after_capture"):
        sc.replace(controller=dataclasses.replace(sc.controller, after_capture="park"))
