"""The benchmark's outputs: JSON, a text table, and the README's Markdown table."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

#: Keys of every row written to JSON.
ROW_KEYS = ("engine", "N", "obstacles", "scenario_steps_per_s", "ratio_to_control", "peak_rss_mb")
#: Keys of every whole-scene run written to JSON.
RUN_KEYS = ("run", "simulated_s", "cpu_s")


def write_json(report: dict[str, Any], path: Path) -> None:
    """Write ``{"machine": ..., "rows": [...], "runs": [...]}`` to `path`.

    Parameters
    ----------
    report : dict
        From :func:`run_bench`.
    path : Path
        Destination.

    Returns
    -------
    None
        The file is written.
    """
    doc = {
        "machine": report["machine"],
        "rows": [{k: row[k] for k in ROW_KEYS} for row in report["rows"]],
        "runs": [{k: run[k] for k in RUN_KEYS} for run in report.get("runs", [])],
    }
    Path(path).write_text(json.dumps(doc, indent=2) + "\n")


def format_report(report: dict[str, Any]) -> str:
    """The benchmark as a text table.

    Parameters
    ----------
    report : dict
        From :func:`run_bench`.

    Returns
    -------
    str
        Machine line, one line per row (engine, N, obstacles, rate, ratio,
        cost per scenario-step, peak RSS, traced peak), skipped rows, then
        the whole-scene runs.
    """
    m = report["machine"]
    lines = [
        f"machine: {m['cpu']}, {m['cores']} cores, {m['os']}, Python {m['python']}, numpy {m['numpy']}, "
        f"control {m['control']}; one process",
        f"{'engine':<11} {'N':>6} {'obst':>5} {'scen-steps/s':>13} {'x control':>10} {'us/scen-step':>13} "
        f"{'peak RSS MB':>12} {'traced MB':>10}",
    ]
    for row, tr in zip(report["rows"], report["notes"]["traced_peak_mb"], strict=True):
        lines.append(
            f"{row['engine']:<11} {row['N']:>6} {row['obstacles']:>5} {row['scenario_steps_per_s']:>13.4g} "
            f"{row['ratio_to_control']:>10.4g} {1e6 / row['scenario_steps_per_s']:>13.4g} "
            f"{row['peak_rss_mb']:>12.1f} {'' if tr is None else f'{tr:.1f}':>10}"
        )
    lines += [f"skipped {s}" for s in report["notes"]["skipped"]]
    for run in report.get("runs", []):
        lines.append(f"{run['run']}: {run['simulated_s']:g} s simulated in {run['cpu_s']:.3g} CPU s")
    return "\n".join(lines)


_ENGINE_NAMES = {
    "control": "control (python-control)",
    "numpy-loop": "numpy loop (one scene at a time)",
    "batch": "batch (compiled step)",
    "batch-numpy": "batch, numpy reference step",
    "compiled": "compiled floor (hand-fused, bench scene only)",
}


def _find_row(rows: list[dict], engine: str, n: int | None = None, obstacles: int | None = None) -> dict | None:
    for row in rows:
        if row["engine"] == engine and n in (None, row["N"]) and obstacles in (None, row["obstacles"]):
            return row
    return None


def format_markdown(doc: dict[str, Any]) -> str:
    """The README's performance table and its summary, from a ``--json`` file.

    Parameters
    ----------
    doc : dict
        ``{"machine": ..., "rows": [...]}`` as :func:`write_json` writes it.

    Returns
    -------
    str
        The machine, a Markdown table of every row, and sentences with the
        two speed targets and the memory growth, all computed from `doc`.
    """
    m, rows = doc["machine"], doc["rows"]
    lines = [
        f"Measured on: {m['cpu']}, {m['cores']} cores, {m['os']}, Python {m['python']}, numpy {m['numpy']}, "
        f"control {m['control']}; one process, each row the best of {m.get('repeat', 1)} runs.",
        "",
        "| engine | N | obst | scenario-steps/s | x control | us / scenario-step | peak RSS MB |",
        "|---|---|---|---|---|---|---|",
    ]
    for row in rows:
        rate = row["scenario_steps_per_s"]
        lines.append(
            f"| {_ENGINE_NAMES[row['engine']]} | {row['N']:,} | {row['obstacles']} | {rate:,.0f} "
            f"| {row['ratio_to_control']:.4g} | {1e6 / rate:.3g} | {row['peak_rss_mb']:.1f} |"
        )
    control = _find_row(rows, "control")
    obstacles = control["obstacles"] if control else None
    at_1000 = _find_row(rows, "batch", 1000, obstacles)
    largest = max((r for r in rows if r["engine"] == "batch" and r["obstacles"] == obstacles), key=lambda r: r["N"])
    lines.append("")
    if at_1000 is not None:
        lines.append(
            f"At N = 1,000 the batch engine ran {at_1000['ratio_to_control']:.0f} times the interconnect path "
            f"and at N = {largest['N']:,} {largest['ratio_to_control']:.0f} times."
        )
    for floor in (r for r in rows if r["engine"] == "compiled" and r["obstacles"] == obstacles):
        batch = _find_row(rows, "batch", floor["N"], obstacles)
        if batch is not None:
            share = batch["scenario_steps_per_s"] / floor["scenario_steps_per_s"]
            lines.append(
                f"At N = {floor['N']:,} the batch engine ran at {share:.2f} of the compiled floor's rate "
                "(target: at least 0.80, within 1.25 times)."
            )
    for reference in (r for r in rows if r["engine"] == "batch-numpy" and r["obstacles"] == obstacles):
        batch = _find_row(rows, "batch", reference["N"], obstacles)
        if batch is not None:
            faster = batch["scenario_steps_per_s"] / reference["scenario_steps_per_s"]
            lines.append(f"At N = {reference['N']:,} the compiled step ran {faster:.1f} times its numpy reference.")
    if control is not None:
        growth = [
            f"{row['peak_rss_mb'] - control['peak_rss_mb']:.0f} MB at N = {row['N']:,}"
            for row in rows
            if row["engine"] == "batch" and row["obstacles"] == obstacles and row["N"] >= 100
        ]
        lines.append(f"Peak RSS above the control row's: {', '.join(growth)}.")
    if doc.get("runs"):
        lines += ["", "| whole run | simulated s | CPU s |", "|---|---|---|"]
        lines += [f"| {run['run']} | {run['simulated_s']:g} | {run['cpu_s']:.3g} |" for run in doc["runs"]]
    return "\n".join(lines)


def print_report(report: dict[str, Any]) -> None:
    """Print :func:`format_report`.

    Parameters
    ----------
    report : dict
        From :func:`run_bench`.

    Returns
    -------
    None
        Printed to stdout.
    """
    print(format_report(report))


__all__ = ["ROW_KEYS", "RUN_KEYS", "format_markdown", "format_report", "print_report", "write_json"]
