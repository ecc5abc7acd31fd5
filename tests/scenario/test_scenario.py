import dataclasses
import math
import tomllib

import numpy as np
import pytest

from tsm_analysis import load_scenario
from tsm_analysis.core.targets import CircleTarget, StationaryTarget
from tsm_analysis.scenario import (
    ControllerSpec,
    DiscSpec,
    RobotSpec,
    Scenario,
    SimulationSpec,
    SingularExponentWarning,
    WallSpec,
    builtin_scenarios,
    scenario_from_dict,
)
from tsm_analysis.scenario.plan import controller_gains, initial_clearance, robot_obstacles

BASE = """
name = "t"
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
[robots.target]
kind = "circle"
centre = [0.0, 0.0]
radius = 3.0
omega = 0.5
[[discs]]
centre = [-2.0, -2.0]
radius = 0.5
[[walls]]
point = [6.0, 0.0]
normal = [-1.0, 0.0]
"""


def doc(**edits):
    data = tomllib.loads(BASE)
    for path, value in edits.items():
        node = data
        keys = path.split("__")
        for k in keys[:-1]:
            node = node[int(k)] if k.isdigit() else node[k]
        node[keys[-1]] = value
    return data


def test_builtins_load():
    assert {"directionless", "disc"} <= set(builtin_scenarios())
    sc = load_scenario("directionless")
    assert sc.field.kind == "directionless" and sc.robots[0].target == StationaryTarget((0.0, 0.0))
    disc = load_scenario("disc")
    assert len(disc.discs) == 1 and isinstance(disc.robots[0].target, CircleTarget)


def test_load_from_path(tmp_path):
    path = tmp_path / "mine.toml"
    path.write_text(BASE)
    sc = load_scenario(path)
    assert sc.name == "t" and sc.walls[0].normal == (-1.0, 0.0)
    assert load_scenario(str(path)) == sc


def test_wall_normal_is_normalised():
    sc = scenario_from_dict(doc(walls__0__normal=[-3.0, 0.0]))
    assert sc.walls[0].normal == (-1.0, 0.0)


@pytest.mark.parametrize(
    "edits, field",
    [
        ({"controller__m": 5}, "controller.n"),
        ({"controller__m": 6}, "controller.n"),
        ({"controller__m": 2.5}, "controller.m"),
        ({"controller__n": 5.0}, "controller.n"),
        ({"controller__K": 0.0}, "controller.K"),
        ({"controller__K": -1.0}, "controller.K"),
        ({"controller__K": math.nan}, "controller.K"),
        ({"controller__switching": "relay"}, "controller.switching"),
        ({"simulation__h": 0.0}, "simulation.h"),
        ({"simulation__h": -1e-3}, "simulation.h"),
        ({"simulation__horizon": math.inf}, "simulation.horizon"),
        ({"simulation__divergence_limit": 0.0}, "simulation.divergence_limit"),
        ({"simulation__capture_radius": 0.0}, "simulation.capture_radius"),
        ({"simulation__solver": "Radau"}, "simulation.solver"),
        ({"simulation__mode": "continuous"}, "controller.switching"),
        ({"field__kind": "harmonic"}, "field.kind"),
        ({"field__lam": -0.1}, "field.lam"),
        ({"field__wall_distance": "cube"}, "field.wall_distance"),
        ({"robots__0__position": [2.0, math.nan]}, r"robots\[0\].position"),
        ({"robots__0__position": [-2.2, -2.0]}, r"robots\[0\].position"),
        ({"robots__0__position": [7.0, 0.0]}, r"robots\[0\].position"),
        ({"robots__0__position": [1.0, 2.0, 3.0]}, r"robots\[0\].position"),
        ({"robots__0__velocity": [math.inf, 0.0]}, r"robots\[0\].velocity"),
        ({"robots__0__radius": -1.0}, r"robots\[0\].radius"),
        ({"robots__0__name": "robot.1"}, r"robots\[0\].name"),
        ({"robots__0__target": {"kind": "spiral"}}, r"robots\[0\].target.kind"),
        ({"robots__0__target": {"kind": "circle", "centre": [0, 0], "radius": -1.0, "omega": 1.0}}, "radius"),
        ({"robots__0__target": {"kind": "stationary", "position": [0, 0], "speed": 1}}, r"robots\[0\].target"),
        ({"discs__0__radius": 0.0}, r"discs\[0\].radius"),
        ({"walls__0__normal": [0.0, 0.0]}, r"walls\[0\].normal"),
        ({"controller__gain": 2.0}, "controller"),
        ({"extra": 1}, "scenario"),
    ],
)
def test_bad_input_names_the_field(edits, field):
    with pytest.raises(ValueError, match=field):
        scenario_from_dict(doc(**edits))


def test_singular_exponents_need_opt_in_and_warn():
    with pytest.raises(ValueError, match="allow_singular"):
        scenario_from_dict(doc(controller__m=2, controller__n=4))
    with pytest.warns(SingularExponentWarning):
        sc = scenario_from_dict(doc(controller__m=2, controller__n=4, controller__allow_singular=True))
    assert sc.controller.m == 2


def test_robots_overlapping_each_other_are_refused():
    target = StationaryTarget((0.0, 0.0))
    with pytest.raises(ValueError, match=r"robots\[0\].position"):
        Scenario(
            "two", (RobotSpec("a", (1.0, 1.0), (0, 0), target, 0.5), RobotSpec("b", (1.5, 1.0), (0, 0), target, 0.5))
        )


def test_replace_revalidates():
    sc = load_scenario("disc")
    with pytest.raises(ValueError, match="controller.K"):
        sc.replace(controller=dataclasses.replace(sc.controller, K=-2.0))


def test_configuration_space_inflation():
    target = StationaryTarget((0.0, 0.0))
    sc = Scenario(
        "c",
        (RobotSpec("a", (3.0, 0.0), (0, 0), target, 0.25), RobotSpec("b", (-3.0, 0.0), (0, 0), target, 0.5)),
        discs=(DiscSpec((0.0, 3.0), 1.0),),
        walls=(WallSpec((6.0, 0.0), (-1.0, 0.0)),),
        controller=ControllerSpec(),
        simulation=SimulationSpec(h=1e-3, horizon=1.0),
    )
    obs = robot_obstacles(sc, 0)
    np.testing.assert_allclose(obs.disc_radii, [1.25])
    np.testing.assert_allclose(obs.mobile_radii, [0.75])
    np.testing.assert_allclose(obs.wall_points, [[5.75, 0.0]])
    assert initial_clearance(sc, 0) == pytest.approx(2.75)


def test_hold_radius_defaults_to_the_sampling_scale_and_must_sit_inside_capture():
    sc = scenario_from_dict(doc())
    assert sc.hold_radius == pytest.approx(30 * 1.0 * 1e-3**2)
    assert controller_gains(sc).hold_radius == sc.hold_radius
    with pytest.raises(ValueError, match="simulation.capture_radius"):
        scenario_from_dict(doc(simulation__h=0.01))
    with pytest.raises(ValueError, match="controller.hold_radius"):
        scenario_from_dict(doc(controller__hold_radius=0.01))
    assert scenario_from_dict(doc(controller__hold_radius=1e-4)).hold_radius == 1e-4


def test_unknown_builtin():
    with pytest.raises(ValueError, match="name_or_path"):
        load_scenario("no-such-scene")
    with pytest.raises(FileNotFoundError, match="name_or_path: no scenario file at 'missing.toml'"):
        load_scenario("missing.toml")


def test_a_folder_is_not_a_scenario_file(tmp_path):
    folder = tmp_path / "scene.toml"
    folder.mkdir()
    with pytest.raises(IsADirectoryError, match="is a folder"):
        load_scenario(folder)
