"""The baselines study: the paper's method against what a researcher would pick instead (``sweep baselines``).

Each scene is run under every :data:`~tsm_analysis.studies.baselines.VARIANTS` entry, the same scene for
each, so the comparison is paired:

``tsm``
    The paper's law with its potential field (the scene's own settings).
``tsm+cbf``
    The same law with the safety filter between it and the plant
    (:mod:`tsm_analysis.core.cbf`).
``tsm-directionless+cbf``
    The TSM law without its potential field (the directionless field), the
    filter alone keeping it clear of the obstacles.
``pd``, ``pd+cbf``
    PD tracking with the target's acceleration fed forward, without and
    with the filter.
``khatib``
    Khatib's artificial potential field with PD on its gradient.
``mpc``
    Receding-horizon nonlinear MPC (CasADi and IPOPT), on the paper's
    examples and the first :data:`~tsm_analysis.studies.baselines.MPC_SCENES` random scenes only: it runs
    on python-control's engine, one programme per planning step.

The scenes (the case's ``kind``):

``paper``
    The paper's examples 7.1-7.3 as the paper states them (assumption set A).
``random``
    The surfaces study's seeded random scenes of the paper's kind
    (:func:`~tsm_analysis.studies.surfaces.draw_scene`).
``trap``
    Khatib's two known failures as scenes (:func:`trap_scene`): a target
    straight behind a disc (a local minimum of the potential), and a target
    within the influence distance of a disc (the goal is not a minimum).

Every robot's actuator saturates at :data:`U_MAX` (norm), the same bound
for every method: the filter and MPC plan within it, the other laws are
clipped by it.

Per robot: status, capture (convergence) time, the smallest clearance,
peak ``|a|``, control effort, the reaching time (TSM only), what the filter
needed (peak slack, infeasible share), and the wall time per simulated
second of a scene on the engine that ran it (the batch engine for all but
MPC, which runs on python-control's at ``h =`` :data:`MPC_H`). :func:`summary` gives each
variant's rates with 95 % Wilson intervals and its means with 95 % bootstrap
intervals.
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass

import numpy as np
import pandas as pd

from tsm_analysis.core.targets import StationaryTarget
from tsm_analysis.engines import run_scenarios
from tsm_analysis.results import STATUSES, SimulationResult
from tsm_analysis.scenario import (
    DiscSpec,
    FieldSpec,
    RobotSpec,
    Scenario,
    SimulationSpec,
    SingularExponentWarning,
    load_scenario,
)
from tsm_analysis.scenario.edit import with_method
from tsm_analysis.scenario.library import window_walls
from tsm_analysis.studies.runner import quick_runner
from tsm_analysis.studies.stats import interval_text, mean_interval, wilson_interval
from tsm_analysis.studies.study import Study
from tsm_analysis.studies.surfaces import HORIZON, RANDOM_CAPTURE, draw_scene


@dataclass(frozen=True)
class Variant:
    """One method of the comparison.

    Parameters
    ----------
    name : str
        Its label in the tables.
    method : str
        ``controller.method``.
    safety_filter : str
        ``controller.filter.kind``.
    field : str or None
        ``field.kind`` to set (None: the scene's).
    """

    name: str
    method: str
    safety_filter: str = "none"
    field: str | None = None


#: The methods compared, in the tables' order: label, ``controller.method``, filter and field of each.
VARIANTS = (
    Variant("tsm", "tsm"),
    Variant("tsm+cbf", "tsm", "cbf"),
    Variant("tsm-directionless+cbf", "tsm", "cbf", "directionless"),
    Variant("pd", "pd"),
    Variant("pd+cbf", "pd", "cbf"),
    Variant("khatib", "khatib"),
    Variant("mpc", "mpc"),
)
#: The variants' labels, in :data:`~tsm_analysis.studies.baselines.VARIANTS` order.
NAMES = tuple(v.name for v in VARIANTS)
PAPER_EXAMPLES = ("paper-7.1", "paper-7.2", "paper-7.3")
TRAPS = ("behind-disc", "goal-near-disc")
#: Random scenes per variant, quick and full.
QUICK_SCENES, FULL_SCENES = 4, 128
#: MPC's share of them, quick and full: it runs the first this many only.
QUICK_MPC_SCENES, MPC_SCENES = 1, 8
#: Every robot's actuator bound, the same for every method (norm): the filter and MPC plan within it, the
#: other laws are clipped by it.
U_MAX = 8.0
#: The planner's settings in this study: ten steps of 0.1 s (the same 1-s look-ahead as the default twenty
#: of 0.05 s, at about a third of the solve time).
MPC_GAINS = {"horizon": 10, "step": 0.1}
#: MPC's loop sample time: its command changes every 0.1 s and the plant's step is exact for a held command,
#: so a coarser loop changes only how finely the record (and the one-sample computation delay) is sampled.
MPC_H = 0.01
#: Metrics averaged per variant (capture and reaching times over the robots that converged).
METRICS = (
    "convergence_time",
    "reaching_time",
    "min_clearance",
    "peak_accel",
    "control_effort",
    "cbf_peak_slack",
    "cbf_infeasible_share",
    "wall_per_sim_second",
)
#: The horizon of the quick run's scenes (the full run keeps each scene's).
QUICK_HORIZON = 4.0


@dataclass(frozen=True)
class BaselineCase:
    """One run of the baselines study.

    Parameters
    ----------
    variant : str
        A name of :data:`~tsm_analysis.studies.baselines.NAMES`.
    kind : {'paper', 'random', 'trap'}
        See the module docstring.
    index : int
        The example's, the random scene's or the trap's index.
    quick : bool
        Whether the scene is cut to :data:`QUICK_HORIZON`.
    """

    variant: str
    kind: str
    index: int
    quick: bool = False


def trap_scene(index: int) -> Scenario:
    """Khatib's known failures as scenes, for every method.

    Parameters
    ----------
    index : int
        0: ``behind-disc``, the robot, a unit disc and a stationary target
        on one line (the attraction and the repulsion balance in front of
        the disc); 1: ``goal-near-disc``, a stationary target 0.3 from a
        unit disc's edge, within Khatib's influence distance (1.0), so the
        repulsion moves the potential's minimum off the target.

    Returns
    -------
    Scenario
        One robot in the paper's walled window, the paper's potential.
    """
    if index == 0:
        robot = RobotSpec("robot1", (-3.5, 0.0), (0.0, 0.0), StationaryTarget((3.0, 0.0)))
    elif index == 1:
        robot = RobotSpec("robot1", (-3.0, 2.0), (0.0, 0.0), StationaryTarget((1.3, 0.0)))
    else:
        raise ValueError(f"index: expected 0 ({TRAPS[0]}) or 1 ({TRAPS[1]}), got {index}")
    return Scenario(
        f"trap-{TRAPS[index]}",
        (robot,),
        discs=(DiscSpec((0.0, 0.0), 1.0),),
        walls=window_walls(),
        field=FieldSpec(kind="paper"),
        simulation=SimulationSpec(h=1e-3, horizon=HORIZON, capture_radius=RANDOM_CAPTURE),
    )


def scene(case: BaselineCase) -> Scenario:
    """The scenario of a case: its scene under its variant's method.

    Parameters
    ----------
    case : BaselineCase
        The case.

    Returns
    -------
    Scenario
        Validated.
    """
    if case.kind == "paper":
        base = load_scenario(PAPER_EXAMPLES[case.index])
    elif case.kind == "random":
        base = draw_scene(case.index)
    elif case.kind == "trap":
        base = trap_scene(case.index)
    else:
        raise ValueError(f"case.kind: expected 'paper', 'random' or 'trap', got {case.kind!r}")
    if case.variant not in NAMES:
        raise ValueError(f"case.variant: expected one of {NAMES}, got {case.variant!r}")
    variant = VARIANTS[NAMES.index(case.variant)]
    if case.quick:
        base = base.replace(simulation={"horizon": min(QUICK_HORIZON, base.simulation.horizon)})
    if variant.field is not None:
        base = base.replace(field=FieldSpec(kind=variant.field))
    bounded = {rob.name: {"actuator": {"u_max": U_MAX}} for rob in base.robots}
    gains = MPC_GAINS if variant.method == "mpc" else {}
    if gains:
        base = base.replace(simulation={"h": MPC_H})
    return with_method(base.replace(robots=bounded), variant.method, variant.safety_filter, **gains)


def case_rows(case: BaselineCase, result: SimulationResult, wall_per_sim_second: float) -> list[dict]:
    """One row per robot of a case's run.

    Parameters
    ----------
    case : BaselineCase
        The case.
    result : SimulationResult
        Its run.
    wall_per_sim_second : float
        Wall time per simulated second of one scene, in the chunk it ran in.

    Returns
    -------
    list of dict
        The case, the robot, its status and :data:`METRICS` (NaN where a
        metric does not apply).
    """
    c = result.scenario.controller
    rows = []
    for rob in result.scenario.robots:
        m = result.metrics[rob.name]
        rows.append(
            {
                "variant": case.variant,
                "method": c.method,
                "filter": c.filter.kind,
                "kind": case.kind,
                "index": case.index,
                "scene": result.scenario.name,
                "robot": rob.name,
                "status": m["status"],
                **{k: np.nan if m.get(k) is None else float(m[k]) for k in METRICS if k != "wall_per_sim_second"},
                "wall_per_sim_second": wall_per_sim_second,
            }
        )
    return rows


def evaluate(chunk: list[BaselineCase], engine: str = "batch") -> list[dict]:
    """Run a chunk of cases.

    Parameters
    ----------
    chunk : list of BaselineCase
        Cases.
    engine : {'batch', 'control'}
        Simulation engine (MPC runs on python-control's either way).

    Returns
    -------
    list of dict
        :func:`case_rows` of each case; the compute time is the chunk's
        wall time per variant over the seconds its scenes simulate.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SingularExponentWarning)
        scenes = [scene(c) for c in chunk]
    rows: list[dict] = []
    for name in dict.fromkeys(c.variant for c in chunk):
        members = [i for i, c in enumerate(chunk) if c.variant == name]
        start = time.perf_counter()
        results = run_scenarios([scenes[i] for i in members], engine)
        elapsed = time.perf_counter() - start
        simulated = sum(scenes[i].simulation.horizon for i in members)
        for i, res in zip(members, results, strict=True):
            rows += case_rows(chunk[i], res, elapsed / simulated)
    return rows


def cases(quick: bool, scenes: int | None = None) -> list[BaselineCase]:
    """The study's cases, variant by variant (a chunk holds one method's scenes).

    Parameters
    ----------
    quick : bool
        :data:`QUICK_SCENES` random scenes (MPC: :data:`~tsm_analysis.studies.baselines.QUICK_MPC_SCENES`),
        the traps and no example, cut to :data:`QUICK_HORIZON`; instead of
        :data:`FULL_SCENES` (MPC: :data:`~tsm_analysis.studies.baselines.MPC_SCENES`), the traps and the
        paper's three examples.
    scenes : int, optional
        An explicit number of random scenes (MPC's at most that many).

    Returns
    -------
    list of BaselineCase
        Paper, trap and random cases for every variant, MPC's first (its
        chunks are the slowest: started first, they run beside the rest).
    """
    count = scenes if scenes is not None else (QUICK_SCENES if quick else FULL_SCENES)
    examples = 0 if quick else len(PAPER_EXAMPLES)
    out = []
    for variant in ("mpc", *(n for n in NAMES if n != "mpc")):
        n = min(count, QUICK_MPC_SCENES if quick else MPC_SCENES) if variant == "mpc" else count
        out += [BaselineCase(variant, "paper", i, quick) for i in range(examples)]
        out += [BaselineCase(variant, "trap", i, quick) for i in range(len(TRAPS))]
        out += [BaselineCase(variant, "random", i, quick) for i in range(n)]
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
        Sorted by variant (in :data:`~tsm_analysis.studies.baselines.NAMES` order), kind, index and robot.
    """
    table = pd.DataFrame(rows)
    table["variant"] = pd.Categorical(table["variant"], NAMES, ordered=True)
    return table.sort_values(["variant", "kind", "index", "robot"]).reset_index(drop=True).astype({"variant": str})


def summary(table: pd.DataFrame, kind: str = "random", paired_with: str | None = "mpc") -> pd.DataFrame:
    """Each variant's rates and means on one kind of case, with 95 % intervals.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`tabulate`.
    kind : str
        The case kind summarised.
    paired_with : str, optional
        Also summarise every variant on only the scenes this variant ran
        (MPC's subset), as ``<variant> on <paired_with>'s scenes`` rows;
        None: not.

    Returns
    -------
    pandas.DataFrame
        Columns ``variant, scenes, item, value, low, high, robots``: ``item``
        is ``rate <status>`` (Wilson interval) or ``mean <metric>``
        (bootstrap percentile interval; capture and reaching times over the
        robots that converged, the rest over every robot where it applies).
        ``scenes`` is ``all`` or the paired subset's name.
    """
    sub = table[table["kind"] == kind]
    pools = [("all", sub)]
    if paired_with is not None and (sub["variant"] == paired_with).any():
        keep = set(sub.loc[sub["variant"] == paired_with, "index"])
        pools.append((f"{paired_with}'s scenes", sub[sub["index"].isin(keep)]))
    out = []
    for scenes, pool in pools:
        for variant in NAMES:
            rows = pool[pool["variant"] == variant]
            n = len(rows)
            if not n or (scenes != "all" and variant == paired_with):
                continue
            for status in STATUSES:
                k = int((rows["status"] == status).sum())
                lo, hi = wilson_interval(k, n)
                out.append((variant, scenes, f"rate {status}", k / n, float(lo), float(hi), n))
            done = rows[rows["status"] == "converged"]
            for metric in METRICS:
                values = (done if metric in ("convergence_time", "reaching_time") else rows)[metric].to_numpy(float)
                values = values[np.isfinite(values)]
                out.append((variant, scenes, f"mean {metric}", *mean_interval(values), len(values)))
    return pd.DataFrame(out, columns=["variant", "scenes", "item", "value", "low", "high", "robots"])


def trap_outcomes(table: pd.DataFrame) -> pd.DataFrame:
    """Each variant's status on each trap scene.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`tabulate`.

    Returns
    -------
    pandas.DataFrame
        Index the trap's name, a column per variant present.
    """
    traps = table[table["kind"] == "trap"].copy()
    traps["trap"] = [TRAPS[i] for i in traps["index"]]
    present = [v for v in NAMES if v in set(traps["variant"])]
    return traps.pivot(index="trap", columns="variant", values="status").reindex(columns=present)


def baselines_markdown(summary_table: pd.DataFrame, traps: pd.DataFrame) -> str:
    """The report's tables: every variant on the random scenes (all, and MPC's subset), and the traps.

    Parameters
    ----------
    summary_table : pandas.DataFrame
        From :func:`summary`.
    traps : pandas.DataFrame
        From :func:`trap_outcomes`.

    Returns
    -------
    str
        Pipe tables: rows are rates and means (95 % intervals in brackets),
        columns the variants; then each trap's status per variant.
    """
    lines: list[str] = []
    for scenes in summary_table["scenes"].drop_duplicates():
        part = summary_table[summary_table["scenes"] == scenes]
        present = [v for v in NAMES if v in set(part["variant"])]
        robots = part[part["item"] == "rate converged"].set_index("variant")["robots"]
        lines += [
            f"| random scenes ({scenes}) | " + " | ".join(present) + " |",
            "|---|" + "---|" * len(present),
            "| robots | " + " | ".join(f"{int(robots[v]):,}" for v in present) + " |",
        ]
        for item in part["item"].drop_duplicates():
            cells = []
            for variant in present:
                row = part[(part["variant"] == variant) & (part["item"] == item)].iloc[0]
                cells.append(interval_text(row["value"], row["low"], row["high"], percent=item.startswith("rate")))
            lines.append(f"| {item} | " + " | ".join(cells) + " |")
        lines.append("")
    lines += ["| trap | " + " | ".join(traps.columns) + " |", "|---|" + "---|" * len(traps.columns)]
    for trap, row in traps.iterrows():
        lines.append(f"| {trap} | " + " | ".join(str(x) for x in row) + " |")
    return "\n".join(lines) + "\n"


#: The report whose block :func:`update_report` writes.
REPORT_MARKERS = ("<!-- baselines:begin -->\n", "<!-- baselines:end -->")


def update_report(text: str, table: pd.DataFrame) -> str:
    """The report's text with its tables block rendered from the study's table.

    Parameters
    ----------
    text : str
        The report (``paper/baselines.md``), with :data:`REPORT_MARKERS` around its block.
    table : pandas.DataFrame
        From :func:`tabulate` (or read back from ``baselines.csv.gz``).

    Returns
    -------
    str
        The same text, the block replaced by :func:`baselines_markdown` of the table.
    """
    begin, end = REPORT_MARKERS
    if begin not in text or end not in text:
        raise ValueError(f"text: expected the markers {begin.strip()} and {end}")
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end, 1)
    return head + begin + baselines_markdown(summary(table), trap_outcomes(table)) + end + tail


def figure(table: pd.DataFrame):
    """Each variant's outcomes, capture time, smallest clearance and compute cost on the random scenes.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`tabulate`.

    Returns
    -------
    matplotlib.figure.Figure
        Four panels with 95 % intervals: status shares (Wilson), mean
        capture time of the robots that converged, mean smallest clearance,
        and wall time per simulated second of a scene (log scale).
    """
    import matplotlib.pyplot as plt

    summ = summary(table, paired_with=None)
    present = [v for v in NAMES if v in set(summ["variant"])]
    x = np.arange(len(present))
    fig, axes = plt.subplots(1, 4, figsize=(21, 4.8))
    ax = axes[0]
    for j, status in enumerate(STATUSES):
        rows = summ[summ["item"] == f"rate {status}"].set_index("variant").reindex(present)
        err = np.vstack([rows["value"] - rows["low"], rows["high"] - rows["value"]])
        ax.bar(x + (j - 2) * 0.16, rows["value"], 0.16, yerr=err, capsize=2, label=status)
    ax.set_xticks(x, present, rotation=30, ha="right")
    ax.set_ylabel("share of robots")
    ax.set_title("random scenes: outcomes (95 % Wilson)", fontsize=9)
    ax.legend(fontsize=7)
    for ax, metric, label, log in (
        (axes[1], "convergence_time", "capture time (s), converged robots", False),
        (axes[2], "min_clearance", "smallest clearance, every robot", False),
        (axes[3], "wall_per_sim_second", "wall s per simulated s, a scene", True),
    ):
        rows = summ[summ["item"] == f"mean {metric}"].set_index("variant").reindex(present)
        err = np.vstack([rows["value"] - rows["low"], rows["high"] - rows["value"]])
        ax.bar(x, rows["value"], 0.6, yerr=np.nan_to_num(err), capsize=3, color=[f"C{i}" for i in x])
        ax.set_xticks(x, present, rotation=30, ha="right")
        ax.set_title(f"random scenes: mean {label} (95 % bootstrap)", fontsize=9)
        if log:
            ax.set_yscale("log")
    fig.tight_layout()
    return fig


STUDY = Study(
    name="baselines",
    description="the paper's TSM against a CBF safety filter, PD, Khatib's field and nonlinear MPC, on the same scenes",
    cases=cases,
    evaluate=evaluate,
    tabulate=tabulate,
    figure=figure,
    chunk_size=32,
)

#: Run the whole study in this process: ``run(quick=True, engine='batch')``.
run = quick_runner(STUDY)
