"""One strictness for the whole schema: the disturbance table and the laws' parameters, each refusal named."""

from __future__ import annotations

import copy
import warnings

import pytest

from tsm_analysis.scenario import load_scenario, scenario_from_dict, scenario_to_dict
from tsm_analysis.scenario.validate import DisturbanceWarning

BASE = scenario_to_dict(load_scenario("directionless"))  # K = 1, switching 'sign', sampled


def build(disturbance=None, controller=None, simulation=None):
    doc = copy.deepcopy(BASE)
    if disturbance is not None:
        doc["robots"][0]["disturbance"] = disturbance
    doc["controller"].update(controller or {})
    doc["simulation"].update(simulation or {})
    return scenario_from_dict(doc)


@pytest.mark.parametrize(
    ("table", "message"),
    [
        ({"kind": "constant"}, r"^robots\[0\]\.disturbance: a constant disturbance needs \['value'\]$"),
        ({"kind": "random", "hold": 0.1}, r"^robots\[0\]\.disturbance: a random disturbance needs \['bound'\]$"),
        (
            {"kind": "constant", "value": [0.1, 0.0], "hold": 0.5},
            r"^robots\[0\]\.disturbance\.hold: a key of kind 'random', which kind 'constant' does not read",
        ),
        (
            {"kind": "random", "bound": 0.1, "value": [0.1, 0.0]},
            r"^robots\[0\]\.disturbance\.value: a key of kind 'constant', which kind 'random' does not read",
        ),
        (
            {"kind": "none", "seed": 3},
            r"^robots\[0\]\.disturbance\.seed: a key of kind 'random', which kind 'none' does not read",
        ),
        ({"bound": 0.2}, r"^robots\[0\]\.disturbance\.bound: a key of kind 'random', which kind 'none'"),
        ({"kind": "random", "bound": 0.1, "gust": 1}, r"^robots\[0\]\.disturbance: unknown key\(s\) \['gust'\]"),
    ],
)
def test_each_kind_takes_its_own_keys_and_needs_the_required_ones(table, message):
    with pytest.raises(ValueError, match=message):
        build(disturbance=table)


def test_another_kinds_setting_refused_in_a_scene_built_in_code():
    from tsm_analysis.scenario import DisturbanceSpec

    scene = load_scenario("directionless")
    rob = scene.robots[0]
    import dataclasses

    with pytest.raises(ValueError, match=r"^robots\[0\]\.disturbance\.seed: set, but kind 'constant' does not read"):
        scene.replace(robots=(dataclasses.replace(rob, disturbance=DisturbanceSpec("constant", (0.1, 0.0), seed=4)),))


@pytest.mark.parametrize(
    ("table", "field"),
    [({"kind": "constant", "value": [0.0, 0.0]}, "value"), ({"kind": "random", "bound": 0.0}, "bound")],
)
def test_a_disturbance_of_size_zero_warns_that_it_does_nothing(table, field):
    with pytest.warns(DisturbanceWarning, match=rf"disturbance\.{field}: a \w+ disturbance of size 0 does nothing"):
        build(disturbance=table)


@pytest.mark.parametrize(
    ("table", "D"),
    [({"kind": "constant", "value": [0.6, 0.8]}, "1"), ({"kind": "random", "bound": 1.5, "seed": 2}, "1.5")],
)
def test_d_at_or_above_k_warns_with_the_matched_condition(table, D):
    with pytest.warns(DisturbanceWarning) as caught:
        build(disturbance=table)
    (message,) = [str(w.message) for w in caught]
    assert f"D = {D} >= controller.K = 1, outside the matched condition |d| <= D < K" in message
    assert "|S_i(0)| / (K - D)" in message


def test_d_below_k_is_quiet():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        build(disturbance={"kind": "random", "bound": 0.9, "hold": 0.2, "seed": 1})
        build(disturbance={"kind": "constant", "value": [0.5, 0.5]})


@pytest.mark.parametrize(
    ("controller", "simulation", "message"),
    [
        ({"alpha": 2.0}, {}, r"^controller\.alpha: the linear gain of surface 'fast-tsm', which surface 'tsm'"),
        ({"twisting_gain": 3.0}, {}, r"^controller\.twisting_gain: a setting of switching 'super-twisting'"),
        (
            {"switching": "sat", "twisting_bound": 0.1},
            {},
            r"^controller\.twisting_bound: a setting of switching 'super-twisting', which switching 'sat'",
        ),
        ({"phi": 0.2}, {}, r"^controller\.phi: the boundary layer of switching 'sat' and 'tanh'"),
    ],
)
def test_a_surfaces_or_laws_parameter_given_to_another_is_an_error(controller, simulation, message):
    with pytest.raises(ValueError, match=message):
        build(controller=controller, simulation=simulation)


def test_each_parameter_is_accepted_by_the_law_that_reads_it():
    assert build(controller={"surface": "fast-tsm", "alpha": 2.0}).controller.alpha == 2.0
    assert build(controller={"switching": "tanh", "phi": 0.2}).controller.phi == 0.2
    assert build(simulation={"mode": "ideal"}).simulation.mode == "ideal"


@pytest.mark.slow
def test_the_ideal_engine_with_a_boundary_layer_is_the_continuous_law():
    """With sat or tanh the ideal engine has no sliding mode: its run is the continuous mode's, to the solver."""
    from tsm_analysis.engines.control import simulate

    short = {"horizon": 2.0, "rtol": 1e-8, "atol": 1e-10}
    ideal = simulate(build(controller={"switching": "sat", "phi": 0.2}, simulation={"mode": "ideal", **short}))
    smooth = simulate(build(controller={"switching": "sat", "phi": 0.2}, simulation={"mode": "continuous", **short}))
    a, b = ideal.metrics["robot1"], smooth.metrics["robot1"]
    assert abs(a["final_range"] - b["final_range"]) < 1e-5 * max(1.0, b["final_range"])
    assert a["status"] == b["status"]
