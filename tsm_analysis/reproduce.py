"""Reproduce the paper's section 7: runs, figures, claims table, per-run data.

``tsm-analysis reproduce [--out DIR] [--quick] [--animate]`` runs the three
built-in scenarios ``paper-7.1``, ``paper-7.2``, ``paper-7.3`` with the
paper's potential and again with the corrected one, plus the small extra runs
behind the 7.1 gain remark and the flaw figures, and writes to DIR:

* ``figure2-*``, ``figure3-*``, ``figure4-*`` .. ``figure6-*``: the paper's
  figures (PNG and PDF) for each potential; ``controls-*``: a control plot
  per example and potential; ``flaw-*``: one figure per unnamed flaw (SPEC 6);
* ``claims.md``, ``claims.json``: the claims table (:mod:`tsm_analysis.claims`);
* ``runs/<example>-<potential>-metrics.csv`` and ``-timeseries.csv.gz``;
* ``animation-paper-7.3.gif`` with ``--animate``.

Quick mode (``QUICK``) steps at ``h = 2e-3`` over an 8 s horizon and runs the
flaw studies at fewer settings; the full run uses the scenarios' own
``h = 1e-3`` and 10 s.
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

from tsm_analysis.claims import (
    EXAMPLES,
    POTENTIAL_KINDS,
    ClaimRow,
    claims_markdown,
    claims_records,
    example_claims,
    gain_claim,
    untestable_rows,
)
from tsm_analysis.engines import run_scenarios
from tsm_analysis.results import SimulationResult
from tsm_analysis.scenario import Scenario, load_scenario


@dataclass(frozen=True)
class Mode:
    """Settings of one reproduction mode.

    Parameters
    ----------
    name : str
        ``full`` or ``quick``.
    h : float or None
        Step size (None: the scenario's own).
    horizon : float or None
        Simulated time (None: the scenario's own).
    gains : tuple of float
        Values of K for the 7.1 gain remark.
    speeds : tuple of float
        Multiples of the paper's 7.1 initial velocities tried at each K.
    gain_horizon : float
        Horizon of those runs (collisions come early).
    steps : tuple of float
        Step sizes of the sampling-flaw study.
    """

    name: str
    h: float | None
    horizon: float | None
    gains: tuple[float, ...]
    speeds: tuple[float, ...]
    gain_horizon: float
    steps: tuple[float, ...]

    @property
    def assumptions(self) -> str:
        """Label of the assumption set in the claims table."""
        return "A" if self.h is None else f"A, h={self.h:g}, {self.horizon:g} s"


FULL = Mode("full", None, None, (1.0, 2.0, 4.0), (1.0, 1.5, 2.0, 3.0), 4.0, (5e-4, 1e-3, 2e-3, 4e-3))
QUICK = Mode("quick", 2e-3, 8.0, (1.0, 4.0), (1.0, 2.0, 3.0), 3.0, (1e-3, 2e-3, 4e-3))


def with_settings(scenario: Scenario, **changes: float | str | bool) -> Scenario:
    """Copy a scenario with settings changed by name, wherever they live.

    Parameters
    ----------
    scenario : Scenario
        The scene.
    **changes
        ``kind``, ``lam``, ``wall_distance`` (field); ``h``, ``horizon``,
        ``capture_radius`` (simulation); ``K``, ``feedforward``,
        ``hold_radius`` (controller).

    Returns
    -------
    Scenario
        The validated copy.
    """
    sections = {"field": {}, "simulation": {}, "controller": {}}
    owner = {
        "kind": "field",
        "lam": "field",
        "wall_distance": "field",
        "h": "simulation",
        "horizon": "simulation",
        "capture_radius": "simulation",
        "K": "controller",
        "feedforward": "controller",
        "hold_radius": "controller",
    }
    for key, value in changes.items():
        if key not in owner:
            raise ValueError(f"changes: unknown setting {key!r}; expected one of {sorted(owner)}")
        sections[owner[key]][key] = value
    updates = {sec: dataclasses.replace(getattr(scenario, sec), **vals) for sec, vals in sections.items() if vals}
    return scenario.replace(**updates)


def example_scenario(example: str, potential: str, mode: Mode = FULL) -> Scenario:
    """The built-in scenario of a paper example with one potential, in a mode.

    Parameters
    ----------
    example : {'7.1', '7.2', '7.3'}
        Paper section.
    potential : {'paper', 'corrected'}
        Which potential.
    mode : Mode
        Full or quick settings.

    Returns
    -------
    Scenario
        The scene.
    """
    if example not in EXAMPLES:
        raise ValueError(f"example: expected one of {EXAMPLES}, got {example!r}")
    if potential not in POTENTIAL_KINDS:
        raise ValueError(f"potential: expected one of {POTENTIAL_KINDS}, got {potential!r}")
    sc = load_scenario(f"paper-{example}")
    changes: dict = {"kind": potential}
    if mode.h is not None:
        changes["h"] = mode.h
    if mode.horizon is not None:
        changes["horizon"] = mode.horizon
    return with_settings(sc, **changes)


def scale_lengths(scenario: Scenario, factor: float) -> Scenario:
    """The same scene in a length unit `factor` times smaller (every length times `factor`).

    Penalty multipliers scale by ``factor^3`` so that ``lambda / V`` scales
    like ``|p - t|^2`` and the paper potential (hence its steepest-descent
    direction) is the same field in the new unit: any change in the motion
    then comes from the control law itself.

    Parameters
    ----------
    scenario : Scenario
        The scene (walls with ``V = |s|``, discs, circle targets).
    factor : float
        Length scale, > 0.

    Returns
    -------
    Scenario
        The scaled scene.
    """
    if factor <= 0:
        raise ValueError(f"factor: expected a positive scale, got {factor!r}")
    s = float(factor)

    def vec(v: tuple[float, float]) -> tuple[float, float]:
        return (s * v[0], s * v[1])

    robots = tuple(
        dataclasses.replace(
            r,
            position=vec(r.position),
            velocity=vec(r.velocity),
            radius=s * r.radius,
            target=dataclasses.replace(r.target, centre=vec(r.target.centre), radius=s * r.target.radius),
        )
        for r in scenario.robots
    )
    discs = tuple(dataclasses.replace(d, centre=vec(d.centre), radius=s * d.radius) for d in scenario.discs)
    walls = tuple(dataclasses.replace(w, point=vec(w.point)) for w in scenario.walls)
    out = scenario.replace(robots=robots, discs=discs, walls=walls)
    hold = scenario.controller.hold_radius
    return with_settings(
        out,
        lam=scenario.field.lam * s**3,
        capture_radius=scenario.simulation.capture_radius * s,
        **({} if hold is None else {"hold_radius": hold * s}),
    )


def gain_scenarios(mode: Mode) -> list[tuple[str, float, float, Scenario]]:
    """7.1 at each K and each multiple of the paper's initial velocities.

    Parameters
    ----------
    mode : Mode
        Gains, speeds and horizon.

    Returns
    -------
    list of tuple
        ``(potential, K, speed multiple, scenario)``.
    """
    cases = []
    for pot in POTENTIAL_KINDS:
        base = example_scenario("7.1", pot, mode)
        for K in mode.gains:
            for v in mode.speeds:
                robots = tuple(
                    dataclasses.replace(r, velocity=(v * r.velocity[0], v * r.velocity[1])) for r in base.robots
                )
                sc = with_settings(base.replace(robots=robots), K=K, horizon=mode.gain_horizon)
                cases.append((pot, K, v, sc))
    return cases


#: Target angular speed of the feed-forward flaw runs (rad/s): the targets'
#: acceleration 2.0 * 0.6^2 = 0.72 stays below K = 1, yet a_t . e_th / r exceeds
#: K once r < 0.72.
FAST_TARGET_OMEGA = 0.6


def flaw_scenarios(mode: Mode) -> dict[str, Scenario]:
    """The extra runs behind the flaw figures (SPEC 6).

    Parameters
    ----------
    mode : Mode
        Full or quick settings.

    Returns
    -------
    dict
        Name -> scenario: ``hold-tiny`` (7.2 corrected, hold radius 1e-6:
        the polar law down to r ~ 0), ``feedforward-fast`` and
        ``no-feedforward-fast`` (7.1 corrected with targets at
        :data:`FAST_TARGET_OMEGA`, with and without the target's acceleration
        fed forward), ``unit-0.5``, ``unit-2``
        (7.2 paper in other length units) and ``h-<value>`` (7.1 paper at
        each step size of the mode).
    """
    fast = example_scenario("7.1", "corrected", mode)
    fast = fast.replace(
        robots=tuple(
            dataclasses.replace(r, target=dataclasses.replace(r.target, omega=FAST_TARGET_OMEGA)) for r in fast.robots
        )
    )
    out = {
        "hold-tiny": with_settings(example_scenario("7.2", "corrected", mode), hold_radius=1e-6),
        "feedforward-fast": fast,
        "no-feedforward-fast": with_settings(fast, feedforward=False),
    }
    for s in (0.5, 2.0):
        out[f"unit-{s:g}"] = scale_lengths(example_scenario("7.2", "paper", mode), s)
    for h in mode.steps:
        out[f"h-{h:g}"] = with_settings(example_scenario("7.1", "paper", mode), h=h)
    return out


def _run(scenarios: list[Scenario], engine: str) -> list[SimulationResult]:
    return run_scenarios(scenarios, engine) if scenarios else []


def run_examples(mode: Mode = FULL, engine: str = "batch") -> dict[tuple[str, str], SimulationResult]:
    """Simulate every example with both potentials.

    Parameters
    ----------
    mode : Mode
        Full or quick settings.
    engine : {'batch', 'control'}
        Simulation engine.

    Returns
    -------
    dict
        ``(example, potential)`` -> result.
    """
    keys = [(ex, pot) for ex in EXAMPLES for pot in POTENTIAL_KINDS]
    results = _run([example_scenario(ex, pot, mode) for ex, pot in keys], engine)
    return dict(zip(keys, results, strict=True))


def run_gain_study(mode: Mode = FULL, engine: str = "batch") -> dict[str, dict[float, list[bool]]]:
    """Run the 7.1 gain remark: which initial speeds stay collision-free at each K.

    Parameters
    ----------
    mode : Mode
        Full or quick settings.
    engine : {'batch', 'control'}
        Simulation engine.

    Returns
    -------
    dict
        Potential -> K -> one flag per speed multiple (True: no collision).
    """
    cases = gain_scenarios(mode)
    results = _run([c[3] for c in cases], engine)
    out: dict[str, dict[float, list[bool]]] = {pot: {K: [] for K in mode.gains} for pot in POTENTIAL_KINDS}
    for (pot, K, _v, _sc), res in zip(cases, results, strict=True):
        out[pot][K].append(all(m["status"] != "collision" for m in res.metrics.values()))
    return out


def claim_rows(
    results: dict[tuple[str, str], SimulationResult],
    gain_outcomes: dict[str, dict[float, list[bool]]],
    mode: Mode = FULL,
) -> list[ClaimRow]:
    """The whole claims table: examples by potential, the gain remark, the untestable claims.

    Parameters
    ----------
    results : dict
        From :func:`run_examples`.
    gain_outcomes : dict
        From :func:`run_gain_study`.
    mode : Mode
        The mode the runs used (labels the assumption set).

    Returns
    -------
    list of ClaimRow
        Ordered by example, then potential.
    """
    rows: list[ClaimRow] = []
    for ex in EXAMPLES:
        for pot in POTENTIAL_KINDS:
            rows += example_claims(ex, results[(ex, pot)], pot, mode.assumptions)
            if ex == "7.1":
                rows.append(gain_claim(gain_outcomes[pot], mode.speeds, pot, mode.assumptions))
    return rows + untestable_rows(mode.assumptions)


def compute_claims(mode: Mode = FULL, engine: str = "batch") -> list[ClaimRow]:
    """Run what the claims table needs and return its rows.

    Parameters
    ----------
    mode : Mode
        Full or quick settings.
    engine : {'batch', 'control'}
        Simulation engine.

    Returns
    -------
    list of ClaimRow
        The table :func:`reproduce` writes to ``claims.md``.
    """
    return claim_rows(run_examples(mode, engine), run_gain_study(mode, engine), mode)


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
    result.to_pandas().to_csv(series, float_format="%.9g")
    return [metrics, series]


FIGURE_NUMBER = {"7.1": "figure2", "7.2": "figure3"}
TITLES = {
    "7.1": "Fig. 2: boundary avoidance",
    "7.2": "Fig. 3: stationary obstacle",
    "mobile": "Fig. 4: round the mobile obstacle",
    "stationary": "Fig. 5: the stationary obstacle",
    "final": "Fig. 6: final convergence",
}


def example_figures(results: dict[tuple[str, str], SimulationResult], out: Path) -> list[Path]:
    """Figures 2-6 and the control plots, for each potential.

    Parameters
    ----------
    results : dict
        From :func:`run_examples`.
    out : Path
        Output folder.

    Returns
    -------
    list of Path
        Files written.
    """
    from tsm_analysis.plotting import control_figure, save_figure, scene_figure, snapshot_times

    paths: list[Path] = []
    for (ex, pot), res in results.items():
        tag = f"paper-{ex}-{pot}"
        if ex in FIGURE_NUMBER:
            fig = scene_figure(res, title=f"{TITLES[ex]} ({pot} L)")
            paths += save_figure(fig, out / f"{FIGURE_NUMBER[ex]}-{tag}")
        else:
            for number, (event, t) in zip((4, 5, 6), snapshot_times(res).items(), strict=True):
                fig = scene_figure(res, t=t, title=f"{TITLES[event]} ({pot} L, t = {t:.2f} s)")
                paths += save_figure(fig, out / f"figure{number}-{tag}")
        paths += save_figure(
            control_figure(res, title=f"paper {ex}, {pot} potential: controls"), out / f"controls-{tag}"
        )
    return paths


def reproduce(
    out: Path = Path("out"),
    mode: Mode = FULL,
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
    mode : Mode
        :data:`FULL` or :data:`QUICK`.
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

    from tsm_analysis.plotting import flaws, save_figure

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    stages: list[tuple[str, Callable[[], Iterable[Path] | None]]] = []
    state: dict = {}
    paths: list[Path] = []

    def examples() -> None:
        state["results"] = run_examples(mode, engine)

    def gains() -> None:
        state["gains"] = run_gain_study(mode, engine)

    def flaw_runs() -> None:
        scs = flaw_scenarios(mode)
        state["flaws"] = dict(zip(scs, _run(list(scs.values()), engine), strict=True))

    def tables() -> list[Path]:
        rows = claim_rows(state["results"], state["gains"], mode)
        md, js = out / "claims.md", out / "claims.json"
        md.write_text(claims_markdown(rows))
        doc = {"mode": mode.name, "assumptions": mode.assumptions, "engine": engine, "rows": claims_records(rows)}
        js.write_text(json.dumps(doc, indent=2) + "\n")
        files = [md, js]
        for (ex, pot), res in state["results"].items():
            files += write_run_data(res, out / "runs" / f"{ex}-{pot}")
        return files

    def figures() -> list[Path]:
        return example_figures(state["results"], out)

    def flaw_figures() -> list[Path]:
        r, f = state["results"], state["flaws"]
        files: list[Path] = []
        for name, fig in flaws.all_flaw_figures(r, f, mode.steps).items():
            files += save_figure(fig, out / f"flaw-{name}")
        return files

    def animation() -> list[Path]:
        from tsm_analysis.plotting.animation import animate as write_gif

        return [write_gif(state["results"][("7.3", "paper")], out / "animation-paper-7.3.gif")]

    stages = [
        ("examples", examples),
        ("7.1 gain study", gains),
        ("flaw runs", flaw_runs),
        ("claims and run data", tables),
        ("figures", figures),
        ("flaw figures", flaw_figures),
    ]
    if animate:
        stages.append(("animation", animation))
    bar = tqdm(stages, desc=f"reproduce ({mode.name})", disable=not progress, unit="stage")
    for label, stage in bar:
        bar.set_postfix_str(label)
        written = stage()
        if written:
            paths += list(written)
    log(f"wrote {len(paths)} files to {out}")
    return paths


def summary(out: Path) -> str:
    """A short text summary of a reproduction's claims (for the command line).

    Parameters
    ----------
    out : Path
        The output folder of :func:`reproduce`.

    Returns
    -------
    str
        Counts of verdicts by potential.
    """
    doc = json.loads((Path(out) / "claims.json").read_text())
    lines = []
    for pot in (*POTENTIAL_KINDS, "both"):
        verdicts = [r["holds"] for r in doc["rows"] if r["potential"] == pot]
        counts = {v: verdicts.count(v) for v in ("yes", "partly", "no", "n/a") if v in verdicts}
        lines.append(f"{pot}: " + ", ".join(f"{k} {n}" for k, n in counts.items()))
    return "\n".join(lines)


__all__ = [
    "FULL",
    "QUICK",
    "Mode",
    "claim_rows",
    "compute_claims",
    "example_scenario",
    "flaw_scenarios",
    "gain_scenarios",
    "reproduce",
    "run_examples",
    "run_gain_study",
    "scale_lengths",
    "summary",
    "with_settings",
]
