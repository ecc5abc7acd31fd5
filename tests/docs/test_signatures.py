"""No public function takes more than ten parameters: arguments that travel together are one object.

Every module of the package is walked (but ``tsm_analysis.__main__``, the command line's entry). Each
public function, and each public method of a public class, defined in that module is held to
:data:`LIMIT` parameters, not counting ``self``, ``cls``, ``*args`` and ``**kwargs``; a class's
``__init__``, ``__new__`` and ``__call__`` count as public, being how it is called. *Public* is the
module's ``__all__`` when it has one, else every name without a leading underscore.

Records are exempt: the ``__init__`` of a dataclass and the ``__new__`` of a NamedTuple take one
argument per field (``ControllerSpec``, ``RobotTrace``, ``ControlOutput``), named data rather than an
argument list to group. Their other methods are not.
"""

import dataclasses
import importlib
import inspect
import pkgutil

import tsm_analysis

#: The most parameters a public function may take.
LIMIT = 10
#: Packages of the optional extras; modules that need them are skipped when they are absent.
OPTIONAL = {"numba", "dask", "distributed"}
#: How a class is called: counted as public methods although their names start with an underscore.
CALLS = ("__init__", "__new__", "__call__")


def _is_record(cls: type) -> bool:
    return dataclasses.is_dataclass(cls) or (issubclass(cls, tuple) and hasattr(cls, "_fields"))


def _public_names(module) -> list[str]:
    names = getattr(module, "__all__", None)
    return list(names) if names is not None else [n for n in vars(module) if not n.startswith("_")]


def _methods(cls: type):
    for name, attr in vars(cls).items():
        if isinstance(attr, (staticmethod, classmethod)):
            attr = attr.__func__
        if not inspect.isfunction(attr) or (name.startswith("_") and name not in CALLS):
            continue
        if name in ("__init__", "__new__") and _is_record(cls):
            continue  # a record's fields: named data, not an argument list
        yield name, attr


def public_callables():
    """Yield ``(dotted name, function)`` for every public function and method of the package."""
    for info in pkgutil.walk_packages(tsm_analysis.__path__, "tsm_analysis."):
        if info.name == "tsm_analysis.__main__":
            continue
        try:
            module = importlib.import_module(info.name)
        except ModuleNotFoundError as exc:
            if exc.name in OPTIONAL:  # a module of an optional extra (bench: numba)
                continue
            raise
        for name in _public_names(module):
            obj = getattr(module, name, None)
            if getattr(obj, "__module__", None) != module.__name__:
                continue  # imported here, held where it is defined
            if inspect.isfunction(obj):
                yield f"{module.__name__}.{name}", obj
            elif inspect.isclass(obj):
                for meth_name, meth in _methods(obj):
                    yield f"{module.__name__}.{name}.{meth_name}", meth


def n_parameters(func) -> int:
    """Parameters of `func`, without ``self``, ``cls``, ``*args`` and ``**kwargs``."""
    params = inspect.signature(func).parameters.values()
    variadic = (inspect.Parameter.VAR_POSITIONAL, inspect.Parameter.VAR_KEYWORD)
    return sum(p.name not in ("self", "cls") and p.kind not in variadic for p in params)


COUNTS = {name: n_parameters(func) for name, func in public_callables()}


def test_the_walk_sees_the_public_api():
    assert len(COUNTS) > 300
    assert COUNTS["tsm_analysis.results.metrics.robot_metrics"] <= LIMIT


def test_no_public_function_takes_more_than_ten_parameters():
    over = sorted(f"{name} ({n})" for name, n in COUNTS.items() if n > LIMIT)
    assert not over, f"more than {LIMIT} parameters; group those that travel together into one object: {over}"
