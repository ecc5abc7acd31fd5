"""Nonlinear MPC's programme against an independent least-squares solution, its constraints, and its block."""

from __future__ import annotations

import numpy as np
import pytest

from tsm_analysis.core.mpc import MPCPlanner, MPCSettings
from tsm_analysis.core.obstacles import Obstacles

pytest.importorskip("casadi")

NONE = np.zeros((0, 2))


def _least_squares_command(s: MPCSettings, p0, v0, target) -> np.ndarray:
    # Without constraints the programme is linear least squares in the stacked commands: p_k and v_k are
    # affine in u (the exact hold step of p'' = u), written here from the double integrator itself.
    N, dt = s.horizon, s.step
    rows, rhs = [], []
    for k in range(1, N + 1):
        # p_k = p0 + k dt v0 + sum_j (k - j - 1/2) dt^2 u_j, v_k = v0 + sum_j dt u_j (j < k)
        Pk = np.zeros((2, 2 * N))
        Vk = np.zeros((2, 2 * N))
        for j in range(k):
            Pk[:, 2 * j : 2 * j + 2] = (k - j - 0.5) * dt * dt * np.eye(2)
            Vk[:, 2 * j : 2 * j + 2] = dt * np.eye(2)
        wp = s.position_weight + (s.terminal_weight if k == N else 0.0)
        wv = s.velocity_weight + (s.terminal_weight if k == N else 0.0)
        rows += [np.sqrt(wp) * Pk, np.sqrt(wv) * Vk]
        rhs += [np.sqrt(wp) * (target - p0 - k * dt * v0), np.sqrt(wv) * (0.0 - v0)]
    rows.append(np.sqrt(s.control_weight) * np.eye(2 * N))
    rhs.append(np.zeros(2 * N))
    u = np.linalg.lstsq(np.vstack(rows), np.concatenate(rhs), rcond=None)[0]
    return u[:2]


def test_without_obstacles_the_first_command_is_the_least_squares_one():
    s = MPCSettings(horizon=8, step=0.1)
    planner = MPCPlanner(Obstacles(), s)
    p0, v0, target = np.array([-1.0, 0.5]), np.array([0.2, -0.1]), np.array([2.0, 1.0])
    sol = planner.solve(p0, v0, target, [0.0, 0.0], [0.0, 0.0], NONE, NONE)
    assert sol.converged
    np.testing.assert_allclose(sol.command, _least_squares_command(s, p0, v0, target), atol=1e-6)


def test_a_bound_and_a_disc_are_respected_at_the_knots():
    s = MPCSettings(horizon=10, step=0.1, margin=0.05)
    disc = Obstacles(disc_centres=[[0.0, 0.0]], disc_radii=[1.0], disc_lambda=0.1)
    planner = MPCPlanner(disc, s, u_max=2.0)
    p, v = np.array([-2.5, 0.1]), np.zeros(2)
    for _ in range(40):  # closed loop at the planner's own step, exact hold
        sol = planner.solve(p, v, [2.5, 0.0], [0.0, 0.0], [0.0, 0.0], NONE, NONE)
        assert np.hypot(*sol.command) <= 2.0 + 1e-6
        p, v = p + s.step * v + 0.5 * s.step**2 * sol.command, v + s.step * sol.command
        assert np.hypot(*p) >= 1.0 + 0.05 - 1e-6
    assert p[0] > 0.0  # it went round the disc


def test_the_margin_defaults_to_a_positive_clearance():
    assert MPCSettings().margin > 0.0
