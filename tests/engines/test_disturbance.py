"""Matched disturbances on the plant's input: the loop's inputs, and the reaching bound |S(0)| / (K - D)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tsm_analysis import theory
from tsm_analysis.engines.control import simulate
from tsm_analysis.engines.interconnect import closed_loop, disturbance_inputs
from tsm_analysis.scenario import load_scenario
from tsm_analysis.scenario.edit import with_settings

# directionless: a robot at rest at (3, 4), a stationary target at the origin, beta_r = 1, K = 1.
SCENE = with_settings(load_scenario("directionless"), horizon=8.0)
E_R = np.array([0.6, 0.8])  # the outward radial direction, fixed: the motion stays radial
S1_0 = 5.0**0.6  # beta_r r0^(m/n) at rest


def test_the_loop_exposes_two_disturbance_inputs_per_robot_and_is_unchanged_without():
    plain, driven = closed_loop(SCENE), closed_loop(SCENE, disturbances=True)
    assert plain.ninputs == 0 and driven.input_labels == ["robot1_d[0]", "robot1_d[1]"]
    T = np.arange(3) * 0.1
    U = disturbance_inputs(SCENE, driven, T, lambda t, robot: (t, -t))
    assert np.array_equal(U, [T, -T])
    with pytest.raises(ValueError, match="disturbance"):
        disturbance_inputs(SCENE, driven, T, lambda t, robot: (np.nan, 0.0))
    zero = simulate(SCENE, disturbance=lambda t, robot: (0.0, 0.0))
    assert np.array_equal(zero.outputs, simulate(SCENE).outputs)


@pytest.mark.parametrize("D", [0.0, 0.3, 0.6])
def test_a_constant_disturbance_against_the_law_reaches_the_bound(D):
    # S1' = -K + D while S1 > 0: the bound |S1(0)| / (K - D) is met exactly (to the sampled band).
    res = simulate(SCENE, disturbance=lambda t, robot: D * E_R)
    bound = theory.disturbed_reaching_time_bound(S1_0, 1.0, D)
    assert res.metrics["robot1"]["reaching_time"] == pytest.approx(bound, rel=5e-3)
    assert theory.rejects_disturbance(1.0, D)


def test_a_disturbance_above_k_breaks_the_reaching():
    assert not theory.rejects_disturbance(1.0, 1.2)
    res = simulate(SCENE, disturbance=lambda t, robot: 1.2 * E_R)
    tr = res.robot("robot1")
    assert res.metrics["robot1"]["reaching_time"] is None
    assert tr.S1[-1] > tr.S1[0]  # S1' = -K + D > 0: it grows
    with pytest.raises(ValueError, match="D"):
        theory.disturbed_reaching_time_bound(S1_0, 1.0, 1.2)


def test_the_ideal_engine_refuses_a_disturbance():
    with pytest.raises(ValueError, match="disturbance"):
        simulate(with_settings(SCENE, mode="ideal"), disturbance=lambda t, robot: (0.0, 0.0))


@settings(max_examples=5, deadline=None)
@given(st.floats(0.05, 0.4), st.integers(0, 2**31 - 1))
def test_random_bounded_disturbances_never_break_the_reaching_bound(D, seed):
    # Piecewise-constant over 0.5 s, any direction, |d| <= D < K: the law still reaches by |S1(0)| / (K - D).
    rng = np.random.default_rng(seed)
    angles, sizes = rng.uniform(0, 2 * np.pi, 40), D * np.sqrt(rng.uniform(0, 1, 40))

    def d(t, robot):
        k = min(int(t / 0.5), 39)
        return sizes[k] * np.array([np.cos(angles[k]), np.sin(angles[k])])

    scene = with_settings(SCENE, horizon=5.0)
    res = simulate(scene, disturbance=d)
    reach = res.metrics["robot1"]["reaching_time"]
    assert reach is not None and reach <= theory.disturbed_reaching_time_bound(S1_0, 1.0, D) * 1.01
