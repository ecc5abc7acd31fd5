"""Per-robot outcome metrics from sampled signals (pure numpy).

Shared by every engine, so every engine reports outcomes by the same rules.

Rules
-----
A robot *halts* at the first sample whose ``halt_at`` is at most 1 (the
controller's verdict on the coming step, docs/method.md section 10): it
touched an obstacle, or it diverged. Every metric stops at the sample where
it stands stopped (the next one, after a contact along the step).

``collision``
    It touched an obstacle, a wall or another robot (``0 <= halt_at <= 1``,
    or a clearance ``<= 0``); ``collision_time`` is the time along the step at
    which its path reached the obstacle, ``t_k + halt_at h``.
``diverged``
    Its range or relative speed passed the divergence limit, or a signal
    stopped being finite (``halt_at = DIVERGED``); ``diverged_time`` is that sample.
``converged``
    Captured and held: the range is within ``capture_radius`` at the last
    sample and has been since ``convergence_time``, the entry into the
    capture disc that began that stay (interpolated linearly between the two
    samples that straddle it), and that stay has lasted at least the
    *dwell* (``simulation.dwell``; default 2 % of the horizon,
    ``scenario.spec.DWELL_FRACTION``): ``t_end - convergence_time >= dwell``.
    A robot that passes through the disc and leaves is not converged, nor
    one whose capture began in the run's last instants (a noisy estimate
    that flickers in and out of the disc, a robot still coasting through
    it): that robot is ``trapped`` or ``timeout`` by the rules below, with
    no convergence time. A robot that stops at capture
    (``controller.after_capture = "stop"``, ``halt_at = CAPTURED``) is
    converged from that entry whatever the dwell: it stopped for good, and
    its record ends at the sample it stopped.
``trapped``
    Not converged and the median of ``|grad L| / r`` over the last 10 % of
    the horizon is at most ``trap_tolerance`` (``|grad L| ~ r`` in open
    space, so the ratio is scale-free): the robot sits at (or, for a
    moving target, chases) a critical point of L away from the target: a
    local minimum, a saddle, or the paper potential's offset minimum
    (docs/method.md section 8). The median, because a sampled law chatters about the point.
``timeout``
    None of the above within the horizon.

``reaching_time`` (TSM only; None for the other methods, which have no
sliding surface) is the first time ``max(|S1|, |S2|)`` falls inside the
sliding band: ``2 K h`` for ``sign`` (a sampled ``sgn`` law holds S only to
``O(K h)``), ``max(2 K h, phi)`` for the boundary-layer laws.
``tracking_error`` is the largest range after the robot first entered the
capture disc (at most ``capture_radius`` for a robot that never left it).
``min_clearance`` is the smallest clearance to any obstacle up to the halt,
None in a scene without obstacles (walls, discs or other robots).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from tsm_analysis.core.obstacles import CLEARANCE_FAR
from tsm_analysis.core.polar import R_FLOOR
from tsm_analysis.core.sliding import SWITCHING
from tsm_analysis.core.tsm import CAPTURED

#: How a robot's run ends: every status a metric can report.
STATUSES = ("converged", "collision", "diverged", "trapped", "timeout")
#: The metrics :func:`~tsm_analysis.results.metrics.robot_metrics` gives each robot of a run, in order.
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
    "diverged_time",
    "final_range",
    "tracking_error",
)

#: Metrics of a scene with a safety filter (``[controller.filter]``), after
#: :data:`~tsm_analysis.results.metrics.METRIC_KEYS`.
FILTER_METRIC_KEYS = ("cbf_peak_slack", "cbf_infeasible_share")


def filter_metrics(slack: np.ndarray, infeasible: np.ndarray) -> dict[str, float]:
    """What the safety filter needed over a run.

    Parameters
    ----------
    slack, infeasible : ndarray
        The robot's ``cbf_slack`` and ``cbf_infeasible`` signals, ``(T,)``.

    Returns
    -------
    dict
        ``cbf_peak_slack``, the largest slack a softened barrier condition
        needed (0: every programme was feasible), and
        ``cbf_infeasible_share``, the share of samples whose programme was
        infeasible.
    """
    slack = np.asarray(slack, dtype=float)
    return {
        "cbf_peak_slack": float(np.max(slack, initial=0.0)),
        "cbf_infeasible_share": float(np.mean(np.asarray(infeasible) > 0.5)) if len(slack) else 0.0,
    }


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
        ``2 K h`` for ``sign`` and ``super-twisting`` (whose sampled band is
        ``O(h^2)``, inside it), ``max(2 K h, phi)`` for the boundary layers.
    """
    band = 2.0 * K * h
    law = SWITCHING.get(switching)
    return max(band, phi) if law is None or law.boundary_layer else band


def _first_index(mask: np.ndarray) -> int | None:
    idx = np.flatnonzero(mask)
    return int(idx[0]) if idx.size else None


def _entry_time(t: np.ndarray, r: np.ndarray, k: int, radius: float) -> float:
    # When the range crossed `radius` between samples k - 1 and k (linearly).
    if k == 0:
        return float(t[0])
    r0, r1 = r[k - 1], r[k]
    frac = (r0 - radius) / (r0 - r1) if r0 != r1 else 1.0
    return float(t[k - 1] + frac * (t[k] - t[k - 1]))


def _min_clearance(clearance: np.ndarray) -> float | None:
    # Without obstacles the clearance is CLEARANCE_FAR throughout: no figure to report.
    low = float(np.min(np.where(np.isfinite(clearance), clearance, np.inf), initial=np.inf))
    return None if low >= CLEARANCE_FAR else low


def held(convergence_time: float | None, end_time: float, dwell: float) -> bool:
    """Whether a capture that began at `convergence_time` has lasted the dwell by `end_time`.

    Parameters
    ----------
    convergence_time : float or None
        The entry that began the last stay inside the capture radius (None: not inside at the end).
    end_time : float
        The last time of the record read.
    dwell : float
        The dwell, >= 0.

    Returns
    -------
    bool
        ``end_time - convergence_time >= dwell``; False without a capture.
    """
    return convergence_time is not None and end_time - convergence_time >= dwell


def is_trapped(time: np.ndarray, r: np.ndarray, grad_L: np.ndarray, trap_tolerance: float) -> bool:
    """The ``trapped`` rule: median ``|grad L| / r`` over the last 10 % of the horizon within the tolerance.

    Parameters
    ----------
    time, r, grad_L : ndarray
        Sample times, range and ``|grad L|``, ``(T,)``.
    trap_tolerance : float
        The threshold (negative: never trapped).

    Returns
    -------
    bool
        Whether the robot sits at a critical point of L.
    """
    tail = time >= time[0] + 0.9 * (time[-1] - time[0])
    return bool(np.median(grad_L[tail] / np.maximum(r[tail], R_FLOOR)) <= trap_tolerance)


@dataclass(frozen=True)
class MetricSignals:
    """The signals of one robot's run that its metrics read.

    A :class:`~tsm_analysis.results.RobotTrace` has every one of these
    attributes, so :func:`robot_metrics` reads a trace as it is.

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
    halt_at : ndarray, optional
        The controller's ``halt_at``, ``(T,)``; default: halts only where the
        clearance is ``<= 0``.
    """

    time: np.ndarray
    r: np.ndarray
    S1: np.ndarray
    S2: np.ndarray
    u_r: np.ndarray
    u_theta: np.ndarray
    acceleration: np.ndarray
    clearance: np.ndarray
    grad_L: np.ndarray
    halt_at: np.ndarray | None = None


def robot_metrics(
    signals: MetricSignals,
    capture_radius: float,
    band: float,
    trap_tolerance: float,
    sampled: bool,
    dwell: float = 0.0,
) -> dict[str, Any]:
    """Outcome metrics of one robot's run.

    Parameters
    ----------
    signals : MetricSignals
        The robot's signals; a :class:`~tsm_analysis.results.RobotTrace` (the
        same attributes) serves as it is.
    capture_radius : float
        Range that counts as converged.
    band : float
        Sliding band for the reaching time (:func:`sliding_band`).
    trap_tolerance : float
        ``|grad L| / r`` threshold for ``trapped``.
    sampled : bool
        Whether the command is held over each step (effort is then the exact
        zero-order-hold integral ``sum h |a_k|^2``) or continuous (trapezoid).
    dwell : float
        How long the last capture must have lasted at the end for
        ``converged`` (:func:`~tsm_analysis.results.metrics.held`), >= 0 (the scene's
        :attr:`~tsm_analysis.scenario.Scenario.dwell`); 0: the old rule.

    Returns
    -------
    dict
        Keys of :data:`~tsm_analysis.results.metrics.METRIC_KEYS`; times are None when the event never occurs.
    """
    time, r, S1, S2 = signals.time, signals.r, signals.S1, signals.S2
    u_r, u_theta, acceleration = signals.u_r, signals.u_theta, signals.acceleration
    clearance, grad_L, halt_at = signals.clearance, signals.grad_L, signals.halt_at
    n = len(time)
    halt = np.where(clearance <= 0.0, 0.0, 2.0) if halt_at is None else np.asarray(halt_at, dtype=float)
    finite = np.isfinite(r) & np.isfinite(S1) & np.isfinite(S2) & np.isfinite(u_r) & np.isfinite(u_theta)
    finite &= np.all(np.isfinite(acceleration), axis=-1) & np.isfinite(clearance)
    halts = (halt <= 1.0) | (clearance <= 0.0) | ~finite
    k_halt = _first_index(halts)
    stopped_at_capture = k_halt is not None and halt[k_halt] == CAPTURED and bool(finite[k_halt])
    diverged = k_halt is not None and not stopped_at_capture and (halt[k_halt] < 0.0 or not finite[k_halt])
    # The record read runs to the sample at which the robot stands stopped (the
    # one after the halting step); a diverged sample itself is not read.
    if k_halt is None:
        end = n
    elif stopped_at_capture:
        end = k_halt + 1
    elif diverged:
        end = max(k_halt, 1)
    else:
        end = min(k_halt + 2, n)
    t, rr = time[:end], np.where(finite[:end], r[:end], np.inf)
    inside = rr <= capture_radius
    k_first = _first_index(inside)
    conv_time = None
    if inside[-1]:
        k_entry = end - int(np.argmax(~inside[::-1])) if not inside.all() else 0
        conv_time = _entry_time(t, rr, k_entry, capture_radius)
        if not stopped_at_capture and not held(conv_time, float(t[-1]), dwell):
            conv_time = None  # captured in the run's last instants: not converged
    k_reach = _first_index(np.maximum(np.abs(S1[:end]), np.abs(S2[:end])) <= band)
    acc = np.where(np.isfinite(acceleration[:end]), acceleration[:end], 0.0)
    acc2 = np.sum(acc**2, axis=-1)
    if sampled:
        effort = float(np.sum(acc2[:-1] * np.diff(t))) if end > 1 else 0.0
    else:
        effort = float(np.trapezoid(acc2, t)) if end > 1 else 0.0
    collision_time = diverged_time = None
    if k_halt is not None and not diverged and not stopped_at_capture:
        step = time[k_halt + 1] - time[k_halt] if sampled and k_halt + 1 < n else 0.0
        collision_time = float(time[k_halt] + max(min(halt[k_halt], 1.0), 0.0) * step)
    elif diverged:
        diverged_time = float(time[k_halt])
    if collision_time is not None:
        status = "collision"
    elif diverged:
        status = "diverged"
    elif conv_time is not None:
        status = "converged"
    elif is_trapped(time, r, grad_L, trap_tolerance):
        status = "trapped"
    else:
        status = "timeout"

    def peak(x: np.ndarray) -> float:
        x = np.abs(x[:end])
        return float(np.max(np.where(np.isfinite(x), x, 0.0)))

    return {
        "status": status,
        "convergence_time": conv_time,
        "reaching_time": None if k_reach is None else float(t[k_reach]),
        "peak_u_r": peak(u_r),
        "peak_u_theta": peak(u_theta),
        "peak_accel": float(np.max(np.sqrt(acc2))),
        "min_clearance": _min_clearance(clearance[:end]),
        "control_effort": effort,
        "collision_time": collision_time,
        "diverged_time": diverged_time,
        "final_range": float(rr[-1]) if np.isfinite(rr[-1]) else float(np.max(rr[np.isfinite(rr)], initial=0.0)),
        "tracking_error": None if k_first is None else float(np.max(rr[k_first:])),
    }
