"""tsm-analysis: finite-time tracking with obstacle avoidance by terminal sliding modes.

A toolkit around Stonier & Stonier (2004): the control law and potential as
pure numpy functions (:mod:`tsm_analysis.core`), python-control blocks
(:mod:`tsm_analysis.blocks`), scenarios as data, simulation and theory.
"""

from tsm_analysis.results import SimulationResult
from tsm_analysis.scenario import Scenario, builtin_scenarios, load_scenario
from tsm_analysis.simulate import closed_loop, simulate

__version__ = "0.1.0"

__all__ = ["Scenario", "SimulationResult", "builtin_scenarios", "closed_loop", "load_scenario", "simulate"]
