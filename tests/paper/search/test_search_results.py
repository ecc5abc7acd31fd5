"""The committed full search: B and every claim's best setting as rerunnable scenes, and what they hold."""

from __future__ import annotations

import json
import math
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from tsm_analysis.paper.claims import EXAMPLES, POTENTIAL_KINDS, example_claims, robust_rows, sentence, sentences
from tsm_analysis.paper.examples import best_name
from tsm_analysis.paper.search.analysis import committed_table
from tsm_analysis.paper.search.report import best_scenario, claim_scenario
from tsm_analysis.paper.search.run import FULL
from tsm_analysis.paper.search.space import load_space, violations
from tsm_analysis.scenario import load_scenario
from tsm_analysis.scenario.edit import with_settings

ROOT = Path(__file__).resolve().parents[3]
BEST = committed_table("best")
CLAIMS = committed_table("claims")
SEARCHED = resources.files("tsm_analysis.paper.search") / "searched"
INFO = json.loads((SEARCHED / "paper-search.json").read_text())


def _rows(example: str, potential: str):
    return CLAIMS[(CLAIMS["example"].astype(str) == example) & (CLAIMS["potential"] == potential)]


def test_every_example_and_potential_was_searched_at_full_size():
    assert {(str(e), p) for e, p in zip(BEST["example"], BEST["potential"], strict=True)} == {
        (e, p) for e in EXAMPLES for p in POTENTIAL_KINDS
    }
    assert INFO["config"]["samples"] is None and INFO["config"]["potentials"] == list(POTENTIAL_KINDS)
    assert INFO["steps"] == list(load_space().h_values)
    for _, row in BEST.iterrows():
        d = len(load_space().of(str(row["example"])))
        n = FULL.base_samples(d)
        runs = len(sentences(str(row["example"]), "claim")) + 1
        assert row["evaluated"] == 1 + n * (d + 2) + runs * FULL.restarts * FULL.evolution_budget()


def test_b_is_the_example_and_holds_no_fewer_claims_than_a_where_a_is_the_example():
    for _, row in BEST.iterrows():
        if row["A_scene_ok"]:
            assert row["B_scene_ok"]
            a = len(str(row["A_claims"]).split()) if isinstance(row["A_claims"], str) else 0
            assert row["B_held"] >= a


@pytest.mark.parametrize(("example", "potential"), [(e, p) for e in EXAMPLES for p in POTENTIAL_KINDS])
def test_committed_best_scenes_are_the_searched_settings(example, potential):
    row = BEST[(BEST["example"].astype(str) == example) & (BEST["potential"] == potential)].iloc[0]
    scene = load_scenario(best_name(example, potential))
    assert scene == best_scenario(row)
    assert violations(load_space(), example, scene) == []
    assert scene.controller.after_capture == "track" and scene.simulation.h == load_space().h_reference
    header = Path(best_name(example, potential)).read_text()
    assert header.startswith(f"# Assumption set B of section {example} ({potential} potential).")


def test_every_claims_best_setting_is_a_committed_scene_file():
    claims = CLAIMS[CLAIMS["kind"] == "claim"]
    assert len(claims) == sum(len(sentences(e, "claim")) for e in EXAMPLES) * len(POTENTIAL_KINDS)
    for _, row in claims.iterrows():
        path = SEARCHED / "scenes" / row["file"]
        assert load_scenario(str(path)) == claim_scenario(row), row["file"]
        assert path.read_text().startswith(f"# Section {row['example']} ({row['potential']} potential)")


def test_the_claim_table_agrees_with_its_verdicts_and_b():
    for _, row in CLAIMS.iterrows():
        s = sentence(str(row["example"]), str(row["key"]))
        expected = (
            "found" if row["best_margin"] > s.resolution else ("at the edge" if row["best_margin"] > 0 else "not found")
        )
        assert row["verdict"] == expected
        assert row["any_margin"] >= row["best_margin"] or math.isinf(row["best_margin"])
        b = BEST[(BEST["example"].astype(str) == str(row["example"])) & (BEST["potential"] == row["potential"])].iloc[0]
        if b["B_scene_ok"] and s.kind == "claim":
            assert row["best_margin"] >= b[f"{row['key']}: margin"]  # B is one of the settings searched


def test_conflicts_and_shares_cover_every_pair_and_sentence():
    conflicts, shares = committed_table("conflicts"), committed_table("shares")
    for ex in EXAMPLES:
        n = len(sentences(ex, "claim"))
        assert len(conflicts[conflicts["example"].astype(str) == ex]) == n * (n - 1) // 2 * len(POTENTIAL_KINDS)
        assert len(shares[shares["example"].astype(str) == ex]) == len(sentences(ex)) * len(POTENTIAL_KINDS)
    assert ((shares["low"] <= shares["share"]) & (shares["share"] <= shares["high"])).all()
    assert (conflicts["conflict"] == (conflicts["together"] == 0)).all()


def _robust(scene, example: str, potential: str):
    from tsm_analysis.engines import run_scenarios

    steps = load_space().h_values
    runs = run_scenarios([with_settings(scene, h=h) for h in steps], "batch")
    ref = steps.index(load_space().h_reference)
    return robust_rows([example_claims(example, r, potential, "rerun") for r in runs], ref)


def _same(got: float, recorded: float) -> bool:
    if math.isinf(recorded) or math.isinf(got):
        return got == recorded
    return got == pytest.approx(recorded, rel=1e-9, abs=1e-12)


@pytest.mark.slow
def test_the_committed_claim_settings_rerun_to_their_recorded_margins():
    """Every claim's scene file, run at every step of the space, gives the margin the search recorded."""
    claims = CLAIMS[CLAIMS["kind"] == "claim"]
    for _, row in claims.iterrows():
        scene = load_scenario(str(SEARCHED / "scenes" / row["file"]))
        rows = {r.key: r for r in _robust(scene, str(row["example"]), str(row["potential"]))}
        assert _same(rows[row["key"]].margin, float(row["best_margin"])), row["file"]


@pytest.mark.slow
def test_b_reruns_to_its_recorded_margins_and_verdicts():
    for _, b in BEST.iterrows():
        ex, pot = str(b["example"]), str(b["potential"])
        for r in _robust(load_scenario(best_name(ex, pot)), ex, pot):
            assert _same(r.margin, float(b[f"{r.key}: margin"])), (ex, pot, r.key)
            assert r.holds == b[f"{r.key}: holds"], (ex, pot, r.key)


@pytest.mark.slow
def test_best_71_through_python_control_gives_what_the_search_recorded():
    """B of 7.1 (corrected) through python-control at the reference step: the batch engine's values."""
    from tsm_analysis.engines.control import simulate

    row = BEST[(BEST["example"].astype(str) == "7.1") & (BEST["potential"] == "corrected")].iloc[0]
    result = simulate(load_scenario(best_name("7.1", "corrected")))
    for claim in example_claims("7.1", result, "corrected", "B"):
        recorded = float(row[f"{claim.key}: value"])
        if claim.value is None:
            assert np.isnan(recorded), claim.key
        else:
            assert claim.value == pytest.approx(recorded, rel=1e-9, abs=1e-12), claim.key


def test_search_cost_text_reads_every_field_of_the_record():
    from tsm_analysis.paper.search.report import cost_text

    info = {
        "evaluated": 1234,
        "steps": [1e-3, 2e-3],
        "full_run": {
            "command": "full cmd",
            "wall_s": 90.0,
            "cpu_user_s": 150.0,
            "conditions": "otherwise idle",
            "stages_wall_s": {"design": 60.0, "evolve": 24.0, "alternatives": 6.0},
            "peak_rss_gb": 1.234,
        },
        "quick_run": {"command": "quick cmd", "wall_s": 41.4, "cpu_user_s": 70.2, "conditions": "one process"},
    }
    assert cost_text(info) == (
        "The full search (`full cmd`: 1,234 settings, each at 2 steps, 3 examples x 2 potentials) took 1.5 min of "
        "wall time and 2.5 CPU min on this 2-core machine, otherwise idle (1.0 min the design, 0.4 min the "
        "optimisations, 0.1 min the alternatives), a worker holding at most 1.23 GB; `quick cmd` took 41 s of wall "
        "time and 70 CPU s (one process).\n"
    )


def test_the_alternative_reading_was_run_for_b_and_every_claims_best():
    alt = committed_table("alternatives")
    assert set(alt["after_capture"]) == {"stop"}
    for ex in EXAMPLES:
        for pot in POTENTIAL_KINDS:
            part = alt[(alt["example"].astype(str) == ex) & (alt["potential"] == pot)]
            assert set(part["setting"]) == {"B", *[s.key for s in sentences(ex, "claim")]}
            assert len(part) == len(set(part["setting"])) * len(sentences(ex))
