"""The joint search of the paper's open values: a design, a refinement, maps.

For every example of section 7 and each potential, the plausible space
(:mod:`tsm_analysis.paper.space`) is searched jointly, on the batch engine:

1. **Design.** Saltelli's design for Sobol' indices on the example's unit
   cube: two scrambled Sobol' matrices ``A`` and ``B`` of ``n`` points each
   (one Sobol' sequence of twice the dimension, split), and ``d`` matrices
   ``AB_i`` (``A`` with column ``i`` from ``B``): ``n (d + 2)`` settings.
   ``n`` is the smallest power of two giving at least :data:`MIN_DESIGN`
   settings (``--samples`` sets it). Assumption set A is evaluated beside it.
2. **Refinement.** Differential evolution (:func:`scipy.optimize.differential_evolution`,
   one vectorised call per generation, so a generation is one batch) on the
   score of :mod:`tsm_analysis.paper.scoring` over the continuous
   parameters, the discrete choices held at those of the best design
   setting, the population started at the best design settings.
   **Assumption set B** is the best setting evaluated in either stage.
3. **Maps.** Grids about B over two axes: for 7.1 a common shift of both
   targets' starting phases against the targets' speed; for 7.2 and 7.3 the
   two continuous parameters with the largest summed total Sobol' index.

From the design come, per claim, the share of the space where it holds
(over the ``2n`` points of ``A`` and ``B``, with a Wilson 95 % interval; a
setting that breaks a constraint is outside the space and not counted) and
first-order and total Sobol' indices of every claim's measured value with
bootstrap 95 % intervals (SALib's estimators on the evaluations; a base row
with an infeasible setting anywhere in it is left out, and the count of
those is reported).

Every stage runs on the sweep runner (:func:`~tsm_analysis.studies.runner.run_chunks`):
chunks on an executor, written as they end, resumable. ``tsm-analysis sweep
paper-search [--quick] [--samples N]`` runs it all.
"""

from __future__ import annotations

from collections.abc import Sequence
from concurrent.futures import Executor
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from tsm_analysis.paper.search_analysis import (
    SEARCH_SEED,
    STAGES,
    best_rows,
    share_table,
    sobol_table,
    stage_order,
    summary_frame,
)
from tsm_analysis.paper.search_cases import (
    FULL,
    MIN_DESIGN,
    QUICK,
    SEARCH_CHUNK_SIZE,
    SearchCase,
    SearchConfig,
    check_samples,
    design_cases,
    design_matrices,
    design_points,
    evaluate,
    map_cases,
    shape_chunks,
)
from tsm_analysis.paper.search_refine import RefineCase, refine, refine_cases, refine_chunks
from tsm_analysis.paper.search_report import write_outcome
from tsm_analysis.scenario import Scenario
from tsm_analysis.studies.runner import run_chunks
from tsm_analysis.studies.study import Study


@dataclass
class SearchOutcome:
    """Everything a search found.

    Parameters
    ----------
    config : SearchConfig
        Its size.
    table : pandas.DataFrame
        Every evaluated setting (stages A, design, refine, map).
    best : pandas.DataFrame
        Assumption set B per example and potential, beside A.
    shares : pandas.DataFrame
        :func:`share_table`.
    sobol : pandas.DataFrame
        :func:`sobol_table`.
    seconds : float
        Wall time.
    stage_seconds : dict
        Wall time of each stage (``design``, ``refine``, ``maps``), s.
    """

    config: SearchConfig
    table: pd.DataFrame
    best: pd.DataFrame
    shares: pd.DataFrame
    sobol: pd.DataFrame
    seconds: float = 0.0
    scenes: dict[str, Scenario] = field(default_factory=dict)
    stage_seconds: dict[str, float] = field(default_factory=dict)

    def write(self, out: Path) -> list[Path]:
        """Write the tables (CSV), B's scenario files and the figures.

        Parameters
        ----------
        out : Path
            Output folder.

        Returns
        -------
        list of Path
            The files written.
        """
        return write_outcome(self, Path(out))


def run_search(
    config: SearchConfig = FULL,
    engine: str = "batch",
    chunk_size: int = SEARCH_CHUNK_SIZE,
    executor: Executor | None = None,
    out: Path | None = None,
    resume: bool = False,
    progress: bool = True,
    quick: bool = False,
) -> SearchOutcome:
    """Run the three stages and the analysis.

    Parameters
    ----------
    config : SearchConfig
        Size (:data:`FULL`, :data:`QUICK` or your own).
    engine : {'batch', 'control'}
        Simulation engine.
    chunk_size : int
        Most cases per chunk of the design and the maps (default
        :data:`SEARCH_CHUNK_SIZE`); chunks follow the batch shapes
        (:func:`~tsm_analysis.paper.search_cases.shape_chunks`).
    executor : concurrent.futures.Executor, optional
        Where chunks run.
    out : Path, optional
        Output folder: chunk files go under ``out/chunks/paper-search[-quick]/STAGE``.
    resume : bool
        Read back finished chunks.
    progress : bool
        Progress bars.
    quick : bool
        Name the chunk folder for the quick size.

    Returns
    -------
    SearchOutcome
        Tables and B.
    """
    import time

    start = time.perf_counter()
    root = None if out is None else Path(out) / "chunks" / ("paper-search-quick" if quick else "paper-search")

    took: dict[str, float] = {}

    def stage(name: str, fn, chunks: Sequence[list]) -> pd.DataFrame:
        folder = None if root is None else root / name
        begun = time.perf_counter()
        got = run_chunks(fn, chunks, engine, executor, folder, resume, progress, desc=f"paper-search {name}")
        took[name] = time.perf_counter() - begun
        return pd.DataFrame([r for rows in got for r in rows])

    first = stage("design", evaluate, shape_chunks(design_cases(config), chunk_size))
    second = stage("refine", refine, refine_chunks(refine_cases(first, config)))
    both = pd.concat([first, second], ignore_index=True)
    sobol = sobol_table(first, config.bootstrap, config.seed)
    third = stage("maps", evaluate, shape_chunks(map_cases(best_rows(both), sobol, config), chunk_size))
    table = pd.concat([both, third], ignore_index=True)
    table["_order"] = stage_order(table["stage"])
    table = table.sort_values(["example", "potential", "_order", "index"]).drop(columns="_order").reset_index(drop=True)
    searched = table[table["stage"] != "map"]
    return SearchOutcome(
        config,
        table,
        summary_frame(searched),
        share_table(first),
        sobol,
        time.perf_counter() - start,
        stage_seconds=took,
    )


def cases(quick: bool) -> list[SearchCase]:
    """The first stage's cases (the study's ``cases``).

    Parameters
    ----------
    quick : bool
        :data:`QUICK` instead of :data:`FULL`.

    Returns
    -------
    list of SearchCase
        A and the design.
    """
    return design_cases(QUICK if quick else FULL)


def run_stages(
    quick: bool = False,
    engine: str = "batch",
    chunk_size: int = SEARCH_CHUNK_SIZE,
    executor: Executor | None = None,
    out: Path | None = None,
    resume: bool = False,
    progress: bool = True,
    samples: int | None = None,
) -> SearchOutcome:
    """The study's ``run``: :func:`run_search` at the quick or full size.

    Parameters
    ----------
    quick : bool
        :data:`QUICK` instead of :data:`FULL`.
    engine, chunk_size, executor, out, resume, progress
        As :func:`run_search`.
    samples : int, optional
        Base Sobol' samples per example (a power of two).

    Returns
    -------
    SearchOutcome
        The search.
    """
    import dataclasses

    config = QUICK if quick else FULL
    if samples is not None:
        config = dataclasses.replace(config, samples=check_samples(samples))
    return run_search(config, engine, chunk_size, executor, out, resume, progress, quick)


STUDY = Study(
    "paper-search",
    "the joint search of the paper's open values: design, refinement, maps, Sobol' indices, shares",
    cases,
    evaluate,
    run=run_stages,
    chunk_size=SEARCH_CHUNK_SIZE,
)

__all__ = [
    "FULL",
    "MIN_DESIGN",
    "QUICK",
    "SEARCH_CHUNK_SIZE",
    "SEARCH_SEED",
    "STAGES",
    "STUDY",
    "RefineCase",
    "SearchCase",
    "SearchConfig",
    "SearchOutcome",
    "cases",
    "check_samples",
    "design_cases",
    "design_matrices",
    "design_points",
    "evaluate",
    "map_cases",
    "refine",
    "refine_cases",
    "refine_chunks",
    "run_search",
    "run_stages",
]
