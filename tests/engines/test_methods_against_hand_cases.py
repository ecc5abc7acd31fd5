"""Each method against hand-built cases: a disc straight ahead, and the filter's forward invariance."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

import tsm_analysis as ta
from tsm_analysis.core.targets import StationaryTarget
from tsm_analysis.engines.batch import simulate_batch
from tsm_analysis.scenario import DiscSpec, RobotSpec, Scenario, SimulationSpec
from tsm_analysis.scenario.edit import with_method


def disc_ahead(speed: float = 0.0, horizon: float = 6.0) -> Scenario:
    # Robot at (-3.5, 0), a unit disc at the origin, the target at (3, 0): straight through the disc.
    robot = RobotSpec("robot1", (-3.5, 0.0), (speed, 0.0), StationaryTarget((3.0, 0.0)))
    return Scenario(
        "disc-ahead",
        (robot,),
        discs=(DiscSpec((0.0, 0.0), 1.0),),
        simulation=SimulationSpec(h=1e-3, horizon=horizon, capture_radius=0.02),
    )


def test_pd_runs_into_the_disc_when_its_critically_damped_error_says():
    # d = x - 3 obeys d'' + 2 d' + d = 0 from d(0) = -6.5, d'(0) = 0: x(t) = 3 - 6.5 (1 + t) e^-t, which
    # meets the disc's edge x = -1 where (1 + t) e^-t = 4 / 6.5.
    t_contact = brentq(lambda t: (1 + t) * np.exp(-t) - 4.0 / 6.5, 0.0, 5.0)
    res = simulate_batch([with_method(disc_ahead(), "pd")])[0]
    m = res.metrics["robot1"]
    assert m["status"] == "collision"
    assert m["collision_time"] == pytest.approx(t_contact, abs=2e-3)


@pytest.mark.parametrize(("method", "safety"), [("pd", "cbf"), ("khatib", "none"), ("tsm", "cbf")])
def test_the_obstacle_aware_methods_stay_off_the_disc(method, safety):
    res = simulate_batch([with_method(disc_ahead(), method, safety)])[0]
    m = res.metrics["robot1"]
    assert m["status"] != "collision" and m["min_clearance"] > 0.0
    if method == "khatib":  # the attraction and the repulsion balance in front of the disc: a local minimum
        assert m["status"] == "trapped" and res.signal("robot1_p[0]")[-1] < -1.0


def test_mpc_keeps_its_margin_from_the_disc_it_sees_ahead():
    # A local solver from a symmetric start: it stops in front of the disc rather than choose a side, but
    # never nearer than its margin at the plan's knots.
    sc = with_method(disc_ahead(horizon=4.0).replace(simulation={"h": 0.01}), "mpc", horizon=10, step=0.1)
    m = ta.simulate(sc).metrics["robot1"]
    assert m["status"] != "collision" and m["min_clearance"] > 0.5 * sc.controller.mpc.margin


def _clearances(res, sc):
    return np.concatenate([res.signal(f"{r.name}_clearance") for r in sc.robots])


@settings(max_examples=4, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(y=st.floats(-0.6, 0.6), speed=st.floats(0.0, 1.2), target_y=st.floats(-0.5, 0.5))
def test_the_barrier_holds_at_every_sample_where_the_programme_stayed_feasible(y, speed, target_y):
    # Forward invariance of h >= 0 (k0 = k1 = 4, roots -2, -2): every start here has h' + 2 h >= 0.
    sc = disc_ahead(speed, horizon=2.5)
    sc = sc.replace(robots={"robot1": {"position": (-3.5, y), "target": StationaryTarget((3.0, target_y))}})
    res = simulate_batch([with_method(sc, "pd", "cbf")])[0]
    assert (res.signal("robot1_cbf_infeasible") == 0).all()
    assert (_clearances(res, sc) > 0.0).all()


def test_a_barrier_with_complex_roots_lets_the_robot_through():
    """The planted bad gain: k1^2 < 4 k0 (roots -0.5 +- 5i) warns, and the clearance swings through 0."""
    sc = disc_ahead(1.5, horizon=3.0)
    with pytest.warns(UserWarning, match="complex"):
        bad = with_method(sc, "pd", "cbf", filter={"k0": 25.0, "k1": 1.0})
    res = simulate_batch([bad])[0]
    assert (res.signal("robot1_cbf_infeasible") == 0).all()  # every programme feasible, and yet
    assert res.metrics["robot1"]["status"] == "collision"
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        good = simulate_batch([with_method(sc, "pd", "cbf")])[0]
    assert (_clearances(good, sc) > 0.0).all()
