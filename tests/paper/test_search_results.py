"""The committed full search: B against A, B's scenes, the report's search block, B through python-control."""

from __future__ import annotations

import json
import re
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from tsm_analysis.paper.claims import EXAMPLES, POTENTIAL_KINDS, example_claims
from tsm_analysis.paper.examples import best_name
from tsm_analysis.paper.scoring import claim_key
from tsm_analysis.paper.search import FULL
from tsm_analysis.paper.search_analysis import committed_table
from tsm_analysis.paper.search_report import best_scenario, search_markdown
from tsm_analysis.paper.space import load_space, violations
from tsm_analysis.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[2]
BEST = committed_table("best")


def test_every_example_and_potential_was_searched_and_b_is_no_worse_than_a():
    assert {(str(e), p) for e, p in zip(BEST["example"], BEST["potential"], strict=True)} == {
        (e, p) for e in EXAMPLES for p in POTENTIAL_KINDS
    }
    assert (BEST["B_held"] >= BEST["A_held"]).all()


def test_the_full_design_had_at_least_4096_settings_per_search():
    info = json.loads((resources.files("tsm_analysis.paper") / "searched" / "paper-search.json").read_text())
    assert info["config"]["samples"] is None and info["config"]["potentials"] == list(POTENTIAL_KINDS)
    for _, row in BEST.iterrows():
        d = len(load_space().of(str(row["example"])))
        assert row["evaluated"] >= FULL.base_samples(d) * (d + 2) >= 4096


@pytest.mark.parametrize(("example", "potential"), [(e, p) for e in EXAMPLES for p in POTENTIAL_KINDS])
def test_builtin_best_scenes_are_the_searched_settings(example, potential):
    row = BEST[(BEST["example"].astype(str) == example) & (BEST["potential"] == potential)].iloc[0]
    scene = load_scenario(best_name(example, potential))
    assert scene == best_scenario(row)
    assert violations(load_space(), example, scene) == []
    header = (resources.files("tsm_analysis.scenario") / "builtin" / f"{scene.name}.toml").read_text()
    assert header.startswith(f"# Assumption set B of section {example} ({potential} potential).")


def test_shares_and_evidence_cover_every_claim_with_sane_intervals():
    shares, evidence = committed_table("shares"), committed_table("evidence")
    assert len(shares) == len(evidence)
    assert ((shares["low"] <= shares["share"]) & (shares["share"] <= shares["high"])).all()
    assert ((0 <= shares["low"]) & (shares["high"] <= 1)).all()
    assert (shares["share"] <= shares["share_partly"]).all()
    assert (evidence["yes"] <= evidence["tried"]).all()


def test_report_search_block_is_the_committed_search():
    text = (ROOT / "paper" / "README.md").read_text()
    found = re.search(r"<!-- search:begin -->\n(.*?)<!-- search:end -->", text, re.S)
    assert found, "paper/README.md has no search block"
    expected = search_markdown(BEST, committed_table("evidence"), committed_table("sobol"))
    assert found.group(1) == expected


@pytest.mark.slow
def test_best_71_through_python_control_gives_what_the_search_recorded():
    from tsm_analysis.engines.control import simulate

    # The corrected potential's B runs at h = 1e-3 (the paper potential's at 5e-4): half the steps.
    row = BEST[(BEST["example"].astype(str) == "7.1") & (BEST["potential"] == "corrected")].iloc[0]
    result = simulate(load_scenario("paper-7.1-best-corrected"))
    for claim in example_claims("7.1", result, "corrected", "B"):
        key = claim_key(claim)
        assert claim.holds == row[f"{key}: holds"], key
        recorded = float(row[f"{key}: value"])
        if claim.value is None:
            assert np.isnan(recorded), key
        else:
            assert claim.value == pytest.approx(recorded, rel=1e-9, abs=1e-12), key


def test_readme_search_cost_is_the_recorded_run():
    from tsm_analysis.paper.search_report import cost_text

    info = json.loads((resources.files("tsm_analysis.paper") / "searched" / "paper-search.json").read_text())
    readme = (ROOT / "README.md").read_text()
    block = readme.split("<!-- search-cost -->\n")[1].split("<!-- /search-cost -->")[0]
    assert block == cost_text(info)


def test_search_cost_text_reads_every_field_of_the_record():
    from tsm_analysis.paper.search_report import cost_text

    info = {
        "evaluated": 1234,
        "full_run": {
            "command": "full cmd",
            "wall_s": 90.0,
            "cpu_user_s": 150.0,
            "conditions": "otherwise idle",
            "stages_wall_s": {"design": 60.0, "refine": 24.0, "maps": 6.0},
            "peak_rss_gb": 1.234,
        },
        "quick_run": {"command": "quick cmd", "wall_s": 41.4, "conditions": "one process"},
    }
    assert cost_text(info) == (
        "The full search (`full cmd`: 1,234 settings, 3 examples x 2 potentials) took 1.5 min of wall time and "
        "2.5 CPU min on this 2-core machine, otherwise idle (1.0 min the design, 0.4 min the refinement, "
        "0.1 min the maps), a worker holding at most 1.23 GB; `quick cmd` took 41 s (one process).\n"
    )
