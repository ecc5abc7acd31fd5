"""The python-control engine: ``ct.input_output_response`` on the closed loop."""

from __future__ import annotations

import os
from collections.abc import Mapping

import control as ct

from tsm_analysis.core.direction import DirectionField
from tsm_analysis.engines import ENGINES, mode_engine
from tsm_analysis.engines import progress as bars
from tsm_analysis.engines.interconnect import (
    closed_loop,
    disturbance_inputs,
    initial_state,
    scenario_inputs,
    solver_options,
)
from tsm_analysis.engines.progress import TimeBar, following
from tsm_analysis.results import SimulationResult
from tsm_analysis.scenario import Scenario, as_scenario
from tsm_analysis.scenario.plan import check_memory, time_grid


def simulate(
    scenario: Scenario | str | os.PathLike,
    fields: Mapping[str, DirectionField] | None = None,
    progress: bool = False,
    disturbance=None,
) -> SimulationResult:
    """Simulate a scenario with ``ct.input_output_response``.

    Sampled mode (default) steps the discrete loop on the grid of
    :func:`~tsm_analysis.scenario.plan.time_grid`, the plant integrating
    exactly under the held command; continuous mode integrates with
    solve_ivp (an explicit Runge-Kutta method, ``max_step = h``) and reports
    on the same grid. Both are, bit for bit::

        system = closed_loop(scenario)
        T = time_grid(scenario)
        ct.input_output_response(
            system, T, scenario_inputs(scenario, T, system), initial_state(scenario, system),
            **solver_options(scenario),
        )

    Parameters
    ----------
    scenario : Scenario, str or path
        The scene, a built-in scenario's name or a TOML file.
    fields : mapping of str to DirectionField, optional
        Your own direction fields by robot name, as for
        :func:`~tsm_analysis.engines.interconnect.closed_loop`.
    progress : bool
        Show a progress bar of the simulated time (tqdm, on stderr) on runs
        that last more than a second, in every mode; the bar reads the time
        the integration reached and changes nothing, so the samples are those
        of a run without it.
    disturbance : callable, optional
        ``disturbance(t, robot) -> (2,)``: an acceleration disturbance added
        at each robot's plant input in the fixed frame (through the loop's
        inputs; see :func:`~tsm_analysis.engines.interconnect.disturbance_inputs`).
        Sampled and continuous modes. It adds to the scene's own
        ``[robots.disturbance]``, which is applied without it too.

    Returns
    -------
    SimulationResult
        Time, signals, per-robot traces and metrics.

    Raises
    ------
    ValueError
        If the record would exceed ``simulation.max_memory_mb``.

    Notes
    -----
    A scene in ``ideal`` mode, which python-control cannot integrate (it has
    no events), runs on :func:`tsm_analysis.engines.ideal.simulate_ideal`.
    """
    scenario = as_scenario(scenario)
    mode = scenario.simulation.mode
    if mode not in ENGINES["control"].modes:
        # A mode python-control cannot integrate (it has no events) goes to the engine of that mode.
        engine = mode_engine(mode)
        if disturbance is not None:
            raise ValueError(
                f"disturbance: the {engine.name} engine has no disturbance input; use mode 'sampled' or 'continuous'"
            )
        if not progress:
            return engine([scenario])[0]
        from tsm_analysis.engines.ideal import IdealLoop

        bar = TimeBar(scenario.simulation.horizon, f"simulate {scenario.name} ({engine.name})")
        with following(IdealLoop, "rhs", bar, time_argument=1):
            try:
                return engine([scenario])[0]
            finally:
                bar.close()
    check_memory(scenario)
    system = closed_loop(scenario, fields)
    T = time_grid(scenario)
    x0 = initial_state(scenario, system)
    U = scenario_inputs(scenario, T, system)
    if disturbance is not None:
        U = U + disturbance_inputs(scenario, system, T, disturbance)
    options = solver_options(scenario)
    if not progress:
        resp = ct.input_output_response(system, T, U, X0=x0, **options)
    else:
        bar = TimeBar(float(T[-1]), f"simulate {scenario.name} ({scenario.simulation.mode})")
        with following(system, "_rhs", bar):
            try:
                resp = ct.input_output_response(system, T, U, X0=x0, **options)
            finally:
                bar.close()
    return SimulationResult(scenario, resp.time, resp.outputs, system.output_labels, response=resp)


def simulate_each(scenarios: list[Scenario]) -> list[SimulationResult]:
    """Simulate scenes one after another through python-control.

    Parameters
    ----------
    scenarios : list of Scenario
        The scenes (a bar of them inside
        :func:`~tsm_analysis.engines.progress.scene_progress`).

    Returns
    -------
    list of SimulationResult
        One per scene, in order.
    """
    bar = bars.scenes_bar(len(scenarios))
    results = []
    try:
        for sc in scenarios:
            results.append(simulate(sc))
            if bar is not None:
                bar.update(1)
    finally:
        if bar is not None:
            bar.close()
    return results


__all__ = ["simulate", "simulate_each"]
