"""The target sensor's model: seeded noise on the grid, drop-out windows, line of sight.

Pure, vectorised functions used by the measurement block
(:mod:`tsm_analysis.blocks.measurement`) and the batch engine alike, so both
draw the same measurements from the same seed.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray


def in_windows(t: ArrayLike, windows: ArrayLike) -> NDArray:
    """Whether time `t` lies in any drop-out window ``[start, stop)``.

    Parameters
    ----------
    t : array_like
        Times, ``(...)``.
    windows : array_like
        ``(w, 2)`` rows ``(start, stop)``; ``w = 0`` for none.

    Returns
    -------
    ndarray of bool
        ``(...)``.
    """
    t = np.asarray(t, dtype=float)
    win = np.asarray(windows, dtype=float).reshape(-1, 2)
    return np.any((t[..., None] >= win[:, 0]) & (t[..., None] < win[:, 1]), axis=-1)


def line_of_sight_blocked(
    observer: ArrayLike, target: ArrayLike, disc_centres: ArrayLike, disc_radii: ArrayLike
) -> NDArray:
    """Whether the segment observer -> target passes through a disc.

    Blocked when the closest point of the segment to some centre ``c`` lies
    strictly inside its disc: ``|o + s (t - o) - c| < rho`` at
    ``s = clip(((c - o) . (t - o)) / |t - o|^2, 0, 1)``.

    Parameters
    ----------
    observer, target : array_like
        Robot and target positions, ``(..., 2)``.
    disc_centres : array_like
        ``(d, 2)`` (or ``(..., d, 2)``).
    disc_radii : array_like
        ``(d,)`` physical radii (not grown by the robot's size).

    Returns
    -------
    ndarray of bool
        ``(...)``; False when there are no discs.
    """
    o = np.asarray(observer, dtype=float)[..., None, :]
    seg = np.asarray(target, dtype=float)[..., None, :] - o
    c = np.asarray(disc_centres, dtype=float)
    if c.size == 0:
        return np.zeros(seg.shape[:-2], dtype=bool)
    rho = np.asarray(disc_radii, dtype=float)
    length2 = np.sum(seg * seg, axis=-1)
    s = np.clip(np.sum((c - o) * seg, axis=-1) / np.maximum(length2, 1e-300), 0.0, 1.0)
    gap = o + s[..., None] * seg - c
    return np.any(np.sum(gap * gap, axis=-1) < rho**2, axis=-1)


def is_dropout(
    t: ArrayLike,
    z: ArrayLike,
    windows: ArrayLike = (),
    blocked: ArrayLike | None = None,
) -> NDArray:
    """Whether a measurement is a drop-out.

    A drop-out is any of: a NaN coordinate in `z`; `t` inside a drop-out
    window; the line of sight `blocked` (from :func:`line_of_sight_blocked`).

    Parameters
    ----------
    t : array_like
        Measurement times, ``(...)``.
    z : array_like
        Measurements, ``(..., 2)``.
    windows : array_like
        ``(w, 2)`` windows ``[start, stop)``.
    blocked : array_like of bool, optional
        ``(...)`` line-of-sight flags.

    Returns
    -------
    ndarray of bool
        ``(...)``; True means: do not update, only predict.
    """
    out = np.any(np.isnan(np.asarray(z, dtype=float)), axis=-1) | in_windows(t, windows)
    if blocked is not None:
        out = out | np.asarray(blocked, dtype=bool)
    return out


def noise_sequence(seed: int, n_steps: int) -> NDArray:
    """Standard-normal measurement noise on the time grid, reproducible from `seed`.

    ``np.random.default_rng(seed).standard_normal((n_steps + 1, 2))``: row
    ``k`` is the noise of the measurement at ``t_k = k h``; scale it by
    ``sigma_z``. Any engine that draws it this way gets the same numbers.

    Parameters
    ----------
    seed : int
        Seed of the generator.
    n_steps : int
        Steps on the grid (``n_steps + 1`` samples), >= 0.

    Returns
    -------
    ndarray
        ``(n_steps + 1, 2)``.
    """
    if n_steps < 0:
        raise ValueError(f"n_steps: expected >= 0, got {n_steps}")
    return np.random.default_rng(seed).standard_normal((n_steps + 1, 2))


def step_index(t: ArrayLike, h: float, n_steps: int) -> NDArray:
    """Grid index ``k = round(t / h)``, clipped to ``[0, n_steps]``.

    Parameters
    ----------
    t : array_like
        Times, ``(...)``.
    h : float
        Sample time.
    n_steps : int
        Last index.

    Returns
    -------
    ndarray of int
        ``(...)``.
    """
    return np.clip(np.rint(np.asarray(t, dtype=float) / h).astype(int), 0, n_steps)


def measure(
    true_position: ArrayLike,
    noise: ArrayLike,
    std: float,
    dropout: ArrayLike,
) -> NDArray:
    """Noisy position measurement, NaN on drop-outs.

    ``z = t_true + sigma_z * noise`` where valid, ``(NaN, NaN)`` where `dropout`.

    Parameters
    ----------
    true_position : array_like
        True target position, ``(..., 2)``.
    noise : array_like
        Standard-normal draws, ``(..., 2)`` (rows of :func:`noise_sequence`).
    std : float
        ``sigma_z``.
    dropout : array_like of bool
        ``(...)``.

    Returns
    -------
    ndarray
        ``(..., 2)``.
    """
    z = np.asarray(true_position, dtype=float) + std * np.asarray(noise, dtype=float)
    return np.where(np.asarray(dropout, dtype=bool)[..., None], np.nan, z)


def windows_array(windows: Sequence[Sequence[float]]) -> NDArray:
    """Drop-out windows as a ``(w, 2)`` float array (``(0, 2)`` for none).

    Parameters
    ----------
    windows : sequence of (start, stop)
        Windows.

    Returns
    -------
    ndarray
        ``(w, 2)``.
    """
    return np.asarray(windows, dtype=float).reshape(-1, 2)


__all__ = [
    "in_windows",
    "is_dropout",
    "line_of_sight_blocked",
    "measure",
    "noise_sequence",
    "step_index",
    "windows_array",
]
