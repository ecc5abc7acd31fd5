"""Closed-loop behaviour against the theory, and the defined outcomes of degenerate cases."""

import dataclasses

import numpy as np
import pytest
from scipy.optimize import minimize

from tsm_analysis import closed_loop, load_scenario, simulate, theory
from tsm_analysis.core.targets import CircleTarget, LineTarget, StationaryTarget
from tsm_analysis.scenario import ControllerSpec, FieldSpec, RobotSpec, Scenario, SimulationSpec, WallSpec
from tsm_analysis.scenario.library import SlidingLaw, sliding_scenario
from tsm_analysis.scenario.plan import robot_field, robot_obstacles

EPS = 1e-3  # capture radius of the convergence-time tests


@pytest.fixture(scope="module")
def disc_runs():
    base = load_scenario("disc")
    return {
        kind: simulate(base.replace(field=dataclasses.replace(base.field, kind=kind)))
        for kind in ("paper", "corrected")
    }


def test_directionless_from_the_surface_converges_at_t_f():
    sc = sliding_scenario(5.0, SlidingLaw(1.0, 3, 5), h=1e-4, capture_radius=EPS)
    measured = simulate(sc).metrics["robot1"]["convergence_time"]
    expected = theory.convergence_time(5.0, 1.0, 3, 5, eps=EPS)
    assert measured == pytest.approx(expected, rel=1e-3)


def test_moving_target_converges_at_t_f():
    target = CircleTarget((0.0, 0.0), 2.0, 0.4, 0.0)
    sc = sliding_scenario(4.0, SlidingLaw(0.8, 3, 5), h=1e-4, capture_radius=EPS, target=target)
    result = simulate(sc)
    expected = theory.convergence_time(4.0, 0.8, 3, 5, eps=EPS)
    assert result.metrics["robot1"]["convergence_time"] == pytest.approx(expected, rel=1e-3)
    # Captured, the robot keeps tracking the moving target to the end.
    assert result.metrics["robot1"]["tracking_error"] <= EPS
    assert result.robot("robot1").r[-1] < 1e-5


def test_reaching_time_matches_exact_value_and_respects_bound():
    target = LineTarget((0.0, 0.0), (1.2, -0.9))
    sc = sliding_scenario(4.0, h=1e-4, capture_radius=EPS, target=target, on_surface=False, horizon=2.5)
    result = simulate(sc)
    tr = result.robot("robot1")
    s1_0, s2_0 = tr.S1[0], tr.S2[0]
    exact = theory.reaching_time(s1_0, s2_0, 1.0)
    bound = theory.reaching_time_bound(0.5 * (s1_0**2 + s2_0**2), 1.0)
    measured = result.metrics["robot1"]["reaching_time"]
    assert abs(s2_0) > 0.1 and abs(s1_0) > 0.1  # both components matter
    assert measured == pytest.approx(exact, rel=1e-3)
    assert measured <= bound
    # S falls at least as fast as the Liapunov rate S' <= -K sqrt(2 S), to O(K h).
    S = 0.5 * (tr.S1**2 + tr.S2**2)
    k = tr.time < measured
    assert np.all(np.sqrt(2 * S[k]) <= np.sqrt(2 * S[0]) - tr.time[k] + 2e-4)


def test_liapunov_L_decreases_in_tracking_mode(disc_runs):
    for kind, result in disc_runs.items():
        m = result.metrics["robot1"]
        tr = result.robot("robot1")
        sc = result.scenario
        pot = robot_field(sc, 0).potential
        tracking = (tr.time >= m["reaching_time"]) & (tr.r > 0.3)
        assert tracking.sum() > 1000
        ev = pot.evaluate(tr.position, tr.target_position, np.zeros((len(tr.time), 0, 2)))
        np.testing.assert_allclose(ev.value, tr.L)
        rate = np.sum(ev.gradient * (tr.velocity - tr.target_velocity), axis=-1)
        assert rate[tracking].max() < 0, kind
        assert np.diff(tr.L[tracking]).max() < 0, kind


def test_corrected_potential_captures_while_paper_potential_stalls_at_its_offset(disc_runs):
    corrected = disc_runs["corrected"]
    fine = corrected.scenario.replace(
        simulation=dataclasses.replace(corrected.scenario.simulation, capture_radius=1e-4)
    )
    m = simulate(fine).metrics["robot1"]
    assert m["status"] == "converged" and m["convergence_time"] < 10.0

    paper = disc_runs["paper"]
    mp = paper.metrics["robot1"]
    assert mp["status"] == "trapped" and mp["convergence_time"] is None
    tr = paper.robot("robot1")
    pot = robot_field(paper.scenario, 0).potential
    t_end = tr.target_position[-1]
    no_mobiles = np.zeros((0, 2))
    crit = minimize(
        lambda p: pot.evaluate(p, t_end, no_mobiles).value,
        tr.position[-1],
        jac=lambda p: pot.evaluate(p, t_end, no_mobiles).gradient,
        tol=1e-12,
    )
    offset = float(np.hypot(*(crit.x - t_end)))
    tail = tr.r[tr.time > 0.8 * tr.time[-1]]
    print(f"paper potential offset from the target: {offset:.4f}; robot's mean range {tail.mean():.4f}")
    assert 0.1 < offset < 0.3
    assert tail.mean() == pytest.approx(offset, rel=0.05)
    assert tail.min() > 0.5 * offset


def test_local_minimum_gives_trapped():
    # A target beyond a wall: L has a minimum in front of the wall.
    sc = Scenario(
        "wall-trap",
        (RobotSpec("robot1", (-3.0, 1.0), (0.0, 0.0), StationaryTarget((4.0, 0.0))),),
        walls=(WallSpec((2.0, 0.0), (-1.0, 0.0)),),
        field=FieldSpec(kind="paper"),
        simulation=SimulationSpec(h=1e-3, horizon=8.0, capture_radius=1e-2),
    )
    m = simulate(sc).metrics["robot1"]
    assert m["status"] == "trapped"
    assert m["min_clearance"] > 0 and m["final_range"] > 2.0


def test_collision_is_reported_with_its_time():
    sc = Scenario(
        "crash",
        (RobotSpec("robot1", (5.0, 0.0), (4.0, 0.0), StationaryTarget((0.0, 0.0))),),
        walls=(WallSpec((6.0, 0.0), (-1.0, 0.0)),),
        simulation=SimulationSpec(h=1e-3, horizon=1.0),
    )
    result = simulate(sc)
    m = result.metrics["robot1"]
    assert m["status"] == "collision"
    tr = result.robot("robot1")
    # The robot stops where its path met the wall, x = 6, and stays there.
    k = int(np.flatnonzero(tr.halted > 0.5)[0])
    np.testing.assert_allclose(tr.position[k:, 0], 6.0, atol=1e-12)
    np.testing.assert_array_equal(tr.velocity[k:], 0.0)
    np.testing.assert_array_equal(tr.position[k:], np.broadcast_to(tr.position[k], tr.position[k:].shape))
    # The contact lies on the step before: the time is interpolated along it.
    assert tr.time[k - 1] <= m["collision_time"] <= tr.time[k]
    x0, x1 = tr.position[k - 1, 0], tr.position[k - 1, 0] + 1e-3 * tr.velocity[k - 1, 0]
    x1 += 0.5 * 1e-6 * tr.acceleration[k - 1, 0]
    assert m["collision_time"] == pytest.approx(tr.time[k - 1] + 1e-3 * (6.0 - x0) / (x1 - x0), rel=1e-9)
    assert 0.2 < m["collision_time"] < 0.4
    assert m["min_clearance"] <= 1e-12
    # From the halt on the command is zero.
    np.testing.assert_array_equal(tr.acceleration[k:], 0.0)


def test_continuous_mode_with_a_boundary_layer():
    base = sliding_scenario(3.0, h=1e-2, capture_radius=1e-2, horizon=4.0)
    sc = base.replace(
        controller=ControllerSpec(switching="sat", phi=0.05),
        simulation=dataclasses.replace(base.simulation, mode="continuous", solver="RK45"),
    )
    cl = closed_loop(sc)
    assert cl.isctime(strict=True)
    m = simulate(sc).metrics["robot1"]
    assert m["status"] == "converged"
    assert m["convergence_time"] == pytest.approx(theory.convergence_time(3.0, eps=1e-2), rel=0.02)


def test_two_robots_avoid_each_other():
    sc = Scenario(
        "swap",
        (
            RobotSpec("r1", (3.0, 0.1), (0.0, 0.0), StationaryTarget((-3.0, 0.0)), radius=0.2),
            RobotSpec("r2", (-3.0, -0.1), (0.0, 0.0), StationaryTarget((3.0, 0.0)), radius=0.2),
        ),
        field=FieldSpec(kind="corrected"),
        simulation=SimulationSpec(h=1e-3, horizon=10.0, capture_radius=1e-2),
    )
    result = simulate(sc)
    for name in ("r1", "r2"):
        assert result.metrics[name]["status"] == "converged", result.metrics[name]
        assert result.metrics[name]["min_clearance"] > 0


def test_a_users_own_potential_drives_the_unchanged_controller():
    """The direction field is an interface: supply a potential, keep the controller."""
    from tsm_analysis.core.direction import SteepestDescent
    from tsm_analysis.core.potential import PaperPotential, Potential, PotentialEval

    class Doubled(Potential):
        """2 L: the same descent direction, so the same trajectory as L."""

        def __init__(self, inner):
            self.inner = inner

        def evaluate(self, position, target, mobile_centres):
            ev = self.inner.evaluate(position, target, mobile_centres)
            return PotentialEval(*(2.0 * np.asarray(x) for x in ev))

    base = load_scenario("disc")
    sc = base.replace(simulation=dataclasses.replace(base.simulation, horizon=3.0))
    own = SteepestDescent(Doubled(PaperPotential(robot_obstacles(sc, 0))), grad_tolerance=2 * sc.field.grad_tolerance)
    mine = simulate(sc, fields={"robot1": own})
    reference = simulate(sc)
    np.testing.assert_allclose(mine.robot("robot1").position, reference.robot("robot1").position, atol=1e-9)
    np.testing.assert_allclose(mine.robot("robot1").L, 2 * reference.robot("robot1").L, rtol=1e-12)
    with pytest.raises(ValueError, match="fields"):
        closed_loop(sc, fields={"nobody": own})
