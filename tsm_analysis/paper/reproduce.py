"""Reproduce the paper's section 7: runs, figures, claims table, per-run data.

``tsm-analysis reproduce [--out DIR] [--quick] [--animate]`` runs the three
built-in scenarios ``paper-7.1``, ``paper-7.2``, ``paper-7.3`` with the
paper's potential and again with the corrected one, plus the small extra runs
behind the 7.1 gain remark and the flaw figures, and writes to DIR:

* ``figure2-*``, ``figure3-*``, ``figure4-*`` .. ``figure6-*``: the paper's
  figures (PNG and PDF) for each potential; ``controls-*``: a control plot
  per example and potential; ``flaw-*``: one figure per flaw the paper does not name;
* ``claims.md``, ``claims.json``: the claims table (:mod:`tsm_analysis.paper.claims`);
* ``runs/<example>-<potential>-metrics.csv`` and ``-timeseries.csv.gz``;
* ``animation-paper-7.3.gif`` with ``--animate``;
* ``reproduce.json``: the run's own record (its size as ``mode``, engine, files written, seconds in all and per stage).

The quick size (:data:`~tsm_analysis.paper.examples.QUICK`) steps at ``h = 2e-3`` over an 8 s horizon and runs the
flaw studies at fewer settings; the full run uses the scenarios' own
``h = 1e-3`` and 10 s.
"""

from __future__ import annotations

import dataclasses
import gzip
import io
import json
import math
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from tsm_analysis.engines import run_scenarios
from tsm_analysis.paper.claims import (
    EXAMPLES,
    NOT_IN_IDEAL,
    POTENTIAL_KINDS,
    VERDICTS,
    ClaimRow,
    claims_markdown,
    claims_records,
    earlier_method_claim,
    example_claims,
    gain_claim,
    robust_rows,
    untestable_rows,
    with_best,
    with_ideal,
)
from tsm_analysis.paper.examples import FULL, RunSize, example_scenario, flaw_scenarios, gain_scenarios
from tsm_analysis.paper.search.analysis import committed_table, found_text, share_text
from tsm_analysis.paper.search.space import load_space
from tsm_analysis.results import SimulationResult
from tsm_analysis.scenario import Scenario
from tsm_analysis.scenario.edit import with_settings


def _run(scenarios: list[Scenario], engine: str) -> list[SimulationResult]:
    return run_scenarios(scenarios, engine) if scenarios else []


def run_examples(
    size: RunSize = FULL, engine: str = "batch", simulation: str = "sampled", setting: str = "A", surface: str = "tsm"
) -> dict[tuple[str, str], SimulationResult]:
    """Simulate every example with both potentials.

    Parameters
    ----------
    size : RunSize
        Full or quick settings.
    engine : {'batch', 'control'}
        Simulation engine of the sampled runs.
    simulation : {'sampled', 'ideal'}
        The sampled-data loop or the ideal continuous-time one.
    setting : {'A', 'B'}
        Assumption set A or the joint search's B.
    surface : str
        The controller's sliding surface (the paper's ``tsm``; claim 7.4 runs
        ``cartesian-tsm``).

    Returns
    -------
    dict
        ``(example, potential)`` -> result.
    """
    keys = [(ex, pot) for ex in EXAMPLES for pot in POTENTIAL_KINDS]
    scenes = [example_scenario(ex, pot, size, simulation, setting) for ex, pot in keys]

    # The examples are the paper's surface; another replaces it.
    def on_surface(sc: Scenario) -> Scenario:
        return sc.replace(controller=dataclasses.replace(sc.controller, surface=surface))

    scenes = [sc if sc.controller.surface == surface else on_surface(sc) for sc in scenes]
    results = _run(scenes, engine)
    return dict(zip(keys, results, strict=True))


def run_at_steps(
    size: RunSize = FULL, engine: str = "batch", setting: str = "A"
) -> dict[tuple[str, str], list[SimulationResult]]:
    """Every example with both potentials at every step of the plausible space (sampled loop).

    Parameters
    ----------
    size : RunSize
        Full or quick settings (its horizon).
    engine : {'batch', 'control'}
        Simulation engine.
    setting : {'A', 'B'}
        Assumption set A or the joint search's B.

    Returns
    -------
    dict
        ``(example, potential)`` -> one result per step of ``space.h_values``, in order.
    """
    steps = load_space().h_values
    keys = [(ex, pot) for ex in EXAMPLES for pot in POTENTIAL_KINDS]
    scenes = [
        with_settings(example_scenario(ex, pot, size, "sampled", setting), h=h) for ex, pot in keys for h in steps
    ]
    results = _run(scenes, engine)
    return {key: results[i * len(steps) : (i + 1) * len(steps)] for i, key in enumerate(keys)}


def _measured(example: str, run, potential: str, label: str) -> list[ClaimRow]:
    # One run's rows, or a setting's runs at every step judged robustly (the space's reference step shown).
    if isinstance(run, SimulationResult):
        return example_claims(example, run, potential, label)
    steps = [r.scenario.simulation.h for r in run]
    ref = load_space().h_reference
    return robust_rows(
        [example_claims(example, r, potential, label) for r in run], steps.index(ref) if ref in steps else 0
    )


def run_gain_study(
    size: RunSize = FULL, engine: str = "batch", simulation: str = "sampled"
) -> dict[str, dict[float, list[bool]]]:
    """Run the 7.1 gain remark: which initial speeds stay collision-free at each K.

    Parameters
    ----------
    size : RunSize
        Full or quick settings.
    engine : {'batch', 'control'}
        Simulation engine of the sampled runs.
    simulation : {'sampled', 'ideal'}
        The sampled-data loop or the ideal continuous-time one.

    Returns
    -------
    dict
        Potential -> K -> one flag per speed multiple (True: no collision).
    """
    cases = gain_scenarios(size, simulation)
    results = _run([c[3] for c in cases], engine)
    out: dict[str, dict[float, list[bool]]] = {pot: {K: [] for K in size.gains} for pot in POTENTIAL_KINDS}
    for (pot, K, _v, _sc), res in zip(cases, results, strict=True):
        out[pot][K].append(all(m["status"] != "collision" for m in res.metrics.values()))
    return out


def claim_rows(
    results: dict[tuple[str, str], SimulationResult | list[SimulationResult]],
    gain_outcomes: dict[str, dict[float, list[bool]]],
    size: RunSize = FULL,
    ideal: dict[tuple[str, str], SimulationResult] | None = None,
    ideal_gains: dict[str, dict[float, list[bool]]] | None = None,
    best: dict[tuple[str, str], SimulationResult | list[SimulationResult]] | None = None,
    shares: pd.DataFrame | None = None,
    earlier: dict[tuple[str, str], SimulationResult] | None = None,
    claims: pd.DataFrame | None = None,
) -> list[ClaimRow]:
    """The whole claims table: examples by potential, the gain remark, the untestable claims.

    Parameters
    ----------
    results : dict
        From :func:`run_examples` (one run per example and potential), or
        :func:`run_at_steps` (its runs at every step: judged robustly, the
        smallest margin over the steps, the reference step's values shown).
    gain_outcomes : dict
        From :func:`run_gain_study`.
    size : RunSize
        The size the runs used (labels the assumption set).
    ideal, ideal_gains : dict, optional
        The same runs in the ideal engine; their verdicts fill each row's
        ``ideal_*`` fields.
    best : dict, optional
        The examples under assumption set B (as `results`); their verdicts
        fill the ``best_*`` fields.
    shares : pandas.DataFrame, optional
        The joint search's share table; fills ``share``.
    earlier : dict, optional
        The examples with ``surface = 'cartesian-tsm'`` (:func:`run_examples`):
        claim 7.4's row against the reconstruction of the earlier method
        (``n/a`` without).
    claims : pandas.DataFrame, optional
        The joint search's claim table; fills ``found``.

    Returns
    -------
    list of ClaimRow
        Ordered by example, then potential.
    """

    def table(runs, gains, cartesian, why) -> list[ClaimRow]:
        rows: list[ClaimRow] = []
        for ex in EXAMPLES:
            for pot in POTENTIAL_KINDS:
                rows += _measured(ex, runs[(ex, pot)], pot, size.assumptions)
                if ex == "7.1":
                    rows.append(gain_claim(gains[pot], size.speeds, pot, size.assumptions))
        for pot in POTENTIAL_KINDS:
            tsm = {ex: _reference(runs[(ex, pot)]) for ex in EXAMPLES}
            cart = None if cartesian is None else {ex: cartesian[(ex, pot)] for ex in EXAMPLES}
            rows.append(earlier_method_claim(tsm, cart, pot, size.assumptions, why))
        return rows + untestable_rows(size.assumptions)

    rows = table(results, gain_outcomes, earlier, "not run")
    if ideal is not None:
        twins = table(ideal, ideal_gains, None, NOT_IN_IDEAL)
        rows = [with_ideal(row, twin) for row, twin in zip(rows, twins, strict=True)]
    if best is not None:
        twins = {}
        for ex in EXAMPLES:
            for pot in POTENTIAL_KINDS:
                for r in _measured(ex, best[(ex, pot)], pot, "B"):
                    twins[(ex, pot, r.claim, r.signal)] = r
        rows = [
            with_best(r, twins[key], share_text(shares, r), found_text(claims, r))
            if (key := (r.example, r.potential, r.claim, r.signal)) in twins
            else r
            for r in rows
        ]
    return rows


def _reference(run) -> SimulationResult:
    # A setting's run at the space's reference step (the run itself when there is one).
    if isinstance(run, SimulationResult):
        return run
    ref = load_space().h_reference
    return next((r for r in run if r.scenario.simulation.h == ref), run[0])


def compute_claims(size: RunSize = FULL, engine: str = "batch") -> list[ClaimRow]:
    """Run what the claims table needs and return its rows.

    Parameters
    ----------
    size : RunSize
        Full or quick settings.
    engine : {'batch', 'control'}
        Simulation engine.

    Returns
    -------
    list of ClaimRow
        The table :func:`reproduce` writes to ``claims.md``: sampled (at
        every step of the space at the full size, judged robustly) and ideal
        under A, sampled under B (likewise), the committed search's shares
        and best margins, and claim 7.4 against the Cartesian reconstruction
        (sampled, under A).
    """
    sampled = run_at_steps(size, engine) if size.robust else run_examples(size, engine)
    best = run_at_steps(size, engine, "B") if size.robust else run_examples(size, engine, setting="B")
    return claim_rows(
        sampled,
        run_gain_study(size, engine),
        size,
        run_examples(size, engine, "ideal"),
        run_gain_study(size, engine, "ideal"),
        best,
        committed_table("shares"),
        run_examples(size, engine, surface="cartesian-tsm"),
        committed_table("claims"),
    )


def write_run_data(result: SimulationResult, stem: Path) -> list[Path]:
    """Write a run's metrics (CSV) and time series (gzipped CSV).

    Parameters
    ----------
    result : SimulationResult
        The run.
    stem : Path
        Path prefix, e.g. ``out/runs/7.1-paper``.

    Returns
    -------
    list of Path
        The two files.
    """
    stem.parent.mkdir(parents=True, exist_ok=True)
    metrics = stem.with_name(f"{stem.name}-metrics.csv")
    series = stem.with_name(f"{stem.name}-timeseries.csv.gz")
    result.metrics_frame().to_csv(metrics)
    frame = result.to_pandas(index="time")
    # numpy's formatting and the fastest gzip level: pandas' float_format and gzip's level 9 took four
    # times as long for a file 12 % smaller; mtime 0 keeps the bytes the same from run to run.
    with gzip.GzipFile(series, "wb", compresslevel=1, mtime=0) as raw, io.TextIOWrapper(raw, newline="") as text:
        text.write(",".join(["time", *frame.columns]) + "\n")
        np.savetxt(text, np.column_stack([frame.index.to_numpy(), frame.to_numpy()]), fmt="%.9g", delimiter=",")
    return [metrics, series]


FIGURE_NUMBER = {"7.1": "figure2", "7.2": "figure3"}
TITLES = {
    "7.1": "Fig. 2: boundary avoidance",
    "7.2": "Fig. 3: stationary obstacle",
    "mobile": "Fig. 4: round the mobile obstacle",
    "stationary": "Fig. 5: the stationary obstacle",
    "final": "Fig. 6: final convergence",
}


def example_figures(
    results: dict[tuple[str, str], SimulationResult],
    out: Path,
    ideal: dict[tuple[str, str], SimulationResult] | None = None,
    setting: str = "A",
) -> list[Path]:
    """Figures 2-6 and the control plots, for each potential.

    Parameters
    ----------
    results : dict
        From :func:`run_examples` (the sampled runs).
    out : Path
        Output folder.
    ideal : dict, optional
        The same runs in the ideal engine. When given, ``controls-<tag>`` is
        the ideal run's controls (the continuous-time signals the paper
        plots) and ``controls-<tag>-sampled`` the sampled run's.
    setting : {'A', 'B'}
        Which assumption set the runs are; B's files are tagged ``best-7.x-<potential>``.

    Returns
    -------
    list of Path
        Files written.
    """
    from tsm_analysis.plotting import control_figure, save_figure, scene_figure, snapshot_times

    paths: list[Path] = []
    for (ex, pot), res in results.items():
        tag = f"paper-{ex}-{pot}" if setting == "A" else f"best-{ex}-{pot}"
        under = "" if setting == "A" else ", B"
        if ex in FIGURE_NUMBER:
            fig = scene_figure(res, title=f"{TITLES[ex]} ({pot} L{under})")
            paths += save_figure(fig, out / f"{FIGURE_NUMBER[ex]}-{tag}")
        else:
            for number, (event, t) in zip((4, 5, 6), snapshot_times(res).items(), strict=True):
                fig = scene_figure(res, t=t, title=f"{TITLES[event]} ({pot} L{under}, t = {t:.2f} s)")
                paths += save_figure(fig, out / f"figure{number}-{tag}")
        if ideal is None:
            fig = control_figure(res, title=f"paper {ex}, {pot} potential{under}: controls")
            paths += save_figure(fig, out / f"controls-{tag}")
            continue
        fig = control_figure(ideal[(ex, pot)], title=f"paper {ex}, {pot} potential: controls (ideal)")
        paths += save_figure(fig, out / f"controls-{tag}")
        fig = control_figure(
            res, title=f"paper {ex}, {pot} potential: controls (sampled, h = {res.scenario.simulation.h:g} s)"
        )
        paths += save_figure(fig, out / f"controls-{tag}-sampled")
    return paths


def flaw_figures(
    results: Mapping[tuple[str, str], SimulationResult],
    flaw_runs: Mapping[str, SimulationResult],
    steps: Sequence[float],
) -> dict:
    """Every flaw figure of :mod:`tsm_analysis.plotting.flaws`, by name.

    Parameters
    ----------
    results : mapping
        ``(example, potential)`` -> result (the reproduction's main runs).
    flaw_runs : mapping
        Name -> result, from :func:`~tsm_analysis.paper.examples.flaw_scenarios`.
    steps : sequence of float
        The step sizes of the ``h-<value>`` runs.

    Returns
    -------
    dict
        Name -> figure.
    """
    from tsm_analysis.plotting import flaws

    units = {1.0: results[("7.2", "paper")], 0.5: flaw_runs["unit-0.5"], 2.0: flaw_runs["unit-2"]}
    return {
        "offset-minimum": flaws.offset_minimum_figure(results[("7.1", "paper")], results[("7.1", "corrected")]),
        "polar-singularity": flaws.polar_singularity_figure(flaw_runs["hold-tiny"], results[("7.2", "corrected")]),
        "no-feedforward": flaws.feedforward_figure(flaw_runs["feedforward-fast"], flaw_runs["no-feedforward-fast"]),
        "length-unit": flaws.length_unit_figure(units),
        "hessian-spikes": flaws.hessian_figure(results[("7.1", "paper")]),
        "sampling": flaws.sampling_figure({h: flaw_runs[f"h-{h:g}"] for h in steps}),
    }


def _final_range(result: SimulationResult, name: str) -> float:
    tr = result.robot(name)
    tail = tr.time >= tr.time[-1] - 1.0
    return float(np.median(tr.r[tail]))


def flaw_numbers(
    results: Mapping[tuple[str, str], SimulationResult],
    flaw_runs: Mapping[str, SimulationResult],
    steps: Sequence[float],
) -> dict:
    """The numbers section 9 of the report quotes, measured in the runs behind the flaw figures.

    Parameters
    ----------
    results : mapping
        ``(example, potential)`` -> the reproduction's main runs.
    flaw_runs : mapping
        Name -> result (:func:`~tsm_analysis.paper.examples.flaw_scenarios`).
    steps : sequence of float
        The steps of the ``h-<value>`` runs.

    Returns
    -------
    dict
        ``{"numbers": [{"flaw", "what", "value", "unit"}, ...]}`` (``paper/figures/flaws.json``).
    """
    from tsm_analysis.paper.examples import FAST_TARGET_OMEGA, TINY_HOLD

    p71, c71 = results[("7.1", "paper")], results[("7.1", "corrected")]
    names = p71.scenario.robot_names
    nums = []

    def add(flaw: int, what: str, value, unit: str = "") -> None:
        nums.append({"flaw": flaw, "what": what, "value": value, "unit": unit})

    add(
        1,
        "7.1, paper potential: each robot's range over its last second (median), R1, R2",
        [_final_range(p71, n) for n in names],
    )
    add(1, "7.1, corrected potential: the same", [_final_range(c71, n) for n in names])
    tiny = flaw_runs["hold-tiny"]
    add(2, "7.2 corrected with the polar law down to r ~ 0: its hold radius", TINY_HOLD)
    add(2, "the smallest range it reaches, R1, R2", [float(np.min(tiny.robot(n).r)) for n in tiny.scenario.robot_names])
    ff, noff = flaw_runs["feedforward-fast"], flaw_runs["no-feedforward-fast"]
    radius = ff.scenario.robots[0].target.radius
    add(3, "7.1 corrected with fast targets: their angular speed", FAST_TARGET_OMEGA, "rad/s")
    add(3, "their acceleration radius x speed^2", radius * FAST_TARGET_OMEGA**2)
    for label, run in (("with", ff), ("without", noff)):
        conv = [run.metrics[n]["convergence_time"] for n in run.scenario.robot_names]
        add(
            3,
            f"convergence times {label} feed-forward, R1, R2",
            [math.nan if c is None else float(c) for c in conv],
            "s",
        )
        add(3, f"largest peak |a| {label} feed-forward", max(float(m["peak_accel"]) for m in run.metrics.values()))
    units = {1.0: results[("7.2", "paper")], 0.5: flaw_runs["unit-0.5"], 2.0: flaw_runs["unit-2"]}
    for s in sorted(units):
        conv = [units[s].metrics[n]["convergence_time"] for n in units[s].scenario.robot_names]
        add(
            4,
            f"7.2 paper in a unit {s:g} times the paper's: the latest convergence",
            max((float(c) for c in conv if c is not None), default=math.nan),
            "s",
        )
    bands, convs = [], []
    for h in steps:
        run = flaw_runs[f"h-{h:g}"]
        tr = run.robot(names[0])
        reach = run.metrics[names[0]]["reaching_time"]
        after = tr.time > (reach if reach is not None else tr.time[-1])
        bands.append(float(np.max(np.abs(tr.S1[after]))) if after.any() else math.nan)
        convs.append(run.metrics[names[0]]["convergence_time"])
    add(6, "7.1 paper, R1: max |S1| in tracking mode at h = " + ", ".join(f"{h:g}" for h in steps), bands)
    add(6, "the 2 K h band at those steps", [2 * p71.scenario.controller.K * h for h in steps])
    known = [float(c) for c in convs if c is not None]
    add(6, "R1's convergence time: its spread over those steps", (max(known) - min(known)) if known else math.nan, "s")
    return {"numbers": nums}


#: The file in which :func:`reproduce` records its own run.
RUN_RECORD = "reproduce.json"


def reproduce(
    out: Path = Path("out"),
    size: RunSize = FULL,
    animate: bool = False,
    engine: str = "batch",
    progress: bool = True,
    log: Callable[[str], None] = print,
) -> list[Path]:
    """Run the reproduction and write every output.

    Parameters
    ----------
    out : Path
        Output folder (created).
    size : RunSize
        :data:`~tsm_analysis.paper.examples.FULL` or :data:`~tsm_analysis.paper.examples.QUICK`.
    animate : bool
        Also write the 7.3 animation (GIF).
    engine : {'batch', 'control'}
        Simulation engine.
    progress : bool
        Show a tqdm progress bar over the stages.
    log : callable
        Where one-line messages go.

    Returns
    -------
    list of Path
        Every file written.
    """
    from tqdm.auto import tqdm

    from tsm_analysis.plotting import save_figure

    start = time.perf_counter()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    state: dict = {}
    paths: list[Path] = []

    def examples() -> None:
        if size.robust:
            state["steps"] = run_at_steps(size, engine)
            state["results"] = {key: _reference(runs) for key, runs in state["steps"].items()}
        else:
            state["results"] = run_examples(size, engine)
            state["steps"] = state["results"]

    def gains() -> None:
        state["gains"] = run_gain_study(size, engine)

    def ideal_examples() -> None:
        state["ideal"] = run_examples(size, engine, "ideal")

    def ideal_gains() -> None:
        state["ideal_gains"] = run_gain_study(size, engine, "ideal")

    def best_examples() -> None:
        if size.robust:
            state["best_steps"] = run_at_steps(size, engine, "B")
            state["best"] = {key: _reference(runs) for key, runs in state["best_steps"].items()}
        else:
            state["best"] = run_examples(size, engine, setting="B")
            state["best_steps"] = state["best"]

    def earlier_examples() -> None:
        state["earlier"] = run_examples(size, engine, surface="cartesian-tsm")

    def flaw_runs() -> None:
        scs = flaw_scenarios(size)
        state["flaws"] = dict(zip(scs, _run(list(scs.values()), engine), strict=True))

    def tables() -> Iterator[list[Path]]:
        rows = claim_rows(
            state["steps"],
            state["gains"],
            size,
            state["ideal"],
            state["ideal_gains"],
            state["best_steps"],
            committed_table("shares"),
            state["earlier"],
            committed_table("claims"),
        )
        md, js = out / "claims.md", out / "claims.json"
        md.write_text(claims_markdown(rows))
        doc = {"mode": size.name, "assumptions": size.assumptions, "engine": engine, "rows": claims_records(rows)}
        js.write_text(json.dumps(doc, indent=2) + "\n")
        yield [md, js]
        for runs, suffix in ((state["results"], ""), (state["ideal"], "-ideal"), (state["best"], "-best")):
            for (ex, pot), res in runs.items():
                yield write_run_data(res, out / "runs" / f"{ex}-{pot}{suffix}")

    def figures() -> Iterator[list[Path]]:
        for key in state["results"]:
            yield example_figures({key: state["results"][key]}, out, {key: state["ideal"][key]})
        for key in state["best"]:
            yield example_figures({key: state["best"][key]}, out, setting="B")

    def draw_flaws() -> Iterator[list[Path]]:
        r, f = state["results"], state["flaws"]
        numbers = out / "flaws.json"
        numbers.write_text(json.dumps(flaw_numbers(r, f, size.steps), indent=2) + "\n")
        yield [numbers]
        for name, fig in flaw_figures(r, f, size.steps).items():
            yield save_figure(fig, out / f"flaw-{name}")

    def animation() -> list[Path]:
        from tsm_analysis.plotting.animation import animate as write_gif

        return [write_gif(state["results"][("7.3", "paper")], out / "animation-paper-7.3.gif")]

    n_runs = len(EXAMPLES) * len(POTENTIAL_KINDS)
    # (label, work, items): a stage yields the files of each item it finishes (None for a run).
    stages = [
        ("examples", examples, 1),
        ("7.1 gain study", gains, 1),
        ("ideal examples", ideal_examples, 1),
        ("ideal 7.1 gain study", ideal_gains, 1),
        ("examples under B", best_examples, 1),
        ("7.4: the Cartesian reconstruction", earlier_examples, 1),
        ("flaw runs", flaw_runs, 1),
        ("claims and run data", tables, 1 + 3 * n_runs),
        ("figures", figures, 2 * n_runs),
        ("flaw figures", draw_flaws, None),
    ]
    if animate:
        stages.append(("animation", animation, 1))
    bar = tqdm(stages, desc=f"reproduce ({size.name})", disable=not progress, unit="stage")
    took: dict[str, float] = {}
    for label, stage, items in bar:
        bar.set_postfix_str(label)
        begun = time.perf_counter()
        # Each stage's own bar under the stages' bar, over what it makes.
        with tqdm(total=items, desc=f"  {label}", disable=not progress, leave=False, position=1) as sub:
            done = stage()
            for written in done if isinstance(done, Iterator) else [done]:
                paths += list(written or [])
                sub.update()
        took[label] = round(time.perf_counter() - begun, 1)
    record = out / RUN_RECORD
    paths.append(record)
    run = {
        "mode": size.name,
        "engine": engine,
        "animate": animate,
        "files": len(paths),
        "seconds": round(time.perf_counter() - start, 1),
        "stages": took,
    }
    record.write_text(json.dumps(run, indent=2) + "\n")
    log(f"wrote {len(paths)} files to {out}")
    return paths


def run_record(out: Path) -> dict:
    """What a reproduction recorded of its own run: its size (``mode``), engine, files written, wall time.

    Parameters
    ----------
    out : Path
        The output folder of :func:`reproduce`.

    Returns
    -------
    dict
        ``mode``, ``engine``, ``animate``, ``files`` (how many were written,
        the record included), ``seconds`` (wall time of :func:`reproduce`) and
        ``stages`` (seconds per stage).
    """
    return json.loads((Path(out) / RUN_RECORD).read_text())


def run_record_markdown(record: dict) -> str:
    """A reproduction's record as a Markdown table: seconds per stage, then the whole run.

    Parameters
    ----------
    record : dict
        From :func:`run_record`.

    Returns
    -------
    str
        The table, ending in a newline.
    """
    lines = ["| stage | wall time (s) |", "|---|---|"]
    lines += [f"| {label} | {seconds:.1f} |" for label, seconds in record["stages"].items()]
    lines.append(
        f"| **all** ({record['mode']} mode, {record['engine']} engine, {record['files']} files) | "
        f"**{record['seconds']:.1f}** |"
    )
    return "\n".join(lines) + "\n"


def summary(out: Path) -> str:
    """A short text summary of a reproduction's claims (for the command line).

    Parameters
    ----------
    out : Path
        The output folder of :func:`reproduce`.

    Returns
    -------
    str
        Counts of verdicts by potential: sampled and (when run) ideal under
        assumption set A, then sampled under B.
    """
    doc = json.loads((Path(out) / "claims.json").read_text())
    lines = []
    for key, label in (("holds", "sampled"), ("ideal_holds", "ideal"), ("best_holds", "B, sampled")):
        for pot in (*POTENTIAL_KINDS, "both"):
            verdicts = [r.get(key, "") for r in doc["rows"] if r["potential"] == pot]
            counts = {v: verdicts.count(v) for v in VERDICTS if v in verdicts}
            if counts:
                lines.append(f"{pot} ({label}): " + ", ".join(f"{k} {n}" for k, n in counts.items()))
    return "\n".join(lines)


__all__ = [
    "RUN_RECORD",
    "claim_rows",
    "compute_claims",
    "example_figures",
    "flaw_figures",
    "flaw_numbers",
    "reproduce",
    "run_examples",
    "run_record",
    "run_record_markdown",
    "run_at_steps",
    "run_gain_study",
    "summary",
    "write_run_data",
]
