"""Parameter studies: a registry of sweeps that ``tsm-analysis sweep`` runs.

A study is data about work, not a loop: it lists its *cases* (small,
picklable items), evaluates a *chunk* of cases into table rows, and turns all
rows into a table and a figure. Because chunks are independent, a runner can
hand them to any executor, write each chunk as it finishes and resume; and an
engine that vectorises (the batch engine) can take a whole chunk at once.

Register a study with :func:`register`; modules that define studies are
listed in :data:`STUDY_MODULES` and imported on first use.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd

from tsm_analysis.engines import ENGINES

#: Modules that register studies when imported.
STUDY_MODULES: list[str] = ["tsm_analysis.analysis", "tsm_analysis.kalman_studies", "tsm_analysis.sensitivity"]

#: Cases per chunk unless a caller says otherwise. The batch engine advances
#: a chunk's scenes of one shape together, so a chunk must hold many of each
#: shape: 256 runs the robustness and sensitivity sweeps about twice as fast
#: as 64, and the largest chunks' results (every case's signals, until
#: ``evaluate`` reduces them to rows) stay under about 1 GB.
DEFAULT_CHUNK_SIZE = 256


@dataclass(frozen=True)
class Study:
    """A parameter study.

    Parameters
    ----------
    name : str
        CLI name (``tsm-analysis sweep NAME``).
    description : str
        One line for ``--help``.
    cases : callable
        ``cases(quick: bool) -> list``: the items to evaluate (picklable).
    evaluate : callable
        ``evaluate(chunk: list, engine: str) -> list[dict]``: rows for a chunk,
        in the chunk's order; must be a module-level function (picklable).
    tabulate : callable
        ``tabulate(rows: list[dict]) -> pandas.DataFrame``: the study's table.
    figure : callable, optional
        ``figure(table) -> matplotlib.figure.Figure``.
    """

    name: str
    description: str
    cases: Callable[[bool], list]
    evaluate: Callable[[list, str], list[dict]]
    tabulate: Callable[[list[dict]], pd.DataFrame] = pd.DataFrame
    figure: Callable[[pd.DataFrame], Any] | None = None

    def run(self, quick: bool = True, engine: str = "batch") -> pd.DataFrame:
        """Run the whole study in this process, without a progress bar.

        Parameters
        ----------
        quick : bool
            Quick size.
        engine : {'batch', 'control'}
            Simulation engine.

        Returns
        -------
        pandas.DataFrame
            The study's table.
        """
        return run_study(self, quick=quick, engine=engine, progress=False)


_REGISTRY: dict[str, Study] = {}


def register(study: Study) -> Study:
    """Add a study to the registry.

    Parameters
    ----------
    study : Study
        The study; its name must be new.

    Returns
    -------
    Study
        The same study.
    """
    if study.name in _REGISTRY and _REGISTRY[study.name] is not study:
        raise ValueError(f"study.name: a study called {study.name!r} is already registered")
    _REGISTRY[study.name] = study
    return study


def studies() -> dict[str, Study]:
    """All registered studies, importing the study modules first.

    Returns
    -------
    dict
        Name -> :class:`Study`.
    """
    for mod in STUDY_MODULES:
        importlib.import_module(mod)
    return dict(sorted(_REGISTRY.items()))


def get_study(name: str) -> Study:
    """Look a study up by name.

    Parameters
    ----------
    name : str
        Study name.

    Returns
    -------
    Study
        The study.

    Raises
    ------
    ValueError
        If no study has that name.
    """
    known = studies()
    if name not in known:
        raise ValueError(f"study: unknown study {name!r}; known studies are {sorted(known)}")
    return known[name]


def chunked(items: Sequence, size: int) -> list[list]:
    """Split `items` into consecutive chunks of at most `size`.

    Parameters
    ----------
    items : sequence
        The cases.
    size : int
        Chunk size, >= 1.

    Returns
    -------
    list of list
        Chunks in input order.
    """
    if size < 1:
        raise ValueError(f"size: expected a chunk size >= 1, got {size}")
    return [list(items[i : i + size]) for i in range(0, len(items), size)]


def run_study(
    study: Study,
    quick: bool = False,
    engine: str = "batch",
    chunk_size: int = DEFAULT_CHUNK_SIZE,
    progress: bool = True,
) -> pd.DataFrame:
    """Evaluate every case of a study in this process and tabulate.

    Parameters
    ----------
    study : Study
        The study.
    quick : bool
        Use the study's quick size.
    engine : {'batch', 'control'}
        Simulation engine passed to the study's ``evaluate``.
    chunk_size : int
        Cases per chunk (:data:`DEFAULT_CHUNK_SIZE`).
    progress : bool
        Show a tqdm progress bar over chunks.

    Returns
    -------
    pandas.DataFrame
        The study's table.
    """
    from tqdm import tqdm

    if engine not in ENGINES:
        raise ValueError(f"engine: expected one of {ENGINES}, got {engine!r}")
    chunks = chunked(study.cases(quick), chunk_size)
    rows: list[dict] = []
    for chunk in tqdm(chunks, desc=study.name, disable=not progress, unit="chunk"):
        rows.extend(study.evaluate(chunk, engine))
    return study.tabulate(rows)


def write_outputs(study: Study, table: pd.DataFrame, out: Path) -> list[Path]:
    """Write a study's table as CSV and JSON and its figure as PNG.

    Parameters
    ----------
    study : Study
        The study.
    table : pandas.DataFrame
        Its table.
    out : Path
        Output folder (created).

    Returns
    -------
    list of Path
        The files written.
    """
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / f"{study.name}.csv", out / f"{study.name}.json"]
    table.to_csv(paths[0], index=False)
    table.to_json(paths[1], orient="records", indent=2)
    if study.figure is not None:
        import matplotlib

        matplotlib.use("Agg")
        fig = study.figure(table)
        paths.append(out / f"{study.name}.png")
        fig.savefig(paths[-1], dpi=150, bbox_inches="tight")
        import matplotlib.pyplot as plt

        plt.close(fig)
    return paths
