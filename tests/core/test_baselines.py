"""PD tracking and Khatib's potential field on hand-built cases, their known failures shown."""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

from tsm_analysis.core.baselines import KhatibGains, PDGains, khatib_controller, khatib_repulsion, pd_controller
from tsm_analysis.core.obstacles import Obstacles
from tsm_analysis.core.plant import halting_step
from tsm_analysis.core.tsm import DIVERGED, ControlInput, TSMGains

NONE = np.zeros((0, 2))
H = 1e-3


def _run(law, p0, target, obstacles, steps, **gains):
    p, v = np.array(p0, dtype=float), np.zeros(2)
    loop = TSMGains(sample_time=H)
    path = []
    for _ in range(steps):
        seen = ControlInput(p, v, np.array(target, dtype=float), np.zeros(2), np.zeros(2), NONE, NONE)
        out = law(seen, obstacles, gains=loop, **gains)
        path.append(p.copy())
        p, v, halts = halting_step(p, v, out.acceleration, H, out.halt_at)
    return np.array(path), out


def test_pd_tracks_a_critically_damped_error_in_closed_form():
    """kd^2 = 4 kp: d(t) = d0 (1 + w t) exp(-w t), w = sqrt(kp), from rest (the ZOH step is O(h) off)."""
    kp = 4.0
    path, _ = _run(pd_controller, (3.0, -1.0), (0.0, 0.0), Obstacles(), 3000, pd=PDGains(kp=kp, kd=4.0))
    t = np.arange(3000) * H
    w = np.sqrt(kp)
    expected = np.outer((1 + w * t) * np.exp(-w * t), [3.0, -1.0])
    np.testing.assert_allclose(path, expected, atol=5e-3)


def test_pd_feeds_the_targets_acceleration_forward_and_stops_like_the_tsm_law():
    loop = TSMGains(sample_time=H, divergence_limit=10.0)
    out = pd_controller(
        ControlInput([1.0, 0.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [0.3, -0.2], NONE, NONE),
        Obstacles(),
        PDGains(kp=2.0, kd=1.0),
        loop,
    )
    np.testing.assert_allclose(out.acceleration, [0.3 - 2.0, -0.2])
    far = pd_controller(
        ControlInput([50.0, 0.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0], NONE, NONE),
        Obstacles(),
        PDGains(),
        loop,
    )
    assert float(far.halt_at) == DIVERGED and np.all(far.acceleration == 0.0)


def test_the_firas_repulsion_is_khatibs_formula_within_the_influence_distance_only():
    ob = Obstacles(disc_centres=[[0.0, 0.0]], disc_radii=[1.0], disc_lambda=[0.1])
    g = KhatibGains(eta=0.5, influence=1.0)
    value, grad, gap = khatib_repulsion(np.array([1.5, 0.0]), NONE, ob, g)
    # rho = 0.5: U = eta (1/rho - 1/rho0)^2 / 2 = 0.25, grad U = -eta (1/rho - 1/rho0) / rho^2 e_x = -2 e_x.
    assert float(gap) == 0.5 and float(value) == 0.25
    np.testing.assert_allclose(grad, [-2.0, 0.0])
    value, grad, _ = khatib_repulsion(np.array([2.5, 0.0]), NONE, ob, g)
    assert float(value) == 0.0 and np.all(grad == 0.0)


def test_khatibs_field_stalls_in_front_of_a_gate_narrower_than_its_influence():
    """Two discs at (1.5, +-0.6), radius 0.35: a gap of 0.5, under twice the influence distance 0.6.

    The target at the origin is behind the gate. On the axis the attraction kp x and the two repulsions
    balance at the root of an equation solved here by hand: a local minimum of U (stable across the axis,
    since the two repulsions push the robot back to it), where the robot stays for good.
    """
    ob = Obstacles(disc_centres=[[1.5, 0.6], [1.5, -0.6]], disc_radii=[0.35, 0.35], disc_lambda=[0.1, 0.1])
    g = KhatibGains(kp=1.0, kd=2.0, eta=0.3, influence=0.6)

    def axial_force(x: float) -> float:
        total = g.kp * x
        for cy in (0.6, -0.6):
            e = np.array([x - 1.5, -cy])
            rho = np.hypot(*e) - 0.35
            if rho < g.influence:
                total += -g.eta * (1 / rho - 1 / g.influence) / rho**2 * e[0] / np.hypot(*e)
        return total

    x_stall = brentq(axial_force, 1.6, 2.8)
    path, out = _run(khatib_controller, (3.0, 0.05), (0.0, 0.0), ob, 20000, khatib=g)
    np.testing.assert_allclose(path[-1], [x_stall, 0.0], atol=1e-4)
    assert float(out.r) > 1.5 and float(out.grad_L) < 1e-6  # a critical point of U, far from the target


def test_khatibs_goal_near_an_obstacle_is_not_reached():
    """The target 0.3 from a disc's surface, within the influence distance 1: U's minimum is off the target.

    On the axis through the disc's centre the minimum is where kp x balances the repulsion (x < 0 on the
    target's far side), solved by hand; the robot settles there, short of its target.
    """
    ob = Obstacles(disc_centres=[[0.6, 0.0]], disc_radii=[0.3], disc_lambda=[0.1])
    g = KhatibGains(kp=1.0, kd=2.0, eta=0.5, influence=1.0)

    def axial_force(x: float) -> float:
        rho = (0.6 - x) - 0.3
        return g.kp * x + g.eta * (1 / rho - 1 / g.influence) / rho**2

    x_min = brentq(axial_force, -2.0, 0.0)
    path, out = _run(khatib_controller, (-2.0, 0.0), (0.0, 0.0), ob, 20000, khatib=g)
    np.testing.assert_allclose(path[-1], [x_min, 0.0], atol=1e-6)
    assert abs(float(out.r) - abs(x_min)) < 1e-6 and abs(x_min) > 0.1
