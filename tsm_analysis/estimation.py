"""Target estimation in a scenario: wiring the sensor and filter, reading results.

For a robot whose ``estimator.kind`` is a Kalman filter, :func:`closed_loop`
(``tsm_analysis.simulate``) inserts, between the target generator and the
controller::

    measurement{i}.tp  <- target{i}.p            (true position)
    measurement{i}.p   <- R.p                    (observer, line of sight only)
    estimator{i}.z, .valid <- measurement{i}.z, .valid
    ctrl{i}.tp, .tv, .ta   <- estimator{i}.p, .v, .a

Mobile obstacles (the other robots) stay known exactly. The closed loop then
also outputs ``{R}_est_{p,v,a}[i]``, the covariance diagonal
``{R}_est_var_{p,v,a}[i]``, the measurement ``{R}_meas_z[i]`` and
``{R}_meas_valid`` (see :func:`tsm_analysis.results.robot_signal_labels`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from tsm_analysis.blocks.estimator import estimator_initial_state, estimator_states, kalman_estimator
from tsm_analysis.blocks.measurement import measurement_block
from tsm_analysis.results import SimulationResult
from tsm_analysis.scenario import Scenario


@dataclass
class EstimatorWiring:
    """Blocks and connections that put one robot's filter in the loop.

    Attributes
    ----------
    systems : list
        The measurement and estimator blocks.
    connections : list
        Their input connections.
    sources : dict
        Controller input (``tp``, ``tv``, ``ta``) -> the signal that feeds it.
    outlist : list of str
        Extra closed-loop outputs, in the order of the estimator labels.
    """

    systems: list
    connections: list
    sources: dict
    outlist: list


def n_steps(scenario: Scenario) -> int:
    """Steps of the scenario's time grid (``round(horizon / h)``).

    Parameters
    ----------
    scenario : Scenario
        The scene.

    Returns
    -------
    int
        The number of steps; the grid has one more sample.
    """
    return int(round(scenario.simulation.horizon / scenario.simulation.h))


def estimator_wiring(scenario: Scenario, index: int) -> EstimatorWiring:
    """Measurement and filter blocks of robot `index` and how they connect.

    Parameters
    ----------
    scenario : Scenario
        The scene; robot `index` must have a Kalman-filter estimator.
    index : int
        Robot index (0-based; blocks are numbered ``index + 1``).

    Returns
    -------
    EstimatorWiring
        Blocks ``measurement{k}``, ``estimator{k}`` and their wiring.
    """
    rob = scenario.robots[index]
    e = rob.estimator
    if not e.is_filter:
        raise ValueError(f"index: robot {rob.name!r} has estimator kind {e.kind!r}, not a Kalman filter")
    k, h = index + 1, scenario.simulation.h
    meas, est = f"measurement{k}", f"estimator{k}"
    discs = scenario.discs if e.line_of_sight else ()
    centres = np.array([d.centre for d in discs]).reshape(-1, 2)
    radii = np.array([d.radius for d in discs])
    sensor = measurement_block(
        e.measurement_std,
        e.seed,
        h,
        n_steps(scenario),
        e.dropout_windows,
        centres if discs else None,
        radii if discs else None,
        name=meas,
    )
    kf = kalman_estimator(e.kind, h, e.process_noise, e.measurement_std, e.covariance(), name=est)
    connections = [[f"{meas}.tp", f"target{k}.p"], [f"{est}.z", f"{meas}.z"], [f"{est}.valid", f"{meas}.valid"]]
    if discs:
        connections.append([f"{meas}.p", f"{rob.name}.p"])
    return EstimatorWiring(
        systems=[sensor, kf],
        connections=connections,
        sources={"tp": f"{est}.p", "tv": f"{est}.v", "ta": f"{est}.a"},
        outlist=[f"{est}.{s}" for s in ("p", "v", "a", "var_p", "var_v", "var_a")] + [f"{meas}.z", f"{meas}.valid"],
    )


def estimator_initial_values(scenario: Scenario) -> dict[str, float]:
    """Initial values of every estimator state of the closed loop, by state label.

    Parameters
    ----------
    scenario : Scenario
        The scene.

    Returns
    -------
    dict
        ``estimator{k}_{state}`` -> value (zero mean, ``P0``, ``init = 0``).
    """
    values: dict[str, float] = {}
    for i, rob in enumerate(scenario.robots):
        e = rob.estimator
        if e.is_filter:
            x0 = estimator_initial_state(e.kind, e.covariance())
            values.update(
                {f"estimator{i + 1}_{s}": float(v) for s, v in zip(estimator_states(e.kind), x0, strict=True)}
            )
    return values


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

    def vec(label: str) -> np.ndarray:
        return np.stack([result.signal(f"{name}_{label}[0]"), result.signal(f"{name}_{label}[1]")], axis=-1)

    valid = result.signal(f"{name}_meas_valid") > 0.5
    return EstimateTrace(
        time=result.time,
        position=vec("est_p"),
        velocity=vec("est_v"),
        acceleration=vec("est_a"),
        var_position=vec("est_var_p"),
        var_velocity=vec("est_var_v"),
        var_acceleration=vec("est_var_a"),
        measurement=np.where(valid[:, None], vec("meas_z"), np.nan),
        valid=valid,
    )


def estimation_errors(result: SimulationResult, name: str) -> dict[str, float]:
    """RMS estimation errors of robot `name` against the true target (the oracle).

    Parameters
    ----------
    result : SimulationResult
        A run whose robot `name` used a Kalman filter.
    name : str
        Robot name.

    Returns
    -------
    dict
        ``rmse_position``, ``rmse_velocity``, ``rmse_acceleration`` (norms of
        the error vectors, RMS over time) and ``dropout_fraction``.
    """
    est, true = estimate_trace(result, name), result.robot(name)

    def rms(a: np.ndarray, b: np.ndarray) -> float:
        return float(np.sqrt(np.mean(np.sum((a - b) ** 2, axis=-1))))

    return {
        "rmse_position": rms(est.position, true.target_position),
        "rmse_velocity": rms(est.velocity, true.target_velocity),
        "rmse_acceleration": rms(est.acceleration, true.target_acceleration),
        "dropout_fraction": float(np.mean(~est.valid)),
    }
