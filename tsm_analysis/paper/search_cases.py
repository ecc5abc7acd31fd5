"""What the joint search evaluates: its size, its cases, the scenes they describe, the rows they give.

A :class:`SearchCase` is one setting (a point of an example's unit cube,
:mod:`tsm_analysis.paper.space`); :func:`evaluate` runs a chunk of them on
the batch engine and measures every claim (:mod:`tsm_analysis.paper.scoring`).
:func:`design_cases` is Saltelli's design with assumption set A beside it,
:func:`map_cases` the grids about B. The stages are put together in
:mod:`tsm_analysis.paper.search`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from tsm_analysis.engines import run_scenarios, simulate_batch
from tsm_analysis.paper.claims import EXAMPLES, POTENTIAL_KINDS, example_claims
from tsm_analysis.paper.scoring import claim_key, claim_margin, claims_held, score, sensitivity_value
from tsm_analysis.paper.search_analysis import SEARCH_SEED, unit_points
from tsm_analysis.paper.search_maps import map_axes
from tsm_analysis.paper.space import PlausibleSpace, load_space, setting_scenario, violations
from tsm_analysis.scenario import Scenario
from tsm_analysis.scenario.edit import with_settings

#: Fewest settings in an example's design (full mode).
MIN_DESIGN = 4096
#: Most cases per chunk of the search's design and maps. Chunks follow the
#: batch shapes (:func:`shape_chunks`): the full design's runs of one shape
#: (2,048 cases, 2,051 with the three A settings) are cut in two.
SEARCH_CHUNK_SIZE = 1100
#: Record budget of the search's batches (the batch engine's own): the
#: compiled step costs the same per scene from a few dozen scenes a block,
#: and a smaller block's record is gathered faster into results (at the
#: space's smallest step, h = 5e-4, 256 MiB is a block of 44 two-robot scenes).
SEARCH_RECORD_BUDGET = 256 * 2**20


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

    def row(k: int, result) -> dict[str, Any]:
        i = runnable[k]
        return measure(chunk[i], built[i][0], result)

    if engine == "batch":
        # Each run measured as it is made, so a chunk holds its record and one run's signals.
        measured = simulate_batch(scenes, SEARCH_RECORD_BUDGET, reduce=row)
    else:
        measured = [row(k, res) for k, res in enumerate(run_scenarios(scenes, engine))]
    rows = dict(zip(runnable, measured, strict=True))
    return [
        rows[i] if i in rows else _base(case, setting, feasible=False, broken=" ".join(broken))
        for i, (case, (setting, _, broken)) in enumerate(zip(chunk, built, strict=True))
    ]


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


def search_seed(config: SearchConfig, example: str, potential: str) -> int:
    """The seed of one example and potential's design and evolution.

    Parameters
    ----------
    config : SearchConfig
        The search (its ``seed``).
    example, potential : str
        Which search.

    Returns
    -------
    int
        A distinct, fixed seed.
    """
    return config.seed * 100 + EXAMPLES.index(example) * 10 + POTENTIAL_KINDS.index(potential)


def batch_shape(space: PlausibleSpace, example: str, potential: str, unit: Sequence[float]) -> tuple[str, float, str]:
    """What of a setting sets the batch engine's shape: potential, step, feed-forward.

    The examples share the rest of :func:`~tsm_analysis.engines.batch.shape_key`
    (two robots, the window's walls, one disc), so settings of all three
    examples with one ``batch_shape`` are advanced together.

    Parameters
    ----------
    space : PlausibleSpace
        The space.
    example, potential : str
        Which search.
    unit : sequence of float
        The setting's unit point.

    Returns
    -------
    tuple
        ``(potential, h, str(feedforward))``.
    """
    s = space.from_unit(example, unit)
    return (potential, s["h"], str(s["feedforward"]))


def _shape_order(space: PlausibleSpace, case: SearchCase) -> tuple:
    # Cases of one batch shape next to each other, so chunks batch well.
    return (*batch_shape(space, case.example, case.potential, case.unit), case.example, case.stage, case.index)


def shape_chunks(cases: Sequence[SearchCase], size: int, space: PlausibleSpace | None = None) -> list[list[SearchCase]]:
    """Chunks that never mix batch shapes: each run of one shape split evenly.

    A shape here is :func:`batch_shape`, so a chunk holds cases of all three
    examples.

    Parameters
    ----------
    cases : sequence of SearchCase
        In batch-shape order (:func:`design_cases`, :func:`map_cases`).
    size : int
        Most cases per chunk, >= 1.
    space : PlausibleSpace, optional
        Default: the built-in space.

    Returns
    -------
    list of list of SearchCase
        In input order; a run of ``G`` cases of one shape is cut into
        ``ceil(G / size)`` chunks whose sizes differ by at most one, so no
        chunk carries a small remainder of a shape (a batch of few scenes
        pays a step's whole numpy overhead for them).
    """
    if size < 1:
        raise ValueError(f"size: expected a chunk size >= 1, got {size}")
    space = space or load_space()
    runs: list[list[SearchCase]] = []
    last = None
    for case in cases:
        key = batch_shape(space, case.example, case.potential, case.unit)
        if key != last:
            runs.append([])
            last = key
        runs[-1].append(case)
    chunks = []
    for run in runs:
        parts = -(-len(run) // size)
        edges = [round(k * len(run) / parts) for k in range(parts + 1)]
        chunks += [run[a:b] for a, b in zip(edges[:-1], edges[1:], strict=True)]
    return chunks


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
            pts = design_points(d, n, search_seed(config, ex, pot))
            cases += [SearchCase(ex, pot, "design", i, tuple(map(float, u)), config.horizon) for i, u in enumerate(pts)]
    return sorted(cases, key=lambda c: _shape_order(space, c))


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


__all__ = [
    "FULL",
    "MIN_DESIGN",
    "QUICK",
    "SEARCH_CHUNK_SIZE",
    "SEARCH_RECORD_BUDGET",
    "SearchCase",
    "SearchConfig",
    "batch_shape",
    "case_scenario",
    "check_samples",
    "design_cases",
    "design_matrices",
    "design_points",
    "evaluate",
    "shape_chunks",
    "map_cases",
    "measure",
    "search_seed",
]
