"""The compiled step against the numpy reference in core, on random scenes of every kind.

One evaluation of the law (every surface, switching law, field, scaling, wall
distance, capture rule, feed-forward choice, sampled and continuous time,
given switching values, halted robots, robots inside obstacles, at the
target and diverging) agrees with :func:`tsm_analysis.core.tsm.tsm_controller`
to 1e-12 relative; whole runs of the batch engine agree with its numpy
reference (:func:`tsm_analysis.engines.reference.reference_advance`), actuator
stages, disturbances and Kalman filters included.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from tsm_analysis.core.targets import CircleTarget, LineTarget, StationaryTarget
from tsm_analysis.core.tsm import ControlInput, tsm_controller, with_others_steps
from tsm_analysis.engines.batch import advance, group_by_shape, prepare
from tsm_analysis.engines.reference import reference_advance
from tsm_analysis.kernels import compiled_controller, pack_law
from tsm_analysis.scenario import (
    ActuatorSpec,
    ControllerSpec,
    DiscSpec,
    DisturbanceSpec,
    EstimatorSpec,
    FieldSpec,
    RobotSpec,
    Scenario,
    SimulationSpec,
    WallSpec,
)
from tsm_analysis.theory.family import SURFACES

#: One evaluation: the same arithmetic in the same order, up to the last bit of x ** q, tanh and hypot.
EVALUATION = 1e-12
#: Whole runs: the last-bit differences of each step, carried by the loop over a few hundred steps.
RUN = 1e-9

H = 1e-3


def _window(half: float) -> tuple[WallSpec, ...]:
    return (
        WallSpec((half, 0.0), (-1.0, 0.0)),
        WallSpec((-half, 0.0), (1.0, 0.0)),
        WallSpec((0.0, half), (0.0, -1.0)),
        WallSpec((0.0, -half), (0.0, 1.0)),
    )


@st.composite
def controllers(draw):
    surface = draw(st.sampled_from(SURFACES))
    laws = ["sign", "sat", "tanh"] + ([] if surface == "ntsm" else ["super-twisting"])
    m, n = (3, 5) if surface == "ntsm" else draw(st.sampled_from([(3, 5), (2, 3), (5, 7)]))
    return ControllerSpec(
        K=draw(st.floats(0.5, 3.0)),
        m=m,
        n=n,
        switching=draw(st.sampled_from(laws)),
        phi=draw(st.floats(0.02, 0.2)),
        feedforward=draw(st.booleans()),
        after_capture=draw(st.sampled_from(["track", "stop"])),
        surface=surface,
        alpha=draw(st.floats(0.2, 2.0)),
        hold_radius=draw(st.sampled_from([None, 0.3])),
    )


@st.composite
def scenes(draw, horizon: float = 0.3, extras: bool = False):
    """Two or three robots, walls, 0-2 discs, every controller and field choice."""
    half = draw(st.floats(4.0, 6.0))
    discs = tuple(
        DiscSpec((draw(st.floats(-1.0, 1.0)), draw(st.floats(-1.0, 1.0))), draw(st.floats(0.2, 0.6)))
        for _ in range(draw(st.integers(0, 2)))
    )
    robots = []
    for k in range(draw(st.integers(1, 3))):
        pos = (draw(st.floats(2.0, half - 0.7)) * (-1) ** k, draw(st.floats(-half + 0.7, half - 0.7)) + 0.4 * k)
        target = draw(
            st.sampled_from(
                [
                    StationaryTarget((0.5, -0.5)),
                    CircleTarget((0.0, 0.0), 2.0, 0.4, 0.3 * k),
                    LineTarget((0.0, 1.0), (0.3, -0.2)),
                ]
            )
        )
        extra = {}
        if extras:
            extra = {
                "actuator": draw(
                    st.sampled_from(
                        [
                            ActuatorSpec(),
                            ActuatorSpec(u_max=1.0, saturation="axis", delay=2),
                            ActuatorSpec(u_max=2.0, rate_max=30.0, lag=0.02),
                        ]
                    )
                ),
                "disturbance": draw(
                    st.sampled_from(
                        [
                            DisturbanceSpec(),
                            DisturbanceSpec(kind="constant", value=(0.2, -0.1)),
                            DisturbanceSpec(kind="random", bound=0.5, hold=0.05, seed=3),
                        ]
                    )
                ),
                "estimator": draw(
                    st.sampled_from([EstimatorSpec(), EstimatorSpec(kind="kf-cv", measurement_std=0.01, seed=k)])
                ),
            }
        v = (draw(st.floats(-1.5, 1.5)), draw(st.floats(-1.5, 1.5)))
        robots.append(RobotSpec(f"robot{k + 1}", pos, v, target, radius=draw(st.sampled_from([0.0, 0.2])), **extra))
    field = FieldSpec(
        kind=draw(st.sampled_from(["paper", "corrected", "directionless"])),
        lam=draw(st.floats(0.05, 0.3)),
        wall_distance=draw(st.sampled_from(["abs", "square"])),
        beta_r=draw(st.floats(0.5, 1.5)),
        b_scaling=draw(st.sampled_from(["none", "clearance"])),
        scaling_distance=draw(st.floats(0.3, 2.0)),
        grad_tolerance=draw(st.sampled_from([0.0, 1e-3])),
    )
    try:
        return Scenario(
            "random",
            tuple(robots),
            discs=discs,
            walls=_window(half),
            controller=draw(controllers()),
            field=field,
            simulation=SimulationSpec(h=H, horizon=horizon, capture_radius=0.05),
        )
    except ValueError:
        assume(False)


@st.composite
def states(draw, n_robots: int):
    """Robot and target states: anywhere, at the target, inside an obstacle, or far too fast."""
    p, v, tp, tv, ta = (np.zeros((1, n_robots, 2)) for _ in range(5))
    for j in range(n_robots):
        kind = draw(st.sampled_from(["free", "free", "at target", "near target", "fast"]))
        tp[0, j] = (draw(st.floats(-5.0, 5.0)), draw(st.floats(-5.0, 5.0)))
        tv[0, j] = (draw(st.floats(-1.0, 1.0)), draw(st.floats(-1.0, 1.0)))
        ta[0, j] = (draw(st.floats(-1.0, 1.0)), draw(st.floats(-1.0, 1.0)))
        p[0, j] = (draw(st.floats(-6.5, 6.5)), draw(st.floats(-6.5, 6.5)))
        v[0, j] = (draw(st.floats(-2.0, 2.0)), draw(st.floats(-2.0, 2.0)))
        if kind == "at target":
            p[0, j] = tp[0, j]
        elif kind == "near target":
            p[0, j] = tp[0, j] + draw(st.floats(-1e-4, 1e-4))
        elif kind == "fast":
            v[0, j] *= 1e7
    return p, v, tp, tv, ta


def _assert_close(ref, got, tol: float) -> None:
    for name in ref._fields:
        a, b = getattr(ref, name), getattr(got, name)
        if a is None:
            assert b is None, name
            continue
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        assert a.shape == b.shape, name
        np.testing.assert_allclose(b, a, rtol=tol, atol=tol, err_msg=name)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(data=st.data())
def test_one_evaluation_equals_the_numpy_law(data):
    """Every field of ControlOutput, 1e-12 relative, for every kind of scene and state."""
    sc = data.draw(scenes())
    loop = prepare([sc])
    R = loop.n_robots
    gains = loop.gains
    if data.draw(st.booleans()):
        gains = dataclasses.replace(gains, sample_time=0.0)  # continuous time: no sampled map, no step test
    p, v, tp, tv, ta = data.draw(states(R))
    centres, cvel = np.take(p, loop.others, axis=1), np.take(v, loop.others, axis=1)
    halted = np.array([[data.draw(st.booleans()) and data.draw(st.booleans()) for _ in range(R)]])
    switch = twisting = None
    if gains.switching == "super-twisting":
        twisting = tuple(np.array([[data.draw(st.floats(-2.0, 2.0)) for _ in range(R)]]) for _ in range(2))
    elif data.draw(st.booleans()):
        switch = tuple(np.array([[data.draw(st.floats(-1.5, 1.5)) for _ in range(R)]]) for _ in range(2))
    ref = tsm_controller(
        ControlInput(p, v, tp, tv, ta, centres, cvel),
        loop.field,
        loop.obstacles,
        gains,
        halted=halted,
        switch=switch,
        twisting=twisting,
    )
    if switch is None and gains.switching in ("sign", "super-twisting"):
        # A sign law's value at S within rounding of 0 is either side's.
        assume(np.all(np.abs(ref.S1) > 1e-9) and np.all(np.abs(ref.S2) > 1e-9))
    law = pack_law(loop.field, loop.obstacles, gains, switch_given=switch is not None)
    got = compiled_controller(
        law, ControlInput(p, v, tp, tv, ta, centres, cvel), halted=halted, switch=switch, twisting=twisting
    )
    _assert_close(ref, got, EVALUATION)
    # The contact test redone along the others' true steps (the batch's and the block's second pass).
    if R > 1 and gains.sample_time:
        others_a = np.take(ref.acceleration, loop.others, axis=1)
        ref2 = with_others_steps(ref, p, v, centres, cvel, others_a, loop.obstacles, gains)
        deferred = pack_law(loop.field, loop.obstacles, gains, defer_contact=True, switch_given=switch is not None)
        got2 = compiled_controller(
            deferred,
            ControlInput(p, v, tp, tv, ta, centres, cvel),
            halted=halted,
            switch=switch,
            twisting=twisting,
            mobile_accelerations=others_a,
        )
        np.testing.assert_allclose(got2.halt_at, ref2.halt_at, rtol=EVALUATION, atol=EVALUATION)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(batch=st.lists(scenes(extras=True), min_size=1, max_size=3))
def test_whole_runs_equal_the_numpy_batch_step(batch):
    """The compiled advance against reference_advance: actuator stages, disturbances, filters, capture, contact."""
    for indices in group_by_shape(batch).values():
        loop = prepare([batch[i] for i in indices])
        np.testing.assert_allclose(advance(loop), reference_advance(loop), rtol=RUN, atol=RUN)


def test_a_planted_change_in_the_kernel_is_seen(monkeypatch):
    """The evaluation test's comparison fails when one output differs in its 13th digit."""
    sc = Scenario(
        "planted",
        (RobotSpec("robot1", (3.0, 1.0), (0.2, -0.4), StationaryTarget((0.0, 0.0))),),
        walls=_window(5.0),
        controller=ControllerSpec(switching="tanh"),
        simulation=SimulationSpec(h=H, horizon=0.1),
    )
    loop = prepare([sc])
    seen = ControlInput(
        loop.position,
        loop.velocity,
        loop.target_position[0],
        loop.target_velocity[0],
        loop.target_acceleration[0],
        np.zeros((1, 1, 0, 2)),
        np.zeros((1, 1, 0, 2)),
    )
    ref = tsm_controller(seen, loop.field, loop.obstacles, loop.gains)
    got = compiled_controller(loop.law, seen)
    _assert_close(ref, got, EVALUATION)
    planted = got._replace(u_r=got.u_r * (1 + 1e-11))
    try:
        _assert_close(ref, planted, EVALUATION)
    except AssertionError:
        return
    raise AssertionError("a 1e-11 relative change passed the comparison")


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(data=st.data())
def test_the_ideal_right_hand_side_equals_its_numpy_reference(data):
    """IdealLoop.evaluate (compiled) against reference_evaluate on random states, times and modes."""
    from tsm_analysis.engines.ideal import IdealLoop, Modes

    sc = data.draw(scenes())
    # The ideal engine slides on polar components, with a static law.
    assume(sc.controller.switching != "super-twisting" and sc.controller.surface != "cartesian-tsm")
    sc = sc.replace(simulation=dataclasses.replace(sc.simulation, mode="ideal"))
    loop = IdealLoop(sc)
    R = loop.R
    flags = st.lists(st.booleans(), min_size=R, max_size=R).map(np.array)
    modes = Modes(
        np.array(data.draw(st.lists(st.lists(st.integers(0, 1), min_size=2, max_size=2), min_size=R, max_size=R))),
        np.array(
            data.draw(st.lists(st.lists(st.sampled_from([-1.0, 1.0]), min_size=2, max_size=2), min_size=R, max_size=R))
        ),  # fmt: skip
        data.draw(flags),
        data.draw(flags),
        np.zeros(R, bool),
        data.draw(flags),
        np.zeros(R, bool),
    )
    T = data.draw(st.integers(1, 3))
    p, v, _, _, _ = data.draw(states(R))
    y = np.tile(np.concatenate([p[0].reshape(-1), v[0].reshape(-1)]), (T, 1))
    y[1:] += data.draw(st.floats(-0.5, 0.5))
    t = np.linspace(0.0, data.draw(st.floats(0.0, 5.0)), T)
    got = loop.evaluate(t, y, modes)
    ref = loop.reference_evaluate(t, y, modes)
    if sc.controller.switching == "sign":
        # The sign of a reaching component is given; a sliding one's equivalent value is continuous.
        assume(np.all(np.abs(ref["out"].S1) > 1e-9) and np.all(np.abs(ref["out"].S2) > 1e-9))
    _assert_close(ref["out"], got["out"], EVALUATION)
    for key in ("accel", "sigma"):
        np.testing.assert_allclose(got[key], ref[key], rtol=EVALUATION, atol=EVALUATION, err_msg=key)
