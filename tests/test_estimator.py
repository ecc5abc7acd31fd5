import dataclasses
import warnings

import control as ct
import numpy as np
import pytest
from filterpy.kalman import predict, update

from tsm_analysis.blocks.estimator import estimator_initial_state, estimator_states, kalman_estimator
from tsm_analysis.core.kalman import (
    KF_MODELS,
    filter_step,
    initial_covariance,
    kf_predict,
    kf_update,
    motion_model,
    state_dim,
)
from tsm_analysis.core.targets import CircleTarget
from tsm_analysis.estimation import estimate_trace, estimation_errors
from tsm_analysis.results import robot_signal_labels
from tsm_analysis.scenario import EstimatorSpec, load_scenario, scenario_from_dict
from tsm_analysis.simulate import closed_loop, simulate


def _run_block(kind, h, q, sz, z, valid):
    n = state_dim(kind)
    P0 = initial_covariance(kind, sz, 1.0, 1.0)
    est = kalman_estimator(kind, h, q, sz, P0, name="est")
    T = np.arange(len(z)) * h
    U = np.vstack([z.T, valid[None, :].astype(float)])
    resp = ct.input_output_response(est, T, U, X0=estimator_initial_state(kind, P0), return_x=True)
    return resp, n, P0


@pytest.mark.parametrize("kind", KF_MODELS)
def test_block_is_filterpy_and_equals_vectorised_core(kind):
    h, q, sz = 0.01, 0.3, 0.05
    rng = np.random.default_rng(5)
    steps = 60
    t = np.arange(steps) * h
    z = np.stack([np.cos(t), np.sin(t)], axis=-1) + sz * rng.standard_normal((steps, 2))
    valid = np.ones(steps, dtype=bool)
    valid[20:30] = False
    resp, n, P0 = _run_block(kind, h, q, sz, z, valid)
    m = motion_model(kind, h, q, sz)
    # Reference 1: filterpy's functions, step by step. Reference 2: the vectorised core.
    x, P = np.r_[z[0], np.zeros(n - 2)], P0
    xc, Pc = x.copy(), P.copy()
    np.testing.assert_allclose(resp.outputs[:2, 0], z[0], atol=1e-15)
    for k in range(steps - 1):
        if k > 0:
            if valid[k]:
                x, P = update(x, P, z[k], m.R, m.H)
            xc, Pc = kf_update(xc, Pc, z[k], m.H, m.R, valid=valid[k])
        x, P = predict(x, P, m.F, m.Q)
        xc, Pc = kf_predict(xc, Pc, m.F, m.Q)
        state = resp.states[:, k + 1]
        np.testing.assert_array_equal(state[:n], x)
        np.testing.assert_array_equal(state[n : n + n * n].reshape(n, n), P)
        np.testing.assert_allclose(xc, x, rtol=0, atol=1e-12)
        np.testing.assert_allclose(Pc, P, rtol=0, atol=1e-12)
        # output at k+1 is that prior: p, v, (a) and the covariance diagonal.
        y = resp.outputs[:, k + 1]
        np.testing.assert_array_equal(y[:n], x)
        np.testing.assert_array_equal(y[6 : 6 + n], np.diag(P))
    assert resp.states[-1, -1] == 1.0


@pytest.mark.parametrize("kind", KF_MODELS)
def test_vectorised_filter_step_reproduces_the_block(kind):
    h, q, sz, steps = 0.01, 0.3, 0.05, 40
    rng = np.random.default_rng(9)
    z = rng.standard_normal((3, steps, 2))
    valid = np.ones((3, steps), dtype=bool)
    valid[0, 10:20] = False
    valid[1, :5] = False  # no measurement at first: the filter waits
    valid[2, ::3] = False
    m = motion_model(kind, h, q, sz)
    n = state_dim(kind)
    P0 = initial_covariance(kind, sz, 1.0, 1.0)
    x, P, init = np.zeros((3, n)), np.broadcast_to(P0, (3, n, n)).copy(), np.zeros(3, dtype=bool)
    outs = []
    for k in range(steps):
        step = filter_step(x, P, init, z[:, k], valid[:, k], m, P0)
        outs.append(np.concatenate([step.mean, np.diagonal(step.covariance, axis1=-2, axis2=-1)], axis=-1))
        x, P, init = step.next_mean, step.next_covariance, step.next_init
    outs = np.stack(outs, axis=1)  # (3, steps, 2n)
    for b in range(3):
        resp, _, _ = _run_block(kind, h, q, sz, z[b], valid[b])
        np.testing.assert_allclose(resp.outputs[:n].T, outs[b, :, :n], rtol=0, atol=1e-12)
        np.testing.assert_allclose(resp.outputs[6 : 6 + n].T, outs[b, :, n:], rtol=0, atol=1e-12)
    # NaN in z is a drop-out as well as valid = False.
    nan_z = np.where(valid[:, :, None], z, np.nan)
    step_a = filter_step(np.zeros((3, n)), np.broadcast_to(P0, (3, n, n)), np.ones(3, bool), nan_z[:, 2], True, m, P0)
    step_b = filter_step(
        np.zeros((3, n)), np.broadcast_to(P0, (3, n, n)), np.ones(3, bool), z[:, 2], valid[:, 2], m, P0
    )
    np.testing.assert_array_equal(step_a.next_mean, step_b.next_mean)


def test_block_coasts_through_dropouts():
    h, sz = 0.01, 0.05
    steps = 80
    z = np.zeros((steps, 2))
    valid = np.ones(steps, dtype=bool)
    valid[30:50] = False
    resp, n, _ = _run_block("kf-cv", h, 0.5, sz, z, valid)
    var_p = resp.outputs[6]
    assert np.all(np.diff(var_p[31:51]) > 0)  # grows while coasting
    assert var_p[55] < 0.5 * var_p[50]  # shrinks once measured again


def test_block_interface_and_first_pass():
    P0 = initial_covariance("kf-ca", 0.1, 1.0, 1.0)
    est = kalman_estimator("kf-ca", 0.01, 1.0, 0.1, P0, name="est")
    assert est.isdtime(strict=True) and est.dt == 0.01
    assert est.input_labels == ["z[0]", "z[1]", "valid"]
    assert est.state_labels == estimator_states("kf-ca") and est.nstates == 6 + 36 + 1
    assert est.output_labels[:2] == ["p[0]", "p[1]"] and est.output_labels[-1] == "var_a[1]"
    x0 = estimator_initial_state("kf-ca", P0)
    y = est._out(0.0, x0, np.zeros(3))  # python-control's first pass: zero inputs
    assert np.all(np.isfinite(y)) and np.all(y[:6] == 0.0)
    np.testing.assert_array_equal(est._rhs(0.0, x0, np.zeros(3)), x0)  # nothing to initialise from


def test_block_rejects_bad_arguments():
    with pytest.raises(ValueError, match="P0"):
        kalman_estimator("kf-cv", 0.01, 1.0, 0.1, np.eye(6))
    with pytest.raises(ValueError, match="measurement_std"):
        kalman_estimator("kf-cv", 0.01, 1.0, 0.0, np.eye(4))
    with pytest.raises(ValueError, match="kind"):
        kalman_estimator("kalman", 0.01, 1.0, 0.1, np.eye(4))


# ------------------------------------------------------------ scenarios ----


def _disc(horizon=2.0, h=0.01, **estimator):
    sc = load_scenario("disc")
    sc = sc.replace(simulation=dataclasses.replace(sc.simulation, horizon=horizon, h=h, capture_radius=0.05))
    rob = dataclasses.replace(sc.robots[0], estimator=EstimatorSpec(**estimator)) if estimator else sc.robots[0]
    return sc.replace(robots=(rob,))


def _doc(**estimator):
    return {
        "name": "kf",
        "simulation": {"h": 0.01, "horizon": 1.0, "capture_radius": 0.05},
        "robots": [
            {
                "name": "robot1",
                "position": [-4.0, 0.3],
                "target": {"kind": "circle", "centre": [0.0, 0.0], "radius": 1.6, "omega": 0.1},
                "estimator": estimator,
            }
        ],
        "discs": [{"centre": [0.0, 0.0], "radius": 1.0}],
    }


def test_toml_estimator_table():
    sc = scenario_from_dict(_doc(kind="kf-ca", measurement_std=0.02, seed=3, dropout_windows=[[0.5, 0.7]]))
    e = sc.robots[0].estimator
    assert e.kind == "kf-ca" and e.dropout_windows == ((0.5, 0.7),) and e.is_filter
    np.testing.assert_allclose(np.diag(e.covariance()), [4e-4, 4e-4, 1, 1, 1, 1])
    assert scenario_from_dict(_doc()).robots[0].estimator == EstimatorSpec()
    P = np.diag([1.0, 1.0, 2.0, 2.0]).tolist()
    assert scenario_from_dict(_doc(kind="kf-cv", initial_covariance=P)).robots[0].estimator.covariance()[2, 2] == 2.0


@pytest.mark.parametrize(
    ("estimator", "field"),
    [
        ({"kind": "ukf"}, "estimator.kind"),
        ({"kind": "kf-cv", "measurement_std": -0.1}, "estimator.measurement_std"),
        ({"kind": "kf-cv", "process_noise": -1.0}, "estimator.process_noise"),
        ({"kind": "kf-cv", "seed": -1}, "estimator.seed"),
        ({"kind": "kf-cv", "h": 0.02}, "estimator.h"),
        ({"kind": "kf-cv", "initial_covariance": np.eye(6).tolist()}, "estimator.initial_covariance"),
        (
            {"kind": "kf-cv", "initial_covariance": [[1, 2, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]},
            "estimator.initial_covariance",
        ),
        ({"kind": "kf-cv", "initial_covariance": (-np.eye(4)).tolist()}, "estimator.initial_covariance"),
        ({"kind": "kf-ca", "initial_covariance": [1, 1, 1, 1, 0, 1]}, "estimator.initial_covariance"),
        ({"kind": "kf-cv", "dropout_windows": [[0.5, 0.2]]}, "estimator.dropout_windows"),
        ({"kind": "kf-cv", "dropout_windows": [[0.0, 0.2]]}, "estimator.dropout_windows"),
        ({"kind": "kf-cv", "line_of_sight": True}, "estimator.line_of_sight"),
        ({"kind": "kf-cv", "colour": "red"}, "estimator"),
    ],
)
def test_bad_estimator_settings_name_the_field(estimator, field):
    with pytest.raises(ValueError, match=rf"robots\[0\]\.{field}"):
        scenario_from_dict(_doc(**estimator))


def test_continuous_mode_refuses_a_filter():
    doc = _doc(kind="kf-cv")
    doc["simulation"].update(mode="continuous")
    doc["controller"] = {"switching": "sat"}
    with pytest.raises(ValueError, match=r"robots\[0\]\.estimator\.kind"):
        scenario_from_dict(doc)
    doc["robots"][0]["estimator"] = {"kind": "oracle"}
    scenario_from_dict(doc)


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
    assert {s.name for s in cl.syslist} >= {"measurement1", "estimator1", "target1", "ctrl1"}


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
