"""The closed loop as a python-control interconnect, and its simulation."""

from __future__ import annotations

from collections.abc import Mapping

import control as ct
import numpy as np

from tsm_analysis.blocks.controller import tsm_controller_block
from tsm_analysis.blocks.plant import point_mass
from tsm_analysis.blocks.targets import target_generator
from tsm_analysis.core.direction import DirectionField
from tsm_analysis.estimation import estimator_initial_values, estimator_wiring
from tsm_analysis.results import SimulationResult, robot_signal_labels
from tsm_analysis.scenario import Scenario


def time_base(scenario: Scenario) -> float:
    """The loop's ``dt``: the sample time ``h`` (sampled) or 0 (continuous).

    Parameters
    ----------
    scenario : Scenario
        The scene.

    Returns
    -------
    float
        ``dt`` for every block.
    """
    return scenario.simulation.h if scenario.simulation.mode == "sampled" else 0.0


def time_grid(scenario: Scenario) -> np.ndarray:
    """Sample times ``0, h, 2h, ...`` up to the horizon.

    Parameters
    ----------
    scenario : Scenario
        The scene.

    Returns
    -------
    ndarray
        Times stepping by exactly ``h`` (a discrete simulation requires it).
    """
    sim = scenario.simulation
    steps = int(round(sim.horizon / sim.h))
    return np.arange(steps + 1) * sim.h


def _others(scenario: Scenario, index: int) -> list[str]:
    return [r.name for j, r in enumerate(scenario.robots) if j != index]


def closed_loop(scenario: Scenario, fields: Mapping[str, DirectionField] | None = None) -> ct.InterconnectedSystem:
    """Build the closed loop of every robot, target and controller.

    For robot ``i`` (1-based) with name ``R``: the plant ``R`` (a point
    mass), the target generator ``target{i}`` and the controller ``ctrl{i}``,
    wired by signal name::

        ctrl{i}.p, ctrl{i}.v        <- R.p, R.v
        ctrl{i}.tp, .tv, .ta        <- target{i}.p, .v, .a
        ctrl{i}.obs{k}_p, _v        <- (k-th other robot).p, .v
        R.a                         <- ctrl{i}.a

    A robot whose ``estimator.kind`` is a Kalman filter gets blocks
    ``measurement{i}`` and ``estimator{i}`` between ``target{i}`` and
    ``ctrl{i}`` (see :mod:`tsm_analysis.estimation`); oracle robots are
    wired exactly as above.

    Parameters
    ----------
    scenario : Scenario
        The scene.
    fields : mapping of str to DirectionField, optional
        A direction field of your own for some robots, by robot name (for
        example :class:`~tsm_analysis.core.direction.SteepestDescent` on your
        own :class:`~tsm_analysis.core.potential.Potential`); the others use
        the scenario's ``field``. The controller is unchanged.

    Returns
    -------
    control.InterconnectedSystem
        No external inputs; outputs labelled as
        :func:`~tsm_analysis.results.robot_signal_labels` gives, robot by robot.
    """
    dt = time_base(scenario)
    gains = scenario.gains()
    fields = dict(fields or {})
    unknown = set(fields) - set(scenario.robot_names)
    if unknown:
        raise ValueError(f"fields: no robot named {sorted(unknown)}; robots are {scenario.robot_names}")
    systems, connections, outlist, outputs = [], [], [], []
    for i, rob in enumerate(scenario.robots):
        k = i + 1
        plant, tgt, ctrl = rob.name, f"target{k}", f"ctrl{k}"
        systems += [
            point_mass(plant, dt),
            target_generator(rob.target, tgt, dt),
            tsm_controller_block(
                fields.get(rob.name) or scenario.direction_field_for(i), scenario.obstacles_for(i), gains, ctrl, dt
            ),
        ]
        sources = {"tp": f"{tgt}.p", "tv": f"{tgt}.v", "ta": f"{tgt}.a"}
        wiring = estimator_wiring(scenario, i) if rob.estimator.is_filter else None
        if wiring is not None:
            systems += wiring.systems
            connections += wiring.connections
            sources = wiring.sources
        connections += [
            [f"{plant}.a", f"{ctrl}.a"],
            [f"{ctrl}.p", f"{plant}.p"],
            [f"{ctrl}.v", f"{plant}.v"],
            [f"{ctrl}.tp", sources["tp"]],
            [f"{ctrl}.tv", sources["tv"]],
            [f"{ctrl}.ta", sources["ta"]],
        ]
        for j, other in enumerate(_others(scenario, i), start=1):
            connections += [[f"{ctrl}.obs{j}_p", f"{other}.p"], [f"{ctrl}.obs{j}_v", f"{other}.v"]]
        outlist += [f"{plant}.p", f"{plant}.v", f"{tgt}.p", f"{tgt}.v", f"{tgt}.a", f"{ctrl}.a"]
        outlist += [f"{ctrl}.{d}" for d in ("r", "S1", "S2", "u_r", "u_th", "b_r", "b_th", "L", "grad_L", "clearance")]
        outlist += [] if wiring is None else wiring.outlist
        outputs += robot_signal_labels(rob.name, estimator=wiring is not None)
    return ct.interconnect(
        systems,
        connections=connections,
        inplist=[],
        outlist=outlist,
        outputs=outputs,
        dt=dt,
        name=f"closed_loop_{scenario.name}".replace("-", "_").replace(".", "_"),
    )


def initial_state(scenario: Scenario, system: ct.InterconnectedSystem) -> np.ndarray:
    """The closed loop's initial state vector, placed by state name.

    Parameters
    ----------
    scenario : Scenario
        The scene (robot positions and velocities).
    system : control.InterconnectedSystem
        From :func:`closed_loop`.

    Returns
    -------
    ndarray
        ``X0`` in the order of ``system.state_labels``.
    """
    values = {}
    for rob in scenario.robots:
        for i in (0, 1):
            values[f"{rob.name}_p[{i}]"] = rob.position[i]
            values[f"{rob.name}_v[{i}]"] = rob.velocity[i]
    values.update(estimator_initial_values(scenario))
    return np.array([values[label] for label in system.state_labels], dtype=float)


def simulate(scenario: Scenario, fields: Mapping[str, DirectionField] | None = None) -> SimulationResult:
    """Simulate a scenario with ``ct.input_output_response``.

    Sampled mode (default) steps the discrete loop on the grid of
    :func:`time_grid`, the plant integrating exactly under the held command;
    continuous mode integrates with solve_ivp (an explicit Runge-Kutta
    method, ``max_step = h``) and reports on the same grid.

    Parameters
    ----------
    scenario : Scenario
        The scene.
    fields : mapping of str to DirectionField, optional
        Your own direction fields by robot name, as for :func:`closed_loop`.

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
