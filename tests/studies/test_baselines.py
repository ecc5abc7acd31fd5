"""The baselines study: paired scenes, its cases, its statistics against direct computations, its report block."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from tsm_analysis.studies import baselines
from tsm_analysis.studies.baselines import NAMES, BaselineCase
from tsm_analysis.studies.registry import get_study

ROOT = Path(__file__).resolve().parents[2]


def test_every_variant_runs_the_same_scene_with_the_same_bound():
    scenes = {v: baselines.scene(BaselineCase(v, "random", 5)) for v in NAMES}
    first = scenes["tsm"]
    for v, sc in scenes.items():
        assert [r.position for r in sc.robots] == [r.position for r in first.robots], v
        assert sc.discs == first.discs and sc.walls == first.walls
        assert {r.actuator.u_max for r in sc.robots} == {baselines.U_MAX}
    assert (scenes["pd+cbf"].controller.method, scenes["pd+cbf"].controller.filter.kind) == ("pd", "cbf")
    assert scenes["tsm-directionless+cbf"].field.kind == "directionless"
    assert scenes["mpc"].simulation.h == baselines.MPC_H and scenes["mpc"].controller.mpc.horizon == 10
    assert first.controller == baselines.draw_scene(5).controller  # the paper's law as the scene states it


def test_cases_cover_every_variant_mpc_on_its_subset_first():
    cases = baselines.cases(quick=False, scenes=12)
    assert cases[0].variant == "mpc"
    per = {v: [c for c in cases if c.variant == v] for v in NAMES}
    assert [c.kind for c in per["pd"]].count("random") == 12
    assert [c.kind for c in per["mpc"]].count("random") == baselines.MPC_SCENES
    for v in NAMES:
        kinds = [c.kind for c in per[v]]
        assert (kinds.count("paper"), kinds.count("trap")) == (3, 2), v
    assert get_study("baselines").cases(True) == baselines.cases(True)
    with pytest.raises(ValueError, match="case.kind"):
        baselines.scene(BaselineCase("tsm", "grid", 0))
    with pytest.raises(ValueError, match="case.variant"):
        baselines.scene(BaselineCase("lqr", "random", 0))


def test_the_traps_put_the_target_behind_and_near_a_disc():
    behind, near = baselines.trap_scene(0), baselines.trap_scene(1)
    (p,), (t,) = [r.position for r in behind.robots], [r.target.position for r in behind.robots]
    assert p[1] == t[1] == behind.discs[0].centre[1]  # robot, disc and target on one line
    gap = np.hypot(*near.robots[0].target.position) - near.discs[0].radius
    assert 0.0 < gap < 1.0  # inside Khatib's influence distance
    with pytest.raises(ValueError, match="^index: expected 0"):
        baselines.trap_scene(2)


def _table() -> pd.DataFrame:
    # Two variants on five robots each, statuses and values chosen by hand.
    rows = []
    for variant, times in (("tsm", [1.0, 2.0, 3.0, None, None]), ("pd", [4.0, 6.0, None, None, None])):
        for i, t in enumerate(times):
            rows.append(
                {
                    "variant": variant,
                    "method": variant,
                    "filter": "none",
                    "kind": "random",
                    "index": i,
                    "scene": f"s{i}",
                    "robot": "robot1",
                    "status": "converged" if t is not None else "collision",
                    "convergence_time": np.nan if t is None else t,
                    "reaching_time": np.nan if t is None or variant != "tsm" else t / 2,
                    "min_clearance": 0.1 * i,
                    "peak_accel": float(i),
                    "control_effort": 1.0,
                    "cbf_peak_slack": np.nan,
                    "cbf_infeasible_share": np.nan,
                    "wall_per_sim_second": 0.5,
                }
            )
    rows.append({**rows[0], "variant": "mpc", "index": 1, "status": "converged"})
    return baselines.tabulate(rows)


def test_summary_rates_and_means_with_intervals():
    summ = baselines.summary(_table()).set_index(["variant", "scenes", "item"])
    rate = summ.loc[("tsm", "all", "rate converged")]
    assert rate["value"] == pytest.approx(0.6) and rate["robots"] == 5
    z, n, p = 1.959963984540054, 5, 0.6  # Wilson 95 % for 3 of 5, written out
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    assert (rate["low"], rate["high"]) == pytest.approx((centre - half, centre + half))
    assert summ.loc[("pd", "all", "mean convergence_time"), "value"] == pytest.approx(5.0)  # converged only
    assert summ.loc[("tsm", "all", "mean min_clearance"), "value"] == pytest.approx(0.2)  # every robot
    assert np.isnan(summ.loc[("pd", "all", "mean reaching_time"), "value"])  # no surface
    # Paired with MPC's subset: only scene 1's rows.
    paired = summ.loc[("pd", "mpc's scenes", "rate converged")]
    assert (paired["value"], paired["robots"]) == (1.0, 1)
    assert ("mpc", "mpc's scenes", "rate converged") not in summ.index


def test_the_markdown_has_a_column_per_variant_and_the_traps():
    table = _table()
    table = pd.concat([table, table.iloc[:2].assign(kind="trap", index=[0, 1], status=["trapped", "timeout"])])
    text = baselines.baselines_markdown(baselines.summary(table), baselines.trap_outcomes(table))
    assert "| random scenes (all) | tsm | pd | mpc |" in text
    assert "| rate converged | 60 % (23.1-88.2) | 40 % (11.8-76.9) | 100 % (20.7-100) |" in text
    assert "| random scenes (mpc's scenes) | tsm | pd |" in text
    assert "| behind-disc | trapped |" in text and "| goal-near-disc | timeout |" in text


def test_the_report_block_is_the_committed_tables_rendering():
    table = pd.read_csv(ROOT / "paper" / "figures" / "baselines.csv.gz")
    report = (ROOT / "paper" / "baselines.md").read_text()
    block = re.search(r"<!-- baselines:begin -->\n(.*)<!-- baselines:end -->", report, re.S).group(1)
    assert block == baselines.baselines_markdown(baselines.summary(table), baselines.trap_outcomes(table))
    assert set(table["variant"]) == set(NAMES)


@pytest.mark.slow
def test_the_quick_study_runs_end_to_end(tmp_path):
    table = baselines.run(quick=True)
    assert set(table["variant"]) == set(NAMES)
    assert np.isfinite(table["wall_per_sim_second"]).all()
    # The filter keeps every filtered robot off the obstacles where the programme stayed feasible.
    safe = table[table["filter"] == "cbf"]
    assert (safe.loc[safe["cbf_infeasible_share"] == 0, "status"] != "collision").all()


def test_the_readme_states_the_studys_sizes():
    text = " ".join((ROOT / "README.md").read_text().split())
    assert f"{baselines.FULL_SCENES} seeded random scenes (MPC on {baselines.MPC_SCENES})" in text


def test_the_reports_findings_hold_in_the_committed_table():
    # Each bullet of paper/baselines.md, "What the tables say", read off the table it summarises.
    table = pd.read_csv(ROOT / "paper" / "figures" / "baselines.csv.gz")
    summ = baselines.summary(table).set_index(["variant", "scenes", "item"])["value"]

    def value(variant, item):
        return summ[(variant, "all", item)]

    filtered = table[table["filter"] == "cbf"]
    assert (filtered["cbf_infeasible_share"] == 0).all() and (filtered["cbf_peak_slack"] == 0).all()
    assert value("pd+cbf", "rate collision") < value("pd", "rate collision") / 5
    touching = filtered[filtered["status"] == "collision"]
    assert (touching["min_clearance"].abs() < 1e-12).all()  # touched at rounding, not crossed
    assert value("tsm-directionless+cbf", "rate trapped") == 0 < value("tsm-directionless+cbf", "rate timeout")
    assert min(value("tsm", "rate trapped"), value("tsm+cbf", "rate trapped")) > 0
    traps = baselines.trap_outcomes(table)
    assert traps.loc["behind-disc", "pd+cbf"] == "timeout"
    assert "converged" not in set(traps["khatib"])
    times = {v: value(v, "mean convergence_time") for v in NAMES}
    costs = {v: value(v, "mean wall_per_sim_second") for v in NAMES}
    assert min(times, key=times.get) == "mpc" and max(costs, key=costs.get) == "mpc"
    assert min(costs, key=costs.get) == "tsm"
