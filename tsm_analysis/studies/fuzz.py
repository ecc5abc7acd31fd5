"""The random-scene fuzz: valid scenes of every kind, run on the batch engine, checked for what must not happen.

``tsm-analysis fuzz --scenes N --seed S`` (or ``tsm-analysis sweep fuzz``)
draws ``N`` valid scenes from seed ``S``: 1-3 robots (radius 0-0.3), 0-5
discs, 0-4 walls, every target kind, ``K`` in 0.2-5, every ``(m, n)`` with
``2m > n`` and ``n <= 9``, every switching law, field kind and ``beta``
scaling, oracle or Kalman targets (``kf-cv``, ``kf-ca``, with drop-outs and
line of sight), feed-forward on or off, ``h`` from 5e-4 to 5e-3. Scenes come in
families of :data:`FAMILY_SIZE` that share what the batch engine needs equal
(robot, wall and disc counts, field, estimators, ``h``, horizon, exponents,
law) and differ in everything else, so each family is advanced as one batch.

Each robot of each scene gets one row: its status and metrics, and the checks

``exception``
    the engine raised (the message);
``non_finite``
    some recorded signal is not finite;
``blowup_1e3``, ``blowup_1e6``
    peak ``|a|`` above 1e3, 1e6 (reported for robots that did not touch a wall);
``tunnelled``
    an independent swept check of the recorded positions finds a step whose
    straight path passes through an obstacle or another robot by more than
    ``TUNNEL_TOLERANCE`` while the robot was not stopping there;
``moved_after_halt``
    a stopped robot was commanded or moved again;
``lost_after_capture``
    it entered the capture disc and ended outside it;
``converged_outside``
    ``converged`` yet ending outside the capture disc (must never happen).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from tsm_analysis.core.sliding import SWITCHING, SWITCHING_LAWS
from tsm_analysis.core.targets import CircleTarget, LineTarget, StationaryTarget, WaypointTarget
from tsm_analysis.engines import run_scenarios, simulate_batch
from tsm_analysis.results import SimulationResult
from tsm_analysis.scenario import (
    ControllerSpec,
    DiscSpec,
    EstimatorSpec,
    FieldSpec,
    RobotSpec,
    Scenario,
    SimulationSpec,
)
from tsm_analysis.scenario.library import window_walls
from tsm_analysis.studies.runner import quick_runner
from tsm_analysis.studies.stats import seeded_rng, wilson_interval
from tsm_analysis.studies.study import Study

#: Scenes of one shape in a row (one batch each).
FAMILY_SIZE = 64
#: Scenes of the quick and full sizes.
QUICK_SCENES, FULL_SCENES = 256, 100_000
DEFAULT_SEED = 2004
#: Every exponent the fuzz draws: ``1 <= m < n <= 9`` with ``2m > n``.
EXPONENTS = tuple((m, n) for n in range(2, 10) for m in range(1, n) if 2 * m > n)
STEPS = (5e-4, 1e-3, 2e-3, 5e-3)
HORIZONS = (2.0, 4.0)
FIELDS = ("directionless", "paper", "corrected")
ESTIMATORS = ("oracle", "oracle", "kf-cv", "kf-ca")
HALF_WIDTH = 6.0
#: How far inside an obstacle a recorded step may pass before it counts as tunnelling.
TUNNEL_TOLERANCE = 1e-6
#: Peak commands reported as blow-ups.
BLOWUP_LEVELS = (1e3, 1e6)


@dataclass(frozen=True)
class FuzzCase:
    """One scene of the fuzz: drawn from ``seed``, in family ``index // FAMILY_SIZE``.

    Parameters
    ----------
    seed : int
        The fuzz's seed.
    index : int
        The scene's index.
    """

    seed: int
    index: int


@dataclass(frozen=True)
class Shape:
    """What the scenes of one family share (the batch engine's shape)."""

    robots: int
    walls: int
    discs: int
    field: str
    scaling: str
    estimators: tuple[str, ...]
    h: float
    horizon: float
    m: int
    n: int
    switching: str
    feedforward: bool


def draw_shape(seed: int, family: int) -> Shape:
    """The shape of a family.

    Parameters
    ----------
    seed, family : int
        The fuzz's seed and the family number.

    Returns
    -------
    Shape
        Counts, field, estimators, step, horizon, exponents, law.
    """
    g = seeded_rng(seed, family)
    robots = int(g.integers(1, 4))
    m, n = EXPONENTS[int(g.integers(len(EXPONENTS)))]
    return Shape(
        robots=robots,
        walls=int(g.integers(0, 5)),
        discs=int(g.integers(0, 6)),
        field=str(g.choice(FIELDS)),
        scaling=str(g.choice(["none", "none", "clearance"])),
        estimators=tuple(str(g.choice(ESTIMATORS)) for _ in range(robots)),
        h=float(g.choice(STEPS)),
        horizon=float(g.choice(HORIZONS)),
        m=int(m),
        n=int(n),
        switching=str(g.choice(list(SWITCHING_LAWS))),
        feedforward=bool(g.integers(0, 2)),
    )


def _target(g: np.random.Generator, horizon: float):
    kind = int(g.integers(4))
    xy = lambda: tuple(float(x) for x in g.uniform(-4.0, 4.0, 2))  # noqa: E731
    if kind == 0:
        return StationaryTarget(xy())
    if kind == 1:
        return CircleTarget(xy(), float(g.uniform(0.0, 2.0)), float(g.uniform(-1.0, 1.0)), float(g.uniform(0, 6.3)))
    if kind == 2:
        return LineTarget(xy(), tuple(float(x) for x in g.uniform(-1.0, 1.0, 2)))
    count = int(g.integers(2, 5))
    points = [xy() for _ in range(count)]
    # Each leg at 0.2-3 m/s, as a target a robot could follow: its corners are the test.
    legs = [np.hypot(b[0] - a[0], b[1] - a[1]) / g.uniform(0.2, 3.0) for a, b in zip(points, points[1:], strict=False)]
    times = float(g.uniform(0.0, horizon / 2)) + np.concatenate([[0.0], np.cumsum(np.maximum(legs, 1e-2))])
    return WaypointTarget(tuple(points), tuple(float(t) for t in times))


def draw_scene(case: FuzzCase) -> Scenario:
    """A valid scene of the case's family, drawn from its seed.

    Parameters
    ----------
    case : FuzzCase
        The case.

    Returns
    -------
    Scenario
        Robots, obstacles and settings drawn until the scene is valid (no
        robot starts inside an obstacle or another robot).
    """
    shape = draw_shape(case.seed, case.index // FAMILY_SIZE)
    g = seeded_rng(case.seed, case.index // FAMILY_SIZE, case.index)
    K = float(g.uniform(0.2, 5.0))
    phi = float(g.uniform(0.01, 0.2))  # drawn for every law, so the draws that follow are the same for each
    controller = ControllerSpec(
        K=K,
        m=shape.m,
        n=shape.n,
        switching=shape.switching,
        phi=phi if SWITCHING[shape.switching].boundary_layer else ControllerSpec.phi,  # a layer only where read
        feedforward=shape.feedforward,
    )
    field = FieldSpec(
        kind=shape.field,
        beta_r=float(g.uniform(0.2, 2.0)),
        lam=float(g.uniform(0.01, 0.5)),
        wall_distance=str(g.choice(["abs", "square"])),
        b_scaling=shape.scaling,
        scaling_distance=float(g.uniform(0.2, 2.0)),
    )
    # A capture radius the sampled law can resolve: above the hold radius 30 K h^2.
    capture = float(max(g.uniform(1e-3, 0.1), 60.0 * controller.K * shape.h**2))
    simulation = SimulationSpec(h=shape.h, horizon=shape.horizon, capture_radius=capture)
    for _attempt in range(200):
        robots = []
        for k in range(shape.robots):
            kind = shape.estimators[k]
            estimator = EstimatorSpec()
            if kind != "oracle":
                estimator = EstimatorSpec(
                    kind=kind,
                    process_noise=float(10 ** g.uniform(-3, 0)),
                    measurement_std=float(10 ** g.uniform(-3, -1)),
                    seed=int(g.integers(0, 2**31)),
                    dropout_windows=((0.5, 0.7),) if g.random() < 0.3 else (),
                    line_of_sight=bool(g.random() < 0.3),
                )
            robots.append(
                RobotSpec(
                    f"robot{k + 1}",
                    tuple(float(x) for x in g.uniform(-5.0, 5.0, 2)),
                    tuple(float(x) for x in g.uniform(-3.0, 3.0, 2)),
                    _target(g, shape.horizon),
                    radius=float(g.uniform(0.0, 0.3)),
                    estimator=estimator,
                )
            )
        discs = tuple(
            DiscSpec(tuple(float(x) for x in g.uniform(-4.5, 4.5, 2)), float(g.uniform(0.1, 1.0)))
            for _ in range(shape.discs)
        )
        try:
            return Scenario(
                f"fuzz-{case.seed}-{case.index}",
                tuple(robots),
                discs=discs,
                walls=window_walls(HALF_WIDTH, shape.walls),
                controller=controller,
                field=field,
                simulation=simulation,
            )
        except ValueError:
            continue  # a robot inside an obstacle, or a hidden first measurement: draw again
    raise RuntimeError(f"case {case}: no valid scene in 200 draws")


def cases(quick: bool, scenes: int | None = None, seed: int = DEFAULT_SEED) -> list[FuzzCase]:
    """The fuzz's cases.

    Parameters
    ----------
    quick : bool
        ``QUICK_SCENES`` scenes instead of ``FULL_SCENES``.
    scenes : int, optional
        An explicit number of scenes (overrides `quick`).
    seed : int
        The fuzz's seed.

    Returns
    -------
    list of FuzzCase
        One per scene.
    """
    count = scenes if scenes is not None else (QUICK_SCENES if quick else FULL_SCENES)
    return [FuzzCase(seed, i) for i in range(count)]


def swept_overlap(result: SimulationResult, index: int) -> float:
    """How far a robot's recorded straight steps ran into an obstacle, from the samples alone.

    An independent check of the engines' contact rule: for every step
    ``k -> k + 1`` of robot `index` that does not end in its stop, the
    smallest clearance along the chord between the recorded positions to
    every wall (moved in by the robot's radius), disc (grown by it) and other
    robot (the relative chord of the two recorded motions).

    Parameters
    ----------
    result : SimulationResult
        The run.
    index : int
        Robot index.

    Returns
    -------
    float
        The deepest penetration found (0 when none).
    """
    sc = result.scenario
    me = sc.robots[index]
    tr = result.robot(me.name)
    moving = (tr.halted[:-1] < 0.5) & (tr.halt_at[:-1] > 1.0)
    if not moving.any():
        return 0.0
    p0, p1 = tr.position[:-1][moving], tr.position[1:][moving]
    worst = 0.0
    for w in sc.walls:
        n = np.asarray(w.normal)
        f0 = (p0 - w.point) @ n - me.radius
        f1 = (p1 - w.point) @ n - me.radius
        worst = max(worst, float(np.max(-np.minimum(f0, f1), initial=0.0)))
    segments = [(np.asarray(d.centre)[None, :], np.zeros(2)[None, :], d.radius + me.radius) for d in sc.discs]
    for j, other in enumerate(sc.robots):
        if j != index:
            o = result.robot(other.name)
            c0, c1 = o.position[:-1][moving], o.position[1:][moving]
            segments.append((c0, c1 - c0, other.radius + me.radius))
    for centre, centre_step, radius in segments:
        d0 = p0 - centre
        step = (p1 - p0) - centre_step
        ss = np.sum(step * step, axis=-1)
        s = np.clip(-np.sum(d0 * step, axis=-1) / np.where(ss > 0, ss, 1.0), 0.0, 1.0)
        closest = np.hypot(*(d0 + s[:, None] * step).T)
        worst = max(worst, float(np.max(radius - closest, initial=0.0)))
    return worst


#: Distance (scene units) within which a peak is "near" the target, an obstacle or another robot.
NEAR = 0.1
#: Causes of a large command, in the order :func:`peak_cause` tries them.
PEAK_CAUSES = ("at a hold", "in a fast orbit of the target", "near the target", "near a wall or disc",
               "near another robot", "at a field switch", "at the start", "elsewhere")  # fmt: skip
#: Share of the peak command that the polar frame's r theta'^2 and 2 r' theta' carry in an orbit's peak.
ORBIT_SHARE = 0.5
#: A step of beta_r or beta_theta above this share of its size (at least 1) is a switch of the direction field.
SWITCH_STEP = 0.01


def peak_cause(result: SimulationResult, index: int) -> tuple[str, float]:
    """Where a robot's largest command falls, measured from its trace at that sample.

    Parameters
    ----------
    result : SimulationResult
        The run.
    index : int
        The robot.

    Returns
    -------
    tuple of (str, float)
        The first of :data:`PEAK_CAUSES` that holds at the sample of the
        peak ``|a|`` (within twice the hold radius of the target; the
        polar frame's ``r theta'^2`` and ``2 r' theta'`` of the relative
        motion at least :data:`ORBIT_SHARE` of ``|a|``; within
        :data:`NEAR` of it, of a wall or disc (the clearance) or of another
        robot's surface; a step of ``beta_r`` or ``beta_theta`` into that
        sample above :data:`SWITCH_STEP` of its size; the first 5 samples),
        and the time of the peak.
    """
    sc = result.scenario
    rob = sc.robots[index]
    tr = result.robot(rob.name)
    peak = np.hypot(*tr.acceleration.T)
    k = int(np.argmax(peak))
    # The relative motion in polar form: r theta'^2 and 2 r' theta' are what a = (u_r - r theta'^2) e_r + ... adds.
    d, w = tr.position[k] - tr.target_position[k], tr.velocity[k] - tr.target_velocity[k]
    r = max(float(np.hypot(*d)), 1e-300)
    turn, closing = (d[0] * w[1] - d[1] * w[0]) / r**2, float(d @ w) / r
    orbit = float(np.hypot(r * turn**2, 2.0 * closing * turn))
    others = [
        float(np.hypot(*(tr.position[k] - result.robot(o.name).position[k]))) - rob.radius - o.radius
        for j, o in enumerate(sc.robots)
        if j != index
    ]
    previous = max(k - 1, 0)
    switched = any(
        abs(b[k] - b[previous]) > SWITCH_STEP * max(1.0, abs(b[previous])) for b in (tr.beta_r, tr.beta_theta)
    )
    tests = (
        tr.r[k] <= 2.0 * sc.hold_radius,
        orbit >= ORBIT_SHARE * peak[k],
        tr.r[k] < NEAR,
        tr.clearance[k] < NEAR,
        min(others, default=np.inf) < NEAR,
        switched,
        k < 5,
        True,
    )
    return next(cause for cause, hit in zip(PEAK_CAUSES, tests, strict=True) if hit), float(tr.time[k])


def robot_rows(case: FuzzCase, result: SimulationResult) -> list[dict]:
    """The checks of every robot of one run.

    Parameters
    ----------
    case : FuzzCase
        The case.
    result : SimulationResult
        Its run.

    Returns
    -------
    list of dict
        One row per robot (see the module docstring).
    """
    sc = result.scenario
    rows = []
    for i, rob in enumerate(sc.robots):
        m = result.metrics[rob.name]
        tr = result.robot(rob.name)
        stopped = np.flatnonzero(tr.halted > 0.5)
        after = slice(int(stopped[0]), None) if stopped.size else slice(0, 0)
        moved = bool(stopped.size) and (
            bool(np.any(tr.acceleration[after] != 0.0)) or bool(np.ptp(tr.position[after], axis=0).max() > 0.0)
        )
        eps = sc.simulation.capture_radius
        touched_wall = bool(sc.walls) and m["status"] == "collision" and _wall_gap(sc, i, tr.position[-1]) < 1e-9
        overlap = swept_overlap(result, i)
        cause, peak_time = peak_cause(result, i)
        rows.append(
            {
                "index": case.index,
                "seed": case.seed,
                "robot": rob.name,
                "robots": len(sc.robots),
                "walls": len(sc.walls),
                "discs": len(sc.discs),
                "field": sc.field.kind,
                "estimator": rob.estimator.kind,
                "switching": sc.controller.switching,
                "h": sc.simulation.h,
                "K": sc.controller.K,
                "status": m["status"],
                "peak_accel": m["peak_accel"],
                "peak_time": peak_time,
                "peak_cause": cause,
                "final_range": m["final_range"],
                "exception": "",
                "non_finite": not bool(np.all(np.isfinite(result.outputs))),
                "blowup_1e3": m["peak_accel"] > BLOWUP_LEVELS[0] and not touched_wall,
                "blowup_1e6": m["peak_accel"] > BLOWUP_LEVELS[1] and not touched_wall,
                "overlap": overlap,
                "tunnelled": overlap > TUNNEL_TOLERANCE,
                "moved_after_halt": moved,
                "lost_after_capture": bool(np.any(tr.r <= eps)) and m["status"] != "converged" and tr.r[-1] > eps,
                "converged_outside": m["status"] == "converged" and tr.r[-1] > eps,
            }
        )
    return rows


def _wall_gap(sc: Scenario, index: int, position: np.ndarray) -> float:
    rad = sc.robots[index].radius
    return min(float((position - w.point) @ np.asarray(w.normal)) - rad for w in sc.walls)


def evaluate(chunk: list[FuzzCase], engine: str = "batch") -> list[dict]:
    """Run a chunk of fuzz cases and check every robot.

    Parameters
    ----------
    chunk : list of FuzzCase
        Cases.
    engine : {'batch', 'control'}
        Simulation engine.

    Returns
    -------
    list of dict
        Rows of :func:`robot_rows`; a scene whose run raised gets one row
        per robot with ``status = 'exception'`` and the message.
    """
    scenes = [draw_scene(c) for c in chunk]

    def checked(k: int, res: SimulationResult) -> list[dict]:
        return robot_rows(chunk[k], res)

    # Each run checked as it is made and then dropped, so a chunk holds one block's record and one run's
    # signals, not every run of the chunk at once.
    try:
        if engine == "batch":
            measured = simulate_batch(scenes, reduce=checked)
        else:
            measured = [checked(k, run_scenarios([sc], engine)[0]) for k, sc in enumerate(scenes)]
    except Exception:  # noqa: BLE001 - the fuzz reports any failure, scene by scene
        measured = []
        for k, sc in enumerate(scenes):
            try:
                measured.append(checked(k, run_scenarios([sc], engine)[0]))
            except Exception as exc:  # noqa: BLE001
                measured.append(exc)
    rows: list[dict] = []
    for case, sc, res in zip(chunk, scenes, measured, strict=True):
        if isinstance(res, Exception):
            rows += [
                {"index": case.index, "seed": case.seed, "robot": r.name, "status": "exception", "exception": repr(res)}
                for r in sc.robots
            ]
        else:
            rows += res
    return rows


CHECKS = ("non_finite", "blowup_1e3", "blowup_1e6", "tunnelled", "moved_after_halt", "lost_after_capture")


def tabulate(rows: list[dict]) -> pd.DataFrame:
    """The fuzz's table, one row per robot.

    Parameters
    ----------
    rows : list of dict
        From :func:`evaluate`.

    Returns
    -------
    pandas.DataFrame
        The rows; :func:`summary` condenses them.
    """
    return pd.DataFrame(rows)


def summary(table: pd.DataFrame) -> pd.DataFrame:
    """Counts of every status and check, with 95 % Wilson intervals of their rates.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`tabulate`.

    Returns
    -------
    pandas.DataFrame
        Columns ``item, count, robots, rate, low, high``.
    """
    n = len(table)
    items = [(f"status {s}", int((table["status"] == s).sum())) for s in sorted(table["status"].unique())]
    items += [(c, int(table[c].fillna(False).astype(bool).sum())) for c in (*CHECKS, "converged_outside")]
    items.append(("exception", int((table["status"] == "exception").sum())))
    # Where the largest peaks end: contact, divergence, or a transient.
    big = table[table["blowup_1e6"].fillna(False).astype(bool)]
    items += [(f"blowup_1e6, status {s}", int((big["status"] == s).sum())) for s in sorted(big["status"].unique())]
    items += [(CAUSE_ITEM + cause, count) for cause, count in peak_causes(table).items()]
    lo, hi = wilson_interval([c for _, c in items], n)
    return pd.DataFrame(
        {
            "item": [i for i, _ in items],
            "count": [c for _, c in items],
            "robots": n,
            "rate": [c / n for _, c in items],
            "low": lo,
            "high": hi,
        }
    )


def peak_causes(table: pd.DataFrame) -> dict[str, int]:
    """Robots whose peak command exceeds 1e3 without a collision or divergence, counted by cause.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`tabulate` (with ``peak_cause``).

    Returns
    -------
    dict
        Count per cause of :data:`PEAK_CAUSES` that occurs, in that order.
    """
    if "peak_cause" not in table:
        return {}
    big = table[table["blowup_1e3"].fillna(False).astype(bool) & ~table["status"].isin(["collision", "diverged"])]
    counts = big["peak_cause"].value_counts()
    return {cause: int(counts[cause]) for cause in PEAK_CAUSES if cause in counts}


#: What produces each cause of a large command: the method's own behaviour, with the paper's equations.
CAUSE_NOTES = {
    "at a hold": "the sampled law inside twice the hold radius 30 K h^2, where the polar frame is singular: eq. 4's "
    "`r^((m-n)/n) r'` at its largest",
    "in a fast orbit of the target": "the robot circles its target at short range: the plant's acceleration "
    "`(u_r - r theta'^2) e_r + (r u_theta + 2 r' theta') e_theta` carries `r theta'^2` and `2 r' theta'` to give "
    "`r'' = u_r`, `theta'' = u_theta` (eq. 1), and `S2 = theta' - beta_theta` falls only at rate K "
    "(eq. 4, `S2' = -K sgn(S2)`), so the orbit lasts about `|S2|/K`",
    "near the target": "eq. 4's `-beta_r (m/n) r^((m-n)/n) r'`, unbounded as r -> 0 off the surface S1 = 0 "
    "(eqs. 6-7 bound it on the surface only)",
    "near a wall or disc": "eq. 4's `-beta_r' r^(m/n)` and `beta_theta'`: the direction field (eqs. 13-17) turns "
    "fastest close to an obstacle, whose potential term grows there",
    "near another robot": "as near a disc: another robot is a disc obstacle of the field (eq. 12), eq. 4's `beta'` "
    "terms",
    "at a field switch": "`beta_r` or `beta_theta` jumps (the direction field changes branch, or another robot "
    "halts and becomes an obstacle of the field): eq. 4's `beta'` is the jump over one step h",
    "at the start": "the first samples: eq. 4's `beta'` from the field at the start and the initial velocity",
    "elsewhere": "none of the above at the sample of the peak",
}
#: The summary's items of the causes (:func:`summary`), ``blowup_1e3 outside failures, CAUSE``.
CAUSE_ITEM = "blowup_1e3 outside failures, "


def causes_markdown(summary: pd.DataFrame) -> str:
    """The causes of the large commands in a fuzz summary, as the README's table.

    Parameters
    ----------
    summary : pandas.DataFrame
        From :func:`summary` (or its CSV).

    Returns
    -------
    str
        A pipe table: cause, robots, count, rate, and what produces it (:data:`CAUSE_NOTES`).
    """
    lines = ["| cause | robots | count | rate (95 % interval) | what produces it |", "|---|---|---|---|---|"]
    for _, r in summary[summary["item"].str.startswith(CAUSE_ITEM)].iterrows():
        cause = r["item"].removeprefix(CAUSE_ITEM)
        rate = f"{100 * r['rate']:.3g} % ({100 * r['low']:.3g}-{100 * r['high']:.3g} %)"
        lines.append(f"| {cause} | {int(r['robots']):,} | {int(r['count']):,} | {rate} | {CAUSE_NOTES[cause]} |")
    return "\n".join(lines) + "\n"


def summary_markdown(summary: pd.DataFrame) -> str:
    """A fuzz summary as the README's table.

    Parameters
    ----------
    summary : pandas.DataFrame
        From :func:`summary` (or its CSV).

    Returns
    -------
    str
        A pipe table, rates in percent with their 95 % intervals.
    """
    lines = ["| item | robots | count | rate (95 % interval) |", "|---|---|---|---|"]
    for _, r in summary.iterrows():
        rate = f"{100 * r['rate']:.3g} % ({100 * r['low']:.3g}-{100 * r['high']:.3g} %)"
        lines.append(f"| {r['item']} | {int(r['robots']):,} | {int(r['count']):,} | {rate} |")
    return "\n".join(lines) + "\n"


def figure(table: pd.DataFrame):
    """Statuses and checks of the fuzz, as bars.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`tabulate`.

    Returns
    -------
    matplotlib.figure.Figure
        Rates with their 95 % intervals, on a log scale.
    """
    import matplotlib.pyplot as plt

    s = summary(table)
    fig, ax = plt.subplots(figsize=(8, 4))
    y = np.arange(len(s))
    rate = np.maximum(s["rate"].to_numpy(), 0.5 / len(table))
    ax.barh(y, rate, color="0.6")
    ax.errorbar(rate, y, xerr=[rate - np.minimum(s["low"], rate), s["high"] - rate], fmt="none", ecolor="k", lw=0.8)
    ax.set_yticks(y, [f"{i} ({c})" for i, c in zip(s["item"], s["count"], strict=True)], fontsize=7)
    ax.set_xscale("log")
    ax.set_xlabel(f"share of {len(table)} robots (95 % interval)")
    ax.set_title("random-scene fuzz on the batch engine")
    fig.tight_layout()
    return fig


STUDY = Study(
    name="fuzz",
    description="random valid scenes of every kind, checked for NaN, blow-ups, tunnelling and lost captures",
    cases=cases,
    evaluate=evaluate,
    tabulate=tabulate,
    figure=figure,
)

run = quick_runner(STUDY)

__all__ = [
    "CAUSE_ITEM",
    "CAUSE_NOTES",
    "CHECKS",
    "NEAR",
    "ORBIT_SHARE",
    "PEAK_CAUSES",
    "SWITCH_STEP",
    "causes_markdown",
    "peak_cause",
    "peak_causes",
    "FAMILY_SIZE",
    "STUDY",
    "FuzzCase",
    "Shape",
    "cases",
    "draw_scene",
    "draw_shape",
    "evaluate",
    "figure",
    "robot_rows",
    "run",
    "summary",
    "summary_markdown",
    "swept_overlap",
    "tabulate",
]
