"""Writing a study's table (CSV, JSON) and figure (PNG), each file whole or not at all.

Each file is written by :func:`~tsm_analysis.studies.chunks.write_atomic`: a
kill or a full disk part-way through leaves the earlier file of that name (or
none), never a truncated one.
"""

from __future__ import annotations

import io
from pathlib import Path

import pandas as pd

from tsm_analysis.studies.chunks import write_atomic
from tsm_analysis.studies.study import Study


def write_table(table: pd.DataFrame, path: Path) -> Path:
    """Write a table as CSV (no index), atomically.

    Parameters
    ----------
    table : pandas.DataFrame
        The table.
    path : Path
        Destination.

    Returns
    -------
    Path
        `path`; its bytes are those of ``table.to_csv(path, index=False)``.
    """
    write_atomic(Path(path), table.to_csv(index=False).encode())
    return Path(path)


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

    Raises
    ------
    OSError
        If a file cannot be written; that file keeps its earlier contents.
    """
    out.mkdir(parents=True, exist_ok=True)
    paths = [write_table(table, out / f"{study.name}.csv"), out / f"{study.name}.json"]
    write_atomic(paths[1], table.to_json(orient="records", indent=2).encode())
    if study.figure is not None:
        import matplotlib

        matplotlib.use("Agg")
        fig = study.figure(table)
        buffer = io.BytesIO()
        fig.savefig(buffer, format="png", dpi=150, bbox_inches="tight")
        import matplotlib.pyplot as plt

        plt.close(fig)
        paths.append(out / f"{study.name}.png")
        write_atomic(paths[-1], buffer.getvalue())
    return paths


__all__ = ["write_outputs", "write_table"]
