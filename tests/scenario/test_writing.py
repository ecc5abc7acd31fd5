"""Scenarios written back to TOML read back equal."""

from __future__ import annotations

import dataclasses
import tomllib

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tsm_analysis.scenario import (
    builtin_scenarios,
    load_scenario,
    scenario_from_dict,
    scenario_to_dict,
    scenario_to_toml,
    write_scenario,
)
from tsm_analysis.studies.fuzz import FuzzCase, draw_scene


@pytest.mark.parametrize("name", builtin_scenarios())
def test_every_builtin_scene_round_trips(name, tmp_path):
    scene = load_scenario(name)
    path = write_scenario(scene, tmp_path / "sub" / f"{name}.toml", header="a header\nof two lines")
    assert load_scenario(path) == scene
    text = path.read_text()
    assert text.startswith("# a header\n# of two lines\n\n")


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(0, 10_000))
def test_random_scenes_round_trip_through_toml_text(seed, index):
    # The fuzz draws every target kind, estimator, obstacle count and law.
    scene = draw_scene(FuzzCase(seed, index))
    doc = tomllib.loads(scenario_to_toml(scene))
    assert scenario_from_dict(doc) == scene


def test_unset_optional_values_are_left_out():
    base = load_scenario("paper-7.1")
    scene = base.replace(controller=dataclasses.replace(base.controller, hold_radius=None))
    assert "hold_radius" not in scenario_to_dict(scene)["controller"]
    assert "discs" in scenario_to_dict(scene) and "walls" in scenario_to_dict(scene)
