"""Run many scenarios through a named engine.

``control`` steps each scenario through the python-control closed loop
(:func:`tsm_analysis.simulate`); ``batch`` advances scenarios of the same
shape together in :mod:`tsm_analysis.batch`. Both return
:class:`~tsm_analysis.results.SimulationResult` objects with the same metrics.
"""

from __future__ import annotations

from collections.abc import Sequence

from tsm_analysis.results import SimulationResult
from tsm_analysis.scenario import Scenario
from tsm_analysis.simulate import simulate

ENGINES = ("batch", "control")


def run_scenarios(scenarios: Sequence[Scenario], engine: str = "batch") -> list[SimulationResult]:
    """Simulate every scenario with the chosen engine, results in input order.

    Parameters
    ----------
    scenarios : sequence of Scenario
        The scenes.
    engine : {'batch', 'control'}
        Which engine.

    Returns
    -------
    list of SimulationResult
        One per scenario, in order.
    """
    if engine == "control":
        return [simulate(sc) for sc in scenarios]
    if engine == "batch":
        from tsm_analysis.batch import simulate_batch

        return simulate_batch(list(scenarios))
    raise ValueError(f"engine: expected one of {ENGINES}, got {engine!r}")
