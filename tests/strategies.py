"""Hypothesis strategies of random scenes, shared by the engine and equivalence tests.

:func:`scenes` draws a scene on a square window with 0-2 discs and two robots,
each with a moving target, an estimator, an actuator and a disturbance; its
pieces (:func:`targets`, :func:`estimators`, :func:`actuators`,
:func:`disturbances`) are strategies of their own.
"""

from __future__ import annotations

from hypothesis import assume
from hypothesis import strategies as st

from tsm_analysis.core.targets import CircleTarget, LineTarget, StationaryTarget, WaypointTarget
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

#: The step of every drawn scene.
H = 1e-3


def window(half: float) -> tuple[WallSpec, ...]:
    return (
        WallSpec((half, 0.0), (-1.0, 0.0)),
        WallSpec((-half, 0.0), (1.0, 0.0)),
        WallSpec((0.0, half), (0.0, -1.0)),
        WallSpec((0.0, -half), (0.0, 1.0)),
    )


coord = st.floats(-3.0, 3.0, allow_nan=False)
speed = st.floats(-1.5, 1.5, allow_nan=False)


@st.composite
def targets(draw):
    kind = draw(st.sampled_from(["stationary", "circle", "line", "waypoints"]))
    c = (draw(coord), draw(coord))
    if kind == "stationary":
        return StationaryTarget(c)
    if kind == "circle":
        return CircleTarget((0.0, 0.0), draw(st.floats(0.5, 2.5)), draw(st.floats(-0.6, 0.6)), draw(st.floats(-3, 3)))
    if kind == "line":
        return LineTarget(c, (draw(speed) / 3, draw(speed) / 3))
    return WaypointTarget((c, (draw(coord), draw(coord))), (0.0, draw(st.floats(0.3, 3.0))))


@st.composite
def estimators(draw):
    kind = draw(st.sampled_from(["oracle", "kf-cv", "kf-ca"]))
    if kind == "oracle":
        return EstimatorSpec()
    start = draw(st.floats(0.1, 0.5))
    return EstimatorSpec(
        kind=kind,
        process_noise=draw(st.floats(0.1, 2.0)),
        measurement_std=draw(st.floats(0.005, 0.05)),
        seed=draw(st.integers(0, 10_000)),
        dropout_windows=draw(st.sampled_from([(), ((start, start + 0.2),)])),
        line_of_sight=draw(st.booleans()),
    )


@st.composite
def actuators(draw):
    # Any subset of the four stages (mostly none, the paper's ideal actuator).
    if draw(st.booleans()):
        return ActuatorSpec()
    return ActuatorSpec(
        u_max=draw(st.sampled_from([None, 0.5, 2.0])),
        saturation=draw(st.sampled_from(["norm", "axis"])),
        rate_max=draw(st.sampled_from([None, 30.0])),
        lag=draw(st.sampled_from([0.0, 0.02])),
        delay=draw(st.integers(0, 2)),
    )


@st.composite
def disturbances(draw):
    kind = draw(st.sampled_from(["none", "none", "constant", "random"]))
    if kind == "constant":
        return DisturbanceSpec(kind=kind, value=(draw(speed) / 3, draw(speed) / 3))
    if kind == "random":
        return DisturbanceSpec(kind=kind, bound=draw(st.floats(0.0, 1.0)), hold=0.1, seed=draw(st.integers(0, 99)))
    return DisturbanceSpec()


@st.composite
def scenes(draw, horizon: float = 0.8):
    """A random scene: walls on a square window, 0-2 discs, two robots, moving targets."""
    half = draw(st.floats(4.0, 6.0))
    n_discs = draw(st.integers(0, 2))
    discs = tuple(
        DiscSpec((draw(st.floats(-1.0, 1.0)), draw(st.floats(-1.0, 1.0))), draw(st.floats(0.2, 0.6)))
        for _ in range(n_discs)
    )
    robots = []
    for k, sx in enumerate((1.0, -1.0)):
        # Each robot starts in its own half, outside the central discs' region.
        pos = (sx * draw(st.floats(2.0, half - 0.7)), draw(st.floats(-half + 0.7, half - 0.7)))
        robots.append(
            RobotSpec(
                f"robot{k + 1}",
                pos,
                (draw(speed), draw(speed)),
                draw(targets()),
                radius=draw(st.sampled_from([0.0, 0.2])),
                estimator=draw(estimators()),
                actuator=draw(actuators()),
                disturbance=draw(disturbances()),
            )
        )
    switching = draw(st.sampled_from(["sign", "sat", "tanh"]))
    controller = ControllerSpec(K=draw(st.floats(0.5, 3.0)), switching=switching, phi=draw(st.floats(0.02, 0.2)))
    field = FieldSpec(
        kind=draw(st.sampled_from(["paper", "corrected", "directionless"])),
        lam=draw(st.floats(0.05, 0.3)),
        wall_distance=draw(st.sampled_from(["abs", "square"])),
        beta_r=draw(st.floats(0.5, 1.5)),
        b_scaling=draw(st.sampled_from(["none", "clearance"])),
        scaling_distance=draw(st.floats(0.3, 2.0)),
    )
    try:
        return Scenario(
            "random",
            tuple(robots),
            discs=discs,
            walls=window(half),
            controller=controller,
            field=field,
            simulation=SimulationSpec(h=H, horizon=horizon, capture_radius=0.05),
        )
    except ValueError:
        assume(False)
