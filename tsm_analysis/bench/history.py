"""The benchmark's history: one row per recorded bench, and the drops it flags.

``benchmarks/history.csv`` holds, per recorded run, the commit, the date,
the machine line, each engine's rate and the ratios measured side by side
in that run. Rates depend on the machine (and on what else it runs); the
ratios of engines timed in one process do much less, so a drop of more than
:data:`DROP` in a ratio against the last recorded row is flagged: a feature
made the step slower for scenes that do not use it.
"""

from __future__ import annotations

import datetime
import subprocess
from pathlib import Path
from typing import Any

import pandas as pd

from tsm_analysis.scenario.errors import UserError

#: Rates (scenario-steps per CPU second) of a full bench, by column name: (engine, N).
RATES = {
    "control": ("control", None),
    "numpy_loop": ("numpy-loop", None),
    "batch_1000": ("batch", 1000),
    "batch_10000": ("batch", 10000),
    "batch_numpy_1000": ("batch-numpy", 1000),
    "floor_1000": ("compiled", 1000),
    "floor_10000": ("compiled", 10000),
}
#: Ratios of two rates of one run: numerator, denominator. They do not depend on the machine's speed.
RATIOS = {
    "batch_over_floor_1000": ("batch_1000", "floor_1000"),
    "batch_over_floor_10000": ("batch_10000", "floor_10000"),
    "batch_over_numpy_loop": ("batch_1000", "numpy_loop"),
    "batch_over_numpy_batch": ("batch_1000", "batch_numpy_1000"),
    "control_over_numpy_loop": ("control", "numpy_loop"),
}
#: CPU seconds of the whole-scene runs, by column name: the run's label up to its first comma and mode.
RUNS = {
    "ideal_default_cpu_s": "ideal engine, rtol 1e-10",
    "sampled_batch_cpu_s": "sampled, batch engine",
    "sampled_control_cpu_s": "sampled, python-control",
}
COLUMNS = ("date", "commit", "machine", *RATES, *RATIOS, *RUNS)
#: A ratio that falls by more than this fraction against the last recorded row is flagged.
DROP = 0.15


def _rate(rows: list[dict], engine: str, n: int | None, obstacles: int) -> float | None:
    for row in rows:
        if row["engine"] == engine and (n is None or row["N"] == n) and row["obstacles"] == obstacles:
            return float(row["scenario_steps_per_s"])
    return None


def history_row(report: dict[str, Any], commit: str, date: str | None = None) -> dict[str, Any]:
    """A bench's row of the history.

    Parameters
    ----------
    report : dict
        From :func:`~tsm_analysis.bench.run_bench` (or the JSON it writes).
    commit : str
        The commit the bench ran on.
    date : str, optional
        ISO date (default today).

    Returns
    -------
    dict
        :data:`COLUMNS`; a rate or ratio the run lacks (a quick run) is None.
    """
    rows = report["rows"]
    control = next(row for row in rows if row["engine"] == "control")
    obstacles = control["obstacles"]
    m = report["machine"]
    out: dict[str, Any] = {
        "date": date or datetime.date.today().isoformat(),
        "commit": commit,
        "machine": f"{m['cpu']}, {m['cores']} cores, Python {m['python']}, numpy {m['numpy']}",
    }
    for name, (engine, n) in RATES.items():
        out[name] = _rate(rows, engine, n, obstacles)
    for name, (num, den) in RATIOS.items():
        out[name] = out[num] / out[den] if out[num] and out[den] else None
    runs = {run["run"]: run["cpu_s"] for run in report.get("runs", [])}
    for name, label in RUNS.items():
        out[name] = next((cpu for run, cpu in runs.items() if label in run), None)
    return out


def read_history(path: Path) -> pd.DataFrame:
    """The recorded history (empty if there is no file).

    Parameters
    ----------
    path : Path
        A CSV of :data:`COLUMNS`.

    Returns
    -------
    pandas.DataFrame
        One row per recorded bench, oldest first.
    """
    path = Path(path)
    if not path.exists():
        return pd.DataFrame(columns=list(COLUMNS))
    frame = pd.read_csv(path)
    missing = set(COLUMNS) - set(frame.columns)
    if missing:
        raise UserError(f"{path}: expected the columns {list(COLUMNS)}; missing {sorted(missing)}")
    return frame


def append_history(path: Path, row: dict[str, Any]) -> None:
    """Append `row` to the history at `path` (created with a header if new).

    Parameters
    ----------
    path : Path
        The CSV.
    row : dict
        From :func:`history_row`.

    Returns
    -------
    None
        The file is written.
    """
    frame = pd.concat([read_history(path), pd.DataFrame([row], columns=list(COLUMNS))], ignore_index=True)
    frame.to_csv(path, index=False, float_format="%.6g")


def compare(row: dict[str, Any], history: pd.DataFrame) -> tuple[list[str], list[str]]:
    """Each rate and ratio beside the last recorded one, and the ratios that dropped.

    Parameters
    ----------
    row : dict
        This run, from :func:`history_row`.
    history : pandas.DataFrame
        From :func:`read_history`.

    Returns
    -------
    lines : list of str
        One line per rate, ratio and run present in both (now, then, now / then).
    drops : list of str
        One line per ratio that fell by more than :data:`DROP`.
    """
    if history.empty:
        return ["no recorded bench to compare with"], []
    last = history.iloc[-1]
    lines = [f"against the last recorded bench ({last['commit']}, {last['date']}; {last['machine']}):"]
    drops = []
    for name in (*RATES, *RATIOS, *RUNS):
        now, then = row.get(name), last[name]
        if now is None or pd.isna(then) or not then:
            continue
        change = now / then
        lines.append(f"  {name:<26} {now:>14.4g} {float(then):>14.4g}   x{change:.2f}")
        if name in RATIOS and change < 1.0 - DROP:
            drops.append(f"DROP {name}: {now:.3g} against {float(then):.3g} recorded at {last['commit']}")
    return lines, drops


def current_commit(root: Path | None = None) -> str:
    """The checked-out commit's short hash, or ``unknown`` outside a git work tree.

    Parameters
    ----------
    root : Path, optional
        Where to ask git (default the current directory).

    Returns
    -------
    str
        A short hash, ``+`` appended when tracked files have changes.
    """
    try:
        head = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], cwd=root, capture_output=True, text=True, check=True
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"], cwd=root, capture_output=True, text=True
        ).stdout
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return head + ("+" if dirty.strip() else "")


def plot_history(history: pd.DataFrame, path: Path) -> Path:
    """Draw the ratios of the history against the recorded runs.

    Parameters
    ----------
    history : pandas.DataFrame
        From :func:`read_history`.
    path : Path
        The PNG to write.

    Returns
    -------
    Path
        `path`.
    """
    import matplotlib.pyplot as plt

    fig, (left, right) = plt.subplots(1, 2, figsize=(9.0, 3.2), constrained_layout=True)
    x = range(len(history))
    labels = [f"{c}\n{d}" for c, d in zip(history["commit"], history["date"], strict=True)]
    for name in ("batch_over_floor_1000", "batch_over_floor_10000"):
        left.plot(x, history[name], marker="o", label=name.replace("_", " "))
    left.axhline(0.8, color="0.5", linestyle=":", label="target: within 1.25x of the floor")
    left.set_ylabel("rate / compiled floor's")
    left.set_ylim(0.0, max(1.1, float(history[["batch_over_floor_1000", "batch_over_floor_10000"]].max().max()) * 1.1))
    for name in ("control", "batch_1000", "batch_10000", "floor_10000"):
        right.semilogy(x, history[name], marker="o", label=name.replace("_", " "))
    right.set_ylabel("scenario-steps per CPU s")
    for ax in (left, right):
        ax.set_xticks(list(x), labels, fontsize=7)
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return Path(path)


__all__ = [
    "COLUMNS",
    "DROP",
    "RATES",
    "RATIOS",
    "RUNS",
    "append_history",
    "compare",
    "current_commit",
    "history_row",
    "plot_history",
    "read_history",
]
