"""One schema: the field checks come from the dataclasses' annotations, and the rules only check."""

import dataclasses
import math

import numpy as np
import pytest

from tsm_analysis.core.baselines import KhatibGains, PDGains
from tsm_analysis.core.mpc import MPCSettings
from tsm_analysis.core.targets import CircleTarget, LineTarget, StationaryTarget, WaypointTarget
from tsm_analysis.scenario import (
    ActuatorSpec,
    ControllerSpec,
    DiscSpec,
    DisturbanceSpec,
    EstimatorSpec,
    FieldSpec,
    FilterSpec,
    RobotSpec,
    Scenario,
    ScenarioError,
    SimulationSpec,
    UserError,
    WallSpec,
)
from tsm_analysis.scenario.spec import SCENE_RULES
from tsm_analysis.scenario.validate import FIELD_TYPES, field_kind, field_types

#: The table the rules checked against when it was written by hand: the derivation must give it back.
WRITTEN_BY_HAND = {
    Scenario: {
        "name": "str", "robots": (RobotSpec,), "discs": (DiscSpec,), "walls": (WallSpec,),
        "controller": ControllerSpec, "field": FieldSpec, "simulation": SimulationSpec, "description": "str",
    },
    RobotSpec: {
        "name": "str", "position": "pair", "velocity": "pair", "target": "target", "radius": "number",
        "estimator": EstimatorSpec, "actuator": ActuatorSpec, "disturbance": DisturbanceSpec,
    },
    ActuatorSpec: {"u_max": "number?", "saturation": "str", "rate_max": "number?", "lag": "number", "delay": "integer"},
    DisturbanceSpec: {"kind": "str", "value": "pair", "bound": "number", "hold": "number", "seed": "integer"},
    EstimatorSpec: {
        "kind": "str", "process_noise": "number", "measurement_std": "number", "seed": "integer",
        "dropout_windows": "pairs", "line_of_sight": "bool", "velocity_std": "number", "acceleration_std": "number",
        "initial_covariance": "matrix?", "h": "number?",
    },
    DiscSpec: {"centre": "pair", "radius": "number", "lam": "number?"},
    WallSpec: {"point": "pair", "normal": "pair", "lam": "number?"},
    ControllerSpec: {
        "K": "number", "m": "integer", "n": "integer", "switching": "str", "phi": "number", "feedforward": "bool",
        "allow_singular": "bool", "hold_radius": "number?", "after_capture": "str", "surface": "str",
        "alpha": "number", "twisting_gain": "number", "twisting_bound": "number", "method": "str", "pd": PDGains,
        "khatib": KhatibGains, "mpc": MPCSettings, "filter": FilterSpec,
    },
    PDGains: {"kp": "number", "kd": "number"},
    KhatibGains: {"kp": "number", "kd": "number", "eta": "number", "influence": "number"},
    MPCSettings: {
        "horizon": "integer", "step": "number", "position_weight": "number", "velocity_weight": "number",
        "control_weight": "number", "terminal_weight": "number", "margin": "number", "max_iterations": "integer",
    },
    FilterSpec: {"kind": "str", "k0": "number", "k1": "number", "slack_weight": "number"},
    FieldSpec: {
        "kind": "str", "beta_r": "number", "lam": "number", "wall_distance": "str", "grad_tolerance": "number",
        "b_scaling": "str", "scaling_distance": "number",
    },
    SimulationSpec: {
        "mode": "str", "h": "number", "horizon": "number", "capture_radius": "number", "trap_tolerance": "number",
        "solver": "str", "rtol": "number", "atol": "number", "divergence_limit": "number",
        "max_memory_mb": "number", "dwell": "number?",
    },
    StationaryTarget: {"position": "pair"},
    CircleTarget: {"centre": "pair", "radius": "number", "omega": "number", "phase": "number"},
    LineTarget: {"start": "pair", "velocity": "pair"},
    WaypointTarget: {"points": "pairs", "times": "numbers"},
}  # fmt: skip


def test_the_field_types_derived_from_the_annotations_are_the_table_once_written_by_hand():
    assert set(FIELD_TYPES) == set(WRITTEN_BY_HAND)
    for cls, kinds in WRITTEN_BY_HAND.items():
        # In field order: the first field of the wrong type is the one a message names.
        assert list(FIELD_TYPES[cls].items()) == list(kinds.items()), cls.__name__


def test_a_field_added_to_a_spec_class_is_checked_with_no_other_edit():
    @dataclasses.dataclass(frozen=True)
    class Extra:
        gain: float = 1.0
        steps: int | None = None
        filter: FilterSpec = FilterSpec()

    assert field_types(Extra) == {
        Extra: {"gain": "number", "steps": "integer?", "filter": FilterSpec},
        FilterSpec: FIELD_TYPES[FilterSpec],
    }


def test_an_annotation_without_a_check_is_refused():
    with pytest.raises(TypeError, match="no field check"):
        field_kind(dict[str, float])
    with pytest.raises(TypeError, match="no field check"):
        field_kind(int | str)


def _scene(**wall):
    robot = RobotSpec("robot1", (1.0, 1.0), (0.0, 0.0), StationaryTarget((0.0, 0.0)))
    return Scenario("s", (robot,), walls=(WallSpec(**{"point": (5.0, 0.0), **wall}),))


def test_a_wall_builds_its_unit_normal_and_the_rules_leave_the_scene_as_built():
    wall = WallSpec((5.0, 0.0), (-3, 4))
    assert wall.normal == (-0.6, 0.8) and all(type(c) is float for c in wall.normal)
    assert WallSpec((0.0, 0.0), np.array([0.0, -2.0])).normal == (0.0, -1.0)
    sc = _scene(normal=(-2.0, 0.0))
    walls = sc.walls
    for rule in SCENE_RULES:
        rule(sc)
    assert sc.walls is walls and sc.walls[0].normal == (-1.0, 0.0)


@pytest.mark.parametrize(
    ("normal", "message"),
    [
        ((0, 0), r"walls\[0\].normal: expected a non-zero vector, got \[0, 0\]"),
        ((math.inf, 0.0), r"walls\[0\].normal: expected finite numbers, got \[inf, 0.0\]"),
        ((True, 1.0), r"walls\[0\].normal: expected two numbers \[x, y\], got \(True, 1.0\) \(tuple\)"),
    ],
)
def test_a_normal_the_wall_cannot_scale_is_kept_as_given_and_refused_by_name(normal, message):
    assert WallSpec((0.0, 0.0), normal).normal is normal
    with pytest.raises(ScenarioError, match="^" + message + "$"):
        _scene(normal=normal)


def test_scene_errors_are_user_errors_and_value_errors():
    assert issubclass(ScenarioError, UserError) and issubclass(UserError, ValueError)
    with pytest.raises(ScenarioError, match=r"^controller.K: expected a number > 0, got -1.0$"):
        _scene(normal=(-1.0, 0.0)).replace(controller={"K": -1.0})
