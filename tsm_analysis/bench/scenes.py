"""The benchmark's scene: the paper's 7.1 layout with seeded perturbations."""

from __future__ import annotations

import numpy as np

from tsm_analysis.core.targets import CircleTarget
from tsm_analysis.scenario import ControllerSpec, DiscSpec, FieldSpec, RobotSpec, Scenario, SimulationSpec
from tsm_analysis.scenario.library import window_walls

#: Sample time of every benchmark scene.
H = 1e-3
#: Half-width of the square window of walls.
HALF_WIDTH = 6.0


def bench_scene(seed: int, n_discs: int = 1, steps: int = 200) -> Scenario:
    """One benchmark scene: the paper's 7.1 layout with `n_discs` discs.

    Parameters
    ----------
    seed : int
        Seed of the perturbation of the initial states (scene 0 is unperturbed).
    n_discs : int
        Stationary discs: one at the origin, the rest on a ring of radius 3.5.
    steps : int
        Steps of the horizon.

    Returns
    -------
    Scenario
        Two robots, 4 walls, `n_discs` discs, paper potential, ``sign`` law.
    """
    if n_discs < 0:
        raise ValueError(f"n_discs: expected >= 0, got {n_discs}")
    rng = np.random.default_rng(seed)
    jitter = rng.uniform(-0.2, 0.2, size=(2, 4)) if seed else np.zeros((2, 4))
    discs = [DiscSpec((0.0, 0.0), 0.5)] if n_discs else []
    ring = np.linspace(0.0, 2.0 * np.pi, max(n_discs - 1, 1), endpoint=False) + 0.3
    discs += [DiscSpec((3.5 * np.cos(a), 3.5 * np.sin(a)), 0.2) for a in ring[: max(n_discs - 1, 0)]]
    starts = [((5.0, -3.5), (0.4, -1.8), -0.785398), ((-5.0, 3.5), (-1.2, 0.0), 2.356194)]
    robots = tuple(
        RobotSpec(
            f"robot{k + 1}",
            (p[0] + jitter[k, 0], p[1] + jitter[k, 1]),
            (v[0] + jitter[k, 2], v[1] + jitter[k, 3]),
            CircleTarget((0.0, 0.0), 2.0, 0.25, phase),
            radius=0.25,
        )
        for k, (p, v, phase) in enumerate(starts)
    )
    return Scenario(
        f"bench{seed}",
        robots,
        discs=tuple(discs),
        walls=window_walls(HALF_WIDTH),
        controller=ControllerSpec(K=1.0),
        field=FieldSpec(kind="paper", lam=0.1),
        simulation=SimulationSpec(h=H, horizon=steps * H, capture_radius=0.05),
    )


__all__ = ["H", "HALF_WIDTH", "bench_scene"]
