"""The ideal engine: exact reaching, sliding held to the integrator's tolerance, the sampled loop converging to it."""

import dataclasses

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tsm_analysis import load_scenario, simulate, simulate_batch, theory
from tsm_analysis.core.targets import CircleTarget, LineTarget, StationaryTarget
from tsm_analysis.engines.ideal import SLIDING_TOLERANCE, simulate_ideal
from tsm_analysis.scenario import EstimatorSpec
from tsm_analysis.scenario.library import SlidingLaw, sliding_scenario


def _ideal(sc, **changes):
    return sc.replace(simulation=dataclasses.replace(sc.simulation, mode="ideal", **changes))


def _initial_sliding(sc):
    # S1(0), S2(0) of a directionless scene, by hand: w = v - t', S1 = w.e_r + beta r^(m/n), S2 = w.e_th / r.
    rob = sc.robots[0]
    t0 = rob.target(0.0)
    d = np.asarray(rob.position) - t0.position
    w = np.asarray(rob.velocity) - t0.velocity
    r = np.hypot(*d)
    e_r = d / r
    e_th = np.array([-e_r[1], e_r[0]])
    m, n = sc.controller.m, sc.controller.n
    return w @ e_r + sc.field.beta_r * r ** (m / n), (w @ e_th) / r


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    r0=st.floats(0.5, 4.0),
    K=st.floats(0.5, 3.0),
    bearing=st.floats(0.0, 6.28),
    target=st.sampled_from(["stationary", "line", "circle"]),
    mn=st.sampled_from([(3, 5), (2, 3), (5, 7)]),
)
def test_each_component_reaches_at_exactly_its_S0_over_K_and_then_stays_on_its_surface(r0, K, bearing, target, mn):
    motion = {
        "stationary": StationaryTarget((0.0, 0.0)),
        "line": LineTarget((0.0, 0.0), (0.6, -0.4)),
        "circle": CircleTarget((0.0, 0.0), 0.8, 0.5),
    }[target]
    sc = sliding_scenario(r0, SlidingLaw(1.0, *mn, K=K), target=motion, on_surface=False, bearing=bearing, h=1e-3)
    s1, s2 = _initial_sliding(sc)
    res = simulate(_ideal(sc))
    tr, ev = res.robot("robot1"), res.events["robot1"]
    expected = max(abs(s1), abs(s2)) / K
    assert ev["reaching_time"] == pytest.approx(expected, rel=1e-7)
    after = tr.time > ev["reaching_time"]
    if ev["riding_time"] is not None:
        after &= tr.time < ev["riding_time"]
    # To the integrator's tolerance: the dense output's relative error (rtol 1e-10 on a
    # velocity of order 1) divided by the range in S2 = w.e_theta / r, r >= the riding radius.
    bound = 10 * (sc.simulation.rtol + SLIDING_TOLERANCE) / np.maximum(tr.r[after], 1e-3)
    assert np.all(np.abs(tr.S1[after]) <= bound)
    assert np.all(np.abs(tr.S2[after]) <= bound)
    # While reaching, each |S_i| falls at exactly K (S_i' = -K sgn S_i).
    early = tr.time < min(abs(s1), abs(s2)) / K
    np.testing.assert_allclose(np.abs(tr.S1[early]), abs(s1) - K * tr.time[early], atol=1e-7)


@pytest.mark.parametrize("target", ["stationary", "line"])
def test_on_the_surface_the_range_follows_the_closed_form_and_converges_at_t_f(target):
    motion = StationaryTarget((0.0, 0.0)) if target == "stationary" else LineTarget((0.0, 0.0), (0.3, 0.2))
    sc = _ideal(sliding_scenario(3.0, SlidingLaw(1.0, 3, 5), target=motion, capture_radius=1e-3, h=1e-3))
    res = simulate(sc)
    tr = res.robot("robot1")
    ride = res.events["robot1"]["riding_time"]
    # r(t) = (r0^k - k beta t)^(1/k), k = 2/5, written out here rather than read from theory.
    before = tr.time < ride
    np.testing.assert_allclose(tr.r[before], (3.0**0.4 - 0.4 * tr.time[before]) ** 2.5, rtol=1e-7, atol=1e-12)
    t_f = 2.5 * (3.0**0.4 - 1e-3**0.4)
    assert res.metrics["robot1"]["convergence_time"] == pytest.approx(t_f, rel=1e-8)
    assert res.metrics["robot1"]["status"] == "converged"


def test_the_paper_scene_runs_without_chattering_and_matches_the_sampled_times():
    sc = load_scenario("paper-7.1")
    ideal = simulate(_ideal(sc))
    (sampled,) = simulate_batch([sc])
    for name in sc.robot_names:
        mi, ms = ideal.metrics[name], sampled.metrics[name]
        assert mi["status"] == ms["status"] == "converged"
        # The sampled reaching time is a sample inside the 2 K h band: within a few steps of the event.
        assert abs(mi["reaching_time"] - ms["reaching_time"]) < 5 * sc.simulation.h
        assert abs(mi["convergence_time"] - ms["convergence_time"]) < 5 * sc.simulation.h
        # No +-K band in tracking mode: the ideal u_theta stays below the sampled one's peak.
        assert mi["peak_u_theta"] < ms["peak_u_theta"]


@settings(max_examples=4, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(r0=st.floats(1.0, 3.0), bearing=st.floats(0.0, 6.28), vx=st.floats(-1.0, 1.0), vy=st.floats(-1.0, 1.0))
def test_the_sampled_loop_approaches_the_ideal_one_at_least_like_h(r0, bearing, vx, vy):
    law = SlidingLaw(1.0, 3, 5)
    base = sliding_scenario(r0, law, target=CircleTarget((0.0, 0.0), 0.8, 0.4), on_surface=False, bearing=bearing)
    base = base.replace(robots=(dataclasses.replace(base.robots[0], velocity=(vx, vy)),))
    base = base.replace(simulation=dataclasses.replace(base.simulation, horizon=1.0, capture_radius=0.05))
    ideal = simulate_ideal(_ideal(base, h=1e-3))
    p_ideal = ideal.robot("robot1").position
    # Up to the capture: after it each engine holds the robot its own way (hold law, riding).
    until = ideal.metrics["robot1"]["convergence_time"] or base.simulation.horizon
    errors = []
    steps = (2e-3, 1e-3, 5e-4, 2.5e-4)
    for h in steps:
        (res,) = simulate_batch([base.replace(simulation=dataclasses.replace(base.simulation, h=h))])
        tr = res.robot("robot1")
        keep = tr.time <= until
        # The ideal record is on a 1e-3 grid: compare where the grids meet.
        shared = np.isclose(np.mod(tr.time + 1e-12, 1e-3), 0.0, atol=1e-9) & keep
        k = np.rint(tr.time[shared] / 1e-3).astype(int)
        errors.append(np.max(np.hypot(*(tr.position[shared] - p_ideal[k]).T)))
    # O(h): the error per unit of h does not grow as h shrinks (the chattering of a
    # sampled sgn law sits anywhere in its O(K h) band, so the error need not fall evenly).
    per_h = np.array(errors) / np.array(steps)
    assert per_h[-1] <= 2.0 * per_h[:-1].max(), (errors, per_h)
    assert errors[-1] < max(errors[:-1])


def test_bad_inputs_name_the_field():
    sc = load_scenario("disc")
    with pytest.raises(ValueError, match=r"robots\[0\]\.estimator\.kind"):
        _ideal(sc.replace(robots=(dataclasses.replace(sc.robots[0], estimator=EstimatorSpec(kind="kf-cv")),)))
    with pytest.raises(ValueError, match="simulation.rtol"):
        _ideal(sc, rtol=0.0)
    with pytest.raises(ValueError, match="simulation.atol"):
        _ideal(sc, atol=-1e-12)
    with pytest.raises(ValueError, match="simulation.mode"):
        simulate_ideal(sc)


def test_theory_helpers_agree_with_the_hand_formulas_used_here():
    assert theory.convergence_time(3.0, 1.0, 3, 5, 1e-3) == pytest.approx(2.5 * (3.0**0.4 - 1e-3**0.4))


def test_a_latching_event_a_few_ulps_behind_the_one_that_ended_the_segment_fires_with_it():
    from tsm_analysis.engines.ideal import EVENT_WINDOW, IdealLoop, _initial_modes, _simultaneous

    sc = _ideal(sliding_scenario(3.0, SlidingLaw(1.0, 3, 5), h=1e-3))
    loop = IdealLoop(sc)
    y = np.array([*sc.robots[0].position, *sc.robots[0].velocity], dtype=float)
    modes = _initial_modes(loop, y)
    t0 = 1.0

    def crossing(at, direction):
        fn = (lambda t, y: at - t) if direction < 0 else (lambda t, y: t - at)
        fn.terminal, fn.direction = True, direction
        return fn

    events = [
        crossing(t0 + 1e-14, -1.0),  # crosses 1e-14 s later: simultaneous
        crossing(t0 + 10 * EVENT_WINDOW, -1.0),  # crosses well after: not
        crossing(t0 + 1e-14, 1.0),  # a rising latch inside the window
        crossing(t0 + 1e-14, -1.0),  # inside the window, but a reaching event: not a latch
    ]
    kinds = [("contact", 0), ("ride", 0), ("diverge", 0), ("reach", 0, 0)]
    assert _simultaneous(loop, events, kinds, [], t0, y, modes) == [("contact", 0), ("diverge", 0)]
    assert _simultaneous(loop, events, kinds, [("contact", 0)], t0, y, modes) == [("diverge", 0)]
