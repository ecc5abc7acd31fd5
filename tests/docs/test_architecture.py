"""docs/architecture.md is the tree drawn: its layers are the layout test's, and every name in it exists."""

import importlib
import importlib.util
import re
from pathlib import Path

import pytest


def _layout():
    # The layout test's module, read from beside this file (test folders are not packages).
    spec = importlib.util.spec_from_file_location("_layout", Path(__file__).with_name("test_layout.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


LAYERS, PACKAGE = _layout().LAYERS, _layout().PACKAGE
DOC = Path(__file__).resolve().parents[2] / "docs" / "architecture.md"
TEXT = DOC.read_text()
#: Every dotted name of the package the page names, as written between backticks.
NAMES = sorted(set(re.findall(r"`(tsm_analysis(?:\.[A-Za-z_][A-Za-z0-9_]*)*)`", TEXT)))


def doc_layers() -> dict[str, int]:
    # The layer table: "| 3 | `tsm_analysis.blocks` | ..." -> {"blocks": 3}.
    out = {}
    for line in TEXT.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) >= 2 and cells[0].isdigit():
            for name in re.findall(r"`tsm_analysis\.([A-Za-z_]+)`", cells[1]):
                out[name] = int(cells[0])
    return out


def test_the_layer_table_is_the_layout_tests():
    assert doc_layers() == LAYERS


def test_every_package_is_named():
    inner = {f.parent for f in PACKAGE.rglob("__init__.py")} - {PACKAGE}
    packages = {".".join(("tsm_analysis", *d.relative_to(PACKAGE).parts)) for d in inner}
    missing = sorted(p for p in packages if f"`{p}`" not in TEXT)
    assert not missing, f"docs/architecture.md does not name {missing}"


def test_the_architecture_page_is_in_the_sites_toctree():
    index = (DOC.parent / "index.md").read_text()
    assert re.search(r"^architecture$", index, re.M)


def _is_module(name: str) -> bool:
    try:
        return importlib.util.find_spec(name) is not None
    except ModuleNotFoundError:  # a parent is a module, not a package: this is an attribute
        return False


@pytest.mark.parametrize("name", NAMES)
def test_every_name_the_page_gives_exists(name):
    # A module (found, not run: tsm_analysis.__main__ is the CLI), or an attribute of one.
    parts = name.split(".")
    k = len(parts)
    while k and not _is_module(".".join(parts[:k])):
        k -= 1
    assert k, f"{name} is not a module of the package"
    obj = importlib.import_module(".".join(parts[:k])) if k < len(parts) else None
    for attr in parts[k:]:
        assert hasattr(obj, attr), f"{name}: {'.'.join(parts[:k])} has no {attr}"
        obj = getattr(obj, attr)
