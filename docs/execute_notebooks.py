"""Execute every notebook under ``notebooks/`` and write its executed copy to ``docs/notebooks/``.

The site renders the executed copies (myst-nb, execution off), so a docs build needs no kernel;
the sources stay stripped of outputs. Run it after changing a notebook::

    .venv/bin/python docs/execute_notebooks.py            # every notebook
    .venv/bin/python docs/execute_notebooks.py 03_kalman   # the ones whose name starts so

``tests/docs/test_notebooks.py`` fails while a copy's code differs from its source.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import nbclient
import nbformat

ROOT = Path(__file__).resolve().parents[1]
SOURCES = ROOT / "notebooks"
COPIES = ROOT / "docs" / "notebooks"


def execute(source: Path, target: Path, timeout: int = 600) -> float:
    """Run ``source`` top to bottom in a fresh kernel and write it, with its outputs, to ``target``.

    Parameters
    ----------
    source : Path
        A stripped notebook.
    target : Path
        Where the executed copy goes.
    timeout : int
        Seconds a cell may take.

    Returns
    -------
    float
        Wall time of the execution in seconds.
    """
    # The kernel's own inline backend, not Agg, so that the copies carry the figures.
    os.environ.pop("MPLBACKEND", None)
    nb = nbformat.read(source, as_version=4)
    start = time.perf_counter()
    nbclient.NotebookClient(
        nb, timeout=timeout, kernel_name="python3", resources={"metadata": {"path": str(source.parent)}}
    ).execute()
    # Execution counts and timings change on every run; dropping them keeps a rerun's diff to real changes.
    for cell in nb.cells:
        cell.metadata.pop("execution", None)
    nbformat.write(nb, target)
    return time.perf_counter() - start


def main(prefixes: list[str]) -> None:
    """Execute the notebooks whose names start with one of ``prefixes`` (all when empty)."""
    COPIES.mkdir(exist_ok=True)
    for source in sorted(SOURCES.glob("*.ipynb")):
        if prefixes and not any(source.name.startswith(p) for p in prefixes):
            continue
        took = execute(source, COPIES / source.name)
        print(f"{source.name}: {took:.1f} s")


if __name__ == "__main__":
    main(sys.argv[1:])
