"""Every scenario field checks its type, from TOML and from the dataclasses alike."""

import dataclasses
import re
import tomllib

import numpy as np
import pytest

from tsm_analysis.core.targets import TARGET_KINDS, CircleTarget, LineTarget, StationaryTarget, WaypointTarget
from tsm_analysis.scenario import (
    ControllerSpec,
    DiscSpec,
    EstimatorSpec,
    FieldSpec,
    RobotSpec,
    Scenario,
    SimulationSpec,
    WallSpec,
    load_scenario,
    scenario_from_dict,
)
from tsm_analysis.scenario.validate import FIELD_TYPES

BASE = """\
name = "t"
description = "typed"
[controller]
K = 1.0
m = 3
n = 5
[field]
kind = "paper"
[simulation]
h = 0.001
horizon = 1.0
[[robots]]
name = "robot1"
position = [1.0, 1.0]
velocity = [0.0, 0.0]
radius = 0.0
[robots.target]
kind = "circle"
centre = [0.0, 0.0]
radius = 3.0
omega = 0.5
[robots.estimator]
kind = "oracle"
[[discs]]
centre = [-2.0, -2.0]
radius = 0.5
[[walls]]
point = [6.0, 0.0]
normal = [-1.0, 0.0]
"""


def edit(text: str, header: str, key: str, literal: str) -> str:
    """`text` with ``key = literal`` in the section under `header` ('' for the top)."""
    lines = text.splitlines()
    start = 0 if header == "" else lines.index(header) + 1
    stop = next((k for k in range(start, len(lines)) if lines[k].startswith("[")), len(lines))
    for k in range(start, stop):
        if lines[k].startswith(f"{key} ="):
            lines[k] = f"{key} = {literal}"
            break
    else:
        lines.insert(start, f"{key} = {literal}")
    return "\n".join(lines) + "\n"


def with_target(table: str) -> str:
    """BASE with the robot's target replaced by `table` (the lines under ``[robots.target]``)."""
    head, rest = BASE.split("[robots.target]\n")
    return head + "[robots.target]\n" + table + "\n[robots.estimator]\n" + rest.split("[robots.estimator]\n")[1]


# (section header, key, TOML literal, field the message must start with)
TOML_FIELDS = [
    ("", "name", "5", "name"),
    ("", "description", '["a"]', "description"),
    ("[controller]", "K", '"1.5"', "controller.K"),
    ("[controller]", "K", "true", "controller.K"),
    ("[controller]", "m", '"3"', "controller.m"),
    ("[controller]", "m", "3.0", "controller.m"),
    ("[controller]", "n", "true", "controller.n"),
    ("[controller]", "switching", "5", "controller.switching"),
    ("[controller]", "phi", '"0.1"', "controller.phi"),
    ("[controller]", "feedforward", '"false"', "controller.feedforward"),
    ("[controller]", "allow_singular", '"false"', "controller.allow_singular"),
    ("[controller]", "allow_singular", "0", "controller.allow_singular"),
    ("[controller]", "hold_radius", '"1e-4"', "controller.hold_radius"),
    ("[field]", "kind", "1", "field.kind"),
    ("[field]", "beta_r", '"1"', "field.beta_r"),
    ("[field]", "lam", "true", "field.lam"),
    ("[field]", "wall_distance", "2", "field.wall_distance"),
    ("[field]", "grad_tolerance", '"0"', "field.grad_tolerance"),
    ("[field]", "b_scaling", "false", "field.b_scaling"),
    ("[field]", "scaling_distance", "[1.0]", "field.scaling_distance"),
    ("[simulation]", "mode", "1", "simulation.mode"),
    ("[simulation]", "h", '"fast"', "simulation.h"),
    ("[simulation]", "horizon", '"1"', "simulation.horizon"),
    ("[simulation]", "capture_radius", "true", "simulation.capture_radius"),
    ("[simulation]", "trap_tolerance", '"0.1"', "simulation.trap_tolerance"),
    ("[simulation]", "solver", "45", "simulation.solver"),
    ("[[robots]]", "name", "5", "robots[0].name"),
    ("[[robots]]", "position", "[true, false]", "robots[0].position"),
    ("[[robots]]", "position", '["1", "2"]', "robots[0].position"),
    ("[[robots]]", "position", '"1, 1"', "robots[0].position"),
    ("[[robots]]", "velocity", '[0.0, "0"]', "robots[0].velocity"),
    ("[[robots]]", "radius", '"0"', "robots[0].radius"),
    ("[robots.target]", "centre", "[0.0, true]", "robots[0].target.centre"),
    ("[robots.target]", "radius", '"3"', "robots[0].target.radius"),
    ("[robots.target]", "omega", '"0.5"', "robots[0].target.omega"),
    ("[robots.target]", "phase", "false", "robots[0].target.phase"),
    ("[robots.estimator]", "kind", "1", "robots[0].estimator.kind"),
    ("[robots.estimator]", "process_noise", '"1"', "robots[0].estimator.process_noise"),
    ("[robots.estimator]", "measurement_std", "true", "robots[0].estimator.measurement_std"),
    ("[robots.estimator]", "seed", "1.5", "robots[0].estimator.seed"),
    ("[robots.estimator]", "seed", "true", "robots[0].estimator.seed"),
    ("[robots.estimator]", "dropout_windows", '[[0.5, "0.7"]]', r"robots[0].estimator.dropout_windows[0]"),
    ("[robots.estimator]", "dropout_windows", "5", "robots[0].estimator.dropout_windows"),
    ("[robots.estimator]", "line_of_sight", '"no"', "robots[0].estimator.line_of_sight"),
    ("[robots.estimator]", "line_of_sight", '"false"', "robots[0].estimator.line_of_sight"),
    ("[robots.estimator]", "velocity_std", '"1"', "robots[0].estimator.velocity_std"),
    ("[robots.estimator]", "acceleration_std", "[1.0]", "robots[0].estimator.acceleration_std"),
    ("[robots.estimator]", "initial_covariance", '"eye"', "robots[0].estimator.initial_covariance"),
    ("[robots.estimator]", "initial_covariance", "[1, 1, true, 1]", "robots[0].estimator.initial_covariance"),
    ("[robots.estimator]", "h", '"0.001"', "robots[0].estimator.h"),
    ("[[discs]]", "centre", '[0.0, "0"]', "discs[0].centre"),
    ("[[discs]]", "radius", '"0.5"', "discs[0].radius"),
    ("[[discs]]", "lam", '"1"', "discs[0].lam"),
    ("[[walls]]", "point", '["6", 0.0]', "walls[0].point"),
    ("[[walls]]", "normal", "[-1.0, false]", "walls[0].normal"),
    ("[[walls]]", "lam", "true", "walls[0].lam"),
]

# Targets of the other kinds, each with one field of the wrong type.
TOML_TARGETS = [
    ('kind = "stationary"\nposition = "origin"', "robots[0].target.position"),
    ('kind = "line"\nstart = [0.0, "0"]\nvelocity = [1.0, 0.0]', "robots[0].target.start"),
    ('kind = "line"\nstart = [0.0, 0.0]\nvelocity = true', "robots[0].target.velocity"),
    ('kind = "waypoints"\npoints = [[0.0, 0.0], [1.0, "1"]]\ntimes = [0.0, 1.0]', "robots[0].target.points[1]"),
    ('kind = "waypoints"\npoints = 5\ntimes = [0.0, 1.0]', "robots[0].target.points"),
    ('kind = "waypoints"\npoints = [[0.0, 0.0], [1.0, 1.0]]\ntimes = [0.0, "1"]', "robots[0].target.times[1]"),
    ("kind = 5", "robots[0].target.kind"),
    ('kind = "circle"\ncentre = [0.0, 0.0]\nradius = 3.0', "robots[0].target"),
]

ROBOT = '[[robots]]\nposition = [1.0, 1.0]\n[robots.target]\nkind = "stationary"\nposition = [0.0, 0.0]\n'

# Whole documents whose structure is wrong: (TOML text, the message, as a regex).
TOML_STRUCTURE = [
    (
        '[robots]\nname = "a"\nposition = [1.0, 1.0]\n',
        r"^robots: expected an array of tables \[\[robots\]\] .*got a single table \[robots\]",
    ),
    ("robots = 5\n", r"^robots: expected an array of tables \[\[robots\]\] .*got 5 \(int\)"),
    ("robots = [1, 2]\n", r"^robots\[0\]: expected a table .*got 1 \(int\)"),
    ("discs = 3\n" + ROBOT, r"^discs: expected an array of tables \[\[discs\]\] .*got 3 \(int\)"),
    ('walls = "none"\n' + ROBOT, r"^walls: expected an array of tables \[\[walls\]\]"),
    ("[discs]\ncentre = [0.0, 0.0]\nradius = 1.0\n" + ROBOT, r"^discs: .*got a single table \[discs\]"),
    ("controller = 5\n" + ROBOT, r"^controller: expected a table \[controller\], got 5 \(int\)"),
    ("[[controller]]\nK = 1.0\n" + ROBOT, r"^controller: expected one table \[controller\], got an array"),
    ('field = "paper"\n' + ROBOT, r"^field: expected a table \[field\]"),
    ("simulation = [1]\n" + ROBOT, r"^simulation: expected one table \[simulation\]"),
    ('[[robots]]\nposition = [1.0, 1.0]\ntarget = "circle"\n', r"^robots\[0\]\.target: expected a table"),
    (ROBOT + '[[robots.estimator]]\nkind = "kf-cv"\n', r"^robots\[0\]\.estimator: expected one table"),
    ('[[robots]]\n[robots.target]\nkind = "stationary"\nposition = [0.0, 0.0]\n', r"^robots\[0\]\.position: every"),
]


def _load_text(text: str, tmp_path):
    return scenario_from_dict(tomllib.loads(text))


def _load_file(text: str, tmp_path):
    path = tmp_path / "scene.toml"
    path.write_text(text)
    return load_scenario(path)


LOADERS = pytest.mark.parametrize("load", [_load_text, _load_file], ids=["dict", "file"])


def test_the_base_document_is_valid(tmp_path):
    sc = _load_file(BASE, tmp_path)
    assert sc == _load_text(BASE, tmp_path) and sc.description == "typed"


@LOADERS
@pytest.mark.parametrize(("header", "key", "literal", "field"), TOML_FIELDS)
def test_toml_field_of_the_wrong_type_is_named(load, tmp_path, header, key, literal, field):
    with pytest.raises(ValueError, match="^" + re.escape(field) + ": expected "):
        load(edit(BASE, header, key, literal), tmp_path)


@LOADERS
@pytest.mark.parametrize(("table", "field"), TOML_TARGETS)
def test_toml_target_field_of_the_wrong_type_is_named(load, tmp_path, table, field):
    with pytest.raises(ValueError, match="^" + re.escape(field) + ": "):
        load(with_target(table), tmp_path)


@LOADERS
@pytest.mark.parametrize(("text", "message"), TOML_STRUCTURE)
def test_toml_structure_errors_say_what_was_expected(load, tmp_path, text, message):
    with pytest.raises(ValueError, match=message):
        load(text, tmp_path)


def test_the_type_message_shows_the_value_and_its_type():
    with pytest.raises(ValueError) as info:
        scenario_from_dict(tomllib.loads(edit(BASE, "[controller]", "K", '"1.5"')))
    assert str(info.value) == "controller.K: expected a number, got '1.5' (str)"


def test_integers_stand_for_floats():
    # BASE with every whole-number float written as a TOML integer: the same scene.
    as_ints = BASE
    for text, whole in [("1.0", "1"), ("0.0", "0"), ("3.0", "3"), ("-2.0", "-2"), ("6.0", "6")]:
        as_ints = re.sub(rf"(?<![\d.]){re.escape(text)}(?![\d])", whole, as_ints)
    assert "K = 1\n" in as_ints and "centre = [-2, -2]" in as_ints and "h = 0.001" in as_ints
    assert scenario_from_dict(tomllib.loads(as_ints)) == scenario_from_dict(tomllib.loads(BASE))


def test_a_byte_order_mark_is_accepted(tmp_path):
    plain, marked = tmp_path / "plain.toml", tmp_path / "marked.toml"
    plain.write_text(BASE, encoding="utf-8")
    marked.write_bytes(b"\xef\xbb\xbf" + BASE.encode("utf-8"))
    assert load_scenario(marked) == load_scenario(plain)


def test_a_file_that_is_not_utf8_is_named(tmp_path):
    path = tmp_path / "latin.toml"
    path.write_bytes(BASE.replace('"typed"', '"caf\xe9"').encode("latin-1"))
    with pytest.raises(ValueError, match="^name_or_path: .*latin.toml is not UTF-8"):
        load_scenario(path)


TARGET = StationaryTarget((0.0, 0.0))
GOOD_ROBOT = RobotSpec("robot1", (1.0, 1.0), (0.0, 0.0), TARGET)


def scene(robot: RobotSpec = GOOD_ROBOT, **changes) -> Scenario:
    """A valid one-robot scene, with `robot` and top-level `changes`."""
    fields = {
        "name": "t",
        "robots": (robot,),
        "discs": (DiscSpec((-2.0, -2.0), 0.5),),
        "walls": (WallSpec((6.0, 0.0), (-1.0, 0.0)),),
        "simulation": SimulationSpec(h=1e-3, horizon=1.0),
    }
    return Scenario(**{**fields, **changes})


def robot(**changes) -> RobotSpec:
    return dataclasses.replace(GOOD_ROBOT, **changes)


# (how to build the scene, the field the message must start with)
DATACLASS_FIELDS = [
    (lambda: scene(name=5), "name"),
    (lambda: scene(description=None), "description"),
    (lambda: scene(robots=("robot1",)), "robots[0]"),
    (lambda: scene(discs=((0.0, 0.0, 1.0),)), "discs[0]"),
    (lambda: scene(walls=(None,)), "walls[0]"),
    (lambda: scene(controller=None), "controller"),
    (lambda: scene(field="paper"), "field"),
    (lambda: scene(simulation={"h": 1e-3}), "simulation"),
    (lambda: scene(controller=ControllerSpec(K="1")), "controller.K"),
    (lambda: scene(controller=ControllerSpec(K=True)), "controller.K"),
    (lambda: scene(controller=ControllerSpec(m=3.0)), "controller.m"),
    (lambda: scene(controller=ControllerSpec(n="5")), "controller.n"),
    (lambda: scene(controller=ControllerSpec(switching=None)), "controller.switching"),
    (lambda: scene(controller=ControllerSpec(phi="0.1")), "controller.phi"),
    (lambda: scene(controller=ControllerSpec(feedforward="false")), "controller.feedforward"),
    (lambda: scene(controller=ControllerSpec(allow_singular=1)), "controller.allow_singular"),
    (lambda: scene(controller=ControllerSpec(hold_radius="1e-4")), "controller.hold_radius"),
    (lambda: scene(field=FieldSpec(kind=1)), "field.kind"),
    (lambda: scene(field=FieldSpec(beta_r="1")), "field.beta_r"),
    (lambda: scene(field=FieldSpec(lam=True)), "field.lam"),
    (lambda: scene(field=FieldSpec(wall_distance=2.0)), "field.wall_distance"),
    (lambda: scene(field=FieldSpec(grad_tolerance=None)), "field.grad_tolerance"),
    (lambda: scene(field=FieldSpec(b_scaling=False)), "field.b_scaling"),
    (lambda: scene(field=FieldSpec(scaling_distance=[1.0])), "field.scaling_distance"),
    (lambda: scene(simulation=SimulationSpec(mode=0)), "simulation.mode"),
    (lambda: scene(simulation=SimulationSpec(h="0.001")), "simulation.h"),
    (lambda: scene(simulation=SimulationSpec(horizon="1")), "simulation.horizon"),
    (lambda: scene(simulation=SimulationSpec(capture_radius=np.bool_(True))), "simulation.capture_radius"),
    (lambda: scene(simulation=SimulationSpec(trap_tolerance="0.1")), "simulation.trap_tolerance"),
    (lambda: scene(simulation=SimulationSpec(solver=None)), "simulation.solver"),
    (lambda: scene(robot(name=5)), "robots[0].name"),
    (lambda: scene(robot(position=("1", "1"))), "robots[0].position"),
    (lambda: scene(robot(position=np.array([True, False]))), "robots[0].position"),
    (lambda: scene(robot(velocity="ab")), "robots[0].velocity"),
    (lambda: scene(robot(radius=None)), "robots[0].radius"),
    (lambda: scene(robot(target=(0.0, 0.0))), "robots[0].target"),
    (lambda: scene(robot(target=StationaryTarget(("0", "0")))), "robots[0].target.position"),
    (lambda: scene(robot(target=CircleTarget((0.0, 0.0), 3.0, "0.5"))), "robots[0].target.omega"),
    (lambda: scene(robot(target=LineTarget((0.0, 0.0), (1.0, True)))), "robots[0].target.velocity"),
    (lambda: scene(robot(target=WaypointTarget(((0, 0), (1, 1)), ("0", "1")))), "robots[0].target.times[0]"),
    (lambda: scene(robot(estimator=None)), "robots[0].estimator"),
    (lambda: scene(robot(estimator=EstimatorSpec(kind=None))), "robots[0].estimator.kind"),
    (lambda: scene(robot(estimator=EstimatorSpec(seed=1.0))), "robots[0].estimator.seed"),
    (lambda: scene(robot(estimator=EstimatorSpec(process_noise="1"))), "robots[0].estimator.process_noise"),
    (lambda: scene(robot(estimator=EstimatorSpec(line_of_sight="no"))), "robots[0].estimator.line_of_sight"),
    (lambda: scene(robot(estimator=EstimatorSpec(h="0.001"))), "robots[0].estimator.h"),
    (
        lambda: scene(robot(estimator=EstimatorSpec(dropout_windows=[(0.5, None)]))),
        "robots[0].estimator.dropout_windows[0]",
    ),
    (lambda: scene(discs=(DiscSpec((-2.0, -2.0), "0.5"),)), "discs[0].radius"),
    (lambda: scene(discs=(DiscSpec((-2.0, -2.0), 0.5, lam="1"),)), "discs[0].lam"),
    (lambda: scene(walls=(WallSpec((6.0, 0.0), (-1.0, False)),)), "walls[0].normal"),
    (lambda: scene(walls=(WallSpec(("6", 0.0), (-1.0, 0.0)),)), "walls[0].point"),
]


@pytest.mark.parametrize(("build", "field"), DATACLASS_FIELDS)
def test_dataclass_field_of_the_wrong_type_is_a_value_error_naming_it(build, field):
    with pytest.raises(ValueError, match="^" + re.escape(field) + ": expected "):
        build()


def test_numpy_numbers_are_numbers():
    rob = robot(position=np.array([1.0, 1.0]), velocity=(np.float64(0.0), np.int64(0)), radius=np.float32(0.0))
    sc = scene(rob, controller=ControllerSpec(K=np.float64(2.0), m=np.int64(3), n=np.int64(5)))
    assert sc.controller.K == 2.0 and sc.controller.m == 3
    assert scene(rob).robots[0].radius == 0.0


def test_every_dataclass_field_has_a_type_rule():
    # A field added to a spec without a type rule would go unchecked.
    classes = [Scenario, RobotSpec, EstimatorSpec, DiscSpec, WallSpec, ControllerSpec, FieldSpec, SimulationSpec]
    for cls in classes + list(TARGET_KINDS.values()):
        assert set(FIELD_TYPES[cls]) == {f.name for f in dataclasses.fields(cls)}, cls.__name__
