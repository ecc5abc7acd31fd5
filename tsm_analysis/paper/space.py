"""The plausible space of the paper's unstated values, as data, and the settings drawn from it.

The space is a TOML file (``tsm_analysis/paper/space.toml``, documented in
place): per example of section 7, every parameter the paper leaves open with
its range, the value assumption set A gives it, and why; and the constraints
the paper states in words. :func:`load_space` reads and validates it.

A *setting* is one value of every parameter of an example (a dict, name ->
value). :meth:`PlausibleSpace.from_unit` maps a point of the unit cube to a
setting (one coordinate per parameter, in the file's order), so a
space-filling design or an optimiser on the cube covers the space;
:func:`setting_scenario` builds the scene a setting describes from the
built-in ``paper-7.x`` scenario (whose stated values stay); and
:func:`violations` names the constraints a scene breaks.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from tsm_analysis.core.targets import CircleTarget
from tsm_analysis.paper.claims import EXAMPLES
from tsm_analysis.scenario import Scenario, load_scenario
from tsm_analysis.scenario.edit import with_settings
from tsm_analysis.scenario.validate import describe

KINDS = ("uniform", "log", "choice")
#: Half-width of the paper's window (walls at x, y = +-6).
WINDOW = 6.0
#: Clearance kept between a drawn start and the walls (beyond the robot's radius).
WALL_MARGIN = 0.1
#: 7.3: robot 1 within this of its target; robot 2's line within this of robot 1.
CLOSE, PATH_WIDTH = 1.0, 1.6
#: 7.3: robot 2 starts between these distances beyond robot 1 (the far one capped by the window).
BEYOND = (0.9, 2.5)


@dataclass(frozen=True)
class Parameter:
    """One open value of the paper's examples.

    Parameters
    ----------
    name : str
        Its name in a setting.
    examples : tuple of str
        The examples it belongs to.
    kind : {'uniform', 'log', 'choice'}
        How it is drawn.
    low, high : float or None
        Range of ``uniform`` and ``log``.
    values : tuple or None
        Options of ``choice``.
    A : object
        Its value in assumption set A.
    why : str
        The reason for the range.
    """

    name: str
    examples: tuple[str, ...]
    kind: str
    low: float | None
    high: float | None
    values: tuple | None
    A: Any
    why: str

    def from_unit(self, u: float) -> Any:
        """The parameter's value at unit coordinate `u`.

        Parameters
        ----------
        u : float
            In ``[0, 1]``.

        Returns
        -------
        float, str or bool
            ``low + u (high - low)`` (uniform), the log-uniform value (log),
            or option ``floor(u k)`` of ``k`` (choice).
        """
        u = min(max(float(u), 0.0), 1.0)
        if self.kind == "uniform":
            return self.low + u * (self.high - self.low)
        if self.kind == "log":
            return float(math.exp(math.log(self.low) + u * (math.log(self.high) - math.log(self.low))))
        return self.values[min(int(u * len(self.values)), len(self.values) - 1)]

    def to_unit(self, value: Any) -> float:
        """The unit coordinate of `value` (the centre of its cell for a choice).

        Parameters
        ----------
        value : float, str or bool
            A value in the parameter's range.

        Returns
        -------
        float
            In ``[0, 1]``.
        """
        if self.kind == "uniform":
            return (float(value) - self.low) / (self.high - self.low)
        if self.kind == "log":
            return (math.log(float(value)) - math.log(self.low)) / (math.log(self.high) - math.log(self.low))
        return (self.values.index(value) + 0.5) / len(self.values)


@dataclass(frozen=True)
class Constraint:
    """A condition the paper states in words.

    Parameters
    ----------
    name : str
        One of :data:`CONSTRAINT_RULES`.
    examples : tuple of str
        Where it applies.
    why : str
        The paper's words it encodes.
    """

    name: str
    examples: tuple[str, ...]
    why: str


@dataclass(frozen=True)
class PlausibleSpace:
    """The declared space: parameters and constraints.

    Parameters
    ----------
    parameters : tuple of Parameter
        In the file's order.
    constraints : tuple of Constraint
        In the file's order.
    """

    parameters: tuple[Parameter, ...]
    constraints: tuple[Constraint, ...]

    def of(self, example: str) -> tuple[Parameter, ...]:
        """The parameters of one example, in the file's order.

        Parameters
        ----------
        example : {'7.1', '7.2', '7.3'}
            The example.

        Returns
        -------
        tuple of Parameter
            One per coordinate of the example's unit cube.
        """
        _check_example(example)
        return tuple(p for p in self.parameters if example in p.examples)

    def names(self, example: str) -> list[str]:
        """Parameter names of one example.

        Parameters
        ----------
        example : str
            The example.

        Returns
        -------
        list of str
            In coordinate order.
        """
        return [p.name for p in self.of(example)]

    def from_unit(self, example: str, u: Sequence[float]) -> dict[str, Any]:
        """The setting at a point of the example's unit cube.

        Parameters
        ----------
        example : str
            The example.
        u : sequence of float
            One coordinate per parameter, in ``[0, 1]``.

        Returns
        -------
        dict
            Name -> value.
        """
        params = self.of(example)
        if len(u) != len(params):
            raise ValueError(f"u: expected {len(params)} coordinates for {example}, got {len(u)}")
        return {p.name: p.from_unit(x) for p, x in zip(params, u, strict=True)}

    def to_unit(self, example: str, setting: Mapping[str, Any]) -> np.ndarray:
        """The unit-cube point of a setting.

        Parameters
        ----------
        example : str
            The example.
        setting : mapping
            Name -> value for every parameter of the example.

        Returns
        -------
        ndarray
            One coordinate per parameter.
        """
        return np.array([p.to_unit(setting[p.name]) for p in self.of(example)])

    def assumption_a(self, example: str) -> dict[str, Any]:
        """Assumption set A as a setting of this space.

        Parameters
        ----------
        example : str
            The example.

        Returns
        -------
        dict
            Name -> A's value.
        """
        return {p.name: p.A for p in self.of(example)}

    def constraints_of(self, example: str) -> tuple[Constraint, ...]:
        """The constraints that apply to one example.

        Parameters
        ----------
        example : str
            The example.

        Returns
        -------
        tuple of Constraint
            In the file's order.
        """
        _check_example(example)
        return tuple(c for c in self.constraints if example in c.examples)


def _check_example(example: str) -> None:
    if example not in EXAMPLES:
        raise ValueError(f"example: expected one of {EXAMPLES}, got {example!r}")


def _parameter(i: int, table: Mapping[str, Any]) -> Parameter:
    where = f"parameters[{i}]"
    allowed = {"name", "examples", "kind", "low", "high", "values", "A", "why"}
    unknown = set(table) - allowed
    if unknown:
        raise ValueError(f"{where}: unknown key(s) {sorted(unknown)}; expected some of {sorted(allowed)}")
    for key in ("name", "examples", "kind", "A", "why"):
        if key not in table:
            raise ValueError(f"{where}: missing {key!r}")
    kind = table["kind"]
    if kind not in KINDS:
        raise ValueError(f"{where}.kind: expected one of {KINDS}, got {describe(kind)}")
    examples = table["examples"]
    if not isinstance(examples, list) or not examples or any(e not in EXAMPLES for e in examples):
        raise ValueError(f"{where}.examples: expected a non-empty list of {EXAMPLES}, got {describe(examples)}")
    low = high = values = None
    if kind == "choice":
        values = table.get("values")
        if not isinstance(values, list) or len(values) < 2:
            raise ValueError(f"{where}.values: expected a list of at least two options, got {describe(values)}")
        values = tuple(values)
        if table["A"] not in values:
            raise ValueError(f"{where}.A: expected one of {values}, got {describe(table['A'])}")
    else:
        low, high = table.get("low"), table.get("high")
        for key, v in (("low", low), ("high", high)):
            if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
                raise ValueError(f"{where}.{key}: expected a finite number, got {describe(v)}")
        if not low < high:
            raise ValueError(f"{where}.high: expected above low={low}, got {high}")
        if kind == "log" and low <= 0:
            raise ValueError(f"{where}.low: a log range needs low > 0, got {low}")
        a = table["A"]
        if isinstance(a, bool) or not isinstance(a, int | float) or not low <= a <= high:
            raise ValueError(f"{where}.A: expected a number in [{low}, {high}], got {describe(a)}")
        low, high = float(low), float(high)
    return Parameter(str(table["name"]), tuple(examples), kind, low, high, values, table["A"], str(table["why"]))


def space_from_dict(data: Mapping[str, Any]) -> PlausibleSpace:
    """Validate a parsed space file.

    Parameters
    ----------
    data : mapping
        The TOML document: ``[[parameters]]`` and ``[[constraints]]``.

    Returns
    -------
    PlausibleSpace
        The space.

    Raises
    ------
    ValueError
        Naming the entry and key at fault.
    """
    unknown = set(data) - {"parameters", "constraints"}
    if unknown:
        raise ValueError(f"space: unknown key(s) {sorted(unknown)}; expected parameters and constraints")
    params = tuple(_parameter(i, t) for i, t in enumerate(data.get("parameters", [])))
    for ex in EXAMPLES:
        names = [p.name for p in params if ex in p.examples]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"parameters: {dup} appear more than once for example {ex}")
        if not names:
            raise ValueError(f"parameters: example {ex} has none")
    constraints = []
    for i, t in enumerate(data.get("constraints", [])):
        name = t.get("name")
        if name not in CONSTRAINT_RULES:
            raise ValueError(f"constraints[{i}].name: expected one of {sorted(CONSTRAINT_RULES)}, got {describe(name)}")
        examples = t.get("examples", [])
        if not examples or any(e not in EXAMPLES for e in examples):
            raise ValueError(f"constraints[{i}].examples: expected a non-empty list of {EXAMPLES}")
        constraints.append(Constraint(name, tuple(examples), str(t.get("why", ""))))
    return PlausibleSpace(params, tuple(constraints))


def load_space(path: str | Path | None = None) -> PlausibleSpace:
    """Read a plausible-space file (default: the built-in ``space.toml``).

    Parameters
    ----------
    path : str or Path, optional
        A TOML file of the same form.

    Returns
    -------
    PlausibleSpace
        The validated space (the built-in one is read once per process; it is immutable).
    """
    if path is None:
        return _builtin_space()
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"path: no space file at {path}")
    return space_from_dict(tomllib.loads(path.read_text()))


@functools.cache
def _builtin_space() -> PlausibleSpace:
    return space_from_dict(tomllib.loads((resources.files("tsm_analysis.paper") / "space.toml").read_text()))


@functools.cache
def _base_scene(example: str) -> Scenario:
    # The built-in paper-7.x scene every setting starts from: read once, not once per setting.
    return load_scenario(f"paper-{example}")


def _unit(angle: float) -> np.ndarray:
    return np.array([math.cos(angle), math.sin(angle)])


def _perp(v: np.ndarray) -> np.ndarray:
    return np.array([-v[1], v[0]])


def _room(point: np.ndarray, direction: np.ndarray, limit: float) -> float:
    # Distance from `point` along unit `direction` to the square |x|, |y| <= limit.
    out = math.inf
    for k in range(2):
        if direction[k] > 0:
            out = min(out, (limit - point[k]) / direction[k])
        elif direction[k] < 0:
            out = min(out, (-limit - point[k]) / direction[k])
    return out


def start_behind_disc(target: np.ndarray, distance: float, miss: float) -> np.ndarray:
    """7.2: a start `distance` from the origin whose line to `target` passes the origin at `miss`.

    Parameters
    ----------
    target : ndarray
        The target's start, ``(2,)``, at radius ``R > |miss|``.
    distance : float
        Distance of the start from the origin, ``> |miss|``.
    miss : float
        Signed distance at which the line passes the origin (positive: the
        origin on the right of the line from the target to the start).

    Returns
    -------
    ndarray
        The start: on the far side of the origin from the target.
    """
    R = float(np.hypot(*target))
    gamma = math.asin(miss / R)
    away = -target / R
    c, s = math.cos(gamma), math.sin(gamma)
    w = np.array([c * away[0] - s * away[1], s * away[0] + c * away[1]])
    return target + (R * c + math.sqrt(distance**2 - miss**2)) * w


def _robot2_start_73(r1: np.ndarray, t2: np.ndarray, grown: float, lateral: float, beyond: float, limit: float):
    # Robot 2's start in 7.3: beyond robot 1 on a line from its target that cuts the grown disc.
    d = r1 - t2
    L = float(np.hypot(*d))
    w = d / L
    n = _perp(w)
    R = float(np.hypot(*t2))
    half = math.asin(min(grown / R, 1.0))
    to_origin = math.atan2(-t2[1], -t2[0])
    rel = math.remainder(to_origin - math.atan2(w[1], w[0]), 2 * math.pi)
    lo, hi = max(L * math.tan(rel - half), -PATH_WIDTH), min(L * math.tan(rel + half), PATH_WIDTH)
    if not lo < hi:
        return None
    via = r1 + (lo + lateral * (hi - lo)) * n
    u = (via - t2) / float(np.hypot(*(via - t2)))
    room = _room(via, u, limit)
    if room < BEYOND[0]:
        return None
    return via + (BEYOND[0] + beyond * (min(BEYOND[1], room) - BEYOND[0])) * u


def setting_scenario(example: str, potential: str, setting: Mapping[str, Any]) -> Scenario | None:
    """The scene a setting describes: the built-in ``paper-<example>`` with the open values set.

    Parameters
    ----------
    example : {'7.1', '7.2', '7.3'}
        The example.
    potential : {'paper', 'corrected'}
        ``field.kind``.
    setting : mapping
        Name -> value of every parameter of the example.

    Returns
    -------
    Scenario or None
        The validated scene; None when the setting has no scene (a start
        inside an obstacle or outside the window, a robot-2 line of 7.3 that
        cannot cut the disc).
    """
    _check_example(example)
    base = _base_scene(example)
    s = dict(setting)
    R, speed = float(s["target_radius"]), float(s["target_speed"])
    omega = speed if s["target_direction"] == "anticlockwise" else -speed
    rr, rho = float(s["robot_radius"]), float(s["disc_radius"])
    limit = WINDOW - rr - WALL_MARGIN
    if example == "7.1":
        phases = [math.radians(s["phase1"]), math.radians(s["phase2"])]
        starts = [(r.position, r.velocity) for r in base.robots]
    elif example == "7.2":
        phases = [math.radians(s["phase1"]), math.radians(s["phase1"] + s["separation"])]
        starts = []
        for k, phase in enumerate(phases, start=1):
            p = start_behind_disc(R * _unit(phase), s[f"start_distance{k}"], s[f"miss{k}"] * rho)
            starts.append((tuple(p), (0.0, 0.0)))
    else:
        phase1 = math.radians(s["phase1"])
        phases = [phase1, phase1 + math.pi + math.radians(s["across"])]
        r1 = R * _unit(phase1) + s["offset"] * _unit(phase1 + math.radians(s["bearing"]))
        r2 = _robot2_start_73(r1, R * _unit(phases[1]), rho + rr, s["lateral"], s["beyond"], limit)
        if r2 is None:
            return None
        starts = [(tuple(r1), (0.0, 0.0)), (tuple(r2), (0.0, 0.0))]
    robots = tuple(
        dataclasses.replace(
            rob,
            position=tuple(float(x) for x in p),
            velocity=tuple(float(x) for x in v),
            radius=rr,
            target=CircleTarget((0.0, 0.0), R, omega, phase),
        )
        for rob, (p, v), phase in zip(base.robots, starts, phases, strict=True)
    )
    capture = float(s["capture_radius"])
    try:
        sc = base.replace(
            robots=robots,
            discs=(dataclasses.replace(base.discs[0], radius=rho), *base.discs[1:]),
            controller=dataclasses.replace(
                base.controller,
                feedforward=bool(s["feedforward"]),
                after_capture=str(s["after_capture"]),
                hold_radius=capture / 2,
            ),
        )
        return with_settings(
            sc, kind=potential, h=float(s["h"]), capture_radius=capture, wall_distance=str(s["wall_distance"])
        )
    except ValueError:
        return None


def _segment_distance(point: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b - a
    t = min(max(float(np.dot(point - a, ab) / np.dot(ab, ab)), 0.0), 1.0)
    return float(np.hypot(*(a + t * ab - point)))


def _targets_clear(sc: Scenario) -> bool:
    rho = sc.discs[0].radius
    return all(
        rho + r.radius < r.target.radius and r.target.radius + r.radius < WINDOW - WALL_MARGIN for r in sc.robots
    )


def _disc_between(sc: Scenario) -> bool:
    rho, origin = sc.discs[0].radius, np.zeros(2)
    return all(_segment_distance(origin, np.asarray(r.position), r.target(0.0).position) < rho for r in sc.robots)


def _robot1_close(sc: Scenario) -> bool:
    r1 = sc.robots[0]
    return float(np.hypot(*(np.asarray(r1.position) - r1.target(0.0).position))) <= CLOSE + 1e-9


def _robot2_path(sc: Scenario) -> bool:
    r1, r2 = sc.robots
    p1, p2, t2 = np.asarray(r1.position), np.asarray(r2.position), r2.target(0.0).position
    near_r1 = _segment_distance(p1, p2, t2) <= PATH_WIDTH + 1e-9
    cuts = _segment_distance(np.zeros(2), p2, t2) < sc.discs[0].radius + r2.radius
    # Robot 1 comes first along robot 2's way: nearer robot 2's start than the disc is.
    return near_r1 and cuts and float(np.hypot(*(p1 - p2))) < float(np.hypot(*p2))


#: Constraint name -> its check on a scene (True: satisfied).
CONSTRAINT_RULES = {
    "targets_clear": _targets_clear,
    "disc_between": _disc_between,
    "robot1_close": _robot1_close,
    "robot2_path": _robot2_path,
}


def violations(space: PlausibleSpace, example: str, scenario: Scenario | None) -> list[str]:
    """The constraints of an example that a scene breaks.

    Parameters
    ----------
    space : PlausibleSpace
        The space.
    example : str
        The example.
    scenario : Scenario or None
        The scene (None: no scene, see :func:`setting_scenario`).

    Returns
    -------
    list of str
        Names of broken constraints; ``['scene']`` when there is no scene.
    """
    if scenario is None:
        return ["scene"]
    return [c.name for c in space.constraints_of(example) if not CONSTRAINT_RULES[c.name](scenario)]


__all__ = [
    "BEYOND",
    "CLOSE",
    "CONSTRAINT_RULES",
    "KINDS",
    "PATH_WIDTH",
    "WINDOW",
    "Constraint",
    "Parameter",
    "PlausibleSpace",
    "load_space",
    "setting_scenario",
    "space_from_dict",
    "start_behind_disc",
    "violations",
]
