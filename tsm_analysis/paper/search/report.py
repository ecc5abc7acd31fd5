"""Writing a joint search's outcome: tables, B's and every claim's best setting as scene files, the report's text.

``OUT/paper-search.csv`` holds every evaluated setting; the smaller tables
(``-best``, ``-claims``, ``-conflicts``, ``-shares``, ``-sobol``,
``-alternatives``) are what the report and the figures read;
``OUT/scenarios/paper-7.x-best[-corrected].toml`` are B's scenes and
``OUT/scenes/paper-7.x-KEY[-corrected].toml`` each claim's best setting,
each with a header saying how it was found and what it makes hold. The
Markdown renderers here (:func:`search_markdown`, :func:`findings_markdown`,
:func:`cost_text`) are the report's search blocks: every number in them comes
from those tables.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import pandas as pd

from tsm_analysis.paper.claims import margin_text, sentence, sentences, table_cell
from tsm_analysis.paper.search.analysis import claim_table
from tsm_analysis.paper.search.space import load_space, setting_scenario
from tsm_analysis.scenario import Scenario, write_scenario

#: Fraction of a range within which a value is said to sit at its edge.
EDGE = 0.02


def _unit(text: str) -> list[float]:
    return [float(u) for u in str(text).split()]


def _scene(example: str, potential: str, unit: str, horizon: float | None, name: str, description: str) -> Scenario:
    space = load_space()
    sc = setting_scenario(example, potential, space.from_unit(example, _unit(unit)), horizon=horizon)
    if sc is None:
        raise ValueError(f"unit: the setting of {name} has no scene")
    return sc.replace(name=name, description=description)


def best_scenario(row: pd.Series, horizon: float | None = None) -> Scenario:
    """The scene of a B row (at the space's reference step and the paper's reading).

    Parameters
    ----------
    row : pandas.Series
        A row of :func:`~tsm_analysis.paper.search.analysis.best_table`.
    horizon : float, optional
        The search's horizon (None: the scenarios' own).

    Returns
    -------
    Scenario
        Assumption set B's scene, named ``paper-7.x-best`` (``-corrected``
        for the corrected potential).
    """
    ex, pot = str(row["example"]), str(row["potential"])
    name = f"paper-{ex}-best" + ("" if pot == "paper" else "-corrected")
    return _scene(
        ex,
        pot,
        row["unit"],
        horizon,
        name,
        f"Assumption set B of section {ex} ({pot} potential): the joint search's best setting",
    )


def claim_scenario(row: pd.Series, horizon: float | None = None) -> Scenario:
    """The scene of a claim's best setting.

    Parameters
    ----------
    row : pandas.Series
        A claim row of :func:`~tsm_analysis.paper.search.analysis.claim_table`.
    horizon : float, optional
        The search's horizon.

    Returns
    -------
    Scenario
        Named after its file.
    """
    ex, pot = str(row["example"]), str(row["potential"])
    return _scene(
        ex,
        pot,
        row["best_unit"],
        horizon,
        str(row["file"]).removesuffix(".toml"),
        f"Section {ex} ({pot} potential): the joint search's largest margin for '{row['claim']} {row['paper']}'",
    )


def _values(row: pd.Series, example: str) -> str:
    space = load_space()
    setting = space.from_unit(example, _unit(row["unit"] if "unit" in row.index else row["best_unit"]))
    return ", ".join(f"{k} = {v}" for k, v in setting.items())


def _margins(row: pd.Series, example: str, what: str = "margin") -> str:
    return "; ".join(
        f"{s.key} {margin_text(float(row[f'{s.key}: {what}']), s.unit)} ({row[f'{s.key}: holds']})"
        for s in sentences(example)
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
        Lines: what the file is, how it was found, what it makes hold, robustly.
    """
    cfg = outcome.config
    ex = str(row["example"])
    d = len(load_space().of(ex))
    n = cfg.base_samples(d)
    steps = ", ".join(f"{h:g}" for h in load_space().h_values)
    where = f"the {row['B_stage']} setting {row['B_index']}" + (f" of run {row['B_job']}" if row["B_job"] else "")
    return "\n".join(
        [
            f"Assumption set B of section {ex} ({row['potential']} potential).",
            "Found by `tsm-analysis sweep paper-search`: among the settings that are the example (every scene "
            "holds), the one holding the most claims robustly, then the largest smallest relative margin; of "
            f"{row['evaluated']} settings (a Saltelli design of {n * (d + 2)}, n = {n}, seed {cfg.seed}, then "
            f"differential evolution, {cfg.restarts} runs per target of {cfg.population} x {cfg.generations} "
            f"generations); B is {where}.",
            f"Every margin is the smallest over the steps h = {steps} (this file runs at the reference step).",
            f"Claims holding: {row['B_claims'] or 'none'} (A: {row['A_claims'] or 'none'}).",
            f"Margins: {_margins(row, ex)}.",
            f"Open values: {_values(row, ex)}.",
            "Everything else is the built-in paper scenario's (the values the paper states).",
        ]
    )


def claim_header(row: pd.Series, table: pd.DataFrame, config: Any) -> str:
    """The comment header of a claim's best-setting file.

    Parameters
    ----------
    row : pandas.Series
        The claim's row of the claim table.
    table : pandas.DataFrame
        The search's rows (for the setting's margins at each step).
    config : SearchConfig
        The search.

    Returns
    -------
    str
        Lines: the claim, its margin at each step, the scenes, where it was found.
    """
    ex, pot, key = str(row["example"]), str(row["potential"]), str(row["key"])
    s = sentence(ex, key)
    hit = table[
        (table["example"].astype(str) == ex)
        & (table["potential"] == pot)
        & (table["stage"] == row["best_stage"])
        & (table["job"].fillna("") == (row["best_job"] if isinstance(row["best_job"], str) else ""))
        & (table["index"] == row["best_index"])
    ].iloc[0]
    steps = "; ".join(
        f"h = {h:g}: {margin_text(float(hit[f'{key}: margin h={h:g}']), s.unit)}" for h in load_space().h_values
    )
    job = row["best_job"] if isinstance(row["best_job"], str) and row["best_job"] else ""
    scenes = "; ".join(f"{x.key} {margin_text(float(hit[x.key + ': margin']), x.unit)}" for x in sentences(ex, "scene"))
    return "\n".join(
        [
            f"Section {ex} ({pot} potential): the joint search's largest margin for '{s.claim} {s.paper}'.",
            f"Robust margin {margin_text(float(row['best_margin']), s.unit)} ({row['verdict']}; resolution "
            f"{s.resolution:g}), the smallest over the steps: {steps}.",
            f"Scenes: {scenes}.",
            f"Found in the {row['best_stage']} stage{', run ' + job if job else ''}, setting {row['best_index']}, "
            f"of {row['tried']} settings evaluated by `tsm-analysis sweep paper-search`.",
            f"All margins: {_margins(hit, ex)}.",
            f"Open values: {_values(hit, ex)}.",
            "Everything else is the built-in paper scenario's. Run it at each step of the space to check the margin.",
        ]
    )


def _pot(p: str) -> str:
    return "paper" if p == "paper" else "corrected"


def _held_text(keys: str, row: pd.Series, example: str) -> str:
    if not isinstance(keys, str) or not keys:
        return "none"
    out = []
    for k in keys.split():
        s = sentence(example, k)
        out.append(f"{k} {margin_text(float(row[f'{k}: margin']), s.unit)}")
    return ", ".join(out)


def _fmt(v: Any) -> str:
    if isinstance(v, bool | str):
        return str(v)
    if isinstance(v, float) and math.isnan(v):
        return "-"
    return f"{v:.4g}"


def search_markdown(
    best: pd.DataFrame,
    claims: pd.DataFrame,
    conflicts: pd.DataFrame,
    alternatives: pd.DataFrame,
    sobol: pd.DataFrame,
    top: int = 3,
) -> str:
    """The report's tables of a search: B beside A, best margins, conflicts, alternatives, drivers, B's values.

    Parameters
    ----------
    best, claims, conflicts, alternatives, sobol : pandas.DataFrame
        The committed tables.
    top : int
        Parameters listed per sentence, by total index.

    Returns
    -------
    str
        Markdown tables, ending in a newline.
    """
    out = [
        "| example | potential | settings evaluated | outside the space | that are the example | A is the example "
        "| A holds | B holds (robust margins) | B's smallest relative margin | B is |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for _, r in best.iterrows():
        ex = str(r["example"])
        where = f"{r['B_stage']} {int(r['B_index'])}" + (
            f" of {r['B_job']}" if isinstance(r["B_job"], str) and r["B_job"] else ""
        )
        out.append(
            f"| {ex} | {r['potential']} | {int(r['evaluated']):,} | {int(r['infeasible']):,} "
            f"| {int(r['scene_settings']):,} | {'yes' if r['A_scene_ok'] else 'no'} "
            f"| {r['A_claims'] if isinstance(r['A_claims'], str) and r['A_claims'] else 'none'} "
            f"| {_held_text(r['B_claims'], r, ex) if r['B_scene_ok'] else 'no setting is the example'} "
            f"| {float(r['B_smallest']):+.3g} | {where} |"
        )
    out += [
        "",
        "| example | sentence | paper | potential | settings tried | that are the example | hold | at the edge "
        "| largest margin (the example) | verdict | largest margin (anywhere) | B's margin | setting file |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for _, r in claims.iterrows():
        ex = str(r["example"])
        unit = r["unit"] if isinstance(r["unit"], str) else ""
        b = best[(best["example"].astype(str) == ex) & (best["potential"] == r["potential"])]
        bm = margin_text(float(b.iloc[0][f"{r['key']}: margin"]), unit) if len(b) else "-"
        f = r["file"] if isinstance(r["file"], str) and r["file"] else "-"
        out.append(
            f"| {ex} | {table_cell(r['key'])} | {r['paper']} | {r['potential']} | {int(r['tried']):,} "
            f"| {int(r['scene_settings']):,} | {int(r['holds']):,} | {int(r['edge']):,} "
            f"| {margin_text(float(r['best_margin']), unit)} | {r['verdict']} "
            f"| {margin_text(float(r['any_margin']), unit)} | {bm} | {f} |"
        )
    out += ["", "| example | potential | pairs of claims no setting found holding together |", "|---|---|---|"]
    for (ex, pot), part in conflicts.groupby(["example", "potential"], sort=True):
        pairs = [f"{a} + {b}" for a, b, c in zip(part["first"], part["second"], part["conflict"], strict=True) if c]
        out.append(f"| {ex} | {pot} | {', '.join(pairs) if pairs else 'none'} |")
    out += [
        "",
        "| example | potential | setting | sentence | tracking after capture (the paper) | stopping at capture |",
        "|---|---|---|---|---|---|",
    ]
    changed = alternatives[alternatives["changed"].astype(bool)] if not alternatives.empty else alternatives
    for _, r in changed.iterrows():
        s = sentence(str(r["example"]), str(r["key"]))
        out.append(
            f"| {r['example']} | {r['potential']} | {r['setting']} | {table_cell(r['key'])} "
            f"| {margin_text(float(r['margin']), s.unit)} ({r['holds']}) "
            f"| {margin_text(float(r['alt_margin']), s.unit)} ({r['alt_holds']}) |"
        )
    if changed.empty:
        out.append("| - | - | - | - | no verdict changes | - |")
    out += [
        "",
        "| example | sentence | potential | largest total Sobol' indices (95 % interval) |",
        "|---|---|---|---|",
    ]
    for (ex, claim, pot), part in sobol.groupby(["example", "claim", "potential"], sort=False):
        ranked = part.sort_values("ST", ascending=False, kind="stable").head(top)
        cells = ", ".join(
            f"{r['parameter']} {r['ST']:.2f} ({r['ST_low']:.2f}-{r['ST_high']:.2f})" for _, r in ranked.iterrows()
        )
        rows = int(part["rows"].iloc[0])
        out.append(
            f"| {ex} | {table_cell(claim)} | {pot} | "
            f"{cells if ranked['ST'].notna().any() else 'no variance'} ({rows} base rows) |"
        )
    space = load_space()
    for ex in sorted(set(best["example"].astype(str))):
        part = best[best["example"].astype(str) == ex]
        pots = list(part["potential"])
        out += [
            "",
            f"| {ex}: parameter | status | A | " + " | ".join(f"B ({p})" for p in pots) + " |",
            "|---|---|---|" + "---|" * len(pots),
        ]
        for p in space.of(ex):
            cells = []
            for _, b in part.iterrows():
                v = b[f"p:{p.name}"]
                setting = space.from_unit(ex, _unit(b["unit"]))
                edge = p.at_edge(v, EDGE) if not p.upto else ("high" if p.to_unit(v, setting) >= 1 - EDGE else "")
                cells.append(_fmt(v) + (f" ({edge} end)" if edge else ""))
            out.append(f"| {p.name} | {p.status} | {_fmt(p.A)} | {' | '.join(cells)} |")
    return "\n".join(out) + "\n"


def _evals(info: dict, evaluated: int) -> str:
    cfg = info["config"]
    runs = "run" if cfg["restarts"] == 1 else "runs"
    starts = "the design's best" + (" and seeded Latin hypercubes" if cfg["restarts"] > 1 else "")
    return (
        f"{evaluated:,} settings (a Saltelli design, then differential evolution: {cfg['restarts']} {runs} per "
        f"target of a population of {cfg['population']} for {cfg['generations']} generations, started from "
        f"{starts}), each at {len(info['steps'])} steps"
    )


def findings_markdown(best: pd.DataFrame, claims: pd.DataFrame, conflicts: pd.DataFrame, info: dict) -> str:
    """What the search says, per example and potential, in words whose numbers come from the tables.

    Parameters
    ----------
    best, claims, conflicts : pandas.DataFrame
        The committed tables.
    info : dict
        ``paper-search.json``.

    Returns
    -------
    str
        A bullet list, ending in a newline: per example and potential, the
        claims B holds together with their margins, each claim found (with its
        margin and file) or not found (in how many evaluations of what),
        and the conflicts.
    """
    lines = []
    for _, b in best.iterrows():
        ex, pot = str(b["example"]), str(b["potential"])
        part = claims[(claims["example"].astype(str) == ex) & (claims["potential"] == pot)]
        head = f"* **{ex}, {pot} potential.** "
        if not b["B_scene_ok"]:
            head += "No setting found is the example (every scene holding). "
        else:
            head += (
                f"B holds {int(b['B_held'])} of {len(sentences(ex, 'claim'))} claims together, robustly: "
                f"{_held_text(b['B_claims'], b, ex)}. "
            )
        found, missing, edge = [], [], []
        for _, c in part[part["kind"] == "claim"].iterrows():
            unit = c["unit"] if isinstance(c["unit"], str) else ""
            m = margin_text(float(c["best_margin"]), unit)
            if c["verdict"] == "found":
                found.append(f"{c['key']} ({m}, `{c['file']}`)")
            elif c["verdict"] == "at the edge":
                edge.append(f"{c['key']} ({m}, within its resolution: at the edge)")
            else:
                missing.append(
                    f"{c['key']} (largest margin {m} in {int(c['scene_settings']):,} settings that are the example"
                    f"; {margin_text(float(c['any_margin']), unit)} anywhere in the space)"
                )
        if found:
            head += "Found, each alone: " + ", ".join(found) + ". "
        if edge:
            head += "At the edge: " + ", ".join(edge) + ". "
        if missing:
            head += f"Not found in {_evals(info, int(b['evaluated']))}: " + ", ".join(missing) + ". "
        pairs = conflicts[
            (conflicts["example"].astype(str) == ex)
            & (conflicts["potential"] == pot)
            & conflicts["conflict"].astype(bool)
        ]
        if len(pairs):
            head += "No setting found holds together: " + ", ".join(
                f"{a} and {c}" for a, c in zip(pairs["first"], pairs["second"], strict=True)
            )
            head += "."
        lines.append(head.rstrip())
    return "\n".join(lines) + "\n"


def cost_text(info: dict) -> str:
    """The README's sentence on what the search costs, from its committed JSON.

    Parameters
    ----------
    info : dict
        ``paper-search.json`` with its ``full_run`` and ``quick_run`` records:
        each a ``command``, its ``wall_s``, ``cpu_user_s`` and the
        ``conditions`` it ran under; the full run also each stage's wall
        time (``stages_wall_s``: ``design``, ``evolve``, ``alternatives``)
        and the largest resident memory of a process (``peak_rss_gb``).

    Returns
    -------
    str
        One paragraph, ending in a newline.
    """
    full, quick = info["full_run"], info["quick_run"]
    stages = full["stages_wall_s"]
    return (
        f"The full search (`{full['command']}`: {info['evaluated']:,} settings, each at {len(info['steps'])} steps, "
        f"3 examples x 2 potentials) took {full['wall_s'] / 60:.1f} min of wall time and "
        f"{full['cpu_user_s'] / 60:.1f} CPU min on this 2-core machine, {full['conditions']} "
        f"({stages['design'] / 60:.1f} min the design, {stages['evolve'] / 60:.1f} min the optimisations, "
        f"{stages['alternatives'] / 60:.1f} min the alternatives), a worker holding at most "
        f"{full['peak_rss_gb']:.2f} GB; `{quick['command']}` took {quick['wall_s']:.0f} s of wall time and "
        f"{quick['cpu_user_s']:.0f} CPU s ({quick['conditions']}).\n"
    )


def write_outcome(outcome: Any, out: Path) -> list[Path]:
    """Write a search's tables, B's and each claim's scene files, and figures.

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

    from tsm_analysis.plotting.search import sobol_figure

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    tables = {
        "paper-search.csv": outcome.table,
        "paper-search-best.csv": outcome.best,
        "paper-search-claims.csv": outcome.claims,
        "paper-search-conflicts.csv": outcome.conflicts,
        "paper-search-shares.csv": outcome.shares,
        "paper-search-sobol.csv": outcome.sobol,
        "paper-search-alternatives.csv": outcome.alternatives,
    }
    for name, frame in tables.items():
        frame.to_csv(out / name, index=False)
        paths.append(out / name)
    space = load_space()
    info = {
        "seconds": round(outcome.seconds, 1),
        "stages_s": {name: round(t, 1) for name, t in outcome.stage_seconds.items()},
        "evaluated": int((outcome.table["stage"] != "alternative").sum()),
        "alternatives": int((outcome.table["stage"] == "alternative").sum()),
        "infeasible": int((~outcome.table["feasible"].astype(bool)).sum()),
        "steps": list(space.h_values),
        "config": {k: (list(v) if isinstance(v, tuple) else v) for k, v in vars(outcome.config).items()},
    }
    (out / "paper-search.json").write_text(json.dumps(info, indent=2) + "\n")
    paths.append(out / "paper-search.json")
    (out / "paper-search.md").write_text(
        search_markdown(outcome.best, outcome.claims, outcome.conflicts, outcome.alternatives, outcome.sobol)
        + "\n"
        + findings_markdown(outcome.best, outcome.claims, outcome.conflicts, info)
    )
    paths.append(out / "paper-search.md")
    horizon = outcome.config.horizon
    for _, row in outcome.best.iterrows():
        sc = best_scenario(row, horizon)
        paths.append(write_scenario(sc, out / "scenarios" / f"{sc.name}.toml", best_header(row, outcome)))
    claims = claim_table(outcome.table)
    for _, row in claims[claims["kind"] == "claim"].iterrows():
        sc = claim_scenario(row, horizon)
        paths.append(write_scenario(sc, out / "scenes" / row["file"], claim_header(row, outcome.table, outcome.config)))
    for ex in sorted(set(outcome.sobol["example"].astype(str))) if not outcome.sobol.empty else []:
        pot = outcome.config.potentials[0]
        if ((outcome.sobol["example"].astype(str) == ex) & (outcome.sobol["potential"] == pot)).any():
            fig = sobol_figure(outcome.sobol, ex, pot)
            paths.append(out / f"search-sobol-{ex}.png")
            fig.savefig(paths[-1], dpi=120, bbox_inches="tight")
            plt.close(fig)
    return paths


__all__ = [
    "EDGE",
    "best_header",
    "best_scenario",
    "claim_header",
    "claim_scenario",
    "cost_text",
    "findings_markdown",
    "search_markdown",
    "write_outcome",
]
