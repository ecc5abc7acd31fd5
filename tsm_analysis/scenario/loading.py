"""Scenario files: TOML documents to :class:`~tsm_analysis.scenario.Scenario` objects.

The format is documented in the README; every key but ``robots`` has a
default and unknown keys are errors. The built-in scenes are TOML files in
``tsm_analysis/scenario/builtin/``, loadable by name.
"""

from __future__ import annotations

import dataclasses
import os
import tomllib
from importlib import resources
from pathlib import Path
from typing import Any

from tsm_analysis.core.targets import TARGET_KINDS, Target
from tsm_analysis.scenario.errors import ScenarioError
from tsm_analysis.scenario.spec import (
    ActuatorSpec,
    ControllerSpec,
    DiscSpec,
    DisturbanceSpec,
    EstimatorSpec,
    FieldSpec,
    RobotSpec,
    Scenario,
    SimulationSpec,
    WallSpec,
)
from tsm_analysis.scenario.validate import check_disturbance_keys, describe, vec2


def _check_keys(where: str, table: dict, allowed: set[str]) -> None:
    unknown = set(table) - allowed
    if unknown:
        raise ScenarioError(f"{where}: unknown key(s) {sorted(unknown)}; expected some of {sorted(allowed)}")


def _tuples(value: Any) -> Any:
    # TOML arrays are lists; the dataclasses hold tuples (hashable, comparable).
    return tuple(_tuples(v) for v in value) if isinstance(value, list) else value


def _table(where: str, value: Any, header: str) -> dict:
    if isinstance(value, dict):
        return value
    if isinstance(value, list):
        raise ScenarioError(f"{where}: expected one table {header}, got an array of {len(value)}")
    raise ScenarioError(f"{where}: expected a table {header}, got {describe(value)}")


def _array_of_tables(data: dict, key: str, what: str) -> list[dict]:
    value = data.get(key, [])
    if isinstance(value, dict):
        raise ScenarioError(
            f"{key}: expected an array of tables [[{key}]] (one per {what}), got a single table [{key}]; "
            f"write [[{key}]] with double brackets"
        )
    if not isinstance(value, list):
        raise ScenarioError(f"{key}: expected an array of tables [[{key}]] (one per {what}), got {describe(value)}")
    for i, item in enumerate(value):
        if not isinstance(item, dict):
            raise ScenarioError(f"{key}[{i}]: expected a table (one {what}), got {describe(item)}")
    return value


def _target_from_dict(where: str, table: Any) -> Target:
    kinds = sorted(TARGET_KINDS)
    if not isinstance(table, dict):
        raise ScenarioError(
            f"{where}: expected a table [robots.target] with a 'kind' of {kinds}, got {describe(table)}"
        )
    if "kind" not in table:
        raise ScenarioError(f"{where}: expected a table with a 'kind' of {kinds}")
    kind = table["kind"]
    if not isinstance(kind, str) or kind not in TARGET_KINDS:
        raise ScenarioError(f"{where}.kind: expected one of {kinds}, got {describe(kind)}")
    cls = TARGET_KINDS[kind]
    fields = dataclasses.fields(cls)
    body = {k: _tuples(v) for k, v in table.items() if k != "kind"}
    _check_keys(where, body, {f.name for f in fields})
    missing = [f.name for f in fields if f.default is dataclasses.MISSING and f.name not in body]
    if missing:
        raise ScenarioError(f"{where}: a {kind} target needs {missing}")
    return cls(**body)


def _section(cls: type, where: str, table: Any, header: str) -> Any:
    table = _table(where, table, header)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    _check_keys(where, table, set(fields))
    values = {}
    for key, value in table.items():
        # A field whose default is a dataclass is a sub-table ([controller.filter]).
        default = fields[key].default
        if dataclasses.is_dataclass(default) and isinstance(value, dict):
            sub = f"[{header.strip('[]')}.{key}]" if header else ""
            values[key] = _section(type(default), f"{where}.{key}", value, sub)
        else:
            values[key] = _tuples(value)
    return cls(**values)


def _disturbance(where: str, table: Any) -> DisturbanceSpec:
    spec = _section(DisturbanceSpec, where, table, "[robots.disturbance]")
    check_disturbance_keys(where, table)  # after the unknown keys: each kind its own keys, the required ones given
    return spec


def scenario_from_dict(data: dict, name: str | None = None) -> Scenario:
    """Build a :class:`~tsm_analysis.scenario.spec.Scenario` from a parsed TOML document.

    Parameters
    ----------
    data : dict
        The document (see the README for the format).
    name : str, optional
        Name to use when the document has none.

    Returns
    -------
    Scenario
        The validated scenario.

    Raises
    ------
    ScenarioError
        Naming the field, for unknown keys, values of the wrong type (a
        string where a number belongs, a table where an array of tables
        does) or invalid values.
    """
    if not isinstance(data, dict):
        raise ScenarioError(f"scenario: expected a table of sections, got {describe(data)}")
    top = {"name", "description", "robots", "discs", "walls", "controller", "field", "simulation"}
    _check_keys("scenario", data, top)
    robots = []
    for i, rob in enumerate(_array_of_tables(data, "robots", "robot")):
        where = f"robots[{i}]"
        _check_keys(
            where, rob, {"name", "position", "velocity", "radius", "target", "estimator", "actuator", "disturbance"}
        )
        if "target" not in rob:
            raise ScenarioError(f"{where}.target: every robot needs a target table")
        if "position" not in rob:
            raise ScenarioError(f"{where}.position: every robot needs a position [x, y]")
        robots.append(
            RobotSpec(
                name=rob.get("name", f"robot{i + 1}"),
                position=vec2(f"{where}.position", rob["position"]),
                velocity=vec2(f"{where}.velocity", rob.get("velocity", [0.0, 0.0])),
                target=_target_from_dict(f"{where}.target", rob["target"]),
                radius=rob.get("radius", 0.0),
                estimator=_section(EstimatorSpec, f"{where}.estimator", rob.get("estimator", {}), "[robots.estimator]"),
                actuator=_section(ActuatorSpec, f"{where}.actuator", rob.get("actuator", {}), "[robots.actuator]"),
                disturbance=_disturbance(f"{where}.disturbance", rob.get("disturbance", {})),
            )
        )
    discs = [_section(DiscSpec, f"discs[{i}]", d, "") for i, d in enumerate(_array_of_tables(data, "discs", "disc"))]
    walls = [_section(WallSpec, f"walls[{i}]", w, "") for i, w in enumerate(_array_of_tables(data, "walls", "wall"))]
    return Scenario(
        name=data.get("name", name or "scenario"),
        description=data.get("description", ""),
        robots=tuple(robots),
        discs=tuple(discs),
        walls=tuple(walls),
        controller=_section(ControllerSpec, "controller", data.get("controller", {}), "[controller]"),
        field=_section(FieldSpec, "field", data.get("field", {}), "[field]"),
        simulation=_section(SimulationSpec, "simulation", data.get("simulation", {}), "[simulation]"),
    )


def builtin_scenarios() -> list[str]:
    """Names of the scenarios shipped with the package.

    Returns
    -------
    list of str
        Sorted names, usable with :func:`load_scenario`.
    """
    folder = resources.files("tsm_analysis.scenario") / "builtin"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def load_scenario(name_or_path: str | Path) -> Scenario:
    """Load a built-in scenario by name, or a TOML file by path.

    Parameters
    ----------
    name_or_path : str or path
        A built-in name (see :func:`builtin_scenarios`) or a ``.toml`` path.

    Returns
    -------
    Scenario
        The validated scenario.

    Raises
    ------
    FileNotFoundError
        If a ``.toml`` path names no file (``IsADirectoryError`` for a folder).
    ScenarioError
        If the name is unknown, the file is not valid TOML, or a field is invalid.
    """
    if not isinstance(name_or_path, (str, os.PathLike)):
        raise ScenarioError(f"name_or_path: expected a scenario name or a path, got {describe(name_or_path)}")
    path = Path(name_or_path)
    if path.suffix == ".toml" or path.exists():
        if not path.is_file():
            if path.is_dir():
                raise IsADirectoryError(f"name_or_path: {str(path)!r} is a folder, not a scenario file")
            raise FileNotFoundError(f"name_or_path: no scenario file at {str(path)!r}")
        source: Any = path
        default_name = path.stem
    else:
        name = str(name_or_path)
        if name not in builtin_scenarios():
            raise ScenarioError(f"name_or_path: unknown scenario {name!r}; built-ins are {builtin_scenarios()}")
        source = resources.files("tsm_analysis.scenario") / "builtin" / f"{name}.toml"
        default_name = name
    try:
        # utf-8-sig: editors on Windows start UTF-8 files with a byte-order mark, which TOML forbids.
        text = source.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ScenarioError(f"name_or_path: {name_or_path} is not UTF-8 text: {exc}") from None
    except OSError as exc:
        raise ScenarioError(f"name_or_path: cannot read {name_or_path}: {exc.strerror or exc}") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"name_or_path: {name_or_path} is not valid TOML: {exc}") from None
    return scenario_from_dict(data, default_name)


def as_scenario(scenario: Scenario | str | os.PathLike, where: str = "scenario") -> Scenario:
    """A scenario, or the one a built-in name or a TOML path names.

    Parameters
    ----------
    scenario : Scenario, str or path
        The scene, a built-in name or a ``.toml`` path.
    where : str
        The argument's name, for messages.

    Returns
    -------
    Scenario
        The validated scenario.

    Raises
    ------
    ScenarioError
        If `scenario` is none of these (or as :func:`load_scenario`).
    """
    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, str | os.PathLike):
        return load_scenario(scenario)
    raise ScenarioError(f"{where}: expected a Scenario, a built-in name or a path, got {describe(scenario)}")


__all__ = ["as_scenario", "builtin_scenarios", "load_scenario", "scenario_from_dict"]
