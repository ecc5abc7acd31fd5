"""The package's folders are its layers: imports only go down, and there are no cycles."""

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[2] / "tsm_analysis"

#: Each top-level part of the package and its layer; a module may import only its own or lower layers.
LAYERS = {
    "core": 0,
    "theory": 0,
    "kernels": 1,  # the compiled form of core's per-step arithmetic
    "scenario": 1,
    "results": 2,
    "blocks": 3,
    "engines": 4,
    "plotting": 5,
    "studies": 6,
    "verification": 7,  # the theorem checks: engines, theory and the theory studies
    "paper": 7,
    "bench": 8,
    "cli": 9,
    "__main__": 10,
}
#: What may sit at the package root besides its __init__.
ROOT_MODULES = {"__main__", "cli", "theory"}


def module_names() -> dict[str, Path]:
    out = {}
    for f in PACKAGE.rglob("*.py"):
        parts = f.relative_to(PACKAGE.parent).with_suffix("").parts
        out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = f
    return out


def import_edges() -> dict[str, set[str]]:
    # Every import, at module or function level, resolved to a module of the package.
    mods = module_names()

    def resolve(name: str) -> str | None:
        while name and name not in mods:
            name = name.rpartition(".")[0]
        return name or None

    edges: dict[str, set[str]] = {m: set() for m in mods}
    for m, f in mods.items():
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module:
                targets = [node.module] + [f"{node.module}.{a.name}" for a in node.names]
            else:
                continue
            for t in targets:
                r = resolve(t) if t.startswith("tsm_analysis") else None
                if r and r != m and not m.startswith(r + ".") and not (mods[r].name == "__init__.py" and r in m):
                    edges[m].add(r)
    return edges


def registry_edges() -> dict[str, set[str]]:
    """The modules the study registry imports by name (``importlib``), which ``ast`` does not see as imports."""
    from tsm_analysis.studies.registry import BUILTIN

    return {"tsm_analysis.studies.registry": set(BUILTIN.values())}


def layer(module: str) -> int:
    part = module.split(".")[1] if "." in module else "__main__"
    return LAYERS[part]


def test_the_root_holds_only_the_entry_points():
    root = {f.stem for f in PACKAGE.glob("*.py")} - {"__init__"}
    assert root <= ROOT_MODULES
    folders = {d.name for d in PACKAGE.iterdir() if d.is_dir() and (d / "__init__.py").exists()}
    assert folders <= set(LAYERS)


def test_imports_only_go_to_the_same_or_a_lower_layer():
    upward = [
        (m, d) for m, targets in import_edges().items() if m != "tsm_analysis" for d in targets if layer(d) > layer(m)
    ]
    assert not upward


def test_the_registry_names_modules_that_exist_and_only_studies_are_looked_up_upward():
    # The registry imports a study module when its study is first asked for; a
    # module of a higher layer may be named there only as a study (a STUDY and
    # nothing else is taken from it), never imported at module level.
    mods = module_names()
    for m, targets in registry_edges().items():
        for d in targets:
            assert d in mods, f"{m} names {d}, which is not a module"
            assert "STUDY" in mods[d].read_text(), f"{d} defines no STUDY"


def test_there_are_no_import_cycles():
    edges = import_edges()
    for m, targets in registry_edges().items():  # the imports by name count too
        edges[m] |= targets
    state: dict[str, int] = {}
    cycles = []

    def visit(m: str, stack: list[str]) -> None:
        state[m] = 1
        for d in edges[m]:
            if state.get(d) == 1:
                cycles.append(stack[stack.index(d) :] + [d])
            elif d not in state:
                visit(d, stack + [d])
        state[m] = 2

    for m in edges:
        if m not in state:
            visit(m, [m])
    assert not cycles
