"""Every notebook runs top to bottom, is stored without outputs, and its executed copy for the site is current."""

import json
from pathlib import Path

import nbclient
import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[2]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))
COPIES = ROOT / "docs" / "notebooks"


def test_there_are_notebooks():
    assert NOTEBOOKS


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_stored_without_outputs(path):
    nb = json.loads(path.read_text())
    assert not any(cell.get("outputs") for cell in nb["cells"] if cell["cell_type"] == "code")


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_the_sites_executed_copy_has_the_sources_cells_and_their_outputs(path):
    """docs/notebooks holds each notebook as it ran: the same cells, outputs, figures, no error."""
    copy = COPIES / path.name
    assert copy.is_file(), f"run: python docs/execute_notebooks.py {path.stem}"
    source, executed = (nbformat.read(p, as_version=4) for p in (path, copy))
    assert [(c.cell_type, c.source) for c in executed.cells] == [(c.cell_type, c.source) for c in source.cells], (
        f"{copy} is stale: python docs/execute_notebooks.py {path.stem}"
    )
    outputs = [o for c in executed.cells if c.cell_type == "code" for o in c.outputs]
    assert outputs and not [o for o in outputs if o.output_type == "error"]
    if "plt." in "".join(c.source for c in source.cells):
        assert any("image/png" in o.get("data", {}) for o in outputs), "a notebook that draws shows its figures"


def test_every_copy_has_its_source():
    assert {p.name for p in COPIES.glob("*.ipynb")} == {p.name for p in NOTEBOOKS}


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_notebook_executes(path, monkeypatch):
    monkeypatch.setenv("MPLBACKEND", "Agg")
    nb = nbformat.read(path, as_version=4)
    client = nbclient.NotebookClient(
        nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(path.parent)}}
    )
    client.execute()
    errors = [o for c in nb.cells for o in c.get("outputs", []) if o.get("output_type") == "error"]
    assert not errors
