"""The benchmark history: rows, ratios, the drop flag, the file and the README's plot (no timing asserted)."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

from tsm_analysis.bench.history import (
    COLUMNS,
    DROP,
    append_history,
    compare,
    history_row,
    plot_history,
    read_history,
)

ROOT = Path(__file__).resolve().parents[2]


def _report(scale_batch: float = 1.0) -> dict:
    rows = [
        ("control", 1, 2000.0),
        ("numpy-loop", 4, 1000.0),
        ("batch", 1000, 2.0e6 * scale_batch),
        ("batch", 10000, 1.5e6 * scale_batch),
        ("batch-numpy", 1000, 5.0e5),
        ("compiled", 1000, 1.6e6),
        ("compiled", 10000, 1.5e6),
        ("batch", 1000, 9.0e5),  # another obstacle count: not a rate of the history
    ]
    doc = [
        {"engine": e, "N": n, "obstacles": 5 if k < 7 else 9, "scenario_steps_per_s": r}
        for k, (e, n, r) in enumerate(rows)
    ]
    machine = {"cpu": "cpu", "cores": 2, "python": "3.11", "numpy": "2.4"}
    runs = [{"run": "paper-7.1, ideal engine, rtol 1e-10 (default)", "simulated_s": 10.0, "cpu_s": 1.5}]
    return {"machine": machine, "rows": doc, "runs": runs}


def test_a_row_holds_the_rates_of_the_bench_scene_and_their_ratios():
    row = history_row(_report(), "abc1234", "2026-12-20")
    assert tuple(row) == COLUMNS
    assert row["batch_1000"] == 2.0e6 and row["floor_10000"] == 1.5e6
    assert row["batch_over_floor_1000"] == pytest.approx(2.0e6 / 1.6e6)
    assert row["batch_over_numpy_batch"] == pytest.approx(4.0)
    assert row["control_over_numpy_loop"] == pytest.approx(2.0)
    assert row["ideal_default_cpu_s"] == 1.5 and row["sampled_control_cpu_s"] is None


def test_a_ratio_that_falls_by_more_than_the_threshold_is_flagged(tmp_path):
    path = tmp_path / "history.csv"
    append_history(path, history_row(_report(), "old", "2026-12-01"))
    history = read_history(path)
    assert list(history.columns) == list(COLUMNS) and len(history) == 1
    _, drops = compare(history_row(_report(1.0 - DROP / 2), "new"), history)
    assert drops == []
    lines, drops = compare(history_row(_report(1.0 - 2 * DROP), "new"), history)
    assert {d.split(":")[0] for d in drops} == {
        "DROP batch_over_floor_1000",
        "DROP batch_over_floor_10000",
        "DROP batch_over_numpy_loop",
        "DROP batch_over_numpy_batch",
    }
    assert any(line.strip().startswith("batch_1000") for line in lines)


def test_no_history_compares_with_nothing_and_a_foreign_file_is_refused(tmp_path):
    assert compare(history_row(_report(), "x"), read_history(tmp_path / "none.csv")) == (
        ["no recorded bench to compare with"],
        [],
    )
    bad = tmp_path / "bad.csv"
    pd.DataFrame({"date": ["x"]}).to_csv(bad, index=False)
    with pytest.raises(ValueError, match="missing"):
        read_history(bad)


def test_the_plot_is_drawn(tmp_path):
    path = tmp_path / "history.csv"
    for k in range(3):
        append_history(path, history_row(_report(1.0 + k / 10), f"c{k}", f"2026-12-1{k}"))
    out = plot_history(read_history(path), tmp_path / "history.png")
    assert out.stat().st_size > 1000


def test_the_committed_history_ends_with_the_committed_bench_and_the_readme_shows_its_plot():
    history = read_history(ROOT / "benchmarks" / "history.csv")
    doc = json.loads((ROOT / "benchmarks" / "bench.json").read_text())
    recorded = history_row(doc, "any")
    last = history.iloc[-1]
    for name in ("control", "batch_1000", "batch_10000", "floor_1000", "floor_10000", "numpy_loop"):
        assert float(last[name]) == pytest.approx(recorded[name], rel=1e-5), name
    assert (ROOT / "benchmarks" / "history.png").stat().st_size > 1000
    assert "(benchmarks/history.png)" in (ROOT / "README.md").read_text()
