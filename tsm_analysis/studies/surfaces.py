"""The surfaces study: every sliding surface on the same scenes (``tsm-analysis sweep surfaces``).

Three kinds of case, each run once per surface of ``core.surfaces``:

``slide``
    A directionless robot started on the surface's curve at range ``r0``
    (``scenario.library.sliding_scenario``): the measured time to the
    capture radius against the surface's closed form
    (``theory.surface_convergence_time``, ``theory.cartesian_convergence_time``),
    over ``r0`` from :data:`SLIDE_RANGES`: the fast TSM beats the TSM far
    from the target, the TSM beats linear sliding near it.
``paper``
    The paper's examples 7.1-7.3 under assumption set A with only the
    surface changed; for ``cartesian-tsm`` this is the measured form of the
    section 7.4 claim (convergence "less than half" of the authors' earlier
    methods), against a *reconstruction* of their Cartesian method.
``random``
    Seeded random scenes of the paper's kind (:func:`draw_scene`: one or two
    robots in the walled window, a disc, stationary, circling or straight
    targets, the paper's potential and gains), the same scenes for every
    surface, so the comparison is paired.

Per robot: status, convergence and reaching times, peak ``u_r``,
``u_theta`` and ``|a|``, control effort, and the chattering band (the
median ``max(|S1|, |S2|)`` after the reaching time, over the band a
sampled ``sgn`` law holds, ``2 K h``). :func:`summary` gives each surface's
means with 95 % bootstrap intervals and its status rates with 95 % Wilson
intervals.
"""

from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass

import numpy as np
import pandas as pd

from tsm_analysis import theory
from tsm_analysis.core.targets import CircleTarget, LineTarget, StationaryTarget
from tsm_analysis.engines import run_scenarios
from tsm_analysis.results import STATUSES, SimulationResult
from tsm_analysis.scenario import (
    ControllerSpec,
    DiscSpec,
    FieldSpec,
    RobotSpec,
    Scenario,
    SimulationSpec,
    SingularExponentWarning,
    load_scenario,
)
from tsm_analysis.scenario.library import SlidingLaw, sliding_scenario, window_walls
from tsm_analysis.studies.runner import quick_runner
from tsm_analysis.studies.stats import interval_text, mean_interval, seeded_rng, wilson_interval
from tsm_analysis.studies.study import Study
from tsm_analysis.theory.family import SURFACE_FAMILY, SURFACES

#: Ranges of the ``slide`` cases.
SLIDE_RANGES = (0.1, 0.3, 1.0, 3.0, 10.0, 30.0)
#: The fast TSM's linear gain in this study.
ALPHA = 1.0
#: Random scenes per surface, quick and full.
QUICK_SCENES, FULL_SCENES = 16, 1024
SEED = 2004
PAPER_EXAMPLES = ("paper-7.1", "paper-7.2", "paper-7.3")
#: The statuses in this study's row and bar order: those of
#: :data:`tsm_analysis.results.metrics.STATUSES`, a divergence last.
STATUS_ORDER = (*(s for s in STATUSES if s != "diverged"), "diverged")
#: Metrics averaged per surface (over the robots that converged, for the times).
METRICS = ("convergence_time", "reaching_time", "peak_u_r", "peak_u_theta", "peak_accel", "control_effort", "band")
#: Capture radius of the slide cases: the sampled band 2 K h stays a tenth of
#: the slowest surface's speed there (linear: beta_r eps), so the measured
#: time is the surface's and not the chattering's.
CAPTURE = 0.02
#: Bearing of the slide cases' robot from its target (``sliding_scenario``'s default).
BEARING = 0.6
#: Sample time, horizon and capture radius of the random scenes.
H, HORIZON, RANDOM_CAPTURE = 1e-3, 12.0, 0.05


def draw_scene(index: int, seed: int = SEED) -> Scenario:
    """A random scene of the paper's kind, drawn from ``(seed, index)``.

    One robot (even `index`) or two (odd) in the paper's walled window
    ``|x|, |y| < 6``, one disc, each target stationary, on a circle or on a
    line; the paper's potential, ``K = 1``, ``m/n = 3/5``, the ``sgn`` law.

    Parameters
    ----------
    index : int
        The scene's index.
    seed : int
        The study's seed.

    Returns
    -------
    Scenario
        Drawn again until valid (nothing starts inside an obstacle).
    """
    g = seeded_rng(seed, index)
    xy = lambda a: tuple(float(x) for x in g.uniform(-a, a, 2))  # noqa: E731
    for _attempt in range(200):
        robots = []
        for k in range(1 + index % 2):
            kind = int(g.integers(3))
            if kind == 0:
                target = StationaryTarget(xy(4.0))
            elif kind == 1:
                omega = float(g.uniform(0.1, 0.5) * g.choice([-1.0, 1.0]))
                target = CircleTarget(xy(2.0), float(g.uniform(0.5, 2.5)), omega, float(g.uniform(0.0, 2 * np.pi)))
            else:
                target = LineTarget(xy(4.0), tuple(float(x) for x in g.uniform(-0.3, 0.3, 2)))
            robots.append(RobotSpec(f"robot{k + 1}", xy(5.0), xy(0.5), target))
        disc = DiscSpec(xy(3.0), float(g.uniform(0.3, 1.0)))
        try:
            return Scenario(
                f"surfaces-{seed}-{index}",
                tuple(robots),
                discs=(disc,),
                walls=window_walls(),
                controller=ControllerSpec(),
                field=FieldSpec(kind="paper"),
                simulation=SimulationSpec(h=H, horizon=HORIZON, capture_radius=RANDOM_CAPTURE),
            )
        except ValueError:
            continue
    raise RuntimeError(f"scene {index}: no valid scene in 200 draws")


@dataclass(frozen=True)
class SurfaceCase:
    """One run of the surfaces study.

    Parameters
    ----------
    surface : str
        A name of ``theory.family.SURFACES``.
    kind : {'slide', 'paper', 'random'}
        See the module docstring.
    index : int
        The scene: the range's index (slide), the example's (paper) or the
        random scene's.
    """

    surface: str
    kind: str
    index: int


def scene(case: SurfaceCase) -> Scenario:
    """The scenario of a case.

    Parameters
    ----------
    case : SurfaceCase
        The case.

    Returns
    -------
    Scenario
        The scene with the case's surface (and :data:`ALPHA`).
    """
    if case.kind == "slide":
        r0 = SLIDE_RANGES[case.index]
        law = SlidingLaw(surface=case.surface, alpha=ALPHA)
        return sliding_scenario(r0, law, capture_radius=CAPTURE, bearing=BEARING)
    if case.kind == "paper":
        base = load_scenario(PAPER_EXAMPLES[case.index])
    elif case.kind == "random":
        base = draw_scene(case.index)
    else:
        raise ValueError(f"case.kind: expected 'slide', 'paper' or 'random', got {case.kind!r}")
    controller = dataclasses.replace(base.controller, surface=case.surface, alpha=ALPHA)
    return base.replace(controller=controller)


def slide_theory(case: SurfaceCase) -> float:
    """The closed-form time of a ``slide`` case.

    Parameters
    ----------
    case : SurfaceCase
        A ``slide`` case.

    Returns
    -------
    float
        Time from ``r0`` to the capture radius on the surface (s).
    """
    return slide_time(case.surface, SLIDE_RANGES[case.index])


def slide_time(surface: str, r0: float) -> float:
    """The closed-form time from `r0` to :data:`CAPTURE` on a surface (``beta_r = 1``, bearing 0.6 rad).

    Parameters
    ----------
    surface : str
        A name of ``theory.family.SURFACES``.
    r0 : float
        Initial range.

    Returns
    -------
    float
        Time (s).
    """
    return theory.surface_slide_time(surface, r0, BEARING, eps=CAPTURE, alpha=ALPHA)


def chattering_band(result: SimulationResult, name: str) -> float:
    """Median ``max(|S1|, |S2|)`` after the reaching time, in units of ``2 K h``.

    The median over the samples after the surface is first reached (while
    the robot moves and is outside its capture radius) is the band the law
    holds; a knock off the surface where the direction jumps (a new
    obstacle in view) shows in the tail, not in the median.

    Parameters
    ----------
    result : SimulationResult
        A run.
    name : str
        Robot name.

    Returns
    -------
    float
        NaN when the robot never reached its surface.
    """
    reach = result.metrics[name]["reaching_time"]
    if reach is None:
        return float("nan")
    tr = result.robot(name)
    c = result.scenario.controller
    after = (tr.time >= reach) & (tr.halted < 0.5) & (tr.r > result.scenario.simulation.capture_radius)
    if not np.any(after):
        return float("nan")
    return float(np.median(np.maximum(np.abs(tr.S1[after]), np.abs(tr.S2[after])))) / (
        2.0 * c.K * result.scenario.simulation.h
    )


def case_rows(case: SurfaceCase, result: SimulationResult) -> list[dict]:
    """One row per robot of a case's run.

    Parameters
    ----------
    case : SurfaceCase
        The case.
    result : SimulationResult
        Its run.

    Returns
    -------
    list of dict
        The case, the robot, its status and metrics, the band and, for a
        ``slide`` case, the theory's time.
    """
    rows = []
    for rob in result.scenario.robots:
        m = result.metrics[rob.name]
        rows.append(
            {
                "surface": case.surface,
                "kind": case.kind,
                "index": case.index,
                "scene": result.scenario.name,
                "robot": rob.name,
                "status": m["status"],
                **{k: m[k] for k in METRICS if k != "band"},
                "band": chattering_band(result, rob.name),
                "theory_time": slide_theory(case) if case.kind == "slide" else np.nan,
                "r0": SLIDE_RANGES[case.index] if case.kind == "slide" else np.nan,
            }
        )
    return rows


def evaluate(chunk: list[SurfaceCase], engine: str = "batch") -> list[dict]:
    """Run a chunk of cases.

    Parameters
    ----------
    chunk : list of SurfaceCase
        Cases.
    engine : {'batch', 'control'}
        Simulation engine.

    Returns
    -------
    list of dict
        :func:`case_rows` of each case.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SingularExponentWarning)
        scenes = [scene(c) for c in chunk]
    rows: list[dict] = []
    for case, res in zip(chunk, run_scenarios(scenes, engine), strict=True):
        rows += case_rows(case, res)
    return rows


def cases(quick: bool, scenes: int | None = None) -> list[SurfaceCase]:
    """The study's cases, grouped so that each chunk holds scenes of one shape.

    Parameters
    ----------
    quick : bool
        :data:`QUICK_SCENES` random scenes and no example, instead of
        :data:`FULL_SCENES` and the paper's three examples.
    scenes : int, optional
        An explicit number of random scenes.

    Returns
    -------
    list of SurfaceCase
        Slide, paper and random cases for every surface.
    """
    count = scenes if scenes is not None else (QUICK_SCENES if quick else FULL_SCENES)
    examples = 0 if quick else len(PAPER_EXAMPLES)
    out = []
    for surface in SURFACES:
        out += [SurfaceCase(surface, "slide", i) for i in range(len(SLIDE_RANGES))]
        out += [SurfaceCase(surface, "paper", i) for i in range(examples)]
        out += [SurfaceCase(surface, "random", i) for i in range(count)]
    return out


def tabulate(rows: list[dict]) -> pd.DataFrame:
    """The study's table, one row per robot and case.

    Parameters
    ----------
    rows : list of dict
        From :func:`evaluate`.

    Returns
    -------
    pandas.DataFrame
        Sorted by surface (in :data:`~tsm_analysis.theory.family.SURFACES` order), kind and index.
    """
    table = pd.DataFrame(rows)
    table["surface"] = pd.Categorical(table["surface"], SURFACES, ordered=True)
    return table.sort_values(["surface", "kind", "index", "robot"]).reset_index(drop=True).astype({"surface": str})


def summary(table: pd.DataFrame, kind: str = "random") -> pd.DataFrame:
    """Each surface's rates and means on one kind of case, with 95 % intervals.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`tabulate`.
    kind : str
        The case kind summarised.

    Returns
    -------
    pandas.DataFrame
        Columns ``surface, item, value, low, high, robots``: ``item`` is
        ``rate <status>`` (Wilson interval) or ``mean <metric>`` (bootstrap
        percentile interval; the times and the band over the robots that
        converged).
    """
    out = []
    for surface in SURFACES:
        sub = table[(table["surface"] == surface) & (table["kind"] == kind)]
        n = len(sub)
        if not n:
            continue
        for status in STATUS_ORDER:
            k = int((sub["status"] == status).sum())
            lo, hi = wilson_interval(k, n)
            out.append((surface, f"rate {status}", k / n, float(lo), float(hi), n))
        done = sub[sub["status"] == "converged"]
        for metric in METRICS:
            pool = done if metric in ("convergence_time", "reaching_time", "band") else sub
            out.append((surface, f"mean {metric}", *mean_interval(pool[metric].to_numpy()), len(pool)))
    return pd.DataFrame(out, columns=["surface", "item", "value", "low", "high", "robots"])


def cartesian_ratio(table: pd.DataFrame) -> pd.DataFrame:
    """The paper's examples: TSM convergence time over the Cartesian reconstruction's, per robot.

    The measured form of claim 7.4 ("less than half" of the earlier
    methods' times): a ratio below 0.5 supports it. The earlier method is
    a reconstruction from the paper's description.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`tabulate`.

    Returns
    -------
    pandas.DataFrame
        Columns ``scene, robot, tsm, cartesian_tsm, ratio`` (NaN where
        either did not converge).
    """
    paper = table[table["kind"] == "paper"]
    tsm = paper[paper["surface"] == "tsm"].set_index(["scene", "robot"])["convergence_time"]
    cart = paper[paper["surface"] == "cartesian-tsm"].set_index(["scene", "robot"])["convergence_time"]
    joined = pd.DataFrame({"tsm": tsm, "cartesian_tsm": cart}).astype(float)
    joined["ratio"] = joined["tsm"] / joined["cartesian_tsm"]
    return joined.reset_index()


def surfaces_markdown(summary_table: pd.DataFrame, ratio: pd.DataFrame) -> str:
    """The report's tables: each surface on the random scenes, and claim 7.4's ratios.

    Parameters
    ----------
    summary_table : pandas.DataFrame
        From :func:`summary`.
    ratio : pandas.DataFrame
        From :func:`cartesian_ratio`.

    Returns
    -------
    str
        Two pipe tables: rows are rates and means (95 % intervals in brackets),
        columns the surfaces; then ``scene, robot, t_f tsm, t_f cartesian-tsm, ratio``.
    """
    present = [s for s in SURFACES if s in set(summary_table["surface"])]
    robots = summary_table.groupby("surface")["robots"].max()
    lines = [
        "| random scenes | " + " | ".join(present) + " |",
        "|---|" + "---|" * len(present),
        "| robots | " + " | ".join(f"{int(robots[s]):,}" for s in present) + " |",
    ]
    for item in summary_table["item"].drop_duplicates():
        cells = []
        for surface in present:
            row = summary_table[(summary_table["surface"] == surface) & (summary_table["item"] == item)].iloc[0]
            cells.append(interval_text(row["value"], row["low"], row["high"], percent=item.startswith("rate")))
        lines.append(f"| {item} | " + " | ".join(cells) + " |")
    lines += ["", "| scene | robot | t_f tsm (s) | t_f cartesian-tsm (s) | ratio |", "|---|---|---|---|---|"]
    for _, r in ratio.iterrows():
        nums = [f"{x:.3g}" if np.isfinite(x) else "-" for x in (r["tsm"], r["cartesian_tsm"], r["ratio"])]
        lines.append(f"| {r['scene']} | {r['robot']} | " + " | ".join(nums) + " |")
    return "\n".join(lines) + "\n"


def figure(table: pd.DataFrame):
    """Times against ``r0``, and each surface's rates and means on the random scenes.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`tabulate`.

    Returns
    -------
    matplotlib.figure.Figure
        Panel 1: time on the surface against ``r0`` (theory lines, measured
        points), every surface; panels 2-4: status rates, convergence time and
        peak ``|a|`` per surface with 95 % intervals.
    """
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 4, figsize=(20, 4.5))
    ax = axes[0]
    grid = np.geomspace(SLIDE_RANGES[0], SLIDE_RANGES[-1], 60)
    for i, surface in enumerate(SURFACES):
        sub = table[(table["surface"] == surface) & (table["kind"] == "slide")]
        if SURFACE_FAMILY[surface].cartesian:
            line = [
                theory.cartesian_convergence_time(r * np.array([np.cos(0.6), np.sin(0.6)]), eps=CAPTURE) for r in grid
            ]
        else:
            line = theory.surface_convergence_time(surface, grid, 1.0, eps=CAPTURE, alpha=ALPHA)
        ax.plot(grid, line, color=f"C{i}", lw=1, label=surface)
        ax.plot(sub["r0"], sub["convergence_time"], "o", color=f"C{i}", mfc="none", ms=5)
    ax.set_xscale("log")
    ax.set_xlabel("range r0 on the surface")
    ax.set_ylabel("time to the capture radius (s)")
    ax.set_title(f"on the surface: theory (lines), measured (o); alpha = {ALPHA:g}", fontsize=9)
    ax.legend(fontsize=7)
    summ = summary(table)
    x = np.arange(len(SURFACES))
    ax = axes[1]
    for j, status in enumerate(STATUS_ORDER):
        rows = summ[summ["item"] == f"rate {status}"].set_index("surface").reindex(SURFACES)
        err = np.vstack([rows["value"] - rows["low"], rows["high"] - rows["value"]])
        ax.bar(x + (j - 2) * 0.16, rows["value"], 0.16, yerr=err, capsize=2, label=status)
    ax.set_xticks(x, SURFACES, rotation=20)
    ax.set_ylabel("share of robots")
    ax.set_title("random scenes: outcomes (95 % Wilson)", fontsize=9)
    ax.legend(fontsize=7)
    for ax, metric, label in (
        (axes[2], "convergence_time", "convergence time (s), converged"),
        (axes[3], "peak_accel", "peak |a|, all robots"),
    ):
        rows = summ[summ["item"] == f"mean {metric}"].set_index("surface").reindex(SURFACES)
        err = np.vstack([rows["value"] - rows["low"], rows["high"] - rows["value"]])
        ax.bar(x, rows["value"], 0.6, yerr=np.nan_to_num(err), capsize=3, color=[f"C{i}" for i in x])
        ax.set_xticks(x, SURFACES, rotation=20)
        ax.set_title(f"random scenes: mean {label} (95 % bootstrap)", fontsize=9)
        if metric == "peak_accel":
            ax.set_yscale("log")
    fig.tight_layout()
    return fig


STUDY = Study(
    name="surfaces",
    description="every sliding surface (tsm, ntsm, fast-tsm, linear, cartesian-tsm) on the same scenes",
    cases=cases,
    evaluate=evaluate,
    tabulate=tabulate,
    figure=figure,
)

#: Run the whole study in this process: ``run(quick=True, engine='batch')``.
run = quick_runner(STUDY)
