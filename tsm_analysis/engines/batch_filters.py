"""Kalman target estimation inside the batch engine.

The batch counterpart of the ``measurement{k}`` and ``estimator{k}`` blocks
that :mod:`tsm_analysis.engines.interconnect` wires into the python-control
loop, stacked from the same :class:`~tsm_analysis.scenario.plan.EstimatorPlan`
and built from the same pure functions: the noise sequence drawn from each
robot's seed on the whole grid (:func:`~tsm_analysis.core.sensor.noise_sequence`),
drop-out windows (:func:`~tsm_analysis.core.sensor.in_windows`), line of sight
(:func:`~tsm_analysis.core.sensor.line_of_sight_blocked`),
:func:`~tsm_analysis.core.sensor.measure`, and the block's sample vectorised,
:func:`~tsm_analysis.core.kalman.filter_step` (``kf_update``, ``kf_predict``).

All robots of a batch that use the same filter model form one
:class:`FilterBank`, with arrays ``(N, Rb, ...)`` over scenarios and those
robots, so a step has no Python loop over scenarios or robots (only over the
at most two models). The timing is the block's (a prediction estimator): at
``t_k`` the controller gets the prior for ``t_k``, or, at the first valid
measurement, the initialisation ``(z_k, 0, ...)``; then the filter corrects
with ``z_k`` (skipped on a drop-out) and predicts to ``t_{k+1}``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from tsm_analysis.core.kalman import KalmanModel, filter_step
from tsm_analysis.core.sensor import in_windows, line_of_sight_blocked, measure, noise_sequence
from tsm_analysis.core.signals import ESTIMATOR, offsets, width
from tsm_analysis.scenario.plan import Plan

#: Columns recorded per filtered robot: the signal table's estimator group.
ESTIMATOR_SIGNALS = width(ESTIMATOR)
_AT = offsets(ESTIMATOR)


class FilterState(NamedTuple):
    """The filters' state: prior mean ``(N, Rb, n)``, covariance ``(N, Rb, n, n)``, initialised ``(N, Rb)``."""

    mean: np.ndarray
    P: np.ndarray
    init: np.ndarray


class Estimate(NamedTuple):
    """What the controllers get at one step, and what is recorded.

    Attributes
    ----------
    position, velocity, acceleration : ndarray
        Estimated target motion, ``(N, Rb, 2)``.
    signals : ndarray
        ``(N, Rb, ESTIMATOR_SIGNALS)`` in label order.
    """

    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    signals: np.ndarray


@dataclass(frozen=True)
class FilterBank:
    """The Kalman filters of one model for every robot that uses it, stacked.

    Attributes
    ----------
    kind : str
        ``'kf-cv'`` or ``'kf-ca'``.
    robots : ndarray
        Indices of the robots (within a scenario) that run this model, ``(Rb,)``.
    F, H : ndarray
        Transition ``(n, n)`` and measurement ``(2, n)`` matrices (common).
    Q, R, P0 : ndarray
        Process noise ``(N, Rb, n, n)``, measurement noise ``(N, Rb, 2, 2)``,
        covariance at initialisation ``(N, Rb, n, n)``.
    std : ndarray
        ``sigma_z``, ``(N, Rb, 1)``.
    noise : ndarray
        Standard-normal draws on the grid, ``(T, N, Rb, 2)``.
    window_drop : ndarray of bool
        Drop-out by time window, ``(T, N, Rb)``.
    los : ndarray of bool
        Whether line of sight applies, ``(N, Rb)``.
    disc_centres, disc_radii : ndarray
        Physical discs for line of sight, ``(N, 1, d, 2)`` and ``(N, 1, d)``.
    """

    kind: str
    robots: np.ndarray
    F: np.ndarray
    H: np.ndarray
    Q: np.ndarray
    R: np.ndarray
    P0: np.ndarray
    std: np.ndarray
    noise: np.ndarray
    window_drop: np.ndarray
    los: np.ndarray
    disc_centres: np.ndarray
    disc_radii: np.ndarray

    @property
    def n(self) -> int:
        """State length of the model."""
        return int(self.F.shape[-1])


def filter_banks(plans: Sequence[Plan], time: np.ndarray) -> tuple[FilterBank, ...]:
    """Stack the filters of a batch, one bank per model.

    Parameters
    ----------
    plans : sequence of Plan
        Plans of one shape (the same estimator kind per robot index).
    time : ndarray
        The common grid, ``(T,)``.

    Returns
    -------
    tuple of FilterBank
        Empty when no robot uses a filter.
    """
    first = plans[0]
    n_steps = len(time) - 1
    N = len(plans)
    grid = np.arange(len(time)) * first.h
    banks = []
    kinds = sorted({rob.estimator.kind for rob in first.robots if rob.estimator is not None})
    for kind in kinds:
        robots = np.array(
            [j for j, rob in enumerate(first.robots) if rob.estimator is not None and rob.estimator.kind == kind],
            dtype=int,
        )
        specs = [[pl.robots[j].estimator for j in robots] for pl in plans]
        discs = [pl.scenario.discs for pl in plans]
        d = len(discs[0])
        banks.append(
            FilterBank(
                kind=kind,
                robots=robots,
                F=specs[0][0].model.F,
                H=specs[0][0].model.H,
                Q=np.array([[e.model.Q for e in row] for row in specs]),
                R=np.array([[e.model.R for e in row] for row in specs]),
                P0=np.array([[e.P0 for e in row] for row in specs]),
                std=np.array([[[e.std] for e in row] for row in specs]),
                noise=np.stack([np.stack([noise_sequence(e.seed, n_steps) for e in row], 1) for row in specs], 1),
                window_drop=np.stack([np.stack([in_windows(grid, e.windows) for e in row], 1) for row in specs], 1),
                los=np.array([[e.line_of_sight for e in row] for row in specs], dtype=bool),
                disc_centres=np.array([[dc.centre for dc in row] for row in discs]).reshape(N, 1, d, 2),
                disc_radii=np.array([[dc.radius for dc in row] for row in discs]).reshape(N, 1, d),
            )
        )
    return tuple(banks)


def initial_filter_state(bank: FilterBank) -> FilterState:
    """Zero mean, ``P0`` and not initialised, as the estimator block starts.

    Parameters
    ----------
    bank : FilterBank
        The filters.

    Returns
    -------
    FilterState
        The state before the first measurement.
    """
    N, Rb = bank.P0.shape[:2]
    return FilterState(np.zeros((N, Rb, bank.n)), bank.P0.copy(), np.zeros((N, Rb), dtype=bool))


def measurement(bank: FilterBank, k: int, position: np.ndarray, target_position: np.ndarray):
    """The sensors' reading at step `k`.

    Parameters
    ----------
    bank : FilterBank
        The filters.
    k : int
        Step index.
    position, target_position : ndarray
        Every robot's position and true target position, ``(N, R, 2)``.

    Returns
    -------
    z : ndarray
        ``(N, Rb, 2)``, NaN on drop-outs.
    valid : ndarray of bool
        ``(N, Rb)``.
    """
    tp = target_position[:, bank.robots]
    drop = bank.window_drop[k]
    if bank.disc_radii.shape[-1]:
        blocked = line_of_sight_blocked(position[:, bank.robots], tp, bank.disc_centres, bank.disc_radii)
        drop = drop | (bank.los & blocked)
    return measure(tp, bank.noise[k], bank.std, drop), ~drop


def filter_sample(
    bank: FilterBank, state: FilterState, z: np.ndarray, valid: np.ndarray
) -> tuple[Estimate, FilterState]:
    """One sample of every filter of the bank: the estimate at ``t_k`` and the next state.

    Calls :func:`tsm_analysis.core.kalman.filter_step`, the estimator block's
    sample vectorised.

    Parameters
    ----------
    bank : FilterBank
        The filters.
    state : FilterState
        Their state (the prior for this step once initialised).
    z, valid : ndarray
        From :func:`measurement`.

    Returns
    -------
    estimate : Estimate
        The prior, or ``(z, 0, ...)`` and ``P0`` at the first valid measurement.
    state : FilterState
        The prior for the next step.
    """
    step = filter_step(state.mean, state.P, state.init, z, valid, KalmanModel(bank.F, bank.H, bank.Q, bank.R), bank.P0)
    n = bank.n
    signals = np.zeros(step.mean.shape[:-1] + (ESTIMATOR_SIGNALS,))
    # The mean (p, v, a) and the covariance diagonal are laid out as the filter state.
    var = _AT["est_var_p"].start
    signals[..., :n] = step.mean
    signals[..., var : var + n] = np.diagonal(step.covariance, axis1=-2, axis2=-1)
    signals[..., _AT["meas_z"]] = np.where(valid[..., None], z, 0.0)
    signals[..., _AT["meas_valid"]] = valid[..., None]
    estimate = Estimate(signals[..., _AT["est_p"]], signals[..., _AT["est_v"]], signals[..., _AT["est_a"]], signals)
    return estimate, FilterState(step.next_mean, step.next_covariance, step.next_init)
