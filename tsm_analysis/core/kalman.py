"""Kalman-filter math for target estimation: models, prediction, update, consistency.

Pure, vectorised functions (no python-control): the estimator block
(:mod:`tsm_analysis.blocks.estimator`) checks itself against them, and the
batch engine calls them directly on stacks of filters.

State layout, per target in the plane (``order_by_dim=False``)::

    kf-cv:  x = (p_x, p_y, v_x, v_y)                 n = 4
    kf-ca:  x = (p_x, p_y, v_x, v_y, a_x, a_y)       n = 6

Measurement ``z = H x + nu``, ``H = [I_2 0]``, ``nu ~ N(0, sigma_z^2 I_2)``.

Process noise, built with ``filterpy.common.Q_discrete_white_noise``: the
highest derivative is driven by white noise of *intensity* (power spectral
density) ``q``, discretised so that the highest-derivative block of ``Q`` is
``q h`` on each axis, as the continuous model gives to first order in ``h``:

* ``kf-cv`` (piecewise-constant white acceleration): ``var = q / h``,
  ``Q = var G G^T`` with ``G = (h^2/2, h)``; ``q`` in m^2/s^3;
* ``kf-ca`` (discrete Wiener-process acceleration): ``var = q h``,
  ``G = (h^2/2, h, 1)``; ``q`` in m^2/s^5.

So a given ``q`` means the same target motion whatever the sample time.

Shapes: means are ``(..., n)``, covariances ``(..., n, n)``, measurements
``(..., 2)``; every leading axis broadcasts (one filter or ten thousand).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

#: Filter model names, as the scenario's ``estimator.kind`` spells them.
KF_MODELS = ("kf-cv", "kf-ca")
#: Derivatives per axis: position and velocity (cv), plus acceleration (ca).
MODEL_ORDER = {"kf-cv": 2, "kf-ca": 3}


class KalmanModel(NamedTuple):
    """A linear-Gaussian target model sampled at ``h``.

    Attributes
    ----------
    F : ndarray
        State transition, ``(n, n)``.
    H : ndarray
        Measurement matrix (position), ``(2, n)``.
    Q : ndarray
        Process-noise covariance per step, ``(n, n)``.
    R : ndarray
        Measurement-noise covariance, ``(2, 2)``.
    """

    F: NDArray
    H: NDArray
    Q: NDArray
    R: NDArray


def state_dim(kind: str) -> int:
    """Length of the filter state of model `kind`.

    Parameters
    ----------
    kind : {'kf-cv', 'kf-ca'}
        Model name.

    Returns
    -------
    int
        4 (cv) or 6 (ca).
    """
    if kind not in MODEL_ORDER:
        raise ValueError(f"kind: expected one of {KF_MODELS}, got {kind!r}")
    return 2 * MODEL_ORDER[kind]


def motion_model(kind: str, h: float, process_noise: float, measurement_std: float) -> KalmanModel:
    """Constant-velocity or constant-acceleration model of a planar target.

    Per axis ``F`` is the exact discretisation of a chain of integrators,
    ``F = [[1, h, h^2/2], [0, 1, h], [0, 0, 1]]`` (cv: the top-left 2x2),
    laid out as in the module docstring; ``Q`` is
    ``Q_discrete_white_noise(order, h, var, block_size=2, order_by_dim=False)``
    with ``var = q/h`` (cv) or ``q h`` (ca); ``R = sigma_z^2 I_2``.

    Parameters
    ----------
    kind : {'kf-cv', 'kf-ca'}
        Model name.
    h : float
        Sample time, > 0.
    process_noise : float
        Intensity ``q`` of the white noise on the highest derivative, >= 0.
    measurement_std : float
        Standard deviation ``sigma_z`` of each position coordinate, >= 0.

    Returns
    -------
    KalmanModel
        ``F, H, Q, R``.
    """
    n = state_dim(kind)
    order = MODEL_ORDER[kind]
    if not h > 0:
        raise ValueError(f"h: expected a sample time > 0, got {h!r}")
    if not process_noise >= 0:
        raise ValueError(f"process_noise: expected an intensity >= 0, got {process_noise!r}")
    if not measurement_std >= 0:
        raise ValueError(f"measurement_std: expected a standard deviation >= 0, got {measurement_std!r}")
    # filterpy imports matplotlib on import: load it only when a filter is built.
    from filterpy.common import Q_discrete_white_noise

    axis = np.array([[1.0, h, 0.5 * h * h], [0.0, 1.0, h], [0.0, 0.0, 1.0]])[:order, :order]
    F = np.kron(axis, np.eye(2))
    H = np.zeros((2, n))
    H[:, :2] = np.eye(2)
    var = process_noise / h if order == 2 else process_noise * h
    Q = np.asarray(Q_discrete_white_noise(order, dt=h, var=var, block_size=2, order_by_dim=False), dtype=float)
    return KalmanModel(F, H, Q, measurement_std**2 * np.eye(2))


def initial_covariance(kind: str, measurement_std: float, velocity_std: float, acceleration_std: float) -> NDArray:
    """Posterior covariance right after initialising from one measurement.

    ``P0 = diag(sigma_z^2, sigma_z^2, sigma_v^2, sigma_v^2[, sigma_a^2, sigma_a^2])``:
    the position is the measurement (error ``-nu``), the unmeasured velocity
    and acceleration take zero mean and the stated prior spreads.

    Parameters
    ----------
    kind : {'kf-cv', 'kf-ca'}
        Model name.
    measurement_std, velocity_std, acceleration_std : float
        ``sigma_z``, ``sigma_v``, ``sigma_a`` (the last unused by cv).

    Returns
    -------
    ndarray
        ``(n, n)`` diagonal covariance.
    """
    order = state_dim(kind) // 2
    stds = [measurement_std, velocity_std, acceleration_std][:order]
    return np.diag(np.repeat(np.square(stds), 2))


def initial_mean(z: ArrayLike, n: int) -> NDArray:
    """Mean after initialising from the first valid measurement `z`.

    Parameters
    ----------
    z : array_like
        Measured position, ``(..., 2)``.
    n : int
        State length (4 or 6).

    Returns
    -------
    ndarray
        ``(z, 0, ...)``, shape ``(..., n)``: position measured, rest zero.
    """
    z = np.asarray(z, dtype=float)
    x = np.zeros(z.shape[:-1] + (n,))
    x[..., :2] = z
    return x


def kf_predict(x: ArrayLike, P: ArrayLike, F: ArrayLike, Q: ArrayLike) -> tuple[NDArray, NDArray]:
    """Kalman prediction ``x- = F x``, ``P- = F P F^T + Q``.

    Parameters
    ----------
    x : array_like
        Means, ``(..., n)``.
    P : array_like
        Covariances, ``(..., n, n)``.
    F, Q : array_like
        Transition and process noise, ``(..., n, n)`` (usually ``(n, n)``).

    Returns
    -------
    x, P : ndarray
        The prior one step later.
    """
    x, P, F, Q = (np.asarray(a, dtype=float) for a in (x, P, F, Q))
    return (
        np.einsum("...ij,...j->...i", F, x),
        np.einsum("...ij,...jk,...lk->...il", F, P, F) + Q,
    )


def innovation(x: ArrayLike, P: ArrayLike, z: ArrayLike, H: ArrayLike, R: ArrayLike) -> tuple[NDArray, NDArray]:
    """Innovation ``y = z - H x`` and its covariance ``S = H P H^T + R``.

    Parameters
    ----------
    x, P : array_like
        Prior mean ``(..., n)`` and covariance ``(..., n, n)``.
    z : array_like
        Measurement, ``(..., m)``.
    H, R : array_like
        Measurement matrix ``(..., m, n)`` and noise ``(..., m, m)``.

    Returns
    -------
    y, S : ndarray
        ``(..., m)`` and ``(..., m, m)``.
    """
    x, P, z, H, R = (np.asarray(a, dtype=float) for a in (x, P, z, H, R))
    y = z - np.einsum("...ij,...j->...i", H, x)
    S = np.einsum("...ij,...jk,...lk->...il", H, P, H) + R
    return y, S


def kf_update(
    x: ArrayLike,
    P: ArrayLike,
    z: ArrayLike,
    H: ArrayLike,
    R: ArrayLike,
    valid: ArrayLike | None = None,
) -> tuple[NDArray, NDArray]:
    """Kalman measurement update, Joseph form (as ``filterpy.kalman.update``).

    ``K = P H^T S^-1``, ``x+ = x + K y``,
    ``P+ = (I - K H) P (I - K H)^T + K R K^T``. Where the measurement is a
    drop-out (``valid`` false, or any NaN in ``z``) the prior passes
    through unchanged: the filter only predicts.

    Parameters
    ----------
    x, P : array_like
        Prior mean ``(..., n)`` and covariance ``(..., n, n)``.
    z : array_like
        Measurement, ``(..., m)``; NaN marks a drop-out.
    H, R : array_like
        Measurement matrix ``(..., m, n)`` and noise ``(..., m, m)``.
    valid : array_like of bool, optional
        ``(...)``; False marks a drop-out. Default: all valid (NaN aside).

    Returns
    -------
    x, P : ndarray
        The posterior.
    """
    x, P, z, H, R = (np.asarray(a, dtype=float) for a in (x, P, z, H, R))
    ok = ~np.any(np.isnan(z), axis=-1)
    if valid is not None:
        ok = ok & np.asarray(valid, dtype=bool)
    z_safe = np.where(ok[..., None], z, 0.0)
    y, S = innovation(x, P, z_safe, H, R)
    K = np.einsum("...ij,...kj,...kl->...il", P, H, np.linalg.inv(S))
    x_post = x + np.einsum("...ij,...j->...i", K, y)
    n = x.shape[-1]
    I_KH = np.eye(n) - np.einsum("...ij,...jk->...ik", K, H)
    P_post = np.einsum("...ij,...jk,...lk->...il", I_KH, P, I_KH) + np.einsum("...ij,...jk,...lk->...il", K, R, K)
    return np.where(ok[..., None], x_post, x), np.where(ok[..., None, None], P_post, P)


class FilterStep(NamedTuple):
    """One sample of the prediction estimator (see :func:`filter_step`).

    Attributes
    ----------
    mean, covariance : ndarray
        The estimate the controller uses at ``t_k``, ``(..., n)`` and ``(..., n, n)``.
    next_mean, next_covariance : ndarray
        The prior for ``t_{k+1}``.
    next_init : ndarray of bool
        ``(...)``: whether the filter is initialised after this sample.
    """

    mean: NDArray
    covariance: NDArray
    next_mean: NDArray
    next_covariance: NDArray
    next_init: NDArray


def filter_step(
    x: ArrayLike,
    P: ArrayLike,
    init: ArrayLike,
    z: ArrayLike,
    valid: ArrayLike,
    model: KalmanModel,
    P0: ArrayLike,
) -> FilterStep:
    """One sample of the estimator block, vectorised (the batch engine's filter).

    The block's convention (``blocks.estimator``): the state ``(x, P)`` is the
    prior for ``t_k``; where initialised, that prior is the output, then it is
    updated with ``z_k`` (if valid) and predicted. Not yet initialised and
    valid: the output is ``(z_k, 0, ...)``, ``P0``, which is also the
    posterior that is predicted. Not initialised and not valid: the state is
    kept and output.

    Parameters
    ----------
    x, P : array_like
        Prior mean ``(..., n)`` and covariance ``(..., n, n)``.
    init : array_like of bool
        ``(...)``: initialised yet.
    z : array_like
        Measurement ``(..., 2)``; NaN counts as a drop-out.
    valid : array_like of bool
        ``(...)``: False marks a drop-out.
    model : KalmanModel
        ``F, H, Q, R``.
    P0 : array_like
        Covariance at initialisation, ``(..., n, n)``.

    Returns
    -------
    FilterStep
        The output estimate and the next state.
    """
    x, P, z = (np.asarray(a, dtype=float) for a in (x, P, z))
    init = np.asarray(init, dtype=bool)
    ok = np.asarray(valid, dtype=bool) & ~np.any(np.isnan(z), axis=-1)
    n = x.shape[-1]
    start = ok & ~init
    x0 = initial_mean(np.where(ok[..., None], z, 0.0), n)
    P0 = np.broadcast_to(np.asarray(P0, dtype=float), P.shape)
    out_x = np.where(start[..., None], x0, x)
    out_P = np.where(start[..., None, None], P0, P)
    post_x, post_P = kf_update(x, P, z, model.H, model.R, valid=ok & init)
    post_x = np.where(start[..., None], x0, post_x)
    post_P = np.where(start[..., None, None], P0, post_P)
    pred_x, pred_P = kf_predict(post_x, post_P, model.F, model.Q)
    moves = init | ok
    return FilterStep(
        out_x,
        out_P,
        np.where(moves[..., None], pred_x, x),
        np.where(moves[..., None, None], pred_P, P),
        moves,
    )


def normalised_error(error: ArrayLike, covariance: ArrayLike) -> NDArray:
    """Squared Mahalanobis norm ``e^T C^-1 e`` (NEES of states, NIS of innovations).

    Parameters
    ----------
    error : array_like
        ``(..., n)``: estimation error ``x_true - x_hat`` or innovation ``y``.
    covariance : array_like
        ``(..., n, n)``: ``P`` or ``S``.

    Returns
    -------
    ndarray
        ``(...)``; chi-square with ``n`` degrees of freedom for a consistent filter.
    """
    e = np.asarray(error, dtype=float)
    return np.einsum("...i,...i->...", e, np.linalg.solve(covariance, e[..., None])[..., 0])
