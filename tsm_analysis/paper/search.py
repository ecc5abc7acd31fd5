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

import math
from collections.abc import Sequence
from concurrent.futures import Executor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from tsm_analysis.engines import run_scenarios, simulate_batch
from tsm_analysis.paper.claims import EXAMPLES, POTENTIAL_KINDS, example_claims
from tsm_analysis.paper.scoring import claim_key, claim_margin, claims_held, score, sensitivity_value
from tsm_analysis.paper.search_analysis import (
    SEARCH_SEED,
    STAGES,
    best_rows,
    share_table,
    sobol_table,
    summary_frame,
    unit_points,
)
from tsm_analysis.paper.search_maps import map_axes
from tsm_analysis.paper.search_report import write_outcome
from tsm_analysis.paper.space import PlausibleSpace, load_space, setting_scenario, violations
from tsm_analysis.scenario import Scenario
from tsm_analysis.scenario.edit import with_settings
from tsm_analysis.studies.runner import chunked, run_chunks
from tsm_analysis.studies.study import Study

#: Fewest settings in an example's design (full mode).
MIN_DESIGN = 4096
#: Record budget of the search's batches: a whole chunk of one shape in one
#: block (about 2.6 times cheaper per scene than blocks of 93 at h = 5e-4).
SEARCH_RECORD_BUDGET = 2 * 2**30


@dataclass(frozen=True)
class SearchConfig:
    """How large a search is.

    Parameters
    ----------
    samples : int or None
        Base sample count ``n`` of the design (a power of two); None: the
        smallest with ``n (d + 2) >= MIN_DESIGN``.
    potentials : tuple of str
        Potentials searched.
    horizon : float or None
        Horizon of every run, s; None keeps the scenarios' own.
    population, generations : int
        Differential evolution's population and generations.
    map_size : tuple of int
        Grid points along a map's two axes.
    bootstrap : int
        Resamples of the Sobol' intervals.
    seed : int
        Seed of every random draw.
    """

    samples: int | None = None
    potentials: tuple[str, ...] = POTENTIAL_KINDS
    horizon: float | None = None
    population: int = 24
    generations: int = 8
    map_size: tuple[int, int] = (24, 12)
    bootstrap: int = 999
    seed: int = SEARCH_SEED

    def base_samples(self, d: int) -> int:
        """The design's ``n`` for an example of `d` parameters.

        Parameters
        ----------
        d : int
            Parameters of the example.

        Returns
        -------
        int
            A power of two.
        """
        if self.samples is not None:
            return int(self.samples)
        n = 1
        while n * (d + 2) < MIN_DESIGN:
            n *= 2
        return n


FULL = SearchConfig()
#: For tests and a first look: the paper potential, 4 base samples, 5 s runs.
QUICK = SearchConfig(samples=4, potentials=("paper",), horizon=5.0, population=5, generations=2, map_size=(3, 3))


def check_samples(samples: int) -> int:
    """Validate ``--samples``: a power of two, at least 2.

    Parameters
    ----------
    samples : int
        The base sample count.

    Returns
    -------
    int
        The same.
    """
    if isinstance(samples, bool) or not isinstance(samples, int) or samples < 2 or samples & (samples - 1):
        raise ValueError(f"samples: expected a power of two >= 2 (Sobol' points), got {samples!r}")
    return samples


@dataclass(frozen=True)
class SearchCase:
    """One setting to evaluate.

    Parameters
    ----------
    example, potential : str
        Which search.
    stage : {'A', 'design', 'refine', 'map'}
        Where it comes from.
    index : int
        Its index in the stage (design: row of the stacked ``A; B; AB_1 ... AB_d``).
    unit : tuple of float
        Its point on the example's unit cube.
    horizon : float or None
        Horizon override, s.
    label : tuple
        Map coordinates ``(map name, x, y)``; empty otherwise.
    """

    example: str
    potential: str
    stage: str
    index: int
    unit: tuple[float, ...]
    horizon: float | None = None
    label: tuple = ()


def case_scenario(case: SearchCase, space: PlausibleSpace) -> tuple[dict[str, Any], Scenario | None, list[str]]:
    """The setting, scene and broken constraints of a case.

    Parameters
    ----------
    case : SearchCase
        The case.
    space : PlausibleSpace
        The space.

    Returns
    -------
    setting : dict
        Name -> value.
    scenario : Scenario or None
        The scene (None if it has none or breaks a constraint).
    broken : list of str
        The constraints broken (``['scene']`` if there is no scene).
    """
    setting = space.from_unit(case.example, case.unit)
    sc = setting_scenario(case.example, case.potential, setting)
    broken = violations(space, case.example, sc)
    if broken:
        return setting, None, broken
    if case.horizon is not None:
        sc = with_settings(sc, horizon=float(case.horizon))
    return setting, sc, []


def measure(case: SearchCase, setting: dict[str, Any], result) -> dict[str, Any]:
    """A table row: the case, its setting, and every claim's value, verdict and margin.

    Parameters
    ----------
    case : SearchCase
        The case.
    setting : dict
        Its setting.
    result : SimulationResult
        Its run.

    Returns
    -------
    dict
        ``score``, ``held`` and per claim ``KEY: value``, ``KEY: holds``,
        ``KEY: margin``, ``KEY: x`` (the sensitivity value).
    """
    rows = example_claims(case.example, result, case.potential, "search")
    collided = any(result.metrics[n]["status"] == "collision" for n in result.scenario.robot_names)
    margins = [claim_margin(r, collided) for r in rows]
    out = _base(case, setting, feasible=True, broken="")
    out["score"] = score(rows, margins)
    out["held"] = claims_held(rows)
    out["collided"] = collided
    horizon = result.scenario.simulation.horizon
    for r, m in zip(rows, margins, strict=True):
        key = claim_key(r)
        out[f"{key}: value"] = math.nan if r.value is None else float(r.value)
        out[f"{key}: holds"] = r.holds
        out[f"{key}: margin"] = float(m)
        out[f"{key}: x"] = sensitivity_value(r, horizon)
    return out


def _base(case: SearchCase, setting: dict[str, Any], feasible: bool, broken: str) -> dict[str, Any]:
    row = {
        "example": case.example,
        "potential": case.potential,
        "stage": case.stage,
        "index": case.index,
        "feasible": feasible,
        "broken": broken,
        "map": case.label[0] if case.label else "",
        "map_x": case.label[1] if case.label else math.nan,
        "map_y": case.label[2] if case.label else math.nan,
    }
    row.update({f"p:{k}": v for k, v in setting.items()})
    row["unit"] = " ".join(f"{u:.17g}" for u in case.unit)
    return row


def evaluate(chunk: list[SearchCase], engine: str = "batch") -> list[dict]:
    """Rows for a chunk of cases (the runner's ``evaluate``).

    Parameters
    ----------
    chunk : list of SearchCase
        The cases.
    engine : {'batch', 'control'}
        Simulation engine.

    Returns
    -------
    list of dict
        One row per case, in order; infeasible cases have ``feasible = False``
        and the constraints they break.
    """
    space = load_space()
    built = [case_scenario(c, space) for c in chunk]
    runnable = [i for i, (_, sc, _) in enumerate(built) if sc is not None]
    scenes = [built[i][1] for i in runnable]
    runs = simulate_batch(scenes, SEARCH_RECORD_BUDGET) if engine == "batch" else run_scenarios(scenes, engine)
    results = dict(zip(runnable, runs, strict=True))
    rows = []
    for i, (case, (setting, _, broken)) in enumerate(zip(chunk, built, strict=True)):
        if i in results:
            rows.append(measure(case, setting, results[i]))
        else:
            rows.append(_base(case, setting, feasible=False, broken=" ".join(broken)))
    return rows


def design_matrices(d: int, n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Saltelli's ``A`` and ``B``: one scrambled Sobol' sequence of dimension ``2d``, split.

    Parameters
    ----------
    d : int
        Parameters.
    n : int
        Points (a power of two).
    seed : int
        Scrambling seed.

    Returns
    -------
    A, B : ndarray
        ``(n, d)`` each.
    """
    from scipy.stats import qmc

    base = qmc.Sobol(2 * d, scramble=True, seed=np.random.default_rng(seed)).random(n)
    return base[:, :d], base[:, d:]


def design_points(d: int, n: int, seed: int) -> np.ndarray:
    """The stacked design ``A; B; AB_1; ...; AB_d``.

    Parameters
    ----------
    d, n, seed
        As :func:`design_matrices`.

    Returns
    -------
    ndarray
        ``(n (d + 2), d)``.
    """
    A, B = design_matrices(d, n, seed)
    blocks = [A, B]
    for i in range(d):
        AB = A.copy()
        AB[:, i] = B[:, i]
        blocks.append(AB)
    return np.vstack(blocks)


def _seed(config: SearchConfig, example: str, potential: str) -> int:
    return config.seed * 100 + EXAMPLES.index(example) * 10 + POTENTIAL_KINDS.index(potential)


def _shape_order(space: PlausibleSpace, case: SearchCase) -> tuple:
    # Cases of one batch shape (step, feed-forward) next to each other, so chunks batch well.
    s = space.from_unit(case.example, case.unit)
    return (case.example, case.potential, s["h"], str(s["feedforward"]), case.stage, case.index)


def design_cases(config: SearchConfig, space: PlausibleSpace | None = None) -> list[SearchCase]:
    """Assumption set A and the design of every example and potential, in batch-shape order.

    Parameters
    ----------
    config : SearchConfig
        The search's size.
    space : PlausibleSpace, optional
        Default: the built-in space.

    Returns
    -------
    list of SearchCase
        The first stage's cases.
    """
    space = space or load_space()
    cases = []
    for ex in EXAMPLES:
        d = len(space.of(ex))
        n = config.base_samples(d)
        a = tuple(float(u) for u in space.to_unit(ex, space.assumption_a(ex)))
        for pot in config.potentials:
            cases.append(SearchCase(ex, pot, "A", 0, a, config.horizon))
            pts = design_points(d, n, _seed(config, ex, pot))
            cases += [SearchCase(ex, pot, "design", i, tuple(map(float, u)), config.horizon) for i, u in enumerate(pts)]
    return sorted(cases, key=lambda c: _shape_order(space, c))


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
                _seed(config, str(ex), str(pot)),
            )
        )
    return jobs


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
    """

    config: SearchConfig
    table: pd.DataFrame
    best: pd.DataFrame
    shares: pd.DataFrame
    sobol: pd.DataFrame
    seconds: float = 0.0
    scenes: dict[str, Scenario] = field(default_factory=dict)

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


def map_cases(best: pd.DataFrame, sobol: pd.DataFrame | None, config: SearchConfig) -> list[SearchCase]:
    """Grids about B for every example (paper potential, or the first searched).

    Parameters
    ----------
    best : pandas.DataFrame
        :func:`best_rows`.
    sobol : pandas.DataFrame or None
        The Sobol' table.
    config : SearchConfig
        Grid size.

    Returns
    -------
    list of SearchCase
        In batch-shape order; ``label`` holds ``(example, x, y)`` in the
        axes' own units (degrees of shift for phases).
    """
    space = load_space()
    pot = config.potentials[0]
    cases = []
    nx, ny = config.map_size
    for _, row in best[best["potential"] == pot].iterrows():
        ex = str(row["example"])
        names = space.names(ex)
        b = unit_points(pd.DataFrame([row]))[0]
        ax, ay = map_axes(ex, sobol, space)
        xs = np.linspace(0.0, 1.0, nx, endpoint=not ax.shift)
        ys = np.linspace(0.0, 1.0, ny)
        for j, y in enumerate(ys):
            for i, x in enumerate(xs):
                u = b.copy()
                for axis, v in ((ax, x), (ay, y)):
                    for name in axis.names:
                        k = names.index(name)
                        u[k] = (b[k] + v) % 1.0 if axis.shift else v
                setting = space.from_unit(ex, u)
                lx = 360.0 * x if ax.shift else setting[ax.names[0]]
                cases.append(
                    SearchCase(
                        ex, pot, "map", j * nx + i, tuple(map(float, u)), config.horizon, (ex, lx, setting[ay.names[0]])
                    )
                )
    return sorted(cases, key=lambda c: _shape_order(space, c))


def run_search(
    config: SearchConfig = FULL,
    engine: str = "batch",
    chunk_size: int = 256,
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
        Cases per chunk of the design and the maps.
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

    def stage(name: str, fn, chunks: Sequence[list]) -> pd.DataFrame:
        folder = None if root is None else root / name
        got = run_chunks(fn, chunks, engine, executor, folder, resume, progress, desc=f"paper-search {name}")
        return pd.DataFrame([r for rows in got for r in rows])

    first = stage("design", evaluate, chunked(design_cases(config), chunk_size))
    second = stage("refine", refine, [[job] for job in refine_cases(first, config)])
    both = pd.concat([first, second], ignore_index=True)
    sobol = sobol_table(first, config.bootstrap, config.seed)
    third = stage("maps", evaluate, chunked(map_cases(best_rows(both), sobol, config), chunk_size))
    table = pd.concat([both, third], ignore_index=True)
    table["_order"] = table["stage"].map({s: i for i, s in enumerate(STAGES)})
    table = table.sort_values(["example", "potential", "_order", "index"]).drop(columns="_order").reset_index(drop=True)
    searched = table[table["stage"] != "map"]
    return SearchOutcome(
        config,
        table,
        summary_frame(searched),
        share_table(first),
        sobol,
        time.perf_counter() - start,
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
    chunk_size: int = 256,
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
)

__all__ = [
    "FULL",
    "MIN_DESIGN",
    "QUICK",
    "SEARCH_SEED",
    "STAGES",
    "STUDY",
    "RefineCase",
    "SearchCase",
    "SearchConfig",
    "SearchOutcome",
    "case_scenario",
    "cases",
    "check_samples",
    "design_cases",
    "design_matrices",
    "design_points",
    "evaluate",
    "map_cases",
    "measure",
    "refine",
    "refine_cases",
    "run_search",
    "run_stages",
]
