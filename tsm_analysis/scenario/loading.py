"""Scenario files: TOML documents to :class:`~tsm_analysis.scenario.Scenario` objects.

The format is documented in the README; every key but ``robots`` has a
default and unknown keys are errors. The built-in scenes are TOML files in
``tsm_analysis/scenario/builtin/``, loadable by name.
"""

from __future__ import annotations

import dataclasses
import tomllib
from importlib import resources
from pathlib import Path
from typing import Any

from tsm_analysis.core.targets import TARGET_KINDS, Target
from tsm_analysis.scenario.spec import (
    ControllerSpec,
    DiscSpec,
    EstimatorSpec,
    FieldSpec,
    RobotSpec,
    Scenario,
    SimulationSpec,
    WallSpec,
)
from tsm_analysis.scenario.validate import vec2


def _check_keys(where: str, table: dict, allowed: set[str]) -> None:
    unknown = set(table) - allowed
    if unknown:
        raise ValueError(f"{where}: unknown key(s) {sorted(unknown)}; expected some of {sorted(allowed)}")


def _target_from_dict(where: str, table: Any) -> Target:
    if not isinstance(table, dict) or "kind" not in table:
        raise ValueError(f"{where}: expected a table with a 'kind' of {sorted(TARGET_KINDS)}")
    kind = table["kind"]
    if kind not in TARGET_KINDS:
        raise ValueError(f"{where}.kind: expected one of {sorted(TARGET_KINDS)}, got {kind!r}")
    cls = TARGET_KINDS[kind]
    keys = {f.name for f in dataclasses.fields(cls)}
    body = {k: v for k, v in table.items() if k != "kind"}
    _check_keys(where, body, keys)
    if kind == "waypoints":
        body = {"points": tuple(tuple(p) for p in body.get("points", ())), "times": tuple(body.get("times", ()))}
    else:
        body = {k: tuple(v) if isinstance(v, list) else v for k, v in body.items()}
    try:
        return cls(**body)
    except TypeError as exc:
        raise ValueError(f"{where}: {exc}") from None


def _section(cls: type, where: str, table: Any) -> Any:
    if not isinstance(table, dict):
        raise ValueError(f"{where}: expected a table")
    names = {f.name for f in dataclasses.fields(cls)}
    _check_keys(where, table, names)
    return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in table.items()})


def scenario_from_dict(data: dict, name: str | None = None) -> Scenario:
    """Build a :class:`Scenario` from a parsed TOML document.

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
    ValueError
        Naming the field, for unknown keys or invalid values.
    """
    top = {"name", "description", "robots", "discs", "walls", "controller", "field", "simulation"}
    _check_keys("scenario", data, top)
    robots = []
    for i, rob in enumerate(data.get("robots", [])):
        where = f"robots[{i}]"
        _check_keys(where, rob, {"name", "position", "velocity", "radius", "target", "estimator"})
        if "target" not in rob:
            raise ValueError(f"{where}.target: every robot needs a target table")
        robots.append(
            RobotSpec(
                name=rob.get("name", f"robot{i + 1}"),
                position=vec2(f"{where}.position", rob.get("position")),
                velocity=vec2(f"{where}.velocity", rob.get("velocity", [0.0, 0.0])),
                target=_target_from_dict(f"{where}.target", rob["target"]),
                radius=rob.get("radius", 0.0),
                estimator=_section(EstimatorSpec, f"{where}.estimator", rob.get("estimator", {})),
            )
        )
    discs = [_section(DiscSpec, f"discs[{i}]", d) for i, d in enumerate(data.get("discs", []))]
    walls = [_section(WallSpec, f"walls[{i}]", w) for i, w in enumerate(data.get("walls", []))]
    return Scenario(
        name=data.get("name", name or "scenario"),
        description=data.get("description", ""),
        robots=tuple(robots),
        discs=tuple(discs),
        walls=tuple(walls),
        controller=_section(ControllerSpec, "controller", data.get("controller", {})),
        field=_section(FieldSpec, "field", data.get("field", {})),
        simulation=_section(SimulationSpec, "simulation", data.get("simulation", {})),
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
    ValueError
        If the name is unknown, the file is not valid TOML, or a field is invalid.
    """
    path = Path(name_or_path)
    if path.suffix == ".toml" or path.exists():
        if not path.is_file():
            raise ValueError(f"name_or_path: no scenario file at {str(path)!r}")
        text = path.read_text()
        default_name = path.stem
    else:
        name = str(name_or_path)
        if name not in builtin_scenarios():
            raise ValueError(f"name_or_path: unknown scenario {name!r}; built-ins are {builtin_scenarios()}")
        text = (resources.files("tsm_analysis.scenario") / "builtin" / f"{name}.toml").read_text()
        default_name = name
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"name_or_path: {name_or_path} is not valid TOML: {exc}") from None
    return scenario_from_dict(data, default_name)


__all__ = ["builtin_scenarios", "load_scenario", "scenario_from_dict"]
