import json
from pathlib import Path

import pytest

from tsm_analysis.cli import build_parser, main
from tsm_analysis.paper.examples import FULL, QUICK, RunSize, example_scenario, flaw_scenarios, gain_scenarios
from tsm_analysis.paper.reproduce import reproduce, run_record, run_record_markdown, summary
from tsm_analysis.scenario import load_scenario
from tsm_analysis.scenario.edit import with_settings

TINY = RunSize("tiny", 4e-3, 1.5, (1.0, 2.0), (1.0, 2.0), 0.5, (4e-3, 8e-3))


def test_paper_scenarios_carry_the_stated_values():
    for ex in ("7.1", "7.2", "7.3"):
        sc = load_scenario(f"paper-{ex}")
        assert (sc.controller.K, sc.controller.m, sc.controller.n, sc.field.lam) == (1.0, 3, 5, 0.1)
        assert len(sc.robots) == 2 and len(sc.walls) == 4 and sc.discs[0].centre == (0.0, 0.0)
        assert {abs(w.point[0]) + abs(w.point[1]) for w in sc.walls} == {6.0}
        assert all(r.target.centre == (0.0, 0.0) for r in sc.robots)
    s71 = load_scenario("paper-7.1")
    assert s71.robots[0].position == (5.0, -3.5) and s71.robots[0].velocity == (0.4, -1.8)
    assert s71.robots[1].position == (-5.0, 3.5) and s71.robots[1].velocity == (-1.2, 0.0)


def test_every_unstated_value_is_marked_in_the_toml():
    from importlib import resources

    for ex in ("7.1", "7.2", "7.3"):
        text = (resources.files("tsm_analysis.scenario") / "builtin" / f"paper-{ex}.toml").read_text()
        for key in ("hold_radius", "wall_distance", "h =", "capture_radius", "radius = 0.5", "radius = 0.25"):
            line = next(ln for ln in text.splitlines() if ln.startswith(key) or key in ln.split("#")[0])
            assert "UNSTATED" in line, line


def test_example_scenario_sets_potential_and_mode():
    sc = example_scenario("7.2", "corrected", QUICK)
    assert sc.field.kind == "corrected" and sc.simulation.h == 2e-3 and sc.simulation.horizon == 8.0
    assert example_scenario("7.2", "paper", FULL).simulation.h == 1e-3
    with pytest.raises(ValueError, match="example"):
        example_scenario("8.1", "paper")
    with pytest.raises(ValueError, match="potential"):
        example_scenario("7.1", "flat")
    with pytest.raises(ValueError, match="changes"):
        with_settings(sc, colour="red")


def test_gain_and_flaw_scenarios():
    cases = gain_scenarios(TINY)
    assert len(cases) == 2 * 2 * 2
    pot, K, v, sc = cases[-1]
    assert (pot, K, v) == ("corrected", 2.0, 2.0)
    assert sc.controller.K == 2.0 and sc.robots[0].velocity == (0.8, -3.6)
    flaws = flaw_scenarios(TINY)
    assert flaws["hold-tiny"].controller.hold_radius == 1e-6
    assert flaws["no-feedforward-fast"].controller.feedforward is False
    assert flaws["feedforward-fast"].controller.feedforward is True
    assert {r.target.omega for r in flaws["no-feedforward-fast"].robots} == {0.6}
    assert flaws["h-0.008"].simulation.h == 8e-3


GAIN_CLAIM = "raising K widens the range of safe initial velocities"
EARLIER_CLAIM = "convergence times less than half those of the authors' earlier methods [4, 5]"


@pytest.mark.slow
def test_reproduce_writes_every_output(tmp_path):
    out = tmp_path / "out"
    paths = reproduce(out, TINY, animate=False, progress=False, log=lambda s: None)
    names = {p.name for p in paths}
    for stem in (
        "figure2-paper-7.1-paper",
        "figure3-paper-7.2-corrected",
        "figure4-paper-7.3-paper",
        "figure5-paper-7.3-paper",
        "figure6-paper-7.3-corrected",
        "controls-paper-7.2-paper",
        "controls-paper-7.2-paper-sampled",
        "flaw-offset-minimum",
        "flaw-sampling",
    ):
        assert f"{stem}.png" in names and f"{stem}.pdf" in names
    assert (out / "runs" / "7.1-paper-metrics.csv").exists()
    assert (out / "runs" / "7.3-corrected-timeseries.csv.gz").exists()
    assert (out / "runs" / "7.3-corrected-ideal-metrics.csv").exists()
    doc = json.loads((out / "claims.json").read_text())
    assert doc["mode"] == "tiny" and {r["potential"] for r in doc["rows"]} == {"paper", "corrected", "both"}
    md = (out / "claims.md").read_text()
    assert md.count("\n") == len(doc["rows"]) + 2
    assert all(r["ideal_holds"] for r in doc["rows"])
    lines = summary(out).splitlines()
    assert [ln.split(":")[0] for ln in lines] == [
        f"{pot} ({mode})" for mode in ("sampled", "ideal") for pot in ("paper", "corrected", "both")
    ] + ["paper (B, sampled)", "corrected (B, sampled)"]
    # The search judged neither the K remark nor claim 7.4 (measured against the Cartesian reconstruction under A).
    judged = [r for r in doc["rows"] if r["potential"] != "both" and r["claim"] not in (GAIN_CLAIM, EARLIER_CLAIM)]
    assert all(r["best_holds"] for r in judged)
    earlier = [r for r in doc["rows"] if r["claim"] == EARLIER_CLAIM]
    assert len(earlier) == 2 and all("reconstruction" in r["measured"] for r in earlier)
    assert (out / "figure2-best-7.1-paper.png").exists() and (out / "runs" / "7.2-corrected-best-metrics.csv").exists()
    numbers = json.loads((out / "flaws.json").read_text())["numbers"]
    assert {n["flaw"] for n in numbers} == {1, 2, 3, 4, 6} and all(n["what"] for n in numbers)
    # The run's own record: what it wrote, every file of it, and how long each stage took.
    record = run_record(out)
    assert record["files"] == len(paths) == len(set(paths)) and all(p.is_file() for p in paths)
    assert (record["mode"], record["engine"], record["animate"]) == ("tiny", "batch", False)
    assert record["seconds"] >= sum(record["stages"].values()) - 0.5 and "figures" in record["stages"]


def test_cli_has_reproduce_with_an_example():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    rep = sub.choices["reproduce"]
    assert "tsm-analysis reproduce" in rep.epilog
    args = parser.parse_args(["reproduce", "--quick", "--out", "x", "--animate"])
    assert args.quick and args.animate and args.out == "x" and args.engine == "batch"
    with pytest.raises(SystemExit):
        main(["reproduce", "--engine", "nope"])


def test_report_timings_are_the_committed_run_records():
    """paper/README.md section 10 is rendered from reproduce.json and the search's own record."""
    from importlib import resources

    from tsm_analysis.paper.search.report import cost_text

    root = Path(__file__).resolve().parents[2]
    info = json.loads((resources.files("tsm_analysis.paper.search") / "searched" / "paper-search.json").read_text())
    record = run_record(root / "paper" / "figures")
    report = (root / "paper" / "README.md").read_text()
    block = report.split("<!-- timings:begin -->\n")[1].split("<!-- timings:end -->")[0]
    assert block == run_record_markdown(record) + "\n" + cost_text(info)
    assert f"**{record['seconds']:.1f}**" in block and len(record["stages"]) == block.count("\n| ") - 1


def test_run_record_markdown_lists_each_stage_and_the_whole():
    record = {"mode": "full", "engine": "batch", "files": 3, "seconds": 12.34, "stages": {"a": 1.0, "b": 10.26}}
    assert run_record_markdown(record).splitlines() == [
        "| stage | wall time (s) |",
        "|---|---|",
        "| a | 1.0 |",
        "| b | 10.3 |",
        "| **all** (full mode, batch engine, 3 files) | **12.3** |",
    ]
