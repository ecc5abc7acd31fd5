"""The batch engine: grouping, blocks, records, and one scene builder with the python-control path."""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pytest

from tsm_analysis.core.signals import robot_signal_labels
from tsm_analysis.engines.batch import RECORDED_PER_ROBOT, advance, group_by_shape, prepare, shape_key, simulate_batch
from tsm_analysis.engines.control import simulate
from tsm_analysis.scenario import (
    ControllerSpec,
    Scenario,
    SimulationSpec,
    load_scenario,
)
from tsm_analysis.scenario.plan import robot_field, time_grid

H = 1e-3


def _short(sc: Scenario, horizon: float) -> Scenario:
    return sc.replace(simulation=dataclasses.replace(sc.simulation, h=H, horizon=horizon))


# No shrinking: each example runs python-control for a few seconds; the failing
# example is printed as drawn.


def test_mixed_shapes_keep_input_order():
    """Scenes of different shapes are grouped but come back in input order."""
    a = _short(load_scenario("disc"), 0.2)
    b = _short(load_scenario("directionless"), 0.2)
    c = _short(load_scenario("paper-7.1"), 0.2)
    scenes_in = [a, b, c, b.replace(name="b2"), a.replace(name="a2")]
    assert len(group_by_shape(scenes_in)) == 3
    out = simulate_batch(scenes_in)
    assert [r.scenario.name for r in out] == [sc.name for sc in scenes_in]
    np.testing.assert_array_equal(out[0].outputs, out[4].outputs)
    assert out[2].outputs.shape[0] == 2 * len(robot_signal_labels("r"))


def test_reduce_sees_each_scene_with_its_index():
    """reduce(i, result) is called with the input index, across shapes, and its values come back in input order."""
    a = _short(load_scenario("disc"), 0.2)
    b = _short(load_scenario("directionless"), 0.2)
    scenes_in = [a, b, a.replace(name="a2"), b.replace(name="b2")]
    full = simulate_batch(scenes_in)
    seen = []

    def reduce(i, res):
        seen.append(i)
        return (i, res.scenario.name, res.outputs.copy())

    got = simulate_batch(scenes_in, reduce=reduce)
    assert sorted(seen) == [0, 1, 2, 3] and seen != [0, 1, 2, 3]  # grouped by shape, so not in input order
    for i, (j, name, outputs) in enumerate(got):
        assert (j, name) == (i, scenes_in[i].name)
        np.testing.assert_array_equal(outputs, full[i].outputs)


def test_record_layout_and_validation():
    sc = _short(load_scenario("paper-7.1"), 0.01)
    loop = prepare([sc, sc])
    rec = advance(loop)
    assert rec.shape == (11, 2, 2, RECORDED_PER_ROBOT)
    np.testing.assert_array_equal(rec[0, 0, :, 0:2], [rob.position for rob in sc.robots])
    assert advance(loop, steps=3).shape == (3, 2, 2, RECORDED_PER_ROBOT)
    with pytest.raises(ValueError, match="steps"):
        advance(loop, steps=0)
    with pytest.raises(ValueError, match="scenarios"):
        prepare([])
    other = _short(load_scenario("disc"), 0.01)
    assert shape_key(other) != shape_key(sc)
    with pytest.raises(ValueError, match=r"scenarios\[1\]"):
        prepare([sc, other])
    with pytest.raises(ValueError, match=r"scenarios\[0\]: expected a Scenario, a built-in name or a path"):
        simulate_batch([3.0])
    assert simulate_batch(["disc"])[0].scenario == load_scenario("disc")
    assert simulate_batch([]) == []


def test_continuous_scenes_fall_back_to_python_control():
    sc = load_scenario("directionless").replace(
        controller=ControllerSpec(switching="tanh", phi=0.05),
        simulation=SimulationSpec(mode="continuous", h=1e-2, horizon=0.2, capture_radius=0.05),
    )
    (res,) = simulate_batch([sc])
    assert res.from_python_control
    assert res.metrics == simulate(sc).metrics


def _classes(field):
    # The classes a direction field is made of, outermost first.
    names, item = [], field
    while item is not None:
        names.append(type(item).__name__)
        inner = getattr(item, "field", None)
        item = inner if inner is not None else getattr(item, "potential", None)
    return names


@pytest.mark.parametrize("kind", ["directionless", "paper", "corrected"])
@pytest.mark.parametrize("scaling", ["none", "clearance"])
def test_the_batch_builds_its_fields_as_the_blocks_do(kind, scaling):
    # One builder (scenario.plan): every sampled scene runs on the batch engine, none falls back.
    sc = _short(load_scenario("disc"), 0.05)
    sc = sc.replace(field=dataclasses.replace(sc.field, kind=kind, b_scaling=scaling))
    loop = prepare([sc, sc])
    assert _classes(loop.field) == _classes(robot_field(sc, 0))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        (res,) = simulate_batch([sc])
    assert not res.from_python_control


def test_block_size_keeps_a_block_record_within_budget(monkeypatch):
    import tsm_analysis.engines.batch as batch

    short = _short(load_scenario("paper-7.1"), 0.2)
    assert batch.block_size(short) == batch.MAX_BLOCK
    long = _short(load_scenario("paper-7.1"), 200.0)
    per_scene = len(time_grid(long)) * 2 * batch.RECORDED_PER_ROBOT * 8
    assert batch.block_size(long) == batch.RECORD_BUDGET // per_scene < batch.MAX_BLOCK
    # Split into blocks of two, a group gives what one block gives.
    scenes = [
        short.replace(
            name=f"s{i}",
            robots=tuple(
                dataclasses.replace(rob, position=(rob.position[0] + 0.1 * i, rob.position[1])) for rob in short.robots
            ),
        )
        for i in range(5)
    ]
    whole = simulate_batch(scenes)
    monkeypatch.setattr(batch, "RECORD_BUDGET", 2 * len(time_grid(short)) * 2 * batch.RECORDED_PER_ROBOT * 8)
    assert batch.block_size(short) == 2
    for a, b in zip(whole, simulate_batch(scenes), strict=True):
        np.testing.assert_array_equal(a.outputs, b.outputs)
