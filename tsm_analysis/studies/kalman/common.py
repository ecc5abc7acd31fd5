"""Shared pieces of the Kalman-filter studies: settings, scene builders, summaries."""

from __future__ import annotations

import dataclasses

import numpy as np

from tsm_analysis.results import SimulationResult
from tsm_analysis.scenario import (
    EstimatorSpec,
    Scenario,
)

#: Measurement-noise standard deviations of ``kf-noise``.
NOISE_LEVELS = (0.001, 0.003, 0.01, 0.03, 0.1)
#: Process-noise intensities, tuned on the filter alone for the lowest
#: position RMSE on the 7.1 targets at ``sigma_z = 0.01`` (cv: m^2/s^3, ca: m^2/s^5).
PROCESS_NOISE = {"kf-cv": 0.01, "kf-ca": 0.001}
#: Fraction of the horizon, at its end, over which steady errors are taken.
STEADY_FRACTION = 0.3
#: Time after which estimation errors are averaged (the filter's settling).
SETTLE_TIME = 1.0
#: A hold radius of a few noise levels: below it the Cartesian hold law
#: (``core.tsm.hold_acceleration``) replaces the polar law. A noisy estimate
#: makes ``theta' ~ noise / r`` near the target, which the sampled polar law
#: cannot follow; the studies compare this wider hold region with the default.
ROBUST_HOLD = 0.02
#: Hold radii the studies compare: the toolkit default (None) and ROBUST_HOLD.
HOLDS = {"default": None, "robust": ROBUST_HOLD}
#: Capture radius of the studies (the range that counts as tracking).
CAPTURE_RADIUS = 0.05


def true_range(result: SimulationResult, name: str) -> np.ndarray:
    """Range from robot `name` to its true target over the run.

    Parameters
    ----------
    result : SimulationResult
        A run.
    name : str
        Robot name.

    Returns
    -------
    ndarray
        ``|p - t_true|``, ``(T,)``.
    """
    tr = result.robot(name)
    return np.hypot(*(tr.position - tr.target_position).T)


def tracking_summary(result: SimulationResult, name: str) -> dict:
    """Outcome of robot `name` measured against its true target.

    Parameters
    ----------
    result : SimulationResult
        A run.
    name : str
        Robot name.

    Returns
    -------
    dict
        ``status`` (of the controller's metrics), ``convergence_time`` (first
        time the true range is at most the capture radius, None if never),
        ``peak_control`` (max ``|a|``), ``steady_error`` and
        ``steady_error_max`` (mean and max true range over the last
        :data:`~tsm_analysis.studies.kalman.common.STEADY_FRACTION` of the horizon) and ``tracking_holds``
        (converged and the steady maximum within the capture radius).
    """
    rng = true_range(result, name)
    cap = result.scenario.simulation.capture_radius
    hit = np.flatnonzero(rng <= cap)
    tail = result.time >= result.time[-1] * (1.0 - STEADY_FRACTION)
    m = result.metrics[name]
    steady_max = float(np.max(rng[tail]))
    return {
        "status": m["status"],
        "convergence_time": float(result.time[hit[0]]) if hit.size else None,
        "peak_control": m["peak_accel"],
        "steady_error": float(np.mean(rng[tail])),
        "steady_error_max": steady_max,
        "tracking_holds": bool(hit.size) and steady_max <= cap and m["status"] != "collision",
    }


def with_estimators(scenario: Scenario, kind: str, measurement_std: float, seed: int = 0, **settings) -> Scenario:
    """Give every robot of `scenario` the same kind of estimator.

    Parameters
    ----------
    scenario : Scenario
        The scene.
    kind : {'oracle', 'kf-cv', 'kf-ca'}
        Estimator kind.
    measurement_std : float
        Measurement noise.
    seed : int
        Robot ``i`` (0-based) gets noise seed ``seed + i``.
    **settings
        Further :class:`~tsm_analysis.scenario.EstimatorSpec` fields.

    Returns
    -------
    Scenario
        The scene with the estimators set.
    """
    if kind != "oracle":
        settings.setdefault("process_noise", PROCESS_NOISE[kind])
    robots = tuple(
        dataclasses.replace(
            r, estimator=EstimatorSpec(kind=kind, measurement_std=measurement_std, seed=seed + i, **settings)
        )
        for i, r in enumerate(scenario.robots)
    )
    return scenario.replace(robots=robots)
