"""The benchmark command: JSON structure on tiny sizes (no timing asserted)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from tsm_analysis.bench import bench_scene, numpy_loop
from tsm_analysis.engines.batch import advance, prepare


def test_numpy_loop_steps_the_same_scenes_as_the_batch():
    scenes = [bench_scene(s, 2, 30) for s in range(2)]
    rec = advance(prepare(scenes), steps=30)
    np.testing.assert_allclose(numpy_loop(scenes, 30), rec[-1, :, :, 0:2], rtol=0, atol=1e-12)
    with pytest.raises(ValueError, match="n_discs"):
        bench_scene(0, -1)


def test_compiled_floor_computes_what_the_batch_engine_computes():
    pytest.importorskip("numba")
    from tsm_analysis.bench.compiled import compiled_advance

    loop = prepare([bench_scene(s, 3, 40) for s in range(3)])
    np.testing.assert_allclose(compiled_advance(loop), advance(loop), rtol=0, atol=1e-9)
    directionless = bench_scene(0).replace(field=dataclasses.replace(bench_scene(0).field, kind="directionless"))
    with pytest.raises(ValueError, match="compiled floor"):
        compiled_advance(prepare([directionless]))
