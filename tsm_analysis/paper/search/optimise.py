"""The search's optimisations: per claim its best margin, per example B, by differential evolution.

For every example and potential, one *target* per claim (maximise its
relative margin, :func:`~tsm_analysis.paper.search.scoring.claim_objective`) and
one for B (the most claims holding, then their smallest relative margin,
:func:`~tsm_analysis.paper.search.scoring.b_objective`), each subject to the
example's scenes (a setting that is not the example scores a penalty and its
violation). Each target is optimised ``restarts`` times over the whole unit
cube (every dimension, the choices included: a choice is the cell of its
coordinate) by :func:`scipy.optimize.differential_evolution`, a population
of ``population`` for ``generations`` generations: restart 0 starts from the
design's best settings for that target, the others from a seeded Latin
hypercube. Every setting is evaluated at every step of the space, so a
margin is already robust.

The runs of a chunk go in lockstep (:class:`Lockstep`, one thread each): a
generation of every run is evaluated as one chunk, so runs of one batch
shape are advanced together; a result does not depend on what it is batched with.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pandas as pd

from tsm_analysis.paper.claims import EXAMPLES, POTENTIAL_KINDS, sentences
from tsm_analysis.paper.search.cases import SearchCase, SearchConfig, evaluate, search_seed
from tsm_analysis.paper.search.scoring import b_objective, claim_objective
from tsm_analysis.paper.search.space import load_space

#: The target of B's optimisation (the others are claim keys).
B_TARGET = "B"


@dataclass(frozen=True)
class EvolveJob:
    """One differential-evolution run.

    Parameters
    ----------
    example, potential : str
        Which search.
    target : str
        A claim's key, or :data:`~tsm_analysis.paper.search.optimise.B_TARGET`.
    restart : int
        Which of the target's runs.
    init : tuple of tuple of float
        Initial population: unit points.
    generations : int
        Generations.
    horizon : float or None
        Horizon override.
    seed : int
        Evolution seed.
    """

    example: str
    potential: str
    target: str
    restart: int
    init: tuple[tuple[float, ...], ...]
    generations: int
    horizon: float | None
    seed: int

    @property
    def name(self) -> str:
        """``TARGET/RESTART``, the ``job`` of its rows."""
        return f"{self.target}/{self.restart}"


def objective_of(row: dict, example: str, target: str) -> float:
    """What a target minimises at a row.

    Parameters
    ----------
    row : dict
        A search row.
    example : str
        Its example.
    target : str
        A claim key or :data:`B_TARGET`.

    Returns
    -------
    float
        :func:`~tsm_analysis.paper.search.scoring.b_objective` or
        :func:`~tsm_analysis.paper.search.scoring.claim_objective`.
    """
    return b_objective(row, example) if target == B_TARGET else claim_objective(row, example, target)


def minimise(
    objective: Callable[[np.ndarray], np.ndarray], init: np.ndarray, generations: int, seed: int
) -> tuple[np.ndarray, float]:
    """Differential evolution on the unit cube from a given population, vectorised.

    scipy's defaults but for: the population is `init` (no random start),
    a whole generation is one call (``vectorized``, ``updating='deferred'``),
    no polishing, and exactly `generations` generations (``tol = atol = 0``).

    Parameters
    ----------
    objective : callable
        ``objective(points) -> values``, ``(S, d)`` -> ``(S,)``.
    init : ndarray
        ``(P, d)``, ``P >= 5``.
    generations : int
        Generations, >= 0.
    seed : int
        The evolution's seed.

    Returns
    -------
    x : ndarray
        The best point found, ``(d,)``.
    fun : float
        Its value.
    """
    from scipy.optimize import differential_evolution

    init = np.asarray(init, dtype=float)
    if init.ndim != 2 or init.shape[0] < 5:
        raise ValueError(f"init: expected a population of at least 5 points, got shape {init.shape}")
    if generations < 0:
        raise ValueError(f"generations: expected >= 0, got {generations}")
    best = {"x": init[0].copy(), "f": np.inf}

    def f(x: np.ndarray) -> np.ndarray:
        points = np.atleast_2d(np.asarray(x).T)
        values = np.asarray(objective(np.clip(points, 0.0, 1.0)), dtype=float)
        k = int(np.argmin(values))
        if values[k] < best["f"]:
            best.update(x=points[k].copy(), f=float(values[k]))
        return values

    if generations > 0:
        differential_evolution(
            f,
            bounds=[(0.0, 1.0)] * init.shape[1],
            init=init,
            maxiter=generations,
            vectorized=True,
            updating="deferred",
            polish=False,
            tol=0.0,
            atol=0.0,
            seed=seed,
        )
    else:
        f(init.T)
    return best["x"], best["f"]


class Lockstep:
    """Evaluates the populations of several evolution runs together, one generation at a time.

    Each run (a thread) hands its population to :meth:`evaluate` and waits;
    when every live run has handed one in, the union is evaluated as one
    chunk, so runs whose settings share a batch shape are advanced as one
    batch. A run that ends calls :meth:`leave`.

    Parameters
    ----------
    runs : int
        Runs taking part.
    engine : str
        Simulation engine.
    evaluate_chunk : callable
        ``evaluate_chunk(cases, engine) -> rows`` (default :func:`~tsm_analysis.paper.search.cases.evaluate`).
    """

    def __init__(self, runs: int, engine: str, evaluate_chunk: Callable | None = None) -> None:
        self.engine = engine
        self.evaluate_chunk = evaluate_chunk or evaluate
        self.live = runs
        self.pending: dict[int, list[SearchCase]] = {}
        self.done: dict[int, list[dict] | BaseException] = {}
        self.cond = threading.Condition()

    def evaluate(self, run: int, cases: list[SearchCase]) -> list[dict]:
        """Hand in a run's cases; their rows once every live run has handed its in.

        Parameters
        ----------
        run : int
            The run.
        cases : list of SearchCase
            Its population.

        Returns
        -------
        list of dict
            Their rows, in order.
        """
        with self.cond:
            self.pending[run] = cases
            self._maybe_run()
            self.cond.wait_for(lambda: run in self.done)
            got = self.done.pop(run)
        if isinstance(got, BaseException):
            raise got
        return got

    def leave(self) -> None:
        """A run has ended: the others no longer wait for it.

        Returns
        -------
        None
        """
        with self.cond:
            self.live -= 1
            self._maybe_run()

    def _maybe_run(self) -> None:
        # Called with the lock held; the other runs are waiting on it.
        if not self.pending or len(self.pending) < self.live:
            return
        runs = list(self.pending)
        try:
            rows = self.evaluate_chunk([c for r in runs for c in self.pending[r]], self.engine)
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


def _evolve(job: EvolveJob, pool: Lockstep, run: int) -> list[dict]:
    # One differential-evolution run; its populations are evaluated through `pool`.
    rows: list[dict] = []

    def objective(points: np.ndarray) -> np.ndarray:
        cases = [
            SearchCase(job.example, job.potential, "evolve", len(rows) + k, tuple(map(float, u)), job.horizon, job.name)
            for k, u in enumerate(points)
        ]
        got = pool.evaluate(run, cases)
        rows.extend(got)
        return np.array([objective_of(r, job.example, job.target) for r in got])

    try:
        minimise(objective, np.asarray(job.init), job.generations, job.seed)
    finally:
        pool.leave()
    return rows


def evolve(chunk: list[EvolveJob], engine: str = "batch") -> list[dict]:
    """Run differential evolution for each job of a chunk; rows of every setting they evaluated.

    Parameters
    ----------
    chunk : list of EvolveJob
        The runs, in lockstep.
    engine : {'batch', 'control'}
        Simulation engine.

    Returns
    -------
    list of dict
        Rows as :func:`~tsm_analysis.paper.search.cases.evaluate` gives,
        stage ``evolve``, ``job`` the run's name, run by run in chunk order,
        each in evaluation order.
    """
    from concurrent.futures import ThreadPoolExecutor

    pool = Lockstep(len(chunk), engine)
    with ThreadPoolExecutor(max_workers=max(1, len(chunk))) as threads:
        futures = [threads.submit(_evolve, job, pool, i) for i, job in enumerate(chunk)]
        return [row for fut in futures for row in fut.result()]


def targets(example: str) -> list[str]:
    """The optimisation targets of an example: each claim's key, then B.

    Parameters
    ----------
    example : str
        The example.

    Returns
    -------
    list of str
        Keys and :data:`B_TARGET`.
    """
    return [s.key for s in sentences(example, "claim")] + [B_TARGET]


def job_seed(config: SearchConfig, example: str, potential: str, target: str, restart: int) -> int:
    """The seed of one run.

    Parameters
    ----------
    config : SearchConfig
        The search.
    example, potential, target : str
        Which run.
    restart : int
        Which restart.

    Returns
    -------
    int
        Distinct and fixed.
    """
    return search_seed(config, example, potential) * 1000 + targets(example).index(target) * 10 + restart


def evolve_jobs(table: pd.DataFrame, config: SearchConfig) -> list[EvolveJob]:
    """Every run: per example, potential, target and restart.

    Parameters
    ----------
    table : pandas.DataFrame
        The design stage's rows (A and the design).
    config : SearchConfig
        Population, generations, restarts.

    Returns
    -------
    list of EvolveJob
        Restart 0 starts from the design's ``population`` best settings for
        its target (smallest objective, earliest on a tie); a later restart
        from a seeded Latin hypercube of as many points.
    """
    from scipy.stats import qmc

    space = load_space()
    jobs = []
    for ex in EXAMPLES:
        d = len(space.of(ex))
        for pot in config.potentials:
            part = table[(table["example"] == ex) & (table["potential"] == pot)]
            rows = part.to_dict("records")
            for target in targets(ex):
                for restart in range(config.restarts):
                    seed = job_seed(config, ex, pot, target, restart)
                    if restart == 0:
                        order = sorted(
                            range(len(rows)),
                            key=lambda i: (
                                objective_of(rows[i], ex, target),
                                rows[i]["stage"] != "A",
                                rows[i]["index"],
                            ),
                        )
                        init = [tuple(float(x) for x in rows[i]["unit"].split()) for i in order[: config.population]]
                    else:
                        pts = qmc.LatinHypercube(d, seed=np.random.default_rng(seed)).random(config.population)
                        init = [tuple(map(float, u)) for u in pts]
                    jobs.append(
                        EvolveJob(ex, pot, target, restart, tuple(init), config.generations, config.horizon, seed)
                    )
    return jobs


def evolve_chunks(jobs: list[EvolveJob]) -> list[list[EvolveJob]]:
    """The runs' chunks: one per potential and restart, every example's targets together.

    Parameters
    ----------
    jobs : list of EvolveJob
        From :func:`evolve_jobs`.

    Returns
    -------
    list of list of EvolveJob
        Chunks of equal cost (the same targets, populations and generations),
        in restart order, then potential order.
    """
    groups: dict[tuple, list[EvolveJob]] = {}
    for job in jobs:
        groups.setdefault((job.restart, POTENTIAL_KINDS.index(job.potential)), []).append(job)
    return [groups[k] for k in sorted(groups)]


__all__ = [
    "B_TARGET",
    "EvolveJob",
    "Lockstep",
    "evolve",
    "evolve_chunks",
    "evolve_jobs",
    "job_seed",
    "minimise",
    "objective_of",
    "targets",
]
