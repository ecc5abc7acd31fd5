"""The rules a scene must satisfy, checked when a Scenario is built.

Every failure is a :class:`~tsm_analysis.scenario.errors.ScenarioError` (a
:class:`ValueError`) whose message starts with the field
it names (``controller.K: ...``, ``robots[1].position: ...``), raised before
any simulation. The rules are registered with
:data:`tsm_analysis.scenario.spec.SCENE_RULES` when this package is imported.
"""

from __future__ import annotations

import dataclasses
import numbers
import types
import typing
import warnings
from typing import Any

import numpy as np

from tsm_analysis.core.actuator import SATURATION_KINDS
from tsm_analysis.core.disturbance import DISTURBANCE_KINDS
from tsm_analysis.core.field import FIELD_KINDS
from tsm_analysis.core.kalman import state_dim
from tsm_analysis.core.scaling import SCALING_RULES
from tsm_analysis.core.sensor import line_of_sight_blocked
from tsm_analysis.core.sliding import SWITCHING
from tsm_analysis.core.targets import CircleTarget, LineTarget, StationaryTarget, WaypointTarget
from tsm_analysis.scenario.errors import ScenarioError
from tsm_analysis.scenario.plan import initial_clearance
from tsm_analysis.scenario.spec import (
    AFTER_CAPTURE,
    ESTIMATOR_KINDS,
    FILTER_KINDS,
    HOLD_FACTOR,
    METHODS,
    MODES,
    SCENE_RULES,
    SOLVERS,
    WALL_DISTANCES,
    ControllerSpec,
    DisturbanceSpec,
    FilterSpec,
    Scenario,
    SingularExponentWarning,
)
from tsm_analysis.scenario.values import is_number, is_pair
from tsm_analysis.theory.family import SURFACE_FAMILY
from tsm_analysis.theory.surfaces import levant_gain_floor, super_twisting_gains_suffice


def describe(value: Any) -> str:
    """How a message shows a value the user gave: its repr and its type.

    Parameters
    ----------
    value : object
        The value.

    Returns
    -------
    str
        ``'1.5' (str)``, ``True (bool)``, ...
    """
    return f"{value!r} ({type(value).__name__})"


def as_toml(value: Any) -> Any:
    """A value as the scene file wrote it: tuples (how a scene stores arrays) back to lists.

    Parameters
    ----------
    value : object
        The value, possibly nested tuples.

    Returns
    -------
    object
        ``[1.0, 0.0]`` for ``(1.0, 0.0)``, nested alike; anything else unchanged.
    """
    return [as_toml(v) for v in value] if isinstance(value, tuple) else value


def _numeric_leaves(value: Any) -> bool:
    if isinstance(value, np.ndarray):
        return value.dtype.kind in "iuf"
    if isinstance(value, (tuple, list)):
        return all(_numeric_leaves(v) for v in value)
    return is_number(value)


def finite(name: str, value: Any) -> None:
    """Check that `value` holds finite numbers (a number, or nested sequences of them).

    Parameters
    ----------
    name : str
        The field, for the message.
    value : array_like
        The value.

    Returns
    -------
    None
        Raises ScenarioError otherwise.
    """
    if not _numeric_leaves(value):
        what = "a number" if not isinstance(value, (tuple, list, np.ndarray)) else "numbers"
        raise ScenarioError(f"{name}: expected {what}, got {describe(value)}")
    arr = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise ScenarioError(f"{name}: expected finite numbers, got {as_toml(value)}")


def vec2(name: str, value: Any) -> tuple[float, float]:
    """Check and convert a planar vector ``[x, y]``.

    Parameters
    ----------
    name : str
        The field, for the message.
    value : array_like
        Two finite numbers (a list, tuple or array; not bools or strings).

    Returns
    -------
    tuple of float
        ``(x, y)``.
    """
    if not is_pair(value):
        raise ScenarioError(f"{name}: expected two numbers [x, y], got {describe(value)}")
    finite(name, value)
    return float(value[0]), float(value[1])


def positive(name: str, value: Any, allow_zero: bool = False) -> None:
    """Check that `value` is a finite number > 0 (or >= 0).

    Parameters
    ----------
    name : str
        The field, for the message.
    value : float
        The value.
    allow_zero : bool
        Accept 0.

    Returns
    -------
    None
        Raises ScenarioError otherwise.
    """
    finite(name, value)
    if (value < 0) if allow_zero else (value <= 0):
        raise ScenarioError(f"{name}: expected a number {'>= 0' if allow_zero else '> 0'}, got {value!r}")


#: The targets a robot can follow, as the message names them.
TARGET_CLASSES = (StationaryTarget, CircleTarget, LineTarget, WaypointTarget)


def user_stacklevel() -> int:  # pragma: no mutate block (it counts stack frames, which mutmut's trampolines add)
    """The ``stacklevel`` that points a warning at the first caller outside this package.

    Returns
    -------
    int
        For :func:`warnings.warn` called in the function that calls this one:
        frames in ``tsm_analysis`` and in code without a file (a dataclass's
        generated ``__init__``, shown as ``<string>``, and ``dataclasses``
        itself) are skipped, so the
        warning names the user's file and line.
    """
    import dataclasses as _dataclasses
    import sys
    from pathlib import Path

    package = str(Path(__file__).resolve().parents[1])
    skipped = (package, _dataclasses.__file__)
    frame, level = sys._getframe(1), 1
    while frame is not None:
        name = frame.f_code.co_filename
        if not (name.startswith(skipped) or name.startswith("<")):
            return level
        frame, level = frame.f_back, level + 1
    return 1


#: How an annotation of a scene's dataclasses reads as a kind of :data:`FIELD_TYPES`.
#: ``tuple`` alone is a matrix: numbers, or rows of numbers.
ANNOTATION_KINDS: dict[Any, str] = {
    float: "number",
    int: "integer",
    bool: "bool",
    str: "str",
    tuple[float, float]: "pair",
    tuple[tuple[float, float], ...]: "pairs",
    tuple[float, ...]: "numbers",
    tuple: "matrix",
}


def field_kind(annotation: Any) -> Any:
    """The kind of :data:`FIELD_TYPES` a field's annotation stands for.

    Parameters
    ----------
    annotation : type or typing form
        The field's annotation, evaluated (``typing.get_type_hints``).

    Returns
    -------
    str, type or tuple
        ``'number'`` for ``float``, ``'integer'``, ``'bool'``, ``'str'``,
        ``'pair'`` for ``tuple[float, float]``, ``'pairs'``, ``'numbers'``,
        ``'matrix'`` (see :data:`ANNOTATION_KINDS`); ``'target'`` for
        ``core.targets.Target`` (the union of :data:`TARGET_CLASSES`); the class of a nested
        dataclass, ``(cls,)`` for ``tuple[cls, ...]``; with a trailing ``?``
        for ``X | None``.

    Raises
    ------
    TypeError
        For an annotation no check is known for (a field added with a new
        kind of type needs a kind here and in the checks).
    """
    args = typing.get_args(annotation)
    if isinstance(annotation, types.UnionType) or typing.get_origin(annotation) is typing.Union:
        if set(args) == set(TARGET_CLASSES):
            return "target"
        rest = [a for a in args if a is not type(None)]
        if len(rest) == 1 and len(args) == 2:
            kind = field_kind(rest[0])
            if isinstance(kind, str):
                return kind + "?"
        raise TypeError(f"no field check for the annotation {annotation!r}")
    if annotation in ANNOTATION_KINDS:
        return ANNOTATION_KINDS[annotation]
    if dataclasses.is_dataclass(annotation):
        return annotation
    if typing.get_origin(annotation) is tuple and len(args) == 2 and args[1] is Ellipsis:
        if dataclasses.is_dataclass(args[0]):
            return (args[0],)
    raise TypeError(f"no field check for the annotation {annotation!r}")


def field_types(root: type) -> dict[type, dict[str, Any]]:
    """The kind of every field of `root` and of the dataclasses its fields hold, from their annotations.

    Parameters
    ----------
    root : type
        A dataclass (:class:`~tsm_analysis.scenario.spec.Scenario`).

    Returns
    -------
    dict
        Each dataclass reached from `root` (nested, in a ``tuple[cls, ...]``,
        or a target class) -> its field names, in order, -> their kinds
        (:func:`field_kind`).
    """
    found: dict[type, dict[str, Any]] = {}
    pending = [root]
    while pending:
        cls = pending.pop(0)
        if cls in found:
            continue
        hints = typing.get_type_hints(cls)
        found[cls] = {f.name: field_kind(hints[f.name]) for f in dataclasses.fields(cls)}
        for kind in found[cls].values():
            if isinstance(kind, type):
                pending.append(kind)
            elif isinstance(kind, tuple):
                pending.append(kind[0])
            elif kind == "target":
                pending.extend(TARGET_CLASSES)
    return found


#: The type of every field of a scene's dataclasses, derived from their
#: annotations (:func:`field_types`) and checked before any rule compares
#: values: ``number``, ``integer``, ``bool``, ``str``, ``pair`` (two
#: numbers), ``pairs`` (a sequence of pairs), ``numbers`` (a sequence of
#: numbers), ``matrix`` (numbers or rows of numbers), ``target`` (one of
#: :data:`TARGET_CLASSES`); a trailing ``?`` also accepts None; a class is
#: a nested dataclass, a 1-tuple ``(cls,)`` a sequence of them.
FIELD_TYPES: dict[type, dict[str, Any]] = field_types(Scenario)


def _is_sequence(value: Any) -> bool:
    return isinstance(value, (tuple, list)) or (isinstance(value, np.ndarray) and value.ndim >= 1)


def _check_value(name: str, kind: Any, value: Any) -> None:
    if isinstance(kind, str) and kind.endswith("?"):
        if value is None:
            return
        kind = kind[:-1]
    if isinstance(kind, type):
        check_fields(name, value, kind)
    elif isinstance(kind, tuple):
        if not isinstance(value, (tuple, list)):
            raise ScenarioError(f"{name}: expected a sequence of {kind[0].__name__}, got {describe(value)}")
        for k, item in enumerate(value):
            check_fields(f"{name}[{k}]", item, kind[0])
    elif kind == "number":
        if not is_number(value):
            raise ScenarioError(f"{name}: expected a number, got {describe(value)}")
    elif kind == "integer":
        if not (isinstance(value, numbers.Integral) and not isinstance(value, (bool, np.bool_))):
            raise ScenarioError(f"{name}: expected an integer, got {describe(value)}")
    elif kind == "bool":
        if not isinstance(value, (bool, np.bool_)):
            raise ScenarioError(f"{name}: expected true or false, got {describe(value)}")
    elif kind == "str":
        if not isinstance(value, str):
            raise ScenarioError(f"{name}: expected a string, got {describe(value)}")
    elif kind == "pair":
        if not is_pair(value):
            raise ScenarioError(f"{name}: expected two numbers [x, y], got {describe(value)}")
    elif kind in ("pairs", "numbers"):
        if not _is_sequence(value):
            what = "[x, y] pairs" if kind == "pairs" else "numbers"
            raise ScenarioError(f"{name}: expected a sequence of {what}, got {describe(value)}")
        for k, item in enumerate(value):
            _check_value(f"{name}[{k}]", kind[:-1] if kind == "pairs" else "number", item)
    elif kind == "matrix":
        if not (_is_sequence(value) and _numeric_leaves(value)):
            raise ScenarioError(f"{name}: expected numbers or rows of numbers, got {describe(value)}")
    elif kind == "target":
        if not isinstance(value, TARGET_CLASSES):
            raise ScenarioError(
                f"{name}: expected a stationary, circle, line or waypoints target, got {describe(value)}"
            )
        check_fields(name, value, type(value))
    else:  # pragma: no cover - a typo in FIELD_TYPES
        raise AssertionError(f"unknown field type {kind!r}")


def check_fields(where: str, obj: Any, cls: type) -> None:
    """Check that `obj` is a `cls` and each of its fields has the type :data:`FIELD_TYPES` gives.

    Parameters
    ----------
    where : str
        The object's place in the scene (``controller``, ``robots[0]``), for
        the messages; empty for the scene itself.
    obj : object
        The object.
    cls : type
        The dataclass it must be.

    Returns
    -------
    None
        Raises ScenarioError naming the first field of the wrong type.
    """
    if not isinstance(obj, cls):
        raise ScenarioError(f"{where or 'scenario'}: expected a {cls.__name__}, got {describe(obj)}")
    for name, kind in FIELD_TYPES[cls].items():
        _check_value(f"{where}.{name}" if where else name, kind, getattr(obj, name))


def check_types(sc: Scenario) -> None:
    """Check the type of every field of a scene, before any rule compares values.

    Parameters
    ----------
    sc : Scenario
        The scene.

    Returns
    -------
    None
        Raises ScenarioError naming the first field of the wrong type
        (``controller.K: expected a number, got '1.5' (str)``).
    """
    check_fields("", sc, Scenario)


def check_wall_normals(sc: Scenario) -> None:
    """Check each wall's normal: two finite numbers, not both zero.

    The rule only checks: :class:`~tsm_analysis.scenario.spec.WallSpec`
    scales a valid normal to unit length when it is built.

    Parameters
    ----------
    sc : Scenario
        The scene.

    Returns
    -------
    None
        Raises ScenarioError for a zero or malformed normal.
    """
    for i, w in enumerate(sc.walls):
        nrm = np.asarray(vec2(f"walls[{i}].normal", w.normal))
        if float(np.hypot(*nrm)) == 0.0:
            raise ScenarioError(f"walls[{i}].normal: expected a non-zero vector, got {as_toml(w.normal)}")


def _validate_target(where: str, target: Any) -> None:
    if isinstance(target, StationaryTarget):
        vec2(f"{where}.position", target.position)
    elif isinstance(target, CircleTarget):
        vec2(f"{where}.centre", target.centre)
        positive(f"{where}.radius", target.radius, allow_zero=True)
        finite(f"{where}.omega", target.omega)
        finite(f"{where}.phase", target.phase)
    elif isinstance(target, LineTarget):
        vec2(f"{where}.start", target.start)
        vec2(f"{where}.velocity", target.velocity)
    elif isinstance(target, WaypointTarget):
        if len(target.points) < 2 or len(target.points) != len(target.times):
            raise ScenarioError(f"{where}.points: expected at least two waypoints, one time each")
        for k, pt in enumerate(target.points):
            vec2(f"{where}.points[{k}]", pt)
        finite(f"{where}.times", target.times)
        if np.any(np.diff(target.times) <= 0):
            raise ScenarioError(f"{where}.times: expected strictly increasing times, got {as_toml(target.times)}")
    else:
        raise ScenarioError(f"{where}: expected a stationary, circle, line or waypoints target, got {target!r}")


def super_twisting_rules(sc: Scenario) -> None:
    """The rules of ``controller.switching = 'super-twisting'``.

    Parameters
    ----------
    sc : Scenario
        A scene with the super-twisting law.

    Returns
    -------
    None
        Raises ScenarioError naming the field that is wrong.
    """
    c = sc.controller
    if sc.simulation.mode != "sampled":
        raise ScenarioError(
            "simulation.mode: super-twisting carries an integrator in the controller and runs in 'sampled' mode"
        )
    refusal = SURFACE_FAMILY[c.surface].no_super_twisting
    if refusal:
        raise ScenarioError(f"controller.switching: {refusal}")
    positive("controller.twisting_gain", c.twisting_gain)
    positive("controller.twisting_bound", c.twisting_bound, allow_zero=True)
    C = c.twisting_bound
    if C > 0:
        if not c.K > C:
            raise ScenarioError(f"controller.K: super-twisting needs K > twisting_bound={C} (Levant), got {c.K}")
        if not super_twisting_gains_suffice(c.K, c.twisting_gain, C):
            need = levant_gain_floor(c.K, C)
            raise ScenarioError(
                f"controller.twisting_gain: Levant's condition needs twisting_gain^2 >= 4 C (K + C) / (K - C) "
                f"= {need:.4g} (C = {C}, K = {c.K}), got {c.twisting_gain}"
            )


class DisturbanceWarning(UserWarning):
    """A disturbance that does nothing, or one the switching gain ``K`` does not dominate (``D >= K``)."""


#: Each disturbance kind's keys in ``[robots.disturbance]`` besides ``kind``: (required, optional).
DISTURBANCE_KEYS = {"none": ((), ()), "constant": (("value",), ()), "random": (("bound",), ("hold", "seed"))}


def check_disturbance_keys(where: str, table: dict) -> None:
    """The keys of a ``[robots.disturbance]`` table as its kind reads them.

    Parameters
    ----------
    where : str
        The table's name in messages (``robots[0].disturbance``).
    table : dict
        The table as the scene file wrote it.

    Returns
    -------
    None
        Raises ScenarioError for a key the kind requires and the table lacks
        (``value`` of a constant, ``bound`` of a random disturbance: a
        default would be a disturbance of zero), or a key of another kind.
    """
    kind = table.get("kind", "none")
    if kind not in DISTURBANCE_KEYS:
        return  # the kind itself is refused, by name, in validate_scenario
    required, optional = DISTURBANCE_KEYS[kind]
    missing = [key for key in required if key not in table]
    if missing:
        raise ScenarioError(f"{where}: a {kind} disturbance needs {missing}")
    for key in table:
        if key != "kind" and key not in required + optional:
            owner = [k for k, (req, opt) in DISTURBANCE_KEYS.items() if key in req + opt]
            read = f"a key of kind {owner[0]!r}" if owner else "not a disturbance key"
            raise ScenarioError(f"{where}.{key}: {read}, which kind {kind!r} does not read; remove it or set kind")


def law_rules(sc: Scenario) -> None:
    """A surface's or law's parameters given to another are errors; the ideal engine takes the sign law.

    Parameters
    ----------
    sc : Scenario
        The scene (TSM method).

    Returns
    -------
    None
        Raises ScenarioError naming the field: ``alpha`` without surface
        ``fast-tsm``, ``twisting_gain`` or ``twisting_bound`` without law
        ``super-twisting`` and ``phi`` (a boundary layer) with law ``sign``.
        The ideal engine takes ``sign``, ``sat`` and ``tanh``: with the sign
        law it slides exactly (equivalent control on the surface); with a
        boundary layer the right-hand side is smooth, so it integrates the
        law as the continuous mode does, with the same hold, contact and
        trap events and no sliding mode.
    """
    c, default = sc.controller, ControllerSpec()
    if not SURFACE_FAMILY[c.surface].uses_alpha and c.alpha != default.alpha:
        readers = " or ".join(repr(s.name) for s in SURFACE_FAMILY.values() if s.uses_alpha)
        raise ScenarioError(
            f"controller.alpha: the linear gain of surface {readers}, which surface {c.surface!r} does not read; "
            f"remove it or set controller.surface = {readers}"
        )
    if not SWITCHING[c.switching].integrator:
        for name in ("twisting_gain", "twisting_bound"):
            if getattr(c, name) != getattr(default, name):
                raise ScenarioError(
                    f"controller.{name}: a setting of switching 'super-twisting', which switching {c.switching!r} "
                    "does not read; remove it or set controller.switching = 'super-twisting'"
                )
    law = SWITCHING[c.switching]
    if not (law.boundary_layer or law.integrator) and c.phi != default.phi:
        layers = [repr(e.name) for e in SWITCHING.values() if e.boundary_layer]
        raise ScenarioError(
            f"controller.phi: the boundary layer of switching {' and '.join(layers)}, which the {c.switching} law "
            f"does not read; remove it or set controller.switching = {' or '.join(layers)}"
        )


#: The controller settings of the TSM law alone, which the other methods do not read.
TSM_SETTINGS = (
    "K", "m", "n", "switching", "phi", "allow_singular", "hold_radius", "surface", "alpha", "twisting_gain",
    "twisting_bound",
)  # fmt: skip
#: Each method's own sub-table of ``[controller]``.
METHOD_TABLES = {"pd": "pd", "khatib": "khatib", "mpc": "mpc"}


def method_rules(sc: Scenario) -> None:
    """The rules of ``controller.method``, the other methods' gains and ``[controller.filter]``.

    A setting of one method given to another is an error, not silently
    unused: ``[controller.pd]`` with ``method = 'khatib'``, or the TSM law's
    ``K`` with ``method = 'pd'``; so are the filter's gains with
    ``kind = 'none'``. The ideal engine slides the TSM law as the paper
    states it, so it takes no other method and no filter; MPC is a
    sampled-data planner.

    Parameters
    ----------
    sc : Scenario
        The scene.

    Returns
    -------
    None
        Raises ScenarioError naming the field; warns (UserWarning) for barrier
        gains with complex roots.
    """
    c, mode = sc.controller, sc.simulation.mode
    if c.method not in METHODS:
        raise ScenarioError(f"controller.method: expected one of {METHODS}, got {c.method!r}")
    default = ControllerSpec()
    for method, table in METHOD_TABLES.items():
        if method != c.method and getattr(c, table) != getattr(default, table):
            raise ScenarioError(
                f"controller.{table}: set, but controller.method is {c.method!r}; "
                f"remove [controller.{table}] or set controller.method = {method!r}"
            )
    if c.method != "tsm":
        for name in TSM_SETTINGS:
            if getattr(c, name) != getattr(default, name):
                raise ScenarioError(
                    f"controller.{name}: a setting of the TSM law, which method {c.method!r} does not use; "
                    "remove it or set controller.method = 'tsm'"
                )
        if mode == "ideal":
            raise ScenarioError(
                f"controller.method: the ideal engine slides the TSM law; method {c.method!r} runs in "
                "simulation.mode 'sampled' or 'continuous'"
            )
    if c.method == "pd":
        positive("controller.pd.kp", c.pd.kp)
        positive("controller.pd.kd", c.pd.kd)
    elif c.method == "khatib":
        for name in ("kp", "kd", "eta", "influence"):
            positive(f"controller.khatib.{name}", getattr(c.khatib, name))
    elif c.method == "mpc":
        _mpc_rules(sc)
    _filter_rules(sc)


def _mpc_rules(sc: Scenario) -> None:
    m, h = sc.controller.mpc, sc.simulation.h
    if sc.simulation.mode != "sampled":
        raise ScenarioError("controller.method: MPC is a sampled-data planner; use simulation.mode = 'sampled'")
    if m.horizon < 1:
        raise ScenarioError(f"controller.mpc.horizon: expected a number of steps >= 1, got {m.horizon}")
    positive("controller.mpc.step", m.step)
    ratio = m.step / h
    if ratio < 1.0 - 1e-9 or abs(ratio - round(ratio)) > 1e-9 * ratio:
        raise ScenarioError(
            f"controller.mpc.step: the planner re-solves every step, a whole number of samples h = {h:g}; "
            f"got {m.step:g} ({ratio:.6g} samples)"
        )
    for name in ("position_weight", "velocity_weight", "terminal_weight", "margin"):
        positive(f"controller.mpc.{name}", getattr(m, name), allow_zero=True)
    positive("controller.mpc.control_weight", m.control_weight)
    if m.max_iterations < 1:
        raise ScenarioError(f"controller.mpc.max_iterations: expected an integer >= 1, got {m.max_iterations}")


def _filter_rules(sc: Scenario) -> None:
    f = sc.controller.filter
    if f.kind not in FILTER_KINDS:
        raise ScenarioError(f"controller.filter.kind: expected one of {FILTER_KINDS}, got {f.kind!r}")
    if f.kind == "none":
        if f != FilterSpec():
            raise ScenarioError(
                "controller.filter: gains set, but controller.filter.kind is 'none'; set kind = 'cbf' or remove them"
            )
        return
    if sc.simulation.mode == "ideal":
        raise ScenarioError(
            "controller.filter.kind: the ideal engine applies the law as the paper states it, with no filter; "
            "use simulation.mode = 'sampled' or 'continuous'"
        )
    positive("controller.filter.k0", f.k0)
    positive("controller.filter.k1", f.k1)
    positive("controller.filter.slack_weight", f.slack_weight)
    if f.k1**2 < 4.0 * f.k0:
        warnings.warn(
            f"{sc.name}: controller.filter: k1^2 < 4 k0 (k0 = {f.k0:g}, k1 = {f.k1:g}): s^2 + k1 s + k0 has complex "
            "roots, and the clearance can swing through 0 while every condition holds",
            UserWarning,
            stacklevel=user_stacklevel(),
        )


def validate_scenario(sc: Scenario) -> None:
    """Check every field of a scene and how they fit together.

    Parameters
    ----------
    sc : Scenario
        The scene.

    Returns
    -------
    None
        Raises ScenarioError naming the first field that is wrong.
    """
    c, f, s = sc.controller, sc.field, sc.simulation
    if c.m < 1:
        raise ScenarioError(f"controller.m: expected an integer >= 1, got {c.m}")
    if c.n <= c.m:
        raise ScenarioError(f"controller.n: expected an integer greater than m={c.m}, got {c.n}")
    if c.surface not in SURFACE_FAMILY:
        raise ScenarioError(f"controller.surface: expected one of {tuple(SURFACE_FAMILY)}, got {c.surface!r}")
    surface = SURFACE_FAMILY[c.surface]
    if 2 * c.m <= c.n and surface.singular_reason:
        if not c.allow_singular:
            why = surface.singular_reason
            raise ScenarioError(
                f"controller.m: 2m > n is needed for {why} with surface {c.surface!r} (got m={c.m}, n={c.n}); "
                "set controller.allow_singular = true to study the singular case"
            )
        warnings.warn(
            f"{sc.name}: 2m <= n (m={c.m}, n={c.n}): u_r is singular as r -> 0",
            SingularExponentWarning,
            stacklevel=user_stacklevel(),
        )
    positive("controller.K", c.K)
    if c.switching not in SWITCHING:
        raise ScenarioError(f"controller.switching: expected one of {tuple(SWITCHING)}, got {c.switching!r}")
    if SWITCHING[c.switching].integrator:
        super_twisting_rules(sc)
    positive("controller.phi", c.phi)
    positive("controller.alpha", c.alpha)
    if c.method == "tsm":
        law_rules(sc)
    if surface.no_ideal and sc.simulation.mode == "ideal":
        raise ScenarioError(f"simulation.mode: {surface.no_ideal}")
    if c.after_capture not in AFTER_CAPTURE:
        raise ScenarioError(f"controller.after_capture: expected one of {AFTER_CAPTURE}, got {c.after_capture!r}")
    method_rules(sc)
    if f.kind not in FIELD_KINDS:
        raise ScenarioError(f"field.kind: expected one of {FIELD_KINDS}, got {f.kind!r}")
    positive("field.beta_r", f.beta_r)
    positive("field.lam", f.lam)
    if f.wall_distance not in WALL_DISTANCES:
        raise ScenarioError(f"field.wall_distance: expected one of {tuple(WALL_DISTANCES)}, got {f.wall_distance!r}")
    positive("field.grad_tolerance", f.grad_tolerance, allow_zero=True)
    if f.b_scaling not in SCALING_RULES:
        raise ScenarioError(f"field.b_scaling: expected one of {SCALING_RULES}, got {f.b_scaling!r}")
    positive("field.scaling_distance", f.scaling_distance)
    if s.mode not in MODES:
        raise ScenarioError(f"simulation.mode: expected one of {MODES}, got {s.mode!r}")
    if s.solver not in SOLVERS:
        raise ScenarioError(f"simulation.solver: expected one of {SOLVERS} (explicit Runge-Kutta), got {s.solver!r}")
    law = SWITCHING[c.switching]
    if s.mode == "continuous" and not (law.boundary_layer or law.integrator):
        layers = " or ".join(repr(e.name) for e in SWITCHING.values() if e.boundary_layer)
        raise ScenarioError(
            f"controller.switching: continuous mode needs a boundary-layer law ({layers}); "
            f"with {c.switching!r} the solver stalls on the discontinuity. Use simulation.mode = 'sampled', "
            "or 'ideal' for exact sliding located by events."
        )
    positive("simulation.h", s.h)
    positive("simulation.horizon", s.horizon)
    if s.horizon < s.h:
        raise ScenarioError(f"simulation.horizon: expected at least one step h={s.h}, got {s.horizon}")
    positive("simulation.capture_radius", s.capture_radius)
    if c.hold_radius is not None:
        positive("controller.hold_radius", c.hold_radius)
        if c.hold_radius >= s.capture_radius:
            raise ScenarioError(
                f"controller.hold_radius: expected a radius below simulation.capture_radius={s.capture_radius}, "
                f"got {c.hold_radius}"
            )
    elif c.method == "tsm" and sc.hold_radius >= s.capture_radius:  # the hold is the TSM law's
        raise ScenarioError(
            f"simulation.capture_radius: {s.capture_radius} is inside the hold radius "
            f"{HOLD_FACTOR:g} K h^2 = {sc.hold_radius:.3g}, which a sampled law cannot resolve; "
            "lower simulation.h or raise the capture radius"
        )
    positive("simulation.trap_tolerance", s.trap_tolerance, allow_zero=True)
    if s.dwell is not None:
        positive("simulation.dwell", s.dwell, allow_zero=True)
        if s.dwell > s.horizon:
            raise ScenarioError(f"simulation.dwell: expected at most the horizon {s.horizon:g}, got {s.dwell:g}")
    positive("simulation.rtol", s.rtol)
    positive("simulation.atol", s.atol)
    positive("simulation.divergence_limit", s.divergence_limit)
    positive("simulation.max_memory_mb", s.max_memory_mb)
    if not sc.robots:
        raise ScenarioError("robots: expected at least one robot")
    names = [r.name for r in sc.robots]
    for i, r in enumerate(sc.robots):
        if not isinstance(r.name, str) or not r.name.isidentifier():
            raise ScenarioError(f"robots[{i}].name: expected an identifier (letters, digits, _), got {r.name!r}")
        if names.count(r.name) > 1:
            raise ScenarioError(f"robots[{i}].name: duplicate robot name {r.name!r}")
        vec2(f"robots[{i}].position", r.position)
        vec2(f"robots[{i}].velocity", r.velocity)
        positive(f"robots[{i}].radius", r.radius, allow_zero=True)
        _validate_target(f"robots[{i}].target", r.target)
        _validate_estimator(sc, i)
        _validate_actuator(sc, i)
        _validate_disturbance(sc, i)
    for i, d in enumerate(sc.discs):
        vec2(f"discs[{i}].centre", d.centre)
        positive(f"discs[{i}].radius", d.radius)
        if d.lam is not None:
            positive(f"discs[{i}].lam", d.lam)
    for i, w in enumerate(sc.walls):
        vec2(f"walls[{i}].point", w.point)
        if w.lam is not None:
            positive(f"walls[{i}].lam", w.lam)
    for i, r in enumerate(sc.robots):
        gap = initial_clearance(sc, i)
        if gap <= 0.0:
            raise ScenarioError(
                f"robots[{i}].position: {r.name} starts inside an obstacle or outside the walls (clearance {gap:.3g})"
            )


def _validate_actuator(sc: Scenario, i: int) -> None:
    a, where, mode = sc.robots[i].actuator, f"robots[{i}].actuator", sc.simulation.mode
    if a.u_max is not None:
        positive(f"{where}.u_max", a.u_max)
    if a.saturation not in SATURATION_KINDS:
        raise ScenarioError(f"{where}.saturation: expected one of {SATURATION_KINDS}, got {a.saturation!r}")
    if a.rate_max is not None:
        positive(f"{where}.rate_max", a.rate_max)
    positive(f"{where}.lag", a.lag, allow_zero=True)
    if a.delay < 0:
        raise ScenarioError(f"{where}.delay: expected a number of samples >= 0, got {a.delay!r}")
    if a.stages and mode == "ideal":
        raise ScenarioError(
            f"{where}: the ideal engine applies the law as the paper states it, with no actuator; "
            "use simulation.mode = 'sampled' or 'continuous'"
        )
    if mode == "continuous" and (a.delay or a.rate_max is not None):
        raise ScenarioError(f"{where}: a delay and a rate limit are sampled stages; use simulation.mode = 'sampled'")


def _validate_disturbance(sc: Scenario, i: int) -> None:
    d, where = sc.robots[i].disturbance, f"robots[{i}].disturbance"
    if d.kind not in DISTURBANCE_KINDS:
        raise ScenarioError(f"{where}.kind: expected one of {DISTURBANCE_KINDS}, got {d.kind!r}")
    vec2(f"{where}.value", d.value)
    positive(f"{where}.bound", d.bound, allow_zero=True)
    positive(f"{where}.hold", d.hold)
    if d.seed < 0:
        raise ScenarioError(f"{where}.seed: expected an integer >= 0, got {d.seed!r}")
    if d.kind != "none" and sc.simulation.mode == "ideal":
        raise ScenarioError(
            f"{where}.kind: the ideal engine has no disturbance input; use simulation.mode = 'sampled' or 'continuous'"
        )
    default = DisturbanceSpec()
    required, optional = DISTURBANCE_KEYS[d.kind]
    for name in ("value", "bound", "hold", "seed"):
        if name not in required + optional and getattr(d, name) != getattr(default, name):
            raise ScenarioError(f"{where}.{name}: set, but kind {d.kind!r} does not read it; remove it or set kind")
    if d.kind == "none":
        return
    # A zero disturbance is a warning, not an error: D = 0 is the baseline of a sweep over D.
    size = float(np.hypot(*d.value)) if d.kind == "constant" else float(d.bound)
    key = "value" if d.kind == "constant" else "bound"
    if size == 0.0:
        warnings.warn(
            f"{sc.name}: {where}.{key}: a {d.kind} disturbance of size 0 does nothing; set kind = 'none' or give it "
            "a size",
            DisturbanceWarning,
            stacklevel=user_stacklevel(),
        )
    K = sc.controller.K
    if sc.controller.method == "tsm" and size >= K:
        warnings.warn(
            f"{sc.name}: {where}.{key}: D = {size:g} >= controller.K = {K:g}, outside the matched condition "
            "|d| <= D < K under which each S_i reaches 0 within |S_i(0)| / (K - D); the surface may not be reached",
            DisturbanceWarning,
            stacklevel=user_stacklevel(),
        )


def _validate_estimator(sc: Scenario, i: int) -> None:
    e, where, sim = sc.robots[i].estimator, f"robots[{i}].estimator", sc.simulation
    if e.kind not in ESTIMATOR_KINDS:
        raise ScenarioError(f"{where}.kind: expected one of {ESTIMATOR_KINDS}, got {e.kind!r}")
    if not e.is_filter:
        return
    if sim.mode != "sampled":
        raise ScenarioError(
            f"{where}.kind: a Kalman filter is a discrete block (dt = h); "
            "use simulation.mode = 'sampled' or estimator kind 'oracle'"
        )
    positive(f"{where}.process_noise", e.process_noise, allow_zero=True)
    positive(f"{where}.measurement_std", e.measurement_std)
    positive(f"{where}.velocity_std", e.velocity_std)
    positive(f"{where}.acceleration_std", e.acceleration_std)
    if e.seed < 0:
        raise ScenarioError(f"{where}.seed: expected an integer >= 0, got {e.seed!r}")
    if e.h is not None:
        positive(f"{where}.h", e.h)
        if not np.isclose(e.h, sim.h, rtol=1e-12, atol=0.0):
            raise ScenarioError(
                f"{where}.h: the filter's sample time {e.h} differs from the loop's simulation.h={sim.h}"
            )
    for k, w in enumerate(e.dropout_windows):
        start, stop = vec2(f"{where}.dropout_windows[{k}]", w)
        if not start < stop:
            raise ScenarioError(f"{where}.dropout_windows[{k}]: expected start < stop, got {as_toml(w)}")
        if start <= 0.0:
            raise ScenarioError(
                f"{where}.dropout_windows[{k}]: the filter initialises from the measurement at t = 0, "
                f"so a window must start after 0, got {as_toml(w)}"
            )
    if e.initial_covariance is not None:
        n = state_dim(e.kind)
        try:
            P = np.asarray(e.initial_covariance, dtype=float)
        except (TypeError, ValueError):
            raise ScenarioError(f"{where}.initial_covariance: expected numbers, got {e.initial_covariance!r}") from None
        if P.shape not in ((n,), (n, n)):
            raise ScenarioError(
                f"{where}.initial_covariance: expected shape ({n}, {n}) or ({n},) for {e.kind}, got {P.shape}"
            )
        finite(f"{where}.initial_covariance", P)
        P = np.diag(P) if P.ndim == 1 else P
        if not np.allclose(P, P.T, rtol=1e-12, atol=1e-12 * np.max(np.abs(P))):
            raise ScenarioError(f"{where}.initial_covariance: expected a symmetric matrix")
        if np.min(np.linalg.eigvalsh(0.5 * (P + P.T))) <= 0.0:
            raise ScenarioError(f"{where}.initial_covariance: expected a positive definite matrix")
    if e.line_of_sight and sc.discs:
        r = sc.robots[i]
        centres = np.array([d.centre for d in sc.discs])
        radii = np.array([d.radius for d in sc.discs])
        if line_of_sight_blocked(np.asarray(r.position), r.target(0.0).position, centres, radii):
            raise ScenarioError(
                f"{where}.line_of_sight: a disc hides the target at t = 0, and the filter initialises "
                "from that first measurement"
            )


SCENE_RULES.extend([check_types, check_wall_normals, validate_scenario])

__all__ = [
    "DISTURBANCE_KEYS",
    "DisturbanceWarning",
    "FIELD_TYPES",
    "METHOD_TABLES",
    "TSM_SETTINGS",
    "method_rules",
    "user_stacklevel",
    "ANNOTATION_KINDS",
    "TARGET_CLASSES",
    "check_fields",
    "check_disturbance_keys",
    "check_types",
    "check_wall_normals",
    "describe",
    "field_kind",
    "field_types",
    "finite",
    "is_number",
    "positive",
    "law_rules",
    "validate_scenario",
    "vec2",
]
