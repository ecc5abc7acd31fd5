"""Matched disturbances on the plant's input: the loop's inputs, and the reaching bound |S(0)| / (K - D)."""

from __future__ import annotations

import dataclasses

import control as ct
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tsm_analysis import theory
from tsm_analysis.engines.batch import simulate_batch
from tsm_analysis.engines.control import simulate
from tsm_analysis.engines.interconnect import closed_loop, disturbance_inputs, initial_state
from tsm_analysis.scenario import DisturbanceSpec, load_scenario
from tsm_analysis.scenario.edit import with_settings
from tsm_analysis.scenario.plan import time_grid

# directionless: a robot at rest at (3, 4), a stationary target at the origin, beta_r = 1, K = 1.
SCENE = with_settings(load_scenario("directionless"), horizon=8.0)
E_R = np.array([0.6, 0.8])  # the outward radial direction, fixed: the motion stays radial
S1_0 = 5.0**0.6  # beta_r r0^(m/n) at rest


def test_the_loop_always_has_two_disturbance_inputs_per_robot_and_is_unchanged_at_zero():
    driven = closed_loop(SCENE)
    assert driven.input_labels == ["robot1_d[0]", "robot1_d[1]"]
    with pytest.warns(DeprecationWarning, match="disturbances"):
        assert closed_loop(SCENE, disturbances=False).input_labels == driven.input_labels
    # At zero input the loop is the undisturbed scene, sample for sample: the batch engine's run.
    short = with_settings(SCENE, horizon=1.0)
    system = closed_loop(short)
    T = time_grid(short)
    response = ct.input_output_response(system, T, np.zeros((2, T.size)), initial_state(short, system))
    np.testing.assert_array_equal(response.outputs, simulate_batch([short])[0].outputs)
    T = np.arange(3) * 0.1
    U = disturbance_inputs(SCENE, driven, T, lambda t, robot: (t, -t))
    assert np.array_equal(U, [T, -T])
    with pytest.raises(ValueError, match="disturbance"):
        disturbance_inputs(SCENE, driven, T, lambda t, robot: (np.nan, 0.0))
    zero = simulate(short, disturbance=lambda t, robot: (0.0, 0.0))
    assert np.array_equal(zero.outputs, simulate(short).outputs)


def test_a_constant_disturbance_against_the_law_reaches_the_bound():
    # S1' = -K + D while S1 > 0: the bound |S1(0)| / (K - D) is met exactly (to the sampled band).
    levels = [0.0, 0.3, 0.6]
    specs = [DisturbanceSpec(kind="constant", value=tuple(D * E_R)) for D in levels]
    scenes = [SCENE.replace(robots=(dataclasses.replace(SCENE.robots[0], disturbance=d),)) for d in specs]
    for D, res in zip(levels, simulate_batch(scenes), strict=True):
        bound = theory.disturbed_reaching_time_bound(S1_0, 1.0, D)
        assert res.metrics["robot1"]["reaching_time"] == pytest.approx(bound, rel=5e-3)
        assert theory.rejects_disturbance(1.0, D)


def test_a_disturbance_above_k_breaks_the_reaching():
    assert not theory.rejects_disturbance(1.0, 1.2)
    res = simulate(with_settings(SCENE, horizon=3.0), disturbance=lambda t, robot: 1.2 * E_R)
    tr = res.robot("robot1")
    assert res.metrics["robot1"]["reaching_time"] is None
    assert tr.S1[-1] > tr.S1[0]  # S1' = -K + D > 0: it grows
    with pytest.raises(ValueError, match="D"):
        theory.disturbed_reaching_time_bound(S1_0, 1.0, 1.2)


def test_the_ideal_engine_refuses_a_disturbance():
    with pytest.raises(ValueError, match="disturbance"):
        simulate(with_settings(SCENE, mode="ideal"), disturbance=lambda t, robot: (0.0, 0.0))


@settings(max_examples=6, deadline=None)
@given(st.floats(0.05, 0.9), st.integers(0, 2**31 - 1))
def test_random_bounded_disturbances_keep_the_reaching_bound_and_the_sampled_band(D, seed):
    # Piecewise constant over 0.5 s, uniform in |d| <= D < K (the scene's own [robots.disturbance]).
    spec = DisturbanceSpec(kind="random", bound=D, hold=0.5, seed=seed)
    scene = with_settings(SCENE, horizon=5.0)
    scene = scene.replace(robots=(dataclasses.replace(scene.robots[0], disturbance=spec),))
    (res,) = simulate_batch([scene])
    tr, reach = res.robot("robot1"), res.metrics["robot1"]["reaching_time"]
    assert reach is not None and reach <= theory.disturbed_reaching_time_bound(S1_0, 1.0, D) * 1.01
    # Once reached, each S_i stays in the sampled band 2 (K + D) h: S1 at every range, S2 while
    # the disturbance's angular share D / r is below K (theory.angular_sliding_range).
    band = 2 * (1.0 + D) * scene.simulation.h
    after = tr.time >= reach
    assert np.max(np.abs(tr.S1[after])) <= band
    angular = after & (tr.r > theory.angular_sliding_range(1.0, D))
    assert np.max(np.abs(tr.S2[angular])) <= band


def test_the_angular_mode_is_lost_below_d_over_k_and_the_radial_one_is_kept():
    # A constant tangential disturbance D = 0.6: S2 leaves its band only once r < D / K = 0.6.
    tangential = 0.6 * np.array([-0.8, 0.6])
    res = simulate(with_settings(SCENE, horizon=5.0), disturbance=lambda t, robot: tangential)
    tr, reach = res.robot("robot1"), res.metrics["robot1"]["reaching_time"]
    band = 2 * 1.6 * 1e-3
    left = (tr.time >= reach) & (np.abs(tr.S2) > band)
    assert left.any() and np.max(tr.r[left]) < theory.angular_sliding_range(1.0, 0.6)
    assert np.max(np.abs(tr.S1[tr.time >= reach])) <= band
