"""What the joint search evaluates: its size, its cases, the scenes they describe, the rows they give.

A :class:`SearchCase` is one setting (a point of an example's unit cube,
:mod:`tsm_analysis.paper.search.space`); :func:`evaluate` runs a chunk of them on
the batch engine, each at every step of the space's robustness axis, and
measures every sentence of its example robustly
(:func:`~tsm_analysis.paper.claims.robust_rows`: the smallest margin over
the steps). :func:`design_cases` is Saltelli's design with assumption set A
beside it. The stages are put together in :mod:`tsm_analysis.paper.search.run`.
"""

from __future__ import annotations

import copy
import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from tsm_analysis.engines import run_scenarios, simulate_batch
from tsm_analysis.paper.claims import EXAMPLES, POTENTIAL_KINDS, example_claims, robust_rows, sentences
from tsm_analysis.paper.search.scoring import held, margin_column, scene_ok, smallest_held
from tsm_analysis.paper.search.space import PlausibleSpace, load_space, setting_scenario, violations
from tsm_analysis.scenario import Scenario

#: The search's seed (design scrambling, evolution, bootstrap).
SEARCH_SEED = 2004
#: Fewest settings in an example's design (full mode).
MIN_DESIGN = 1024
#: Most cases per chunk of the search's design. Chunks follow the batch shapes
#: (:func:`shape_chunks`); each case is run at every step of the space.
SEARCH_CHUNK_SIZE = 600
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
        Each differential-evolution run's population and generations.
    restarts : int
        Differential-evolution runs per target (each claim, and B).
    bootstrap : int
        Resamples of the Sobol' intervals.
    seed : int
        Seed of every random draw.
    """

    samples: int | None = None
    potentials: tuple[str, ...] = POTENTIAL_KINDS
    horizon: float | None = None
    population: int = 12
    generations: int = 8
    restarts: int = 3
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

    def evolution_budget(self) -> int:
        """Settings one differential-evolution run evaluates: its population, then one per member a generation.

        Returns
        -------
        int
            ``population (generations + 1)``.
        """
        return self.population * (self.generations + 1)


#: The full search: both potentials, a design of at least
#: :data:`~tsm_analysis.paper.search.cases.MIN_DESIGN` settings, the scenarios' horizons, and three
#: evolutions of 12 for 8 generations per target.
FULL = SearchConfig()
#: For tests and a first look: the paper potential, 4 base samples, 5 s runs, small evolutions.
QUICK = SearchConfig(samples=4, potentials=("paper",), horizon=5.0, population=5, generations=2, restarts=1)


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
    stage : {'A', 'design', 'evolve', 'alternative'}
        Where it comes from.
    index : int
        Its index in the stage (design: row of the stacked ``A; B; AB_1 ... AB_d``).
    unit : tuple of float
        Its point on the example's unit cube.
    horizon : float or None
        Horizon override, s.
    job : str
        The optimiser run it belongs to (``TARGET/RESTART``), or what it
        re-runs (stage ``alternative``); empty otherwise.
    after_capture : str
        What a robot does after capture; empty: the paper's reading.
    """

    example: str
    potential: str
    stage: str
    index: int
    unit: tuple[float, ...]
    horizon: float | None = None
    job: str = ""
    after_capture: str = ""


def case_scenarios(case: SearchCase, space: PlausibleSpace) -> tuple[dict[str, Any], list[Scenario] | None, list[str]]:
    """The setting, its scene at every step of the space, and the constraints it breaks.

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
    scenarios : list of Scenario or None
        One per step of ``space.h_values`` (None if it has no scene or breaks a constraint).
    broken : list of str
        The constraints broken (``['scene']`` if there is no scene).
    """
    setting = space.from_unit(case.example, case.unit)
    after = case.after_capture or None
    # Validated once, at the smallest step (the largest record); the other steps are copies.
    sc = setting_scenario(case.example, case.potential, setting, min(space.h_values), after, case.horizon)
    broken = violations(space, case.example, sc)
    if broken:
        return setting, None, broken
    return setting, [at_step(sc, h) for h in space.h_values], []


def at_step(scenario: Scenario, h: float) -> Scenario:
    """A validated scene at another step, without validating it again.

    Parameters
    ----------
    scenario : Scenario
        A validated scene at a step no larger than `h` (a larger step needs
        no more memory and meets every rule the scene met).
    h : float
        The step.

    Returns
    -------
    Scenario
        The same scene with ``simulation.h = h``.
    """
    if h == scenario.simulation.h:
        return scenario
    if h < scenario.simulation.h:
        raise ValueError(f"h: expected a step of at least the validated {scenario.simulation.h}, got {h}")
    out = copy.copy(scenario)
    object.__setattr__(out, "simulation", dataclasses.replace(scenario.simulation, h=float(h)))
    return out


def _base(case: SearchCase, setting: dict[str, Any], feasible: bool, broken: str) -> dict[str, Any]:
    row = {
        "example": case.example,
        "potential": case.potential,
        "stage": case.stage,
        "index": case.index,
        "job": case.job,
        "after_capture": case.after_capture or load_space().reading("after_capture"),
        "feasible": feasible,
        "broken": broken,
    }
    row.update({f"p:{k}": v for k, v in setting.items()})
    row["unit"] = " ".join(f"{u:.17g}" for u in case.unit)
    return row


def measure(case: SearchCase, setting: dict[str, Any], runs: Sequence[list], steps: Sequence[float]) -> dict[str, Any]:
    """A table row: the case, its setting, and every sentence's robust margin, verdict and value.

    Parameters
    ----------
    case : SearchCase
        The case.
    setting : dict
        Its setting.
    runs : sequence of list of ClaimRow
        :func:`~tsm_analysis.paper.claims.example_claims` of its run at each step.
    steps : sequence of float
        The steps, in the order of `runs`.

    Returns
    -------
    dict
        Per sentence ``KEY: margin`` (the smallest over the steps), ``KEY:
        partial``, ``KEY: holds`` (its verdict), ``KEY: value`` (at the
        space's reference step), ``KEY: worst_h`` and ``KEY: margin h=H`` for
        each step; ``scene_ok``, ``held`` (claims holding), ``held_claims``
        and ``smallest`` (the smallest relative margin of those).
    """
    space = load_space()
    ref = list(steps).index(space.h_reference) if space.h_reference in steps else 0
    rows = robust_rows(runs, ref)
    out = _base(case, setting, feasible=True, broken="")
    for r, *per_h in zip(rows, *runs, strict=True):
        key = r.key
        out[margin_column(key)] = float(r.margin)
        out[f"{key}: partial"] = float(r.partial)
        out[f"{key}: holds"] = r.holds
        out[f"{key}: value"] = math.nan if r.value is None else float(r.value)
        out[f"{key}: worst_h"] = r.worst_h
        for h, x in zip(steps, per_h, strict=True):
            out[f"{key}: margin h={h:g}"] = float(x.margin)
    out["scene_ok"] = scene_ok(out, case.example)
    keys = held(out, case.example)
    out["held"] = len(keys)
    out["held_claims"] = " ".join(keys)
    out["smallest"] = smallest_held(out, case.example)
    return out


def evaluate(chunk: list[SearchCase], engine: str = "batch") -> list[dict]:
    """Rows for a chunk of cases (the runner's ``evaluate``): each case run at every step.

    Parameters
    ----------
    chunk : list of SearchCase
        The cases.
    engine : {'batch', 'control'}
        Simulation engine.

    Returns
    -------
    list of dict
        One row per case, in order (:func:`~tsm_analysis.paper.search.cases.measure`); infeasible cases have
        ``feasible = False`` and the constraints they break.
    """
    space = load_space()
    steps = space.h_values
    built = [case_scenarios(c, space) for c in chunk]
    runnable = [i for i, (_, scs, _) in enumerate(built) if scs is not None]
    scenes = [sc for i in runnable for sc in built[i][1]]
    slots = [(i, j) for i in runnable for j in range(len(steps))]

    def rows_of(k: int, result) -> list:
        i, _ = slots[k]
        return example_claims(chunk[i].example, result, chunk[i].potential, "search")

    if engine == "batch":
        # Each run measured as it is made, so a chunk holds its record and one run's signals.
        measured = simulate_batch(scenes, SEARCH_RECORD_BUDGET, reduce=rows_of)
    else:
        measured = [rows_of(k, run_scenarios([sc], engine)[0]) for k, sc in enumerate(scenes)]
    per_case: dict[int, list] = {}
    for (i, _), rows in zip(slots, measured, strict=True):
        per_case.setdefault(i, []).append(rows)
    return [
        measure(case, setting, per_case[i], steps)
        if i in per_case
        else _base(case, setting, feasible=False, broken=" ".join(broken))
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
    """The seed of one example and potential's design.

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


def batch_shape(space: PlausibleSpace, example: str, potential: str, unit: Sequence[float]) -> tuple[str, str]:
    """What of a setting sets the batch engine's shape (its step aside): potential, feed-forward.

    The examples share the rest of :func:`~tsm_analysis.engines.batch.shape_key`
    (two robots, the window's walls, one disc), and every setting is run at
    every step, so settings of all three examples with one ``batch_shape``
    are advanced together, one batch per step.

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
        ``(potential, str(feedforward))``.
    """
    s = space.from_unit(example, unit)
    return (potential, str(s["feedforward"]))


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
        In batch-shape order (:func:`design_cases`).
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


def sentence_keys(example: str, kind: str | None = None) -> list[str]:
    """The keys of an example's sentences, in the claims table's order.

    Parameters
    ----------
    example : str
        The example.
    kind : {'claim', 'scene'}, optional
        Only those of one kind.

    Returns
    -------
    list of str
        Keys.
    """
    return [s.key for s in sentences(example, kind)]


__all__ = [
    "FULL",
    "MIN_DESIGN",
    "QUICK",
    "SEARCH_CHUNK_SIZE",
    "SEARCH_RECORD_BUDGET",
    "SEARCH_SEED",
    "SearchCase",
    "SearchConfig",
    "at_step",
    "batch_shape",
    "case_scenarios",
    "check_samples",
    "design_cases",
    "design_matrices",
    "design_points",
    "evaluate",
    "measure",
    "search_seed",
    "sentence_keys",
    "shape_chunks",
]
