"""Benchmark: the python-control loop, the batch engine and a numpy loop, same scenes.

Every row times one engine stepping the same kind of scene in this process:
two robots (each the other's mobile disc), walls on a square window and
``n`` stationary discs, targets on circles, the paper potential and the
sampled ``sign`` law at ``h = 1e-3``; scenes differ by seeded perturbations
of the initial states.

``control``
    ``ct.input_output_response`` on the interconnect of
    :func:`tsm_analysis.simulate.closed_loop` (N = 1, building excluded).
``batch``
    :func:`tsm_analysis.batch.advance` on N stacked scenes, in blocks of
    :func:`~tsm_analysis.batch.block_size` as :func:`~tsm_analysis.batch.simulate_batch` runs them
    (stacking and result objects excluded), at several N and obstacle counts.
``numpy-loop``
    The same math without python-control or batching: one
    :func:`~tsm_analysis.core.tsm.tsm_controller` call per robot per step,
    scenes one after another.
``compiled``
    A numba per-step loop (:mod:`tsm_analysis.bench_compiled`) as the
    floor, only when numba is installed (the ``bench`` extra).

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

import json
import os
import platform
import resource
import time
import tracemalloc
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tsm_analysis.blocks.plant import zoh_step
from tsm_analysis.core.targets import CircleTarget
from tsm_analysis.core.tsm import tsm_controller
from tsm_analysis.scenario import ControllerSpec, DiscSpec, FieldSpec, RobotSpec, Scenario, SimulationSpec, WallSpec

ENGINES = ("control", "batch", "numpy-loop", "compiled")
ROW_KEYS = ("engine", "N", "obstacles", "scenario_steps_per_s", "ratio_to_control", "peak_rss_mb")
H = 1e-3
HALF_WIDTH = 6.0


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
    repeat : int
        Timed runs per row; the fastest counts.
    """

    control_steps: int = 300
    loop_n: int = 4
    loop_steps: int = 300
    batch_n: tuple[int, ...] = (1, 100, 1000, 10000)
    batch_steps: int = 200
    discs: int = 1
    obstacle_discs: tuple[int, ...] = (0, 4, 8, 16)
    obstacle_n: int = 1000
    repeat: int = 3


FULL = BenchConfig()
QUICK = BenchConfig(
    control_steps=20,
    loop_n=2,
    loop_steps=20,
    batch_n=(1, 10, 100),
    batch_steps=20,
    obstacle_discs=(0, 4),
    obstacle_n=10,
    repeat=1,
)


def _window() -> tuple[WallSpec, ...]:
    a = HALF_WIDTH
    return (
        WallSpec((a, 0.0), (-1.0, 0.0)),
        WallSpec((-a, 0.0), (1.0, 0.0)),
        WallSpec((0.0, a), (0.0, -1.0)),
        WallSpec((0.0, -a), (0.0, 1.0)),
    )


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
        walls=_window(),
        controller=ControllerSpec(K=1.0),
        field=FieldSpec(kind="paper", lam=0.1),
        simulation=SimulationSpec(h=H, horizon=steps * H, capture_radius=0.05),
    )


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


def _traced_peak_mb(fn: Callable[[], Any]) -> float:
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
        CPU time of ``input_output_response`` alone.
    """
    import control as ct

    from tsm_analysis.simulate import closed_loop, initial_state

    system = closed_loop(scene)
    T = np.arange(steps) * scene.simulation.h
    x0 = initial_state(scene, system)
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
        R = len(sc.robots)
        fields = [sc.direction_field_for(j) for j in range(R)]
        obstacles = [sc.obstacles_for(j) for j in range(R)]
        gains = sc.gains()
        others = [[k for k in range(R) if k != j] for j in range(R)]
        time_grid = np.arange(steps) * sc.simulation.h
        motion = [rob.target(time_grid) for rob in sc.robots]
        p = np.array([rob.position for rob in sc.robots], dtype=float)
        v = np.array([rob.velocity for rob in sc.robots], dtype=float)
        for k in range(steps):
            acc = np.empty_like(p)
            for j in range(R):
                out = tsm_controller(
                    p[j],
                    v[j],
                    motion[j].position[k],
                    motion[j].velocity[k],
                    motion[j].acceleration[k],
                    p[others[j]],
                    v[others[j]],
                    fields[j],
                    obstacles[j],
                    gains,
                )
                acc[j] = out.acceleration
            if k + 1 < steps:
                p, v = zoh_step(p, v, acc, sc.simulation.h)
        finals.append(p)
    return np.array(finals)


def _row(engine: str, n: int, obstacles: int, rate: float, control_rate: float) -> dict:
    return {
        "engine": engine,
        "N": int(n),
        "obstacles": int(obstacles),
        "scenario_steps_per_s": float(rate),
        "ratio_to_control": float(rate / control_rate),
        "peak_rss_mb": round(peak_rss_mb(), 1),
    }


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
        ``{"machine": ..., "rows": [...], "notes": {...}}``; each row has the
        keys of :data:`ROW_KEYS`; ``machine`` includes ``repeat``. ``notes`` (not written to JSON) holds the
        traced peaks and skipped rows for :func:`print_report`.
    """
    from tsm_analysis.batch import advance, block_size, prepare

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

    def batch_row(n: int, discs: int) -> None:
        # As simulate_batch runs a large group: in blocks of block_size.
        scenes = [bench_scene(s, discs, cfg.batch_steps) for s in range(n)]
        size = block_size(scenes[0])
        loops = [prepare(scenes[i : i + size]) for i in range(0, n, size)]

        def run() -> list:
            return [advance(loop) for loop in loops]

        seconds = best_cpu_seconds(run, cfg.repeat)
        rows.append(_row("batch", n, 4 + discs, n * cfg.batch_steps / seconds, control_rate))
        traced.append(_traced_peak_mb(run))

    for n in sorted(cfg.batch_n):
        batch_row(n, cfg.discs)
    for discs in cfg.obstacle_discs:
        if discs != cfg.discs:
            batch_row(cfg.obstacle_n, discs)

    try:
        from tsm_analysis.bench_compiled import compiled_rate
    except ImportError:
        skipped.append("compiled: numba is not installed (pip install 'tsm-analysis[bench]')")
    else:
        n = max(cfg.batch_n)
        scenes = [bench_scene(s, cfg.discs, cfg.batch_steps) for s in range(n)]
        rows.append(_row("compiled", n, n_obs, compiled_rate(scenes, cfg.batch_steps, cfg.repeat), control_rate))
        traced.append(None)
    machine = {**machine_info(), "repeat": cfg.repeat}
    return {"machine": machine, "rows": rows, "notes": {"traced_peak_mb": traced, "skipped": skipped}}


def write_json(report: dict[str, Any], path: Path) -> None:
    """Write ``{"machine": ..., "rows": [...]}`` to `path`.

    Parameters
    ----------
    report : dict
        From :func:`run_bench`.
    path : Path
        Destination.

    Returns
    -------
    None
        The file is written.
    """
    doc = {"machine": report["machine"], "rows": [{k: row[k] for k in ROW_KEYS} for row in report["rows"]]}
    Path(path).write_text(json.dumps(doc, indent=2) + "\n")


def format_report(report: dict[str, Any]) -> str:
    """The benchmark as a text table.

    Parameters
    ----------
    report : dict
        From :func:`run_bench`.

    Returns
    -------
    str
        Machine line, one line per row (engine, N, obstacles, rate, ratio,
        cost per scenario-step, peak RSS, traced peak), skipped rows.
    """
    m = report["machine"]
    lines = [
        f"machine: {m['cpu']}, {m['cores']} cores, {m['os']}, Python {m['python']}, numpy {m['numpy']}, "
        f"control {m['control']}; one process",
        f"{'engine':<11} {'N':>6} {'obst':>5} {'scen-steps/s':>13} {'x control':>10} {'us/scen-step':>13} "
        f"{'peak RSS MB':>12} {'traced MB':>10}",
    ]
    for row, tr in zip(report["rows"], report["notes"]["traced_peak_mb"], strict=True):
        lines.append(
            f"{row['engine']:<11} {row['N']:>6} {row['obstacles']:>5} {row['scenario_steps_per_s']:>13.4g} "
            f"{row['ratio_to_control']:>10.4g} {1e6 / row['scenario_steps_per_s']:>13.4g} "
            f"{row['peak_rss_mb']:>12.1f} {'' if tr is None else f'{tr:.1f}':>10}"
        )
    lines += [f"skipped {s}" for s in report["notes"]["skipped"]]
    return "\n".join(lines)


_ENGINE_NAMES = {
    "control": "control (python-control)",
    "numpy-loop": "numpy loop (one scene at a time)",
    "batch": "batch",
    "compiled": "compiled floor (numba, bench extra)",
}


def _find_row(rows: list[dict], engine: str, n: int | None = None, obstacles: int | None = None) -> dict | None:
    for row in rows:
        if row["engine"] == engine and n in (None, row["N"]) and obstacles in (None, row["obstacles"]):
            return row
    return None


def format_markdown(doc: dict[str, Any]) -> str:
    """The README's performance table and its summary, from a ``--json`` file.

    Parameters
    ----------
    doc : dict
        ``{"machine": ..., "rows": [...]}`` as :func:`write_json` writes it.

    Returns
    -------
    str
        The machine, a Markdown table of every row, and sentences with the
        two speed targets and the memory growth, all computed from `doc`.
    """
    m, rows = doc["machine"], doc["rows"]
    lines = [
        f"Measured on: {m['cpu']}, {m['cores']} cores, {m['os']}, Python {m['python']}, numpy {m['numpy']}, "
        f"control {m['control']}; one process, each row the best of {m.get('repeat', 1)} runs.",
        "",
        "| engine | N | obst | scenario-steps/s | x control | us / scenario-step | peak RSS MB |",
        "|---|---|---|---|---|---|---|",
    ]
    for row in rows:
        rate = row["scenario_steps_per_s"]
        lines.append(
            f"| {_ENGINE_NAMES[row['engine']]} | {row['N']:,} | {row['obstacles']} | {rate:,.0f} "
            f"| {row['ratio_to_control']:.4g} | {1e6 / rate:.3g} | {row['peak_rss_mb']:.1f} |"
        )
    control = _find_row(rows, "control")
    obstacles = control["obstacles"] if control else None
    at_1000 = _find_row(rows, "batch", 1000, obstacles)
    largest = max((r for r in rows if r["engine"] == "batch" and r["obstacles"] == obstacles), key=lambda r: r["N"])
    compiled = _find_row(rows, "compiled", largest["N"], obstacles)
    lines.append("")
    if at_1000 is not None:
        lines.append(
            f"At N = 1,000 the batch engine ran {at_1000['ratio_to_control']:.0f} times the interconnect path "
            f"(target: 1000 times) and at N = {largest['N']:,} {largest['ratio_to_control']:.0f} times."
        )
    if compiled is not None:
        slower = compiled["scenario_steps_per_s"] / largest["scenario_steps_per_s"]
        lines.append(
            f"At N = {largest['N']:,} the compiled floor was {slower:.2f} times faster than the batch engine "
            "(target: within 3 times)."
        )
    if control is not None:
        growth = [
            f"{row['peak_rss_mb'] - control['peak_rss_mb']:.0f} MB at N = {row['N']:,}"
            for row in rows
            if row["engine"] == "batch" and row["obstacles"] == obstacles and row["N"] >= 100
        ]
        lines.append(f"Peak RSS above the control row's: {', '.join(growth)}.")
    return "\n".join(lines)


def print_report(report: dict[str, Any]) -> None:
    """Print :func:`format_report`.

    Parameters
    ----------
    report : dict
        From :func:`run_bench`.

    Returns
    -------
    None
        Printed to stdout.
    """
    print(format_report(report))
