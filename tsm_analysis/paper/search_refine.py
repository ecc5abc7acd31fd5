"""The search's refinement: differential evolution from the design's best settings."""

from __future__ import annotations

import threading
from dataclasses import dataclass

import numpy as np
import pandas as pd

from tsm_analysis.paper.search_analysis import unit_points
from tsm_analysis.paper.search_cases import SearchCase, SearchConfig, batch_shape, evaluate, search_seed
from tsm_analysis.paper.space import PlausibleSpace, load_space


@dataclass(frozen=True)
class RefineCase:
    """One differential-evolution run.

    Parameters
    ----------
    example, potential : str
        Which search.
    start : tuple of float
        The best design setting's unit point (its choices are held).
    init : tuple of tuple of float
        Initial population: unit points of the best design settings.
    generations : int
        Generations.
    horizon : float or None
        Horizon override.
    seed : int
        Evolution seed.
    """

    example: str
    potential: str
    start: tuple[float, ...]
    init: tuple[tuple[float, ...], ...]
    generations: int
    horizon: float | None
    seed: int


class _Lockstep:
    """Evaluates the populations of several evolution runs together, one generation at a time.

    Each run (a thread) hands its population to :meth:`evaluate` and waits;
    when every live run has handed one in, the union is evaluated as one
    chunk, so runs whose settings share a batch shape are advanced as one
    batch. A run that ends calls :meth:`leave`.
    """

    def __init__(self, runs: int, engine: str) -> None:
        self.engine = engine
        self.live = runs
        self.pending: dict[int, list[SearchCase]] = {}
        self.done: dict[int, list[dict] | BaseException] = {}
        self.cond = threading.Condition()

    def evaluate(self, run: int, cases: list[SearchCase]) -> list[dict]:
        with self.cond:
            self.pending[run] = cases
            self._maybe_run()
            self.cond.wait_for(lambda: run in self.done)
            got = self.done.pop(run)
        if isinstance(got, BaseException):
            raise got
        return got

    def leave(self) -> None:
        with self.cond:
            self.live -= 1
            self._maybe_run()

    def _maybe_run(self) -> None:
        # Called with the lock held; the other runs are waiting on it.
        if not self.pending or len(self.pending) < self.live:
            return
        runs = list(self.pending)
        try:
            rows = evaluate([c for r in runs for c in self.pending[r]], self.engine)
        except BaseException as exc:  # every waiting run re-raises it
            self.done.update({r: exc for r in runs})
        else:
            start = 0
            for r in runs:
                n = len(self.pending[r])
                self.done[r] = rows[start : start + n]
                start += n
        self.pending.clear()
        self.cond.notify_all()


def _evolve(job: RefineCase, pool: _Lockstep, run: int) -> list[dict]:
    # One differential-evolution run; its populations are evaluated through `pool`.
    from scipy.optimize import differential_evolution

    params = load_space().of(job.example)
    free = [i for i, p in enumerate(params) if p.kind != "choice"]
    start = np.asarray(job.start)
    rows: list[dict] = []

    def objective(x: np.ndarray) -> np.ndarray:
        x = np.atleast_2d(x.T).T if x.ndim == 1 else x
        units = np.repeat(start[None, :], x.shape[1], axis=0)
        units[:, free] = np.clip(x.T, 0.0, 1.0)
        cases = [
            SearchCase(job.example, job.potential, "refine", len(rows) + k, tuple(map(float, u)), job.horizon)
            for k, u in enumerate(units)
        ]
        got = pool.evaluate(run, cases)
        rows.extend(got)
        return np.array([-r["score"] if r["feasible"] else 10.0 for r in got])

    try:
        differential_evolution(
            objective,
            bounds=[(0.0, 1.0)] * len(free),
            init=np.asarray(job.init)[:, free],
            maxiter=job.generations,
            vectorized=True,
            updating="deferred",
            polish=False,
            tol=0.0,
            seed=job.seed,
        )
    finally:
        pool.leave()
    return rows


def refine(chunk: list[RefineCase], engine: str = "batch") -> list[dict]:
    """Run differential evolution for each case; rows of every setting it evaluated.

    The runs of a chunk go in lockstep (one thread each): a generation of
    every run is evaluated as one chunk, so runs whose settings share a
    batch shape are advanced together (:func:`refine_chunks`). Each run's
    rows are those it would get alone: a result does not depend on what it
    is batched with.

    Parameters
    ----------
    chunk : list of RefineCase
        The runs.
    engine : {'batch', 'control'}
        Simulation engine.

    Returns
    -------
    list of dict
        Rows as :func:`evaluate` gives, stage ``refine``, run by run in
        chunk order, each in evaluation order.
    """
    from concurrent.futures import ThreadPoolExecutor

    pool = _Lockstep(len(chunk), engine)
    with ThreadPoolExecutor(max_workers=max(1, len(chunk))) as threads:
        futures = [threads.submit(_evolve, job, pool, i) for i, job in enumerate(chunk)]
        return [row for fut in futures for row in fut.result()]


def refine_chunks(jobs: list[RefineCase], space: PlausibleSpace | None = None) -> list[list[RefineCase]]:
    """The refinement's chunks: runs whose settings share a batch shape, together.

    Parameters
    ----------
    jobs : list of RefineCase
        From :func:`refine_cases`.
    space : PlausibleSpace, optional
        Default: the built-in space.

    Returns
    -------
    list of list of RefineCase
        One chunk per potential, step and feed-forward choice of the runs'
        starts (the choices a run holds), the costliest first (most steps
        times population), so two workers end close together.
    """
    space = space or load_space()
    groups: dict[tuple, list[RefineCase]] = {}
    for job in jobs:
        groups.setdefault(batch_shape(space, job.example, job.potential, job.start), []).append(job)
    # A generation's steps: its scenes over the key's step (the runs share the horizon).
    ordered = sorted(groups.items(), key=lambda item: sum(len(j.init) for j in item[1]) / item[0][1], reverse=True)
    return [group for _, group in ordered]


def refine_cases(table: pd.DataFrame, config: SearchConfig) -> list[RefineCase]:
    """Differential-evolution runs started from the design's best settings.

    Parameters
    ----------
    table : pandas.DataFrame
        The first stage's rows.
    config : SearchConfig
        Population and generations.

    Returns
    -------
    list of RefineCase
        One per example and potential.
    """
    jobs = []
    ok = table[table["feasible"]]
    for (ex, pot), group in ok.groupby(["example", "potential"], sort=True):
        top = group.sort_values(["score", "index"], ascending=[False, True]).head(config.population)
        units = unit_points(top)
        jobs.append(
            RefineCase(
                str(ex),
                str(pot),
                tuple(map(float, units[0])),
                tuple(tuple(map(float, u)) for u in units),
                config.generations,
                config.horizon,
                search_seed(config, str(ex), str(pot)),
            )
        )
    return jobs


__all__ = ["RefineCase", "refine", "refine_cases", "refine_chunks"]
