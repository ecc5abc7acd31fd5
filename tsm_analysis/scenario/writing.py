"""Scenarios back to TOML: the inverse of :func:`~tsm_analysis.scenario.scenario_from_dict`.

:func:`scenario_to_dict` gives the document (every section in full, so a
written file states every value it runs with), :func:`scenario_to_toml` its
text with an optional comment header (``tomli_w`` writes the TOML), and
:func:`write_scenario` a file that :func:`~tsm_analysis.scenario.load_scenario`
reads back to an equal scenario.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

from tsm_analysis.core.targets import TARGET_KINDS
from tsm_analysis.scenario.errors import ScenarioError
from tsm_analysis.scenario.spec import Scenario


def _plain(value: Any) -> Any:
    # Tuples to lists, numpy scalars to Python numbers; None is left out by the caller.
    if isinstance(value, tuple | list):
        return [_plain(v) for v in value]
    if hasattr(value, "item") and not isinstance(value, str | bool | int | float):
        return value.item()
    return value


#: Settings written only when they differ from their default (with every sub-table, such as
#: ``[controller.filter]``), so a scene that does not use them is written as before they existed.
WRITTEN_WHEN_SET = {"method"}


def _fields(obj: Any) -> dict[str, Any]:
    out = {}
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        if dataclasses.is_dataclass(value) or f.name in WRITTEN_WHEN_SET:
            if value != f.default:
                out[f.name] = _fields(value) if dataclasses.is_dataclass(value) else _plain(value)
        elif value is not None:
            out[f.name] = _plain(value)
    return out


def scenario_to_dict(scenario: Scenario) -> dict[str, Any]:
    """The TOML document of a scenario.

    Parameters
    ----------
    scenario : Scenario
        The scene.

    Returns
    -------
    dict
        Sections as :func:`~tsm_analysis.scenario.scenario_from_dict` reads
        them; unset optional values (None) are left out.
    """
    kinds = {cls: kind for kind, cls in TARGET_KINDS.items()}
    robots = []
    for rob in scenario.robots:
        if type(rob.target) not in kinds:
            raise ScenarioError(f"{rob.name}.target: {type(rob.target).__name__} has no TOML kind")
        table = {
            "name": rob.name,
            "position": _plain(rob.position),
            "velocity": _plain(rob.velocity),
            "radius": _plain(rob.radius),
            "target": {"kind": kinds[type(rob.target)], **_fields(rob.target)},
            "estimator": _fields(rob.estimator),
        }
        # Written only when set, so a scene without them reads as it did before they existed.
        for part in ("actuator", "disturbance"):
            spec = getattr(rob, part)
            if spec != type(spec)():
                table[part] = _fields(spec)
        robots.append(table)
    doc: dict[str, Any] = {
        "name": scenario.name,
        "description": scenario.description,
        "controller": _fields(scenario.controller),
        "field": _fields(scenario.field),
        "simulation": _fields(scenario.simulation),
        "robots": robots,
    }
    if scenario.discs:
        doc["discs"] = [_fields(d) for d in scenario.discs]
    if scenario.walls:
        doc["walls"] = [_fields(w) for w in scenario.walls]
    return doc


def scenario_to_toml(scenario: Scenario, header: str = "") -> str:
    """A scenario as TOML text.

    Parameters
    ----------
    scenario : Scenario
        The scene.
    header : str
        Comment lines to put first (each prefixed with ``#`` and a space).

    Returns
    -------
    str
        The document.
    """
    import tomli_w

    lines = [f"# {line}".rstrip() for line in header.splitlines()]
    body = tomli_w.dumps(scenario_to_dict(scenario))
    return ("\n".join(lines) + "\n\n" if lines else "") + body


def write_scenario(scenario: Scenario, path: str | Path, header: str = "") -> Path:
    """Write a scenario file.

    Parameters
    ----------
    scenario : Scenario
        The scene.
    path : str or Path
        Destination (``.toml``); its folder is created.
    header : str
        Comment lines to put first.

    Returns
    -------
    Path
        The file.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(scenario_to_toml(scenario, header))
    return path


__all__ = ["scenario_to_dict", "scenario_to_toml", "write_scenario"]
