import dataclasses
import json
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from tsm_analysis.engines import run_scenarios
from tsm_analysis.paper.claims import (
    SIGNALS,
    ClaimRow,
    about_verdict,
    claims_markdown,
    claims_records,
    drop_ratio,
    example_claims,
    gain_claim,
    path_diversion,
    rows_frame,
    with_ideal,
)
from tsm_analysis.paper.examples import FULL, Mode, example_scenario
from tsm_analysis.paper.reproduce import claim_rows, compute_claims
from tsm_analysis.results import RobotTrace, control_signal

README = Path(__file__).resolve().parents[2] / "paper" / "README.md"
TINY = Mode("tiny", 4e-3, 6.0, (1.0,), (1.0,), 1.0, (4e-3,))


VECTORS = {"position", "velocity", "target_position", "target_velocity", "target_acceleration", "acceleration"}


def _trace(t, u):
    n = len(t)
    z = np.zeros(n)
    v = np.zeros((n, 2))
    fields = {f.name: (v if f.name in VECTORS else z) for f in dataclasses.fields(RobotTrace)[2:]}
    fields.update(acceleration=np.stack([u, z], -1), u_r=u, u_theta=-u)
    return RobotTrace("robot1", t, **fields)


@pytest.fixture(scope="module")
def tiny_runs():
    keys = [("7.1", "paper"), ("7.2", "corrected"), ("7.3", "paper")]
    res = run_scenarios([example_scenario(ex, pot, TINY) for ex, pot in keys], "batch")
    return dict(zip(keys, res, strict=True))


@given(st.floats(0.1, 100.0), st.floats(-0.99, 3.0))
def test_about_verdict_follows_the_relative_error(target, rel):
    value = target * (1 + rel)
    verdict = about_verdict(value, target)
    err = abs(rel)
    if err < 0.199:
        assert verdict == "yes"
    elif 0.201 < err < 0.499:
        assert verdict == "partly"
    elif err > 0.501:
        assert verdict == "no"


def test_about_verdict_without_a_value_is_no():
    assert about_verdict(None, 5.0) == "no"
    with pytest.raises(ValueError, match="target"):
        about_verdict(1.0, 0.0)


def test_drop_ratio_measures_before_over_after():
    t = np.arange(0, 2, 0.01)
    u = np.where(t < 1.0, 4.0, 1.0)
    tr = _trace(t, u)
    assert drop_ratio(tr, "u_r", 1.0) == pytest.approx(4.0)
    assert drop_ratio(tr, "u_theta", 1.0) == pytest.approx(4.0)
    assert drop_ratio(tr, "|a|", None) is None
    with pytest.raises(ValueError, match="window"):
        drop_ratio(tr, "u_r", 1.0, window=0.0)
    with pytest.raises(ValueError, match="signal"):
        control_signal(tr, "u_x")


def test_example_claims_cover_spec_5(tiny_runs):
    rows71 = example_claims("7.1", tiny_runs[("7.1", "paper")], "paper", "tiny")
    claims = {(r.claim, r.signal) for r in rows71}
    for sig in SIGNALS:
        assert ("peak control", sig) in claims
        assert ("controls drop sharply at the switch to tracking mode", sig) in claims
    assert ("tracking mode reached", "S1, S2") in claims and ("convergence", "r") in claims
    rows72 = example_claims("7.2", tiny_runs[("7.2", "corrected")], "corrected", "tiny")
    assert any(r.claim.startswith("both robots divert") for r in rows72)
    assert {r.paper for r in rows72 if r.claim == "peak control"} == {"< 4"}
    rows73 = example_claims("7.3", tiny_runs[("7.3", "paper")], "paper", "tiny")
    spikes = [r for r in rows73 if "spike" in r.claim]
    assert [r.signal for r in spikes] == list(SIGNALS)
    for r in rows71 + rows72 + rows73:
        assert r.holds in ("yes", "partly", "no")
    with pytest.raises(ValueError, match="example"):
        example_claims("7.9", tiny_runs[("7.1", "paper")], "paper", "tiny")


def test_peak_values_are_the_metrics(tiny_runs):
    res = tiny_runs[("7.1", "paper")]
    rows = example_claims("7.1", res, "paper", "tiny")
    peak = {r.signal: r for r in rows if r.claim == "peak control"}
    assert peak["|a|"].value == pytest.approx(max(m["peak_accel"] for m in res.metrics.values()))
    assert peak["u_r"].value == pytest.approx(max(m["peak_u_r"] for m in res.metrics.values()))
    below = sum(m["peak_accel"] < 6 for m in res.metrics.values())
    collided = any(m["status"] == "collision" for m in res.metrics.values())
    expected = "no" if collided or below == 0 else ("yes" if below == 2 else "partly")
    assert peak["|a|"].holds == expected


def test_path_diversion_sees_the_disc_between(tiny_runs):
    res = tiny_runs[("7.2", "corrected")]
    for name in res.scenario.robot_names:
        dev, chord_gap, path_gap = path_diversion(res, name)
        assert dev >= 0
        assert chord_gap < path_gap


def test_gain_claim_verdicts():
    speeds = (1.0, 2.0, 3.0)
    grow = gain_claim({1.0: [True, False, False], 4.0: [True, True, False]}, speeds, "paper", "A")
    flat = gain_claim({1.0: [True, False, False], 4.0: [True, False, False]}, speeds, "paper", "A")
    shrink = gain_claim({1.0: [True, True, False], 4.0: [True, False, False]}, speeds, "paper", "A")
    assert (grow.holds, flat.holds, shrink.holds) == ("yes", "partly", "no")
    assert "K=4: 2" in grow.measured


def test_markdown_escapes_pipes_and_has_one_line_per_row():
    rows = [ClaimRow("7.1", "peak control", "< 6", "R1 1", "yes", "A", "|a|", "paper", 1.0)]
    md = claims_markdown(rows)
    assert "\\|a\\|" in md
    assert len(md.strip().splitlines()) == 3
    assert rows_frame(rows).loc[0, "value"] == 1.0
    assert claims_records(rows)[0]["signal"] == "|a|"
    assert md.splitlines()[0] == "| example | claim | paper | signal | potential | A: measured | holds |"


def test_the_ideal_verdict_sits_beside_the_sampled_one_of_the_same_claim():
    sampled = ClaimRow("7.1", "peak control", "< 6", "R1 9", "no", "A", "u_r", "paper", 9.0)
    ideal = ClaimRow("7.1", "peak control", "< 6", "R1 2", "yes", "A", "u_r", "paper", 2.0)
    row = with_ideal(sampled, ideal)
    assert (row.holds, row.ideal_holds, row.ideal_value) == ("no", "yes", 2.0)
    header, _, line = claims_markdown([row]).splitlines()
    assert header.endswith("| A: measured | holds | A, ideal: measured | holds |")
    assert line.endswith("| R1 9 | no | R1 2 | yes |")
    with pytest.raises(ValueError, match="twin"):
        with_ideal(sampled, ClaimRow("7.1", "peak control", "< 6", "R1 2", "yes", "A", "u_theta", "paper", 2.0))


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

    The whole table (ideal engine, assumption set B, the search's shares, claim 7.4's
    reconstruction) is recomputed by the slow test above; this one runs what most code changes
    reach, in a fifth of the time.
    """
    from tsm_analysis.paper.reproduce import run_examples, run_gain_study

    fresh = claims_records(claim_rows(run_examples(FULL, "batch"), run_gain_study(FULL, "batch"), FULL))
    committed = json.loads((Path(__file__).resolve().parents[2] / "paper" / "figures" / "claims.json").read_text())
    key = ("example", "claim", "potential", "signal")
    old = {tuple(r[k] for k in key): r for r in committed["rows"]}
    compared = 0
    for row in fresh:
        if row["example"] == "7.4" or tuple(row[k] for k in key) not in old:
            continue
        ref = old[tuple(row[k] for k in key)]
        assert (row["measured"], row["holds"]) == (ref["measured"], ref["holds"]), row["claim"]
        if ref["value"] is None:
            assert row["value"] is None, row["claim"]
        else:
            assert row["value"] == pytest.approx(ref["value"], rel=1e-9, abs=1e-12, nan_ok=True), row["claim"]
        compared += 1
    assert compared >= 40
