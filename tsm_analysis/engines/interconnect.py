"""The closed loop of a scenario as one python-control interconnect.

For the robot named ``R``: the plant ``R`` (a point mass),
the target generator ``R_target`` and the controller ``R_ctrl``, wired by
signal name::

    R_ctrl.p, .v, .halted       <- R.p, R.v, R.halted
    R_ctrl.tp, .tv, .ta         <- R_target.p, .v, .a
    R_ctrl.obs{k}_p, _v, _a     <- (k-th other robot).p, .v, its controller's .a
    R.a, R.halt_at              <- R_ctrl.a, R_ctrl.halt_at

The controller is the scene's method (``controller.method``): the TSM block,
or PD, Khatib's field or MPC (:mod:`tsm_analysis.blocks.baselines`), all
with the same inputs and outputs. With a safety filter
(``[controller.filter] kind = "cbf"``) the block ``R_filter`` sits between
the controller and what follows it::

    R_filter.u, .halt_at        <- R_ctrl.a, R_ctrl.halt_at
    R_filter.p, .v              <- R.p, R.v
    R_filter.obs{k}_p, _v, _a   <- (k-th other robot).p, .v, its filter's .a
    R.a, R.halt_at              <- R_filter.a, R_filter.halt_at

A robot with an actuator (``[robots.actuator]``) gets its stages between
its controller and its plant, in order, each with inputs ``u`` and outputs
``y`` (:mod:`tsm_analysis.blocks.actuator`)::

    R_delay.u <- R_ctrl.a,  ...,  R.a <- (the last stage).y

A robot with a Kalman filter gets a sensor ``R_measurement`` and a filter
``R_estimator`` between its target and its controller::

    R_measurement.tp   <- R_target.p             (true position)
    R_measurement.p    <- R.p                    (observer, line of sight only)
    R_estimator.z, .valid  <- R_measurement.z, .valid
    R_ctrl.tp, .tv, .ta    <- R_estimator.p, .v, .a

Mobile obstacles (the other robots) stay known exactly. The outputs are the
signal table's (:mod:`tsm_analysis.core.signals`), robot by robot.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping

import control as ct
import numpy as np

from tsm_analysis.blocks.actuator import actuator_blocks, actuator_stage_names
from tsm_analysis.blocks.baselines import (
    cbf_filter_block,
    khatib_controller_block,
    mpc_controller_block,
    pd_controller_block,
)
from tsm_analysis.blocks.controller import TWISTING_STATES, tsm_controller_block
from tsm_analysis.blocks.estimator import estimator_initial_state, estimator_states, kalman_estimator
from tsm_analysis.blocks.measurement import measurement_block
from tsm_analysis.blocks.plant import point_mass
from tsm_analysis.blocks.targets import target_generator
from tsm_analysis.core.direction import DirectionField
from tsm_analysis.core.signals import robot_signal_labels, robot_signals
from tsm_analysis.core.sliding import has_integrator
from tsm_analysis.scenario import Scenario
from tsm_analysis.scenario.plan import Plan, build_plan, disturbance_plan, time_grid

#: Why :func:`closed_loop` refuses an ideal-mode scene, and what to use.
IDEAL_REFUSAL = (
    "scenario: simulation.mode 'ideal' has no python-control system (its exact sliding needs located "
    "events, which input_output_response does not have); run it with ta.simulate(scenario), or set "
    "simulation.mode to 'sampled' or 'continuous' for its closed loop"
)


def disturbance_labels(robot: str) -> list[str]:
    """The closed loop's two disturbance inputs of robot `robot`.

    Parameters
    ----------
    robot : str
        The robot's name.

    Returns
    -------
    list of str
        ``[robot_d[0], robot_d[1]]``, as in ``system.input_labels``.
    """
    return [f"{robot}_d[{k}]" for k in (0, 1)]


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


def block_names(plan: Plan, index: int) -> dict[str, str]:
    """The names of robot `index`'s blocks in the closed loop, by signal group.

    Parameters
    ----------
    plan : Plan
        The scene's plan.
    index : int
        Robot index (0-based).

    Returns
    -------
    dict
        ``plant``, ``target``, ``controller``, ``sensor``, ``estimator`` ->
        block name: the robot's name ``R`` for its plant, ``R_target``,
        ``R_ctrl``, ``R_measurement``, ``R_estimator`` for the others.
    """
    name = plan.robots[index].name
    return {
        "plant": name,
        "target": f"{name}_target",
        "controller": f"{name}_ctrl",
        "sensor": f"{name}_measurement",
        "estimator": f"{name}_estimator",
        "filter": f"{name}_filter",
    }


def controller_block(plan: Plan, index: int, field: DirectionField, dt: float) -> ct.NonlinearIOSystem:
    """Robot `index`'s controller: the block of the scene's ``controller.method``.

    Parameters
    ----------
    plan : Plan
        The scene's plan.
    index : int
        Robot index.
    field : DirectionField
        Its direction field (the TSM law's).
    dt : float
        Time base of the loop.

    Returns
    -------
    control.NonlinearIOSystem
        Named ``R_ctrl``, with :func:`~tsm_analysis.blocks.controller.controller_inputs`
        and :data:`~tsm_analysis.blocks.controller.CONTROLLER_OUTPUTS`.
    """
    rob, method = plan.robots[index], plan.method
    name = block_names(plan, index)["controller"]
    if method.name == "pd":
        return pd_controller_block(rob.obstacles, method.pd, plan.gains, name, dt)
    if method.name == "khatib":
        return khatib_controller_block(rob.obstacles, method.khatib, plan.gains, name, dt)
    if method.name == "mpc":
        act = rob.actuator
        return mpc_controller_block(rob.obstacles, method.mpc, plan.gains, act.u_max, act.saturation, name, dt)
    return tsm_controller_block(field, rob.obstacles, plan.gains, name, dt)


def _estimator_blocks(plan: Plan, index: int, names: dict[str, str], dt: float) -> tuple[list, list]:
    est = plan.robots[index].estimator
    meas, kf = names["sensor"], names["estimator"]
    sensor = measurement_block(
        est.std,
        est.seed,
        plan.h,
        plan.n_steps,
        est.windows,
        est.los_centres if est.line_of_sight else None,
        est.los_radii if est.line_of_sight else None,
        name=meas,
    )
    filt = kalman_estimator(est.kind, plan.h, est.process_noise, est.std, est.P0, name=kf)
    connections = [
        [f"{meas}.tp", f"{names['target']}.p"],
        [f"{kf}.z", f"{meas}.z"],
        [f"{kf}.valid", f"{meas}.valid"],
    ]
    if est.line_of_sight:
        connections.append([f"{meas}.p", f"{names['plant']}.p"])
    return [sensor, filt], connections


def closed_loop(
    scenario: Scenario,
    fields: Mapping[str, DirectionField] | None = None,
    disturbances: bool | None = None,
) -> ct.InterconnectedSystem:
    """Build the closed loop of every robot, target, controller and filter.

    The system carries its scene: start it from :func:`initial_state` and
    drive it with :func:`scenario_inputs` on :func:`time_grid`, and
    ``ct.input_output_response`` gives what :func:`tsm_analysis.simulate <tsm_analysis.engines.control.simulate>`
    gives, bit for bit (in continuous mode with :func:`solver_options`)::

        import control as ct
        import tsm_analysis as ta

        scenario = ta.load_scenario("disc")
        system = ta.closed_loop(scenario)
        T = ta.time_grid(scenario)
        response = ct.input_output_response(
            system, T, ta.scenario_inputs(scenario, T), ta.initial_state(scenario, system)
        )
        response.plot()

    From ``X0 = 0`` instead, every robot would start at the origin at rest.

    Parameters
    ----------
    scenario : Scenario
        The scene (see the module docstring for the blocks and wiring), in
        ``sampled`` or ``continuous`` mode.
    fields : mapping of str to DirectionField, optional
        A direction field of your own for some robots, by robot name (for
        example :class:`~tsm_analysis.core.direction.SteepestDescent` on your
        own :class:`~tsm_analysis.core.potential.Potential`); the others use
        the scenario's ``field``. The controller is unchanged.
    disturbances : bool, optional
        Deprecated and ignored (removed in 0.3): the loop always has, per
        robot ``R``, the inputs ``R_d[0]``, ``R_d[1]``, an acceleration
        disturbance added at the plant's input in the fixed frame
        (:func:`~tsm_analysis.blocks.plant.point_mass`). At zero the loop
        is the undisturbed one, sample for sample; the scene's own
        ``[robots.disturbance]`` is :func:`scenario_inputs`.

    Returns
    -------
    control.InterconnectedSystem
        Inputs the disturbances, robot by robot; outputs labelled as
        :func:`~tsm_analysis.core.signals.robot_signal_labels` gives, robot by robot.

    Raises
    ------
    ValueError
        For an ``ideal``-mode scene, which python-control cannot integrate
        (its sliding needs located events): run it with
        :func:`tsm_analysis.simulate <tsm_analysis.engines.control.simulate>`, or set ``simulation.mode`` to
        ``sampled`` or ``continuous`` for its python-control system.
    """
    if scenario.simulation.mode == "ideal":
        raise ValueError(IDEAL_REFUSAL)
    if disturbances is not None:
        warnings.warn(
            "closed_loop: disturbances is ignored (the loop always has its disturbance inputs, zero unless "
            "driven) and will be removed in 0.3",
            DeprecationWarning,
            stacklevel=2,
        )
    fields = dict(fields or {})
    unknown = set(fields) - set(scenario.robot_names)
    if unknown:
        raise ValueError(f"fields: no robot named {sorted(unknown)}; robots are {scenario.robot_names}")
    plan = build_plan(scenario)
    dt = time_base(scenario)
    systems, connections, outlist, outputs, inplist, inputs = [], [], [], [], [], []
    for i, rob in enumerate(plan.robots):
        names = block_names(plan, i)
        plant, ctrl = names["plant"], names["controller"]
        field = fields.get(rob.name) or rob.field
        inplist += [f"{plant}.d[{k}]" for k in (0, 1)]
        inputs += disturbance_labels(rob.name)
        systems += [
            point_mass(plant, dt, disturbance=True),
            target_generator(rob.target, names["target"], dt),
            controller_block(plan, i, field, dt),
        ]
        source = names["target"]
        if rob.estimator is not None:
            blocks, wires = _estimator_blocks(plan, i, names, dt)
            systems += blocks
            connections += wires
            source = names["estimator"]
        # The command runs through the safety filter and the actuator's stages, if any, to the plant.
        command, halt = f"{ctrl}.a", f"{ctrl}.halt_at"
        if plan.method.cbf is not None:
            filt = names["filter"]
            act = rob.actuator
            systems.append(
                cbf_filter_block(rob.obstacles, plan.method.cbf, plan.gains, act.u_max, act.saturation, filt, dt)
            )
            connections += [
                [f"{filt}.u", command],
                [f"{filt}.halt_at", halt],
                [f"{filt}.p", f"{plant}.p"],
                [f"{filt}.v", f"{plant}.v"],
            ]
            for j, other in enumerate(rob.others, start=1):
                their = block_names(plan, other)
                connections += [
                    [f"{filt}.obs{j}_p", f"{their['plant']}.p"],
                    [f"{filt}.obs{j}_v", f"{their['plant']}.v"],
                    [f"{filt}.obs{j}_a", f"{their['filter']}.a"],
                ]
            command, halt = f"{filt}.a", f"{filt}.halt_at"
        systems += actuator_blocks(rob.name, rob.actuator, dt)
        for _stage, block in actuator_stage_names(rob.name, rob.actuator):
            connections.append([f"{block}.u", command])
            command = f"{block}.y"
        connections += [
            [f"{plant}.a", command],
            [f"{plant}.halt_at", halt],
            [f"{ctrl}.p", f"{plant}.p"],
            [f"{ctrl}.v", f"{plant}.v"],
            [f"{ctrl}.halted", f"{plant}.halted"],
            [f"{ctrl}.tp", f"{source}.p"],
            [f"{ctrl}.tv", f"{source}.v"],
            [f"{ctrl}.ta", f"{source}.a"],
        ]
        for j, other in enumerate(rob.others, start=1):
            name, their_ctrl = plan.robots[other].name, block_names(plan, other)["controller"]
            connections += [
                [f"{ctrl}.obs{j}_p", f"{name}.p"],
                [f"{ctrl}.obs{j}_v", f"{name}.v"],
                [f"{ctrl}.obs{j}_a", f"{their_ctrl}.a"],
            ]
        filtered, safe = rob.estimator is not None, plan.method.cbf is not None
        # With a safety filter, the command and the contact test are the filter's (what the plant gets).
        outlist += [
            f"{names['filter']}.{s.port}" if safe and s.name in ("a", "halt_at") else f"{names[s.group]}.{s.port}"
            for s in robot_signals(filtered, safe)
        ]
        outputs += robot_signal_labels(rob.name, estimator=filtered, safety_filter=safe)
    return ct.interconnect(
        systems,
        connections=connections,
        inplist=inplist,
        inputs=inputs,
        outlist=outlist,
        outputs=outputs,
        dt=dt,
        name=f"closed_loop_{scenario.name}".replace("-", "_").replace(".", "_"),
    )


def _disturbance_rows(system: ct.InterconnectedSystem, robot: str) -> list[int]:
    # Where robot `robot`'s two disturbance inputs sit in ``U``.
    labels = disturbance_labels(robot)
    missing = [label for label in labels if label not in system.input_labels]
    if missing:
        raise ValueError(f"system: no input {missing[0]!r}; build it with closed_loop(scenario)")
    return [system.input_labels.index(label) for label in labels]


def _input_labels(scenario: Scenario, system: ct.InterconnectedSystem | None) -> list[str]:
    return (
        [lab for name in scenario.robot_names for lab in disturbance_labels(name)]
        if system is None
        else list(system.input_labels)
    )


def _check_times(scenario: Scenario, time: np.ndarray | None) -> np.ndarray:
    grid = time_grid(scenario)
    if time is None:
        return grid
    T = np.asarray(time, dtype=float)
    if T.ndim != 1 or T.size == 0 or not np.all(np.isfinite(T)):
        raise ValueError(f"T: expected a finite 1-d array of times, got shape {T.shape}")
    if T[0] < 0.0 or T[-1] > grid[-1] * (1 + 1e-12):
        raise ValueError(
            f"T: expected times in [0, {grid[-1]:g}] (the scene's grid, ta.time_grid), got [{T[0]:g}, {T[-1]:g}]"
        )
    return T


def scenario_inputs(
    scenario: Scenario, T: np.ndarray | None = None, system: ct.InterconnectedSystem | None = None
) -> np.ndarray:
    """The input array ``U`` that drives the closed loop as the scene does.

    Each robot's ``[robots.disturbance]`` on its inputs ``R_d[0], R_d[1]``
    (zero for a robot without one), so that
    ``ct.input_output_response(system, T, U, X0)`` with
    ``X0 = initial_state(scenario, system)`` is :func:`tsm_analysis.simulate <tsm_analysis.engines.control.simulate>`'s
    run, bit for bit (see :func:`closed_loop`).

    Parameters
    ----------
    scenario : Scenario
        The scene.
    T : ndarray, optional
        Times in ``[0, horizon]``; default the scene's grid
        (:func:`~tsm_analysis.scenario.plan.time_grid`, ``ta.time_grid``), which a sampled loop
        must be run on (multiples of ``h``) to equal the scene's run.
    system : control.InterconnectedSystem, optional
        From :func:`closed_loop` (or a loop of your own with these inputs);
        default the order :func:`closed_loop` gives, robot by robot.

    Returns
    -------
    ndarray
        ``(2 R, len(T))`` in the order of ``system.input_labels``.
    """
    T = _check_times(scenario, T)
    labels = _input_labels(scenario, system)
    end = float(time_grid(scenario)[-1])
    U = np.zeros((len(labels), T.size))
    for rob in scenario.robots:
        values = disturbance_plan(rob.disturbance, T, horizon=end)
        if values is not None:
            rows = (
                _disturbance_rows(system, rob.name)
                if system is not None
                else [labels.index(lab) for lab in disturbance_labels(rob.name)]
            )
            U[rows] = values.T
    return U


def scenario_disturbance(scenario: Scenario, system: ct.InterconnectedSystem) -> np.ndarray:
    """The input array ``U`` of the scene's own disturbances on its grid (:func:`scenario_inputs`).

    Parameters
    ----------
    scenario : Scenario
        The scene.
    system : control.InterconnectedSystem
        From :func:`closed_loop`.

    Returns
    -------
    ndarray
        ``(2 R, T)`` on the simulation's grid, in the order of
        ``system.input_labels`` (0 for an undisturbed robot).
    """
    return scenario_inputs(scenario, None, system)


def disturbance_inputs(
    scenario: Scenario, system: ct.InterconnectedSystem, time: np.ndarray, disturbance
) -> np.ndarray:
    """The input array ``U`` of a disturbance of your own, given as a function.

    Parameters
    ----------
    scenario : Scenario
        The scene.
    system : control.InterconnectedSystem
        From :func:`closed_loop`.
    time : ndarray
        The time grid, ``(T,)``.
    disturbance : callable
        ``disturbance(t, robot) -> (2,)``: the acceleration disturbance on
        robot ``robot`` (its name) at time ``t``, in the fixed frame.

    Returns
    -------
    ndarray
        ``(2 R, T)``, in the order of ``system.input_labels``, for
        ``ct.input_output_response(system, time, U, X0)`` (add
        :func:`scenario_inputs` to keep the scene's own).
    """
    time = np.asarray(time, dtype=float)
    U = np.zeros((system.ninputs, time.size))
    for name in scenario.robot_names:
        rows = _disturbance_rows(system, name)
        values = np.array([np.asarray(disturbance(float(t), name), dtype=float) for t in time])
        if values.shape != (time.size, 2) or not np.all(np.isfinite(values)):
            raise ValueError(f"disturbance: expected a finite (2,) value for {name} at every time")
        U[rows] = values.T
    return U


def solver_options(scenario: Scenario) -> dict:
    """The keyword arguments of ``ct.input_output_response`` a scene's mode asks for.

    Parameters
    ----------
    scenario : Scenario
        The scene.

    Returns
    -------
    dict
        Empty for a sampled scene; for a continuous one
        ``solve_ivp_method`` (``simulation.solver``) and ``solve_ivp_kwargs``
        (``max_step = simulation.h``), as
        :func:`tsm_analysis.simulate <tsm_analysis.engines.control.simulate>` integrates it.
    """
    sim = scenario.simulation
    if sim.mode != "continuous":
        return {}
    return {"solve_ivp_method": sim.solver, "solve_ivp_kwargs": {"max_step": sim.h}}


def initial_state(scenario: Scenario, system: ct.InterconnectedSystem | None = None) -> np.ndarray:
    """The closed loop's initial state vector, placed by state name.

    Parameters
    ----------
    scenario : Scenario
        The scene (robot positions and velocities, filters).
    system : control.InterconnectedSystem, optional
        From :func:`closed_loop` (default: built here, for its state labels).

    Returns
    -------
    ndarray
        ``X0`` in the order of ``system.state_labels``: each robot's state,
        each filter at zero mean, ``P0`` and not yet initialised, each
        super-twisting controller's integrators, each MPC controller's held
        command and every actuator stage's state at 0.
    """
    if system is None:
        system = closed_loop(scenario)
    plan = build_plan(scenario)
    values: dict[str, float] = {}
    for i, rob in enumerate(plan.robots):
        for k in (0, 1):
            values[f"{rob.name}_p[{k}]"] = rob.position[k]
            values[f"{rob.name}_v[{k}]"] = rob.velocity[k]
        values[f"{rob.name}_halted"] = 0.0
        ctrl = block_names(plan, i)["controller"]
        if plan.method.name == "mpc":
            values.update({f"{ctrl}_u[{k}]": 0.0 for k in (0, 1)})  # the held command, solved at t = 0
        elif has_integrator(plan.gains.switching):
            values.update({f"{ctrl}_{z}": 0.0 for z in TWISTING_STATES})  # the integrators start at rest
        for _stage, block in actuator_stage_names(rob.name, rob.actuator):
            values.update({label: 0.0 for label in system.state_labels if label.startswith(f"{block}_")})
        if rob.estimator is not None:
            kf = block_names(plan, i)["estimator"]
            x0 = estimator_initial_state(rob.estimator.kind, rob.estimator.P0)
            states = estimator_states(rob.estimator.kind)
            values.update({f"{kf}_{s}": float(v) for s, v in zip(states, x0, strict=True)})
    return np.array([values[label] for label in system.state_labels], dtype=float)


__all__ = [
    "IDEAL_REFUSAL",
    "block_names",
    "closed_loop",
    "disturbance_inputs",
    "disturbance_labels",
    "initial_state",
    "scenario_disturbance",
    "scenario_inputs",
    "solver_options",
    "time_base",
    "time_grid",
]
