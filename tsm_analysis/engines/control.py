"""The python-control engine: ``ct.input_output_response`` on the closed loop."""

from __future__ import annotations

from collections.abc import Mapping

import control as ct

from tsm_analysis.core.direction import DirectionField
from tsm_analysis.engines.interconnect import closed_loop, initial_state
from tsm_analysis.results import SimulationResult
from tsm_analysis.scenario import Scenario
from tsm_analysis.scenario.plan import time_grid


def simulate(scenario: Scenario, fields: Mapping[str, DirectionField] | None = None) -> SimulationResult:
    """Simulate a scenario with ``ct.input_output_response``.

    Sampled mode (default) steps the discrete loop on the grid of
    :func:`~tsm_analysis.scenario.plan.time_grid`, the plant integrating
    exactly under the held command; continuous mode integrates with
    solve_ivp (an explicit Runge-Kutta method, ``max_step = h``) and reports
    on the same grid.

    Parameters
    ----------
    scenario : Scenario
        The scene.
    fields : mapping of str to DirectionField, optional
        Your own direction fields by robot name, as for
        :func:`~tsm_analysis.engines.interconnect.closed_loop`.

    Returns
    -------
    SimulationResult
        Time, signals, per-robot traces and metrics.
    """
    system = closed_loop(scenario, fields)
    T = time_grid(scenario)
    x0 = initial_state(scenario, system)
    sim = scenario.simulation
    if sim.mode == "sampled":
        resp = ct.input_output_response(system, T, 0, X0=x0)
    else:
        resp = ct.input_output_response(
            system, T, 0, X0=x0, t_eval=T, solve_ivp_method=sim.solver, solve_ivp_kwargs={"max_step": sim.h}
        )
    return SimulationResult(scenario, resp.time, resp.outputs, system.output_labels, response=resp)


def simulate_each(scenarios: list[Scenario]) -> list[SimulationResult]:
    """Simulate scenes one after another through python-control.

    Parameters
    ----------
    scenarios : list of Scenario
        The scenes.

    Returns
    -------
    list of SimulationResult
        One per scene, in order.
    """
    return [simulate(sc) for sc in scenarios]


__all__ = ["simulate", "simulate_each"]
