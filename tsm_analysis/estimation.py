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
from scipy.stats import chi2

from tsm_analysis.blocks.estimator import estimator_initial_state, estimator_states, kalman_estimator
from tsm_analysis.blocks.measurement import measurement_block
from tsm_analysis.core.kalman import (
    in_windows,
    initial_covariance,
    initial_mean,
    innovation,
    kf_predict,
    kf_update,
    motion_model,
    normalised_error,
    windows_array,
)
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


# ----------------------------------------------------- filter consistency ----


class ConsistencyRun(NamedTuple):
    """Normalised errors of a Monte Carlo run of a filter on its own model.

    Attributes
    ----------
    nees : ndarray
        ``(T, N)`` normalised estimation error squared of the posterior at
        every step of every run (``n`` degrees of freedom when consistent).
    nis : ndarray
        ``(T', N)`` normalised innovation squared at the steps with a
        measurement (2 degrees of freedom).
    n : int
        State dimension.
    """

    nees: np.ndarray
    nis: np.ndarray
    n: int


def filter_monte_carlo(
    kind: str,
    h: float,
    process_noise: float,
    measurement_std: float,
    n_runs: int = 100,
    n_steps: int = 200,
    seed: int = 0,
    windows: tuple = (),
    velocity_std: float = 1.0,
    acceleration_std: float = 1.0,
    filter_scale: tuple[float, float] = (1.0, 1.0),
) -> ConsistencyRun:
    """Run `n_runs` filters on targets that move as the model assumes.

    Truth: ``x_0`` with position arbitrary (0), velocity and acceleration
    drawn from the initialisation prior, then ``x_{k+1} = F x_k + w_k``,
    ``w_k ~ N(0, Q)``; measurements ``z_k = H x_k + nu_k``. Filter: the
    vectorised ``core.kalman`` steps, initialised from ``z_0`` as the block
    is, coasting through the drop-out `windows`.

    Parameters
    ----------
    kind : {'kf-cv', 'kf-ca'}
        Model (of both the truth and the filter).
    h, process_noise, measurement_std : float
        Sample time, intensity ``q``, ``sigma_z``.
    n_runs, n_steps : int
        Monte Carlo runs and steps per run.
    seed : int
        Seed of all random draws.
    windows : tuple of (start, stop)
        Drop-out windows.
    velocity_std, acceleration_std : float
        Initialisation prior.
    filter_scale : tuple of float
        Factors on the filter's ``q`` and ``sigma_z^2`` (1, 1: matched); a
        mismatched filter shows what inconsistency looks like.

    Returns
    -------
    ConsistencyRun
        NEES and NIS arrays.
    """
    truth = motion_model(kind, h, process_noise, measurement_std)
    model = motion_model(kind, h, process_noise * filter_scale[0], measurement_std * float(np.sqrt(filter_scale[1])))
    n = truth.F.shape[0]
    P0 = initial_covariance(kind, measurement_std, velocity_std, acceleration_std)
    eig, vec = np.linalg.eigh(truth.Q)
    root_q = vec * np.sqrt(np.clip(eig, 0.0, None))
    rng = np.random.default_rng(seed)
    x = np.zeros((n_runs, n))
    x[:, 2:] = rng.standard_normal((n_runs, n - 2)) * np.sqrt(np.diag(P0)[2:])
    z = x[:, :2] + measurement_std * rng.standard_normal((n_runs, 2))
    xh, P = initial_mean(z, n), np.broadcast_to(P0, (n_runs, n, n)).copy()
    win = windows_array(windows)
    nees, nis = [normalised_error(x - xh, P)], []
    for k in range(1, n_steps):
        x = x @ truth.F.T + rng.standard_normal((n_runs, n)) @ root_q.T
        z = x[:, :2] + measurement_std * rng.standard_normal((n_runs, 2))
        xh, P = kf_predict(xh, P, model.F, model.Q)
        valid = not bool(in_windows(k * h, win))
        if valid:
            y, S = innovation(xh, P, z, model.H, model.R)
            nis.append(normalised_error(y, S))
        xh, P = kf_update(xh, P, z, model.H, model.R, valid=np.full(n_runs, valid))
        nees.append(normalised_error(x - xh, P))
    return ConsistencyRun(np.array(nees), np.array(nis).reshape(-1, n_runs), n)


def chi2_interval(dof: int, n_runs: int, level: float = 0.95) -> tuple[float, float]:
    """Two-sided interval of an average of `n_runs` chi-square(`dof`) values.

    ``[chi2.ppf(a/2, N dof), chi2.ppf(1 - a/2, N dof)] / N`` (Bar-Shalom's
    bounds on the average NEES or NIS over ``N`` independent runs).

    Parameters
    ----------
    dof : int
        Degrees of freedom of one value.
    n_runs : int
        ``N``.
    level : float
        Coverage, e.g. 0.95.

    Returns
    -------
    tuple of float
        ``(low, high)``.
    """
    alpha = 1.0 - level
    lo, hi = chi2.ppf([alpha / 2, 1 - alpha / 2], n_runs * dof) / n_runs
    return float(lo), float(hi)
