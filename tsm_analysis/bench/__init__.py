"""The benchmark behind ``tsm-analysis bench``: every engine timed on the same scenes.

:mod:`~tsm_analysis.bench.scenes` (the scene), :mod:`~tsm_analysis.bench.timing`
(how it is timed), :mod:`~tsm_analysis.bench.run` (the rows),
:mod:`~tsm_analysis.bench.report` (JSON and the README table) and
:mod:`~tsm_analysis.bench.compiled` (the numba floor, ``bench`` extra).
"""

from tsm_analysis.bench.report import ROW_KEYS, RUN_KEYS, format_markdown, format_report, print_report, write_json
from tsm_analysis.bench.run import FULL, QUICK, ROW_ENGINES, BenchConfig, machine_info, run_bench, scene_runs
from tsm_analysis.bench.scenes import bench_scene
from tsm_analysis.bench.timing import best_cpu_seconds, numpy_loop, peak_rss_mb, time_control

__all__ = [
    "FULL",
    "QUICK",
    "ROW_ENGINES",
    "ROW_KEYS",
    "RUN_KEYS",
    "BenchConfig",
    "bench_scene",
    "best_cpu_seconds",
    "format_markdown",
    "format_report",
    "machine_info",
    "numpy_loop",
    "peak_rss_mb",
    "print_report",
    "run_bench",
    "scene_runs",
    "time_control",
    "write_json",
]
