"""The paper's section 7 claims, measured on simulation results.

One :class:`ClaimRow` per claim, control signal and potential. The paper
does not say which control its numbers refer to, so every control claim is
measured on each of ``u_r``, ``u_theta`` (the polar accelerations of eq. 4) and
the Cartesian command ``|a|``. Verdicts follow fixed rules, stated here and in
paper/README.md, never tuned per claim:

* a bound ("< 6", "within 2 s"): ``yes`` if every robot meets it, ``partly``
  if one of the two does, ``no`` otherwise;
* an approximate value ("about 5 s", "about 17"): ``yes`` within 20 %,
  ``partly`` within 50 %, ``no`` beyond;
* "controls drop sharply at the switch": the mean ``|signal|`` over the
  ``DROP_WINDOW`` seconds before the switch to tracking mode (the reaching
  time) over the mean after it; ``yes`` if that ratio is at least
  ``DROP_RATIO`` for every robot, ``partly`` for one;
* claims the simulation cannot test (comparisons with the authors' earlier
  papers, the untried beta scaling) are listed with ``n/a``; claim 7.4 is
  measured against a reconstruction of the authors' earlier Cartesian method
  (:func:`earlier_method_claim`).

A collision fails every claim of its run: the metrics stop at contact.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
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
COLUMNS = ("example", "claim", "paper", "measured", "holds", "assumptions", "signal", "potential")
#: The ideal engine's columns of a row, beside :data:`COLUMNS`.
IDEAL_COLUMNS = ("ideal_measured", "ideal_holds")
#: Assumption set B's columns and the share of the plausible space where the claim holds.
BEST_COLUMNS = ("best_measured", "best_holds", "share")


@dataclass(frozen=True)
class ClaimRow:
    """One claim measured in one run.

    Parameters
    ----------
    example : str
        Paper section (``'7.1'`` ...).
    claim : str
        What the paper says, in short.
    paper : str
        The paper's value.
    measured : str
        The measured value, formatted (robot by robot where it matters).
    holds : str
        ``yes``, ``partly``, ``no`` or ``n/a``.
    assumptions : str
        Name of the assumption set (see paper/README.md).
    signal : str
        The quantity measured: ``u_r``, ``u_th``, ``|a|``, or what else.
    potential : str
        ``paper`` or ``corrected``.
    value : float or None
        The number behind `measured` (worst robot), for tables and sweeps.
    ideal_measured, ideal_holds : str
        The same claim measured in the ideal engine's run (empty when not run).
    ideal_value : float or None
        The number behind `ideal_measured`.
    best_measured, best_holds : str
        The same claim measured under assumption set B, the joint search's
        best setting (empty when not run).
    best_value : float or None
        The number behind `best_measured`.
    share : str
        The share of the plausible space where the claim holds, with its
        95 % interval (empty where the search did not measure it).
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
    ideal_measured: str = ""
    ideal_holds: str = ""
    ideal_value: float | None = None
    best_measured: str = ""
    best_holds: str = ""
    best_value: float | None = None
    share: str = ""


def _same_claim(row: ClaimRow, twin: ClaimRow) -> None:
    if (twin.example, twin.claim, twin.signal, twin.potential) != (row.example, row.claim, row.signal, row.potential):
        raise ValueError(f"twin: {twin.claim!r} ({twin.signal}) is not the claim {row.claim!r} ({row.signal})")


def with_best(row: ClaimRow, twin: ClaimRow, share: str = "") -> ClaimRow:
    """A claim row with the verdict of the same claim under assumption set B.

    Parameters
    ----------
    row : ClaimRow
        The row under A.
    twin : ClaimRow
        The same claim measured in B's run.
    share : str
        The share of the space where it holds (formatted).

    Returns
    -------
    ClaimRow
        `row` with ``best_measured``, ``best_holds``, ``best_value``, ``share``.

    Raises
    ------
    ValueError
        If `twin` is another claim.
    """
    _same_claim(row, twin)
    return dataclasses.replace(
        row, best_measured=twin.measured, best_holds=twin.holds, best_value=twin.value, share=share
    )


def with_ideal(row: ClaimRow, twin: ClaimRow) -> ClaimRow:
    """A claim row with the verdict of the same claim in the ideal engine's run.

    Parameters
    ----------
    row : ClaimRow
        The sampled run's row.
    twin : ClaimRow
        The ideal run's row of the same claim.

    Returns
    -------
    ClaimRow
        `row` with ``ideal_measured``, ``ideal_holds`` and ``ideal_value``.

    Raises
    ------
    ValueError
        If `twin` is another claim.
    """
    _same_claim(row, twin)
    return dataclasses.replace(row, ideal_measured=twin.measured, ideal_holds=twin.holds, ideal_value=twin.value)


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


def path_diversion(result: SimulationResult, name: str, disc: int = 0) -> tuple[float, float, float]:
    """How far a robot's path turned away from the direct approach past a disc.

    The direct approach is the chord from the robot's start to the point where
    it ends (converged, or at the end of the run).

    Parameters
    ----------
    result : SimulationResult
        The run.
    name : str
        Robot name.
    disc : int
        Index of the stationary disc in ``scenario.discs``.

    Returns
    -------
    deviation : float
        Largest distance of the path from the chord.
    chord_gap : float
        Clearance of the chord from the disc (grown by the robot's radius);
        < 0 means the direct approach runs into it.
    path_gap : float
        Smallest clearance of the path from that disc.
    """
    sc = result.scenario
    spec = sc.robots[sc.robot_names.index(name)]
    d = sc.discs[disc]
    radius = d.radius + spec.radius
    tr = result.robot(name)
    conv = result.metrics[name]["convergence_time"]
    end = len(tr.time) if conv is None else int(np.searchsorted(tr.time, conv)) + 1
    path = tr.position[:end]
    a, b = path[0], path[-1]
    chord = b - a
    length = float(np.hypot(*chord))
    unit = chord / max(length, 1e-12)
    rel = path - a
    deviation = float(np.max(np.abs(rel[:, 0] * unit[1] - rel[:, 1] * unit[0])))
    c = np.asarray(d.centre) - a
    s = float(np.clip(c @ unit, 0.0, length))
    chord_gap = float(np.hypot(*(c - s * unit))) - radius
    path_gap = float(np.min(np.hypot(*(path - np.asarray(d.centre)).T))) - radius
    return deviation, chord_gap, path_gap


def _fmt(x: float | None) -> str:
    return "-" if x is None else f"{x:.3g}"


def _per_robot(names: Sequence[str], values: Sequence[float | None], unit: str = "") -> str:
    return ", ".join(
        f"{n.replace('robot', 'R')} {_fmt(v)}{unit if v is not None else ''}"
        for n, v in zip(names, values, strict=True)
    )


def _bound_verdict(ok: Sequence[bool]) -> str:
    n = sum(bool(o) for o in ok)
    return "yes" if n == len(ok) else ("partly" if n > 0 else "no")


def about_verdict(value: float | None, target: float, tolerance: tuple[float, float] = ABOUT_TOLERANCE) -> str:
    """Verdict on an "about `target`" claim.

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


def _collided(result: SimulationResult) -> list[str]:
    return [n for n in result.scenario.robot_names if result.metrics[n]["status"] == "collision"]


def _collision_note(result: SimulationResult) -> str:
    hits = _collided(result)
    return "; ".join(f"{n} collided at {result.metrics[n]['collision_time']:.3g} s" for n in hits)


def peak_claim(result: SimulationResult, signal: str, bound: float) -> tuple[str, str, float]:
    """Peak ``|signal|`` of every robot over the run against a bound.

    Parameters
    ----------
    result : SimulationResult
        The run.
    signal : str
        Which control: ``'u_r'``, ``'u_theta'`` or ``'|a|'``.
    bound : float
        The paper's upper bound.

    Returns
    -------
    measured, holds : str
        Formatted values and verdict.
    value : float
        The largest peak.
    """
    names = result.scenario.robot_names
    peaks = [result.metrics[n][_PEAK_KEY[signal]] for n in names]
    holds = "no" if _collided(result) else _bound_verdict([p < bound for p in peaks])
    note = _collision_note(result)
    return _per_robot(names, peaks) + (f" ({note})" if note else ""), holds, float(max(peaks))


def time_claim(result: SimulationResult, key: str, bound: float | None = None, about: float | None = None) -> tuple:
    """A time metric of every robot against a bound or an approximate value.

    Parameters
    ----------
    result : SimulationResult
        The run.
    key : {'convergence_time', 'reaching_time'}
        Which metric.
    bound : float, optional
        Upper bound ("within", "under").
    about : float, optional
        Approximate value ("about").

    Returns
    -------
    measured, holds : str
        Formatted values and verdict.
    value : float or None
        The latest robot's time (None if one never got there).
    """
    names = result.scenario.robot_names
    times = [result.metrics[n][key] for n in names]
    worst = None if any(t is None for t in times) else float(max(times))
    if _collided(result):
        holds = "no"
    elif bound is not None:
        holds = _bound_verdict([t is not None and t <= bound for t in times])
    else:
        holds = about_verdict(worst, float(about))
    note = _collision_note(result)
    return _per_robot(names, times, " s") + (f" ({note})" if note else ""), holds, worst


def drop_claim(result: SimulationResult, signal: str) -> tuple[str, str, float | None]:
    """The drop of a control at the switch to tracking mode, robot by robot.

    Parameters
    ----------
    result : SimulationResult
        The run.
    signal : str
        Which control: ``'u_r'``, ``'u_theta'`` or ``'|a|'``.

    Returns
    -------
    measured, holds : str
        Before/after ratios (``x``) and verdict.
    value : float or None
        The smallest ratio.
    """
    names = result.scenario.robot_names
    ratios = [drop_ratio(result.robot(n), signal, result.metrics[n]["reaching_time"]) for n in names]
    holds = _bound_verdict([r is not None and r >= DROP_RATIO for r in ratios])
    known = [r for r in ratios if r is not None]
    return _per_robot(names, ratios, "x"), holds, (float(min(known)) if len(known) == len(ratios) else None)


def diversion_claim(result: SimulationResult) -> tuple[str, str, float]:
    """Whether both robots turned round the origin disc that blocked the direct approach.

    Parameters
    ----------
    result : SimulationResult
        The run (its first disc is the origin obstacle).

    Returns
    -------
    measured, holds : str
        Each robot's largest deviation from the chord, and the verdict: a
        robot diverts if its chord runs into the disc, its path does not, and
        it ends converged.
    value : float
        The smallest deviation.
    """
    names = result.scenario.robot_names
    parts, ok, devs = [], [], []
    for n in names:
        dev, chord_gap, path_gap = path_diversion(result, n)
        devs.append(dev)
        ok.append(chord_gap < 0 < path_gap and result.metrics[n]["status"] == "converged")
        parts.append(
            f"{n.replace('robot', 'R')} {dev:.2g} off a chord {'through' if chord_gap < 0 else 'clear of'} the disc"
        )
    holds = "no" if _collided(result) else _bound_verdict(ok)
    note = _collision_note(result)
    return ", ".join(parts) + (f" ({note})" if note else ""), holds, float(min(devs))


def _row(example, claim, paper, measured, holds, assumptions, signal, potential, value) -> ClaimRow:
    return ClaimRow(example, claim, paper, measured, holds, assumptions, signal, potential, value)


#: What section 7 states, per example: claim -> the paper's value (the ``paper`` column).
PAPER_VALUES: dict[str, dict[str, str]] = {
    "7.1": {
        "peak control": "< 6",
        "tracking mode reached": "within 2 s",
        "convergence": "about 5 s",
        "controls drop sharply at the switch to tracking mode": "sharp drop",
    },
    "7.2": {
        "peak control": "< 4",
        "convergence": "within 4 s",
        "both robots divert round the origin disc": "both",
        "controls drop sharply at the switch to tracking mode": "sharp drop",
    },
    "7.3": {
        "robot2's angular-acceleration spike": "about 17",
        "convergence": "under 4 s",
        "controls drop sharply at the switch to tracking mode": "sharp drop",
    },
}


def example_claims(example: str, result: SimulationResult, potential: str, assumptions: str) -> list[ClaimRow]:
    """Every claim of one example measured in one run.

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
        In the order the paper states them.
    """
    if example not in EXAMPLES:
        raise ValueError(f"example: expected one of {EXAMPLES}, got {example!r}")
    rows: list[ClaimRow] = []

    def add(claim: str, signal: str, out: tuple) -> None:
        paper = PAPER_VALUES[example][claim]
        rows.append(_row(example, claim, paper, out[0], out[1], assumptions, signal, potential, out[2]))

    if example in ("7.1", "7.2"):
        bound = 6.0 if example == "7.1" else 4.0
        for sig in SIGNALS:
            add("peak control", sig, peak_claim(result, sig, bound))
    if example == "7.1":
        add("tracking mode reached", "S1, S2", time_claim(result, "reaching_time", bound=2.0))
        add("convergence", "r", time_claim(result, "convergence_time", about=5.0))
    if example == "7.2":
        add("convergence", "r", time_claim(result, "convergence_time", bound=4.0))
        add("both robots divert round the origin disc", "path", diversion_claim(result))
    if example == "7.3":
        name = result.scenario.robot_names[1]
        for sig in SIGNALS:
            peak = result.metrics[name][_PEAK_KEY[sig]]
            measured = f"R2 {peak:.3g}" + (f" ({_collision_note(result)})" if _collided(result) else "")
            holds = "no" if _collided(result) else about_verdict(peak, 17.0)
            add("robot2's angular-acceleration spike", sig, (measured, holds, float(peak)))
        add("convergence", "r", time_claim(result, "convergence_time", bound=4.0))
    for sig in SIGNALS:
        add("controls drop sharply at the switch to tracking mode", sig, drop_claim(result, sig))
    return rows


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
    (``yes``) when every ratio is below :data:`HALF`, ``partly`` when some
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
    """Claim rows as a DataFrame (the claims table's columns with the ``value`` numbers).

    Parameters
    ----------
    rows : sequence of ClaimRow
        The rows.

    Returns
    -------
    pandas.DataFrame
        One row per claim row.
    """
    columns = [*COLUMNS, "value", *IDEAL_COLUMNS, "ideal_value", "best_measured", "best_holds", "best_value", "share"]
    return pd.DataFrame([asdict(r) for r in rows], columns=columns)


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


def claims_markdown(rows: Sequence[ClaimRow]) -> str:
    """The claims table in Markdown (what paper/README.md embeds).

    Parameters
    ----------
    rows : sequence of ClaimRow
        The rows.

    Returns
    -------
    str
        A pipe table with a header, ending in a newline: the claim, then
        what the sampled run measured and its verdict, then (when run) the
        same in the ideal engine, then under assumption set B and the share
        of the plausible space where the claim holds.
    """
    setting = rows[0].assumptions if rows else "A"
    header = ["example", "claim", "paper", "signal", "potential", f"{setting}: measured", "holds"]
    fields = ["example", "claim", "paper", "signal", "potential", "measured", "holds"]
    if any(r.ideal_holds for r in rows):
        header += [f"{setting}, ideal: measured", "holds"]
        fields += ["ideal_measured", "ideal_holds"]
    if any(r.best_holds for r in rows):
        header += ["B: measured", "holds", "share of the space holding (95 %)"]
        fields += ["best_measured", "best_holds", "share"]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for r in rows:
        lines.append("| " + " | ".join(table_cell(getattr(r, c) or "-") for c in fields) + " |")
    return "\n".join(lines) + "\n"


def claims_records(rows: Sequence[ClaimRow]) -> list[dict[str, Any]]:
    """Claim rows as JSON-ready dicts.

    Parameters
    ----------
    rows : sequence of ClaimRow
        The rows.

    Returns
    -------
    list of dict
        One dict per row, every field of :class:`ClaimRow`.
    """
    return [asdict(r) for r in rows]
