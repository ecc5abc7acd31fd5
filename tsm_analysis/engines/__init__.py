"""Engines: what turns scenarios into results.

``control`` steps each scenario through its python-control closed loop
(:mod:`~tsm_analysis.engines.interconnect`, :mod:`~tsm_analysis.engines.control`);
``batch`` advances sampled scenarios of the same shape together
(:mod:`~tsm_analysis.engines.batch`). Both return
:class:`~tsm_analysis.results.SimulationResult` objects with the same signals
and metrics; ``ideal`` integrates the continuous loop with exact sliding
(:mod:`~tsm_analysis.engines.ideal`). :data:`ENGINES` is the registry: the
studies and the CLI choose ``batch`` or ``control`` by name, and a scene whose
``simulation.mode`` the chosen engine does not integrate goes to the engine
:func:`mode_engine` finds for that mode (an ``ideal`` scene to the ideal
engine). An engine's module is imported when it is first used (python-control
takes a second to import, and the batch engine does not need it).
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass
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


def _ideal(scenarios: list) -> list:
    from tsm_analysis.engines.ideal import simulate_ideal

    return [simulate_ideal(sc) for sc in scenarios]


@dataclass(frozen=True)
class Engine:
    """One engine: how it runs scenes, which modes it integrates, how it is chosen.

    Parameters
    ----------
    name : str
        Its name.
    run : callable
        ``run(scenes) -> results`` in order (an engine is called like this function).
    modes : tuple of str
        The ``simulation.mode`` values it integrates itself
        (:data:`tsm_analysis.scenario.spec.MODES`); a scene of another mode is
        handed to :func:`mode_engine`'s.
    by_name : bool
        Chosen by name (``--engine``, a study's ``engine``); otherwise only by a scene's mode.
    summary : str
        One line on what it is.
    """

    name: str
    run: Callable[[list], list]
    modes: tuple[str, ...]
    by_name: bool
    summary: str

    def __call__(self, scenarios: list) -> list:
        """Simulate `scenarios`; see :attr:`run`.

        Parameters
        ----------
        scenarios : list of Scenario
            The scenes.

        Returns
        -------
        list of SimulationResult
            One per scene, in order.
        """
        return self.run(scenarios)


#: The engines by name, those chosen by name first.
ENGINES: dict[str, Engine] = {
    e.name: e
    for e in (
        Engine("batch", _batch, ("sampled",), True, "sampled scenes of one shape advanced together"),
        Engine("control", _control, ("sampled", "continuous"), True, "python-control's closed loop, one scene each"),
        Engine("ideal", _ideal, ("ideal",), False, "the continuous loop with exact sliding, segment by segment"),
    )
}


def engine_names() -> tuple[str, ...]:
    """The engines a user chooses by name.

    Returns
    -------
    tuple of str
        ``batch``, ``control``.
    """
    return tuple(name for name, e in ENGINES.items() if e.by_name)


def mode_engine(mode: str) -> Engine:
    """The engine that integrates scenes of a simulation mode, the first in :data:`ENGINES`.

    Parameters
    ----------
    mode : str
        A ``simulation.mode``.

    Returns
    -------
    Engine
        For ``sampled`` the batch engine, ``continuous`` python-control's, ``ideal`` the ideal engine.
    """
    for engine in ENGINES.values():
        if mode in engine.modes:
            return engine
    raise ValueError(f"mode: expected one of {sorted({m for e in ENGINES.values() for m in e.modes})}, got {mode!r}")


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
        The same name, if it is an engine chosen by name (:func:`engine_names`); ValueError otherwise.
    """
    if engine not in engine_names():
        raise ValueError(f"engine: expected one of {engine_names()}, got {engine!r}")
    return engine


def run_scenarios(scenarios: Sequence, engine: str = "batch") -> list:
    """Simulate every scenario with the chosen engine, results in input order.

    Parameters
    ----------
    scenarios : sequence of Scenario
        The scenes.
    engine : {'batch', 'control'}
        An engine chosen by name (:func:`engine_names`).

    Returns
    -------
    list of SimulationResult
        One per scenario, in order.
    """
    return ENGINES[check_engine(engine)](list(scenarios))


__all__ = [
    "ENGINES",
    "Engine",
    "check_engine",
    "closed_loop",
    "engine_names",
    "initial_state",
    "mode_engine",
    "run_scenarios",
    "scenario_inputs",
    "simulate",
    "simulate_batch",
    "solver_options",
]
