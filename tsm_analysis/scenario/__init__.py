"""Scenarios as data: the dataclasses, their rules, TOML files, the scene builder.

* :mod:`~tsm_analysis.scenario.spec`: the dataclasses (:class:`Scenario` and its parts);
* :mod:`~tsm_analysis.scenario.validate`: the rules every scene is checked against;
* :mod:`~tsm_analysis.scenario.errors`: :class:`ScenarioError`, what they raise, under
  :class:`UserError`, every error of the user's input;
* :mod:`~tsm_analysis.scenario.values`: what a field's value is (a number, a pair);
* :mod:`~tsm_analysis.scenario.loading`: TOML files and the built-in scenes;
* :mod:`~tsm_analysis.scenario.writing`: scenes back to TOML files;
* :mod:`~tsm_analysis.scenario.plan`: a scene to the core objects the engines run;
* :mod:`~tsm_analysis.scenario.edit`, :mod:`~tsm_analysis.scenario.library`:
  changing scenes and scenes the studies are built from.
"""

from tsm_analysis.scenario import validate as _validate  # noqa: F401  (registers the rules)
from tsm_analysis.scenario.errors import ScenarioError, UserError
from tsm_analysis.scenario.loading import as_scenario, builtin_scenarios, load_scenario, scenario_from_dict
from tsm_analysis.scenario.spec import (
    AFTER_CAPTURE,
    DWELL_FRACTION,
    ESTIMATOR_KINDS,
    FILTER_KINDS,
    HOLD_FACTOR,
    METHODS,
    MODES,
    SOLVERS,
    WALL_DISTANCES,
    ActuatorSpec,
    ControllerSpec,
    DiscSpec,
    DisturbanceSpec,
    EstimatorSpec,
    FieldSpec,
    FilterSpec,
    RobotSpec,
    Scenario,
    SimulationSpec,
    SingularExponentWarning,
    WallSpec,
)
from tsm_analysis.scenario.writing import scenario_to_dict, scenario_to_toml, write_scenario

__all__ = [
    "AFTER_CAPTURE",
    "DWELL_FRACTION",
    "ESTIMATOR_KINDS",
    "FILTER_KINDS",
    "HOLD_FACTOR",
    "METHODS",
    "MODES",
    "SOLVERS",
    "ScenarioError",
    "WALL_DISTANCES",
    "ActuatorSpec",
    "ControllerSpec",
    "DiscSpec",
    "DisturbanceSpec",
    "EstimatorSpec",
    "FieldSpec",
    "FilterSpec",
    "RobotSpec",
    "Scenario",
    "SimulationSpec",
    "SingularExponentWarning",
    "UserError",
    "WallSpec",
    "as_scenario",
    "builtin_scenarios",
    "load_scenario",
    "scenario_from_dict",
    "scenario_to_dict",
    "scenario_to_toml",
    "write_scenario",
]
