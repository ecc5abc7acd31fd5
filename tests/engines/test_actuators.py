"""Actuator stages and scene disturbances in both engines.

The oracle is the plant itself: the applied acceleration is read back from
the recorded velocity, ``(v_(k+1) - v_k) / h`` (exact under the zero-order
hold), and compared with what each stage must make of the recorded command.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from tsm_analysis import theory
from tsm_analysis.core.actuator import saturate
from tsm_analysis.engines.batch import simulate_batch
from tsm_analysis.engines.control import simulate
from tsm_analysis.engines.interconnect import closed_loop
from tsm_analysis.scenario import ActuatorSpec, DisturbanceSpec, load_scenario
from tsm_analysis.scenario.edit import with_settings

H = 1e-3
# directionless: at rest at (3, 4), a stationary target at the origin, beta_r = 1, K = 1.
SCENE = with_settings(load_scenario("directionless"), horizon=1.5)
TWO = with_settings(load_scenario("paper-7.3"), horizon=0.3)


def with_robot(scene, index=0, **changes):
    robots = list(scene.robots)
    robots[index] = dataclasses.replace(robots[index], **changes)
    return scene.replace(robots=tuple(robots))


def applied(result, robot="robot1"):
    tr = result.robot(robot)
    return np.diff(tr.velocity, axis=0) / H, tr.acceleration[:-1]


def test_saturation_bounds_the_applied_acceleration_and_keeps_its_direction():
    res = simulate(with_robot(SCENE, actuator=ActuatorSpec(u_max=0.8)))
    a, command = applied(res)
    np.testing.assert_allclose(a, saturate(command, 0.8), atol=1e-9)
    assert np.max(np.hypot(*a.T)) <= 0.8 + 1e-9 and np.max(np.hypot(*command.T)) > 2.0


def test_saturation_per_axis_clips_each_axis():
    res = simulate(with_robot(SCENE, actuator=ActuatorSpec(u_max=0.5, saturation="axis")))
    a, command = applied(res)
    np.testing.assert_allclose(a, np.clip(command, -0.5, 0.5), atol=1e-9)


def test_a_delay_of_k_samples_applies_the_command_k_samples_late():
    res = simulate(with_robot(SCENE, actuator=ActuatorSpec(delay=3)))
    a, command = applied(res)
    np.testing.assert_allclose(a[3:], command[:-3], atol=1e-9)
    np.testing.assert_allclose(a[:3], 0.0, atol=1e-12)


def test_a_lag_follows_the_first_order_recursion():
    tau = 0.02
    res = simulate(with_robot(SCENE, actuator=ActuatorSpec(lag=tau)))
    a, command = applied(res)
    f = np.exp(-H / tau)
    # a_(k+1) = f a_k + (1 - f) u_k from a_0 = 0, built here step by step.
    expected = np.zeros_like(a)
    for k in range(1, len(a)):
        expected[k] = f * expected[k - 1] + (1 - f) * command[k - 1]
    np.testing.assert_allclose(a, expected, atol=1e-9)


def test_a_rate_limit_bounds_each_step_of_the_applied_acceleration():
    res = simulate(with_robot(SCENE, actuator=ActuatorSpec(rate_max=50.0)))
    a, command = applied(res)
    steps = np.hypot(*np.diff(np.vstack([np.zeros(2), a]), axis=0).T)
    assert np.max(steps) <= 50.0 * H * (1 + 1e-9)
    assert np.max(np.hypot(*np.diff(command, axis=0).T)) > 1.0  # the command itself jumps


def test_a_scene_disturbance_is_added_at_the_plant():
    d = (0.12, -0.05)
    res = simulate(with_robot(SCENE, disturbance=DisturbanceSpec(kind="constant", value=d)))
    a, command = applied(res)
    np.testing.assert_allclose(a, command + np.array(d), atol=1e-9)


def test_without_actuator_or_disturbance_the_loop_is_todays():
    plain = closed_loop(SCENE)
    big = with_robot(SCENE, actuator=ActuatorSpec(u_max=1e6))
    assert [s.name for s in plain.syslist] == ["robot1", "robot1_target", "robot1_ctrl"]
    assert [s.name for s in closed_loop(big).syslist][-1] == "robot1_saturation"
    # A bound never reached changes nothing, bit for bit.
    assert np.array_equal(simulate(big).outputs, simulate(SCENE).outputs)


STAGES = [
    ActuatorSpec(u_max=0.6, saturation="axis", delay=2),
    ActuatorSpec(delay=1, lag=0.01, rate_max=80.0, u_max=1.5),
]


@pytest.mark.parametrize("stages", STAGES, ids=lambda a: "+".join(a.stages))
def test_the_batch_engine_equals_python_control_with_actuators_and_disturbances(stages):
    # Two scenes of one shape with different bounds and seeds, advanced as one batch.
    scenes = []
    for seed, scale in ((1, 1.0), (2, 0.7)):
        sc = TWO
        for j in range(len(sc.robots)):
            act = dataclasses.replace(
                stages,
                u_max=None if stages.u_max is None else stages.u_max * scale,
                lag=stages.lag * scale,
            )
            dist = DisturbanceSpec(kind="random", bound=0.3 * scale, hold=0.1, seed=seed + j)
            sc = with_robot(sc, j, actuator=act if j == 0 else ActuatorSpec(u_max=2.0), disturbance=dist)
        scenes.append(sc)
    for sc, batch in zip(scenes, simulate_batch(scenes), strict=True):
        assert np.array_equal(batch.outputs, simulate(sc).outputs)


def test_continuous_mode_takes_a_saturation_and_a_lag():
    sc = with_settings(SCENE, mode="continuous", switching="sat", horizon=0.5)
    res = simulate(with_robot(sc, actuator=ActuatorSpec(u_max=0.7, lag=0.05)))
    a = np.gradient(res.robot("robot1").velocity, res.time, axis=0)
    # The lag's output starts at 0 and never passes the bound's side of the command.
    assert np.hypot(*a[0]) < 0.05 and np.max(np.hypot(*a.T)) <= 0.7 * 1.01


def test_saturation_below_k_breaks_the_reaching_bound_and_slows_convergence():
    # The law's promise t_r <= |S1(0)| / K needs K of authority; bounded at 0.5 it is late by far.
    bound = theory.disturbed_reaching_time_bound(5.0**0.6, 1.0, 0.0)
    long = with_settings(SCENE, horizon=14.0, h=2e-3)
    full, weak = simulate_batch([long, with_robot(long, actuator=ActuatorSpec(u_max=0.5))])
    assert full.metrics["robot1"]["reaching_time"] == pytest.approx(bound, rel=1e-2)
    assert weak.metrics["robot1"]["reaching_time"] > 2.0 * bound
    assert weak.metrics["robot1"]["convergence_time"] > 1.5 * full.metrics["robot1"]["convergence_time"]


@pytest.mark.parametrize(
    ("changes", "mode", "match"),
    [
        ({"actuator": ActuatorSpec(u_max=0.0)}, "sampled", "u_max"),
        ({"actuator": ActuatorSpec(rate_max=-1.0)}, "sampled", "rate_max"),
        ({"actuator": ActuatorSpec(lag=-0.1)}, "sampled", "lag"),
        ({"actuator": ActuatorSpec(delay=-1)}, "sampled", "delay"),
        ({"actuator": ActuatorSpec(saturation="box")}, "sampled", "saturation"),
        ({"actuator": ActuatorSpec(u_max=1.0)}, "ideal", "ideal"),
        ({"actuator": ActuatorSpec(delay=2)}, "continuous", "sampled"),
        ({"actuator": ActuatorSpec(rate_max=3.0)}, "continuous", "sampled"),
        ({"disturbance": DisturbanceSpec(kind="gust")}, "sampled", "kind"),
        ({"disturbance": DisturbanceSpec(kind="random", bound=-0.1)}, "sampled", "bound"),
        ({"disturbance": DisturbanceSpec(kind="random", hold=0.0)}, "sampled", "hold"),
        ({"disturbance": DisturbanceSpec(kind="random", seed=-3)}, "sampled", "seed"),
        ({"disturbance": DisturbanceSpec(kind="constant", value=(np.nan, 0.0))}, "sampled", "value"),
        ({"disturbance": DisturbanceSpec(kind="constant", value=(0.1, 0.0))}, "ideal", "ideal"),
    ],
)
def test_bad_actuators_and_disturbances_are_refused_naming_the_field(changes, mode, match):
    sc = with_settings(SCENE, mode=mode, switching="sat" if mode == "continuous" else "sign")
    with pytest.raises(ValueError, match=match):
        with_robot(sc, **changes)
