"""The ``kf-noise`` study: convergence and tracking against the measurement noise."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import pandas as pd

from tsm_analysis.engines import run_scenarios
from tsm_analysis.results import SimulationResult
from tsm_analysis.results.estimation import estimation_errors
from tsm_analysis.scenario import Scenario, load_scenario
from tsm_analysis.studies.kalman.common import (
    CAPTURE_RADIUS,
    HOLDS,
    NOISE_LEVELS,
    SETTLE_TIME,
    tracking_summary,
    with_estimators,
)
from tsm_analysis.studies.study import Study


def _estimation_row(result: SimulationResult, name: str) -> dict:
    keys = ("rmse_position", "rmse_velocity", "rmse_acceleration")
    index = result.scenario.robot_names.index(name)
    if not result.scenario.robots[index].estimator.is_filter:
        return dict.fromkeys(keys, 0.0)
    errors = estimation_errors(result, name, settle_time=SETTLE_TIME)
    return {k: errors[k] for k in keys}


@dataclass(frozen=True)
class NoiseCase:
    """One run of ``kf-noise``.

    Parameters
    ----------
    kind : {'oracle', 'kf-cv', 'kf-ca'}
        Estimator of every robot.
    sigma : float
        Measurement noise standard deviation (0 for the oracle).
    hold : {'default', 'robust'}
        Key of :data:`~tsm_analysis.studies.kalman.common.HOLDS`: ``controller.hold_radius`` None (the toolkit's
        ``HOLD_FACTOR K h^2``) or :data:`~tsm_analysis.studies.kalman.common.ROBUST_HOLD`.
    seed : int
        Noise seed of the first robot.
    h, horizon : float
        Sample time and horizon.
    """

    kind: str
    sigma: float
    hold: str = "default"
    seed: int = 1
    h: float = 0.01
    horizon: float = 10.0


def noise_scenario(case: NoiseCase) -> Scenario:
    """Scene 7.1 on the corrected potential with the case's estimators.

    Parameters
    ----------
    case : NoiseCase
        The case.

    Returns
    -------
    Scenario
        The scene.
    """
    sc = load_scenario("paper-7.1")
    sc = sc.replace(
        name=f"kf-noise-{case.kind}-{case.sigma:g}",
        field=dataclasses.replace(sc.field, kind="corrected"),
        controller=dataclasses.replace(sc.controller, hold_radius=HOLDS[case.hold]),
        simulation=dataclasses.replace(sc.simulation, h=case.h, horizon=case.horizon, capture_radius=CAPTURE_RADIUS),
    )
    if case.kind == "oracle":
        return sc
    return with_estimators(sc, case.kind, case.sigma, seed=case.seed)


def noise_cases(quick: bool) -> list[NoiseCase]:
    """Cases of ``kf-noise``: the oracle and each filter at every noise level.

    Both hold radii of :data:`~tsm_analysis.studies.kalman.common.HOLDS`.

    Parameters
    ----------
    quick : bool
        Quick size: ``kf-ca`` with :data:`~tsm_analysis.studies.kalman.common.ROBUST_HOLD` only.

    Returns
    -------
    list of NoiseCase
        The oracle first.
    """
    kinds = ("kf-ca",) if quick else ("kf-cv", "kf-ca")
    holds = ("robust",) if quick else tuple(HOLDS)
    cases = [NoiseCase("oracle", 0.0, hold) for hold in holds]
    return cases + [NoiseCase(k, s, hold) for hold in holds for k in kinds for s in NOISE_LEVELS]


def evaluate_noise(chunk: list[NoiseCase], engine: str) -> list[dict]:
    """Simulate the cases; one row per robot.

    Parameters
    ----------
    chunk : list of NoiseCase
        Cases.
    engine : {'batch', 'control'}
        Engine (filter scenes run on the python-control loop either way).

    Returns
    -------
    list of dict
        Case fields, robot, :func:`~tsm_analysis.studies.kalman.common.tracking_summary` and RMS estimation errors.
    """
    rows = []
    for case, res in zip(chunk, run_scenarios([noise_scenario(c) for c in chunk], engine), strict=True):
        for name in res.scenario.robot_names:
            rows.append(
                {
                    **dataclasses.asdict(case),
                    "hold_radius": res.scenario.hold_radius,
                    "robot": name,
                    **tracking_summary(res, name),
                    **_estimation_row(res, name),
                }
            )
    return rows


def noise_figure(table: pd.DataFrame):
    """Four panels against the noise level, one line per filter and hold radius.

    Parameters
    ----------
    table : pandas.DataFrame
        From ``kf-noise``.

    Returns
    -------
    matplotlib.figure.Figure
        Convergence time, peak control, steady tracking error, position RMSE
        (mean of the robots; the oracle as horizontal lines).
    """
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5), sharex=True)
    panels = [
        ("convergence_time", "convergence time (s)", "linear"),
        ("peak_control", "peak |a|", "log"),
        ("steady_error", "steady tracking error (mean true range)", "log"),
        ("rmse_position", "estimate RMSE, position", "log"),
    ]
    cols = [p for p, _, _ in panels]
    mean = table.assign(convergence_time=table.convergence_time.astype(float))
    mean = mean.groupby(["kind", "hold", "sigma"], as_index=False)[cols].mean()
    styles = {"default": ":", "robust": "-"}
    for ax, (col, label, scale) in zip(axes.flat, panels, strict=True):
        for (kind, hold), grp in mean.groupby(["kind", "hold"]):
            tag = f"{kind}, {hold} hold"
            if kind == "oracle":
                if col != "rmse_position":
                    ax.axhline(float(grp[col].iloc[0]), color="k", ls=styles.get(hold, ":"), lw=0.8, label=tag)
                continue
            ax.plot(grp.sigma, grp[col], marker="o", ls=styles.get(hold, ":"), label=tag)
        ax.set_xscale("log")
        ax.set_yscale(scale)
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("measurement noise sigma_z")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle("Target estimate on scene 7.1 (corrected potential, h = 0.01, capture 0.05): mean of both robots")
    fig.tight_layout()
    return fig


STUDY = KF_NOISE = Study(
    name="kf-noise",
    description="scene 7.1 with kf-cv / kf-ca target estimates at 5 measurement-noise levels vs the oracle",
    cases=noise_cases,
    evaluate=evaluate_noise,
    tabulate=pd.DataFrame,
    figure=noise_figure,
)
