"""Scenario validation's super-twisting rules, each message starting with the field it names."""

from __future__ import annotations

import copy

import pytest

from tsm_analysis.scenario import load_scenario, scenario_from_dict, scenario_to_dict

BASE = scenario_to_dict(load_scenario("disc"))


def build(**controller):
    doc = copy.deepcopy(BASE)
    doc["controller"].update(switching="super-twisting", **controller)
    return scenario_from_dict(doc)


def test_the_twisting_gains_are_named_when_out_of_range():
    """twisting_gain must be > 0 and twisting_bound >= 0, each message naming its field."""
    with pytest.raises(ValueError, match=r"^controller\.twisting_gain: expected a number > 0"):
        build(twisting_gain=0.0)
    with pytest.raises(ValueError, match=r"^controller\.twisting_bound: expected a number >= 0"):
        build(twisting_bound=-0.5)


def test_a_zero_bound_is_valid_with_any_positive_gains():
    """twisting_bound = 0 needs no Levant condition: small gains are accepted."""
    assert build(twisting_bound=0.0, twisting_gain=1e-3).controller.twisting_bound == 0.0


def test_the_ntsm_message_names_the_surfaces_that_work():
    """Super-twisting with the NTSM is refused with the surfaces it does work with."""
    with pytest.raises(ValueError, match=r"use it with tsm, fast-tsm, linear or cartesian-tsm$"):
        build(surface="ntsm")
