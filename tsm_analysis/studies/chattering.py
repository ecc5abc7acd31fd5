"""Study 4, chattering: the sliding band and the control's variation (docs/method.md section 8, flaw 6).

A sampled ``sgn`` law holds ``S`` only to ``O(K h)``: between samples the
held command moves ``S1`` by ``K h``, so the band of ``|S1|`` about the surface
should scale like ``K h`` and the control switch every sample. A boundary
layer (``sat``, ``tanh`` of width ``phi``) trades the switching for a band of
order ``phi`` and a slower approach of the surface.

One directionless robot starts on the surface at ``r0 = R0`` behind a target
moving on a circle, for ``sign`` over ``h`` and ``K``, and for ``sat`` and
``tanh`` over ``phi``; with the target's acceleration fed forward, and
without (then ``t''`` is a matched disturbance of size ``omega^2 R`` that the
switching term must dominate: a boundary layer then settles at ``S ~ phi d /
K`` instead of 0). Over the sliding window (``r >= R_WINDOW``, away from the
terminal region where the unfed tangential disturbance ``t''.e_theta / r``
outgrows ``K``, flaw 3 of docs/method.md section 8) the study measures the band ``max |S1|`` (and
``max |S2|``), the total variation per second of ``u_r`` and ``u_theta``, and
the costs: the convergence time against ``t_f`` and the residual range (the
largest ``r`` over the last second of the run, after the theoretical
convergence).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import pandas as pd

from tsm_analysis import theory
from tsm_analysis.core.sliding import SWITCHING
from tsm_analysis.core.targets import CircleTarget
from tsm_analysis.engines import run_scenarios
from tsm_analysis.results import SimulationResult
from tsm_analysis.scenario import Scenario
from tsm_analysis.scenario.library import SlidingLaw, sliding_scenario
from tsm_analysis.studies.runner import quick_runner
from tsm_analysis.studies.stats import loglog_fit
from tsm_analysis.studies.study import Study

R0 = 2.0
CAPTURE_RADIUS = 2e-3
#: The band and variation are measured where ``r >= R_WINDOW``.
R_WINDOW = 0.3
#: Time simulated after the theoretical convergence, to see the residual.
AFTER = 1.5
TARGET = CircleTarget((0.0, 0.0), 1.0, 0.5)


@dataclass(frozen=True)
class ChatterCase:
    """One simulation of the chattering study.

    Parameters
    ----------
    switching : {'sign', 'sat', 'tanh'}
        Switching law.
    h : float
        Sample time.
    phi : float
        Boundary-layer width (``sat``, ``tanh``).
    K : float
        Reaching gain.
    feedforward : bool
        Feed the target's acceleration forward.
    """

    switching: str
    h: float
    phi: float = 0.05
    K: float = 1.0
    feedforward: bool = True


def scenario_for(case: ChatterCase) -> Scenario:
    """The simulated scene of a case.

    Parameters
    ----------
    case : ChatterCase
        The case.

    Returns
    -------
    Scenario
        On the surface at ``r0 = R0`` behind the circling target.
    """
    horizon = theory.convergence_time(R0, 1.0, 3, 5) + AFTER
    law = SlidingLaw(1.0, 3, 5, K=case.K)
    sc = sliding_scenario(R0, law, h=case.h, capture_radius=CAPTURE_RADIUS, target=TARGET, horizon=horizon)
    ctrl = dataclasses.replace(sc.controller, switching=case.switching, phi=case.phi, feedforward=case.feedforward)
    return sc.replace(controller=ctrl)


def cases(quick: bool) -> list[ChatterCase]:
    """The cases of the study.

    Parameters
    ----------
    quick : bool
        Quick size.

    Returns
    -------
    list of ChatterCase
        ``sign`` over ``h`` (and ``K``), ``sat`` and ``tanh`` over ``phi`` at ``h = 1e-3``.
    """
    if quick:
        hs, Ks, phis, ffs = (1e-3, 2e-3, 4e-3), (1.0,), (0.01, 0.05, 0.2), (False,)
    else:
        hs, Ks = (2.5e-4, 5e-4, 1e-3, 2e-3, 4e-3, 8e-3), (0.5, 1.0, 2.0)
        phis, ffs = (0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2), (True, False)
    out = [
        ChatterCase("sign", h, K=K, feedforward=ff)
        for ff in ffs
        for K in Ks
        for h in hs
        if 30 * K * h**2 < CAPTURE_RADIUS
    ]
    out += [ChatterCase(law, 1e-3, phi, feedforward=ff) for ff in ffs for law in ("sat", "tanh") for phi in phis]
    return out


def total_variation_rate(u: np.ndarray, time: np.ndarray) -> float:
    """Total variation of a sampled signal per unit time.

    Parameters
    ----------
    u : ndarray
        Samples, ``(T,)``, ``T >= 2``.
    time : ndarray
        Their times, ``(T,)``.

    Returns
    -------
    float
        ``sum |u_{k+1} - u_k| / (t_end - t_start)``.
    """
    if u.size < 2:
        raise ValueError(f"u: expected at least two samples, got {u.size}")
    return float(np.sum(np.abs(np.diff(u))) / (time[-1] - time[0]))


def chatter_row(case: ChatterCase, result: SimulationResult) -> dict:
    """Band, variation and costs of one run.

    Parameters
    ----------
    case : ChatterCase
        The case.
    result : SimulationResult
        Its simulation.

    Returns
    -------
    dict
        The row of :func:`evaluate`.
    """
    tr = result.robot("robot1")
    met = result.metrics["robot1"]
    first_out = np.flatnonzero(tr.r < R_WINDOW)
    stop = int(first_out[0]) if first_out.size else tr.r.size
    window = slice(0, stop)
    t_f = theory.convergence_time(R0, 1.0, 3, 5, CAPTURE_RADIUS)
    conv = met["convergence_time"]
    last = tr.time >= tr.time[-1] - 1.0
    return {
        "switching": case.switching,
        "h": case.h,
        "phi": case.phi if SWITCHING[case.switching].boundary_layer else np.nan,
        "K": case.K,
        "feedforward": case.feedforward,
        "band_S1": float(np.max(np.abs(tr.S1[window]))),
        "band_S2": float(np.max(np.abs(tr.S2[window]))),
        "band_over_Kh": float(np.max(np.abs(tr.S1[window]))) / (case.K * case.h),
        "tv_u_r_per_s": total_variation_rate(tr.u_r[window], tr.time[window]),
        "tv_u_theta_per_s": total_variation_rate(tr.u_theta[window], tr.time[window]),
        "convergence_time": np.nan if conv is None else conv,
        "theory_t_f": t_f,
        "convergence_delay": np.nan if conv is None else conv - t_f,
        "residual_r": float(np.max(tr.r[last])),
        "peak_u_r": met["peak_u_r"],
        "status": met["status"],
    }


def evaluate(chunk: list[ChatterCase], engine: str = "batch") -> list[dict]:
    """Simulate a chunk of cases.

    Parameters
    ----------
    chunk : list of ChatterCase
        Cases.
    engine : {'batch', 'control'}
        Simulation engine.

    Returns
    -------
    list of dict
        One row per case: ``band_S1``, ``band_S2`` (largest ``|S_i|`` for
        ``r >= R_WINDOW``), ``band_over_Kh``, ``tv_u_r_per_s``,
        ``tv_u_theta_per_s``, ``convergence_time``, ``convergence_delay``
        (against ``t_f``), ``residual_r`` and ``status``.
    """
    results = run_scenarios([scenario_for(c) for c in chunk], engine)
    return [chatter_row(c, res) for c, res in zip(chunk, results, strict=True)]


def band_order(table: pd.DataFrame) -> pd.DataFrame:
    """Slope of ``log band_S1`` against ``log h`` for the ``sign`` law, per ``K``.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`tabulate`.

    Returns
    -------
    pandas.DataFrame
        Columns ``K, feedforward, band_order`` (1 is the ``O(K h)`` prediction) and
        ``band_over_Kh`` (mean ratio).
    """
    rows = []
    for (K, ff), grp in table[table["switching"] == "sign"].groupby(["K", "feedforward"]):
        if grp["h"].nunique() >= 2:
            slope, _ = loglog_fit(grp["h"], grp["band_S1"])
            rows.append(
                {"K": K, "feedforward": ff, "band_order": slope, "band_over_Kh": float(grp["band_over_Kh"].mean())}
            )
    return pd.DataFrame(rows, columns=["K", "feedforward", "band_order", "band_over_Kh"])


def tabulate(rows: list[dict]) -> pd.DataFrame:
    """The study's table with the fitted band order on the ``sign`` rows.

    Parameters
    ----------
    rows : list of dict
        From :func:`evaluate`.

    Returns
    -------
    pandas.DataFrame
        One row per case; ``band_order`` set on ``sign`` rows.
    """
    table = pd.DataFrame(rows)
    table["band_order"] = np.nan
    for _, fit in band_order(table).iterrows():
        sel = (table["switching"] == "sign") & (table["K"] == fit["K"]) & (table["feedforward"] == fit["feedforward"])
        table.loc[sel, "band_order"] = fit["band_order"]
    return table


def figure(table: pd.DataFrame):
    """Band and variation against ``h`` and ``phi``, and what the layer costs.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`tabulate`.

    Returns
    -------
    matplotlib.figure.Figure
        Four panels: ``sign`` band against ``h`` with ``K h``; layer band
        against ``phi``; total variation of ``u_r``; convergence delay and
        residual range against ``phi``.
    """
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 4, figsize=(20, 4.5))
    sign = table[table["switching"] == "sign"]
    layer = table[table["switching"] != "sign"]
    ax = axes[0]
    for (K, ff), grp in sign.groupby(["K", "feedforward"]):
        grp = grp.sort_values("h")
        label = f"K={K:g}{'' if ff else ', no ff'}: order {grp['band_order'].iloc[0]:.2f}"
        (line,) = ax.loglog(grp["h"], grp["band_S1"], "o-", label=label)
        ax.loglog(grp["h"], K * grp["h"], "--", color=line.get_color(), lw=1)
    ax.set_xlabel("step size h (s)")
    ax.set_ylabel("band max $|S_1|$")
    ax.set_title("sign: band against h (dashed: K h)")
    ax.legend(fontsize=7)
    ref = sign[(sign["h"] == 1e-3) & (sign["K"] == 1.0)].sort_values("feedforward")
    for ax, col, label in (
        (axes[1], "band_S1", "band max $|S_1|$"),
        (axes[2], "tv_u_r_per_s", "total variation of $u_r$ per s"),
    ):
        for (law, ff), grp in layer.groupby(["switching", "feedforward"]):
            grp = grp.sort_values("phi")
            ax.loglog(grp["phi"], grp[col], "o-", label=f"{law}{'' if ff else ', no ff'}")
        for _, row in ref.iterrows():
            ax.axhline(float(row[col]), color="k", ls=":" if row["feedforward"] else "-.", lw=1)
        if len(ref):
            ax.plot([], [], "k:", label="sign, h=1e-3")
        ax.set_xlabel("boundary-layer width phi")
        ax.set_ylabel(label)
        ax.set_title(f"{label} against phi (h = 1e-3)")
        ax.legend(fontsize=7)
    ax = axes[3]
    for (law, ff), grp in layer.groupby(["switching", "feedforward"]):
        grp = grp.sort_values("phi")
        tag = f"{law}{'' if ff else ', no ff'}"
        ax.semilogx(grp["phi"], grp["convergence_delay"], "o-", label=f"{tag}: convergence delay (s)")
        ax.semilogx(grp["phi"], grp["residual_r"], "s--", label=f"{tag}: residual r")
    ax.set_xlabel("boundary-layer width phi")
    ax.set_ylabel("delay (s) / residual range")
    ax.set_title("cost of the boundary layer")
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


STUDY = Study(
    name="chattering",
    description="sliding band and control variation against h and phi for sign, sat, tanh",
    cases=cases,
    evaluate=evaluate,
    tabulate=tabulate,
    figure=figure,
)

#: Run the whole study in this process: ``run(quick=True, engine='batch')``.
run = quick_runner(STUDY)
