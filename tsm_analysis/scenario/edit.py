"""Editing scenes: change settings by name, rescale lengths, vary one parameter, change the method.

Each function returns a new, validated :class:`~tsm_analysis.scenario.Scenario`.
"""

from __future__ import annotations

import dataclasses
from typing import Any

from tsm_analysis.scenario.errors import ScenarioError
from tsm_analysis.scenario.spec import ControllerSpec, FilterSpec, Scenario


def with_settings(scenario: Scenario, **changes: float | str | bool) -> Scenario:
    """Copy a scenario with settings changed by name, wherever they live.

    Parameters
    ----------
    scenario : Scenario
        The scene.
    **changes
        ``kind``, ``lam``, ``wall_distance`` (field); ``mode``, ``h``,
        ``horizon``, ``capture_radius``, ``rtol``, ``atol`` (simulation); ``K``, ``feedforward``,
        ``hold_radius``, ``surface``, ``alpha``, ``switching``, ``phi`` (controller).

    Returns
    -------
    Scenario
        The validated copy.
    """
    sections = {"field": {}, "simulation": {}, "controller": {}}
    owner = {
        "kind": "field",
        "lam": "field",
        "wall_distance": "field",
        "mode": "simulation",
        "h": "simulation",
        "horizon": "simulation",
        "capture_radius": "simulation",
        "rtol": "simulation",
        "atol": "simulation",
        "K": "controller",
        "feedforward": "controller",
        "hold_radius": "controller",
        "surface": "controller",
        "alpha": "controller",
        "switching": "controller",
        "phi": "controller",
    }
    for key, value in changes.items():
        if key not in owner:
            raise ScenarioError(f"changes: unknown setting {key!r}; expected one of {sorted(owner)}")
        sections[owner[key]][key] = value
    updates = {sec: dataclasses.replace(getattr(scenario, sec), **vals) for sec, vals in sections.items() if vals}
    return scenario.replace(**updates)


def with_method(scenario: Scenario, method: str, safety_filter: str = "none", **gains: Any) -> Scenario:
    """The same scene under another control method, the settings every method shares kept.

    The TSM law's own settings (``K``, ``m``, ``n``, the surface, the
    switching law, ``hold_radius``, ...) go back to their defaults, so the
    scene validates under a method that does not use them; ``feedforward``
    and ``after_capture`` stay.

    Parameters
    ----------
    scenario : Scenario
        The scene.
    method : {'tsm', 'pd', 'khatib', 'mpc'}
        ``controller.method``; ``tsm`` keeps the scene's TSM settings.
    safety_filter : {'none', 'cbf'}
        ``controller.filter.kind`` (with its default gains).
    **gains
        The method's gains, as its sub-table's keys (``kp = 2.0`` for
        ``pd``); ``filter`` a mapping for ``[controller.filter]``.

    Returns
    -------
    Scenario
        Validated like any scene.

    Examples
    --------
    >>> from tsm_analysis.scenario import builtin_scenarios
    >>> sc = with_method(builtin_scenarios()["paper-7.3"], "pd", "cbf")
    >>> sc.controller.method, sc.controller.filter.kind
    ('pd', 'cbf')
    """
    c = scenario.controller
    safe = FilterSpec(**{"kind": safety_filter, **gains.pop("filter", {})})
    if method == "tsm":
        if gains:
            raise ScenarioError(f"gains: method 'tsm' takes its settings from the scene, got {sorted(gains)}")
        return scenario.replace(controller=dataclasses.replace(c, filter=safe))
    fresh = ControllerSpec(method=method, feedforward=c.feedforward, after_capture=c.after_capture, filter=safe)
    if gains:
        if not hasattr(fresh, method) or not dataclasses.is_dataclass(getattr(fresh, method)):
            raise ScenarioError(f"gains: method {method!r} has no gains table, got {sorted(gains)}")
        fresh = dataclasses.replace(fresh, **{method: dataclasses.replace(getattr(fresh, method), **gains)})
    return scenario.replace(controller=fresh)


def scale_lengths(scenario: Scenario, factor: float) -> Scenario:
    """The same scene in a length unit `factor` times smaller (every length times `factor`).

    Penalty multipliers scale by ``factor^3`` so that ``lambda / V`` scales
    like ``|p - t|^2`` and the paper potential (hence its steepest-descent
    direction) is the same field in the new unit: any change in the motion
    then comes from the control law itself.

    Parameters
    ----------
    scenario : Scenario
        The scene (walls with ``V = |s|``, discs, circle targets).
    factor : float
        Length scale, > 0.

    Returns
    -------
    Scenario
        The scaled scene.
    """
    if factor <= 0:
        raise ScenarioError(f"factor: expected a positive scale, got {factor!r}")
    s = float(factor)

    def vec(v: tuple[float, float]) -> tuple[float, float]:
        return (s * v[0], s * v[1])

    robots = tuple(
        dataclasses.replace(
            r,
            position=vec(r.position),
            velocity=vec(r.velocity),
            radius=s * r.radius,
            target=dataclasses.replace(r.target, centre=vec(r.target.centre), radius=s * r.target.radius),
        )
        for r in scenario.robots
    )
    discs = tuple(dataclasses.replace(d, centre=vec(d.centre), radius=s * d.radius) for d in scenario.discs)
    walls = tuple(dataclasses.replace(w, point=vec(w.point)) for w in scenario.walls)
    out = scenario.replace(robots=robots, discs=discs, walls=walls)
    hold = scenario.controller.hold_radius
    return with_settings(
        out,
        lam=scenario.field.lam * s**3,
        capture_radius=scenario.simulation.capture_radius * s,
        **({} if hold is None else {"hold_radius": hold * s}),
    )


#: The parameters :func:`vary` sets.
VARIABLE_PARAMETERS = ("target_radius", "target_omega", "disc_radius", "robot_radius", "h", "wall_distance")


def vary(scenario: Scenario, parameter: str, value: Any) -> Scenario:
    """The scenario with one unstated parameter set to `value`.

    Parameters
    ----------
    scenario : Scenario
        A scene with circle targets and an origin disc.
    parameter : {'target_radius', 'target_omega', 'disc_radius', 'robot_radius', 'h', 'wall_distance'}
        Which parameter: every target's circle radius or angular speed, the
        first disc's radius, every robot's radius, the step size or the wall
        distance function.
    value : float or str
        The new value.

    Returns
    -------
    Scenario
        The changed scene (validated).
    """
    if parameter == "target_radius":
        robots = tuple(
            dataclasses.replace(r, target=dataclasses.replace(r.target, radius=float(value))) for r in scenario.robots
        )
        return scenario.replace(robots=robots)
    if parameter == "target_omega":
        robots = tuple(
            dataclasses.replace(r, target=dataclasses.replace(r.target, omega=float(value))) for r in scenario.robots
        )
        return scenario.replace(robots=robots)
    if parameter == "disc_radius":
        discs = (dataclasses.replace(scenario.discs[0], radius=float(value)), *scenario.discs[1:])
        return scenario.replace(discs=discs)
    if parameter == "robot_radius":
        return scenario.replace(robots=tuple(dataclasses.replace(r, radius=float(value)) for r in scenario.robots))
    if parameter == "h":
        return with_settings(scenario, h=float(value))
    if parameter == "wall_distance":
        return with_settings(scenario, wall_distance=str(value))
    raise ScenarioError(f"parameter: expected one of {list(VARIABLE_PARAMETERS)}, got {parameter!r}")


__all__ = ["VARIABLE_PARAMETERS", "scale_lengths", "vary", "with_method", "with_settings"]
