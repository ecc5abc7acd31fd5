"""The ``kf-feedforward`` study: the disturbance ``K sgn`` must dominate, with and without feed-forward."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import pandas as pd

from tsm_analysis.core.targets import CircleTarget
from tsm_analysis.engines import run_scenarios
from tsm_analysis.results import SimulationResult
from tsm_analysis.results.estimation import estimate_trace
from tsm_analysis.scenario import (
    ControllerSpec,
    EstimatorSpec,
    FieldSpec,
    RobotSpec,
    Scenario,
    SimulationSpec,
)
from tsm_analysis.studies.kalman.common import CAPTURE_RADIUS, HOLDS, SETTLE_TIME, tracking_summary
from tsm_analysis.studies.study import Study

#: Target of the feed-forward study: ``|a_t| = R w^2 = 1.5`` exceeds ``K = 1``.
FF_TARGET = CircleTarget(centre=(0.0, 0.0), radius=1.5, omega=1.0, phase=0.0)
#: Feed-forward modes: where the target signals come from, and what is fed forward.
FF_MODES = ("oracle-ff", "oracle-none", "kf-ca-ff", "kf-ca-none", "kf-cv")
FF_GAINS = (0.5, 1.0, 1.25, 1.5, 2.0, 3.0, 5.0)
#: Process noise of the filters on the fast target (tuned as PROCESS_NOISE).
FF_PROCESS_NOISE = {"kf-cv": 0.1, "kf-ca": 1.0}


@dataclass(frozen=True)
class FeedforwardCase:
    """One run of ``kf-feedforward``.

    Parameters
    ----------
    mode : str
        One of :data:`~tsm_analysis.studies.kalman.feedforward.FF_MODES`: ``oracle-*`` use the true target signals,
        ``kf-ca-*`` the constant-acceleration filter's estimate, ``*-ff``
        feed the (true or estimated) acceleration forward, ``*-none`` do not;
        ``kf-cv`` estimates no acceleration, so feeds nothing forward.
    K : float
        Reaching gain.
    hold : {'default', 'robust'}
        Key of :data:`~tsm_analysis.studies.kalman.common.HOLDS`.
    sigma : float
        Measurement noise of the filter modes.
    h, horizon : float
        Sample time and horizon.
    """

    mode: str
    K: float
    hold: str = "robust"
    sigma: float = 0.01
    h: float = 0.01
    horizon: float = 10.0


def feedforward_scenario(case: FeedforwardCase) -> Scenario:
    """One robot chasing :data:`~tsm_analysis.studies.kalman.feedforward.FF_TARGET` (no obstacles, directionless field).

    Parameters
    ----------
    case : FeedforwardCase
        The case.

    Returns
    -------
    Scenario
        The scene: robot at rest at ``(-3, 2)``, ``beta_r = 1``, capture radius 0.05.
    """
    kind = "oracle" if case.mode.startswith("oracle") else case.mode[:5]
    estimator = EstimatorSpec()
    if kind != "oracle":
        estimator = EstimatorSpec(kind=kind, measurement_std=case.sigma, process_noise=FF_PROCESS_NOISE[kind], seed=1)
    robot = RobotSpec("robot1", (-3.0, 2.0), (0.0, 0.0), FF_TARGET, estimator=estimator)
    return Scenario(
        name=f"kf-feedforward-{case.mode}-K{case.K:g}",
        robots=(robot,),
        controller=ControllerSpec(K=case.K, feedforward=case.mode.endswith("-ff"), hold_radius=HOLDS[case.hold]),
        field=FieldSpec(kind="directionless", beta_r=1.0),
        simulation=SimulationSpec(h=case.h, horizon=case.horizon, capture_radius=CAPTURE_RADIUS),
    )


def acceleration_disturbance(result: SimulationResult, name: str) -> dict:
    """The part of the target's acceleration the ``K sgn`` terms must dominate.

    With ``a_ff`` the acceleration fed forward (true, estimated or 0), the
    residual ``delta = t'' - a_ff`` enters the relative motion as
    ``r'' = u_r - delta . e_r`` and ``theta'' = u_theta - delta . e_theta / r``
    (docs/method.md sections 1 and 8), in the controller's frame (about the target it sees).

    Parameters
    ----------
    result : SimulationResult
        A run.
    name : str
        Robot name.

    Returns
    -------
    dict
        ``peak_d_r`` (max ``|delta . e_r|``), ``peak_d_theta`` (max
        ``|delta . e_theta| / r`` while ``r`` is at least the capture radius)
        and ``median_d_theta`` (its median there), all after
        :data:`~tsm_analysis.studies.kalman.common.SETTLE_TIME` (the filter's start-up, when its acceleration
        estimate is still 0, is left out).
    """
    sc = result.scenario
    index = sc.robot_names.index(name)
    tr = result.robot(name)
    est = sc.robots[index].estimator
    seen = estimate_trace(result, name).position if est.is_filter else tr.target_position
    if not sc.controller.feedforward:
        a_ff = np.zeros_like(tr.target_acceleration)
    elif est.is_filter:
        a_ff = estimate_trace(result, name).acceleration
    else:
        a_ff = tr.target_acceleration
    delta = tr.target_acceleration - a_ff
    d = tr.position - seen
    r = np.hypot(d[:, 0], d[:, 1])
    e_r = d / np.maximum(r, 1e-12)[:, None]
    e_th = np.stack([-e_r[:, 1], e_r[:, 0]], axis=-1)
    settled = result.time >= SETTLE_TIME
    far = settled & (r >= sc.simulation.capture_radius)
    d_th = np.abs(np.sum(delta * e_th, axis=-1))[far] / r[far]
    return {
        "peak_d_r": float(np.max(np.abs(np.sum(delta * e_r, axis=-1))[settled])),
        "peak_d_theta": float(np.max(d_th)) if d_th.size else 0.0,
        "median_d_theta": float(np.median(d_th)) if d_th.size else 0.0,
    }


def feedforward_cases(quick: bool) -> list[FeedforwardCase]:
    """Cases of ``kf-feedforward``: every mode at every gain, both hold radii.

    Parameters
    ----------
    quick : bool
        Quick size: three gains, the robust hold radius only.

    Returns
    -------
    list of FeedforwardCase
        The cases.
    """
    gains = (1.0, 1.5, 3.0) if quick else FF_GAINS
    holds = ("robust",) if quick else tuple(HOLDS)
    return [FeedforwardCase(m, K, hold) for hold in holds for m in FF_MODES for K in gains]


def evaluate_feedforward(chunk: list[FeedforwardCase], engine: str) -> list[dict]:
    """Simulate the cases; one row each.

    Parameters
    ----------
    chunk : list of FeedforwardCase
        Cases.
    engine : {'batch', 'control'}
        Engine.

    Returns
    -------
    list of dict
        Case fields, :func:`~tsm_analysis.studies.kalman.common.tracking_summary`, :func:`acceleration_disturbance`
        and the target's ``|a_t|``.
    """
    rows = []
    a_norm = FF_TARGET.radius * FF_TARGET.omega**2
    for case, res in zip(chunk, run_scenarios([feedforward_scenario(c) for c in chunk], engine), strict=True):
        rows.append(
            {
                **dataclasses.asdict(case),
                "hold_radius": res.scenario.hold_radius,
                **tracking_summary(res, "robot1"),
                **acceleration_disturbance(res, "robot1"),
                "target_accel": a_norm,
            }
        )
    return rows


def feedforward_table(rows: list[dict]) -> pd.DataFrame:
    """Rows plus ``K_threshold``: the smallest gain from which tracking holds.

    Parameters
    ----------
    rows : list of dict
        From :func:`evaluate_feedforward`.

    Returns
    -------
    pandas.DataFrame
        One row per case; ``K_threshold`` is the smallest ``K`` of the
        (mode, hold radius) group such that tracking holds at it and at every
        larger ``K`` of the grid (NaN if none).
    """
    table = pd.DataFrame(rows)
    if table.empty:
        return table

    def threshold(grp: pd.DataFrame) -> float:
        grp = grp.sort_values("K")
        holds = grp.tracking_holds.to_numpy(dtype=bool)
        ok = [k for i, k in enumerate(grp.K) if holds[i:].all()]
        return float(ok[0]) if ok else float("nan")

    keys = ["mode", "hold"]
    thresholds = {key: threshold(grp) for key, grp in table.groupby(keys)}
    table["K_threshold"] = [thresholds[(m, h)] for m, h in zip(table["mode"], table["hold"], strict=True)]
    return table


def feedforward_figure(table: pd.DataFrame):
    """Steady tracking error and the residual disturbance against ``K``, per mode.

    Parameters
    ----------
    table : pandas.DataFrame
        From ``kf-feedforward``.

    Returns
    -------
    matplotlib.figure.Figure
        Left: steady error (filled markers where tracking holds); right: the
        peak radial disturbance ``|delta . e_r|`` against the line ``K`` (the
        gain must exceed it) and the median ``|delta . e_theta| / r``.
    """
    import matplotlib.pyplot as plt

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.5))
    for (mode, hold), grp in table.groupby(["mode", "hold"]):
        grp = grp.sort_values("K")
        ls = "-" if hold == "robust" else ":"
        (line,) = ax1.plot(grp.K, grp.steady_error.clip(upper=1e3), ls=ls, label=f"{mode}, {hold} hold")
        held = grp[grp.tracking_holds]
        ax1.plot(held.K, held.steady_error, "o", color=line.get_color())
        if hold == "robust":
            ax2.plot(grp.K, grp.peak_d_r, ls="-", marker="o", color=line.get_color(), label=f"{mode}: peak |d.e_r|")
            ax2.plot(grp.K, grp.median_d_theta, ls="--", color=line.get_color())
    ks = np.sort(table.K.unique())
    ax2.plot(ks, ks, "k-", lw=2, label="K")
    ax1.axhline(CAPTURE_RADIUS, color="k", lw=0.8, ls="--")
    ax1.set_yscale("log")
    ax1.set_xlabel("K")
    ax1.set_ylabel("steady tracking error (mean true range)")
    ax1.set_title("tracking (filled: holds within the 0.05 capture radius)")
    ax1.legend(fontsize=6)
    ax2.set_yscale("log")
    ax2.set_xlabel("K")
    ax2.set_ylabel("disturbance")
    ax2.set_title("residual acceleration: radial peak (solid), angular median /r (dashed)")
    ax2.legend(fontsize=6)
    fig.suptitle(f"Feed-forward of the target acceleration, |a_t| = {FF_TARGET.radius * FF_TARGET.omega**2:g}")
    fig.tight_layout()
    return fig


STUDY = KF_FEEDFORWARD = Study(
    name="kf-feedforward",
    description="true / estimated / no acceleration feed-forward against K: disturbance and tracking threshold",
    cases=feedforward_cases,
    evaluate=evaluate_feedforward,
    tabulate=feedforward_table,
    figure=feedforward_figure,
)
