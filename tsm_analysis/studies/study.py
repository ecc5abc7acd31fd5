"""A parameter study, as data about work.

A study lists its *cases* (small, picklable items), evaluates a *chunk* of
cases into table rows, and turns all rows into a table and a figure. Because
chunks are independent, the runner (:mod:`tsm_analysis.studies.runner`) can
hand them to any executor, write each chunk as it finishes and resume; and an
engine that vectorises (the batch engine) can take a whole chunk at once.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import pandas as pd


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
    run : callable, optional
        For a study of several stages, each of which depends on the one
        before (a search): ``run(quick, options, samples) -> outcome``, with
        `options` a :class:`~tsm_analysis.studies.runner.RunOptions` (engine,
        chunk size, executor, output folder, resume, progress) and `samples`
        its own size or None, the outcome having a ``best`` DataFrame
        (printed) and ``write(out) -> list[Path]``. Its stages go through the
        runner's chunks like any study's cases; `cases` and `evaluate` are
        then its first stage.
    chunk_size : int, optional
        Its own cases per chunk, where the runner's default does not suit it
        (``--chunk-size`` overrides it); None: the runner's default.
    """

    name: str
    description: str
    cases: Callable[[bool], list]
    evaluate: Callable[[list, str], list[dict]]
    tabulate: Callable[[list[dict]], pd.DataFrame] = pd.DataFrame
    figure: Callable[[pd.DataFrame], Any] | None = None
    run: Callable[..., Any] | None = None
    chunk_size: int | None = None


__all__ = ["Study"]
