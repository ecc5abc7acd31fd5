"""The disturbance study: its cases, its rows against the closed forms, its table and figure."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from tsm_analysis.studies import disturbance
from tsm_analysis.studies.disturbance import DisturbanceCase
from tsm_analysis.studies.registry import get_study

S1_0 = 5.0**0.6  # the directionless robot at rest 5 from its target: S1(0) = beta_r r0^(m/n)


def test_cases_cover_both_axes_every_kind_and_the_worst_disturbance():
    quick, full = disturbance.cases(True), disturbance.cases(False)
    for cases in (quick, full):
        assert {c.axis for c in cases} == {"disturbance", "saturation"}
        assert {c.kind for c in cases} == {"directionless", "paper", "random"}
        assert any(c.sample < 0 and c.kind == "directionless" for c in cases)
    assert {c.level for c in full if c.axis == "disturbance"} == set(disturbance.D_LEVELS)
    assert {c.level for c in full if c.axis == "saturation"} == set(disturbance.U_LEVELS)
    assert len(full) > 1500 and len(quick) < 40
    assert get_study("disturbance").cases is disturbance.cases


def test_scene_sets_each_robots_disturbance_or_limit():
    worst = disturbance.scene(DisturbanceCase("directionless", 0, "disturbance", 0.5, -1))
    assert worst.robots[0].disturbance.kind == "constant"
    np.testing.assert_allclose(worst.robots[0].disturbance.value, (0.3, 0.4))
    two = disturbance.scene(DisturbanceCase("paper", 2, "disturbance", 0.75, 3))
    seeds = {r.disturbance.seed for r in two.robots}
    assert len(seeds) == 2 and all(r.disturbance.bound == 0.75 for r in two.robots)
    limited = disturbance.scene(DisturbanceCase("paper", 0, "saturation", 0.8))
    assert all(r.actuator.u_max == 0.8 and r.disturbance.kind == "none" for r in limited.robots)
    with pytest.raises(ValueError, match="axis"):
        disturbance.scene(DisturbanceCase("paper", 0, "noise", 0.8))
    with pytest.raises(ValueError, match="kind"):
        disturbance.base_scene("maze", 0)


@pytest.fixture(scope="module")
def directionless_table():
    chunk = [
        DisturbanceCase("directionless", 0, "disturbance", 0.0, 0, 7.0),
        DisturbanceCase("directionless", 0, "disturbance", 0.5, -1, 7.0),
        DisturbanceCase("directionless", 0, "disturbance", 1.5, -1, 7.0),
        DisturbanceCase("directionless", 0, "saturation", 0.8, 0, 7.0),
    ]
    return disturbance.tabulate(disturbance.evaluate(chunk))


def test_the_worst_disturbance_meets_the_bound_and_above_k_never_reaches(directionless_table):
    t = directionless_table.set_index(["axis", "level"])
    # S1' = -(K - D) exactly while reaching: t_r = S1(0) / (K - D).
    assert t.loc[("disturbance", 0.0), "reaching_time"] == pytest.approx(S1_0, rel=5e-3)
    assert t.loc[("disturbance", 0.5), "reaching_time"] == pytest.approx(S1_0 / 0.5, rel=5e-3)
    assert t.loc[("disturbance", 0.5), "bound"] == pytest.approx(S1_0 / 0.5, rel=1e-3)
    assert t.loc[("disturbance", 0.5), "within_bound"] == 1.0
    assert np.isnan(t.loc[("disturbance", 1.5), "reaching_time"]) and np.isnan(t.loc[("disturbance", 1.5), "bound"])
    assert t.loc[("disturbance", 1.5), "status"] != "converged"
    # Bounded at 0.8 K the law cannot keep its reaching promise.
    assert t.loc[("saturation", 0.8), "within_bound"] == 0.0
    assert t.loc[("saturation", float("inf")), "slowdown"] == 1.0


def test_summary_markdown_and_figure(directionless_table, tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    summ = disturbance.summary(directionless_table)
    assert set(summ["axis"]) == {"disturbance", "saturation"}
    assert (summ["converged_low"] <= summ["converged"]).all() and (summ["converged"] <= summ["converged_high"]).all()
    text = disturbance.summary_markdown(summ)
    assert text.count("\n") == len(summ) + 2 and "D/K = 1.5" in text and "u_max/K = inf" in text
    fig = disturbance.figure(directionless_table)
    fig.savefig(tmp_path / "d.png")
    assert len(fig.axes) == 4


def test_reaching_bound_is_undefined_at_or_above_k():
    assert disturbance.reaching_bound(1.0, -2.0, 1.0, 0.5) == pytest.approx(4.0)
    assert np.isnan(disturbance.reaching_bound(1.0, 0.0, 1.0, 1.0))


ROOT = Path(__file__).resolve().parents[2]
RECORDED = ROOT / "paper" / "figures" / "disturbance.csv.gz"


@pytest.fixture(scope="module")
def recorded():
    return pd.read_csv(RECORDED)


def test_report_block_is_the_recorded_full_run(recorded):
    assert len(recorded[recorded["axis"] == "disturbance"]) + len(recorded[recorded["axis"] == "saturation"]) > 2000
    assert recorded["index"][recorded["kind"] == "random"].nunique() == 64
    report = (ROOT / "paper" / "README.md").read_text()
    block = report.split("<!-- disturbance:begin -->\n")[1].split("<!-- disturbance:end -->")[0]
    assert block == disturbance.summary_markdown(disturbance.summary(recorded))


def test_the_reports_sentences_hold_on_the_recorded_run(recorded):
    table = recorded
    dist, sat = table[table["axis"] == "disturbance"], table[table["axis"] == "saturation"]
    # Below K the reaching bound holds for every robot where it can be decided.
    assert (dist[dist["level"] < 1.0]["within_bound"].dropna() == 1.0).all()
    # A disturbance frees trapped robots: on the random scenes more converge at every D > 0.
    rates = dist[dist["kind"] == "random"].groupby("level")["converged"].mean()
    assert (rates[rates.index > 0] > rates[0.0]).all()
    # At or below K of authority no robot keeps the reaching bound; on the paper's examples a third stop converging.
    limited = sat[np.isfinite(sat["level"]) & (sat["level"] <= 1.0)]
    assert (limited["within_bound"].dropna() == 0.0).all()
    paper = limited[limited["kind"] == "paper"].groupby("level")["converged"].mean()
    assert len(paper) and np.allclose(paper, 4 / 6)
    # Saturation slows convergence at every level measured, 3 K included.
    slow = sat[np.isfinite(sat["level"])].groupby("level")["slowdown"].mean()
    assert (slow > 1.0).all()


@pytest.mark.slow
def test_recorded_rows_rerun_to_the_same_numbers(recorded):
    # Example 7.3's two robots under a seeded random disturbance: seeds, pieces and both engines' paths.
    for row in disturbance.evaluate([DisturbanceCase("paper", 2, "disturbance", 0.5, 3)]):
        old = recorded[
            (recorded["kind"] == row["kind"])
            & (recorded["index"] == row["index"])
            & (recorded["axis"] == row["axis"])
            & (recorded["level"] == row["level"])
            & (recorded["sample"] == row["sample"])
            & (recorded["robot"] == row["robot"])
        ].iloc[0]
        assert old["status"] == row["status"]
        for col in ("reaching_time", "convergence_time", "bound"):
            assert float(old[col]) == pytest.approx(float(row[col]), rel=1e-9, nan_ok=True)
