"""The engines against derivations of their own: a separately integrated ODE, exact times, Galilean invariance."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from tsm_analysis import theory
from tsm_analysis.core.targets import LineTarget
from tsm_analysis.engines import simulate_batch
from tsm_analysis.engines.control import simulate
from tsm_analysis.scenario import load_scenario
from tsm_analysis.scenario.edit import with_settings

K, BETA, M, N, R0 = 1.0, 1.0, 3, 5, 5.0


def _directionless(mode: str = "ideal"):
    # One robot at rest 5 from a stationary target, constant beta_r = 1, beta_theta = 0.
    return with_settings(load_scenario("directionless"), mode=mode)


def _reaching_phase(t_end: float):
    # Radial motion only: S1 = r' + b r^(m/n) with S1' = -K (S1 > 0), so r'' = -K - b (m/n) r^(m/n - 1) r'.
    def f(t, y):
        r, v = y
        return [v, -K - BETA * (M / N) * r ** (M / N - 1.0) * v]

    return solve_ivp(f, (0.0, t_end), [R0, 0.0], dense_output=True, rtol=1e-12, atol=1e-12)


def test_reaching_time_is_beta_r0_power_over_k_exactly():
    res = simulate(_directionless())
    expected = BETA * R0 ** (M / N) / K  # S1(0) = beta r0^(m/n) at rest
    assert res.metrics["robot1"]["reaching_time"] == pytest.approx(expected, rel=1e-8)


def test_ideal_reaching_phase_follows_the_separately_integrated_ode():
    res = simulate(_directionless())
    t_reach = BETA * R0 ** (M / N) / K
    sol = _reaching_phase(t_reach)
    tr = res.robot("robot1")
    inside = (tr.time > 0.05) & (tr.time < t_reach - 0.05)
    assert np.allclose(tr.r[inside], sol.sol(tr.time[inside])[0], rtol=1e-7, atol=1e-9)
    # After the switch the range slides on r' = -b r^(m/n) from where the reaching phase left it.
    r1 = float(sol.sol(t_reach)[0])
    after = (tr.time > t_reach + 0.05) & (tr.r > 0.05)
    closed = theory.ideal_sliding_range(tr.time[after] - t_reach, r1, BETA, M, N)
    assert np.allclose(tr.r[after], closed, rtol=1e-6, atol=1e-8)


def test_sampled_reaching_phase_converges_to_the_ode_at_order_h():
    t_reach = BETA * R0 ** (M / N) / K
    sol = _reaching_phase(t_reach)
    errors = []
    for h in (4e-3, 2e-3, 1e-3):
        sc = with_settings(_directionless("sampled"), h=h, horizon=2.0)
        tr = simulate_batch([sc])[0].robot("robot1")
        errors.append(float(np.max(np.abs(tr.r - sol.sol(tr.time)[0]))))
    assert errors[0] > errors[1] > errors[2]
    assert errors[0] / errors[2] > 3.0  # at least first order: 4 for O(h)


def test_a_constant_velocity_target_is_tracked_as_a_stationary_one():
    # With the target's velocity given to the robot as well, the relative motion is the stationary case's.
    base = _directionless()
    v = (0.3, -0.2)
    rob = base.robots[0]
    moving = base.replace(robots=(dataclasses.replace(rob, velocity=v, target=LineTarget(rob.target.position, v)),))
    still, moved = simulate(base), simulate(moving)
    for key in ("reaching_time", "convergence_time"):
        assert moved.metrics["robot1"][key] == pytest.approx(still.metrics["robot1"][key], rel=1e-7)
    assert np.allclose(moved.robot("robot1").r, still.robot("robot1").r, atol=1e-7)
