"""The benchmark command: JSON structure on tiny sizes (no timing asserted)."""

from __future__ import annotations

import json

import pytest

from tsm_analysis.bench import ROW_ENGINES as ENGINES
from tsm_analysis.bench import ROW_KEYS, RUN_KEYS, BenchConfig, run_bench
from tsm_analysis.cli import main

TINY = BenchConfig(
    control_steps=5,
    loop_n=2,
    loop_steps=5,
    batch_n=(1, 3),
    batch_steps=5,
    discs=1,
    obstacle_discs=(0, 3),
    obstacle_n=2,
    reference_n=(2,),
    floor_n=(3,),
    run_horizon=0.05,
)


@pytest.mark.slow
def test_bench_quick_json_structure(tmp_path, capsys):
    path = tmp_path / "bench.json"
    assert main(["bench", "--quick", "--json", str(path)]) == 0
    doc = json.loads(path.read_text())
    assert set(doc) == {"machine", "rows", "runs"}
    assert {"cpu", "cores", "python", "numpy", "control"} <= set(doc["machine"])
    assert [run["run"].split(",")[1].strip() for run in doc["runs"]] == ["ideal engine"] * 2 + ["sampled"] * 2
    assert all(tuple(run) == RUN_KEYS and run["cpu_s"] > 0 and run["simulated_s"] == 0.5 for run in doc["runs"])
    rows = doc["rows"]
    assert all(tuple(row) == ROW_KEYS for row in rows)
    assert {row["engine"] for row in rows} <= set(ENGINES)
    assert {"control", "batch", "numpy-loop"} <= {row["engine"] for row in rows}
    control = [row for row in rows if row["engine"] == "control"]
    assert len(control) == 1 and control[0]["ratio_to_control"] == 1.0
    for row in rows:
        assert isinstance(row["N"], int) and row["N"] >= 1
        assert isinstance(row["obstacles"], int) and row["obstacles"] >= 4
        assert row["scenario_steps_per_s"] > 0 and row["peak_rss_mb"] > 0
        assert row["ratio_to_control"] == pytest.approx(
            row["scenario_steps_per_s"] / control[0]["scenario_steps_per_s"]
        )
    batch = [row for row in rows if row["engine"] == "batch"]
    assert len({row["N"] for row in batch}) >= 3
    assert len({row["obstacles"] for row in batch}) >= 2
    printed = capsys.readouterr().out
    assert "scen-steps/s" in printed and "machine:" in printed


def test_run_bench_rows_follow_the_config():
    report = run_bench(config=TINY)
    got = [(r["engine"], r["N"], r["obstacles"]) for r in report["rows"]]
    assert got == [
        ("control", 1, 5),
        ("numpy-loop", 2, 5),
        ("batch", 1, 5),
        ("batch", 3, 5),
        ("batch", 2, 4),
        ("batch", 2, 7),
        ("batch-numpy", 2, 5),
        ("compiled", 3, 5),
    ]
    assert len(report["notes"]["traced_peak_mb"]) == len(report["rows"])


def test_readme_performance_table_is_the_recorded_run():
    from pathlib import Path

    from tsm_analysis.bench import format_markdown

    root = Path(__file__).resolve().parents[2]
    doc = json.loads((root / "benchmarks" / "bench.json").read_text())
    assert set(doc) == {"machine", "rows", "runs"}
    assert all(tuple(row) == ROW_KEYS for row in doc["rows"])
    assert {run["run"].split(",")[1].strip() for run in doc["runs"]} == {"ideal engine", "sampled"}
    readme = (root / "README.md").read_text()
    block = readme.split("<!-- bench-table -->")[1].split("<!-- /bench-table -->")[0].strip()
    assert block == format_markdown(doc)
