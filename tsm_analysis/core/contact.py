"""Contact along a step: where a robot's path first touches an obstacle.

A sampled loop sees the robot only at the samples; a fast robot can cross a
thin obstacle between two of them. :func:`step_contact` tests the straight
path of the coming step (the chord from ``p`` to ``p + step``) against every
obstacle in configuration space: a segment against a half-plane for a wall,
a segment against a disc for a stationary disc, and the relative segment
(the other robot moving by its own step) for a mobile disc. The result is
the fraction ``s`` of the step at which the path first reaches clearance 0:
0 when the robot is in contact already, :data:`NO_CONTACT` when the path is
clear. :func:`closest_approach` gives the nearest distance of a segment to a
point, which the controller uses to see a step pass through its target.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tsm_analysis.core.obstacles import Obstacles, _centres_front, _min_front, _pad, _signed_distance

#: The fraction reported when the step's path touches nothing (any value > 1 means none).
NO_CONTACT = 2.0


def _disc_entry(dx: NDArray, dy: NDArray, sx: NDArray, sy: NDArray, radius: NDArray) -> NDArray:
    # First s in [0, 1] with |d + s step| = radius: the smaller root of
    # A s^2 + 2 B s + C = 0; 0 if already inside (C <= 0), NO_CONTACT if none.
    A = sx * sx + sy * sy
    B = dx * sx + dy * sy
    C = dx * dx + dy * dy - radius * radius
    disc = B * B - A * C
    root = (-B - np.sqrt(np.maximum(disc, 0.0))) / np.where(A > 0.0, A, 1.0)
    hit = (disc >= 0.0) & (A > 0.0) & (root >= 0.0) & (root <= 1.0)
    return np.where(C <= 0.0, 0.0, np.where(hit, root, NO_CONTACT))


def step_contact(
    position: ArrayLike,
    step: ArrayLike,
    mobile_centres: ArrayLike,
    mobile_steps: ArrayLike,
    obstacles: Obstacles,
) -> NDArray:
    """Fraction of the coming step at which the robot's path first touches an obstacle.

    Along ``p(s) = p + s step``, ``0 <= s <= 1`` (and a mobile centre along
    ``c(s) = c + s c_step``): for a wall with signed distance ``f``, the
    first ``s`` with ``f(p) + s (step . n) <= 0``; for a disc of radius
    ``rho``, the first ``s`` with ``|p(s) - c(s)| <= rho``.

    Parameters
    ----------
    position : array_like
        Robot position, ``(..., 2)``.
    step : array_like
        Its displacement over the coming step, ``(..., 2)``.
    mobile_centres, mobile_steps : array_like
        The other robots' positions and displacements over the step, ``(..., nm, 2)``.
    obstacles : Obstacles
        The obstacles the robot sees (configuration space).

    Returns
    -------
    ndarray
        ``(...)``: ``s`` in ``[0, 1]`` (0: in contact now), or
        :data:`NO_CONTACT`.
    """
    p = np.asarray(position, dtype=float)
    d = np.asarray(step, dtype=float)
    px, py, sx, sy = p[..., 0], p[..., 1], d[..., 0], d[..., 1]
    k = px.ndim
    lay = obstacles.front
    hits = []
    if lay.walls is not None:
        w = lay.walls
        f0 = _signed_distance(px, py, w, k)
        df = sx * _pad(w.nx, k) + sy * _pad(w.ny, k)
        f1 = f0 + df
        crossing = np.where(f1 <= 0.0, f0 / np.where(f0 - f1 > 0.0, f0 - f1, 1.0), NO_CONTACT)
        hits.append(_min_front(np.where(f0 <= 0.0, 0.0, crossing)))
    for discs, centres, moves in ((lay.discs, None, None), (lay.mobile, mobile_centres, mobile_steps)):
        if discs is None:
            continue
        cx, cy = _centres_front(discs, centres, obstacles.n_mobile, k)
        rx, ry = sx, sy
        if moves is not None:
            mx, my = _centres_front(discs, moves, obstacles.n_mobile, k)
            rx, ry = sx - mx, sy - my
        hits.append(_min_front(_disc_entry(px - cx, py - cy, rx, ry, _pad(discs.radius, k))))
    lead = p.shape[:-1]
    if not hits:
        return np.full(lead, NO_CONTACT)
    out = hits[0] if len(hits) == 1 else np.minimum.reduce(np.broadcast_arrays(*hits))
    return np.broadcast_to(out, lead).copy() if out.shape != lead else out


def closest_approach(offset: ArrayLike, step: ArrayLike) -> NDArray:
    """Smallest ``|offset + s step|`` over ``0 <= s <= 1``: a segment's distance to the origin.

    Parameters
    ----------
    offset : array_like
        Start of the segment relative to the point, ``(..., 2)``.
    step : array_like
        The segment, ``(..., 2)``.

    Returns
    -------
    ndarray
        ``(...)``.
    """
    d = np.asarray(offset, dtype=float)
    s = np.asarray(step, dtype=float)
    dx, dy, sx, sy = d[..., 0], d[..., 1], s[..., 0], s[..., 1]
    ss = sx * sx + sy * sy
    t = np.clip(-(dx * sx + dy * sy) / np.where(ss > 0.0, ss, 1.0), 0.0, 1.0)
    cx, cy = dx + t * sx, dy + t * sy
    return np.sqrt(cx * cx + cy * cy)


__all__ = ["NO_CONTACT", "closest_approach", "step_contact"]
