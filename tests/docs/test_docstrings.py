"""Every public function and method has a numpydoc docstring with Parameters and Returns."""

import importlib
import inspect
import pkgutil

import pytest

import tsm_analysis

#: Packages of the optional extras; modules that need them are skipped when they are absent.
OPTIONAL = {"numba", "dask", "distributed"}


def public_callables():
    for info in pkgutil.walk_packages(tsm_analysis.__path__, "tsm_analysis."):
        if info.name.endswith("__main__"):
            continue
        try:
            module = importlib.import_module(info.name)
        except ModuleNotFoundError as exc:
            if exc.name in OPTIONAL:  # a module of an optional extra (bench: numba)
                continue
            raise
        for name, obj in vars(module).items():
            if name.startswith("_") or getattr(obj, "__module__", None) != module.__name__:
                continue
            if inspect.isfunction(obj):
                yield f"{module.__name__}.{name}", obj
            elif inspect.isclass(obj):
                for meth_name, meth in vars(obj).items():
                    if (meth_name == "__call__" or not meth_name.startswith("_")) and inspect.isfunction(meth):
                        yield f"{module.__name__}.{name}.{meth_name}", meth


CALLABLES = sorted(public_callables(), key=lambda item: item[0])


def test_there_is_a_public_api():
    assert len(CALLABLES) > 30


@pytest.mark.parametrize("name, func", CALLABLES, ids=[c[0] for c in CALLABLES])
def test_numpydoc(name, func):
    doc = inspect.getdoc(func)
    assert doc, f"{name} has no docstring"
    params = [p for p in inspect.signature(func).parameters if p not in ("self", "cls")]
    if params:
        assert "Parameters\n----------" in doc, f"{name}: no Parameters section"
        for p in params:
            assert p.lstrip("*") in doc, f"{name}: parameter {p} undocumented"
    assert "Returns\n-------" in doc or "Yields\n------" in doc, f"{name}: no Returns section"
