"""The ``kf-occlusion`` study: the filter coasts while the origin obstacle hides the target."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from tsm_analysis.core.targets import CircleTarget
from tsm_analysis.engines import run_scenarios
from tsm_analysis.results import SimulationResult
from tsm_analysis.results.estimation import estimate_trace
from tsm_analysis.scenario import (
    ControllerSpec,
    DiscSpec,
    EstimatorSpec,
    FieldSpec,
    RobotSpec,
    Scenario,
    SimulationSpec,
)
from tsm_analysis.studies.kalman.common import CAPTURE_RADIUS, ROBUST_HOLD, true_range
from tsm_analysis.studies.study import Study


@dataclass(frozen=True)
class OcclusionCase:
    """The occlusion run.

    Parameters
    ----------
    kind : {'kf-cv', 'kf-ca'}
        Filter.
    sigma : float
        Measurement noise.
    h, horizon : float
        Sample time and horizon.
    """

    kind: str = "kf-ca"
    sigma: float = 0.02
    h: float = 0.01
    horizon: float = 15.0


def occlusion_scenario(case: OcclusionCase) -> Scenario:
    """A robot closing on a target that circles behind the origin disc.

    The disc (radius 1) sits at the origin; the target circles it at radius
    1.6, clockwise at 0.4 rad/s from the bearing 2 rad; the robot starts at
    rest at ``(-4, -1.5)``, sees the target at ``t = 0`` and loses it behind
    the disc at about 1.6 s for about 1.6 s. Line of sight is on; the field
    is the corrected potential, hold radius :data:`~tsm_analysis.studies.kalman.common.ROBUST_HOLD`.

    Parameters
    ----------
    case : OcclusionCase
        The case.

    Returns
    -------
    Scenario
        The scene.
    """
    q = {"kf-cv": 0.05, "kf-ca": 0.01}[case.kind]
    robot = RobotSpec(
        "robot1",
        (-4.0, -1.5),
        (0.0, 0.0),
        CircleTarget((0.0, 0.0), 1.6, -0.4, 2.0),
        estimator=EstimatorSpec(
            kind=case.kind, measurement_std=case.sigma, process_noise=q, seed=1, line_of_sight=True
        ),
    )
    return Scenario(
        name=f"kf-occlusion-{case.kind}",
        robots=(robot,),
        discs=(DiscSpec((0.0, 0.0), 1.0),),
        controller=ControllerSpec(K=1.0, hold_radius=ROBUST_HOLD),
        field=FieldSpec(kind="corrected"),
        simulation=SimulationSpec(h=case.h, horizon=case.horizon, capture_radius=CAPTURE_RADIUS),
    )


def occlusion_cases(quick: bool) -> list[OcclusionCase]:
    """Cases of ``kf-occlusion``.

    Parameters
    ----------
    quick : bool
        Quick size: ``kf-ca`` over 6 s.

    Returns
    -------
    list of OcclusionCase
        One per filter.
    """
    if quick:
        return [OcclusionCase("kf-ca", horizon=6.0)]
    return [OcclusionCase("kf-cv"), OcclusionCase("kf-ca")]


def occlusion_rows(result: SimulationResult, kind: str, stride: int = 5) -> list[dict]:
    """The occlusion run as one row per `stride` samples.

    Parameters
    ----------
    result : SimulationResult
        The run.
    kind : str
        Filter name (a column).
    stride : int
        Keep every `stride`-th sample.

    Returns
    -------
    list of dict
        ``t``, ``valid``, ``std_p`` (``sqrt`` of the mean position variance),
        ``est_error`` (``|p_hat - t|``), ``true_range``, and the robot,
        target and estimate positions.
    """
    tr, est = result.robot("robot1"), estimate_trace(result, "robot1")
    std_p = np.sqrt(np.mean(est.var_position, axis=-1))
    err = np.hypot(*(est.position - tr.target_position).T)
    rng = true_range(result, "robot1")
    return [
        {
            "kind": kind,
            "t": float(t),
            "valid": bool(est.valid[k]),
            "std_p": float(std_p[k]),
            "est_error": float(err[k]),
            "true_range": float(rng[k]),
            "robot_x": float(tr.position[k, 0]),
            "robot_y": float(tr.position[k, 1]),
            "target_x": float(tr.target_position[k, 0]),
            "target_y": float(tr.target_position[k, 1]),
            "est_x": float(est.position[k, 0]),
            "est_y": float(est.position[k, 1]),
        }
        for k, t in enumerate(result.time)
        if k % stride == 0
    ]


def evaluate_occlusion(chunk: list[OcclusionCase], engine: str) -> list[dict]:
    """Simulate the occlusion runs.

    Parameters
    ----------
    chunk : list of OcclusionCase
        Cases.
    engine : {'batch', 'control'}
        Engine.

    Returns
    -------
    list of dict
        :func:`occlusion_rows` of every case.
    """
    rows = []
    for case, res in zip(chunk, run_scenarios([occlusion_scenario(c) for c in chunk], engine), strict=True):
        rows.extend(occlusion_rows(res, case.kind))
    return rows


def dropout_intervals(t: np.ndarray, valid: np.ndarray) -> list[tuple[float, float]]:
    """Maximal intervals of consecutive drop-out samples.

    Parameters
    ----------
    t : ndarray
        Sample times.
    valid : ndarray of bool
        Whether each sample was measured.

    Returns
    -------
    list of (float, float)
        ``(first, last)`` drop-out time of each interval.
    """
    drop = np.r_[False, ~np.asarray(valid, dtype=bool), False].astype(int)
    starts = np.flatnonzero(np.diff(drop) == 1)
    stops = np.flatnonzero(np.diff(drop) == -1) - 1
    return [(float(t[a]), float(t[b])) for a, b in zip(starts, stops, strict=True)]


def occlusion_figure(table: pd.DataFrame):
    """Paths, covariance and errors of the occlusion run.

    Parameters
    ----------
    table : pandas.DataFrame
        From ``kf-occlusion``.

    Returns
    -------
    matplotlib.figure.Figure
        Left: the disc, the target's path, the robot's path and the estimate
        while coasting. Middle: the position standard deviation of the filter
        (log scale), drop-outs shaded. Right: estimation error and true range.
    """
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    ax0, ax1, ax2 = axes
    ax0.add_patch(plt.Circle((0.0, 0.0), 1.0, color="0.8"))
    for i, (kind, grp) in enumerate(table.groupby("kind", sort=False)):
        t, valid = grp.t.to_numpy(), grp.valid.to_numpy(dtype=bool)
        if i == 0:
            ax0.plot(grp.target_x, grp.target_y, "k-", lw=0.8, label="target (true)")
        (line,) = ax0.plot(grp.robot_x, grp.robot_y, label=f"robot ({kind})")
        for a, b in dropout_intervals(t, valid):
            for ax in (ax1, ax2):
                ax.axvspan(a, b, color=line.get_color(), alpha=0.12, lw=0)
        coast = ~valid
        ax0.plot(
            grp.est_x[coast], grp.est_y[coast], ".", ms=2, color=line.get_color(), label=f"estimate coasting ({kind})"
        )
        ax1.plot(t, grp.std_p, color=line.get_color(), label=kind)
        ax2.plot(t, grp.est_error, color=line.get_color(), label=f"|p_hat - t| ({kind})")
        ax2.plot(t, grp.true_range, ls="--", color=line.get_color(), label=f"true range ({kind})")
    ax0.set_aspect("equal")
    ax0.legend(fontsize=7)
    ax0.set_title("target hidden by the disc (line of sight)")
    ax1.set_yscale("log")
    ax1.set_xlabel("t (s)")
    ax1.set_ylabel("position std of the filter")
    ax1.set_title("covariance grows while coasting (shaded), shrinks after")
    ax1.legend()
    ax2.set_yscale("log")
    ax2.set_xlabel("t (s)")
    ax2.set_title("estimation error and true range")
    ax2.legend(fontsize=7)
    fig.tight_layout()
    return fig


STUDY = KF_OCCLUSION = Study(
    name="kf-occlusion",
    description="the target passes behind the origin disc: the filter coasts, its covariance grows and shrinks",
    cases=occlusion_cases,
    evaluate=evaluate_occlusion,
    tabulate=pd.DataFrame,
    figure=occlusion_figure,
)
