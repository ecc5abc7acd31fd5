"""Target motions as pure functions of time.

Each target is a small frozen dataclass whose call ``target(t)`` returns a
:class:`TargetState` (position, velocity, acceleration), vectorised over the
time array: ``t`` of shape ``(...)`` gives arrays of shape ``(..., 2)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray


class TargetState(NamedTuple):
    """Target position, velocity and acceleration, each ``(..., 2)``."""

    position: NDArray
    velocity: NDArray
    acceleration: NDArray


def _const(t: NDArray, vec: tuple[float, float]) -> NDArray:
    return np.broadcast_to(np.asarray(vec, dtype=float), t.shape + (2,)).copy()


@dataclass(frozen=True)
class StationaryTarget:
    """A target at rest at `position`.

    Parameters
    ----------
    position : tuple of float
        Where it stands.
    """

    position: tuple[float, float]

    def __call__(self, t: ArrayLike) -> TargetState:
        """Evaluate at time(s) `t`.

        Parameters
        ----------
        t : array_like
            Time(s).

        Returns
        -------
        TargetState
            Constant position, zero velocity and acceleration.
        """
        t = np.asarray(t, dtype=float)
        zero = _const(t, (0.0, 0.0))
        return TargetState(_const(t, self.position), zero, zero.copy())

    def at(self, t: float) -> tuple[float, ...]:
        """The motion at one time, as Python floats (the same values as ``self(t)``).

        Parameters
        ----------
        t : float
            Time.

        Returns
        -------
        tuple of float
            ``p_x, p_y, v_x, v_y, a_x, a_y``.
        """
        return (float(self.position[0]), float(self.position[1]), 0.0, 0.0, 0.0, 0.0)


@dataclass(frozen=True)
class CircleTarget:
    """A target moving on a circle at constant angular speed.

    ``p = c + R (cos(w t + phase), sin(w t + phase))``.

    Parameters
    ----------
    centre : tuple of float
        Centre of the circle.
    radius : float
        Its radius.
    omega : float
        Angular speed (rad/s), positive anticlockwise.
    phase : float
        Angle at ``t = 0`` (rad).
    """

    centre: tuple[float, float]
    radius: float
    omega: float
    phase: float = 0.0

    def __call__(self, t: ArrayLike) -> TargetState:
        """Evaluate at time(s) `t`.

        Parameters
        ----------
        t : array_like
            Time(s).

        Returns
        -------
        TargetState
            Position, velocity and centripetal acceleration.
        """
        t = np.asarray(t, dtype=float)
        ang = self.omega * t + self.phase
        c, s = np.cos(ang), np.sin(ang)
        radial = np.stack([c, s], axis=-1)
        tangent = np.stack([-s, c], axis=-1)
        pos = np.asarray(self.centre, dtype=float) + self.radius * radial
        return TargetState(pos, self.radius * self.omega * tangent, -self.radius * self.omega**2 * radial)

    def at(self, t: float) -> tuple[float, ...]:
        """The motion at one time, as Python floats (the same arithmetic as ``self(t)``).

        Parameters
        ----------
        t : float
            Time.

        Returns
        -------
        tuple of float
            ``p_x, p_y, v_x, v_y, a_x, a_y``.
        """
        ang = self.omega * t + self.phase
        c, s = math.cos(ang), math.sin(ang)
        speed, pull = self.radius * self.omega, -self.radius * self.omega**2
        return (
            self.centre[0] + self.radius * c,
            self.centre[1] + self.radius * s,
            speed * -s,
            speed * c,
            pull * c,
            pull * s,
        )


@dataclass(frozen=True)
class LineTarget:
    """A target moving in a straight line at constant velocity.

    Parameters
    ----------
    start : tuple of float
        Position at ``t = 0``.
    velocity : tuple of float
        Constant velocity.
    """

    start: tuple[float, float]
    velocity: tuple[float, float]

    def __call__(self, t: ArrayLike) -> TargetState:
        """Evaluate at time(s) `t`.

        Parameters
        ----------
        t : array_like
            Time(s).

        Returns
        -------
        TargetState
            ``start + velocity t``, constant velocity, zero acceleration.
        """
        t = np.asarray(t, dtype=float)
        vel = _const(t, self.velocity)
        return TargetState(np.asarray(self.start, dtype=float) + t[..., None] * vel, vel, np.zeros_like(vel))

    def at(self, t: float) -> tuple[float, ...]:
        """The motion at one time, as Python floats (the same arithmetic as ``self(t)``).

        Parameters
        ----------
        t : float
            Time.

        Returns
        -------
        tuple of float
            ``p_x, p_y, v_x, v_y, a_x, a_y``.
        """
        vx, vy = float(self.velocity[0]), float(self.velocity[1])
        return (self.start[0] + t * vx, self.start[1] + t * vy, vx, vy, 0.0, 0.0)


@dataclass(frozen=True)
class WaypointTarget:
    """A target moving piecewise-linearly through waypoints.

    Parameters
    ----------
    points : tuple of (float, float)
        Waypoints, at least two.
    times : tuple of float
        Strictly increasing arrival times, one per waypoint. Before the first
        time the target waits at the first point, after the last at the last.

    Notes
    -----
    The velocity is piecewise constant and jumps at the waypoints; the
    acceleration returned is 0 (the jumps are impulses no feed-forward can
    carry, so the K sgn term must absorb them).
    """

    points: tuple[tuple[float, float], ...]
    times: tuple[float, ...]

    def __call__(self, t: ArrayLike) -> TargetState:
        """Evaluate at time(s) `t`.

        Parameters
        ----------
        t : array_like
            Time(s).

        Returns
        -------
        TargetState
            Interpolated position, the segment's velocity, zero acceleration.
        """
        t = np.asarray(t, dtype=float)
        pts = np.asarray(self.points, dtype=float)
        times = np.asarray(self.times, dtype=float)
        pos = np.stack([np.interp(t, times, pts[:, 0]), np.interp(t, times, pts[:, 1])], axis=-1)
        seg_vel = np.diff(pts, axis=0) / np.diff(times)[:, None]
        idx = np.searchsorted(times, t, side="right") - 1
        inside = (idx >= 0) & (idx < len(times) - 1)
        vel = np.where(inside[..., None], seg_vel[np.clip(idx, 0, len(seg_vel) - 1)], 0.0)
        return TargetState(pos, vel, np.zeros_like(vel))

    def at(self, t: float) -> tuple[float, ...]:
        """The motion at one time, as Python floats (the values of ``self(t)``).

        Parameters
        ----------
        t : float
            Time.

        Returns
        -------
        tuple of float
            ``p_x, p_y, v_x, v_y, a_x, a_y``.
        """
        state = self(t)
        return (*(float(x) for x in state.position), *(float(x) for x in state.velocity), 0.0, 0.0)


Target = StationaryTarget | CircleTarget | LineTarget | WaypointTarget

#: The target motions by name (the scenario's ``robots.target.kind``); a
#: kind's TOML keys are its dataclass fields.
TARGET_KINDS: dict[str, type] = {
    "stationary": StationaryTarget,
    "circle": CircleTarget,
    "line": LineTarget,
    "waypoints": WaypointTarget,
}
