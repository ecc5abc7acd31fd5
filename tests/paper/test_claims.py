import json
import math
import re
from pathlib import Path

import pytest

from tsm_analysis.engines import run_scenarios
from tsm_analysis.paper.claims import (
    ClaimRow,
    claims_markdown,
    claims_records,
    example_claims,
    rows_frame,
    sentences,
    with_ideal,
)
from tsm_analysis.paper.examples import FULL, RunSize, example_scenario
from tsm_analysis.paper.reproduce import claim_rows, compute_claims

README = Path(__file__).resolve().parents[2] / "paper" / "README.md"
TINY = RunSize("tiny", 4e-3, 6.0, (1.0,), (1.0,), 1.0, (4e-3,))


@pytest.fixture(scope="module")
def tiny_runs():
    keys = [("7.1", "paper"), ("7.2", "corrected"), ("7.3", "paper")]
    res = run_scenarios([example_scenario(ex, pot, TINY) for ex, pot in keys], "batch")
    return dict(zip(keys, res, strict=True))


def test_example_claims_measure_every_sentence_of_the_paper(tiny_runs):
    for (ex, pot), res in tiny_runs.items():
        rows = example_claims(ex, res, pot, "tiny")
        assert [r.key for r in rows] == [s.key for s in sentences(ex)]
        for r in rows:
            assert r.holds in ("yes", "at the edge", "partly", "no")
            assert r.margin is not None and (math.isfinite(r.margin) or r.margin == -math.inf)


def test_the_peak_claim_is_the_largest_peak_of_every_signal(tiny_runs):
    res = tiny_runs[("7.1", "paper")]
    (peak,) = [r for r in example_claims("7.1", res, "paper", "tiny") if r.key == "peak"]
    largest = max(m[k] for m in res.metrics.values() for k in ("peak_u_r", "peak_u_theta", "peak_accel"))
    assert peak.value == pytest.approx(largest) and peak.margin == pytest.approx(6.0 - largest)


def test_markdown_escapes_pipes_and_has_one_line_per_row():
    rows = [ClaimRow("7.1", "peak control", "< 6", "R1 1", "yes", "A", "|a|", "paper", 1.0, 5.0, 5.0)]
    md = claims_markdown(rows)
    assert "\\|a\\|" in md
    assert len(md.strip().splitlines()) == 3
    assert rows_frame(rows).loc[0, "value"] == 1.0
    assert claims_records(rows)[0]["signal"] == "|a|"
    assert md.splitlines()[0] == "| example | claim | paper | signal | potential | A: measured | margin | holds |"


def test_the_ideal_verdict_sits_beside_the_sampled_one_of_the_same_claim():
    sampled = ClaimRow("7.1", "peak control", "< 6", "R1 9", "no", "A", "u_r", "paper", 9.0, -3.0, -3.0)
    ideal = ClaimRow("7.1", "peak control", "< 6", "R1 2", "yes", "A", "u_r", "paper", 2.0, 4.0, 4.0)
    row = with_ideal(sampled, ideal)
    assert (row.holds, row.ideal_holds, row.ideal_value) == ("no", "yes", 2.0)
    header, _, line = claims_markdown([row]).splitlines()
    assert header.endswith("| A: measured | margin | holds | A, ideal: measured | margin | holds |")
    assert line.endswith("| R1 9 | -3 | no | R1 2 | +4 | yes |")


def _readme_table() -> str:
    text = README.read_text()
    found = re.search(r"<!-- claims:begin -->\n(.*?)<!-- claims:end -->", text, re.S)
    assert found, "paper/README.md has no claims block"
    return found.group(1)


@pytest.mark.slow
def test_report_claims_table_is_current():
    """paper/README.md embeds the full-mode claims.md: recompute it and compare.

    The committed paper/figures/claims.json (whose verdict counts the README
    quotes) must hold the same rows.
    """
    rows = compute_claims(FULL, "batch")
    assert _readme_table() == claims_markdown(rows)
    committed = json.loads((Path(__file__).resolve().parents[2] / "paper" / "figures" / "claims.json").read_text())
    fresh = json.loads(json.dumps(claims_records(rows)))
    # Texts and verdicts exactly; the values to 1e-9: a numpy or scipy release moves the last bits.
    assert [_texts(r) for r in committed["rows"]] == [_texts(r) for r in fresh]
    for old, new in zip(committed["rows"], fresh, strict=True):
        assert _values(old) == pytest.approx(_values(new), rel=1e-9, abs=1e-12, nan_ok=True)


def _texts(row: dict) -> dict:
    return {k: v for k, v in row.items() if not isinstance(v, float)}


def _values(row: dict) -> dict:
    return {k: v for k, v in row.items() if isinstance(v, float)}


def test_the_sampled_rows_under_a_are_the_committed_ones():
    """CI's guard on the claims table: the sampled runs under A, recomputed, give claims.json's rows.

    The whole table (ideal engine, assumption set B, the search's shares and margins, claim 7.4's
    reconstruction) is recomputed by the slow test above; this one runs what most code changes
    reach (A at every step of the space, judged robustly), in a fraction of the time.
    """
    from tsm_analysis.paper.reproduce import run_at_steps, run_gain_study

    fresh = claims_records(claim_rows(run_at_steps(FULL, "batch"), run_gain_study(FULL, "batch"), FULL))
    committed = json.loads((Path(__file__).resolve().parents[2] / "paper" / "figures" / "claims.json").read_text())
    key = ("example", "claim", "potential", "signal")
    old = {tuple(r[k] for k in key): r for r in committed["rows"]}
    compared = 0
    for row in fresh:
        if row["example"] == "7.4" or tuple(row[k] for k in key) not in old:
            continue
        ref = old[tuple(row[k] for k in key)]
        assert (row["measured"], row["holds"]) == (ref["measured"], ref["holds"]), row["claim"]
        for field in ("value", "margin"):
            if ref[field] is None or isinstance(ref[field], str):
                assert row[field] == ref[field], (row["claim"], field)
            else:
                assert row[field] == pytest.approx(ref[field], rel=1e-9, abs=1e-12), (row["claim"], field)
        compared += 1
    assert compared >= 20
