"""The other methods and the safety filter: the batch engine against the python-control loop."""

from __future__ import annotations

import functools

import numpy as np
import pytest

import tsm_analysis.engines.interconnect as interconnect
from tsm_analysis.blocks.baselines import cbf_filter_block
from tsm_analysis.core.targets import StationaryTarget
from tsm_analysis.engines.batch import batchable, group_by_shape, prepare, simulate_batch
from tsm_analysis.engines.control import simulate
from tsm_analysis.scenario import ActuatorSpec, DiscSpec, RobotSpec, Scenario, SimulationSpec
from tsm_analysis.scenario.edit import with_method

H = 1e-3


def _scene(horizon: float = 0.12) -> Scenario:
    # Two robots driven at a disc and at each other, so the barrier conditions turn active within steps, each
    # starting where the barrier's guarantee holds (h' + 2 h >= 0 at t = 0: k0 = k1 = 4, roots -2, -2);
    # robot 2 has a norm bound the filter respects.
    return Scenario(
        name="filter-contract",
        robots=(
            RobotSpec("robot1", (-1.6, 0.05), (0.8, 0.0), StationaryTarget((2.0, 0.0)), radius=0.1),
            RobotSpec(
                "robot2",
                (1.4, 1.2),
                (-0.5, -0.75),
                StationaryTarget((-2.0, -1.0)),
                radius=0.1,
                actuator=ActuatorSpec(u_max=2.0),
            ),
        ),
        discs=(DiscSpec((0.0, 0.0), 1.0),),
        simulation=SimulationSpec(h=H, horizon=horizon, capture_radius=1e-3),
    )


CASES = [("pd", "none"), ("khatib", "none"), ("pd", "cbf"), ("tsm", "cbf"), ("khatib", "cbf")]


@pytest.mark.parametrize(("method", "safety"), CASES)
def test_the_batch_engine_is_the_python_control_loop_bit_for_bit(method, safety, monkeypatch):
    # The filter block with the batch's exact programme: every signal equal (the TSM block's compiled law and
    # the batch's numpy reference of it differ in the last bits).
    monkeypatch.setattr(interconnect, "cbf_filter_block", functools.partial(cbf_filter_block, solver="exact"))
    sc = with_method(_scene(), method, safety)
    assert batchable(sc)
    control, batch = simulate(sc), simulate_batch([sc])[0]
    assert list(control.output_labels) == list(batch.output_labels)
    if method == "tsm":
        np.testing.assert_allclose(batch.outputs, control.outputs, rtol=1e-13, atol=1e-13)
        assert {k: m["status"] for k, m in batch.metrics.items()} == {
            k: m["status"] for k, m in control.metrics.items()
        }
    else:
        np.testing.assert_array_equal(batch.outputs, control.outputs)
        assert batch.metrics == control.metrics


def test_the_filter_acts_and_clarabel_agrees_with_the_batch_to_1e8():
    sc = with_method(_scene(), "pd", "cbf")
    control, batch = simulate(sc), simulate_batch([sc])[0]
    nominal = np.stack([control.signal("robot1_a_nom[0]"), control.signal("robot1_a_nom[1]")])
    safe = np.stack([control.signal("robot1_a[0]"), control.signal("robot1_a[1]")])
    # The nominal command drives into the disc; the filter changed it for a good share of the steps.
    assert np.mean(np.any(np.abs(safe - nominal) > 1e-6, axis=0)) > 0.2
    np.testing.assert_allclose(batch.outputs, control.outputs, rtol=0, atol=1e-8)


def test_the_filter_keeps_robots_apart_where_pd_alone_collides():
    bare = simulate_batch([with_method(_scene(1.5), "pd")])[0]
    safe = simulate_batch([with_method(_scene(1.5), "pd", "cbf")])[0]
    assert "collision" in {m["status"] for m in bare.metrics.values()}
    assert {m["status"] for m in safe.metrics.values()}.isdisjoint({"collision"})
    assert min(m["min_clearance"] for m in safe.metrics.values()) > 0.0


def test_a_bound_the_filter_respects_reaches_the_filter_in_both_engines():
    sc = with_method(_scene(1.0), "pd", "cbf")
    res = simulate_batch([sc])[0]
    a = np.hypot(res.signal("robot2_a[0]"), res.signal("robot2_a[1]"))
    feasible = res.signal("robot2_cbf_infeasible") == 0
    assert feasible.mean() > 0.9
    assert a[feasible].max() <= 2.0 + 1e-9
    assert np.hypot(res.signal("robot2_a_nom[0]"), res.signal("robot2_a_nom[1]")).max() > 2.0


def test_methods_and_filters_are_shapes_of_their_own():
    scenes = [with_method(_scene(), *case) for case in CASES] + [_scene()]
    assert len(group_by_shape(scenes)) == len(scenes)
    with pytest.raises(ValueError, match="differs"):
        prepare(scenes[:2])


def test_mpc_runs_on_python_controls_engine_only():
    assert not batchable(with_method(_scene(), "mpc"))


def test_a_filtered_scene_reports_what_the_filter_needed_and_no_reaching_time_without_a_surface():
    res = simulate_batch([with_method(_scene(), "pd", "cbf")])[0]
    frame = res.metrics_frame()
    assert {"cbf_peak_slack", "cbf_infeasible_share"} <= set(frame.columns)
    assert frame["reaching_time"].isna().all()
    slack = res.signal("robot2_cbf_slack")
    assert frame.loc["robot2", "cbf_peak_slack"] == slack.max()
    assert frame.loc["robot2", "cbf_infeasible_share"] == np.mean(res.signal("robot2_cbf_infeasible") > 0.5)
