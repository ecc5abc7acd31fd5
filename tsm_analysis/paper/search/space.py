"""The plausible space of the paper's unstated values, as data, and the settings drawn from it.

The space is a TOML file (``tsm_analysis/paper/search/space.toml``, documented in
place): per example of section 7, every value the paper leaves open with its
range, the value assumption set A gives it, whether the paper states, implies
or leaves it open (``status``), the paper's words it rests on and why its
range is what it is; the values the paper fixes (``[[fixed]]``); the step
sizes every setting is run at (``[robustness]``: a robustness axis, not a
dimension); the readings with a reported alternative (``[[alternatives]]``:
what a robot does after capture); and the constraints the paper states in
words. :func:`load_space` reads and validates it.

A *setting* is one value of every parameter of an example (a dict, name ->
value). :meth:`PlausibleSpace.from_unit` maps a point of the unit cube to a
setting (one coordinate per parameter, in the file's order), so a
space-filling design or an optimiser on the cube covers the space;
:func:`setting_scenario` builds the scene a setting describes from the
built-in ``paper-7.x`` scenario (whose stated values stay), at a step and an
after-capture reading; and :func:`violations` names the constraints a scene
breaks.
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
from tsm_analysis.scenario.validate import describe

KINDS = ("uniform", "log", "choice")
#: How the paper stands to a value.
STATUSES = ("stated", "implied", "open")
#: Half-width of the paper's window (walls at x, y = +-6).
WINDOW = 6.0
#: Clearance kept between a drawn start or circle and the walls (beyond the robot's radius).
WALL_MARGIN = 0.1
#: 7.3: robot 1 within this of its target; robot 2's line within this of robot 1.
CLOSE, PATH_WIDTH = 1.0, 1.6
#: 7.3: robot 2 starts between these distances beyond robot 1 (the far one capped by the window).
BEYOND = (0.9, 2.5)
#: The reaching gain the paper states; a target the robots can follow accelerates by at most this.
K_STATED = 1.0
#: Rules a range's top can follow (``upto = "RULE:NAME"``): the fastest speed on a circle of
#: radius NAME at which the target's acceleration ``v^2 / R`` is at most K.
UPTO_RULES = {"followable": lambda radius: math.sqrt(K_STATED * radius)}
#: 7.2: a line from a target passes the origin at most this fraction of the target's distance from it.
MISS_CAP = 0.9
#: 7.3: room kept between a target's circle and the walls for robot 1 (up to CLOSE outside its
#: target) and robot 2 (at least BEYOND[0] beyond robot 1).
ROOM_73 = 1.9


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
    status : {'stated', 'implied', 'open'}
        Whether the paper's words fix or bound it (``implied``) or leave it open.
    paper : str
        The paper's words the value rests on.
    upto : str
        A bound that moves with another value of the setting, ``RULE:NAME``
        (:data:`UPTO_RULES`): the range's top is then ``min(high, RULE(NAME))``
        and a unit coordinate maps onto the range that is left; empty for a fixed range.
    """

    name: str
    examples: tuple[str, ...]
    kind: str
    low: float | None
    high: float | None
    values: tuple | None
    A: Any
    why: str
    status: str = "open"
    paper: str = ""
    upto: str = ""

    def top(self, setting: Mapping[str, Any] | None = None) -> float | None:
        """The top of the range in a setting (``high``, or less where :attr:`upto` bounds it).

        Parameters
        ----------
        setting : mapping, optional
            The setting's other values (needed when :attr:`upto` is set).

        Returns
        -------
        float or None
            The top; None for a choice.
        """
        if not self.upto or self.high is None:
            return self.high
        if setting is None:
            raise ValueError(f"setting: {self.name}'s range ends at {self.upto}, which needs the setting")
        rule, other = self.upto.split(":")
        return float(min(self.high, max(UPTO_RULES[rule](float(setting[other])), self.low * (1 + 1e-12))))

    def from_unit(self, u: float, setting: Mapping[str, Any] | None = None) -> Any:
        """The parameter's value at unit coordinate `u`.

        Parameters
        ----------
        u : float
            In ``[0, 1]``.
        setting : mapping, optional
            The setting's other values, for a range with :attr:`upto`.

        Returns
        -------
        float, str or bool
            ``low + u (high - low)`` (uniform), the log-uniform value (log),
            or option ``floor(u k)`` of ``k`` (choice).
        """
        u = min(max(float(u), 0.0), 1.0)
        if self.kind == "choice":
            return self.values[min(int(u * len(self.values)), len(self.values) - 1)]
        high = self.top(setting) if self.upto else self.high
        if self.kind == "uniform":
            return self.low + u * (high - self.low)
        return float(math.exp(math.log(self.low) + u * (math.log(high) - math.log(self.low))))

    def to_unit(self, value: Any, setting: Mapping[str, Any] | None = None) -> float:
        """The unit coordinate of `value` (the centre of its cell for a choice).

        Parameters
        ----------
        value : float, str or bool
            A value in the parameter's range.
        setting : mapping, optional
            The setting's other values, for a range with :attr:`upto`.

        Returns
        -------
        float
            In ``[0, 1]``.
        """
        if self.kind == "choice":
            return (self.values.index(value) + 0.5) / len(self.values)
        high = self.top(setting) if self.upto else self.high
        if self.kind == "uniform":
            return (float(value) - self.low) / (high - self.low)
        return (math.log(float(value)) - math.log(self.low)) / (math.log(high) - math.log(self.low))

    def at_edge(self, value: Any, within: float = 0.02) -> str:
        """Which end of the range a value lies at, if within a fraction of the range of it.

        Parameters
        ----------
        value : float, str or bool
            A value in the range.
        within : float
            Fraction of the (unit) range.

        Returns
        -------
        str
            ``'low'``, ``'high'`` or ``''`` (inside, or a choice).
        """
        if self.kind == "choice":
            return ""
        u = self.to_unit(value)
        return "low" if u <= within else ("high" if u >= 1.0 - within else "")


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
class Fixed:
    """A value the paper states or implies, not searched.

    Parameters
    ----------
    name, value : str
        What and its value.
    status : {'stated', 'implied'}
        How the paper gives it.
    paper : str
        The paper's words.
    why : str
        Why it is read so.
    """

    name: str
    value: str
    status: str
    paper: str
    why: str


@dataclass(frozen=True)
class Alternative:
    """A reading of the paper run as such, with alternatives reported beside it.

    Parameters
    ----------
    name : str
        The controller setting (``after_capture``).
    reading : str
        The paper's reading: what the search runs.
    values : tuple of str
        The alternatives.
    paper, why : str
        The paper's words and the reason.
    """

    name: str
    reading: str
    values: tuple[str, ...]
    paper: str
    why: str


@dataclass(frozen=True)
class PlausibleSpace:
    """The declared space: parameters and constraints, the steps and the readings.

    Parameters
    ----------
    parameters : tuple of Parameter
        In the file's order.
    constraints : tuple of Constraint
        In the file's order.
    h_values : tuple of float
        The steps every setting is run at (increasing).
    h_reference : float
        The step of A, at which measured values are shown.
    fixed : tuple of Fixed
        What the paper fixes.
    alternatives : tuple of Alternative
        Readings with reported alternatives.
    robustness_why : str
        Why the steps are what they are.
    """

    parameters: tuple[Parameter, ...]
    constraints: tuple[Constraint, ...]
    h_values: tuple[float, ...] = (5e-4, 1e-3, 2e-3, 4e-3)
    h_reference: float = 1e-3
    fixed: tuple[Fixed, ...] = ()
    alternatives: tuple[Alternative, ...] = ()
    robustness_why: str = ""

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

    def parameter(self, example: str, name: str) -> Parameter:
        """One parameter of an example by name.

        Parameters
        ----------
        example, name : str
            The example and the parameter.

        Returns
        -------
        Parameter
            It.
        """
        for p in self.of(example):
            if p.name == name:
                return p
        raise ValueError(f"name: {example} has no parameter {name!r}")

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
        out = {p.name: p.from_unit(x) for p, x in zip(params, u, strict=True) if not p.upto}
        out.update({p.name: p.from_unit(x, out) for p, x in zip(params, u, strict=True) if p.upto})
        return {p.name: out[p.name] for p in params}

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
        return np.array([p.to_unit(setting[p.name], setting) for p in self.of(example)])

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

    def reading(self, name: str) -> str:
        """The paper's reading of an alternative (``after_capture`` -> ``'track'``).

        Parameters
        ----------
        name : str
            The alternative's name.

        Returns
        -------
        str
            Its reading.
        """
        for a in self.alternatives:
            if a.name == name:
                return a.reading
        raise ValueError(f"name: no alternative {name!r}; expected one of {[a.name for a in self.alternatives]}")


def _check_example(example: str) -> None:
    if example not in EXAMPLES:
        raise ValueError(f"example: expected one of {EXAMPLES}, got {example!r}")


def _parameter(i: int, table: Mapping[str, Any]) -> Parameter:
    where = f"parameters[{i}]"
    allowed = {"name", "examples", "kind", "low", "high", "values", "A", "why", "status", "paper", "upto"}
    unknown = set(table) - allowed
    if unknown:
        raise ValueError(f"{where}: unknown key(s) {sorted(unknown)}; expected some of {sorted(allowed)}")
    for key in ("name", "examples", "kind", "A", "why", "status", "paper"):
        if key not in table:
            raise ValueError(f"{where}: missing {key!r}")
    kind = table["kind"]
    if kind not in KINDS:
        raise ValueError(f"{where}.kind: expected one of {KINDS}, got {describe(kind)}")
    if table["status"] not in ("implied", "open"):
        got = describe(table["status"])
        raise ValueError(f"{where}.status: expected 'implied' or 'open' (a stated value is [[fixed]]), got {got}")
    if not str(table["paper"]).strip():
        raise ValueError(f"{where}.paper: expected the paper's words the value rests on")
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
    upto = str(table.get("upto", ""))
    if upto and (kind == "choice" or upto.split(":")[0] not in UPTO_RULES or len(upto.split(":")) != 2):
        raise ValueError(
            f"{where}.upto: expected RULE:NAME with RULE one of {sorted(UPTO_RULES)}, got {describe(upto)}"
        )
    return Parameter(
        str(table["name"]),
        tuple(examples),
        kind,
        low,
        high,
        values,
        table["A"],
        str(table["why"]),
        str(table["status"]),
        str(table["paper"]),
        upto,
    )


def _robustness(data: Mapping[str, Any]) -> tuple[tuple[float, ...], float, str]:
    table = data.get("robustness")
    if not isinstance(table, Mapping):
        raise ValueError("robustness: expected a table with h, reference and why")
    h = table.get("h")
    if (
        not isinstance(h, list)
        or len(h) < 2
        or any(isinstance(x, bool) or not isinstance(x, int | float) or not x > 0 for x in h)
        or list(h) != sorted(set(h))
    ):
        raise ValueError(f"robustness.h: expected at least two increasing positive steps, got {describe(h)}")
    ref = table.get("reference")
    if ref not in h:
        raise ValueError(f"robustness.reference: expected one of robustness.h {h}, got {describe(ref)}")
    if not str(table.get("why", "")).strip():
        raise ValueError("robustness.why: expected the reason for the steps")
    return tuple(float(x) for x in h), float(ref), str(table["why"])


def _fixed(i: int, t: Mapping[str, Any]) -> Fixed:
    for key in ("name", "value", "status", "paper", "why"):
        if key not in t:
            raise ValueError(f"fixed[{i}]: missing {key!r}")
    if t["status"] not in ("stated", "implied"):
        raise ValueError(f"fixed[{i}].status: expected 'stated' or 'implied', got {describe(t['status'])}")
    return Fixed(str(t["name"]), str(t["value"]), str(t["status"]), str(t["paper"]), str(t["why"]))


def _alternative(i: int, t: Mapping[str, Any]) -> Alternative:
    for key in ("name", "reading", "values", "paper", "why"):
        if key not in t:
            raise ValueError(f"alternatives[{i}]: missing {key!r}")
    values = t["values"]
    if not isinstance(values, list) or not values or t["reading"] in values:
        raise ValueError(
            f"alternatives[{i}].values: expected alternatives other than the reading, got {describe(values)}"
        )
    return Alternative(str(t["name"]), str(t["reading"]), tuple(map(str, values)), str(t["paper"]), str(t["why"]))


def space_from_dict(data: Mapping[str, Any]) -> PlausibleSpace:
    """Validate a parsed space file.

    Parameters
    ----------
    data : mapping
        The TOML document: ``[robustness]``, ``[[alternatives]]``,
        ``[[fixed]]``, ``[[parameters]]`` and ``[[constraints]]``.

    Returns
    -------
    PlausibleSpace
        The space.

    Raises
    ------
    ValueError
        Naming the entry and key at fault.
    """
    allowed = {"parameters", "constraints", "robustness", "fixed", "alternatives"}
    unknown = set(data) - allowed
    if unknown:
        raise ValueError(f"space: unknown key(s) {sorted(unknown)}; expected some of {sorted(allowed)}")
    params = tuple(_parameter(i, t) for i, t in enumerate(data.get("parameters", [])))
    for ex in EXAMPLES:
        names = [p.name for p in params if ex in p.examples]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"parameters: {dup} appear more than once for example {ex}")
        if not names:
            raise ValueError(f"parameters: example {ex} has none")
        for p in params:
            if ex in p.examples and p.upto and p.upto.split(":")[1] not in names:
                raise ValueError(f"parameters: {p.name}.upto names {p.upto.split(':')[1]!r}, not a parameter of {ex}")
    constraints = []
    for i, t in enumerate(data.get("constraints", [])):
        name = t.get("name")
        if name not in CONSTRAINT_RULES:
            raise ValueError(f"constraints[{i}].name: expected one of {sorted(CONSTRAINT_RULES)}, got {describe(name)}")
        examples = t.get("examples", [])
        if not examples or any(e not in EXAMPLES for e in examples):
            raise ValueError(f"constraints[{i}].examples: expected a non-empty list of {EXAMPLES}")
        constraints.append(Constraint(name, tuple(examples), str(t.get("why", ""))))
    h, ref, why = _robustness(data)
    fixed = tuple(_fixed(i, t) for i, t in enumerate(data.get("fixed", [])))
    alternatives = tuple(_alternative(i, t) for i, t in enumerate(data.get("alternatives", [])))
    named = {p.name for p in params}
    for a in alternatives:
        if a.name in named:
            raise ValueError(f"alternatives: {a.name!r} is also a parameter; a reading is not a dimension")
    return PlausibleSpace(params, tuple(constraints), h, ref, fixed, alternatives, why)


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
    return space_from_dict(tomllib.loads((resources.files("tsm_analysis.paper.search") / "space.toml").read_text()))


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
        The target's start, ``(2,)``, at a distance ``R > |miss|`` from the origin.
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


def start_on_line(target: np.ndarray, miss: float, where: float, grown: float, limit: float) -> np.ndarray | None:
    """7.2: a start beyond the origin from `target`, on a line that passes the origin at `miss`.

    Parameters
    ----------
    target : ndarray
        The target's start, ``(2,)``.
    miss : float
        Signed distance at which the line passes the origin (as :func:`start_behind_disc`).
    where : float
        In ``[0, 1]``: from the nearest allowed start, ``max(grown + 0.1, |miss|)``
        from the origin, to the window along the line.
    grown : float
        The origin disc's radius grown by the robot's.
    limit : float
        Half-width of the square the robot's centre must start in.

    Returns
    -------
    ndarray or None
        The start (``|miss|`` capped at :data:`MISS_CAP` of the target's
        distance from the origin, where a line can still pass it); None when
        the line leaves no room before the window.
    """
    R = float(np.hypot(*target))
    miss = math.copysign(min(abs(miss), MISS_CAP * R), miss)
    near = max(grown + WALL_MARGIN, abs(miss))
    far_point = start_behind_disc(target, R + 1.0, miss)
    w = (far_point - target) / float(np.hypot(*(far_point - target)))
    along = _room(target, w, limit)
    foot = math.sqrt(R**2 - miss**2)
    far = math.hypot(max(along - foot, 0.0), miss)
    if not near < far:
        return None
    return start_behind_disc(target, near + float(where) * (far - near), miss)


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


def circle_centre(
    radius: float, offset: float, angle_deg: float, grown: float, robot_radius: float, extra: float = 0.0
) -> np.ndarray:
    """A target circle's centre: `offset` of the room that keeps the circle round the disc and in the window.

    Parameters
    ----------
    radius : float
        The circle's radius.
    offset : float
        Fraction in ``[0, 1]`` of the largest distance of the centre from the
        origin at which the circle still goes round the grown disc (by
        ``WALL_MARGIN``) and lies inside the window.
    angle_deg : float
        Direction of the centre from the origin, degrees.
    grown : float
        The origin disc's radius grown by the robot's.
    robot_radius : float
        The robot's radius.
    extra : float
        Room kept between the circle and the window besides (7.3: :data:`ROOM_73`).

    Returns
    -------
    ndarray
        The centre, ``(2,)`` (the origin when there is no room).
    """
    limit = WINDOW - robot_radius - WALL_MARGIN
    room = max(0.0, min(radius - grown - WALL_MARGIN, limit - radius - extra))
    return offset * room * _unit(math.radians(angle_deg))


def _velocity(s: Mapping[str, Any], k: int) -> tuple[float, float]:
    v = float(s[f"v0_speed{k}"]) * _unit(math.radians(float(s[f"v0_angle{k}"])))
    return (float(v[0]), float(v[1]))


def setting_scenario(
    example: str,
    potential: str,
    setting: Mapping[str, Any],
    h: float | None = None,
    after_capture: str | None = None,
    horizon: float | None = None,
) -> Scenario | None:
    """The scene a setting describes: the built-in ``paper-<example>`` with the open values set.

    Parameters
    ----------
    example : {'7.1', '7.2', '7.3'}
        The example.
    potential : {'paper', 'corrected'}
        ``field.kind``.
    setting : mapping
        Name -> value of every parameter of the example.
    h : float, optional
        The step (default: the space's reference step).
    after_capture : str, optional
        What a robot does after capture (default: the paper's reading, ``track``).
    horizon : float, optional
        The horizon (default: the built-in scenario's).

    Returns
    -------
    Scenario or None
        The validated scene; None when the setting has no scene (a start
        inside an obstacle or outside the window, a robot-2 line of 7.3 that
        cannot cut the disc).
    """
    _check_example(example)
    space = load_space()
    h = space.h_reference if h is None else float(h)
    after_capture = space.reading("after_capture") if after_capture is None else str(after_capture)
    base = _base_scene(example)
    s = dict(setting)
    rr, rho = float(s["robot_radius"]), float(s["disc_radius"])
    limit = WINDOW - rr - WALL_MARGIN
    radii = [float(s["radius1"]), float(s["radius2"])]
    extra = ROOM_73 if example == "7.3" else 0.0
    centres = [
        circle_centre(radii[k], s[f"centre_offset{k + 1}"], s[f"centre_angle{k + 1}"], rho + rr, rr, extra)
        for k in range(2)
    ]
    omegas = [
        (1.0 if s[f"direction{k + 1}"] == "anticlockwise" else -1.0) * float(s[f"speed{k + 1}"]) / radii[k]
        for k in range(2)
    ]
    if example == "7.1":
        phases = [math.radians(s["phase1"]), math.radians(s["phase2"])]
        starts = [(r.position, r.velocity) for r in base.robots]
    elif example == "7.2":
        phases = [math.radians(s["phase1"]), math.radians(s["phase2"])]
        starts = []
        for k, phase in enumerate(phases, start=1):
            t0 = centres[k - 1] + radii[k - 1] * _unit(phase)
            p = start_on_line(t0, s[f"miss{k}"] * rho, s[f"start{k}"], rho + rr, limit)
            if p is None:
                return None
            starts.append((tuple(p), _velocity(s, k)))
    else:
        phase1 = math.radians(s["phase1"])
        phases = [phase1, phase1 + math.pi + math.radians(s["across"])]
        t1 = centres[0] + radii[0] * _unit(phase1)
        t2 = centres[1] + radii[1] * _unit(phases[1])
        r1 = t1 + s["offset"] * _unit(phase1 + math.radians(s["bearing"]))
        if float(np.hypot(*t2)) <= rho + rr or float(np.hypot(*(r1 - t2))) == 0.0:
            return None
        r2 = _robot2_start_73(r1, t2, rho + rr, s["lateral"], s["beyond"], limit)
        if r2 is None:
            return None
        starts = [(tuple(r1), _velocity(s, 1)), (tuple(r2), _velocity(s, 2))]
    robots = tuple(
        dataclasses.replace(
            rob,
            position=tuple(float(x) for x in p),
            velocity=tuple(float(x) for x in v),
            radius=rr,
            target=CircleTarget((float(c[0]), float(c[1])), R, w, phase),
        )
        for rob, (p, v), phase, c, R, w in zip(base.robots, starts, phases, centres, radii, omegas, strict=True)
    )
    capture = float(s["capture_radius"])
    simulation = {"h": h, "capture_radius": capture}
    if horizon is not None:
        simulation["horizon"] = float(horizon)
    try:
        # One validation for the whole scene.
        return base.replace(
            robots=robots,
            discs=(dataclasses.replace(base.discs[0], radius=rho), *base.discs[1:]),
            controller=dataclasses.replace(
                base.controller,
                feedforward=bool(s["feedforward"]),
                after_capture=after_capture,
                hold_radius=capture / 2,
            ),
            field=dataclasses.replace(base.field, kind=potential, wall_distance=str(s["wall_distance"])),
            simulation=dataclasses.replace(base.simulation, **simulation),
        )
    except ValueError:
        return None


def _segment_distance(point: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b - a
    t = min(max(float(np.dot(point - a, ab) / np.dot(ab, ab)), 0.0), 1.0)
    return float(np.hypot(*(a + t * ab - point)))


def _targets_clear(sc: Scenario) -> bool:
    rho = sc.discs[0].radius
    ok = True
    for r in sc.robots:
        c = float(np.hypot(*r.target.centre))
        ok = ok and rho + r.radius < r.target.radius - c and r.target.radius + c + r.radius < WINDOW - WALL_MARGIN
    return ok


def _targets_followable(sc: Scenario) -> bool:
    return all(r.target.omega**2 * r.target.radius <= K_STATED * (1 + 1e-12) for r in sc.robots)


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
    "targets_followable": _targets_followable,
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
    "K_STATED",
    "PATH_WIDTH",
    "STATUSES",
    "WINDOW",
    "Alternative",
    "Constraint",
    "Fixed",
    "Parameter",
    "PlausibleSpace",
    "MISS_CAP",
    "ROOM_73",
    "UPTO_RULES",
    "circle_centre",
    "load_space",
    "setting_scenario",
    "space_from_dict",
    "start_behind_disc",
    "start_on_line",
    "violations",
]
