"""Scenario.replace: a mapping merges into the current section (nested), an object replaces it whole."""

from __future__ import annotations

import dataclasses

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tsm_analysis import load_scenario
from tsm_analysis.scenario import DisturbanceSpec, FieldSpec

#: Valid values of some settings of each section, to change any subset of them.
FIELD_VALUES = {
    "kind": st.sampled_from(["paper", "corrected", "directionless"]),
    "beta_r": st.floats(0.1, 3.0),
    "lam": st.floats(0.01, 1.0),
    "wall_distance": st.sampled_from(["abs", "square"]),
    "grad_tolerance": st.floats(0.01, 0.2),
    "b_scaling": st.sampled_from(["none", "clearance"]),
    "scaling_distance": st.floats(0.1, 3.0),
}
SIMULATION_VALUES = {"horizon": st.floats(0.5, 20.0), "trap_tolerance": st.floats(0.01, 0.5), "h": st.just(5e-4)}


def _subset(values: dict) -> st.SearchStrategy:
    return st.sets(st.sampled_from(sorted(values))).flatmap(
        lambda keys: st.fixed_dictionaries({k: values[k] for k in keys})
    )


def _customised():
    # Not the defaults anywhere, so a lost setting shows.
    sc = load_scenario("disc")
    field = FieldSpec(kind="paper", beta_r=1.5, lam=0.3, wall_distance="square", grad_tolerance=0.07)
    return dataclasses.replace(sc, field=field, simulation=dataclasses.replace(sc.simulation, horizon=12.0))


def test_the_readme_idiom_keeps_every_other_setting():
    sc = _customised()
    fixed = sc.replace(field={"kind": "corrected"})
    assert fixed.field.kind == "corrected"
    assert (fixed.field.lam, fixed.field.beta_r, fixed.field.wall_distance, fixed.field.grad_tolerance) == (
        0.3,
        1.5,
        "square",
        0.07,
    )
    assert fixed.simulation == sc.simulation and fixed.robots == sc.robots
    # An object is what it says: its own defaults for what it does not set.
    whole = sc.replace(field=FieldSpec(kind="corrected"))
    assert whole.field == FieldSpec(kind="corrected") and whole.field.lam == 0.1


@settings(max_examples=40, deadline=None)
@given(_subset(FIELD_VALUES), _subset(SIMULATION_VALUES))
def test_a_merge_changes_exactly_the_keys_it_names(field, simulation):
    sc = _customised()
    out = sc.replace(field=field, simulation=simulation)
    for section, given_keys in (("field", field), ("simulation", simulation)):
        before, after = getattr(sc, section), getattr(out, section)
        for f in dataclasses.fields(before):
            expected = given_keys[f.name] if f.name in given_keys else getattr(before, f.name)
            assert getattr(after, f.name) == expected, (section, f.name)
    assert out.controller == sc.controller and out.robots == sc.robots and out.discs == sc.discs


def test_robots_merge_by_name_and_nested_tables_merge_too():
    sc = load_scenario("paper-7.1")
    out = sc.replace(
        robots={"robot2": {"position": [4.0, -1.0], "disturbance": {"kind": "constant", "value": [0.1, 0.0]}}}
    )
    first, second = out.robots
    assert first == sc.robots[0]
    assert second.position == (4.0, -1.0) and second.disturbance == DisturbanceSpec(kind="constant", value=(0.1, 0.0))
    assert second.target == sc.robots[1].target and second.estimator == sc.robots[1].estimator
    again = out.replace(robots={"robot2": {"disturbance": {"value": [0.0, 0.2]}}})
    assert again.robots[1].disturbance == DisturbanceSpec(kind="constant", value=(0.0, 0.2))
    moved = sc.replace(robots={"robot1": {"target": {"omega": 0.3}}})
    assert moved.robots[0].target == dataclasses.replace(sc.robots[0].target, omega=0.3)


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"field": {"kindd": "corrected"}}, "field: unknown setting 'kindd'; expected one of"),
        ({"robots": {"nobody": {}}}, "robots: no robot named 'nobody'; robots are ['robot1', 'robot2']"),
        ({"robots": {"robot1": {"disturbance": {"bound_": 1}}}}, "robots.robot1.disturbance: unknown setting 'bound_'"),
        ({"fields": {}}, "changes: unknown field 'fields'"),
        ({"simulation": {"h": -1.0}}, "simulation.h"),
    ],
)
def test_what_the_scene_does_not_have_is_named(changes, message):
    with pytest.raises(ValueError) as err:
        load_scenario("paper-7.1").replace(**changes)
    assert message in str(err.value)
