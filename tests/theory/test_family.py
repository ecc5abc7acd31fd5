"""The surface and switching registries: one entry per choice, and nothing else names one."""

from __future__ import annotations

import ast
import dataclasses
import sys
from pathlib import Path

import numpy as np
import pytest

from tsm_analysis.core.sliding import SWITCHING
from tsm_analysis.engines import run_scenarios
from tsm_analysis.kernels import compiled
from tsm_analysis.scenario.edit import with_settings
from tsm_analysis.scenario.library import sliding_scenario
from tsm_analysis.theory import family

PACKAGE = Path(family.__file__).resolve().parents[1]


def _named_comparisons(names: set[str]) -> list[str]:
    # Every `x == "name"`, `x in ("a", "b")` ... where x is a variable or an attribute, in the package.
    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if not isinstance(node, ast.Compare):
                continue
            sides = [node.left, *node.comparators]
            consts = [s.value for s in sides if isinstance(s, ast.Constant)]
            consts += [e.value for s in sides if isinstance(s, ast.Tuple | ast.List | ast.Set) for e in s.elts
                       if isinstance(e, ast.Constant)]  # fmt: skip
            if set(consts) & names and any(isinstance(s, ast.Name | ast.Attribute) for s in sides):
                found.append(f"{path.relative_to(PACKAGE.parent)}:{node.lineno}: {ast.unparse(node)}")
    return found


def test_no_module_branches_on_a_surface_or_switching_name():
    """A choice's behaviour is read from its entry; a comparison with its name is an if-chain the registry replaces."""
    names = set(family.SURFACE_FAMILY) | set(SWITCHING)
    names -= {"tsm"}  # also a control method's name (scenario.spec.METHODS), compared as one
    assert _named_comparisons(names) == []


def test_the_scanner_finds_a_planted_branch(tmp_path, monkeypatch):
    planted = tmp_path / "tsm_analysis"
    planted.mkdir()
    (planted / "planted.py").write_text('def f(c):\n    return c.surface == "ntsm"\n')
    monkeypatch.setattr(sys.modules[__name__], "PACKAGE", planted)
    assert _named_comparisons({"ntsm"}) == ["tsm_analysis/planted.py:2: c.surface == 'ntsm'"]


def test_every_entry_has_its_own_branch_of_the_compiled_step():
    codes = [e.code for e in family.SURFACE_FAMILY.values()]
    branches = (compiled._TSM, compiled._NTSM, compiled._FAST, compiled._LINEAR, compiled._CART)
    assert sorted(codes) == sorted(branches) and len(set(codes)) == len(codes)
    assert sorted(e.code for e in SWITCHING.values()) == list(range(len(SWITCHING)))
    assert family.SURFACES[0] == "tsm" and list(family.SURFACES) == list(family.SURFACE_FAMILY)


def test_derived_tables_follow_the_entries():
    assert family.POLAR_SURFACES == ("tsm", "ntsm", "fast-tsm", "linear")
    assert family.NEEDS_2M_GT_N == ("tsm", "ntsm", "fast-tsm", "cartesian-tsm")
    assert [n for n, e in SWITCHING.items() if e.boundary_layer] == ["sat", "tanh"]
    assert [n for n, e in SWITCHING.items() if e.integrator] == ["super-twisting"]


def test_an_unknown_surface_is_refused_by_name():
    with pytest.raises(ValueError, match=r"^surface: expected one of \('tsm', "):
        family.surface_entry("integral")
    with pytest.raises(ValueError, match="^surface: expected one of"):
        family.surface_entry(["tsm"])


@pytest.mark.parametrize("engine", ["batch", "control"])
def test_a_new_surface_is_one_entry(monkeypatch, engine):
    """An entry under a new name (here the paper's law again) runs through validation, both engines and the
    closed forms with nothing else changed, and gives the paper's surface's run bit for bit."""
    copy = dataclasses.replace(family.SURFACE_FAMILY["tsm"], name="tsm-copy")
    monkeypatch.setitem(family.SURFACE_FAMILY, "tsm-copy", copy)
    paper = sliding_scenario(4.0, on_surface=False, bearing=0.4)
    new = with_settings(paper, surface="tsm-copy")
    a, b = run_scenarios([paper, new], engine)
    np.testing.assert_array_equal(a.outputs, b.outputs)
    assert a.metrics == b.metrics and a.metrics["robot1"]["status"] == "converged"
    assert family.surface_slide_time("tsm-copy", 4.0, eps=0.1) == family.surface_slide_time("tsm", 4.0, eps=0.1)
    assert family.surface_singularity_exponent("tsm-copy", 1, 3, on_surface=False) == pytest.approx(-2 / 3)
