"""Hand-built runs for the claim and scene tests: no simulation, every number chosen."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

#: The paper's window: walls at x, y = +-6, normals into the window.
WALLS = [
    SimpleNamespace(point=(6.0, 0.0), normal=(-1.0, 0.0)),
    SimpleNamespace(point=(-6.0, 0.0), normal=(1.0, 0.0)),
    SimpleNamespace(point=(0.0, 6.0), normal=(0.0, -1.0)),
    SimpleNamespace(point=(0.0, -6.0), normal=(0.0, 1.0)),
]


def metrics(**kw) -> dict:
    """A robot's metrics: converged at 4 s, reaching at 1 s, peaks 1, unless given."""
    base = {
        "status": "converged",
        "peak_u_r": 1.0,
        "peak_u_theta": 1.0,
        "peak_accel": 1.0,
        "reaching_time": 1.0,
        "convergence_time": 4.0,
        "collision_time": None,
    }
    return {**base, **kw}


def trace(t, position, target, u=None):
    """A robot's signals: positions and targets ``(T, 2)``, one control for every signal."""
    t = np.asarray(t, float)
    position, target = np.asarray(position, float), np.asarray(target, float)
    u = np.ones_like(t) if u is None else np.asarray(u, float)
    return SimpleNamespace(
        time=t,
        position=position,
        target_position=target,
        u_r=u,
        u_theta=u,
        acceleration=np.column_stack([u, np.zeros_like(u)]),
        r=np.hypot(*(position - target).T),
    )


def run(traces: dict, ms: dict | None = None, discs=None, radius: float = 0.1, velocities=None, horizon: float = 10.0):
    """A run of the given traces (name -> trace), metrics, discs, robot radius and initial velocities."""
    names = list(traces)
    ms = ms or {n: metrics() for n in names}
    discs = [SimpleNamespace(centre=(0.0, 0.0), radius=1.0)] if discs is None else discs
    velocities = velocities or {n: (0.0, 0.0) for n in names}
    robots = [
        SimpleNamespace(radius=radius, position=tuple(traces[n].position[0]), velocity=tuple(velocities[n]))
        for n in names
    ]
    sim = SimpleNamespace(horizon=horizon, h=1e-3, mode="sampled", capture_radius=0.1)
    sc = SimpleNamespace(robot_names=names, robots=robots, discs=discs, walls=WALLS, simulation=sim)
    return SimpleNamespace(scenario=sc, metrics=ms, robot=lambda n: traces[n], time=traces[names[0]].time)


@pytest.fixture
def fake():
    """The builders: ``fake.metrics``, ``fake.trace``, ``fake.run``."""
    return SimpleNamespace(metrics=metrics, trace=trace, run=run)
