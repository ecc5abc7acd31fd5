"""The search's refinement: differential evolution from the design's best settings."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from tsm_analysis.paper.search_analysis import unit_points
from tsm_analysis.paper.search_cases import SearchCase, SearchConfig, evaluate, search_seed
from tsm_analysis.paper.space import load_space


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


def refine(chunk: list[RefineCase], engine: str = "batch") -> list[dict]:
    """Run differential evolution for each case; rows of every setting it evaluated.

    Parameters
    ----------
    chunk : list of RefineCase
        The runs.
    engine : {'batch', 'control'}
        Simulation engine.

    Returns
    -------
    list of dict
        Rows as :func:`evaluate` gives, stage ``refine``, in evaluation order.
    """
    from scipy.optimize import differential_evolution

    space = load_space()
    rows: list[dict] = []
    for job in chunk:
        params = space.of(job.example)
        free = [i for i, p in enumerate(params) if p.kind != "choice"]
        start = np.asarray(job.start)
        count = 0

        def objective(x: np.ndarray, job=job, free=free, start=start) -> np.ndarray:
            nonlocal count
            x = np.atleast_2d(x.T).T if x.ndim == 1 else x
            units = np.repeat(start[None, :], x.shape[1], axis=0)
            units[:, free] = np.clip(x.T, 0.0, 1.0)
            cases = [
                SearchCase(job.example, job.potential, "refine", count + k, tuple(map(float, u)), job.horizon)
                for k, u in enumerate(units)
            ]
            count += len(cases)
            got = evaluate(cases, engine)
            rows.extend(got)
            return np.array([-r["score"] if r["feasible"] else 10.0 for r in got])

        init = np.asarray(job.init)[:, free]
        differential_evolution(
            objective,
            bounds=[(0.0, 1.0)] * len(free),
            init=init,
            maxiter=job.generations,
            vectorized=True,
            updating="deferred",
            polish=False,
            tol=0.0,
            seed=job.seed,
        )
    return rows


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


__all__ = ["RefineCase", "refine", "refine_cases"]
