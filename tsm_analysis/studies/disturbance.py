"""The disturbance study: matched disturbances and actuator limits (``tsm-analysis sweep disturbance``).

Sliding-mode control is robust to a matched disturbance ``|d| <= D < K``:
each component of ``S`` still falls at ``K - D`` at least, so the reaching
time is at most ``|S_i(0)| / (K - D)`` and the surface, once reached, is
held (``theory.disturbed_reaching_time_bound``); with ``D > K`` nothing is
promised. An actuator that saturates below what the law commands (its
switching gain ``K`` plus the equivalent control that keeps the robot on
the surface) cannot hold the surface, and the finite-time property is lost.
This study measures both, in the sampled loop (``h = 1e-3``), on three kinds
of scene:

``directionless``
    A robot at rest 5 from a stationary target, ``beta_r = 1`` (the built-in
    ``directionless`` scene): its motion is radial, so the disturbance
    ``worst`` (constant, outward along the radius, size ``D``) is the one the
    bound is sharp for; ``random`` samples as below.
``paper``
    The paper's examples 7.1-7.3 under assumption set A.
``random``
    Seeded random scenes of the paper's kind (``studies.surfaces.draw_scene``).

Two axes: ``disturbance`` (``D / K`` from :data:`D_LEVELS`, a seeded
piecewise-constant disturbance uniform in ``|d| <= D`` over pieces of
:data:`HOLD` seconds, one seed per sample), and ``saturation`` (the norm of
the applied acceleration bounded at ``u_max / K`` from :data:`U_LEVELS`;
its no-limit point is the ``D = 0`` run). Per robot: status, reaching and convergence times, and the
reaching bound ``max_i |S_i(0)| / (K - D)`` where ``D < K``. The
convergence time is paired with the same robot's run at ``D = 0`` and no
limit (common scenes and seeds), so the table gives how much each level
slows convergence. Rates carry 95 % Wilson intervals, means 95 % bootstrap
intervals.
"""

from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass

import numpy as np
import pandas as pd

from tsm_analysis import theory
from tsm_analysis.engines import run_scenarios
from tsm_analysis.scenario import ActuatorSpec, DisturbanceSpec, Scenario, load_scenario
from tsm_analysis.scenario.edit import with_settings
from tsm_analysis.scenario.validate import DisturbanceWarning
from tsm_analysis.studies.runner import quick_runner
from tsm_analysis.studies.stats import mean_interval, wilson_interval
from tsm_analysis.studies.study import Study
from tsm_analysis.studies.surfaces import draw_scene

#: Disturbance bounds ``D / K``.
D_LEVELS = (0.0, 0.25, 0.5, 0.75, 0.9, 1.1, 1.5)
#: Actuator limits ``u_max / K`` (no limit is the ``D = 0`` run).
U_LEVELS = (3.0, 2.0, 1.5, 1.2, 1.0, 0.8)
#: Length of a piece of the random disturbance, s.
HOLD = 0.25
#: Sample time and horizon of every run.
H, HORIZON = 1e-3, 12.0
SEED = 2004
PAPER_EXAMPLES = ("paper-7.1", "paper-7.2", "paper-7.3")
#: The outward radial direction of the directionless scene (robot at (3, 4), target at 0).
OUTWARD = (0.6, 0.8)
#: Slack on the reaching bound for the sampled loop (its band and the step of the last sample).
BOUND_SLACK = 1.01


@dataclass(frozen=True)
class DisturbanceCase:
    """One run of the disturbance study.

    Parameters
    ----------
    kind : {'directionless', 'paper', 'random'}
        The kind of scene.
    index : int
        Which scene of the kind (the example's index for ``paper``).
    axis : {'disturbance', 'saturation'}
        What is varied.
    level : float
        ``D / K`` or ``u_max / K``.
    sample : int
        Seed of the random disturbance (``disturbance`` axis); ``-1`` is the
        ``worst`` (constant outward) disturbance of the directionless scene.
    horizon : float
        Simulated time.
    """

    kind: str
    index: int
    axis: str
    level: float
    sample: int = 0
    horizon: float = HORIZON


def base_scene(kind: str, index: int, horizon: float = HORIZON) -> Scenario:
    """The undisturbed scene of a case, at the study's ``h``.

    Parameters
    ----------
    kind : {'directionless', 'paper', 'random'}
        Scene kind.
    index : int
        Scene index within the kind.
    horizon : float
        Simulated time.

    Returns
    -------
    Scenario
        The scene.
    """
    if kind == "directionless":
        sc = load_scenario("directionless")
    elif kind == "paper":
        sc = load_scenario(PAPER_EXAMPLES[index])
    elif kind == "random":
        sc = draw_scene(index, SEED)
    else:
        raise ValueError(f"kind: expected 'directionless', 'paper' or 'random', got {kind!r}")
    return with_settings(sc, h=H, horizon=horizon)


def scene(case: DisturbanceCase) -> Scenario:
    """The scene of a case: the base scene with its disturbance or actuator limit.

    Parameters
    ----------
    case : DisturbanceCase
        The case.

    Returns
    -------
    Scenario
        Every robot disturbed (or limited) alike, each with its own seed.
        ``D = 0`` is a random disturbance of bound 0 (zero, bit for bit), so
        it is advanced in one batch with the disturbed runs.
    """
    sc = base_scene(case.kind, case.index, case.horizon)
    K = sc.controller.K
    robots = []
    for j, rob in enumerate(sc.robots):
        if case.axis == "disturbance":
            D = case.level * K
            if case.sample < 0:
                spec = DisturbanceSpec(kind="constant", value=(D * OUTWARD[0], D * OUTWARD[1]))
            else:
                seed = int(np.random.SeedSequence([SEED, case.index, case.sample, j]).generate_state(1)[0])
                spec = DisturbanceSpec(kind="random", bound=D, hold=HOLD, seed=seed)
            robots.append(dataclasses.replace(rob, disturbance=spec))
        elif case.axis == "saturation":
            robots.append(dataclasses.replace(rob, actuator=ActuatorSpec(u_max=case.level * K)))
        else:
            raise ValueError(f"axis: expected 'disturbance' or 'saturation', got {case.axis!r}")
    with warnings.catch_warnings():
        # D = 0 and D >= K are levels of the study, not slips in a scene file.
        warnings.simplefilter("ignore", DisturbanceWarning)
        return sc.replace(robots=tuple(robots))


def reaching_bound(S1: float, S2: float, K: float, D: float) -> float:
    """``max(|S1(0)|, |S2(0)|) / (K - D)``, or NaN where ``D >= K`` (no bound).

    Parameters
    ----------
    S1, S2 : float
        The surface at the start.
    K, D : float
        Gain and disturbance bound.

    Returns
    -------
    float
        The bound.
    """
    if D >= K:
        return float("nan")
    return float(theory.disturbed_reaching_time_bound(max(abs(S1), abs(S2)), K, D))


def evaluate(chunk: list[DisturbanceCase], engine: str = "batch") -> list[dict]:
    """Simulate a chunk of cases, one row per robot.

    Parameters
    ----------
    chunk : list of DisturbanceCase
        Cases.
    engine : {'batch', 'control'}
        Simulation engine.

    Returns
    -------
    list of dict
        ``kind, index, axis, level, sample, robot, status, converged,
        reaching_time, convergence_time, bound`` (NaN where none), ``horizon``.
    """
    scenes = [scene(c) for c in chunk]
    results = run_scenarios(scenes, engine)
    rows = []
    for case, sc, res in zip(chunk, scenes, results, strict=True):
        K = sc.controller.K
        for rob in sc.robots:
            met, tr = res.metrics[rob.name], res.robot(rob.name)
            D = case.level * K if case.axis == "disturbance" else 0.0
            rows.append(
                {
                    "kind": case.kind,
                    "index": case.index,
                    "axis": case.axis,
                    "level": case.level,
                    "sample": case.sample,
                    "robot": rob.name,
                    "status": met["status"],
                    "converged": met["status"] == "converged",
                    "reaching_time": np.nan if met["reaching_time"] is None else met["reaching_time"],
                    "convergence_time": np.nan if met["convergence_time"] is None else met["convergence_time"],
                    "bound": reaching_bound(float(tr.S1[0]), float(tr.S2[0]), K, D),
                    "horizon": case.horizon,
                }
            )
    return rows


def cases(quick: bool) -> list[DisturbanceCase]:
    """The runs of the study.

    Parameters
    ----------
    quick : bool
        Quick size: the directionless scene, example 7.1 and two one-robot
        random scenes, one random disturbance per level, ``D / K`` in
        {0, 0.5, 1.5} and ``u_max / K`` in {1.5, 0.8}, 8 s.

    Returns
    -------
    list of DisturbanceCase
        Full size: every level; 16 random disturbances per level on the
        directionless and paper scenes, 2 on each of 64 random scenes; the
        worst disturbance on the directionless scene; every limit once per
        scene; 12 s.
    """
    d_levels = (0.0, 0.5, 1.5) if quick else D_LEVELS
    u_levels = (1.5, 0.8) if quick else U_LEVELS
    samples, per_scene, horizon = (1, 1, 8.0) if quick else (16, 2, HORIZON)
    examples = (0,) if quick else range(len(PAPER_EXAMPLES))
    # Even indices of draw_scene are one-robot scenes: the quick ones share one batch.
    scenes = (0, 2) if quick else range(64)
    sites = [("directionless", 0)] + [("paper", i) for i in examples]
    out = [DisturbanceCase("directionless", 0, "disturbance", D, -1, horizon) for D in d_levels]
    for kind, index in sites:
        out += [
            DisturbanceCase(kind, index, "disturbance", D, s, horizon)
            for D in d_levels
            for s in range(samples if D > 0 else 1)  # every seed of D = 0 is the same run
        ]
    out += [
        DisturbanceCase("random", i, "disturbance", D, s, horizon)
        for i in scenes
        for D in d_levels
        for s in range(per_scene if D > 0 else 1)
    ]
    sites += [("random", i) for i in scenes]
    out += [DisturbanceCase(kind, index, "saturation", u, 0, horizon) for kind, index in sites for u in u_levels]
    return out


def tabulate(rows: list[dict]) -> pd.DataFrame:
    """The per-robot rows, with the reaching verdict and each robot's slowdown.

    The saturation axis's no-limit point (``u_max / K = inf``) is the
    ``D = 0`` run of sample 0, the same simulation, repeated under that axis.

    Parameters
    ----------
    rows : list of dict
        From :func:`evaluate`.

    Returns
    -------
    pandas.DataFrame
        The rows plus ``within_bound`` (the robot reached the surface, or
        captured its target first, within ``1.01 x`` the bound; NaN where
        there is no bound, or the bound lies beyond the horizon and the robot
        has not reached yet) and ``slowdown`` (convergence time over the same
        robot's at ``D = 0``, no limit; NaN unless both converged).
    """
    table = pd.DataFrame(rows)
    key = ["kind", "index", "robot"]
    base = table[(table["axis"] == "disturbance") & (table["level"] == 0.0) & (table["sample"] == 0)]
    table = pd.concat([table, base.assign(axis="saturation", level=float("inf"))], ignore_index=True)
    # A robot captured before it reached the surface has met the bound's promise too.
    first = np.fmin(table["reaching_time"].to_numpy(float), table["convergence_time"].to_numpy(float))
    bound = table["bound"].to_numpy(float)
    undecided = np.isnan(bound) | (np.isnan(first) & (bound > table["horizon"].to_numpy(float)))
    table["within_bound"] = np.where(undecided, np.nan, (first <= BOUND_SLACK * bound).astype(float))
    reference = base.set_index(key)["convergence_time"]
    ref = reference.reindex(pd.MultiIndex.from_frame(table[key])).to_numpy(float)
    table["slowdown"] = table["convergence_time"].to_numpy(float) / ref
    return table


def summary(table: pd.DataFrame) -> pd.DataFrame:
    """Rates and means per kind of scene, axis and level, with 95 % intervals.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`tabulate`.

    Returns
    -------
    pandas.DataFrame
        ``kind, axis, level, robots``, ``converged`` with its Wilson
        interval, ``within_bound`` (share of robots whose reaching time is
        inside the bound, where ``D < K``), and the mean ``slowdown`` with
        its bootstrap interval.
    """
    out = []
    for (kind, axis, level), grp in table.groupby(["kind", "axis", "level"], sort=False):
        n, k = len(grp), int(grp["converged"].sum())
        lo, hi = wilson_interval(k, n)
        bounded = grp["within_bound"].dropna()
        slow, slow_lo, slow_hi = mean_interval(grp["slowdown"].to_numpy(float))
        out.append(
            {
                "kind": kind,
                "axis": axis,
                "level": level,
                "robots": n,
                "converged": k / n,
                "converged_low": float(lo),
                "converged_high": float(hi),
                "within_bound": float(bounded.mean()) if len(bounded) else float("nan"),
                "slowdown": slow,
                "slowdown_low": slow_lo,
                "slowdown_high": slow_hi,
                "mean_reaching_time": float(grp["reaching_time"].mean()),
            }
        )
    return pd.DataFrame(out).sort_values(["axis", "kind", "level"], kind="stable").reset_index(drop=True)


def summary_markdown(summary_table: pd.DataFrame) -> str:
    """The summary as a Markdown table (the report's disturbance section).

    Parameters
    ----------
    summary_table : pandas.DataFrame
        From :func:`summary`.

    Returns
    -------
    str
        One line per row; intervals in brackets; ``-`` where undefined.
    """

    def num(x: float, fmt: str = ".2f") -> str:
        return "-" if not np.isfinite(x) else format(x, fmt)

    lines = [
        "| axis | scenes | level | robots | converged [95 %] | reaching within bound | slowdown [95 %] |",
        "|---|---|---|---|---|---|---|",
    ]
    for row in summary_table.itertuples():
        name = "D/K" if row.axis == "disturbance" else "u_max/K"
        lines.append(
            f"| {row.axis} | {row.kind} | {name} = {row.level:g} | {row.robots} "
            f"| {row.converged:.2f} [{row.converged_low:.2f}, {row.converged_high:.2f}] "
            f"| {num(row.within_bound)} "
            f"| {num(row.slowdown)} [{num(row.slowdown_low)}, {num(row.slowdown_high)}] |"
        )
    return "\n".join(lines) + "\n"


def figure(table: pd.DataFrame):
    """Convergence rate and slowdown against ``D / K`` and against ``u_max / K``.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`tabulate`.

    Returns
    -------
    matplotlib.figure.Figure
        Two columns (the axes), two rows (converged share, mean slowdown),
        one line per kind of scene; error bars are 95 % intervals.
    """
    import matplotlib.pyplot as plt

    summ = summary(table)
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex="col")
    for col, (axis, label) in enumerate((("disturbance", "D / K"), ("saturation", "u_max / K (inf: no limit)"))):
        part = summ[summ["axis"] == axis]
        for kind, sub in part.groupby("kind"):
            x = sub["level"].to_numpy(float)
            x = np.where(np.isinf(x), np.nanmax(x[np.isfinite(x)], initial=1.0) * 1.5, x)
            order = np.argsort(x)
            x, sub = x[order], sub.iloc[order]
            err = [sub["converged"] - sub["converged_low"], sub["converged_high"] - sub["converged"]]
            axes[0, col].errorbar(x, sub["converged"], yerr=err, marker="o", capsize=3, label=kind)
            serr = [sub["slowdown"] - sub["slowdown_low"], sub["slowdown_high"] - sub["slowdown"]]
            axes[1, col].errorbar(x, sub["slowdown"], yerr=serr, marker="o", capsize=3, label=kind)
        if axis == "disturbance":
            for ax in axes[:, col]:
                ax.axvline(1.0, color="0.5", ls=":", lw=1)
        axes[0, col].set_ylim(-0.02, 1.02)
        axes[0, col].set_ylabel("converged (95 % Wilson)")
        axes[1, col].set_ylabel("convergence time / undisturbed (95 % bootstrap)")
        axes[1, col].set_xlabel(label)
        axes[0, col].set_title(f"{axis}: sampled loop, h = {H:g}")
        axes[0, col].legend(fontsize=8)
    fig.tight_layout()
    return fig


STUDY = Study(
    name="disturbance",
    description="reaching, convergence and success against a matched disturbance D/K and an actuator limit u_max/K",
    cases=cases,
    evaluate=evaluate,
    tabulate=tabulate,
    figure=figure,
)

#: Run the whole study in this process: ``run(quick=True, engine='batch')``.
run = quick_runner(STUDY)
