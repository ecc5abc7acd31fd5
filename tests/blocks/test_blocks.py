import warnings

import control as ct
import numpy as np
import pytest

from tsm_analysis import load_scenario
from tsm_analysis.blocks import controller_inputs, point_mass, target_generator, tsm_controller_block
from tsm_analysis.core.targets import CircleTarget, LineTarget, StationaryTarget, WaypointTarget
from tsm_analysis.scenario.plan import controller_gains, robot_field, robot_obstacles


def test_zoh_plant_is_exact_for_constant_acceleration():
    h = 0.01
    plant = point_mass("robot1", dt=h)
    assert isinstance(plant, ct.NonlinearIOSystem) and plant.isdtime(strict=True)
    assert plant.input_labels == ["a[0]", "a[1]", "halt_at"]
    assert plant.output_labels == ["p[0]", "p[1]", "v[0]", "v[1]", "halted"]
    T = np.arange(101) * h
    a = np.array([0.3, -0.7])
    U = np.vstack([np.tile(a[:, None], (1, 101)), np.full((1, 101), 2.0)])  # halt_at 2: never halts
    resp = ct.input_output_response(plant, T, U, X0=[1.0, 2.0, 0.5, 0.0, 0.0])
    t = T[-1]
    np.testing.assert_allclose(
        resp.outputs[:2, -1], [1.0, 2.0] + np.array([0.5, 0.0]) * t + 0.5 * a * t * t, atol=1e-12
    )
    np.testing.assert_allclose(resp.outputs[2:4, -1], [0.5, 0.0] + a * t, atol=1e-12)
    assert not resp.outputs[4].any()


def test_zoh_plant_halts_along_its_step_and_stays():
    h = 0.1
    plant = point_mass("robot1", dt=h)
    T = np.arange(6) * h
    # halt_at 0.25 at the third sample: a quarter of the way along that step, then still.
    halt = np.array([2.0, 2.0, 0.25, 0.0, 0.0, 0.0])
    U = np.vstack([np.zeros((2, 6)), halt])
    resp = ct.input_output_response(plant, T, U, X0=[0.0, 0.0, 1.0, 0.0, 0.0])
    np.testing.assert_allclose(resp.outputs[0], [0.0, 0.1, 0.2, 0.225, 0.225, 0.225], atol=1e-15)
    np.testing.assert_array_equal(resp.outputs[2], [1.0, 1.0, 1.0, 0.0, 0.0, 0.0])
    np.testing.assert_array_equal(resp.outputs[4], [0, 0, 0, 1, 1, 1])


def test_continuous_plant():
    plant = point_mass("robot1")
    assert plant.isctime(strict=True)
    rhs = plant._rhs(0.0, np.array([0, 0, 1.0, 2.0, 0.0]), np.array([3.0, 4.0, 2.0]))
    np.testing.assert_allclose(rhs, [1, 2, 3, 4, 0])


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
    block = tsm_controller_block(robot_field(sc, 0), robot_obstacles(sc, 0), controller_gains(sc), "ctrl1", dt=1e-3)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with np.errstate(all="raise"):
            y = block._out(0.0, [], np.zeros(block.ninputs))
    assert np.all(np.isfinite(y))
    assert block.output_labels[:2] == ["a[0]", "a[1]"]
    assert set(["r", "S1", "S2", "u_r", "u_theta", "beta_r", "beta_theta"]) <= set(block.output_labels)


def test_controller_inputs_name_every_other_robot():
    names = controller_inputs(2)
    assert names[:5] == ["p[0]", "p[1]", "v[0]", "v[1]", "halted"]
    assert "obs2_v[1]" in names and "obs2_a[1]" in names and len(names) == 11 + 2 * 6
