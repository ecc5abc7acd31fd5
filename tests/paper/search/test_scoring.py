"""What a setting holds, whether it is its example, and what B and the optimisers compare, on hand-built rows."""

from __future__ import annotations

import math

import pytest

from tsm_analysis.paper.claims import sentence, sentences
from tsm_analysis.paper.search.scoring import (
    FLOOR,
    PENALTY,
    b_key,
    b_objective,
    claim_objective,
    held,
    relative_margin,
    scene_ok,
    scene_violation,
    smallest_held,
)


def row72(peak=-1.0, convergence=-0.5, drop=-1.0, diversion=0.3, feasible=True) -> dict:
    """A 7.2 search row with the given robust margins."""
    return {
        "feasible": feasible,
        "peak: margin": peak,
        "convergence: margin": convergence,
        "drop: margin": drop,
        "diversion: margin": diversion,
    }


def test_a_claim_holds_beyond_its_resolution():
    assert sentence("7.2", "peak").resolution == pytest.approx(0.04)
    assert held(row72(peak=0.05), "7.2") == ["peak"]
    assert held(row72(peak=0.04), "7.2") == []  # at the edge: not held
    assert held(row72(peak=0.05, convergence=0.1, drop=0.5), "7.2") == ["peak", "convergence", "drop"]


def test_a_setting_is_its_example_where_every_scene_holds():
    assert scene_ok(row72(), "7.2")
    assert not scene_ok(row72(diversion=0.005), "7.2")  # a graze within the resolution
    assert scene_violation(row72(), "7.2") == 0.0
    # Short of the resolution 0.01 by 0.21, over the scene's scale 1.
    assert scene_violation(row72(diversion=-0.2), "7.2") == pytest.approx(0.21)
    assert scene_violation(row72(diversion=-math.inf), "7.2") == pytest.approx(0.01 - FLOOR)


def test_relative_margins_divide_by_the_scale_and_are_floored():
    assert relative_margin(1.0, 4.0) == 0.25
    assert relative_margin(-math.inf, 4.0) == FLOOR
    assert relative_margin(math.nan, 4.0) == FLOOR
    with pytest.raises(ValueError, match="^scale"):
        relative_margin(1.0, 0.0)


def test_b_prefers_the_example_then_more_claims_then_a_larger_smallest_margin():
    one = row72(peak=2.0)  # peak alone, relative 0.5
    two_thin = row72(peak=0.2, convergence=0.1)  # two claims, smallest relative 0.1 / 4 = 0.025
    two_wide = row72(peak=1.0, convergence=0.4)  # two claims, smallest 0.1
    not_scene = row72(peak=3.0, convergence=3.0, drop=3.0, diversion=-0.1)
    assert smallest_held(two_thin, "7.2") == pytest.approx(0.025)
    ranked = sorted([one, two_thin, two_wide, not_scene], key=lambda r: b_key(r, "7.2"), reverse=True)
    assert ranked == [two_wide, two_thin, one, not_scene]
    # The optimiser's objective orders them the same way (it minimises).
    objectives = [b_objective(r, "7.2") for r in ranked]
    assert objectives == sorted(objectives)
    assert b_objective(not_scene, "7.2") > PENALTY


def test_the_smallest_held_margin_without_a_held_claim_is_the_nearest_to_holding():
    r = row72(peak=-2.0, convergence=-0.4, drop=-1.0)
    assert smallest_held(r, "7.2") == pytest.approx(max(-2.0 / 4, -0.4 / 4, -1.0 / 2))


def test_a_claims_objective_is_its_relative_margin_in_the_scene_and_a_penalty_outside():
    assert claim_objective(row72(convergence=0.4), "7.2", "convergence") == pytest.approx(-0.1)
    outside = claim_objective(row72(convergence=5.0, diversion=-0.5), "7.2", "convergence")
    assert outside == pytest.approx(PENALTY + 0.51)
    # Every setting that is the example beats every one that is not, and one outside the space is last.
    assert claim_objective(row72(convergence=-50.0), "7.2", "convergence") < outside
    assert claim_objective(row72(feasible=False), "7.2", "convergence") == 2 * PENALTY


def test_every_example_has_claims_and_scenes_with_positive_scales():
    for ex in ("7.1", "7.2", "7.3"):
        assert sentences(ex, "claim") and sentences(ex, "scene")
        for s in sentences(ex):
            assert s.scale > 0 and s.resolution > 0
