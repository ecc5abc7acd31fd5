import warnings

import control as ct
import numpy as np
import pytest

from tsm_analysis import closed_loop, load_scenario
from tsm_analysis.blocks import controller_inputs, point_mass, target_generator, tsm_controller_block, zoh_step
from tsm_analysis.core.targets import CircleTarget, LineTarget, StationaryTarget, WaypointTarget


def test_zoh_plant_is_exact_for_constant_acceleration():
    h = 0.01
    plant = point_mass("robot1", dt=h)
    assert isinstance(plant, ct.NonlinearIOSystem) and plant.isdtime(strict=True)
    assert plant.input_labels == ["a[0]", "a[1]"]
    assert plant.output_labels == ["p[0]", "p[1]", "v[0]", "v[1]"]
    T = np.arange(101) * h
    a = np.array([0.3, -0.7])
    resp = ct.input_output_response(plant, T, np.tile(a[:, None], (1, 101)), X0=[1.0, 2.0, 0.5, 0.0])
    t = T[-1]
    np.testing.assert_allclose(
        resp.outputs[:2, -1], [1.0, 2.0] + np.array([0.5, 0.0]) * t + 0.5 * a * t * t, atol=1e-12
    )
    np.testing.assert_allclose(resp.outputs[2:, -1], [0.5, 0.0] + a * t, atol=1e-12)


def test_continuous_plant():
    plant = point_mass("robot1")
    assert plant.isctime(strict=True)
    np.testing.assert_allclose(plant._rhs(0.0, np.array([0, 0, 1.0, 2.0]), np.array([3.0, 4.0])), [1, 2, 3, 4])


def test_zoh_step_vectorised():
    p, v = zoh_step(np.zeros((3, 2)), np.ones((3, 2)), np.ones((3, 2)), 0.1)
    np.testing.assert_allclose(p, 0.105)
    np.testing.assert_allclose(v, 1.1)


@pytest.mark.parametrize(
    "target",
    [
        StationaryTarget((1.0, 2.0)),
        CircleTarget((0.0, 0.0), 2.0, 0.5, 0.3),
        LineTarget((1.0, 0.0), (0.2, -0.1)),
        WaypointTarget(((0.0, 0.0), (1.0, 0.0), (1.0, 2.0)), (0.0, 1.0, 3.0)),
    ],
)
def test_target_generators_are_consistent(target):
    block = target_generator(target, "target1", dt=0.01)
    assert block.output_labels == ["p[0]", "p[1]", "v[0]", "v[1]", "a[0]", "a[1]"] and block.ninputs == 0
    t, eps = 0.7, 1e-6
    y = block._out(t, [], [])
    lo, hi = target(t - eps), target(t + eps)
    np.testing.assert_allclose(y[2:4], (hi.position - lo.position) / (2 * eps), atol=1e-6)
    np.testing.assert_allclose(y[4:6], (hi.velocity - lo.velocity) / (2 * eps), atol=1e-5)


def test_waypoints_hold_the_ends():
    wp = WaypointTarget(((0.0, 0.0), (2.0, 0.0)), (1.0, 2.0))
    np.testing.assert_allclose(wp(0.0).position, [0.0, 0.0])
    np.testing.assert_allclose(wp(5.0).position, [2.0, 0.0])
    np.testing.assert_allclose(wp(1.5).velocity, [2.0, 0.0])
    np.testing.assert_allclose(wp(5.0).velocity, [0.0, 0.0])


@pytest.mark.parametrize("name", ["directionless", "disc"])
def test_controller_is_safe_on_all_zero_inputs(name):
    sc = load_scenario(name)
    block = tsm_controller_block(sc.direction_field_for(0), sc.obstacles_for(0), sc.gains(), "ctrl1", dt=1e-3)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with np.errstate(all="raise"):
            y = block._out(0.0, [], np.zeros(block.ninputs))
    assert np.all(np.isfinite(y))
    assert block.output_labels[:2] == ["a[0]", "a[1]"]
    assert set(["r", "S1", "S2", "u_r", "u_th", "b_r", "b_th"]) <= set(block.output_labels)


def test_controller_inputs_name_every_other_robot():
    names = controller_inputs(2)
    assert names[:4] == ["p[0]", "p[1]", "v[0]", "v[1]"]
    assert "obs2_v[1]" in names and len(names) == 10 + 8


def test_closed_loop_is_made_of_named_blocks():
    sc = load_scenario("disc")
    cl = closed_loop(sc)
    assert isinstance(cl, ct.InterconnectedSystem)
    assert [s.name for s in cl.syslist] == ["robot1", "target1", "ctrl1"]
    assert all(isinstance(s, ct.NonlinearIOSystem) for s in cl.syslist)
    assert cl.state_labels == ["robot1_p[0]", "robot1_p[1]", "robot1_v[0]", "robot1_v[1]"]
    assert "robot1_u_r" in cl.output_labels and "robot1_target_p[0]" in cl.output_labels


def test_two_robot_loop_wires_each_as_the_others_obstacle():
    from tsm_analysis.scenario import RobotSpec, Scenario, SimulationSpec

    sc = Scenario(
        "pair",
        (
            RobotSpec("r1", (3.0, 0.0), (0.0, 0.0), StationaryTarget((-3.0, 0.0))),
            RobotSpec("r2", (-3.0, 0.5), (0.0, 0.0), StationaryTarget((3.0, 0.0))),
        ),
        simulation=SimulationSpec(h=1e-3, horizon=0.1),
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # an unused-signal warning is a wiring bug
        cl = closed_loop(sc)
    assert [s.name for s in cl.syslist] == ["r1", "target1", "ctrl1", "r2", "target2", "ctrl2"]
    x = np.array([3.0, 0.0, 0.0, 0.0, -3.0, 0.5, 0.0, 0.0])
    y = cl._out(0.0, x, [])
    labels = cl.output_labels
    # ctrl1 sees r2 as obstacle 1: its clearance is the distance between the robots.
    assert y[labels.index("r1_clearance")] == pytest.approx(np.hypot(6.0, 0.5))


def test_controller_memo_evaluates_the_law_once_per_robot_per_step(monkeypatch):
    """python-control calls each output function with all-zero inputs first, then
    with the step's inputs again and again; the memo keeps both, so the law runs
    once per robot per step (plus the zero-input call once per robot)."""
    import tsm_analysis.blocks.controller as controller_module
    from tsm_analysis.simulate import initial_state

    calls = []
    law = controller_module.tsm_controller

    def counted(*args, **kwargs):
        calls.append(1)
        return law(*args, **kwargs)

    monkeypatch.setattr(controller_module, "tsm_controller", counted)
    sc = load_scenario("paper-7.1")
    system = closed_loop(sc)
    steps = 50
    response = ct.input_output_response(system, np.arange(steps) * sc.simulation.h, 0, X0=initial_state(sc, system))
    assert response.outputs.shape[1] == steps
    # A memo that evicted the oldest insertion dropped the zero-input entry
    # every other step: 1.5 evaluations per robot per step.
    assert len(calls) <= len(sc.robots) * (steps + 1)
