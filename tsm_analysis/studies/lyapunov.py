"""Study 3, Liapunov functions: ``S`` and ``L`` along the paper's scenes.

``S = (S1^2 + S2^2) / 2`` obeys ``S' = -K (|S1| + |S2|) <= -K sqrt(2 S)`` until
the tracking mode, so ``sqrt(2 S(t)) <= sqrt(2 S(0)) - K t`` and the reaching
time is at most ``sqrt(2 S(0)) / K``. The study measures the largest excess of
``sqrt(2 S)`` over that line during reaching.

``L`` is the terrain's potential at the robot. Along a trajectory

    L' = g . w  +  (g + dL/dt_pos) . t'  +  sum_j dL/dc_j . c_j'
         relative   target motion           mobile obstacles

with ``g = grad_p L``, ``w = v - t'`` (``dL/dt_pos`` and ``dL/dc_j`` are
central differences of :meth:`~tsm_analysis.core.potential.Potential.evaluate`). Paper eq. 17 shows the relative
term is ``-|g| (l_r^2 r^(m/n) + l_theta^2 r) < 0`` in the tracking mode; the
other two are not controlled. Every sample where ``L`` rises by more than
the sliding band allows (``L' > |g| band (1 + r)``: ``w`` is off the surface by
at most ``band`` in ``r'`` and ``r band`` across) gets one cause, in order:
``captured`` (within the capture radius), ``reaching`` (before the tracking
mode), ``offset minimum`` (after reaching, at the paper potential's offset
minimum, docs/method.md section 8: within ``OFFSET_FACTOR`` offsets of the target, the offset
being ``|grad L(t)|`` at the target, or ``beta_r <= 0``, or held at a critical
point, ``|g| <= grad_tolerance r``), ``off surface`` (left the band
after reaching it), then whichever term of ``L'`` is largest: ``mobile
obstacle``, ``target motion`` or ``discretisation`` (the relative term).

The study sets the capture radius to ``CAPTURE_RADIUS`` (the paper scenes'
0.1 hides the offset minimum) and the hold radius to its default.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import pandas as pd

from tsm_analysis.core.direction import SteepestDescent
from tsm_analysis.core.potential import Potential
from tsm_analysis.core.scaling import ClearanceScaling
from tsm_analysis.engines import run_scenarios
from tsm_analysis.results import SimulationResult
from tsm_analysis.results.metrics import sliding_band
from tsm_analysis.scenario import Scenario, load_scenario
from tsm_analysis.scenario.plan import robot_field
from tsm_analysis.studies.runner import quick_runner
from tsm_analysis.studies.study import Study

SCENES = ("paper-7.1", "paper-7.2", "paper-7.3")
#: The causes a rise in ``L`` is put down to (the module docstring gives the rule for each).
CAUSES = (
    "captured",
    "reaching",
    "offset minimum",
    "off surface",
    "mobile obstacle",
    "target motion",
    "discretisation",
)
#: Samples kept per series in the table (for the figure).
SERIES_POINTS = 150
CAPTURE_RADIUS = 1e-3
#: Within this many offsets ``|grad L(t)|`` of the target counts as at the offset minimum.
OFFSET_FACTOR = 3.0


@dataclass(frozen=True)
class LyapunovCase:
    """One scene of the Liapunov study.

    Parameters
    ----------
    scene : str
        Built-in scenario name.
    potential : {'paper', 'corrected'}
        Field kind.
    h : float
        Sample time.
    horizon : float
        Simulated time.
    """

    scene: str
    potential: str = "paper"
    h: float = 1e-3
    horizon: float = 10.0


def scenario_for(case: LyapunovCase) -> Scenario:
    """The built-in scene with the case's potential, ``h`` and horizon.

    Parameters
    ----------
    case : LyapunovCase
        The case.

    Returns
    -------
    Scenario
        The validated scene.
    """
    sc = load_scenario(case.scene)
    return sc.replace(
        controller=dataclasses.replace(sc.controller, hold_radius=None),
        field=dataclasses.replace(sc.field, kind=case.potential),
        simulation=dataclasses.replace(sc.simulation, h=case.h, horizon=case.horizon, capture_radius=CAPTURE_RADIUS),
    )


def _potential(scenario: Scenario, index: int) -> Potential:
    field = robot_field(scenario, index)
    if isinstance(field, ClearanceScaling):
        field = field.field
    if not isinstance(field, SteepestDescent):
        raise ValueError(f"scenario: robot {index} of {scenario.name!r} has no potential (field {field!r})")
    return field.potential


def potential_rate(
    potential: Potential,
    position: np.ndarray,
    velocity: np.ndarray,
    target_position: np.ndarray,
    target_velocity: np.ndarray,
    mobile_centres: np.ndarray,
    mobile_velocities: np.ndarray,
    delta: float = 1e-6,
) -> dict[str, np.ndarray]:
    """``L``, ``|g|`` and the three terms of ``L'`` along a trajectory.

    Parameters
    ----------
    potential : Potential
        The robot's potential.
    position, velocity, target_position, target_velocity : ndarray
        Samples, ``(T, 2)``.
    mobile_centres, mobile_velocities : ndarray
        The other robots, ``(T, nm, 2)``.
    delta : float
        Step of the central differences in the target and mobile positions.

    Returns
    -------
    dict
        ``L``, ``grad_L``, ``relative`` (``g . w``), ``target`` and
        ``mobile`` (the other two terms), each ``(T,)``.
    """
    ev = potential.evaluate(position, target_position, mobile_centres)
    g = ev.gradient
    relative = np.sum(g * (velocity - target_velocity), axis=-1)
    eye = np.eye(2) * delta
    dL_dt = np.stack(
        [
            (
                potential.evaluate(position, target_position + e, mobile_centres).value
                - potential.evaluate(position, target_position - e, mobile_centres).value
            )
            / (2 * delta)
            for e in eye
        ],
        axis=-1,
    )
    target = np.sum((g + dL_dt) * target_velocity, axis=-1)
    mobile = np.zeros_like(relative)
    for j in range(mobile_centres.shape[-2]):
        for k, e in enumerate(eye):
            shift = np.zeros_like(mobile_centres)
            shift[..., j, :] = e
            dL = (
                potential.evaluate(position, target_position, mobile_centres + shift).value
                - potential.evaluate(position, target_position, mobile_centres - shift).value
            ) / (2 * delta)
            mobile = mobile + dL * mobile_velocities[..., j, k]
    return {
        "L": ev.value,
        "grad_L": np.hypot(g[..., 0], g[..., 1]),
        "relative": relative,
        "target": target,
        "mobile": mobile,
    }


def classify_increase(
    terms: dict[str, np.ndarray],
    r: np.ndarray,
    in_band: np.ndarray,
    critical: np.ndarray,
    band: float,
    capture_radius: float,
) -> np.ndarray:
    """The cause of each sample's rise in ``L``, or ``''`` where ``L`` does not rise.

    Parameters
    ----------
    terms : dict
        From :func:`potential_rate`.
    r : ndarray
        Range to the target, ``(T,)``.
    in_band : ndarray
        Whether ``max(|S1|, |S2|) <= band`` (tracking mode), ``(T,)``.
    critical : ndarray
        At the offset minimum: ``beta_r <= 0`` or held at a critical point, ``(T,)``.
    band : float
        Sliding band.
    capture_radius : float
        Range that counts as converged.

    Returns
    -------
    ndarray of str
        One of :data:`~tsm_analysis.studies.lyapunov.CAUSES` or ``''`` per sample.
    """
    total = terms["relative"] + terms["target"] + terms["mobile"]
    rising = total > terms["grad_L"] * band * (1.0 + r)
    reached = np.maximum.accumulate(in_band)
    largest = np.argmax(np.stack([terms["mobile"], terms["target"], terms["relative"]]), axis=0)
    cause = np.array(["mobile obstacle", "target motion", "discretisation"])[largest]
    cause = np.where(~in_band, "off surface", cause)
    cause = np.where(critical, "offset minimum", cause)
    cause = np.where(~reached, "reaching", cause)
    cause = np.where(r <= capture_radius, "captured", cause)
    return np.where(rising, cause, "")


def _downsample(x: np.ndarray) -> list[float]:
    idx = np.unique(np.linspace(0, x.size - 1, SERIES_POINTS).round().astype(int))
    return [float(v) for v in x[idx]]


def robot_rows(case: LyapunovCase, result: SimulationResult) -> list[dict]:
    """Per-robot rows of the Liapunov study from one simulation.

    Parameters
    ----------
    case : LyapunovCase
        The case.
    result : SimulationResult
        Its simulation.

    Returns
    -------
    list of dict
        One row per robot (see :func:`evaluate`).
    """
    sc = result.scenario
    K, h = sc.controller.K, sc.simulation.h
    band = sliding_band(K, h, sc.controller.switching, sc.controller.phi)
    traces = [result.robot(name) for name in sc.robot_names]
    rows = []
    for i, tr in enumerate(traces):
        others = [o for j, o in enumerate(traces) if j != i]
        centres = np.stack([o.position for o in others], axis=-2) if others else np.zeros((tr.time.size, 0, 2))
        cvel = np.stack([o.velocity for o in others], axis=-2) if others else np.zeros((tr.time.size, 0, 2))
        terms = potential_rate(
            _potential(sc, i), tr.position, tr.velocity, tr.target_position, tr.target_velocity, centres, cvel
        )
        in_band = np.maximum(np.abs(tr.S1), np.abs(tr.S2)) <= band
        pot = _potential(sc, i)
        offset = np.hypot(*pot.evaluate(tr.target_position, tr.target_position, centres).gradient.T)
        held = terms["grad_L"] <= sc.field.grad_tolerance * tr.r
        critical = (tr.beta_r <= 0) | held | (tr.r <= OFFSET_FACTOR * offset)
        cause = classify_increase(terms, tr.r, in_band, critical, band, sc.simulation.capture_radius)
        root2S = np.hypot(tr.S1, tr.S2)
        bound_line = np.maximum(root2S[0] - K * tr.time, 0.0)
        reached = np.maximum.accumulate(in_band)
        reaching = ~reached
        excess = float(np.max(root2S[reaching] - bound_line[reaching])) if np.any(reaching) else 0.0
        tracking = in_band & (tr.r > sc.simulation.capture_radius) & ~critical
        tol = terms["grad_L"] * band * (1.0 + tr.r)
        rel_excess = terms["relative"] - tol
        k_reach = int(np.argmax(reached)) if np.any(reached) else None
        rising = cause != ""
        rise_tracking = rising & reached & (cause != "captured")
        k_worst = int(
            np.argmax(np.where(rise_tracking, terms["relative"] + terms["target"] + terms["mobile"], -np.inf))
        )
        row = {
            "scene": case.scene,
            "potential": case.potential,
            "robot": tr.name,
            "h": h,
            "K": K,
            "band": band,
            "S0": float(0.5 * root2S[0] ** 2),
            "reaching_time": None if k_reach is None else float(tr.time[k_reach]),
            "reaching_bound": float(root2S[0] / K),
            "max_bound_excess": excess,
            "tracking_samples": int(np.sum(tracking)),
            "tracking_relative_violations": int(np.sum(tracking & (rel_excess > 0))),
            "max_tracking_relative": float(np.max(terms["relative"][tracking])) if np.any(tracking) else np.nan,
            "L_rising_fraction": float(np.mean(rising)),
            "worst_rise_time": float(tr.time[k_worst]) if np.any(rise_tracking) else np.nan,
            "worst_rise_x": float(tr.position[k_worst, 0]) if np.any(rise_tracking) else np.nan,
            "worst_rise_y": float(tr.position[k_worst, 1]) if np.any(rise_tracking) else np.nan,
            "worst_rise_cause": str(cause[k_worst]) if np.any(rise_tracking) else "",
            "status": result.metrics[tr.name]["status"],
        }
        for c in CAUSES:
            row[f"rise_s_{c.replace(' ', '_')}"] = float(np.sum(cause == c) * h)
        row["series_t"] = _downsample(tr.time)
        row["series_root2S"] = _downsample(root2S)
        row["series_L"] = _downsample(terms["L"])
        row["series_rising"] = _downsample(rising.astype(float))
        rows.append(row)
    return rows


def evaluate(chunk: list[LyapunovCase], engine: str = "batch") -> list[dict]:
    """Simulate the scenes and analyse ``S`` and ``L`` for every robot.

    Parameters
    ----------
    chunk : list of LyapunovCase
        Cases.
    engine : {'batch', 'control'}
        Simulation engine.

    Returns
    -------
    list of dict
        One row per (case, robot): ``reaching_time`` and ``reaching_bound``
        (``sqrt(2 S0)/K``), ``max_bound_excess`` (of ``sqrt(2S)`` over the
        line ``sqrt(2 S0) - K t`` during reaching), the tracking-mode check
        of the relative term (``tracking_relative_violations`` beyond the
        band's tolerance), seconds of rising ``L`` per cause
        (``rise_s_<cause>``), where and why ``L`` rose most after reaching
        (``worst_rise_*``), and downsampled series ``series_*`` (which
        :func:`tabulate` moves to ``table.attrs``).
    """
    results = run_scenarios([scenario_for(c) for c in chunk], engine)
    return [row for c, res in zip(chunk, results, strict=True) for row in robot_rows(c, res)]


def cases(quick: bool) -> list[LyapunovCase]:
    """The scenes of the study.

    Parameters
    ----------
    quick : bool
        Quick size: the paper potential, ``h = 2e-3``, 5 s.

    Returns
    -------
    list of LyapunovCase
        The paper's scenes 7.1-7.3 with the paper and the corrected potential.
    """
    if quick:
        return [LyapunovCase(s, "paper", 2e-3, 5.0) for s in SCENES]
    return [LyapunovCase(s, p, 1e-3, 10.0) for s in SCENES for p in ("paper", "corrected")]


def tabulate(rows: list[dict]) -> pd.DataFrame:
    """The study's table.

    Parameters
    ----------
    rows : list of dict
        From :func:`evaluate`.

    Returns
    -------
    pandas.DataFrame
        One row per (scene, potential, robot). The downsampled series go to
        ``table.attrs['series']`` (keyed by ``(scene, potential, robot)``) for
        the figure, not into the columns, so the printed table, CSV and JSON
        stay one line per robot.
    """
    keys = ("series_t", "series_root2S", "series_L", "series_rising")
    series = {(r["scene"], r["potential"], r["robot"]): {k[7:]: r[k] for k in keys if k in r} for r in rows}
    table = pd.DataFrame([{k: v for k, v in r.items() if k not in keys} for r in rows])
    table.attrs["series"] = series
    return table


def figure(table: pd.DataFrame):
    """``sqrt(2 S)`` against its bound and ``L`` with its rises marked.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`tabulate`.

    Returns
    -------
    matplotlib.figure.Figure
        Top row ``sqrt(2 S)`` (log scale) with the line ``sqrt(2 S0) - K t``;
        bottom row ``L`` with the samples where it rises; one column per
        (scene, potential).
    """
    import matplotlib.pyplot as plt

    groups = list(table.groupby(["scene", "potential"], sort=False))
    fig, axes = plt.subplots(2, max(len(groups), 1), figsize=(4.5 * max(len(groups), 1), 7), squeeze=False)
    for col, ((scene, pot), grp) in enumerate(groups):
        top, bottom = axes[0, col], axes[1, col]
        for _, row in grp.iterrows():
            ser = table.attrs.get("series", {}).get((scene, pot, row["robot"]))
            if not ser:
                continue  # a table read back from CSV has no series
            t = np.asarray(ser["t"])
            (line,) = top.semilogy(t, np.maximum(ser["root2S"], 1e-12), label=row["robot"])
            top.plot(t, np.maximum(np.sqrt(2 * row["S0"]) - row["K"] * t, 1e-12), "--", color=line.get_color(), lw=1)
            L = np.asarray(ser["L"])
            bottom.plot(t, L, color=line.get_color(), label=row["robot"])
            rise = np.asarray(ser["rising"]) > 0
            bottom.plot(t[rise], L[rise], "x", color=line.get_color(), ms=4)
        top.axhline(grp["band"].iloc[0], color="grey", lw=0.5)
        top.set_title(f"{scene} ({pot}): $\\sqrt{{2S}}$, bound dashed")
        top.set_xlabel("time (s)")
        top.set_ylabel("$\\sqrt{2S}$")
        top.legend(fontsize=7)
        bottom.set_title("L; x where L rises")
        bottom.set_xlabel("time (s)")
        bottom.set_ylabel("L")
        bottom.legend(fontsize=7)
    fig.tight_layout()
    return fig


STUDY = Study(
    name="lyapunov",
    description="S against its reaching bound and where L fails to decrease, on the paper's scenes",
    cases=cases,
    evaluate=evaluate,
    tabulate=tabulate,
    figure=figure,
)

#: Run the whole study in this process: ``run(quick=True, engine='batch')``.
run = quick_runner(STUDY)
