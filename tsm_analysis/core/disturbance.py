"""Matched acceleration disturbances as signals on the time grid.

A disturbance ``d`` is added at the plant's input, in the fixed frame
(``v' = a + d``), and the controller does not see it. A scene states it
per robot as data (:class:`~tsm_analysis.scenario.DisturbanceSpec`); this
module turns that into the signal, ``(T, 2)`` on the simulation's grid,
which both engines apply sample by sample (held over each step):

* ``constant``: ``d(t) = value``;
* ``random``: piecewise constant over pieces of ``hold`` seconds, each piece
  drawn uniformly in the disc ``|d| <= bound`` from the seeded generator
  (the pieces cover ``[0, horizon]``; piece ``j`` holds on
  ``[j hold, (j + 1) hold)``).

Under ``|d| <= D < K`` the reaching time is at most ``|S_i(0)| / (K - D)``
(:func:`tsm_analysis.theory.disturbed_reaching_time_bound`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

#: Disturbance kinds of a scene.
DISTURBANCE_KINDS = ("none", "constant", "random")


def random_pieces(bound: float, hold: float, seed: int, horizon: float) -> NDArray:
    """The pieces of a seeded piecewise-constant disturbance, uniform in ``|d| <= bound``.

    Parameters
    ----------
    bound : float
        ``D >= 0``.
    hold : float
        Length of a piece, > 0.
    seed : int
        Seed of :func:`numpy.random.default_rng`.
    horizon : float
        The pieces cover ``[0, horizon]``.

    Returns
    -------
    ndarray
        ``(P, 2)``, ``P = floor(horizon / hold) + 1``.
    """
    count = int(np.floor(horizon / hold)) + 1
    rng = np.random.default_rng(seed)
    angle = rng.uniform(0.0, 2.0 * np.pi, count)
    size = bound * np.sqrt(rng.uniform(0.0, 1.0, count))  # sqrt: uniform over the disc's area
    return np.stack([size * np.cos(angle), size * np.sin(angle)], axis=-1)


def disturbance_signal(
    kind: str,
    time: ArrayLike,
    value: ArrayLike = (0.0, 0.0),
    bound: float = 0.0,
    hold: float = 0.5,
    seed: int = 0,
    horizon: float | None = None,
) -> NDArray:
    """A robot's disturbance on the time grid.

    Parameters
    ----------
    kind : {'none', 'constant', 'random'}
        See the module docstring.
    time : array_like
        The grid, ``(T,)``, from 0.
    value : array_like
        ``constant``: the disturbance, ``(2,)``.
    bound, hold, seed : float, float, int
        ``random``: the bound ``D``, the piece length and the seed.
    horizon : float, optional
        ``random``: the pieces are those drawn for ``[0, horizon]`` (their
        number sets the draws, :func:`random_pieces`); default the grid's
        last time. Give the scene's horizon to read its signal at other times.

    Returns
    -------
    ndarray
        ``(T, 2)``.
    """
    t = np.asarray(time, dtype=float)
    if kind == "none":
        return np.zeros((t.size, 2))
    if kind == "constant":
        return np.broadcast_to(np.asarray(value, dtype=float), (t.size, 2)).copy()
    if kind != "random":
        raise ValueError(f"kind: expected one of {DISTURBANCE_KINDS}, got {kind!r}")
    end = float(horizon) if horizon is not None else (float(t[-1]) if t.size else 0.0)
    pieces = random_pieces(bound, hold, seed, end)
    index = np.minimum(np.floor(t / hold).astype(int), len(pieces) - 1)
    return pieces[index]


__all__ = ["DISTURBANCE_KINDS", "disturbance_signal", "random_pieces"]
