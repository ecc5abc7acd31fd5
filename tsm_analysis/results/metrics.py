"""Per-robot outcome metrics from sampled signals (pure numpy).

Shared by :func:`tsm_analysis.simulate` and any other engine that produces the
same signals, so every engine reports outcomes by the same rules.

Rules
-----
``collision``
    Clearance to some obstacle (or another robot) reached 0; ``collision_time``
    is the first sample at which it did. Peaks and effort stop there.
``converged``
    Range reached ``capture_radius``; ``convergence_time`` is interpolated
    linearly between the two samples that straddle it.
``trapped``
    Not converged and the median of ``|grad L| / r`` over the last 10 % of
    the horizon is at most ``trap_tolerance`` (``|grad L| ~ r`` in open
    space, so the ratio is scale-free): the robot sits at (or, for a
    moving target, chases) a critical point of L away from the target: a
    local minimum, a saddle, or the paper potential's offset minimum
    (docs/method.md section 8). The median, because a sampled law chatters about the point.
``timeout``
    None of the above within the horizon.

``reaching_time`` is the first time ``max(|S1|, |S2|)`` falls inside the
sliding band: ``2 K h`` for ``sign`` (a sampled ``sgn`` law holds S only to
``O(K h)``), ``max(2 K h, phi)`` for the boundary-layer laws.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from tsm_analysis.core.polar import R_FLOOR

STATUSES = ("converged", "collision", "trapped", "timeout")
METRIC_KEYS = (
    "status",
    "convergence_time",
    "reaching_time",
    "peak_u_r",
    "peak_u_theta",
    "peak_accel",
    "min_clearance",
    "control_effort",
    "collision_time",
    "final_range",
    "tracking_error",
)


def sliding_band(K: float, h: float, switching: str, phi: float) -> float:
    """Width of the band around ``S = 0`` that counts as tracking mode.

    Parameters
    ----------
    K : float
        Reaching gain.
    h : float
        Sample time.
    switching : str
        Switching law name.
    phi : float
        Boundary-layer width.

    Returns
    -------
    float
        ``2 K h`` for ``sign``, ``max(2 K h, phi)`` otherwise.
    """
    band = 2.0 * K * h
    return band if switching == "sign" else max(band, phi)


def _first_index(mask: np.ndarray) -> int | None:
    idx = np.flatnonzero(mask)
    return int(idx[0]) if idx.size else None


def robot_metrics(
    time: np.ndarray,
    r: np.ndarray,
    S1: np.ndarray,
    S2: np.ndarray,
    u_r: np.ndarray,
    u_theta: np.ndarray,
    acceleration: np.ndarray,
    clearance: np.ndarray,
    grad_L: np.ndarray,
    capture_radius: float,
    band: float,
    trap_tolerance: float,
    sampled: bool,
) -> dict[str, Any]:
    """Outcome metrics of one robot's run.

    Parameters
    ----------
    time : ndarray
        Sample times, ``(T,)``.
    r, S1, S2, u_r, u_theta : ndarray
        Controller diagnostics, ``(T,)``.
    acceleration : ndarray
        Commanded acceleration, ``(T, 2)``.
    clearance, grad_L : ndarray
        Clearance and ``|grad L|``, ``(T,)``.
    capture_radius : float
        Range that counts as converged.
    band : float
        Sliding band for the reaching time (:func:`sliding_band`).
    trap_tolerance : float
        ``|grad L| / r`` threshold for ``trapped``.
    sampled : bool
        Whether the command is held over each step (effort is then the exact
        zero-order-hold integral ``sum h |a_k|^2``) or continuous (trapezoid).

    Returns
    -------
    dict
        Keys of :data:`METRIC_KEYS`; times are None when the event never occurs.
    """
    k_hit = _first_index(clearance <= 0.0)
    end = len(time) if k_hit is None else k_hit + 1
    t, rr = time[:end], r[:end]
    k_conv = _first_index(rr <= capture_radius)
    conv_time = None
    if k_conv is not None:
        if k_conv == 0:
            conv_time = float(t[0])
        else:
            r0, r1 = rr[k_conv - 1], rr[k_conv]
            frac = (r0 - capture_radius) / (r0 - r1) if r0 != r1 else 1.0
            conv_time = float(t[k_conv - 1] + frac * (t[k_conv] - t[k_conv - 1]))
    k_reach = _first_index(np.maximum(np.abs(S1[:end]), np.abs(S2[:end])) <= band)
    acc2 = np.sum(acceleration[:end] ** 2, axis=-1)
    if sampled:
        effort = float(np.sum(acc2[:-1] * np.diff(t))) if end > 1 else 0.0
    else:
        effort = float(np.trapezoid(acc2, t)) if end > 1 else 0.0
    tail = time >= time[0] + 0.9 * (time[-1] - time[0])
    if k_hit is not None:
        status = "collision"
    elif conv_time is not None:
        status = "converged"
    elif np.median(grad_L[tail] / np.maximum(r[tail], R_FLOOR)) <= trap_tolerance:
        status = "trapped"
    else:
        status = "timeout"
    return {
        "status": status,
        "convergence_time": conv_time,
        "reaching_time": None if k_reach is None else float(t[k_reach]),
        "peak_u_r": float(np.max(np.abs(u_r[:end]))),
        "peak_u_theta": float(np.max(np.abs(u_theta[:end]))),
        "peak_accel": float(np.max(np.sqrt(acc2))),
        "min_clearance": float(np.min(clearance[:end])),
        "control_effort": effort,
        "collision_time": None if k_hit is None else float(time[k_hit]),
        "final_range": float(r[end - 1]),
        "tracking_error": None if k_conv is None else float(np.max(rr[k_conv:])),
    }
