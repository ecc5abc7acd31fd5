"""The compiled floor's row times the kernel alone: numba compiles it before the timed call."""

from tsm_analysis.bench import compiled
from tsm_analysis.bench.scenes import bench_scene


def test_the_floor_is_compiled_before_the_call_that_is_timed(monkeypatch):
    calls = []

    def compile_on(loop, steps=None):
        calls.append(("compile", len(loop.scenarios)))

    monkeypatch.setattr(compiled, "compiled_advance", compile_on)
    monkeypatch.setattr(compiled, "_kernel", lambda *arguments: calls.append(("kernel", len(arguments))))
    run = compiled.floor_run([bench_scene(s, 1, 5) for s in range(3)])
    assert calls == [("compile", 1)]  # done by floor_run, on one scene of the same shape
    run()
    assert [name for name, _ in calls] == ["compile", "kernel"]  # the timed call runs the kernel only
