"""The closed loop the python-control way: ``ct.input_output_response(sys, T, U, X0)`` is ``ta.simulate``.

A user builds the system with ``ta.closed_loop``, starts it from ``ta.initial_state``, drives it
with ``ta.scenario_inputs`` on ``ta.time_grid`` (and, in continuous mode, ``ta.solver_options``),
and plots the response with python-control's own functions.
"""

from __future__ import annotations

import dataclasses
import re
import tomllib
import warnings
from pathlib import Path

import control as ct
import matplotlib
import numpy as np
import pytest

import tsm_analysis as ta
from tsm_analysis.core.disturbance import random_pieces
from tsm_analysis.scenario import ControllerSpec, DisturbanceSpec, scenario_from_dict
from tsm_analysis.scenario.edit import with_settings

matplotlib.use("Agg")

README = Path(__file__).resolve().parents[2] / "README.md"
#: A random and a constant disturbance, as a scene states them.
DISTURBANCES = {
    "random": DisturbanceSpec(kind="random", bound=0.3, hold=0.05, seed=7),
    "constant": DisturbanceSpec(kind="constant", value=(0.2, -0.1)),
}


def readme_scene() -> ta.Scenario:
    (toml,) = re.findall(r"```toml\n(.*?)```", README.read_text(), flags=re.S)
    return scenario_from_dict(tomllib.loads(toml)).replace(name="readme")


def scenes() -> list[ta.Scenario]:
    return [ta.load_scenario(name) for name in ta.builtin_scenarios()] + [readme_scene()]


def disturbed(scene: ta.Scenario, kind: str) -> ta.Scenario:
    robots = tuple(
        dataclasses.replace(
            rob,
            disturbance=dataclasses.replace(DISTURBANCES[kind], seed=7 + i) if kind == "random" else DISTURBANCES[kind],
        )
        for i, rob in enumerate(scene.robots)
    )
    return scene.replace(robots=robots)


def continuous(scene: ta.Scenario) -> ta.Scenario:
    # Continuous mode takes a smooth law and no Kalman filter, delay or rate limit.
    robots = tuple(
        dataclasses.replace(rob, estimator=ta.scenario.EstimatorSpec(), actuator=ta.scenario.ActuatorSpec())
        for rob in scene.robots
    )
    sc = scene.replace(robots=robots, controller=dataclasses.replace(scene.controller, switching="tanh", phi=0.05))
    return with_settings(sc, mode="continuous", h=2e-3)


def the_python_control_way(scene: ta.Scenario) -> ct.TimeResponseData:
    sys = ta.closed_loop(scene)
    T = ta.time_grid(scene)
    U = ta.scenario_inputs(scene, T)
    X0 = ta.initial_state(scene, sys)
    return ct.input_output_response(sys, T, U, X0, **ta.solver_options(scene))


def assert_same_run(scene: ta.Scenario) -> None:
    response = the_python_control_way(scene)
    result = ta.simulate(scene)
    np.testing.assert_array_equal(response.time, result.time)
    np.testing.assert_array_equal(response.outputs, result.outputs)
    np.testing.assert_array_equal(response.states, result.response.states)


VARIANTS = ["as-is", "random", "constant"]


@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("scene", scenes(), ids=lambda sc: sc.name)
def test_the_response_is_simulate_bit_for_bit_on_every_builtin(scene, variant):
    scene = with_settings(scene, horizon=0.3)
    assert_same_run(scene if variant == "as-is" else disturbed(scene, variant))


@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("name", ["directionless", "disc", "paper-7.2", "readme"])
def test_the_response_is_simulate_bit_for_bit_in_continuous_mode(name, variant):
    scene = readme_scene() if name == "readme" else ta.load_scenario(name)
    scene = continuous(with_settings(scene, horizon=0.5))
    assert_same_run(scene if variant == "as-is" else disturbed(scene, variant))


@pytest.mark.slow
@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("scene", scenes(), ids=lambda sc: sc.name)
def test_the_response_is_simulate_bit_for_bit_over_the_whole_horizon(scene, variant):
    assert_same_run(scene if variant == "as-is" else disturbed(scene, variant))


def test_the_inputs_are_the_scenes_disturbance():
    scene = with_settings(ta.load_scenario("paper-7.1"), horizon=1.0)
    scene = disturbed(scene, "random")
    T = ta.time_grid(scene)
    U = ta.scenario_inputs(scene, T)
    assert ta.closed_loop(scene).input_labels == ["robot1_d[0]", "robot1_d[1]", "robot2_d[0]", "robot2_d[1]"]
    # Piecewise constant over hold = 0.05 s, the pieces drawn for the grid [0, 1].
    for i, rob in enumerate(scene.robots):
        spec = rob.disturbance
        pieces = random_pieces(spec.bound, spec.hold, spec.seed, 1.0)
        expected = pieces[np.minimum(np.floor(T / spec.hold).astype(int), len(pieces) - 1)]
        np.testing.assert_array_equal(U[2 * i : 2 * i + 2], expected.T)
        assert np.all(np.hypot(*U[2 * i : 2 * i + 2]) <= spec.bound)
    # Any times in the horizon read the same signal: a prefix of the grid gives the prefix.
    np.testing.assert_array_equal(ta.scenario_inputs(scene, T[:100]), U[:, :100])
    undisturbed = with_settings(ta.load_scenario("paper-7.1"), horizon=1.0)
    assert np.array_equal(ta.scenario_inputs(undisturbed), np.zeros((4, T.size)))
    with pytest.raises(ValueError, match="T: expected times in"):
        ta.scenario_inputs(scene, T + 1.0)


def test_the_initial_state_places_each_robot_and_needs_no_system():
    scene = ta.load_scenario("disc")
    sys = ta.closed_loop(scene)
    X0 = ta.initial_state(scene)
    np.testing.assert_array_equal(X0, ta.initial_state(scene, sys))
    rob = scene.robots[0]
    placed = dict(zip(sys.state_labels, X0, strict=True))
    assert (placed["robot1_p[0]"], placed["robot1_p[1]"]) == rob.position
    assert (placed["robot1_v[0]"], placed["robot1_v[1]"]) == rob.velocity
    # From X0 = 0 the robot starts at the origin, inside the disc: not the scene.
    T = ta.time_grid(with_settings(scene, horizon=0.1))
    short = with_settings(scene, horizon=0.1)
    at_origin = ct.input_output_response(ta.closed_loop(short), T, 0, 0)
    assert not np.array_equal(at_origin.outputs, ta.simulate(short).outputs)


def test_the_help_of_closed_loop_shows_the_way():
    doc = ta.closed_loop.__doc__
    for name in ("ta.initial_state", "ta.scenario_inputs", "ta.time_grid", "input_output_response"):
        assert name in doc, name


def test_an_ideal_scene_is_refused_in_one_line_that_says_what_to_use():
    scene = with_settings(ta.load_scenario("directionless"), mode="ideal")
    with pytest.raises(ValueError) as err:
        ta.closed_loop(scene)
    message = str(err.value)
    assert "\n" not in message and "ideal" in message and "ta.simulate" in message and "sampled" in message
    assert ta.simulate(with_settings(scene, horizon=1.0)).metrics["robot1"]["status"] is not None


def test_an_ideal_scene_still_simulates():
    res = ta.simulate(with_settings(ta.load_scenario("directionless"), mode="ideal", horizon=1.0))
    assert not res.from_python_control and res.response.ninputs == 2


def _plots(response: ct.TimeResponseData) -> list:
    with warnings.catch_warnings():
        # A row per signal does not fit matplotlib's default figure: tight_layout says so, nothing else.
        warnings.filterwarnings("ignore", "Tight layout not applied", UserWarning)
        drawn = []
        for draw in (ct.time_response_plot, lambda r: r.plot()):
            drawn.append(draw(response))
            matplotlib.pyplot.close("all")
    return drawn


@pytest.mark.parametrize("engine", ["control", "batch", "ideal"])
def test_python_controls_plots_draw_the_response_with_their_defaults(engine):
    scene = disturbed(with_settings(ta.load_scenario("directionless"), horizon=0.5), "constant")
    if engine == "ideal":
        scene = with_settings(ta.load_scenario("directionless"), horizon=0.5, mode="ideal")
    result = ta.simulate_batch([scene])[0] if engine == "batch" else ta.simulate(scene)
    assert result.from_python_control == (engine == "control")
    responses = [result.response] + ([the_python_control_way(scene)] if engine == "control" else [])
    for response in responses:
        for plot in _plots(response):
            # One row per output and per input, one column.
            assert plot.lines.shape == (response.noutputs + response.ninputs, 1)
            u0 = plot.lines[response.noutputs, 0][0].get_ydata()
            np.testing.assert_array_equal(u0, response.inputs[0])
            r = plot.lines[response.output_labels.index("robot1_r"), 0][0].get_ydata()
            np.testing.assert_array_equal(r, result.signal("robot1_r"))


def test_a_made_response_carries_the_disturbance_inputs():
    scene = disturbed(with_settings(ta.load_scenario("directionless"), horizon=0.5), "random")
    batch = ta.simulate_batch([scene])[0].response
    own = ta.simulate(scene).response
    assert batch.input_labels == own.input_labels
    np.testing.assert_array_equal(batch.inputs, own.inputs)
    np.testing.assert_array_equal(batch.outputs, own.outputs)


def test_the_controller_stays_the_undisturbed_one_at_zero_input():
    # A switching law other than sign, to exercise another block than the builtins'.
    scene = with_settings(ta.load_scenario("directionless"), horizon=0.5)
    scene = scene.replace(controller=ControllerSpec(switching="sat", phi=0.05))
    assert_same_run(scene)
