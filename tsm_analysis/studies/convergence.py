"""Study 1, convergence: measured times against the closed forms of ``theory``.

Three kinds of case, each one directionless single-robot simulation
(:func:`~tsm_analysis.scenario.library.sliding_scenario`):

``t_f``
    Start on the sliding surface at range ``r0``; the time to the capture
    radius ``eps`` against ``t_f = n/(n-m) (r0^((n-m)/n) - eps^((n-m)/n)) / beta_r``
    (paper eq. 9), for stationary and moving (line, circle) targets.
``reaching``
    Start at rest off the surface; the time to the tracking mode against the
    exact ``max(|S1(0)|, |S2(0)|) / K`` and the Liapunov bound
    ``sqrt(2 S(0)) / K`` (paper eq. 5).
``order``
    The ``t_f`` case at several step sizes ``h``: the relative error against
    ``h`` on a log-log plot, whose slope is the order of convergence of the
    sampled-data loop.

Every reported time states ``h`` and the capture radius (docs/method.md section 8, flaw 6).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import pandas as pd

from tsm_analysis import theory
from tsm_analysis.core.sliding import sliding_state
from tsm_analysis.core.targets import CircleTarget, LineTarget, StationaryTarget, Target
from tsm_analysis.engines import run_scenarios
from tsm_analysis.scenario import Scenario
from tsm_analysis.scenario.library import SlidingLaw, sliding_scenario
from tsm_analysis.studies.runner import quick_runner
from tsm_analysis.studies.stats import loglog_fit
from tsm_analysis.studies.study import Study

#: Exponents of the study: every ``1 <= m < n <= 7`` with ``2m > n``.
EXPONENTS = tuple((m, n) for n in range(2, 8) for m in range(1, n) if 2 * m > n)
TARGETS = ("stationary", "line", "circle")
CAPTURE_RADIUS = 1e-3
#: Bearing of the robot's start from the target, radians.
BEARING = 0.6


@dataclass(frozen=True)
class ConvergenceCase:
    """One simulation of the convergence study.

    Parameters
    ----------
    kind : {'t_f', 'reaching', 'order'}
        What the case measures.
    r0, beta_r : float
        Initial range and constant sliding parameter.
    m, n : int
        Terminal exponent.
    target : {'stationary', 'line', 'circle'}
        Target motion.
    h : float
        Sample time.
    K : float
        Reaching gain.
    """

    kind: str
    r0: float
    beta_r: float
    m: int
    n: int
    target: str
    h: float = 1e-3
    K: float = 1.0


def make_target(kind: str) -> Target:
    """The target motions of the study.

    Parameters
    ----------
    kind : {'stationary', 'line', 'circle'}
        Stationary at the origin; a line at ``(1.2, -0.9)`` per s (it crosses
        the robot's bearing, so a rest start has ``S2(0) != 0``); a circle of
        radius 1 at 0.5 rad/s.

    Returns
    -------
    Target
        The target object.
    """
    if kind == "stationary":
        return StationaryTarget((0.0, 0.0))
    if kind == "line":
        return LineTarget((0.0, 0.0), (1.2, -0.9))
    if kind == "circle":
        return CircleTarget((0.0, 0.0), 1.0, 0.5)
    raise ValueError(f"kind: expected one of {TARGETS}, got {kind!r}")


def initial_sliding(case: ConvergenceCase) -> tuple[float, float]:
    """``S1(0), S2(0)`` of a case that starts at rest.

    Parameters
    ----------
    case : ConvergenceCase
        The case.

    Returns
    -------
    s1, s2 : float
        :func:`~tsm_analysis.core.sliding.sliding_state` of the robot at
        rest at range ``r0`` and bearing :data:`~tsm_analysis.studies.convergence.BEARING` from the target:
        ``S1 = w.e_r + beta_r r0^(m/n)``, ``S2 = w.e_theta / r0`` with ``w = -t'(0)``.
    """
    state = make_target(case.target)(0.0)
    position = state.position + case.r0 * np.array([np.cos(BEARING), np.sin(BEARING)])
    s1, s2 = sliding_state(position, np.zeros(2), state.position, state.velocity, case.beta_r, 0.0, case.m, case.n)
    return float(s1), float(s2)


def scenario_for(case: ConvergenceCase) -> Scenario:
    """The simulated scene of a case.

    Parameters
    ----------
    case : ConvergenceCase
        The case.

    Returns
    -------
    Scenario
        On the surface for ``t_f`` and ``order``, at rest for ``reaching``.
    """
    on_surface = case.kind != "reaching"
    if on_surface:
        needed = 1.1 * theory.convergence_time(case.r0, case.beta_r, case.m, case.n) + 0.2
    else:
        s1, s2 = initial_sliding(case)
        # Reaching only: stop once tracking mode is surely reached.
        needed = 1.2 * theory.reaching_time(s1, s2, case.K) + 0.1
    # Horizons rounded up to a power of 2: scenes with equal grids batch together.
    horizon = float(2.0 ** np.ceil(np.log2(needed)))
    return sliding_scenario(
        case.r0,
        SlidingLaw(case.beta_r, case.m, case.n, K=case.K),
        h=case.h,
        capture_radius=CAPTURE_RADIUS,
        target=make_target(case.target),
        on_surface=on_surface,
        bearing=BEARING,
        horizon=horizon,
    )


def cases(quick: bool) -> list[ConvergenceCase]:
    """The cases of the study.

    Parameters
    ----------
    quick : bool
        The small size (a few seconds with the python-control engine).

    Returns
    -------
    list of ConvergenceCase
        ``t_f`` cases over ``r0`` (log-spaced in [0.1, 10]), ``beta_r``,
        ``(m, n)`` and target; ``reaching`` cases over ``r0``, ``K`` and
        target; ``order`` cases over ``h``.
    """
    if quick:
        tf = [ConvergenceCase("t_f", r0, 1.0, 3, 5, "stationary") for r0 in (0.1, 2.0)]
        tf += [ConvergenceCase("t_f", 1.0, 2.0, 2, 3, "stationary"), ConvergenceCase("t_f", 0.5, 1.0, 3, 5, "circle")]
        reach = [ConvergenceCase("reaching", 2.0, 1.0, 3, 5, t, K=2.0) for t in ("stationary", "line")]
        order = [ConvergenceCase("order", 0.5, 1.0, 3, 5, "stationary", h=h) for h in (4e-3, 2e-3, 1e-3)]
        return tf + reach + order
    r0s = np.geomspace(0.1, 10.0, 7)
    tf = [
        ConvergenceCase("t_f", float(r0), beta, m, n, "stationary")
        for m, n in EXPONENTS
        for beta in (0.5, 1.0, 2.0)
        for r0 in r0s
    ]
    tf += [
        ConvergenceCase("t_f", float(r0), 1.0, m, n, tgt)
        for m, n in EXPONENTS
        for tgt in ("line", "circle")
        for r0 in r0s
    ]
    reach = [
        ConvergenceCase("reaching", float(r0), 1.0, 3, 5, tgt, K=K)
        for r0 in (0.5, 2.0, 5.0)
        for K in (0.5, 1.0, 2.0, 4.0)
        for tgt in TARGETS
    ]
    order = [
        ConvergenceCase("order", 1.0, 1.0, m, n, tgt, h=h)
        for h in (4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4)
        for m, n in ((3, 5), (2, 3), (6, 7))
        for tgt in ("stationary", "circle")
    ]
    return tf + reach + order


def _measured(case: ConvergenceCase, metrics: dict) -> float:
    value = metrics["reaching_time" if case.kind == "reaching" else "convergence_time"]
    return np.nan if value is None else float(value)


def _row(case: ConvergenceCase, metrics: dict, ideal: dict) -> dict:
    row = {
        "kind": case.kind,
        "r0": case.r0,
        "beta_r": case.beta_r,
        "m": case.m,
        "n": case.n,
        "target": case.target,
        "h": case.h,
        "K": case.K,
        "capture_radius": CAPTURE_RADIUS,
    }
    captured_first = False
    if case.kind == "reaching":
        s1, s2 = initial_sliding(case)
        value = theory.reaching_time(s1, s2, case.K)
        bound = theory.reaching_time_bound(0.5 * (s1**2 + s2**2), case.K)
        measured = metrics["reaching_time"]
        conv = metrics["convergence_time"]
        # The range can close before S2 reaches 0: captured in the reaching phase.
        captured_first = measured is None and conv is not None and conv < value
    else:
        value = theory.convergence_time(case.r0, case.beta_r, case.m, case.n, CAPTURE_RADIUS)
        bound = np.nan
        measured = metrics["convergence_time"]
    measured = np.nan if measured is None else float(measured)
    if np.isfinite(measured):
        error = abs(measured - value) / value
    else:
        error = np.nan if captured_first else np.inf
    ideal_value = _measured(case, ideal)
    row.update(
        theory=float(value),
        bound=float(bound),
        measured=measured,
        relative_error=error,
        ideal=ideal_value,
        ideal_error=abs(ideal_value - value) / value if np.isfinite(ideal_value) else np.nan,
        # How far the sampled loop is from the continuous-time system it samples.
        error_to_ideal=abs(measured - ideal_value) / ideal_value if np.isfinite(measured * ideal_value) else np.nan,
        captured_first=captured_first,
        # The sampled law holds S1 to about K h; against the surface speed at the capture radius:
        chatter_ratio=case.K * case.h / (case.beta_r * CAPTURE_RADIUS ** (case.m / case.n)),
    )
    return row


def evaluate(chunk: list[ConvergenceCase], engine: str = "batch") -> list[dict]:
    """Simulate a chunk of cases and compare with the theory.

    Parameters
    ----------
    chunk : list of ConvergenceCase
        Cases.
    engine : {'batch', 'control'}
        Simulation engine.

    Returns
    -------
    list of dict
        One row per case: the case's parameters, ``theory``, ``bound``
        (reaching only), ``measured``, ``ideal`` (the same time in the ideal
        engine) with ``ideal_error`` against theory and ``error_to_ideal``
        (the sampled value against the ideal one), ``relative_error`` (NaN for a reaching
        case ``captured_first``: the range closed before ``S2`` reached 0, so
        there is no tracking mode to time) and ``chatter_ratio``, ``K h`` over
        the surface speed ``beta_r eps^(m/n)`` at the capture radius: the
        ``t_f`` error grows with it (a sampled law holds ``S1`` only to
        ``O(K h)``).
    """
    scenes = [scenario_for(c) for c in chunk]
    # The same scenes in the ideal engine (event times), once per scene the chunk shares.
    ideal_scenes = {}
    for c, sc in zip(chunk, scenes, strict=True):
        key = dataclasses.replace(c, h=IDEAL_H)
        ideal_scenes.setdefault(key, ideal_scenario(sc))
    keys = list(ideal_scenes)
    results = run_scenarios(scenes + [ideal_scenes[k] for k in keys], engine)
    ideal = dict(zip(keys, results[len(scenes) :], strict=True))
    return [
        _row(c, res.metrics["robot1"], ideal[dataclasses.replace(c, h=IDEAL_H)].metrics["robot1"])
        for c, res in zip(chunk, results[: len(scenes)], strict=True)
    ]


#: Output spacing of the ideal runs (their event times do not depend on it).
IDEAL_H = 1e-3


def ideal_scenario(scenario: Scenario) -> Scenario:
    """A case's scene in the ideal engine.

    Parameters
    ----------
    scenario : Scenario
        The sampled scene.

    Returns
    -------
    Scenario
        The same scene in ``ideal`` mode, output every :data:`IDEAL_H`.
    """
    return scenario.replace(simulation=dataclasses.replace(scenario.simulation, mode="ideal", h=IDEAL_H))


def convergence_order(table: pd.DataFrame) -> pd.DataFrame:
    """Fitted order of convergence of the ``order`` cases.

    Parameters
    ----------
    table : pandas.DataFrame
        Rows of :func:`evaluate`.

    Returns
    -------
    pandas.DataFrame
        One row per ``(m, n, target)``: the slope of ``log(relative_error)``
        against ``log(h)``, column ``order``.
    """
    rows = []
    sub = table[(table["kind"] == "order") & np.isfinite(table["relative_error"]) & (table["relative_error"] > 0)]
    for (m, n, tgt), grp in sub.groupby(["m", "n", "target"]):
        if grp["h"].nunique() >= 2:
            slope, _ = loglog_fit(grp["h"], grp["relative_error"])
            rows.append({"m": m, "n": n, "target": tgt, "order": slope})
    return pd.DataFrame(rows, columns=["m", "n", "target", "order"])


def tabulate(rows: list[dict]) -> pd.DataFrame:
    """The study's table, with the fitted order on the ``order`` rows.

    Parameters
    ----------
    rows : list of dict
        From :func:`evaluate`.

    Returns
    -------
    pandas.DataFrame
        One row per case; column ``fitted_order`` is set on ``order`` rows.
    """
    table = pd.DataFrame(rows)
    table["fitted_order"] = np.nan
    for _, fit in convergence_order(table).iterrows():
        sel = (table["kind"] == "order") & (table["m"] == fit["m"]) & (table["n"] == fit["n"])
        table.loc[sel & (table["target"] == fit["target"]), "fitted_order"] = fit["order"]
    return table


def figure(table: pd.DataFrame):
    """Measured against theory, and the relative error against ``h``.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`tabulate`.

    Returns
    -------
    matplotlib.figure.Figure
        Three panels: ``t_f``, reaching time (with the Liapunov bound), and
        the log-log error plot with the fitted orders.
    """
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    tf = table[table["kind"] == "t_f"]
    ax = axes[0]
    for tgt, grp in tf.groupby("target"):
        ax.loglog(grp["theory"], grp["measured"], "o", ms=4, label=tgt)
    lim = [tf["theory"].min() * 0.8, tf["theory"].max() * 1.2] if len(tf) else [0.1, 10]
    ax.loglog(lim, lim, "k--", lw=1, label="theory")
    ax.set_xlabel("theoretical $t_f$ (s)")
    ax.set_ylabel("measured $t_f$ (s)")
    ax.set_title(f"convergence time, capture radius {CAPTURE_RADIUS:g}")
    ax.legend()
    ax = axes[1]
    rc = table[table["kind"] == "reaching"]
    ax.plot(rc["theory"], rc["measured"], "o", label="measured vs exact")
    ax.plot(rc["theory"], rc["bound"], "^", mfc="none", label="Liapunov bound")
    if len(rc):
        lim = [0, max(rc["bound"].max(), rc["measured"].max()) * 1.05]
        ax.plot(lim, lim, "k--", lw=1)
    ax.set_xlabel("exact reaching time $\\max|S_i(0)|/K$ (s)")
    ax.set_ylabel("time (s)")
    ax.set_title("reaching time")
    ax.legend()
    ax = axes[2]
    od = table[table["kind"] == "order"]
    for (m, n, tgt), grp in od.groupby(["m", "n", "target"]):
        grp = grp.sort_values("h")
        order = grp["fitted_order"].iloc[0]
        line = ax.loglog(grp["h"], grp["error_to_ideal"], "o-", label=f"m/n={m}/{n} {tgt}: order {order:.2f}")[0]
        ax.axhline(max(grp["ideal_error"].max(), 1e-16), color=line.get_color(), ls=":", lw=0.8)
    ax.set_xlabel("step size h (s)")
    ax.set_ylabel("sampled $t_f$ against the ideal engine's")
    ax.set_title("the sampled loop converging to the ideal one (dotted: ideal against theory)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


STUDY = Study(
    name="convergence",
    description="convergence and reaching times against theory; error against step size",
    cases=cases,
    evaluate=evaluate,
    tabulate=tabulate,
    figure=figure,
)

#: Run the whole study in this process: ``run(quick=True, engine='batch')``.
run = quick_runner(STUDY)
