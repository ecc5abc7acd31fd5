"""Writing a joint search's outcome: tables, assumption set B as scenario files, figures.

``OUT/paper-search.csv`` holds every evaluated setting; the smaller tables
(``-best``, ``-shares``, ``-sobol``, ``-maps``) are what the report and the
figures read; ``OUT/scenarios/paper-7.x-best[-corrected].toml`` are B's
scenes with a header saying how they were found.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import pandas as pd

from tsm_analysis.paper.claims import table_cell
from tsm_analysis.paper.search_analysis import claim_keys, evidence_table
from tsm_analysis.paper.search_maps import map_axes
from tsm_analysis.paper.space import load_space, setting_scenario
from tsm_analysis.scenario import Scenario, write_scenario

#: Columns of the committed map table.
MAP_COLUMNS = ("example", "potential", "index", "feasible", "map", "map_x", "map_y", "held", "score")


def best_scenario(row: pd.Series) -> Scenario:
    """The scene of a best row (at the scenarios' own horizon).

    Parameters
    ----------
    row : pandas.Series
        A row of :func:`summary_frame`.

    Returns
    -------
    Scenario
        Assumption set B's scene, named ``paper-7.x-best`` (``-corrected``
        for the corrected potential).
    """
    space = load_space()
    ex, pot = str(row["example"]), str(row["potential"])
    setting = space.from_unit(ex, [float(u) for u in str(row["unit"]).split()])
    sc = setting_scenario(ex, pot, setting)
    if sc is None:
        raise ValueError(f"row: B of {ex} ({pot}) has no scene")
    name = f"paper-{ex}-best" + ("" if pot == "paper" else "-corrected")
    return sc.replace(
        name=name, description=f"Assumption set B of section {ex} ({pot} potential): the joint search's best setting"
    )


def best_header(row: pd.Series, outcome: Any) -> str:
    """The comment header of a B scenario file.

    Parameters
    ----------
    row : pandas.Series
        The example's row of ``outcome.best``.
    outcome : SearchOutcome
        The search.

    Returns
    -------
    str
        Lines: what the file is, how it was found, what it makes hold.
    """
    cfg = outcome.config
    d = len(load_space().of(str(row["example"])))
    n = cfg.base_samples(d)
    names = [c.removeprefix("p:") for c in row.index if c.startswith("p:") and pd.notna(row[c])]
    values = ", ".join(f"{k} = {row['p:' + k]}" for k in names)
    return "\n".join(
        [
            f"Assumption set B of section {row['example']} ({row['potential']} potential).",
            "Found by `tsm-analysis sweep paper-search`: a Saltelli design of "
            f"{n * (d + 2)} settings (n = {n}, scrambled Sobol', seed {cfg.seed}), then differential "
            f"evolution ({cfg.population} x {cfg.generations} generations) on the continuous values; "
            f"B is the {row['B_stage']} setting {row['B_index']}, of {row['evaluated']} evaluated.",
            f"Claims held (partly = 1/2): B {row['B_held']:g}, A {row['A_held']:g}; score {row['B_score']:.4f}.",
            f"Open values: {values}.",
            "Everything else is the built-in paper scenario's (the values the paper states).",
        ]
    )


def _fmt(v: Any) -> str:
    if isinstance(v, bool | str):
        return str(v)
    if isinstance(v, float) and math.isnan(v):
        return "-"
    return f"{v:.4g}"


def search_markdown(best: pd.DataFrame, evidence: pd.DataFrame, sobol: pd.DataFrame, top: int = 3) -> str:
    """The report's summary of a search: B against A, the evidence per claim, what drives each claim, B's values.

    Parameters
    ----------
    best : pandas.DataFrame
        The ``best`` table.
    evidence : pandas.DataFrame
        The ``evidence`` table.
    sobol : pandas.DataFrame
        The ``sobol`` table.
    top : int
        Parameters listed per claim, by total index.

    Returns
    -------
    str
        Markdown: four tables, ending in a newline.
    """
    out = [
        "| example | potential | claims held under A | under B | settings evaluated | infeasible | B is |",
        "|---|---|---|---|---|---|---|",
    ]
    for _, r in best.iterrows():
        out.append(
            f"| {r['example']} | {r['potential']} | {r['A_held']:g} | {r['B_held']:g} | {int(r['evaluated']):,} "
            f"| {int(r['infeasible'])} | {r['B_stage']} setting {int(r['B_index'])} |"
        )
    out += [
        "",
        "| example | claim | paper | potential | settings tried | holds | partly | closest value found |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for _, r in evidence.iterrows():
        out.append(
            f"| {r['example']} | {table_cell(r['claim'])} | {r['paper']} | {r['potential']} | {int(r['tried']):,} "
            f"| {int(r['yes']):,} | {int(r['partly']):,} | {_fmt(float(r['best_value']))} |"
        )
    out += ["", "| example | claim | potential | largest total Sobol' indices (95 % interval) |", "|---|---|---|---|"]
    for (ex, claim, pot), part in sobol.groupby(["example", "claim", "potential"], sort=False):
        ranked = part.sort_values("ST", ascending=False, kind="stable").head(top)
        cells = ", ".join(
            f"{r['parameter']} {r['ST']:.2f} ({r['ST_low']:.2f}-{r['ST_high']:.2f})" for _, r in ranked.iterrows()
        )
        out.append(f"| {ex} | {table_cell(claim)} | {pot} | {cells if ranked['ST'].notna().any() else 'no variance'} |")
    space = load_space()
    for ex in sorted(set(best["example"].astype(str))):
        part = best[best["example"].astype(str) == ex]
        pots = list(part["potential"])
        out += [
            "",
            f"| {ex}: parameter | A | " + " | ".join(f"B ({p})" for p in pots) + " |",
            "|---|---|" + "---|" * len(pots),
        ]
        for p in space.of(ex):
            cells = " | ".join(_fmt(v) for v in part[f"p:{p.name}"])
            out.append(f"| {p.name} | {_fmt(p.A)} | {cells} |")
    return "\n".join(out) + "\n"


def cost_text(info: dict) -> str:
    """The README's sentence on what the search costs, from its committed JSON.

    Parameters
    ----------
    info : dict
        ``paper-search.json`` with its ``full_run`` and ``quick_run`` records:
        each a ``command``, its ``wall_s`` and the ``conditions`` it ran
        under; the full run also its ``cpu_user_s``, each stage's wall
        time (``stages_wall_s``: ``design``, ``refine``, ``maps``) and the
        largest resident memory of a process (``peak_rss_gb``).

    Returns
    -------
    str
        One paragraph, ending in a newline.
    """
    full, quick = info["full_run"], info["quick_run"]
    stages = full["stages_wall_s"]
    return (
        f"The full search (`{full['command']}`: {info['evaluated']:,} settings, 3 examples x 2 potentials) "
        f"took {full['wall_s'] / 60:.1f} min of wall time and {full['cpu_user_s'] / 60:.1f} CPU min on this "
        f"2-core machine, {full['conditions']} ({stages['design'] / 60:.1f} min the design, "
        f"{stages['refine'] / 60:.1f} min the refinement, {stages['maps'] / 60:.1f} min the maps), a worker "
        f"holding at most {full['peak_rss_gb']:.2f} GB; "
        f"`{quick['command']}` took {quick['wall_s']:.0f} s ({quick['conditions']}).\n"
    )


def write_outcome(outcome: Any, out: Path) -> list[Path]:
    """Write a search's tables, B's scenario files and figures.

    Parameters
    ----------
    outcome : SearchOutcome
        The search.
    out : Path
        Output folder (created).

    Returns
    -------
    list of Path
        Every file written.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from tsm_analysis.plotting.search import map_figure, sobol_figure

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    tables = {
        "paper-search.csv": outcome.table,
        "paper-search-best.csv": outcome.best,
        "paper-search-shares.csv": outcome.shares,
        "paper-search-sobol.csv": outcome.sobol,
        "paper-search-evidence.csv": evidence_table(outcome.table),
        "paper-search-maps.csv": outcome.table[outcome.table["stage"] == "map"][
            [*MAP_COLUMNS, *[c for c in outcome.table.columns if c.endswith((": x", ": holds"))]]
        ],
    }
    for name, frame in tables.items():
        frame.to_csv(out / name, index=False)
        paths.append(out / name)
    info = {
        "seconds": round(outcome.seconds, 1),
        "stages_s": {name: round(t, 1) for name, t in outcome.stage_seconds.items()},
        "evaluated": int(len(outcome.table)),
        "infeasible": int((~outcome.table["feasible"]).sum()),
        "config": {k: (list(v) if isinstance(v, tuple) else v) for k, v in vars(outcome.config).items()},
    }
    (out / "paper-search.json").write_text(json.dumps(info, indent=2) + "\n")
    paths.append(out / "paper-search.json")
    (out / "paper-search.md").write_text(
        search_markdown(outcome.best, tables["paper-search-evidence.csv"], outcome.sobol)
    )
    paths.append(out / "paper-search.md")
    for _, row in outcome.best.iterrows():
        sc = best_scenario(row)
        paths.append(write_scenario(sc, out / "scenarios" / f"{sc.name}.toml", best_header(row, outcome)))
    space = load_space()
    for ex in sorted(set(outcome.table["example"])):
        pot = outcome.config.potentials[0]
        b = outcome.best[(outcome.best["example"] == ex) & (outcome.best["potential"] == pot)]
        ax, ay = map_axes(ex, outcome.sobol, space)
        maps = outcome.table[(outcome.table["stage"] == "map") & (outcome.table["map"] == ex)]
        if not maps.empty and not b.empty:
            star = (0.0, float(b[f"p:{ay.names[0]}"].iloc[0])) if ax.shift else None
            if star is None:
                star = (float(b[f"p:{ax.names[0]}"].iloc[0]), float(b[f"p:{ay.names[0]}"].iloc[0]))
            keys = claim_keys(outcome.table, ex)
            fig = map_figure(
                outcome.table,
                ex,
                ax.label,
                ay.label,
                len(keys),
                star,
                log_y=ay.names == ("target_speed",),
                together=tuple(k for k in keys if not k.startswith("controls drop")),
            )
            paths.append(out / f"search-map-{ex}.png")
            fig.savefig(paths[-1], dpi=120, bbox_inches="tight")
            plt.close(fig)
        if not outcome.sobol.empty and ((outcome.sobol["example"] == ex) & (outcome.sobol["potential"] == pot)).any():
            fig = sobol_figure(outcome.sobol, ex, pot)
            paths.append(out / f"search-sobol-{ex}.png")
            fig.savefig(paths[-1], dpi=120, bbox_inches="tight")
            plt.close(fig)
    return paths


__all__ = ["MAP_COLUMNS", "best_header", "best_scenario", "cost_text", "search_markdown", "write_outcome"]
