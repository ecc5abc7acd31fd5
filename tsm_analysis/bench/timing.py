"""How the benchmark times and measures: CPU seconds, peak memory, the engines' inner loops."""

from __future__ import annotations

import resource
import time
import tracemalloc
from collections.abc import Callable
from typing import Any

import numpy as np

from tsm_analysis.core.plant import zoh_step
from tsm_analysis.core.tsm import ControlInput, tsm_controller
from tsm_analysis.scenario import Scenario
from tsm_analysis.scenario.plan import build_plan


def best_cpu_seconds(fn: Callable[[], Any], repeat: int = 1) -> float:
    """CPU seconds of the fastest of `repeat` calls of `fn`.

    CPU time of this process, because the machine may be shared and every
    row is single-threaded numpy or Python (CPU time is time on one core);
    the fastest run, because disturbances only ever add time.

    Parameters
    ----------
    fn : callable
        What to time; called `repeat` times.
    repeat : int
        Calls (at least one).

    Returns
    -------
    float
        The smallest ``time.process_time`` difference.
    """
    best = float("inf")
    for _ in range(max(int(repeat), 1)):
        start = time.process_time()
        fn()
        best = min(best, time.process_time() - start)
    return best


def traced_peak_mb(fn: Callable[[], Any]) -> float:
    """Peak memory traced by :mod:`tracemalloc` during one call of `fn`.

    Parameters
    ----------
    fn : callable
        What to run (once, untimed).

    Returns
    -------
    float
        MiB allocated at the peak.
    """
    tracemalloc.start()
    try:
        fn()
        return tracemalloc.get_traced_memory()[1] / 2**20
    finally:
        tracemalloc.stop()


def peak_rss_mb() -> float:
    """Peak resident memory of this process so far.

    Returns
    -------
    float
        ``ru_maxrss`` in MiB (Linux reports KiB).
    """
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def time_control(scene: Scenario, steps: int, repeat: int = 1) -> float:
    """Seconds python-control takes to step `scene` `steps` times.

    Parameters
    ----------
    scene : Scenario
        The scene.
    steps : int
        Grid points simulated.
    repeat : int
        Timed runs; the fastest counts.

    Returns
    -------
    float
        CPU time of ``input_output_response`` alone (after one untimed run,
        in which numba loads the controller's kernel).
    """
    import control as ct

    from tsm_analysis.engines.interconnect import closed_loop, initial_state

    system = closed_loop(scene)
    T = np.arange(steps) * scene.simulation.h
    x0 = initial_state(scene, system)
    ct.input_output_response(system, T[:2], 0, X0=x0)
    return best_cpu_seconds(lambda: ct.input_output_response(system, T, 0, X0=x0), repeat)


def numpy_loop(scenes: list[Scenario], steps: int) -> np.ndarray:
    """Step scenes one by one, one ``tsm_controller`` call per robot per step.

    Parameters
    ----------
    scenes : list of Scenario
        The scenes.
    steps : int
        Grid points per scene.

    Returns
    -------
    ndarray
        Final positions, ``(len(scenes), R, 2)``.
    """
    finals = []
    for sc in scenes:
        plan = build_plan(sc)
        R = len(plan.robots)
        time_grid = np.arange(steps) * plan.h
        motion = [rob.target(time_grid) for rob in plan.robots]
        others = [list(rob.others) for rob in plan.robots]
        fields = [rob.field for rob in plan.robots]
        obstacles = [rob.obstacles for rob in plan.robots]
        gains = plan.gains
        p = np.array([rob.position for rob in sc.robots], dtype=float)
        v = np.array([rob.velocity for rob in sc.robots], dtype=float)
        for k in range(steps):
            acc = np.empty_like(p)
            for j in range(R):
                seen = ControlInput(
                    p[j],
                    v[j],
                    motion[j].position[k],
                    motion[j].velocity[k],
                    motion[j].acceleration[k],
                    p[others[j]],
                    v[others[j]],
                )
                out = tsm_controller(
                    seen,
                    fields[j],
                    obstacles[j],
                    gains,
                )
                acc[j] = out.acceleration
            if k + 1 < steps:
                p, v = zoh_step(p, v, acc, sc.simulation.h)
        finals.append(p)
    return np.array(finals)


__all__ = ["best_cpu_seconds", "numpy_loop", "peak_rss_mb", "time_control", "traced_peak_mb"]
