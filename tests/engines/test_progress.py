"""Progress bars: the simulated time of one run in every mode, the scenes of a chunk; none changes a sample."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import tsm_analysis as ta
from tsm_analysis.engines import progress, run_scenarios
from tsm_analysis.engines.ideal import IdealLoop
from tsm_analysis.scenario import ControllerSpec, DisturbanceSpec
from tsm_analysis.scenario.edit import with_settings


@pytest.fixture
def at_once(monkeypatch):
    """Bars appear from the first instant (not after a second), so a short run shows one."""
    monkeypatch.setattr(progress, "DELAY", 0.0)


def _scenes() -> dict[str, ta.Scenario]:
    base = with_settings(ta.load_scenario("directionless"), horizon=1.0)
    disturbed = base.replace(
        robots=(dataclasses.replace(base.robots[0], disturbance=DisturbanceSpec(kind="random", bound=0.3, seed=3)),)
    )
    smooth = base.replace(controller=ControllerSpec(switching="tanh", phi=0.05))
    return {
        "sampled": disturbed,
        "continuous": with_settings(smooth, mode="continuous"),
        "ideal": with_settings(base, mode="ideal"),
    }


@pytest.mark.parametrize("mode", ["sampled", "continuous", "ideal"])
def test_simulate_shows_the_simulated_time_in_every_mode_and_changes_nothing(mode, at_once, capsys):
    scene = _scenes()[mode]
    original = IdealLoop.__dict__["rhs"]
    quiet = ta.simulate(scene)
    assert capsys.readouterr().err == ""
    shown = ta.simulate(scene, progress=True)
    err = capsys.readouterr().err
    assert f"simulate directionless ({mode})" in err and "100%" in err and "1/1 s simulated" in err
    np.testing.assert_array_equal(shown.outputs, quiet.outputs)
    assert shown.metrics == quiet.metrics
    assert IdealLoop.__dict__["rhs"] is original  # the ideal engine's right-hand side is its own again


def test_a_followed_method_is_restored_when_the_run_fails():
    class Loop:
        def rhs(self, t, y):
            raise RuntimeError("the integration failed")

    original = Loop.__dict__["rhs"]
    bar = progress.TimeBar(1.0, "x", enabled=False)
    with pytest.raises(RuntimeError), progress.following(Loop, "rhs", bar, time_argument=1):
        Loop().rhs(0.5, None)
    assert Loop.__dict__["rhs"] is original

    class System:
        def _rhs(self, t, x, u):
            return t

    system = System()
    with progress.following(system, "_rhs", bar):
        assert system._rhs(0.25, None, None) == 0.25
        assert "_rhs" in vars(system)
    assert "_rhs" not in vars(system) and system._rhs(0.5, None, None) == 0.5


def test_the_time_bar_never_goes_back_nor_past_the_horizon():
    bar = progress.TimeBar(2.0, "x", enabled=False)
    for t in (0.5, 0.2, 3.0, 1.0):
        bar.advance(t)
    assert bar.shown == 2.0
    bar.close()
    short = progress.TimeBar(2.0, "x", enabled=False)
    short.advance(0.5)
    short.close(finished=False)
    assert short.shown == 0.5


@pytest.mark.parametrize("engine", ["batch", "control"])
def test_a_list_of_scenes_shows_its_scenes_inside_scene_progress(engine, at_once, capsys, monkeypatch):
    made, real = [], progress.scenes_bar
    monkeypatch.setattr(progress, "scenes_bar", lambda count: made.append(real(count)) or made[-1])
    scenes = [with_settings(ta.load_scenario("directionless"), horizon=h) for h in (0.2, 0.3, 0.4)]
    plain = run_scenarios(scenes, engine)
    assert capsys.readouterr().err == "" and made == [None]
    with progress.scene_progress("demo"):
        shown = run_scenarios(scenes, engine)
    assert "demo (scenes)" in capsys.readouterr().err
    assert made[-1].n == made[-1].total == 3  # every scene counted, the bar closed
    for a, b in zip(plain, shown, strict=True):
        np.testing.assert_array_equal(a.outputs, b.outputs)
    assert progress.scenes_bar(3) is None  # outside the block: no bar
