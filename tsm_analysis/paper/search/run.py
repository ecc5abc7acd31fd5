"""The joint search of the paper's open values: a design, per-claim optimisations, B, the alternatives.

For every example of section 7 and each potential, the plausible space
(:mod:`tsm_analysis.paper.search.space`) is searched jointly, on the batch engine.
Every setting is run at every step of the space's robustness axis and every
sentence of its example measured robustly (the smallest margin over the
steps, :mod:`tsm_analysis.paper.claims`).

1. **Design.** Saltelli's design for Sobol' indices on the example's unit
   cube: two scrambled Sobol' matrices ``A`` and ``B`` of ``n`` points each
   (one Sobol' sequence of twice the dimension, split), and ``d`` matrices
   ``AB_i`` (``A`` with column ``i`` from ``B``): ``n (d + 2)`` settings.
   ``n`` is the smallest power of two giving at least :data:`~tsm_analysis.paper.search.cases.MIN_DESIGN`
   settings (``--samples`` sets it). Assumption set A is evaluated beside it.
2. **Optimisations** (:mod:`tsm_analysis.paper.search.optimise`): for each
   claim, differential evolution of its relative margin over the whole
   space, subject to the example's scenes; and for B, of the claims held
   and then their smallest relative margin. ``restarts`` runs per target,
   restart 0 from the design's best settings for it, the others from a
   seeded Latin hypercube; a population of ``population`` for
   ``generations`` generations each.
3. **Alternatives.** B and every claim's best setting again with each
   alternative reading of the space (a robot that stops at capture).

From the rows (:mod:`tsm_analysis.paper.search.analysis`): **B** per example
and potential (among the settings that are the example, the most claims
holding robustly, then the largest smallest relative margin), each claim's
**best margin** and where, the **conflicts** (pairs of claims no setting
found holds together), the **share** of the space where each sentence holds
(over the ``2n`` points of ``A`` and ``B``, with a Wilson 95 % interval) and
first-order and total **Sobol' indices** of each sentence's margin with
bootstrap 95 % intervals (SALib's estimators on the design; a base row with
an infeasible setting anywhere in it is left out, and the count of those is
reported).

Every stage runs on the sweep runner (:func:`~tsm_analysis.studies.runner.run_chunks`):
chunks on an executor, written as they end, resumable; the design's chunks
follow the batch shapes, the optimisations' are one per potential and
restart. ``tsm-analysis sweep paper-search [--quick] [--samples N]`` runs it all.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from tsm_analysis.paper.search.analysis import (
    STAGES,
    alternative_cases,
    alternative_table,
    best_table,
    claim_table,
    conflict_table,
    share_table,
    sobol_table,
    stage_order,
)
from tsm_analysis.paper.search.cases import (
    FULL,
    MIN_DESIGN,
    QUICK,
    SEARCH_CHUNK_SIZE,
    SEARCH_SEED,
    SearchCase,
    SearchConfig,
    check_samples,
    design_cases,
    design_matrices,
    design_points,
    evaluate,
    shape_chunks,
)
from tsm_analysis.paper.search.optimise import EvolveJob, evolve, evolve_chunks, evolve_jobs
from tsm_analysis.paper.search.report import write_outcome
from tsm_analysis.studies.runner import RunOptions, run_chunks
from tsm_analysis.studies.study import Study


@dataclass
class SearchOutcome:
    """Everything a search found.

    Parameters
    ----------
    config : SearchConfig
        Its size.
    table : pandas.DataFrame
        Every evaluated setting (stages A, design, evolve, alternative).
    best : pandas.DataFrame
        Assumption set B per example and potential, beside A.
    claims : pandas.DataFrame
        Each sentence's best margin.
    conflicts : pandas.DataFrame
        Pairs of claims and whether any setting holds both.
    shares : pandas.DataFrame
        :func:`~tsm_analysis.paper.search.analysis.share_table`.
    sobol : pandas.DataFrame
        :func:`~tsm_analysis.paper.search.analysis.sobol_table`.
    alternatives : pandas.DataFrame
        :func:`~tsm_analysis.paper.search.analysis.alternative_table`.
    seconds : float
        Wall time.
    stage_seconds : dict
        Wall time of each stage (``design``, ``evolve``, ``alternatives``), s.
    """

    config: SearchConfig
    table: pd.DataFrame
    best: pd.DataFrame
    claims: pd.DataFrame
    conflicts: pd.DataFrame
    shares: pd.DataFrame
    sobol: pd.DataFrame
    alternatives: pd.DataFrame
    seconds: float = 0.0
    stage_seconds: dict[str, float] = field(default_factory=dict)

    def write(self, out: Path) -> list[Path]:
        """Write the tables (CSV), B's and each claim's scenario files and the figures.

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
    options: RunOptions | None = None,
    quick: bool = False,
) -> SearchOutcome:
    """Run the three stages and the analysis.

    Parameters
    ----------
    config : SearchConfig
        Size (:data:`~tsm_analysis.paper.search.cases.FULL`,
        :data:`~tsm_analysis.paper.search.cases.QUICK` or your own).
    options : RunOptions, optional
        Engine; ``chunk_size``, the most cases per chunk of the design and
        the alternatives (None: :data:`~tsm_analysis.paper.search.cases.SEARCH_CHUNK_SIZE`), chunks following
        the batch shapes (:func:`~tsm_analysis.paper.search.cases.shape_chunks`);
        executor; ``out``, the output folder, chunk files going under
        ``out/chunks/paper-search[-quick]/STAGE``; resume (read back finished
        chunks); progress bars. None: ``RunOptions()``, the batch engine in
        this process with progress bars, nothing kept.
    quick : bool
        Name the chunk folder for the quick size.

    Returns
    -------
    SearchOutcome
        Tables and B.
    """
    import time

    start = time.perf_counter()
    if options is None:
        options = RunOptions()
    chunk_size = SEARCH_CHUNK_SIZE if options.chunk_size is None else options.chunk_size
    out = options.out
    root = None if out is None else Path(out) / "chunks" / ("paper-search-quick" if quick else "paper-search")

    took: dict[str, float] = {}

    def stage(name: str, fn, chunks: Sequence[list]) -> pd.DataFrame:
        folder = None if root is None else root / name
        begun = time.perf_counter()
        got = run_chunks(fn, chunks, options, folder, desc=f"paper-search {name}")
        took[name] = time.perf_counter() - begun
        return pd.DataFrame([r for rows in got for r in rows])

    first = stage("design", evaluate, shape_chunks(design_cases(config), chunk_size))
    second = stage("evolve", evolve, evolve_chunks(evolve_jobs(first, config)))
    searched = pd.concat([first, second], ignore_index=True)
    third = stage("alternatives", evaluate, shape_chunks(alternative_cases(searched, config), chunk_size))
    table = pd.concat([searched, third], ignore_index=True)
    table["job"] = table["job"].fillna("")
    table["_order"] = stage_order(table["stage"])
    table = (
        table.sort_values(["example", "potential", "_order", "job", "index"], kind="stable")
        .drop(columns="_order")
        .reset_index(drop=True)
    )
    return SearchOutcome(
        config,
        table,
        best_table(table),
        claim_table(table),
        conflict_table(table),
        share_table(table),
        sobol_table(table, config.bootstrap, config.seed),
        alternative_table(table),
        time.perf_counter() - start,
        stage_seconds=took,
    )


def cases(quick: bool) -> list[SearchCase]:
    """The first stage's cases (the study's ``cases``).

    Parameters
    ----------
    quick : bool
        :data:`~tsm_analysis.paper.search.cases.QUICK` instead of :data:`~tsm_analysis.paper.search.cases.FULL`.

    Returns
    -------
    list of SearchCase
        A and the design.
    """
    return design_cases(QUICK if quick else FULL)


def run_stages(
    quick: bool = False,
    options: RunOptions | None = None,
    samples: int | None = None,
) -> SearchOutcome:
    """The study's ``run``: :func:`run_search` at the quick or full size.

    Parameters
    ----------
    quick : bool
        :data:`~tsm_analysis.paper.search.cases.QUICK` instead of :data:`~tsm_analysis.paper.search.cases.FULL`.
    options : RunOptions, optional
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
    return run_search(config, options, quick)


STUDY = Study(
    "paper-search",
    "the joint search of the paper's open values: design, per-claim optimisations, B, alternatives, "
    "Sobol' indices, shares",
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
    "EvolveJob",
    "SearchCase",
    "SearchConfig",
    "SearchOutcome",
    "cases",
    "check_samples",
    "design_cases",
    "design_matrices",
    "design_points",
    "evaluate",
    "evolve",
    "evolve_chunks",
    "evolve_jobs",
    "run_search",
    "run_stages",
]
