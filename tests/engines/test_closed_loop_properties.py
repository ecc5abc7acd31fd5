"""Hypothesis properties of the method over random parameters (issue 5).

Documented ranges (each test states its own): ranges r0 in [0.2, 4], beta_r in
[0.5, 2], K in [0.5, 3], target speeds up to 1, every (m, n) of the studies.
Simulations use the batch engine at h = 1e-3.
"""

import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, example, given, settings
from hypothesis import strategies as st

from tsm_analysis import theory
from tsm_analysis.core.polar import (
    polar_state,
)
from tsm_analysis.core.targets import LineTarget, StationaryTarget
from tsm_analysis.engines import run_scenarios
from tsm_analysis.results.metrics import sliding_band
from tsm_analysis.scenario import DiscSpec, FieldSpec, RobotSpec, Scenario, SimulationSpec
from tsm_analysis.scenario.library import SlidingLaw, sliding_scenario
from tsm_analysis.scenario.plan import robot_field
from tsm_analysis.studies import convergence, lyapunov, singularity

H = 1e-3


SIM = settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])


unit = st.floats(-1.0, 1.0)


vec = st.tuples(unit, unit).map(np.array)


@SIM
@given(
    r0=st.floats(1.0, 4.0),
    beta_r=st.floats(0.5, 2.0),
    K=st.floats(0.5, 3.0),
    tv=vec,
    bearing=st.floats(0.0, 2 * np.pi),
)
def test_S_decreases_at_least_at_rate_K_sqrt_2S_while_reaching(r0, beta_r, K, tv, bearing):
    """S' <= -K sqrt(2S), i.e. d sqrt(2S)/dt <= -K, on every sampled step of the reaching phase.

    Tolerance: a step where a component of S changes sign, or lies within the
    band 2 K h, is excluded (the held sgn command overshoots there); elsewhere
    the decrease of sqrt(2S) over a step must be at least 0.99 K h.
    """
    target = LineTarget((0.0, 0.0), tuple(tv))
    law = SlidingLaw(beta_r, K=K)
    sc = sliding_scenario(r0, law, h=H, capture_radius=1e-3, target=target, on_surface=False, bearing=bearing)
    s1_0 = float(-tv @ [np.cos(bearing), np.sin(bearing)] + beta_r * r0**0.6)
    reach = theory.reaching_time(s1_0, 0.0, K)
    sc = sc.replace(
        simulation=SimulationSpec(h=H, horizon=min(sc.simulation.horizon, reach + 0.3), capture_radius=1e-3)
    )
    tr = run_scenarios([sc], "batch")[0].robot("robot1")
    band = sliding_band(K, H, "sign", 0.0)
    root2S = np.hypot(tr.S1, tr.S2)
    steps = (
        (np.sign(tr.S1[1:]) == np.sign(tr.S1[:-1]))
        & (np.sign(tr.S2[1:]) == np.sign(tr.S2[:-1]))
        & (np.minimum(np.abs(tr.S1[1:]), np.abs(tr.S1[:-1])) > band)
        & ((np.minimum(np.abs(tr.S2[1:]), np.abs(tr.S2[:-1])) > band) | (np.abs(tr.S2[:-1]) < 1e-12))
        & (tr.r[:-1] > 0.05)
    )
    assume(steps.sum() >= 10)
    decrease = -np.diff(root2S)[steps] / H
    assert decrease.min() >= 0.99 * K


@SIM
@given(
    r0=st.floats(0.2, 2.0),
    beta_r=st.floats(1.0, 2.0),
    mn=st.sampled_from(convergence.EXPONENTS),
    moving=st.booleans(),
)
def test_convergence_time_formula_against_simulation(r0, beta_r, mn, moving):
    """t_f within 1 % of n/(n-m) (r0^((n-m)/n) - eps^((n-m)/n)) / beta_r at h = 1e-3, eps = 1e-3.

    Where the sampled law resolves the last stretch: its sliding band 2 K h at most a quarter of the
    sliding speed at the capture radius, beta_r eps^(m/n). Beyond that (m/n near 1) the error is
    still O(h), with a larger constant: the next test.
    """
    m, n = mn
    assume(2 * 1.0 * H <= 0.25 * beta_r * 1e-3 ** (m / n))
    target = LineTarget((0.0, 0.0), (0.3, -0.4)) if moving else StationaryTarget((0.0, 0.0))
    sc = sliding_scenario(r0, SlidingLaw(beta_r, m, n), h=H, capture_radius=1e-3, target=target)
    measured = run_scenarios([sc], "batch")[0].metrics["robot1"]["convergence_time"]
    expected = theory.convergence_time(r0, beta_r, m, n, 1e-3)
    assert measured is not None
    assert abs(measured - expected) <= 1e-2 * expected


def test_where_the_band_is_coarse_the_sampled_error_is_still_first_order_and_the_ideal_engine_exact():
    # Found by random exploration: m/n = 6/7, r0 = 2, beta_r = 1.25 is 1.1 % early at h = 1e-3, where
    # 2 K h = 2e-3 is 60 % of beta_r eps^(m/n) = 3.35e-3.
    from tsm_analysis.scenario.edit import with_settings

    expected = theory.convergence_time(2.0, 1.25, 6, 7, 1e-3)
    errors = []
    for h in (1e-3, 5e-4, 2.5e-4):
        sc = sliding_scenario(
            2.0, SlidingLaw(1.25, 6, 7), h=h, capture_radius=1e-3, target=StationaryTarget((0.0, 0.0))
        )
        errors.append(abs(run_scenarios([sc], "batch")[0].metrics["robot1"]["convergence_time"] - expected))
    assert errors[0] > 1e-2 * expected  # the case the 1 % test leaves out
    assert errors[0] / errors[1] == pytest.approx(2.0, rel=0.2) and errors[1] / errors[2] == pytest.approx(2.0, rel=0.2)
    sc = sliding_scenario(2.0, SlidingLaw(1.25, 6, 7), h=1e-3, capture_radius=1e-3, target=StationaryTarget((0.0, 0.0)))
    ideal = run_scenarios([with_settings(sc, mode="ideal")], "batch")[0].metrics["robot1"]["convergence_time"]
    assert ideal == pytest.approx(expected, rel=1e-9)


@given(mn=st.sampled_from(singularity.EXPONENTS))
def test_singularity_verdict_agrees_with_numerical_blow_up(mn):
    """The pure law's fitted exponent names the same behaviour as 2m vs n; off the surface it always blows up."""
    m, n = mn
    on, off = singularity.evaluate(
        [singularity.SingularityCase("ideal_sliding", m, n), singularity.SingularityCase("ideal_off_surface", m, n)],
        "batch",
    )
    expected = "vanishing" if theory.is_nonsingular(m, n) else "bounded" if 2 * m == n else "unbounded"
    assert on["numeric_verdict"] == expected
    assert abs(on["fitted_exponent"] - theory.singularity_exponent(m, n)) < 1e-6
    assert off["numeric_verdict"] == "unbounded"


@SIM
@given(
    start=st.tuples(st.floats(-4.0, -2.0), st.floats(-1.5, 1.5)),
    goal=st.tuples(st.floats(2.0, 4.0), st.floats(-1.5, 1.5)),
    potential=st.sampled_from(["paper", "corrected"]),
)
@example(start=(-3.0, 0.0), goal=(2.0, 0.0), potential="paper")
def test_L_decreases_along_simulated_tracking_mode(start, goal, potential):
    """Started on the surface round a disc: every in-band sample away from the target has g . w <= |g| band (1+r)."""
    target = StationaryTarget(goal)
    base = Scenario(
        "prop",
        robots=(RobotSpec("robot1", start, (0.0, 0.0), target),),
        discs=(DiscSpec((0.0, 0.0), 0.8),),
        field=FieldSpec(kind=potential, grad_tolerance=0.0),
        simulation=SimulationSpec(h=H, horizon=1.0, capture_radius=1e-2),
    )
    field = robot_field(base, 0)
    p, zero = np.asarray(start), np.zeros(2)
    ps = polar_state(p, zero, np.asarray(goal), zero)
    d = field(ps, p, zero, np.asarray(goal), zero, np.zeros((0, 2)), np.zeros((0, 2)))
    v = -d.beta_r * ps.r**0.6 * ps.e_r + ps.r * d.beta_theta * ps.e_theta
    sc = base.replace(robots=(RobotSpec("robot1", start, tuple(v), target),))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        tr = run_scenarios([sc], "batch")[0].robot("robot1")
    band = sliding_band(1.0, H, "sign", 0.0)
    terms = lyapunov.potential_rate(
        field.potential,
        tr.position,
        tr.velocity,
        tr.target_position,
        tr.target_velocity,
        np.zeros((tr.time.size, 0, 2)),
        np.zeros((tr.time.size, 0, 2)),
    )
    # Away from critical points of L (|grad L| ~ r in open space): at a saddle (a start on the disc's
    # axis, found by random exploration) the step's second-order term outgrows the first-order bound.
    tracking = (
        (np.maximum(np.abs(tr.S1), np.abs(tr.S2)) <= band) & (tr.r > 0.1) & (tr.beta_r > 0) & (tr.grad_L > 0.1 * tr.r)
    )
    assert tracking.sum() > 100
    tol = terms["grad_L"] * band * (1 + tr.r)
    assert np.all(terms["relative"][tracking] <= tol[tracking])
    assert np.all(np.diff(tr.L)[tracking[:-1]] <= (tol * H)[:-1][tracking[:-1]] + 1e-12)
