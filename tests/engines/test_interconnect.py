"""The closed loop as a python-control interconnect: its blocks, wiring and filters."""

import dataclasses
import warnings

import control as ct
import numpy as np
import pytest

from tsm_analysis import closed_loop, load_scenario, simulate
from tsm_analysis.core.kalman import KF_MODELS
from tsm_analysis.core.targets import CircleTarget, StationaryTarget
from tsm_analysis.results import estimate_trace, estimation_errors, robot_signal_labels
from tsm_analysis.scenario import EstimatorSpec


def _disc(horizon=2.0, h=0.01, **estimator):
    sc = load_scenario("disc")
    sc = sc.replace(simulation=dataclasses.replace(sc.simulation, horizon=horizon, h=h, capture_radius=0.05))
    rob = dataclasses.replace(sc.robots[0], estimator=EstimatorSpec(**estimator)) if estimator else sc.robots[0]
    return sc.replace(robots=(rob,))


def test_closed_loop_is_made_of_named_blocks():
    sc = load_scenario("disc")
    cl = closed_loop(sc)
    assert isinstance(cl, ct.InterconnectedSystem)
    assert [s.name for s in cl.syslist] == ["robot1", "robot1_target", "robot1_ctrl"]
    assert all(isinstance(s, ct.NonlinearIOSystem) for s in cl.syslist)
    assert cl.state_labels == ["robot1_p[0]", "robot1_p[1]", "robot1_v[0]", "robot1_v[1]", "robot1_halted"]
    assert "robot1_u_r" in cl.output_labels and "robot1_target_p[0]" in cl.output_labels


def test_two_robot_loop_wires_each_as_the_others_obstacle():
    from tsm_analysis.scenario import RobotSpec, Scenario, SimulationSpec

    sc = Scenario(
        "pair",
        (
            RobotSpec("r1", (3.0, 0.0), (0.0, 0.0), StationaryTarget((-3.0, 0.0))),
            RobotSpec("r2", (-3.0, 0.5), (0.0, 0.0), StationaryTarget((3.0, 0.0))),
        ),
        simulation=SimulationSpec(h=1e-3, horizon=0.1),
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # an unused-signal warning is a wiring bug
        cl = closed_loop(sc)
    assert [s.name for s in cl.syslist] == ["r1", "r1_target", "r1_ctrl", "r2", "r2_target", "r2_ctrl"]
    x = np.array([3.0, 0.0, 0.0, 0.0, 0.0, -3.0, 0.5, 0.0, 0.0, 0.0])
    y = cl._out(0.0, x, np.zeros(cl.ninputs))
    labels = cl.output_labels
    # ctrl1 sees r2 as obstacle 1: its clearance is the distance between the robots.
    assert y[labels.index("r1_clearance")] == pytest.approx(np.hypot(6.0, 0.5))


def test_controller_memo_evaluates_the_law_once_per_robot_per_step(monkeypatch):
    """python-control calls each output function with all-zero inputs first, then
    with the step's inputs again and again; the memo keeps both, so the law runs
    once per robot per step (plus the zero-input call once per robot)."""
    import tsm_analysis.blocks.controller as controller_module
    from tsm_analysis.engines.interconnect import initial_state

    calls = []
    law = controller_module.tsm_controller

    def counted(*args, **kwargs):
        calls.append(1)
        return law(*args, **kwargs)

    monkeypatch.setattr(controller_module, "tsm_controller", counted)
    sc = load_scenario("paper-7.1")
    system = closed_loop(sc)
    steps = 50
    response = ct.input_output_response(system, np.arange(steps) * sc.simulation.h, 0, X0=initial_state(sc, system))
    assert response.outputs.shape[1] == steps
    # A memo that evicted the oldest insertion dropped the zero-input entry
    # every other step: 1.5 evaluations per robot per step.
    assert len(calls) <= len(sc.robots) * (steps + 1)


def test_oracle_loop_unchanged_and_filter_loop_wired():
    sc = _disc()
    cl = closed_loop(sc)
    assert cl.output_labels == robot_signal_labels("robot1")
    assert not any(s.name.startswith(("measurement", "estimator")) for s in cl.syslist)
    kf = _disc(kind="kf-cv", line_of_sight=False)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # an unused signal would be a wiring bug
        cl = closed_loop(kf)
    assert cl.output_labels == robot_signal_labels("robot1", estimator=True)
    assert cl.output_labels[: len(robot_signal_labels("robot1"))] == robot_signal_labels("robot1")
    assert "robot1_est_p[0]" in cl.output_labels and "robot1_est_var_p[1]" in cl.output_labels
    assert {s.name for s in cl.syslist} >= {"robot1_measurement", "robot1_estimator", "robot1_target", "robot1_ctrl"}


@pytest.mark.parametrize("kind", KF_MODELS)
def test_filter_estimates_the_moving_target_in_the_loop(kind):
    sc = _disc(horizon=2.0, kind=kind, measurement_std=0.02, process_noise=0.01, seed=1)
    res = simulate(sc)
    errs = estimation_errors(res, "robot1")
    assert errs["rmse_position"] < 0.02 and errs["dropout_fraction"] == 0.0
    tr = estimate_trace(res, "robot1")
    np.testing.assert_allclose(tr.position[0], tr.measurement[0])  # initialised from z_0
    # After settling, the velocity estimate follows the target's 0.16 m/s.
    truth = CircleTarget((0.0, 0.0), 1.6, 0.1)(res.time)
    assert np.max(np.abs(tr.velocity[100:] - truth.velocity[100:])) < 0.1
    # Same seed, same run: the noise is reproducible.
    np.testing.assert_array_equal(simulate(sc).outputs, res.outputs)
