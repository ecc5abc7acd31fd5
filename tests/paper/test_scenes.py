"""Each scene predicate of ``paper.claims`` on hand-built traces: where it holds, fails, and is at the edge.

Expected margins are worked out by hand from the geometry of each trace (a
unit disc at the origin, robots of radius 0.1, walls at x, y = +-6).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tsm_analysis.paper.claims import (
    LENGTH_RESOLUTION,
    MOVING,
    converges_measure,
    disc_after_measure,
    diversion_measure,
    round_r1_measure,
    segment_distance,
    sentence,
    spike_cause_measure,
    verdict,
    walls_measure,
)

T9 = np.arange(0.0, 4.0 + 1e-9, 0.5)  # 9 samples, 0 .. 4 s


def _verdict(m, example, key):
    return verdict(m.margin, m.partial, sentence(example, key).resolution)


def test_segment_distance_is_the_distance_to_the_nearest_point_of_each_segment():
    p = np.array([[0.0, 1.0], [3.0, 0.0], [0.0, 0.0]])
    a = np.array([[-1.0, 0.0], [-1.0, 0.0], [2.0, 2.0]])
    b = np.array([[1.0, 0.0], [1.0, 0.0], [2.0, 2.0]])  # the last is a point
    assert segment_distance(p, a, b) == pytest.approx([1.0, 2.0, math.sqrt(8.0)])


# --- 7.1: both robots avoid the walls near their start -----------------------------------------


def _wall_run(fake, low: float):
    """R1 from (5, -3.5) heading down to y = low and back; R2 from (-5, 3.5) heading left to x = -5.5, back."""
    y = np.array([-3.5, -4.5, low, -4.5, -3.5, -3.0, -2.5, -2.0, -2.0])
    p1 = np.column_stack([np.full(9, 5.0), y])
    x = np.array([-5.0, -5.5, -5.2, -4.5, -4.0, -3.5, -3.0, -2.5, -2.5])
    p2 = np.column_stack([x, np.full(9, 3.5)])
    tgt = np.zeros((9, 2))
    traces = {"robot1": fake.trace(T9, p1, tgt), "robot2": fake.trace(T9, p2, tgt)}
    v0 = {"robot1": (0.4, -1.8), "robot2": (-1.2, 0.0)}
    return fake.run(traces, velocities=v0)


def test_walls_hold_where_each_robot_nears_the_wall_it_heads_for_and_turns(fake):
    m = walls_measure(_wall_run(fake, -5.5))
    # R1: bottom wall, clearance from 2.4 (y = -3.5) down to 0.4 (y = -5.5): min(2.4 - 0.4, 0.4) = 0.4.
    # R2: left wall, from 0.9 (x = -5) to 0.4 (x = -5.5): min(0.5, 0.4) = 0.4.
    assert m.margin == pytest.approx(0.4) and _verdict(m, "7.1", "walls") == "yes"
    assert m.measured == "R1 nearest 0.4 (from 2.4), R2 nearest 0.4 (from 0.9)"


def test_walls_fail_where_a_robot_touches_and_are_at_the_edge_within_a_pixel(fake):
    touch = walls_measure(_wall_run(fake, -5.95))  # clearance -0.05
    assert touch.margin == pytest.approx(-0.05) and _verdict(touch, "7.1", "walls") in ("partly", "no")
    edge = walls_measure(_wall_run(fake, -5.895))  # clearance 0.005, under the 0.01 resolution
    assert edge.margin == pytest.approx(0.005) and LENGTH_RESOLUTION == 0.01
    assert _verdict(edge, "7.1", "walls") == "at the edge"


def test_walls_fail_where_a_robot_moves_straight_away_from_the_wall(fake):
    res = _wall_run(fake, -5.5)
    y = np.linspace(-3.5, -1.5, 9)  # R1 goes up: it never nears the bottom wall
    res.robot("robot1").position = np.column_stack([np.full(9, 5.0), y])
    m = walls_measure(res)
    assert m.margin == pytest.approx(0.0) and _verdict(m, "7.1", "walls") != "yes"


# --- 7.2: both divert round the disc as it comes between robot and target ----------------------

AROUND = np.array([[-4, 0], [-3, 0.5], [-2, 1], [-1, 1.5], [0, 2], [1, 1.5], [2, 1], [3, 0.5], [4, 0]], float)
THROUGH = np.column_stack([np.linspace(-4, 4, 9), np.zeros(9)])
ABOVE = np.column_stack([np.linspace(-4, 4, 9), np.full(9, 3.0)])


def _diversion(fake, p1, p2, ms=None, t2=None):
    traces = {
        "robot1": fake.trace(T9, p1, np.tile([4.0, 0.0], (9, 1))),
        "robot2": fake.trace(T9, p2, np.tile([4.0, 0.0], (9, 1)) if t2 is None else t2),
    }
    return diversion_measure(fake.run(traces, ms))


def test_diversion_holds_round_the_disc(fake):
    m = _diversion(fake, AROUND, AROUND)
    # The segment from (-4, 0) to (4, 0) runs through the centre: cut 1.1 (disc 1 + robot 0.1).
    # The path's nearest samples to the disc, (-1, 1.5) and (1, 1.5): sqrt(3.25) - 1.1.
    assert m.margin == pytest.approx(math.sqrt(3.25) - 1.1)
    assert _verdict(m, "7.2", "diversion") == "yes"
    assert m.measured.startswith("R1 cut 1.1, clear 0.703")


def test_diversion_fails_through_the_disc_or_when_the_disc_is_never_between(fake):
    through = _diversion(fake, AROUND, THROUGH)
    assert through.margin == pytest.approx(-1.1) and _verdict(through, "7.2", "diversion") == "partly"
    # A path along y = 3 to a target at (4, 3): the disc never comes within 3 of the segment.
    above = _diversion(fake, AROUND, ABOVE, t2=np.tile([4.0, 3.0], (9, 1)))
    assert above.margin == pytest.approx(1.1 - 3.0)


def test_diversion_needs_convergence_and_is_at_the_edge_when_grazing(fake):
    ms = {"robot1": fake.metrics(), "robot2": fake.metrics(status="timeout", convergence_time=None)}
    short = AROUND.copy()
    short[-1] = (3.5, 0.0)  # it ends 0.5 short of its target
    m = _diversion(fake, AROUND, short, ms)
    assert m.margin == pytest.approx(-0.5) and "R2 cut 1.1, clear 0.703, not converged (0.5 off)" in m.measured
    graze = AROUND.copy()
    graze[4] = (0.0, 1.105)  # the top of the path 0.005 outside the grown disc
    graze[3], graze[5] = (-1.0, 2.0), (1.0, 2.0)
    m = _diversion(fake, graze, graze)
    assert m.margin == pytest.approx(0.005) and _verdict(m, "7.2", "diversion") == "at the edge"


# --- 7.3: round robot 1 while it moves, the disc, convergence, the spike ------------------------

#: R2 from (5, 0) to its target at (-3, 0): round R1 at (3, 0.0 -> -0.8), then over the disc.
P2 = np.array([[5, 0], [4, 0], [3, 0.5], [2, 0.3], [1, 0.8], [0, 1.0], [-1, 0.8], [-2, 0.3], [-3, 0]], float)


def _p1(moving: bool) -> np.ndarray:
    y = -0.2 * np.arange(9) if moving else np.zeros(9)
    return np.column_stack([np.full(9, 3.0), y])


def _mobile(fake, moving=True, peak_at=2, ms=None):
    u = np.ones(9)
    u[peak_at] = 17.0
    traces = {
        "robot1": fake.trace(T9, _p1(moving), np.tile([3.0, 0.5], (9, 1))),
        "robot2": fake.trace(T9, P2, np.tile([-3.0, 0.0], (9, 1)), u),
    }
    return fake.run(traces, ms, discs=[_disc(0.5)])


def _disc(r):
    from types import SimpleNamespace

    return SimpleNamespace(centre=(0.0, 0.0), radius=r)


def test_robot2_goes_round_robot1_while_it_moves(fake):
    res = _mobile(fake)
    m = round_r1_measure(res)
    # Closest approach at t = 1 s: R2 (3, 0.5), R1 (3, -0.4): clearance 0.9 - 0.2.
    # R1 in R2's line at t = 0: segment (5, 0)-(-3, 0) through (3, 0): cut 0.2.
    # R1 moves 0.4 in the second about t = 1 s (samples 0.5 s apart).
    assert m.margin == pytest.approx(min(0.2, 0.7, 0.4 - MOVING))
    assert _verdict(m, "7.3", "round-r1") == "yes"


def test_robot2_round_a_stopped_robot1_is_not_the_scene(fake):
    m = round_r1_measure(_mobile(fake, moving=False))
    assert m.margin == pytest.approx(-MOVING) and _verdict(m, "7.3", "round-r1") == "no"


def test_then_the_disc_confronts_robot2(fake):
    m = disc_after_measure(_mobile(fake))
    # After the closest approach (t = 1 s), at t = 1.5 s the segment (2, 0.3)-(-3, 0) passes the origin
    # at 0.3 * 3 / sqrt(25.09): cut 0.6 - that.
    d = 0.3 * 3.0 / math.hypot(5.0, 0.3)
    assert m.margin == pytest.approx(0.6 - d) and _verdict(m, "7.3", "disc-after") == "yes"


def test_then_robot2_converges_or_not(fake):
    assert converges_measure(_mobile(fake)).margin == pytest.approx(10.0 - 4.0)
    ms = {"robot1": fake.metrics(), "robot2": fake.metrics(status="timeout", convergence_time=None)}
    m = converges_measure(_mobile(fake, ms=ms))
    assert m.margin == pytest.approx(-10.0) and _verdict(m, "7.3", "converges") == "no"
    assert m.measured.startswith("R2 not converged")


def test_the_spike_is_the_avoidance_of_robot1_only_where_robot1_is_nearest(fake):
    near_r1 = spike_cause_measure(_mobile(fake, peak_at=2))
    # At t = 1 s: R1 0.7 away; the disc |(3, 0.5)| - 0.6, the walls 6 - 3 - 0.1 = 2.9.
    assert near_r1.margin == pytest.approx(math.hypot(3.0, 0.5) - 0.6 - 0.7)
    near_disc = spike_cause_measure(_mobile(fake, peak_at=5))
    # At t = 2.5 s: R2 at (0, 1), the disc 1 - 0.6 = 0.4 away, R1 at (3, -1) sqrt(13) - 0.2.
    assert near_disc.margin == pytest.approx(0.4 - (math.sqrt(13.0) - 0.2))
    assert _verdict(near_r1, "7.3", "spike-cause") == "yes" and _verdict(near_disc, "7.3", "spike-cause") == "no"


def test_a_collision_fails_every_scene(fake):
    ms = {"robot1": fake.metrics(), "robot2": fake.metrics(status="collision", collision_time=1.0)}
    res = _mobile(fake, ms=ms)
    for measure in (round_r1_measure, disc_after_measure, converges_measure, spike_cause_measure):
        assert measure(res).margin == -math.inf
