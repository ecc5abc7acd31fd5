"""Writing a study's table (CSV, JSON) and figure (PNG)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from tsm_analysis.studies.study import Study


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


__all__ = ["write_outputs"]
