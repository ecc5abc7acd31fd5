"""Reading a run's target estimate: the Kalman filter's signals and its errors.

For a robot whose ``estimator.kind`` is a Kalman filter the closed loop also
records the signal table's estimator group (``{R}_est_{p,v,a}[i]``, the
covariance diagonal ``{R}_est_var_{p,v,a}[i]``, the measurement
``{R}_meas_z[i]`` and ``{R}_meas_valid``); this module reads them back.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from tsm_analysis.core.signals import ESTIMATOR
from tsm_analysis.results.result import SimulationResult


class EstimateTrace(NamedTuple):
    """One robot's estimate over a run (vectors ``(T, 2)``).

    Attributes
    ----------
    time : ndarray
        ``(T,)``.
    position, velocity, acceleration : ndarray
        Estimated target motion.
    var_position, var_velocity, var_acceleration : ndarray
        Covariance diagonal.
    measurement : ndarray
        Measured position, NaN during drop-outs.
    valid : ndarray of bool
        ``(T,)``, False during drop-outs.
    """

    time: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    var_position: np.ndarray
    var_velocity: np.ndarray
    var_acceleration: np.ndarray
    measurement: np.ndarray
    valid: np.ndarray


def estimate_trace(result: SimulationResult, name: str) -> EstimateTrace:
    """The estimator signals of robot `name` from a simulation result.

    Parameters
    ----------
    result : SimulationResult
        A run whose robot `name` used a Kalman filter.
    name : str
        Robot name.

    Returns
    -------
    EstimateTrace
        Estimates, covariance diagonal and measurements.
    """
    values = {s.attribute: result.series(name, s) for s in ESTIMATOR}
    valid = values["valid"] > 0.5
    values["valid"] = valid
    values["measurement"] = np.where(valid[:, None], values["measurement"], np.nan)
    return EstimateTrace(time=result.time, **values)


def estimation_errors(result: SimulationResult, name: str, settle_time: float = 0.0) -> dict[str, float]:
    """RMS estimation errors of robot `name` against the true target (the oracle).

    Parameters
    ----------
    result : SimulationResult
        A run whose robot `name` used a Kalman filter.
    name : str
        Robot name.
    settle_time : float, optional
        Only samples at ``t >= settle_time`` count (skip the filter's start-up).

    Returns
    -------
    dict
        ``rmse_position``, ``rmse_velocity``, ``rmse_acceleration`` (norms of
        the error vectors, RMS over the counted samples) and ``dropout_fraction``.
    """
    est, true = estimate_trace(result, name), result.robot(name)
    keep = result.time >= settle_time

    def rms(a: np.ndarray, b: np.ndarray) -> float:
        return float(np.sqrt(np.mean(np.sum((a[keep] - b[keep]) ** 2, axis=-1))))

    return {
        "rmse_position": rms(est.position, true.target_position),
        "rmse_velocity": rms(est.velocity, true.target_velocity),
        "rmse_acceleration": rms(est.acceleration, true.target_acceleration),
        "dropout_fraction": float(np.mean(~est.valid[keep])),
    }


__all__ = ["EstimateTrace", "estimate_trace", "estimation_errors"]
