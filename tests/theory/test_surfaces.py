"""The surface family's closed forms: against separate integrations, and against the engines."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from tsm_analysis import theory
from tsm_analysis.engines import simulate_batch
from tsm_analysis.engines.control import simulate
from tsm_analysis.scenario import load_scenario
from tsm_analysis.scenario.edit import with_settings

M, N, R0, EPS = 3, 5, 5.0, 1e-3


def _time_to(rate, r0: float, eps: float) -> float:
    # The time r' = rate(r) takes from r0 to eps, integrated separately.
    def hit(t, y):
        return y[0] - eps

    hit.terminal = True
    sol = solve_ivp(lambda t, y: [rate(y[0])], (0, 1e3), [r0], events=hit, rtol=1e-12, atol=1e-14)
    return float(sol.t_events[0][0])


@given(st.floats(0.2, 20), st.floats(0.2, 3), st.floats(0.05, 3))
def test_fast_tsm_time_against_an_integrated_ode(r0, beta, alpha):
    q = M / N
    expected = _time_to(lambda r: -alpha * r - beta * max(r, 0.0) ** q, r0, 1e-3 * r0)
    got = theory.surface_convergence_time("fast-tsm", r0, beta, M, N, eps=1e-3 * r0, alpha=alpha)
    assert got == pytest.approx(expected, rel=1e-7)


def test_fast_tsm_tends_to_tsm_and_beats_it_far_away():
    tsm = theory.surface_convergence_time("tsm", 5.0, 1.0, M, N)
    assert theory.surface_convergence_time("fast-tsm", 5.0, 1.0, M, N, alpha=1e-9) == pytest.approx(tsm, rel=1e-6)
    far = [theory.surface_convergence_time(s, 1e4, 1.0, M, N, alpha=1.0) for s in ("fast-tsm", "tsm")]
    assert far[0] < far[1] / 10


def test_linear_time_is_logarithmic_and_infinite_to_zero():
    assert theory.surface_convergence_time("linear", 5.0, 2.0, eps=0.05) == pytest.approx(np.log(100) / 2)
    with pytest.raises(ValueError, match="eps"):
        theory.surface_convergence_time("linear", 5.0, 1.0, eps=0.0)


@given(st.floats(-5, 5), st.floats(-5, 5), st.floats(0.2, 3))
def test_cartesian_time_against_axes_integrated_separately(dx, dy, beta):
    if np.hypot(dx, dy) < 0.5:
        return
    q, eps = M / N, 0.05

    def axis(y0):
        # One axis, d' = -beta sig(d)^q, integrated until within 1e-9 |d(0)| of 0 (where it then stays:
        # the solution touches 0 without crossing it, so no event at 0 itself would fire).
        if abs(y0) < 1e-6:  # reaches 0 within 1e-3 s and adds nothing to r near eps
            return lambda t: 0.0 * t
        zero = lambda t, y: abs(y[0]) - 1e-9 * abs(y0)  # noqa: E731
        zero.terminal = True
        sol = solve_ivp(
            lambda t, y: [-beta * np.sign(y[0]) * abs(y[0]) ** q],
            (0, 100),
            [y0],
            events=zero,
            dense_output=True,
            rtol=1e-11,
            atol=1e-12 * abs(y0),  # relative to the start: the stop at 1e-9 |d(0)| must be resolvable
        )
        end = sol.t[-1]
        return lambda t: np.where(t < end, sol.sol(np.minimum(t, end))[0], 0.0)

    x, y = axis(dx), axis(dy)
    grid = np.linspace(0.0, 60.0, 6001)
    k = int(np.argmax(np.hypot(x(grid), y(grid)) <= eps))
    expected = brentq(lambda t: float(np.hypot(x(t), y(t))) - eps, grid[k - 1], grid[k], xtol=1e-12)
    got = theory.cartesian_convergence_time([dx, dy], beta, M, N, eps)
    assert got == pytest.approx(expected, rel=1e-5)
    assert theory.cartesian_convergence_time([dx, dy], beta, M, N) == pytest.approx(
        N / (N - M) * max(abs(dx), abs(dy)) ** ((N - M) / N) / beta
    )


def test_ntsm_reaching_bound_formula():
    # b = 1, g = 5/3: |s'| >= (5/3) v^(2/3) K.
    assert theory.ntsm_reaching_time_bound(2.0, 1.0, 1.0, M, N, speed_floor=1.0) == pytest.approx(2.0 / (5 / 3))
    with pytest.raises(ValueError, match="n/m"):
        theory.ntsm_reaching_time_bound(2.0, 1.0, 1.0, 1, 5, speed_floor=1.0)
    with pytest.raises(ValueError, match="speed_floor"):
        theory.ntsm_reaching_time_bound(2.0, 1.0, 1.0, M, N, speed_floor=0.0)


def test_singularity_exponents():
    assert theory.surface_singularity_exponent("tsm", M, N, on_surface=False) == pytest.approx(-0.4)
    assert theory.surface_singularity_exponent("fast-tsm", M, N, on_surface=True) == pytest.approx(0.2)
    assert theory.surface_singularity_exponent("ntsm", 1, 3, on_surface=False) == 0.0
    assert theory.surface_singularity_exponent("linear", M, N, on_surface=True) == 1.0
    with pytest.raises(ValueError, match="surface"):
        theory.surface_singularity_exponent("nope", M, N)


def _scene(surface: str, mode: str, on_surface: bool, alpha: float = 1.0):
    # One robot 5 from a stationary target, beta_r = 1, beta_theta = 0.
    # alpha only where the surface reads it (a scene refuses another surface's gain).
    gains = {"alpha": alpha} if surface == "fast-tsm" else {}
    sc = with_settings(load_scenario("directionless"), mode=mode, surface=surface, horizon=12.0, **gains)
    if on_surface:
        p = np.asarray(sc.robots[0].position)
        d = p / np.linalg.norm(p)
        if surface == "cartesian-tsm":
            v = -np.sign(p) * np.abs(p) ** (M / N)
        else:
            speed = {"tsm": R0 ** (M / N), "ntsm": R0 ** (M / N), "fast-tsm": alpha * R0 + R0 ** (M / N), "linear": R0}
            v = -speed[surface] * d
        sc = sc.replace(robots=(dataclasses.replace(sc.robots[0], velocity=tuple(v)),))
    return sc


@pytest.mark.parametrize("surface", ["tsm", "ntsm", "fast-tsm", "linear"])
def test_ideal_engine_slides_in_the_theorys_time(surface):
    """Started on its surface, each polar surface reaches the capture radius when its closed form says."""
    res = simulate(_scene(surface, "ideal", on_surface=True, alpha=0.5))
    got = res.metrics["robot1"]["convergence_time"]
    expected = theory.surface_convergence_time(surface, R0, 1.0, M, N, eps=EPS, alpha=0.5)
    assert got == pytest.approx(expected, rel=1e-6)


@pytest.mark.parametrize("surface", ["tsm", "fast-tsm", "linear"])
def test_ideal_reaching_time_is_s1_over_k(surface):
    """From rest, S1(0) = alpha r0 + beta r0^q (fast), beta r0 (linear), and S1' = -K sgn S1 reaches it at S1(0)/K."""
    res = simulate(_scene(surface, "ideal", on_surface=False))
    s1_0 = {"tsm": R0 ** (M / N), "fast-tsm": R0 + R0 ** (M / N), "linear": R0}[surface]
    expected = theory.surface_reaching_time(surface, s1_0, 0.0, 1.0)
    assert res.metrics["robot1"]["reaching_time"] == pytest.approx(expected, rel=1e-8)


def test_ntsm_reaching_phase_meets_its_bound():
    """From r' = -0.5 the NTSM's reaching time is within Feng's bound at the slowest |r'| of the phase."""
    sc = _scene("ntsm", "ideal", on_surface=False)
    p = np.asarray(sc.robots[0].position)
    sc = sc.replace(robots=(dataclasses.replace(sc.robots[0], velocity=tuple(-0.5 * p / R0)),))
    res = simulate(sc)
    t_reach = res.metrics["robot1"]["reaching_time"]
    tr = res.robot("robot1")
    phase = tr.time <= t_reach
    d, w = tr.position - tr.target_position, tr.velocity - tr.target_velocity
    r_dot = np.sum(d * w, axis=1) / np.linalg.norm(d, axis=1)
    floor = float(np.min(np.abs(r_dot[phase])))
    g = N / M
    s0 = R0 - 0.5**g
    bound = theory.ntsm_reaching_time_bound(s0, 1.0, 1.0, M, N, speed_floor=floor)
    assert 0 < t_reach <= bound


def test_sampled_cartesian_slides_in_the_theorys_time():
    res = simulate_batch([_scene("cartesian-tsm", "sampled", on_surface=True)])[0]
    expected = theory.cartesian_convergence_time([3.0, 4.0], 1.0, M, N, EPS)
    assert res.metrics["robot1"]["convergence_time"] == pytest.approx(expected, rel=2e-3)
