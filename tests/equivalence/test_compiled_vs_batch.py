"""The benchmark's other paths (the numpy loop, the compiled floor) compute what the batch engine computes."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from tsm_analysis.bench import bench_scene, numpy_loop
from tsm_analysis.core.signals import RECORDED, offsets
from tsm_analysis.engines.batch import advance, prepare

RECORDED_OFFSETS = {name: cols.start for name, cols in offsets(RECORDED).items()}


def test_numpy_loop_steps_the_same_scenes_as_the_batch():
    scenes = [bench_scene(s, 2, 30) for s in range(2)]
    rec = advance(prepare(scenes), steps=30)
    np.testing.assert_allclose(numpy_loop(scenes, 30), rec[-1, :, :, 0:2], rtol=0, atol=1e-12)
    with pytest.raises(ValueError, match="n_discs"):
        bench_scene(0, -1)


def test_compiled_floor_computes_what_the_batch_engine_computes():
    pytest.importorskip("numba")
    from tsm_analysis.bench.compiled import compiled_advance

    scenes = [bench_scene(s, 3, 40) for s in range(3)]
    # A fourth scene whose robots crash within the run: robot1 into the wall, robot2 into the disc.
    fast = scenes[0].robots
    crash = (
        dataclasses.replace(fast[0], velocity=(150.0, 0.0)),
        dataclasses.replace(fast[1], velocity=(800.0, -600.0)),
    )
    scenes.append(scenes[0].replace(name="crash", robots=crash))
    loop = prepare(scenes)
    expected = advance(loop)
    assert expected[-1, 3, :, RECORDED_OFFSETS["halted"]].all()
    np.testing.assert_allclose(compiled_advance(loop), expected, rtol=1e-9, atol=1e-9)
    directionless = bench_scene(0).replace(field=dataclasses.replace(bench_scene(0).field, kind="directionless"))
    with pytest.raises(ValueError, match="compiled floor"):
        compiled_advance(prepare([directionless]))
