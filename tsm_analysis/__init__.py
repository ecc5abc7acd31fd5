"""tsm-analysis: finite-time tracking with obstacle avoidance by terminal sliding modes.

A toolkit around Stonier & Stonier (2004). The package's folders are its layers,
each using only those listed before it:

* :mod:`~tsm_analysis.core`: the method as pure, vectorised numpy functions;
  :mod:`~tsm_analysis.theory`: the paper's closed forms;
* :mod:`~tsm_analysis.scenario`: scenes as data, their rules, the scene builder;
* :mod:`~tsm_analysis.results`: the result object and its metrics;
* :mod:`~tsm_analysis.blocks`: python-control blocks around the core;
* :mod:`~tsm_analysis.engines`: the python-control loop and the batch engine;
* :mod:`~tsm_analysis.plotting`: figures;
* :mod:`~tsm_analysis.studies`: parameter studies and their runner;
* :mod:`~tsm_analysis.paper`: the reproduction of the paper's section 7;
* :mod:`~tsm_analysis.bench`: the benchmark; :mod:`~tsm_analysis.cli`: the command line.

The functions below are loaded on first use, so ``import tsm_analysis`` stays cheap.
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.2.0"

_EXPORTS = {
    "Scenario": "tsm_analysis.scenario",
    "builtin_scenarios": "tsm_analysis.scenario",
    "load_scenario": "tsm_analysis.scenario",
    "SimulationResult": "tsm_analysis.results",
    "closed_loop": "tsm_analysis.engines.interconnect",
    "initial_state": "tsm_analysis.engines.interconnect",
    "scenario_inputs": "tsm_analysis.engines.interconnect",
    "solver_options": "tsm_analysis.engines.interconnect",
    "time_grid": "tsm_analysis.scenario.plan",
    "simulate": "tsm_analysis.engines.control",
    "simulate_batch": "tsm_analysis.engines.batch",
}


_SUBPACKAGES = (
    "bench",
    "blocks",
    "cli",
    "core",
    "engines",
    "paper",
    "plotting",
    "results",
    "scenario",
    "studies",
    "theory",
)


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        return getattr(importlib.import_module(_EXPORTS[name]), name)
    if name in _SUBPACKAGES:
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted([*globals(), *_EXPORTS, *_SUBPACKAGES])


__all__ = [
    "Scenario",
    "SimulationResult",
    "builtin_scenarios",
    "closed_loop",
    "initial_state",
    "load_scenario",
    "scenario_inputs",
    "simulate",
    "simulate_batch",
    "solver_options",
    "time_grid",
]
