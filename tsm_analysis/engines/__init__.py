"""Engines: what turns scenarios into results.

``control`` steps each scenario through its python-control closed loop
(:mod:`~tsm_analysis.engines.interconnect`, :mod:`~tsm_analysis.engines.control`);
``batch`` advances sampled scenarios of the same shape together
(:mod:`~tsm_analysis.engines.batch`). Both return
:class:`~tsm_analysis.results.SimulationResult` objects with the same signals
and metrics. :data:`ENGINES` is the registry the studies and the CLI use; an
engine's module is imported when it is first used (python-control takes a
second to import, and the batch engine does not need it).
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Sequence
from typing import Any


def _batch(scenarios: list) -> list:
    from tsm_analysis.engines import progress
    from tsm_analysis.engines.batch import simulate_batch

    bar = progress.scenes_bar(len(scenarios))
    if bar is None:
        return simulate_batch(scenarios)

    def counted(i: int, result: Any) -> Any:
        bar.update(1)
        return result

    try:
        return simulate_batch(scenarios, reduce=counted)
    finally:
        bar.close()


def _control(scenarios: list) -> list:
    from tsm_analysis.engines.control import simulate_each

    return simulate_each(scenarios)


#: Engines by name: each takes a list of scenes and returns their results in order.
ENGINES: dict[str, Callable[[list], list]] = {"batch": _batch, "control": _control}

#: Functions of the engine modules this package exports, loaded on first access.
_EXPORTS = {
    "closed_loop": "tsm_analysis.engines.interconnect",
    "initial_state": "tsm_analysis.engines.interconnect",
    "scenario_inputs": "tsm_analysis.engines.interconnect",
    "solver_options": "tsm_analysis.engines.interconnect",
    "simulate": "tsm_analysis.engines.control",
    "simulate_batch": "tsm_analysis.engines.batch",
}


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        return getattr(importlib.import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def check_engine(engine: str) -> str:
    """Check an engine name.

    Parameters
    ----------
    engine : str
        The name.

    Returns
    -------
    str
        The same name, if it is one of :data:`ENGINES`; ValueError otherwise.
    """
    if engine not in ENGINES:
        raise ValueError(f"engine: expected one of {tuple(ENGINES)}, got {engine!r}")
    return engine


def run_scenarios(scenarios: Sequence, engine: str = "batch") -> list:
    """Simulate every scenario with the chosen engine, results in input order.

    Parameters
    ----------
    scenarios : sequence of Scenario
        The scenes.
    engine : {'batch', 'control'}
        A name of :data:`ENGINES`.

    Returns
    -------
    list of SimulationResult
        One per scenario, in order.
    """
    return ENGINES[check_engine(engine)](list(scenarios))


__all__ = [
    "ENGINES",
    "check_engine",
    "closed_loop",
    "initial_state",
    "run_scenarios",
    "scenario_inputs",
    "simulate",
    "simulate_batch",
    "solver_options",
]
