"""Study 5, robustness: random initial velocities near obstacles (paper section 6 and the 7.1 remark).

Before the tracking mode the robot is not steered, so a poor initial velocity
can carry it into an obstacle. The paper says raising ``K`` widens the range of
safe initial velocities but that scaling ``beta`` down near obstacles helps
more; it gives no numbers. This study measures both.

One robot (radius 0.25) in the paper's geometry (``paper-7.1``: walls at
``x, y = +-6``, a disc of radius 0.5 at the origin, paper potential,
``lambda = 0.1``, ``m/n = 3/5``, capture radius 0.1) starts

``wall``
    at ``(5.25, -3.5)``, 0.5 from the wall ``x = 6``, its target on the
    circle of radius 2 starting at the point nearest the robot (as in 7.1);
``obstacle``
    at ``(1.15, 0)``, 0.4 from the origin disc, its target on the same
    circle starting at ``(-2, 0)``, behind the disc (as in 7.2);

with a seeded random initial velocity (speed uniform in ``[0, V_MAX]``,
heading uniform). The same velocities are used for every setting (common
random numbers), which makes the comparisons paired. A run succeeds if it
converges without a collision within the horizon. Rates carry 95 % Wilson
intervals. Settings: ``K`` and the ``beta`` scaling rule
(:class:`~tsm_analysis.core.scaling.ClearanceScaling`, distance ``D``).

Why scaling can hurt (a reading of the law, not a measured decomposition).
Before the tracking mode the radial law is ``u_r = -K sgn(S1) - beta_r'
r^(m/n) - beta_r (m/n) r^((m-n)/n) r'``. For a robot moving outward (``r' >
0``) towards a wall beyond it, the last term brakes it in proportion to
``beta_r``; scaling ``beta`` towards 0 at the wall weakens it, and the
product-rule term ``sigma'(c) c' beta_r r^(m/n)`` (``c' < 0``) pushes outwards:
the law keeps ``S1' = -K`` while ``S1 = r' + sigma beta_r r^(m/n)`` falls
with ``sigma``, by raising ``r''``. The table says how much this matters
against ``K``.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import pandas as pd

from tsm_analysis.core.targets import CircleTarget
from tsm_analysis.engines import run_scenarios
from tsm_analysis.scenario import RobotSpec, Scenario, load_scenario
from tsm_analysis.studies.runner import quick_runner
from tsm_analysis.studies.stats import wilson_interval
from tsm_analysis.studies.study import Study

STARTS = {
    "wall": ((5.25, -3.5), CircleTarget((0.0, 0.0), 2.0, 0.2, float(np.arctan2(-3.5, 5.25)))),
    "obstacle": ((1.15, 0.0), CircleTarget((0.0, 0.0), 2.0, 0.2, float(np.pi))),
}
V_MAX = 4.0
SEED = 20040707
#: The ``beta`` scaling rules compared: (rule, scaling distance D).
RULES = (("none", 1.0), ("clearance", 0.5), ("clearance", 1.0))
#: The setting the others are compared with.
BASELINE_K = 1.0


@dataclass(frozen=True)
class RobustCase:
    """One seeded run of the robustness study.

    Parameters
    ----------
    start : {'wall', 'obstacle'}
        Where the robot starts.
    K : float
        Reaching gain.
    scaling : {'none', 'clearance'}
        The ``beta`` scaling rule.
    distance : float
        Its scaling distance ``D``.
    sample : int
        Index of the random initial velocity.
    h, horizon : float
        Sample time and simulated time.
    """

    start: str
    K: float
    scaling: str
    distance: float
    sample: int
    h: float = 2e-3
    horizon: float = 10.0


def initial_velocity(start: str, sample: int, seed: int = SEED) -> tuple[float, float]:
    """The seeded random initial velocity of a sample.

    Parameters
    ----------
    start : str
        Start name (one stream per start).
    sample : int
        Sample index, >= 0.
    seed : int
        Master seed.

    Returns
    -------
    tuple of float
        Velocity with speed uniform in ``[0, V_MAX]`` and uniform heading.
    """
    if start not in STARTS:
        raise ValueError(f"start: expected one of {sorted(STARTS)}, got {start!r}")
    if sample < 0:
        raise ValueError(f"sample: expected an index >= 0, got {sample}")
    rng = np.random.default_rng([seed, sorted(STARTS).index(start), sample])
    speed, heading = rng.uniform(0.0, V_MAX), rng.uniform(0.0, 2 * np.pi)
    return float(speed * np.cos(heading)), float(speed * np.sin(heading))


def scenario_for(case: RobustCase) -> Scenario:
    """The scene of a case: ``paper-7.1``'s geometry, one robot.

    Parameters
    ----------
    case : RobustCase
        The case.

    Returns
    -------
    Scenario
        The validated scene.
    """
    base = load_scenario("paper-7.1")
    position, target = STARTS[case.start]
    robot = RobotSpec("robot1", position, initial_velocity(case.start, case.sample), target, base.robots[0].radius)
    return base.replace(
        name=f"robust_{case.start}",
        robots=(robot,),
        controller=dataclasses.replace(base.controller, K=case.K),
        field=dataclasses.replace(base.field, b_scaling=case.scaling, scaling_distance=case.distance),
        simulation=dataclasses.replace(base.simulation, h=case.h, horizon=case.horizon),
    )


def evaluate(chunk: list[RobustCase], engine: str = "batch") -> list[dict]:
    """Simulate a chunk of seeded runs.

    Parameters
    ----------
    chunk : list of RobustCase
        Cases.
    engine : {'batch', 'control'}
        Simulation engine.

    Returns
    -------
    list of dict
        One row per run: ``start, K, rule, sample``, the initial speed,
        ``status``, ``success`` (converged, no collision), ``collision``,
        ``convergence_time`` and ``min_clearance``.
    """
    # Both engines honour field.b_scaling (the batch engine wraps its stacked field).
    results = run_scenarios([scenario_for(c) for c in chunk], engine)
    rows = []
    for case, res in zip(chunk, results, strict=True):
        met = res.metrics["robot1"]
        v = initial_velocity(case.start, case.sample)
        rows.append(
            {
                "start": case.start,
                "K": case.K,
                "rule": rule_name(case.scaling, case.distance),
                "sample": case.sample,
                "speed": float(np.hypot(*v)),
                "status": met["status"],
                "success": met["status"] == "converged",
                "collision": met["status"] == "collision",
                "convergence_time": np.nan if met["convergence_time"] is None else met["convergence_time"],
                "min_clearance": met["min_clearance"],
            }
        )
    return rows


def cases(quick: bool) -> list[RobustCase]:
    """The runs of the study.

    Parameters
    ----------
    quick : bool
        Quick size: 12 samples per setting, ``K`` in {1, 4}, no scaling
        and ``D = 1``.

    Returns
    -------
    list of RobustCase
        Full size: 1000 samples per setting, ``K`` in {0.5, 1, 2, 4}, every
        rule of :data:`RULES`; both starts; ``h = 4e-3``, 10 s.
    """
    if quick:
        Ks, rules, n = (1.0, 4.0), (RULES[0], RULES[2]), 12
    else:
        Ks, rules, n = (0.5, 1.0, 2.0, 4.0), RULES, 1000
    return [
        RobustCase(start, K, rule, D, i, 4e-3, 8.0 if quick else 10.0)
        for start in STARTS
        for K in Ks
        for rule, D in rules
        for i in range(n)
    ]


def rule_name(rule: str, distance: float) -> str:
    """A scaling rule's table label.

    Parameters
    ----------
    rule : {'none', 'clearance'}
        The rule.
    distance : float
        Its scaling distance.

    Returns
    -------
    str
        ``'none'`` or ``'clearance D=<distance>'``.
    """
    return "none" if rule == "none" else f"{rule} D={distance:g}"


def tabulate(rows: list[dict]) -> pd.DataFrame:
    """Success and collision rates per setting with 95 % Wilson intervals.

    Parameters
    ----------
    rows : list of dict
        From :func:`evaluate`.

    Returns
    -------
    pandas.DataFrame
        One row per ``(start, K, rule)``: ``runs``, ``successes``,
        ``success_rate``, ``success_low``, ``success_high``,
        ``collision_rate`` with its interval, ``median_convergence_time``
        and ``success_gain`` over the baseline (``K = BASELINE_K``, no scaling).
    """
    runs = pd.DataFrame(rows)
    out = []
    for (start, K, rule), grp in runs.groupby(["start", "K", "rule"]):
        n, k, c = len(grp), int(grp["success"].sum()), int(grp["collision"].sum())
        (s_lo,), (s_hi,) = (np.atleast_1d(x) for x in wilson_interval(k, n))
        (c_lo,), (c_hi,) = (np.atleast_1d(x) for x in wilson_interval(c, n))
        out.append(
            {
                "start": start,
                "K": K,
                "rule": rule,
                "runs": n,
                "successes": k,
                "success_rate": k / n,
                "success_low": float(s_lo),
                "success_high": float(s_hi),
                "collision_rate": c / n,
                "collision_low": float(c_lo),
                "collision_high": float(c_hi),
                "median_convergence_time": float(grp["convergence_time"].median()),
            }
        )
    table = pd.DataFrame(out)
    table["success_gain"] = np.nan
    for _start, grp in table.groupby("start"):
        base = grp[(grp["K"] == BASELINE_K) & (grp["rule"] == "none")]
        if len(base):
            table.loc[grp.index, "success_gain"] = grp["success_rate"] - float(base["success_rate"].iloc[0])
    return table


def verdict(table: pd.DataFrame) -> str:
    """Which remedy helps more, read off the table.

    Compares, for each start, the setting with the largest success gain from
    raising ``K`` (no scaling) with the best scaling rule at ``K = BASELINE_K``;
    one helps more only if its 95 % interval lies wholly above the other's.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`tabulate`.

    Returns
    -------
    str
        One sentence per start with both gains.
    """
    lines = []
    for start, grp in table.groupby("start"):
        raise_k = grp[(grp["rule"] == "none") & (grp["K"] > BASELINE_K)]
        scaled = grp[(grp["rule"] != "none") & (grp["K"] == BASELINE_K)]
        if raise_k.empty or scaled.empty:
            lines.append(f"{start}: not enough settings to compare")
            continue
        best_k = raise_k.loc[raise_k["success_gain"].idxmax()]
        best_s = scaled.loc[scaled["success_gain"].idxmax()]
        g_k, g_s = float(best_k["success_gain"]), float(best_s["success_gain"])
        if best_s["success_low"] > best_k["success_high"]:
            better = "scaling beta helps more"
        elif best_k["success_low"] > best_s["success_high"]:
            better = "raising K helps more"
        else:
            better = "no significant difference (the 95 % intervals overlap)"
        lines.append(
            f"{start}: raising K to {best_k['K']:g} changes success by {g_k:+.3f}, "
            f"{best_s['rule']} by {g_s:+.3f} (K={BASELINE_K:g}): {better}"
        )
    return "; ".join(lines)


def figure(table: pd.DataFrame):
    """Success and collision rates against ``K``, with and without scaling.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`tabulate`.

    Returns
    -------
    matplotlib.figure.Figure
        One panel per start; error bars are 95 % Wilson intervals.
    """
    import matplotlib.pyplot as plt

    starts = sorted(table["start"].unique())
    fig, axes = plt.subplots(1, len(starts), figsize=(6.5 * len(starts), 4.8), squeeze=False)
    for ax, start in zip(axes[0], starts, strict=True):
        grp = table[table["start"] == start]
        for rule, sub in grp.groupby("rule"):
            sub = sub.sort_values("K")
            err = [sub["success_rate"] - sub["success_low"], sub["success_high"] - sub["success_rate"]]
            ax.errorbar(sub["K"], sub["success_rate"], yerr=err, marker="o", capsize=3, label=f"success, {rule}")
            cerr = [sub["collision_rate"] - sub["collision_low"], sub["collision_high"] - sub["collision_rate"]]
            ax.errorbar(
                sub["K"], sub["collision_rate"], yerr=cerr, marker="x", ls="--", capsize=3, label=f"collision, {rule}"
            )
        ax.set_xscale("log")
        ax.set_ylim(-0.02, 1.02)
        ax.set_xlabel("reaching gain K")
        ax.set_ylabel("rate (95 % Wilson interval)")
        ax.set_title(f"start near the {start}, n = {int(grp['runs'].max())} per setting")
        ax.legend(fontsize=7)
    fig.suptitle(verdict(table), fontsize=8)
    fig.tight_layout()
    return fig


STUDY = Study(
    name="robustness",
    description="success rate from random initial velocities near obstacles, against K and beta scaling",
    cases=cases,
    evaluate=evaluate,
    tabulate=tabulate,
    figure=figure,
)

#: Run the whole study in this process: ``run(quick=True, engine='batch')``.
run = quick_runner(STUDY)
