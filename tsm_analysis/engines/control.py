"""The python-control engine: ``ct.input_output_response`` on the closed loop."""

from __future__ import annotations

import os
from collections.abc import Mapping

import control as ct
import numpy as np

from tsm_analysis.core.direction import DirectionField
from tsm_analysis.engines.interconnect import closed_loop, disturbance_inputs, initial_state, scenario_disturbance
from tsm_analysis.results import SimulationResult
from tsm_analysis.scenario import Scenario, as_scenario
from tsm_analysis.scenario.plan import check_memory, time_grid

#: Pieces a sampled run with a progress bar is cut into.
PROGRESS_PIECES = 100


def _sampled_in_pieces(system: ct.InterconnectedSystem, T: np.ndarray, x0: np.ndarray) -> ct.TimeResponseData:
    # A discrete loop's state is all it carries from one sample to the next, so
    # running the grid in pieces, each from the state the last one ended in,
    # gives the same samples as one run.
    from tqdm.auto import tqdm

    edges = np.unique(np.linspace(0, len(T) - 1, PROGRESS_PIECES + 1).round().astype(int))
    outputs, states, x = [], [], x0
    pieces = list(zip(edges[:-1], edges[1:], strict=True))
    for i, (a, b) in enumerate(tqdm(pieces, desc="simulate", unit="piece", delay=1.0)):
        piece = ct.input_output_response(system, T[a : b + 1], 0, X0=x, return_x=True)
        # Each piece's last sample is the next one's first, but for the last piece.
        keep = slice(None) if i == len(pieces) - 1 else slice(None, -1)
        outputs.append(piece.outputs[:, keep])
        states.append(piece.states[:, keep])
        x = piece.states[:, -1]
    return ct.TimeResponseData(
        T,
        np.concatenate(outputs, axis=1),
        np.concatenate(states, axis=1),
        np.zeros((0, len(T))),
        issiso=False,
        output_labels=system.output_labels,
        state_labels=system.state_labels,
        sysname=system.name,
    )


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
    on the same grid.

    Parameters
    ----------
    scenario : Scenario, str or path
        The scene, a built-in scenario's name or a TOML file.
    fields : mapping of str to DirectionField, optional
        Your own direction fields by robot name, as for
        :func:`~tsm_analysis.engines.interconnect.closed_loop`.
    progress : bool
        Show a progress bar (tqdm) on runs that last more than a second
        (sampled mode: the grid is run in pieces, with the same samples).
    disturbance : callable, optional
        ``disturbance(t, robot) -> (2,)``: an acceleration disturbance added
        at each robot's plant input in the fixed frame (the loop is built
        with ``closed_loop(scenario, disturbances=True)``; see
        :func:`~tsm_analysis.engines.interconnect.disturbance_inputs`).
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
    if disturbance is not None and scenario.simulation.mode == "ideal":
        raise ValueError("disturbance: the ideal engine has no disturbance input; use mode 'sampled' or 'continuous'")
    if scenario.simulation.mode == "ideal":
        from tsm_analysis.engines.ideal import simulate_ideal

        return simulate_ideal(scenario)
    check_memory(scenario)
    driven = disturbance is not None or any(rob.disturbance.kind != "none" for rob in scenario.robots)
    system = closed_loop(scenario, fields, disturbances=driven)
    T = time_grid(scenario)
    x0 = initial_state(scenario, system)
    U = 0
    if driven:
        U = scenario_disturbance(scenario, system)
        if disturbance is not None:
            U = U + disturbance_inputs(scenario, system, T, disturbance)
    sim = scenario.simulation
    if sim.mode == "sampled":
        if progress and len(T) > PROGRESS_PIECES and not driven:
            resp = _sampled_in_pieces(system, T, x0)
        else:
            resp = ct.input_output_response(system, T, U, X0=x0)
    else:
        resp = ct.input_output_response(
            system, T, U, X0=x0, t_eval=T, solve_ivp_method=sim.solver, solve_ivp_kwargs={"max_step": sim.h}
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


__all__ = ["PROGRESS_PIECES", "simulate", "simulate_each"]
