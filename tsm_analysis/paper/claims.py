"""The paper's section 7 claims and scenes, measured on simulation results as signed margins.

One :class:`ClaimRow` per **sentence** of the paper and potential: a sentence
measured on several signals or robots is one claim, which holds where every
signal of every robot holds, and whose margin is the smallest. The paper does
not say which control its numbers refer to, so every control claim is measured
on each of ``u_r``, ``u_theta`` (the polar accelerations of eq. 4) and the
Cartesian command ``|a|``, and must hold on all three.

Two kinds of sentence (:class:`Sentence`):

* **claims**, what the paper reports (the peak controls, the times, the
  spike, the drop at the switch);
* **scenes**, what the text and the captions of Figures 2-6 say happens in
  the example (7.1: the robots avoid the walls near their start; 7.2: both
  divert as the disc comes between robot and target; 7.3: robot 2 goes round
  robot 1 while robot 1 moves, is then confronted by the stationary disc,
  then converges, and its spike is its avoidance of robot 1). A setting that
  fails its example's scenes is not that example.

**Margins** (each sentence's :class:`~tsm_analysis.paper.claims.Measure`), signed, in each sentence's own unit,
positive where it holds; every rule is fixed here, never tuned per claim:

* a bound on the controls ("< 6"): ``b - peak``, the largest peak over robots and signals;
* a time bound ("within 2 s", "under 4 s"): ``t - time``, the latest robot's
  time (a time never reached counts as the horizon);
* an approximate value ("about 5 s", "about 17"): ``0.2 v - |x - v|``, the
  largest error over robots and signals (``ABOUT_TOLERANCE[0]``, 20 %);
* "controls drop sharply at the switch": ``ratio - DROP_RATIO``, the smallest
  before/after ratio over robots and signals (the mean ``|signal|`` over the
  ``DROP_WINDOW`` s before the switch to tracking mode over the mean after;
  a robot that never switches has ratio 0);
* scenes: lengths (a clearance, how deep a disc cuts a robot's line to its
  target, how much nearer robot 1 is than any other obstacle) or times (how
  long before the horizon a robot converged), each described on its
  sentence; a scene of several conditions takes the smallest;
* a collision anywhere in the run: ``-inf`` for every sentence of the run.

**Verdicts** (:func:`verdict`) from the margin ``m``, the partial margin
(the better robot, or a looser 50 % for "about") and the sentence's
resolution ``r`` (:data:`TIME_RESOLUTION`, one step of the space's largest
step, for a time; :data:`LENGTH_RESOLUTION` for a length; 1 % of the paper's
value, :data:`RELATIVE_RESOLUTION`, for a control or a ratio): ``yes`` if
``m > r``; ``at the edge`` if ``0 < m <= r`` (a pass the metric cannot
resolve); ``partly`` if ``m <= 0`` but the partial margin is positive;
``no`` otherwise. **Robustly** (:func:`robust_rows`), over the runs of a
setting at every step ``h`` of the space: the margin is the smallest over the
steps, so a claim holds only if it holds at each.

Claims the simulation cannot test (the untried beta scaling) are listed with
``n/a``; claim 7.4 is measured against a reconstruction of the authors'
earlier Cartesian method (:func:`earlier_method_claim`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
import pandas as pd

from tsm_analysis.results import CONTROL_SIGNALS, RobotTrace, SimulationResult, control_signal

EXAMPLES = ("7.1", "7.2", "7.3")
POTENTIAL_KINDS = ("paper", "corrected")
SIGNALS = CONTROL_SIGNALS
#: Seconds either side of the switch to tracking mode compared by the drop claim.
DROP_WINDOW = 0.5
#: Before/after ratio of the mean ``|control|`` that counts as a sharp drop.
DROP_RATIO = 2.0
#: Relative errors for "about" claims: yes within the first, partly within the second.
ABOUT_TOLERANCE = (0.2, 0.5)
#: Resolution of a time: one step of the space's largest step (tsm_analysis/paper/search/space.toml).
TIME_RESOLUTION = 4e-3
#: Resolution of a length: a pixel of a 1200-pixel figure of the paper's 12-unit window.
LENGTH_RESOLUTION = 0.01
#: Resolution of a control value or a ratio, relative to the paper's value: 1 %, finer than a
#: plotted line, which is what the paper's numbers are read from.
RELATIVE_RESOLUTION = 0.01
#: 7.3: robot 1 "moves" while robot 2 passes it if it covers more than this in the second about
#: robot 2's closest approach (half the slowest target speed of the space, 0.1 units/s).
MOVING = 0.05
#: Verdicts, best first.
VERDICTS = ("yes", "at the edge", "partly", "no", "n/a")
#: Sentence kinds.
KINDS = ("claim", "scene")
COLUMNS = ("example", "claim", "paper", "measured", "holds", "assumptions", "signal", "potential")
#: The ideal engine's columns of a row, beside :data:`COLUMNS`.
IDEAL_COLUMNS = ("ideal_measured", "ideal_holds")


@dataclass(frozen=True)
class ClaimRow:
    """One sentence of the paper measured in one run (or robustly, over the runs of one setting).

    Parameters
    ----------
    example : str
        Paper section (``'7.1'`` ...).
    claim : str
        What the paper says, in short.
    paper : str
        The paper's value.
    measured : str
        The measured value, formatted (robot by robot and signal by signal where it matters).
    holds : str
        One of :data:`VERDICTS`.
    assumptions : str
        Name of the assumption set (see paper/README.md).
    signal : str
        The quantity measured: ``u_r, u_theta, |a|``, ``S1, S2``, ``r``, what else.
    potential : str
        ``paper`` or ``corrected``.
    value : float or None
        The number behind `measured` at the limiting robot and signal.
    margin : float or None
        The signed margin (see the module notes), in `unit`; None where not measured.
    partial : float or None
        The partial margin (``partly``).
    kind : {'claim', 'scene'}
        A reported claim or a scene predicate.
    unit : str
        The margin's unit.
    resolution : float or None
        Below it a pass is ``at the edge``.
    key : str
        The sentence's short key (unique within an example).
    worst_h : float or None
        The step at which the margin is smallest (robust rows).
    ideal_measured, ideal_holds : str
        The same sentence in the ideal engine's run (empty when not run).
    ideal_value, ideal_margin : float or None
        Its numbers.
    best_measured, best_holds : str
        The same sentence under assumption set B (empty when not run).
    best_value, best_margin : float or None
        Its numbers.
    share : str
        The share of the plausible space where it holds, with its 95 %
        interval (empty where the search did not measure it).
    found : str
        The joint search's largest margin for it and where (empty where not searched).
    """

    example: str
    claim: str
    paper: str
    measured: str
    holds: str
    assumptions: str
    signal: str
    potential: str
    value: float | None = None
    margin: float | None = None
    partial: float | None = None
    kind: str = "claim"
    unit: str = ""
    resolution: float | None = None
    key: str = ""
    worst_h: float | None = None
    ideal_measured: str = ""
    ideal_holds: str = ""
    ideal_value: float | None = None
    ideal_margin: float | None = None
    best_measured: str = ""
    best_holds: str = ""
    best_value: float | None = None
    best_margin: float | None = None
    share: str = ""
    found: str = ""


@dataclass(frozen=True)
class Measure:
    """A sentence measured in one run.

    Parameters
    ----------
    measured : str
        Formatted values.
    margin : float
        Signed margin (``-inf``: cannot hold, e.g. a collision).
    partial : float
        The partial margin (the better robot; a looser tolerance).
    value : float or None
        The number at the limiting robot and signal.
    """

    measured: str
    margin: float
    partial: float
    value: float | None


@dataclass(frozen=True)
class Sentence:
    """One sentence of section 7, and how it is measured.

    Parameters
    ----------
    example : str
        The example.
    key : str
        Short key, unique within the example.
    claim : str
        The claims table's text.
    paper : str
        The paper's value.
    signal : str
        What is measured.
    kind : {'claim', 'scene'}
        Reported claim or scene predicate.
    unit : str
        The margin's unit (``''`` for a control value or a ratio).
    resolution : float
        Below it a pass is at the edge.
    scale : float
        What a margin is divided by to compare it with another sentence's
        (the paper's value for a claim; 1 for a scene): the *relative margin*.
    measure : callable
        ``measure(result) -> Measure``.
    """

    example: str
    key: str
    claim: str
    paper: str
    signal: str
    kind: str
    unit: str
    resolution: float
    scale: float
    measure: Callable[[SimulationResult], Measure]


def verdict(margin: float | None, partial: float | None, resolution: float) -> str:
    """The verdict of a margin (see the module notes).

    Parameters
    ----------
    margin : float or None
        The signed margin; None: not measured (``n/a``).
    partial : float or None
        The partial margin.
    resolution : float
        The sentence's resolution, >= 0.

    Returns
    -------
    str
        ``yes``, ``at the edge``, ``partly``, ``no`` or ``n/a``.
    """
    if resolution < 0:
        raise ValueError(f"resolution: expected >= 0, got {resolution!r}")
    if margin is None or (isinstance(margin, float) and math.isnan(margin)):
        return "n/a"
    if margin > resolution:
        return "yes"
    if margin > 0:
        return "at the edge"
    return "partly" if partial is not None and partial > 0 else "no"


def holds_robustly(margin: float | None, resolution: float) -> bool:
    """Whether a (robust) margin is a pass beyond the resolution.

    Parameters
    ----------
    margin : float or None
        The margin.
    resolution : float
        The resolution.

    Returns
    -------
    bool
        ``margin > resolution``.
    """
    return margin is not None and not math.isnan(margin) and margin > resolution


def _same_claim(row: ClaimRow, twin: ClaimRow) -> None:
    if (twin.example, twin.claim, twin.signal, twin.potential) != (row.example, row.claim, row.signal, row.potential):
        raise ValueError(f"twin: {twin.claim!r} ({twin.signal}) is not the claim {row.claim!r} ({row.signal})")


def with_best(row: ClaimRow, twin: ClaimRow, share: str = "", found: str = "") -> ClaimRow:
    """A claim row with the verdict of the same sentence under assumption set B.

    Parameters
    ----------
    row : ClaimRow
        The row under A.
    twin : ClaimRow
        The same sentence measured in B's runs.
    share : str
        The share of the space where it holds (formatted).
    found : str
        The search's largest margin for it (formatted).

    Returns
    -------
    ClaimRow
        `row` with ``best_*``, ``share`` and ``found``.

    Raises
    ------
    ValueError
        If `twin` is another claim.
    """
    _same_claim(row, twin)
    return dataclasses.replace(
        row,
        best_measured=twin.measured,
        best_holds=twin.holds,
        best_value=twin.value,
        best_margin=twin.margin,
        share=share,
        found=found,
    )


def with_ideal(row: ClaimRow, twin: ClaimRow) -> ClaimRow:
    """A claim row with the verdict of the same sentence in the ideal engine's run.

    Parameters
    ----------
    row : ClaimRow
        The sampled run's row.
    twin : ClaimRow
        The ideal run's row of the same sentence.

    Returns
    -------
    ClaimRow
        `row` with ``ideal_measured``, ``ideal_holds``, ``ideal_value`` and ``ideal_margin``.

    Raises
    ------
    ValueError
        If `twin` is another claim.
    """
    _same_claim(row, twin)
    return dataclasses.replace(
        row,
        ideal_measured=twin.measured,
        ideal_holds=twin.holds,
        ideal_value=twin.value,
        ideal_margin=twin.margin,
    )


_PEAK_KEY = {"u_r": "peak_u_r", "u_theta": "peak_u_theta", "|a|": "peak_accel"}


def drop_ratio(trace: RobotTrace, signal: str, switch_time: float | None, window: float = DROP_WINDOW) -> float | None:
    """Mean ``|signal|`` before the switch to tracking mode over the mean after.

    Parameters
    ----------
    trace : RobotTrace
        The robot's signals.
    signal : str
        Which control: ``'u_r'``, ``'u_theta'`` or ``'|a|'``.
    switch_time : float or None
        The reaching time; None if tracking mode was never reached.
    window : float
        Seconds on each side, > 0.

    Returns
    -------
    float or None
        The ratio; None without a switch or without samples on a side.
    """
    if window <= 0:
        raise ValueError(f"window: expected a positive duration, got {window!r}")
    if switch_time is None:
        return None
    x = np.abs(control_signal(trace, signal))
    t = trace.time
    before = x[(t >= switch_time - window) & (t < switch_time)]
    after = x[(t > switch_time) & (t <= switch_time + window)]
    if before.size == 0 or after.size == 0:
        return None
    return float(np.mean(before) / max(float(np.mean(after)), 1e-12))


def about_verdict(value: float | None, target: float, tolerance: tuple[float, float] = ABOUT_TOLERANCE) -> str:
    """Verdict on an "about `target`" value alone (no resolution).

    Parameters
    ----------
    value : float or None
        Measured value (None: not measured, e.g. no convergence).
    target : float
        The paper's value, != 0.
    tolerance : tuple of float
        Relative errors for ``yes`` and ``partly``.

    Returns
    -------
    str
        ``yes``, ``partly`` or ``no``.
    """
    if target == 0:
        raise ValueError("target: expected a non-zero value")
    if value is None:
        return "no"
    err = abs(value - target) / abs(target)
    return "yes" if err <= tolerance[0] else ("partly" if err <= tolerance[1] else "no")


# ---------------------------------------------------------------------------------------------
# Measuring: helpers on a run.


def _fmt(x: float | None) -> str:
    return "-" if x is None or (isinstance(x, float) and not math.isfinite(x)) else f"{x:.3g}"


def _short(name: str) -> str:
    return name.replace("robot", "R")


def _collided(result: SimulationResult) -> list[str]:
    return [n for n in result.scenario.robot_names if result.metrics[n]["status"] == "collision"]


def _collision_note(result: SimulationResult) -> str:
    hits = _collided(result)
    return "; ".join(f"{n} collided at {result.metrics[n]['collision_time']:.3g} s" for n in hits)


def _with_note(result: SimulationResult, text: str) -> str:
    note = _collision_note(result)
    return text + (f" ({note})" if note else "")


def _per_robot(names: Sequence[str], values: Sequence[float | None], unit: str = "") -> str:
    return ", ".join(
        f"{_short(n)} {_fmt(v)}{unit if v is not None and math.isfinite(v) else ''}"
        for n, v in zip(names, values, strict=True)
    )


def _failed(result: SimulationResult, measured: str, value: float | None = None) -> Measure:
    return Measure(_with_note(result, measured), -math.inf, -math.inf, value)


def _live_end(result: SimulationResult, name: str) -> int:
    # Samples up to a collision (the record may run on with the robot halted).
    time = result.time
    hit = result.metrics[name]["collision_time"]
    end = len(time) if hit is None else int(np.searchsorted(time, hit, side="right"))
    return max(end, 1)


def _approach_end(result: SimulationResult, name: str) -> int:
    # Samples of the approach: up to convergence, or the whole live record.
    end = _live_end(result, name)
    conv = result.metrics[name]["convergence_time"]
    if conv is not None:
        end = min(end, int(np.searchsorted(result.time, conv, side="right")) + 1)
    return max(end, 1)


def segment_distance(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance of each point from the segment between ``a`` and ``b`` of the same row.

    Parameters
    ----------
    points, a, b : ndarray
        ``(n, 2)`` each (or ``(2,)``, broadcast).

    Returns
    -------
    ndarray
        ``(n,)``; the distance from ``a`` where ``a == b``.
    """
    points, a, b = (np.atleast_2d(np.asarray(x, dtype=float)) for x in (points, a, b))
    ab = b - a
    den = np.sum(ab * ab, axis=-1)
    t = np.where(den > 0, np.sum((points - a) * ab, axis=-1) / np.where(den > 0, den, 1.0), 0.0)
    t = np.clip(t, 0.0, 1.0)
    return np.hypot(*(a + t[:, None] * ab - points).T)


def wall_clearances(result: SimulationResult, name: str) -> np.ndarray:
    """A robot's clearance from each wall over the run, ``(T, walls)``.

    Parameters
    ----------
    result : SimulationResult
        The run.
    name : str
        The robot.

    Returns
    -------
    ndarray
        ``(p - point) . normal - radius`` per wall (the normal points into the window).
    """
    sc = result.scenario
    rr = sc.robots[sc.robot_names.index(name)].radius
    p = result.robot(name).position
    cols = [(p - np.asarray(w.point)) @ np.asarray(w.normal) - rr for w in sc.walls]
    return np.column_stack(cols) if cols else np.full((len(p), 1), np.inf)


# ---------------------------------------------------------------------------------------------
# Claims.


def peak_measure(bound: float) -> Callable[[SimulationResult], Measure]:
    """The "controls below `bound`" claim: every robot's peak of every signal under it.

    Parameters
    ----------
    bound : float
        The paper's bound.

    Returns
    -------
    callable
        ``measure(result)``: margin ``bound - peak`` at the largest peak;
        partial, the better robot's.
    """

    def measure(result: SimulationResult) -> Measure:
        names = result.scenario.robot_names
        peaks = {s: [float(result.metrics[n][_PEAK_KEY[s]]) for n in names] for s in SIGNALS}
        text = "; ".join(f"{s} {_per_robot(names, v)}" for s, v in peaks.items())
        worst = max(max(v) for v in peaks.values())
        if _collided(result):
            return _failed(result, text, worst)
        partial = max(bound - max(peaks[s][i] for s in SIGNALS) for i in range(len(names)))
        return Measure(text, bound - worst, partial, worst)

    return measure


def time_measure(key: str, bound: float | None = None, about: float | None = None) -> Callable:
    """A time of every robot against a bound ("within", "under") or an approximate value ("about").

    Parameters
    ----------
    key : {'convergence_time', 'reaching_time'}
        Which metric.
    bound : float, optional
        Upper bound.
    about : float, optional
        Approximate value.

    Returns
    -------
    callable
        ``measure(result)``: margin ``bound - t`` at the latest robot, or
        ``0.2 about - |t - about|`` at the worst; a time never reached counts
        as the horizon and fails (its margin is at most minus
        :data:`TIME_RESOLUTION`). Partial: the better robot (bound), within
        50 % (about).
    """
    if (bound is None) == (about is None):
        raise ValueError("bound: expected exactly one of bound and about")

    def measure(result: SimulationResult) -> Measure:
        names = result.scenario.robot_names
        times = [result.metrics[n][key] for n in names]
        horizon = float(result.scenario.simulation.horizon)
        t = [horizon if x is None else float(x) for x in times]
        text = _per_robot(names, times, " s")
        if bound is not None:
            strict = [bound - x for x in t]
            loose = strict
        else:
            strict = [ABOUT_TOLERANCE[0] * about - abs(x - about) for x in t]
            loose = [ABOUT_TOLERANCE[1] * about - abs(x - about) for x in t]
        # A time never reached fails the claim, whatever the horizon.
        strict = [m if x is not None else min(m, -TIME_RESOLUTION) for m, x in zip(strict, times, strict=True)]
        loose = [m if x is not None else min(m, -TIME_RESOLUTION) for m, x in zip(loose, times, strict=True)]
        worst = min(range(len(t)), key=lambda i: strict[i])
        value = None if times[worst] is None else t[worst]
        if _collided(result):
            return _failed(result, text, value)
        partial = max(strict) if bound is not None else min(loose)
        return Measure(text, min(strict), partial, value)

    return measure


def drop_measure(result: SimulationResult) -> Measure:
    """The claim "controls drop sharply at the switch to tracking mode", on every signal of every robot.

    Parameters
    ----------
    result : SimulationResult
        The run.

    Returns
    -------
    Measure
        Margin: the smallest before/after ratio minus :data:`DROP_RATIO` (a
        robot that never switched: ratio 0); partial: the better robot's.
    """
    names = result.scenario.robot_names
    ratios: dict[str, list[float | None]] = {s: [] for s in SIGNALS}
    for n in names:
        tr = result.robot(n)
        switch = result.metrics[n]["reaching_time"]
        if switch is None:
            for s in SIGNALS:
                ratios[s].append(None)
            continue
        # The windows' masks once per robot, for every signal (drop_ratio's rule).
        t = tr.time
        before = (t >= switch - DROP_WINDOW) & (t < switch)
        after = (t > switch) & (t <= switch + DROP_WINDOW)
        for s in SIGNALS:
            if not before.any() or not after.any():
                ratios[s].append(None)
                continue
            x = np.abs(control_signal(tr, s))
            ratios[s].append(float(np.mean(x[before]) / max(float(np.mean(x[after])), 1e-12)))
    text = "; ".join(f"{s} {_per_robot(names, [r for r in v], 'x')}" for s, v in ratios.items())
    per_robot = [min(0.0 if ratios[s][i] is None else ratios[s][i] for s in SIGNALS) for i in range(len(names))]
    known = [r for v in ratios.values() for r in v if r is not None]
    value = float(min(known)) if len(known) == len(SIGNALS) * len(names) else None
    if _collided(result):
        return _failed(result, text, value)
    return Measure(text, min(per_robot) - DROP_RATIO, max(per_robot) - DROP_RATIO, value)


def spike_measure(about: float) -> Callable[[SimulationResult], Measure]:
    """7.3: robot 2's spike of about `about`, on every signal.

    Parameters
    ----------
    about : float
        The paper's value (17).

    Returns
    -------
    callable
        ``measure(result)``: margin ``0.2 about - |peak - about|`` at the
        signal furthest from it; partial within 50 %.
    """

    def measure(result: SimulationResult) -> Measure:
        name = result.scenario.robot_names[1]
        peaks = {s: float(result.metrics[name][_PEAK_KEY[s]]) for s in SIGNALS}
        text = f"{_short(name)} " + ", ".join(f"{s} {_fmt(v)}" for s, v in peaks.items())
        worst = max(SIGNALS, key=lambda s: abs(peaks[s] - about))
        err = abs(peaks[worst] - about)
        if _collided(result):
            return _failed(result, text, peaks[worst])
        return Measure(text, ABOUT_TOLERANCE[0] * about - err, ABOUT_TOLERANCE[1] * about - err, peaks[worst])

    return measure


# ---------------------------------------------------------------------------------------------
# Scenes.


def walls_measure(result: SimulationResult) -> Measure:
    """7.1, Figure 2: both robots avoid the walls near their start.

    Per robot: the wall its stated initial velocity carries it to first (the
    nearest wall if it moves towards none); the robot must come nearer that
    wall than it starts (``approach``: its starting clearance minus the
    smallest, over the approach) and touch no wall over the run
    (``clear``: the smallest clearance from any wall). Margin
    ``min(approach, clear)``, length; the smallest over robots, partial the larger.

    Parameters
    ----------
    result : SimulationResult
        The run.

    Returns
    -------
    Measure
        Value: the margin.
    """
    sc = result.scenario
    parts, margins = [], []
    for name, spec in zip(sc.robot_names, sc.robots, strict=True):
        c = wall_clearances(result, name)
        live, end = _live_end(result, name), _approach_end(result, name)
        v0 = np.asarray(spec.velocity, dtype=float)
        toward = [-(v0 @ np.asarray(w.normal)) for w in sc.walls]
        times = [c[0, k] / toward[k] if toward[k] > 0 else math.inf for k in range(len(sc.walls))]
        k = int(np.argmin(times)) if min(times, default=math.inf) < math.inf else int(np.argmin(c[0]))
        approach = float(c[0, k] - np.min(c[:end, k]))
        clear = float(np.min(c[:live]))
        margins.append(min(approach, clear))
        parts.append(f"{_short(name)} nearest {_fmt(float(np.min(c[:end, k])))} (from {_fmt(float(c[0, k]))})")
    text = ", ".join(parts)
    if _collided(result):
        return _failed(result, text, min(margins))
    return Measure(text, min(margins), max(margins), min(margins))


def diversion_measure(result: SimulationResult) -> Measure:
    """7.2, Figure 3: both robots divert round the disc as it comes between robot and target.

    Per robot, over its approach (up to its convergence): ``cut``, how deep
    the disc (grown by the robot's radius) comes into the straight segment
    from the robot to its target, at the most (> 0: the disc lies between
    them at some time of the approach, not only at the start); ``clear``, the
    robot's smallest clearance from the disc (> 0: it goes round it); and it
    converges (else the margin is minus its final range). Margin
    ``min(cut, clear)``, length; the smallest over robots, partial the larger.

    Parameters
    ----------
    result : SimulationResult
        The run (its first disc is the origin obstacle).

    Returns
    -------
    Measure
        Value: the margin.
    """
    sc = result.scenario
    disc = sc.discs[0]
    centre = np.asarray(disc.centre, dtype=float)
    parts, margins = [], []
    for name, spec in zip(sc.robot_names, sc.robots, strict=True):
        tr = result.robot(name)
        end = _approach_end(result, name)
        grown = disc.radius + spec.radius
        p, t = tr.position[:end], tr.target_position[:end]
        cut = float(np.max(grown - segment_distance(centre, p, t)))
        clear = float(np.min(np.hypot(*(p - centre).T)) - grown)
        m = min(cut, clear)
        text = f"{_short(name)} cut {_fmt(cut)}, clear {_fmt(clear)}"
        if result.metrics[name]["status"] != "converged":
            final = float(np.hypot(*(tr.position[end - 1] - tr.target_position[end - 1])))
            m = min(m, -final)
            text += f", not converged ({_fmt(final)} off)"
        margins.append(m)
        parts.append(text)
    text = "; ".join(parts)
    if _collided(result):
        return _failed(result, text, min(margins))
    return Measure(text, min(margins), max(margins), min(margins))


def _pass_r1(result: SimulationResult) -> tuple[int, int]:
    # Robot 2's approach end and the sample of its closest approach to robot 1 within it.
    names = result.scenario.robot_names
    end = _approach_end(result, names[1])
    gap = np.hypot(*(result.robot(names[1]).position[:end] - result.robot(names[0]).position[:end]).T)
    return end, int(np.argmin(gap))


def round_r1_measure(result: SimulationResult) -> Measure:
    """7.3, Figure 4: robot 2 goes round robot 1 while robot 1 moves.

    Over robot 2's approach: ``cut``, how deep robot 1 (a disc of the two
    robots' radii) comes into robot 2's straight segment to its target, at
    the most, up to robot 2's closest approach to robot 1 (> 0: robot 1 lies
    in its path); ``clear``, their smallest clearance (> 0: round, not into
    it); ``moving``, how far robot 1 moves in the second about that closest
    approach, less :data:`MOVING` (> 0: robot 1 moves, a mobile obstacle).
    Margin ``min(cut, clear, moving)``, length.

    Parameters
    ----------
    result : SimulationResult
        The run.

    Returns
    -------
    Measure
        Value: the margin.
    """
    sc = result.scenario
    n1, n2 = sc.robot_names
    t = result.time
    end, k = _pass_r1(result)
    p1, p2, t2 = result.robot(n1).position, result.robot(n2).position, result.robot(n2).target_position
    grown = sc.robots[0].radius + sc.robots[1].radius
    cut = float(np.max(grown - segment_distance(p1[: k + 1], p2[: k + 1], t2[: k + 1])))
    clear = float(np.min(np.hypot(*(p2[:end] - p1[:end]).T)) - grown)
    lo = int(np.searchsorted(t, t[k] - 0.5))
    hi = min(int(np.searchsorted(t, t[k] + 0.5, side="right")) - 1, len(t) - 1)
    moved = float(np.hypot(*(p1[hi] - p1[lo])))
    margin = min(cut, clear, moved - MOVING)
    text = (
        f"R1 cut R2's line {_fmt(cut)}; closest {_fmt(clear)} at {t[k]:.3g} s, "
        f"R1 moving {_fmt(moved)} in the second about it"
    )
    if _collided(result):
        return _failed(result, text, margin)
    return Measure(text, margin, margin, margin)


def disc_after_measure(result: SimulationResult) -> Measure:
    """7.3, Figure 5: after passing robot 1, robot 2 is confronted by the stationary disc.

    ``cut``: how deep the disc (grown by robot 2's radius) comes into robot
    2's straight segment to its target, at the most, after its closest
    approach to robot 1 and before its convergence. Margin ``cut``, length.

    Parameters
    ----------
    result : SimulationResult
        The run.

    Returns
    -------
    Measure
        Value: the margin.
    """
    sc = result.scenario
    n2 = sc.robot_names[1]
    end, k = _pass_r1(result)
    disc = sc.discs[0]
    grown = disc.radius + sc.robots[1].radius
    tr = result.robot(n2)
    if k + 1 >= end:
        cut = -grown
    else:
        centre = np.asarray(disc.centre, dtype=float)
        cut = float(np.max(grown - segment_distance(centre, tr.position[k + 1 : end], tr.target_position[k + 1 : end])))
    text = f"the disc cut R2's line {_fmt(cut)} after {result.time[k]:.3g} s"
    if _collided(result):
        return _failed(result, text, cut)
    return Measure(text, cut, cut, cut)


def converges_measure(result: SimulationResult) -> Measure:
    """7.3, Figure 6: robot 2 then converges.

    Margin: the horizon minus robot 2's convergence time, s (a robot that
    does not converge: minus the horizon).

    Parameters
    ----------
    result : SimulationResult
        The run.

    Returns
    -------
    Measure
        Value: the convergence time (None if none).
    """
    n2 = result.scenario.robot_names[1]
    horizon = float(result.scenario.simulation.horizon)
    conv = result.metrics[n2]["convergence_time"]
    if conv is None:
        tr = result.robot(n2)
        end = _live_end(result, n2)
        final = float(np.hypot(*(tr.position[end - 1] - tr.target_position[end - 1])))
        text = f"R2 not converged ({_fmt(final)} off at the end)"
        margin = -horizon
    else:
        text = f"R2 converged at {float(conv):.3g} s"
        margin = horizon - float(conv)
    if _collided(result):
        return _failed(result, text, conv)
    return Measure(text, margin, margin, conv)


def spike_cause_measure(result: SimulationResult) -> Measure:
    """7.3: robot 2's spike is its avoidance of robot 1.

    At the time of robot 2's peak of each signal (over its approach), robot 1
    must be its nearest obstacle: margin, the smallest over signals of the
    clearance from the nearest other obstacle (the disc, a wall) minus the
    clearance from robot 1, length.

    Parameters
    ----------
    result : SimulationResult
        The run.

    Returns
    -------
    Measure
        Value: the margin.
    """
    sc = result.scenario
    n1, n2 = sc.robot_names
    end = _approach_end(result, n2)
    tr = result.robot(n2)
    p2, p1 = tr.position[:end], result.robot(n1).position[:end]
    r2 = sc.robots[1].radius
    disc = sc.discs[0]
    c_r1 = np.hypot(*(p2 - p1).T) - r2 - sc.robots[0].radius
    c_disc = np.hypot(*(p2 - np.asarray(disc.centre)).T) - disc.radius - r2
    c_other = np.minimum(c_disc, np.min(wall_clearances(result, n2)[:end], axis=1))
    parts, margins = [], []
    for s in SIGNALS:
        k = int(np.argmax(np.abs(control_signal(tr, s)[:end])))
        m = float(c_other[k] - c_r1[k])
        margins.append(m)
        parts.append(f"{s} at {result.time[k]:.3g} s: R1 {_fmt(float(c_r1[k]))} away, else {_fmt(float(c_other[k]))}")
    text = "; ".join(parts)
    if _collided(result):
        return _failed(result, text, min(margins))
    return Measure(text, min(margins), min(margins), min(margins))


def _claim(example, key, claim, paper, signal, unit, resolution, scale, measure) -> Sentence:
    return Sentence(example, key, claim, paper, signal, "claim", unit, resolution, scale, measure)


def _scene(example, key, claim, paper, signal, unit, measure) -> Sentence:
    res = TIME_RESOLUTION if unit == "s" else LENGTH_RESOLUTION
    return Sentence(example, key, claim, paper, signal, "scene", unit, res, 1.0, measure)


_ALL = "u_r, u_theta, |a|"
_DROP = "controls drop sharply at the switch to tracking mode"

#: Every sentence of each example, in the paper's order, then its scenes.
SENTENCES: dict[str, tuple[Sentence, ...]] = {
    "7.1": (
        _claim("7.1", "peak", "peak control", "< 6", _ALL, "", RELATIVE_RESOLUTION * 6, 6.0, peak_measure(6.0)),
        _claim(
            "7.1",
            "reaching",
            "tracking mode reached",
            "within 2 s",
            "S1, S2",
            "s",
            TIME_RESOLUTION,
            2.0,
            time_measure("reaching_time", bound=2.0),
        ),
        _claim(
            "7.1",
            "convergence",
            "convergence",
            "about 5 s",
            "r",
            "s",
            TIME_RESOLUTION,
            ABOUT_TOLERANCE[0] * 5.0,
            time_measure("convergence_time", about=5.0),
        ),
        _claim(
            "7.1", "drop", _DROP, "sharp drop", _ALL, "", RELATIVE_RESOLUTION * DROP_RATIO, DROP_RATIO, drop_measure
        ),
        _scene(
            "7.1",
            "walls",
            "scene: both robots avoid the walls near their start (Fig. 2)",
            "both",
            "walls",
            "length",
            walls_measure,
        ),
    ),
    "7.2": (
        _claim("7.2", "peak", "peak control", "< 4", _ALL, "", RELATIVE_RESOLUTION * 4, 4.0, peak_measure(4.0)),
        _claim(
            "7.2",
            "convergence",
            "convergence",
            "within 4 s",
            "r",
            "s",
            TIME_RESOLUTION,
            4.0,
            time_measure("convergence_time", bound=4.0),
        ),
        _claim(
            "7.2", "drop", _DROP, "sharp drop", _ALL, "", RELATIVE_RESOLUTION * DROP_RATIO, DROP_RATIO, drop_measure
        ),
        _scene(
            "7.2",
            "diversion",
            "scene: both robots divert round the disc as it comes between robot and target (Fig. 3)",
            "both",
            "path, disc",
            "length",
            diversion_measure,
        ),
    ),
    "7.3": (
        _claim(
            "7.3",
            "spike",
            "robot2's angular-acceleration spike",
            "about 17",
            _ALL,
            "",
            RELATIVE_RESOLUTION * 17,
            ABOUT_TOLERANCE[0] * 17.0,
            spike_measure(17.0),
        ),
        _claim(
            "7.3",
            "convergence",
            "convergence",
            "under 4 s",
            "r",
            "s",
            TIME_RESOLUTION,
            4.0,
            time_measure("convergence_time", bound=4.0),
        ),
        _claim(
            "7.3", "drop", _DROP, "sharp drop", _ALL, "", RELATIVE_RESOLUTION * DROP_RATIO, DROP_RATIO, drop_measure
        ),
        _scene(
            "7.3",
            "round-r1",
            "scene: robot 2 goes round robot 1 while robot 1 moves (Fig. 4)",
            "yes",
            "R2, R1",
            "length",
            round_r1_measure,
        ),
        _scene(
            "7.3",
            "disc-after",
            "scene: then the stationary disc confronts robot 2 (Fig. 5)",
            "yes",
            "R2, disc",
            "length",
            disc_after_measure,
        ),
        _scene("7.3", "converges", "scene: then robot 2 converges (Fig. 6)", "yes", "r", "s", converges_measure),
        _scene(
            "7.3",
            "spike-cause",
            "scene: robot 2's spike is its avoidance of robot 1",
            "yes",
            "R2 at its peaks",
            "length",
            spike_cause_measure,
        ),
    ),
}


def sentences(example: str, kind: str | None = None) -> tuple[Sentence, ...]:
    """The sentences of one example.

    Parameters
    ----------
    example : {'7.1', '7.2', '7.3'}
        The example.
    kind : {'claim', 'scene'}, optional
        Only those of one kind.

    Returns
    -------
    tuple of Sentence
        In the claims table's order.
    """
    if example not in EXAMPLES:
        raise ValueError(f"example: expected one of {EXAMPLES}, got {example!r}")
    if kind is not None and kind not in KINDS:
        raise ValueError(f"kind: expected one of {KINDS}, got {kind!r}")
    return tuple(s for s in SENTENCES[example] if kind is None or s.kind == kind)


def sentence(example: str, key: str) -> Sentence:
    """One sentence by its key.

    Parameters
    ----------
    example, key : str
        The example and the key.

    Returns
    -------
    Sentence
        It.
    """
    for s in sentences(example):
        if s.key == key:
            return s
    raise ValueError(f"key: {example} has no sentence {key!r}; expected one of {[s.key for s in sentences(example)]}")


#: What section 7 states, per example: claim -> the paper's value (the ``paper`` column).
PAPER_VALUES: dict[str, dict[str, str]] = {ex: {s.claim: s.paper for s in SENTENCES[ex]} for ex in EXAMPLES}


def example_claims(example: str, result: SimulationResult, potential: str, assumptions: str) -> list[ClaimRow]:
    """Every sentence of one example measured in one run.

    Parameters
    ----------
    example : {'7.1', '7.2', '7.3'}
        Paper section.
    result : SimulationResult
        The run of that example.
    potential : str
        ``paper`` or ``corrected`` (a label).
    assumptions : str
        Assumption-set label.

    Returns
    -------
    list of ClaimRow
        Claims in the order the paper states them, then the scenes.
    """
    rows = []
    for s in sentences(example):
        m = s.measure(result)
        rows.append(
            ClaimRow(
                example,
                s.claim,
                s.paper,
                m.measured,
                verdict(m.margin, m.partial, s.resolution),
                assumptions,
                s.signal,
                potential,
                m.value,
                float(m.margin),
                float(m.partial),
                s.kind,
                s.unit,
                s.resolution,
                s.key,
                float(result.scenario.simulation.h) if result.scenario.simulation.mode == "sampled" else None,
            )
        )
    return rows


def robust_rows(runs: Sequence[Sequence[ClaimRow]], reference: int = 0) -> list[ClaimRow]:
    """Rows of one setting run at several steps: the smallest margin of each sentence over the steps.

    Parameters
    ----------
    runs : sequence of sequence of ClaimRow
        :func:`example_claims` of each run, the same sentences in the same order.
    reference : int
        The run whose measured text and value are shown (A's step).

    Returns
    -------
    list of ClaimRow
        The reference's rows with the smallest margin and partial margin,
        the step where the margin is smallest (``worst_h``) and the verdict
        of that margin: a claim holds only if it holds at every step.
    """
    if not runs:
        raise ValueError("runs: expected at least one run")
    out = []
    for rows in zip(*runs, strict=True):
        keys = {(r.example, r.key, r.potential) for r in rows}
        if len(keys) != 1:
            raise ValueError(f"runs: rows of different sentences {sorted(keys)}")
        ref = rows[reference]
        if ref.margin is None:
            out.append(ref)
            continue
        k = min(range(len(rows)), key=lambda i: rows[i].margin)
        partial = min(r.partial for r in rows)
        out.append(
            dataclasses.replace(
                ref,
                margin=rows[k].margin,
                partial=partial,
                worst_h=rows[k].worst_h,
                holds=verdict(rows[k].margin, partial, ref.resolution),
            )
        )
    return out


def _row(example, claim, paper, measured, holds, assumptions, signal, potential, value) -> ClaimRow:
    return ClaimRow(example, claim, paper, measured, holds, assumptions, signal, potential, value)


def gain_claim(outcomes: Mapping[float, Sequence[bool]], speeds: Sequence[float], potential: str, assumptions: str):
    """The 7.1 remark: raising K widens the range of safe initial velocities.

    Parameters
    ----------
    outcomes : mapping
        K -> one flag per initial-speed multiplier in `speeds`: True if both
        robots of 7.1 started at that multiple of the paper's velocities
        avoided every collision.
    speeds : sequence of float
        The multipliers, increasing.
    potential : str
        Potential label.
    assumptions : str
        Assumption-set label.

    Returns
    -------
    ClaimRow
        ``yes`` if the largest safe multiplier grows with K (never shrinks,
        and grows at least once), ``partly`` if it never shrinks, ``no``
        if it shrinks somewhere.
    """
    gains = sorted(outcomes)
    safest = []
    for k in gains:
        safe = [s for s, ok in zip(speeds, outcomes[k], strict=True) if ok]
        safest.append(max(safe) if safe else 0.0)
    steps = np.diff(safest)
    holds = "no" if np.any(steps < 0) else ("yes" if np.any(steps > 0) else "partly")
    measured = "largest safe speed multiple " + ", ".join(f"K={k:g}: {s:g}" for k, s in zip(gains, safest, strict=True))
    return _row(
        "7.1",
        "raising K widens the range of safe initial velocities",
        "wider with K",
        measured,
        holds,
        assumptions,
        "collisions",
        potential,
        float(safest[-1] - safest[0]),
    )


#: Claim 7.4, in the table's words.
EARLIER_CLAIM = "convergence times less than half those of the authors' earlier methods [4, 5]"
#: The ratio of convergence times below which the paper's method is "less than half" as slow.
HALF = 0.5
#: What the 7.4 row measures: convergence-time ratios against the Cartesian reconstruction.
EARLIER_SIGNAL = "t_f / t_f(cartesian-tsm)"
#: The 7.4 row's text in the ideal engine's column, which cannot run the reconstruction.
NOT_IN_IDEAL = "not run: the ideal engine slides on polar components, the reconstruction is Cartesian"


def earlier_method_claim(
    tsm: Mapping[str, SimulationResult],
    cartesian: Mapping[str, SimulationResult] | None,
    potential: str,
    assumptions: str,
    why: str = NOT_IN_IDEAL,
) -> ClaimRow:
    """Claim 7.4 measured: the paper's convergence times over those of the Cartesian reconstruction.

    The paper's ref. [5] is not published in a form this project can run;
    ``cartesian-tsm`` (``core.surfaces``) is a reconstruction from the
    paper's description. Per robot of every example, the ratio
    ``t_f(tsm) / t_f(cartesian-tsm)`` on the same scene: the claim holds
    (``yes``) when every ratio is below ``HALF`` (0.5), ``partly`` when some
    are, ``no`` when none is or a run collided.

    Parameters
    ----------
    tsm : mapping
        Example -> the paper's method's run (``tsm``).
    cartesian : mapping or None
        Example -> the same scene with ``surface = 'cartesian-tsm'``; None
        where it was not run (an ``n/a`` row saying `why`).
    potential : str
        ``paper`` or ``corrected``.
    assumptions : str
        Assumption-set label.
    why : str
        The ``measured`` text of the ``n/a`` row when `cartesian` is None.

    Returns
    -------
    ClaimRow
        ``value`` is the largest ratio.
    """
    if cartesian is None:
        return _row("7.4", EARLIER_CLAIM, "< 1/2", why, "n/a", assumptions, EARLIER_SIGNAL, potential, None)
    parts, ratios, missing = [], [], []
    collided = False
    for ex in sorted(tsm):
        collided = collided or bool(_collided(tsm[ex])) or bool(_collided(cartesian[ex]))
        for k, name in enumerate(tsm[ex].scenario.robot_names, start=1):
            a = tsm[ex].metrics[name]["convergence_time"]
            b = cartesian[ex].metrics[name]["convergence_time"]
            if a is None or b is None:
                missing.append(f"{ex} R{k}")
                continue
            ratios.append(a / b)
            parts.append(f"{ex} R{k} {a / b:.2f}")
    below = [r < HALF for r in ratios]
    if collided or not any(below):
        holds = "no"
    else:
        holds = "yes" if all(below) and not missing else "partly"
    measured = "against a reconstruction of [5]: " + ", ".join(parts)
    if missing:
        measured += f" ({', '.join(missing)}: not converged)"
    value = float(max(ratios)) if ratios else None
    return _row("7.4", EARLIER_CLAIM, "< 1/2", measured, holds, assumptions, EARLIER_SIGNAL, potential, value)


def untestable_rows(assumptions: str) -> list[ClaimRow]:
    """Claims of section 7 this project cannot test, listed so the table is complete.

    Parameters
    ----------
    assumptions : str
        Assumption-set label.

    Returns
    -------
    list of ClaimRow
        With ``holds = 'n/a'``.
    """
    return [
        _row(
            "7.1",
            "scaling beta near obstacles helps boundary avoidance more than raising K",
            "better than K",
            "not run: the paper gives no scaling rule",
            "n/a",
            assumptions,
            "-",
            "both",
            None,
        ),
    ]


def rows_frame(rows: Sequence[ClaimRow]) -> pd.DataFrame:
    """Claim rows as a DataFrame (every field of :class:`ClaimRow`).

    Parameters
    ----------
    rows : sequence of ClaimRow
        The rows.

    Returns
    -------
    pandas.DataFrame
        One row per claim row.
    """
    return pd.DataFrame([asdict(r) for r in rows], columns=[f.name for f in dataclasses.fields(ClaimRow)])


def table_cell(text: object) -> str:
    """A Markdown table cell: the text with its bars escaped (``|a|`` stays one cell).

    Parameters
    ----------
    text : object
        The cell's content.

    Returns
    -------
    str
        ``str(text)`` with each bar preceded by a backslash.
    """
    return str(text).replace("|", "\\|")


def margin_text(margin: float | None, unit: str) -> str:
    """A margin as the tables show it: signed, three significant digits, with its unit.

    Parameters
    ----------
    margin : float or None
        The margin.
    unit : str
        ``'s'``, ``'length'`` or ``''``.

    Returns
    -------
    str
        ``'+0.42 s'``, ``'-3.1'``, ``'-inf'`` (a collision), ``'-'`` (none).
    """
    if margin is None or (isinstance(margin, float) and math.isnan(margin)):
        return "-"
    if math.isinf(margin):
        return "-inf" if margin < 0 else "+inf"
    return f"{margin:+.3g}" + (" s" if unit == "s" else "")


def claims_markdown(rows: Sequence[ClaimRow]) -> str:
    """The claims table in Markdown (what paper/README.md embeds).

    Parameters
    ----------
    rows : sequence of ClaimRow
        The rows.

    Returns
    -------
    str
        A pipe table with a header, ending in a newline: the sentence, then
        what the sampled run measured, its margin and verdict, then (when
        run) the same in the ideal engine, then under assumption set B, the
        share of the plausible space where the sentence holds and the
        joint search's largest margin for it.
    """
    setting = rows[0].assumptions if rows else "A"
    header = ["example", "claim", "paper", "signal", "potential", f"{setting}: measured", "margin", "holds"]
    fields = ["example", "claim", "paper", "signal", "potential", "measured", "_margin", "holds"]
    if any(r.ideal_holds for r in rows):
        header += [f"{setting}, ideal: measured", "margin", "holds"]
        fields += ["ideal_measured", "_ideal_margin", "ideal_holds"]
    if any(r.best_holds for r in rows):
        header += ["B: measured", "margin", "holds", "share of the space holding (95 %)", "largest margin found"]
        fields += ["best_measured", "_best_margin", "best_holds", "share", "found"]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for r in rows:
        cells = []
        for c in fields:
            if c.startswith("_"):
                value = getattr(r, c[1:])
                cells.append(margin_text(value, r.unit) if (value is not None or r.holds != "n/a") else "-")
            else:
                cells.append(table_cell(getattr(r, c) or "-"))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def claims_records(rows: Sequence[ClaimRow]) -> list[dict[str, Any]]:
    """Claim rows as JSON-ready dicts (an infinite margin as a string, ``'-inf'``).

    Parameters
    ----------
    rows : sequence of ClaimRow
        The rows.

    Returns
    -------
    list of dict
        One dict per row, every field of :class:`ClaimRow`.
    """
    out = []
    for r in rows:
        d = asdict(r)
        for k, v in d.items():
            if isinstance(v, float) and math.isinf(v):
                d[k] = "-inf" if v < 0 else "inf"
        out.append(d)
    return out


def record_number(value: Any) -> float | None:
    """A number of :func:`claims_records` back as a float (``'-inf'`` -> ``-inf``).

    Parameters
    ----------
    value : object
        A record's field.

    Returns
    -------
    float or None
        The number.
    """
    if value is None:
        return None
    return float(value)


__all__ = [
    "ABOUT_TOLERANCE",
    "DROP_RATIO",
    "DROP_WINDOW",
    "EXAMPLES",
    "KINDS",
    "LENGTH_RESOLUTION",
    "MOVING",
    "POTENTIAL_KINDS",
    "RELATIVE_RESOLUTION",
    "SENTENCES",
    "SIGNALS",
    "TIME_RESOLUTION",
    "VERDICTS",
    "ClaimRow",
    "Measure",
    "Sentence",
    "about_verdict",
    "claims_markdown",
    "claims_records",
    "drop_ratio",
    "earlier_method_claim",
    "example_claims",
    "gain_claim",
    "holds_robustly",
    "margin_text",
    "record_number",
    "robust_rows",
    "rows_frame",
    "segment_distance",
    "sentence",
    "sentences",
    "table_cell",
    "untestable_rows",
    "verdict",
    "wall_clearances",
    "with_best",
    "with_ideal",
]
