"""The target-position sensor as a static python-control block.

The block adds seeded Gaussian noise to the true target position and reports
drop-outs. The noise is drawn once, on the whole time grid, by
:func:`tsm_analysis.core.sensor.noise_sequence` and indexed by the step
``k = round(t / h)``, so any engine that draws it the same way (the batch
engine) reproduces the same measurements exactly.

Drop-outs on a wire are a validity flag, not NaN: python-control settles each
step by iterating the blocks until their outputs stop changing, and NaN never
equals itself, so a NaN output makes the interconnect report an algebraic
loop (and its 0/1 connection products would spread NaN to every signal).
The pure :func:`tsm_analysis.core.sensor.measure` marks drop-outs with NaN;
this block turns that into ``z = (0, 0), valid = 0``.
"""

from __future__ import annotations

from collections.abc import Sequence

import control as ct
import numpy as np
from numpy.typing import ArrayLike

from tsm_analysis.core.sensor import (
    in_windows,
    line_of_sight_blocked,
    measure,
    noise_sequence,
    windows_array,
)
from tsm_analysis.core.signals import ESTIMATOR, expand

MEASUREMENT_OUTPUTS = expand([s for s in ESTIMATOR if s.group == "sensor"], "port")


def measurement_block(
    std: float,
    seed: int,
    h: float,
    n_steps: int,
    windows: Sequence[Sequence[float]] = (),
    disc_centres: ArrayLike | None = None,
    disc_radii: ArrayLike | None = None,
    name: str = "meas",
) -> ct.NonlinearIOSystem:
    """A noisy position sensor with drop-outs.

    At ``t_k = k h``: ``z = t_true + std * noise[k]`` with
    ``noise = noise_sequence(seed, n_steps)``; a drop-out when ``t_k`` is in
    a window ``[start, stop)`` or, with discs given, when the segment from
    the robot to the true target crosses a disc (line of sight).

    Parameters
    ----------
    std : float
        Measurement noise standard deviation per coordinate, >= 0.
    seed : int
        Seed of the noise sequence.
    h : float
        Sample time of the grid, > 0.
    n_steps : int
        Steps of the grid (the noise has ``n_steps + 1`` rows).
    windows : sequence of (start, stop)
        Drop-out time windows.
    disc_centres, disc_radii : array_like, optional
        Discs that block the line of sight, ``(d, 2)`` and ``(d,)``. Given,
        the block gets the robot's position as input ``p[0], p[1]``.
    name : str
        System name.

    Returns
    -------
    control.NonlinearIOSystem
        Inputs ``tp[0], tp[1]`` (true target position) and, with line of
        sight, ``p[0], p[1]`` (the observing robot); outputs ``z[0], z[1]``
        and ``valid`` (1 measured, 0 drop-out, when ``z = (0, 0)``).
    """
    if not std >= 0:
        raise ValueError(f"std: expected a standard deviation >= 0, got {std!r}")
    noise = noise_sequence(seed, n_steps)
    win = windows_array(windows)
    los = disc_centres is not None and np.size(disc_centres) > 0
    centres = np.asarray(disc_centres, dtype=float).reshape(-1, 2) if los else np.zeros((0, 2))
    radii = np.asarray(disc_radii, dtype=float).reshape(-1) if los else np.zeros(0)

    def output(t, x, u, params):
        u = np.asarray(u, dtype=float)
        k = min(max(int(round(float(t) / h)), 0), n_steps)
        drop = bool(win.size) and bool(in_windows(k * h, win))
        if los:
            drop = drop | line_of_sight_blocked(u[2:4], u[0:2], centres, radii)
        z = measure(u[0:2], noise[k], std, drop)
        return np.zeros(3) if drop else np.array([z[0], z[1], 1.0])

    inputs = ["tp[0]", "tp[1]"] + (["p[0]", "p[1]"] if los else [])
    return ct.nlsys(None, output, inputs=inputs, outputs=MEASUREMENT_OUTPUTS, dt=h, name=name)
