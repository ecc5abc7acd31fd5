"""The target Kalman filter as a discrete-time python-control block.

The block *is* filterpy's filter: its state is the filter's mean and
covariance, and its update function calls ``filterpy.kalman.update`` and
``filterpy.kalman.predict`` on them (models from
:func:`tsm_analysis.core.kalman.motion_model`). The vectorised
``core.kalman`` functions compute the same numbers for the batch engine.

Timing (a *prediction* estimator, one sample of measurement-to-control
latency): at sample ``t_k`` the state holds the prior for ``t_k`` given
``z_0 .. z_{k-1}``, and that prior is the output the controller uses at
``t_k``; the update function corrects it with ``z_k`` (``filterpy`` update,
skipped on a drop-out, so the filter coasts and its covariance grows) and
predicts to ``t_{k+1}``. The output therefore depends on the state alone
(except before initialisation), which keeps python-control's settling
passes, and the controller's evaluations, as few as in the oracle loop.

Initialisation from the first valid measurement ``z``: mean ``(z, 0, ...)``
(position measured, velocity and acceleration zero) and covariance ``P0``
(by default ``diag(sigma_z^2, sigma_v^2, sigma_a^2)`` per axis, see
:func:`tsm_analysis.core.kalman.initial_covariance`). Until then a state
flag ``init`` is 0 and the output passes the measurement through as that
initial estimate (zero mean and ``P0`` while there is none). The scenario
refuses set-ups whose measurement at ``t = 0`` is a drop-out, so the filter
initialises at ``t = 0`` and its output at ``t_0`` is ``(z_0, 0, ...)``.
"""

from __future__ import annotations

import control as ct
import numpy as np
from filterpy.kalman import predict, update
from numpy.typing import ArrayLike

from tsm_analysis.core.kalman import initial_mean, motion_model, state_dim
from tsm_analysis.core.signals import ESTIMATOR, expand, offsets

#: The filter block's outputs, from the signal table (``est_*`` signals).
_ESTIMATES = [s for s in ESTIMATOR if s.group == "estimator"]
ESTIMATE_OUTPUTS = expand(_ESTIMATES, "port")
#: The mean fills the outputs from ``p``, the covariance diagonal from ``var_p``
#: (both laid out p, v, a per axis pair, as the filter state).
_VARIANCES = offsets(_ESTIMATES)["est_var_p"].start
ESTIMATOR_INPUTS = ["z[0]", "z[1]", "valid"]


def estimator_states(kind: str) -> list[str]:
    """State names of the estimator block of model `kind`.

    Parameters
    ----------
    kind : {'kf-cv', 'kf-ca'}
        Filter model.

    Returns
    -------
    list of str
        ``mean[i]`` (n), ``P_i_j`` (n^2, row-major), then ``init``.
    """
    n = state_dim(kind)
    return [f"mean[{i}]" for i in range(n)] + [f"P_{i}_{j}" for i in range(n) for j in range(n)] + ["init"]


def estimator_initial_state(kind: str, P0: ArrayLike) -> np.ndarray:
    """The block's state before any measurement: zero mean, ``P0``, ``init = 0``.

    Parameters
    ----------
    kind : {'kf-cv', 'kf-ca'}
        Filter model.
    P0 : array_like
        Covariance after initialisation, ``(n, n)``.

    Returns
    -------
    ndarray
        In the order of :func:`estimator_states`.
    """
    n = state_dim(kind)
    return np.concatenate([np.zeros(n), np.asarray(P0, dtype=float).reshape(n * n), [0.0]])


def kalman_estimator(
    kind: str,
    h: float,
    process_noise: float,
    measurement_std: float,
    P0: ArrayLike,
    name: str = "est",
) -> ct.NonlinearIOSystem:
    """A constant-velocity or constant-acceleration Kalman filter block.

    Parameters
    ----------
    kind : {'kf-cv', 'kf-ca'}
        Filter model.
    h : float
        Sample time (the block's ``dt``), > 0.
    process_noise : float
        Process-noise intensity ``q`` (see ``core.kalman``), >= 0.
    measurement_std : float
        Measurement noise standard deviation ``sigma_z``, > 0.
    P0 : array_like
        Covariance at initialisation, ``(n, n)`` symmetric positive definite.
    name : str
        System name.

    Returns
    -------
    control.NonlinearIOSystem
        Inputs ``z[0], z[1], valid``; states :func:`~tsm_analysis.blocks.estimator.estimator_states`;
        outputs ``p, v, a`` (estimated target position, velocity and
        acceleration, ``a = 0`` for cv) and ``var_p, var_v, var_a`` (the
        covariance diagonal, ``var_a = 0`` for cv), each ``[0], [1]``.

    Notes
    -----
    Both functions are pure; the output function is safe on
    python-control's first pass (inputs 0, so ``valid = 0``: no update).
    The output is the prior (see the module docstring for the timing).
    """
    n = state_dim(kind)
    if not measurement_std > 0:
        raise ValueError(f"measurement_std: expected > 0 (R must be invertible), got {measurement_std!r}")
    model = motion_model(kind, h, process_noise, measurement_std)
    P0 = np.asarray(P0, dtype=float)
    if P0.shape != (n, n):
        raise ValueError(f"P0: expected shape {(n, n)}, got {P0.shape}")

    def posterior(x: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        mean, P = x[:n], x[n : n + n * n].reshape(n, n)
        if u[2] > 0.5:
            if x[-1] > 0.5:
                return update(mean, P, u[:2], model.R, model.H)
            return initial_mean(u[:2], n), P0
        return mean, P

    def updfcn(t, x, u, params):
        x, u = np.asarray(x, dtype=float), np.asarray(u, dtype=float)
        if x[-1] < 0.5 and u[2] < 0.5:
            return x.copy()
        mean, P = predict(*posterior(x, u), model.F, model.Q)
        return np.concatenate([mean, P.reshape(n * n), [1.0]])

    def outfcn(t, x, u, params):
        x = np.asarray(x, dtype=float)
        if x[-1] > 0.5:
            mean, var = x[:n], x[n : n + n * n : n + 1]
        else:
            mean, P = posterior(x, np.asarray(u, dtype=float))
            var = np.diag(P)
        y = np.zeros(len(ESTIMATE_OUTPUTS))
        y[:n] = mean
        y[_VARIANCES : _VARIANCES + n] = var
        return y

    return ct.nlsys(
        updfcn,
        outfcn,
        inputs=ESTIMATOR_INPUTS,
        states=estimator_states(kind),
        outputs=ESTIMATE_OUTPUTS,
        dt=h,
        name=name,
    )
