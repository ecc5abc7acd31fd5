"""Benchmark: the python-control loop, the batch engine and a numpy loop, same scenes.

Every row times one engine stepping the same kind of scene in this process:
two robots (each the other's mobile disc), walls on a square window and
``n`` stationary discs, targets on circles, the paper potential and the
sampled ``sign`` law at ``h = 1e-3``; scenes differ by seeded perturbations
of the initial states.

``control``
    ``ct.input_output_response`` on the interconnect of
    :func:`tsm_analysis.closed_loop` (N = 1, building excluded).
``batch``
    :func:`tsm_analysis.engines.batch.advance` (the compiled step) on N
    stacked scenes, in blocks of :func:`~tsm_analysis.engines.batch.block_size`
    as :func:`~tsm_analysis.simulate_batch` runs them (stacking and result
    objects excluded), at several N and obstacle counts.
``batch-numpy``
    The same batches stepped by the numpy reference,
    :func:`tsm_analysis.engines.reference.reference_advance`.
``numpy-loop``
    The same math without python-control or batching: one
    :func:`~tsm_analysis.core.tsm.tsm_controller` call per robot per step,
    scenes one after another.
``compiled``
    The floor: a hand-fused numba loop of the bench scene's law alone
    (:mod:`tsm_analysis.bench.compiled`), kernel time only.

Every engine runs once untimed before its row (numba loads or compiles its
kernels then).

Beside the rows, ``runs`` times whole simulations of the built-in
``paper-7.1`` scene (two robots, walls, the origin disc, 10 s): the ideal
engine at the scenario's default tolerances and at the reproduction's, and
the sampled loop in the batch and python-control engines, each from
:func:`tsm_analysis.simulate` or :func:`tsm_analysis.simulate_batch` as a
user calls them (scene building included).

Rates are scenario-steps per second (one step of one whole scene), timed
in CPU seconds of this process (``time.process_time``: every row runs on
one core, and the machine may be shared), the best of
``BenchConfig.repeat`` runs for every row alike (the least disturbed run,
as :mod:`timeit` advises);
``ratio_to_control`` divides by the control row's rate. Peak memory is the
process's peak RSS after the row (``resource.getrusage``, a high-water
mark: rows run in increasing size) and, printed beside it, the peak traced by
:mod:`tracemalloc` during a separate untimed run of the row (what the row
itself allocates: this is the figure that is linear in N).
"""

from __future__ import annotations

import os
import platform
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tsm_analysis.bench.report import ROW_KEYS, RUN_KEYS
from tsm_analysis.bench.scenes import bench_scene
from tsm_analysis.bench.timing import best_cpu_seconds, numpy_loop, peak_rss_mb, time_control, traced_peak_mb

#: The rows a run may have, by engine.
ROW_ENGINES = ("control", "batch", "batch-numpy", "numpy-loop", "compiled")


@dataclass(frozen=True)
class BenchConfig:
    """Sizes of a benchmark run.

    Parameters
    ----------
    control_steps : int
        Steps of the python-control run.
    loop_n, loop_steps : int
        Scenes and steps of the numpy loop.
    batch_n : tuple of int
        Batch sizes for the cost against N.
    batch_steps : int
        Steps of every batch row.
    discs : int
        Stationary discs of the common scene (walls: 4).
    obstacle_discs : tuple of int
        Disc counts for the cost against obstacles.
    obstacle_n : int
        Batch size of the obstacle rows.
    reference_n : tuple of int
        Batch sizes of the numpy reference's rows.
    floor_n : tuple of int
        Batch sizes of the compiled floor's rows.
    repeat : int
        Timed runs per row; the fastest counts (the batch engine and the
        floor at ``floor_n`` alternate, run for run).
    run_horizon : float
        Simulated seconds of the whole-scene runs.
    """

    control_steps: int = 300
    loop_n: int = 4
    loop_steps: int = 300
    batch_n: tuple[int, ...] = (1, 100, 1000, 10000)
    batch_steps: int = 200
    discs: int = 1
    obstacle_discs: tuple[int, ...] = (0, 4, 8, 16)
    obstacle_n: int = 1000
    reference_n: tuple[int, ...] = (1000,)
    floor_n: tuple[int, ...] = (1000, 10000)
    repeat: int = 5
    run_horizon: float = 10.0


FULL = BenchConfig()
QUICK = BenchConfig(
    control_steps=20,
    loop_n=2,
    loop_steps=20,
    batch_n=(1, 10, 100),
    batch_steps=20,
    obstacle_discs=(0, 4),
    obstacle_n=10,
    reference_n=(100,),
    floor_n=(100,),
    repeat=1,
    run_horizon=0.5,
)


def _row(engine: str, n: int, obstacles: int, rate: float, control_rate: float) -> dict:
    return {
        "engine": engine,
        "N": int(n),
        "obstacles": int(obstacles),
        "scenario_steps_per_s": float(rate),
        "ratio_to_control": float(rate / control_rate),
        "peak_rss_mb": round(peak_rss_mb(), 1),
    }


def scene_runs(horizon: float, repeat: int) -> list[dict]:
    """CPU seconds of whole ``paper-7.1`` simulations in every mode (see the module docstring).

    Parameters
    ----------
    horizon : float
        Simulated seconds.
    repeat : int
        Timed runs of each; the fastest counts.

    Returns
    -------
    list of dict
        One dict per run with the keys of :data:`RUN_KEYS`.
    """
    from tsm_analysis import load_scenario, simulate, simulate_batch
    from tsm_analysis.paper.examples import FULL
    from tsm_analysis.scenario.edit import with_settings

    base = with_settings(load_scenario("paper-7.1"), horizon=horizon)
    ideal_default = with_settings(base, mode="ideal")
    rtol, atol = FULL.ideal_tolerances
    ideal_repro = with_settings(ideal_default, rtol=rtol, atol=atol)
    h = base.simulation.h
    cases = [
        (f"paper-7.1, ideal engine, rtol {ideal_default.simulation.rtol:g} (default)", lambda: simulate(ideal_default)),
        (f"paper-7.1, ideal engine, rtol {rtol:g} (reproduce)", lambda: simulate(ideal_repro)),
        (f"paper-7.1, sampled, batch engine, h = {h:g}", lambda: simulate_batch([base])),
        (f"paper-7.1, sampled, python-control, h = {h:g}", lambda: simulate(base)),
    ]
    return [{"run": name, "simulated_s": float(horizon), "cpu_s": best_cpu_seconds(fn, repeat)} for name, fn in cases]


def machine_info() -> dict[str, Any]:
    """Describe the machine and software the benchmark ran on.

    Returns
    -------
    dict
        CPU model, core count, OS, Python, numpy and python-control versions.
    """
    import control

    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {
        "cpu": cpu,
        "cores": os.cpu_count(),
        "os": f"{platform.system()} {platform.release()}",
        "python": platform.python_version(),
        "numpy": np.__version__,
        "control": control.__version__,
        "processes": 1,
    }


def run_bench(quick: bool = False, config: BenchConfig | None = None) -> dict[str, Any]:
    """Run every row of the benchmark.

    Parameters
    ----------
    quick : bool
        Use :data:`QUICK` sizes (seconds) instead of :data:`FULL`.
    config : BenchConfig, optional
        Explicit sizes (overrides `quick`).

    Returns
    -------
    dict
        ``{"machine": ..., "rows": [...], "runs": [...], "notes": {...}}``;
        each row has the keys of :data:`ROW_KEYS`, each run those of
        :data:`RUN_KEYS`; ``machine`` includes ``repeat``. ``notes`` (not written to JSON) holds the
        traced peaks and skipped rows for :func:`print_report`.
    """
    from tsm_analysis.engines.batch import advance, block_size, prepare
    from tsm_analysis.engines.reference import reference_advance

    cfg = config or (QUICK if quick else FULL)
    n_obs = 4 + cfg.discs
    rows: list[dict] = []
    traced: list[float | None] = []
    skipped: list[str] = []

    scene0 = bench_scene(0, cfg.discs, cfg.control_steps)
    control_rate = cfg.control_steps / time_control(scene0, cfg.control_steps, cfg.repeat)
    rows.append(_row("control", 1, n_obs, control_rate, control_rate))
    traced.append(None)

    loop_scenes = [bench_scene(s, cfg.discs, cfg.loop_steps) for s in range(cfg.loop_n)]
    seconds = best_cpu_seconds(lambda: numpy_loop(loop_scenes, cfg.loop_steps), cfg.repeat)
    rows.append(_row("numpy-loop", cfg.loop_n, n_obs, cfg.loop_n * cfg.loop_steps / seconds, control_rate))
    traced.append(None)

    advance(prepare([bench_scene(0, cfg.discs, 2)]))  # numba loads the kernels here, not in a timed row

    from tsm_analysis.bench.compiled import floor_run

    def batch_run(n: int, discs: int, engine: str = "batch") -> Callable[[], list]:
        # As simulate_batch runs a large group: in blocks of block_size.
        scenes = [bench_scene(s, discs, cfg.batch_steps) for s in range(n)]
        size = block_size(scenes[0])
        loops = [prepare(scenes[i : i + size]) for i in range(0, n, size)]
        step = advance if engine == "batch" else reference_advance
        return lambda: [step(loop) for loop in loops]

    # The batch engine and the floor at each floor_n are timed in turn, run for run: their ratio is the
    # target, and a machine whose speed drifts moves both alike. Rows run in increasing N, so the peak
    # RSS column is the high-water mark of the rows so far.
    floors: dict[int, float] = {}

    def batch_row(n: int, discs: int, engine: str = "batch") -> None:
        run = batch_run(n, discs, engine)
        if engine == "batch" and discs == cfg.discs and n in cfg.floor_n:
            floor = floor_run([bench_scene(s, cfg.discs, cfg.batch_steps) for s in range(n)])
            times = [(best_cpu_seconds(run), best_cpu_seconds(floor)) for _ in range(cfg.repeat)]
            seconds, floors[n] = min(t[0] for t in times), min(t[1] for t in times)
        else:
            seconds = best_cpu_seconds(run, cfg.repeat)
        rows.append(_row(engine, n, 4 + discs, n * cfg.batch_steps / seconds, control_rate))
        traced.append(traced_peak_mb(run))

    for n in sorted(set(cfg.batch_n) | set(cfg.floor_n)):
        batch_row(n, cfg.discs)
    for discs in cfg.obstacle_discs:
        if discs != cfg.discs:
            batch_row(cfg.obstacle_n, discs)
    for n in cfg.reference_n:
        batch_row(n, cfg.discs, "batch-numpy")
    for n in cfg.floor_n:
        rows.append(_row("compiled", n, n_obs, n * cfg.batch_steps / floors[n], control_rate))
        traced.append(None)
    runs = scene_runs(cfg.run_horizon, cfg.repeat)
    machine = {**machine_info(), "repeat": cfg.repeat}
    return {"machine": machine, "rows": rows, "runs": runs, "notes": {"traced_peak_mb": traced, "skipped": skipped}}


__all__ = [
    "FULL",
    "QUICK",
    "ROW_ENGINES",
    "ROW_KEYS",
    "RUN_KEYS",
    "BenchConfig",
    "machine_info",
    "run_bench",
    "scene_runs",
]
