"""The random-scene fuzz: a few hundred drawn scenes, and what must never happen in any of them."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tsm_analysis.cli import main
from tsm_analysis.studies import fuzz
from tsm_analysis.studies.fuzz import FAMILY_SIZE, FuzzCase, draw_scene, draw_shape, evaluate, swept_overlap, tabulate


@settings(max_examples=4, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**31 - 1), family=st.integers(0, 10**6))
def test_a_family_of_random_scenes_keeps_every_rule(seed, family):
    # One family (a batch of FAMILY_SIZE scenes of one shape) per example.
    chunk = [FuzzCase(seed, family * FAMILY_SIZE + i) for i in range(FAMILY_SIZE)]
    table = tabulate(evaluate(chunk))
    assert (table["status"] != "exception").all()
    assert not table["non_finite"].any()
    assert not table["tunnelled"].any(), table[table["tunnelled"]][["index", "robot", "overlap"]]
    assert not table["moved_after_halt"].any()
    assert not table["converged_outside"].any()
    assert set(table["status"]) <= {"converged", "collision", "diverged", "trapped", "timeout"}


def test_scenes_of_a_family_share_their_shape_and_differ_otherwise():
    a, b = draw_scene(FuzzCase(3, 5)), draw_scene(FuzzCase(3, 6))
    shape = draw_shape(3, 0)
    for sc in (a, b):
        assert len(sc.robots) == shape.robots and len(sc.walls) == shape.walls and len(sc.discs) == shape.discs
        assert (sc.controller.m, sc.controller.n, sc.simulation.h) == (shape.m, shape.n, shape.h)
    assert a.robots[0].position != b.robots[0].position
    assert draw_scene(FuzzCase(3, 5)) == a  # seeded: the same scene again


def test_the_swept_check_sees_a_step_through_a_disc():
    # The independent check, on a record doctored to jump a disc in one step.
    from tsm_analysis import simulate_batch
    from tsm_analysis.core.targets import StationaryTarget
    from tsm_analysis.scenario import DiscSpec, FieldSpec, RobotSpec, Scenario, SimulationSpec

    sc = Scenario(
        "jump",
        (RobotSpec("robot1", (-2.0, 0.0), (0.0, 0.0), StationaryTarget((2.0, 0.0))),),
        discs=(DiscSpec((0.0, 0.0), 0.5),),
        field=FieldSpec(kind="directionless"),
        simulation=SimulationSpec(h=0.1, horizon=0.3, capture_radius=0.5),
    )
    (res,) = simulate_batch([sc])
    assert swept_overlap(res, 0) == 0.0
    row = res.output_labels.index("robot1_p[0]")
    res.outputs[row] = [-2.0, -1.0, 1.0, 2.0]  # the second step crosses the disc's centre
    assert swept_overlap(res, 0) == pytest.approx(0.5)


def test_the_fuzz_command_writes_its_table_and_summary(tmp_path, capsys):
    assert main(["fuzz", "--scenes", "8", "--seed", "1", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "tunnelled" in out and (tmp_path / "fuzz-summary.csv").exists() and (tmp_path / "fuzz.csv").exists()
    summary = np.genfromtxt(tmp_path / "fuzz-summary.csv", delimiter=",", names=True, dtype=None, encoding=None)
    assert set(summary["robots"]) == {len(np.genfromtxt(tmp_path / "fuzz.csv", delimiter=",", skip_header=1))}
    assert fuzz.STUDY.name == "fuzz"


def test_readme_fuzz_table_is_the_recorded_run():
    from pathlib import Path

    import pandas as pd

    from tsm_analysis.studies.fuzz import summary_markdown

    root = Path(__file__).resolve().parents[2]
    recorded = pd.read_csv(root / "benchmarks" / "fuzz-summary.csv")
    assert int(recorded["robots"].iloc[0]) > 190_000
    readme = (root / "README.md").read_text()
    block = readme.split("<!-- fuzz-table -->\n")[1].split("<!-- /fuzz-table -->")[0]
    assert block == summary_markdown(recorded)


def _orbiting(speed: float):
    """A robot 0.1 from a stationary target, moving across the line to it at `speed`: theta' = 10 speed."""
    import dataclasses

    from tsm_analysis.scenario import load_scenario

    base = load_scenario("directionless")
    robot = dataclasses.replace(base.robots[0], position=(0.1, 0.0), velocity=(0.0, speed))
    return base.replace(robots=(robot,), simulation=dataclasses.replace(base.simulation, horizon=0.05))


@pytest.mark.slow
def test_a_planted_fast_orbit_is_classed_by_its_centripetal_command():
    from tsm_analysis.engines import run_scenarios

    result = run_scenarios([_orbiting(12.0)])[0]
    cause, when = fuzz.peak_cause(result, 0)
    peak = result.metrics["robot1"]["peak_accel"]
    assert cause == "in a fast orbit of the target" and peak > 0.5 * 0.1 * 120.0**2 and when < 0.01
    slow = run_scenarios([_orbiting(0.0)])[0]  # at rest, at the same range: the peak is eq. 4's near the target
    assert fuzz.peak_cause(slow, 0)[0] == "at the start"


def test_every_cause_has_its_note_and_the_causes_count_only_robots_outside_failures():
    import pandas as pd

    assert set(fuzz.CAUSE_NOTES) == set(fuzz.PEAK_CAUSES)
    table = pd.DataFrame(
        {
            "status": ["timeout", "collision", "converged", "timeout"],
            "blowup_1e3": [True, True, True, False],
            "peak_cause": ["at a field switch", "near a wall or disc", "at a field switch", "elsewhere"],
        }
    )
    assert fuzz.peak_causes(table) == {"at a field switch": 2}


def test_readme_causes_table_is_the_recorded_run():
    from pathlib import Path

    import pandas as pd

    root = Path(__file__).resolve().parents[2]
    recorded = pd.read_csv(root / "benchmarks" / "fuzz-causes-summary.csv")
    readme = (root / "README.md").read_text()
    block = readme.split("<!-- fuzz-causes -->\n")[1].split("<!-- /fuzz-causes -->")[0]
    assert block == fuzz.causes_markdown(recorded)
    assert recorded["item"].str.startswith(fuzz.CAUSE_ITEM).sum() >= 3


@pytest.mark.slow
@pytest.mark.parametrize(
    ("index", "robot", "cause"),
    [
        (207, "robot1", "in a fast orbit of the target"),
        (10, "robot2", "near the target"),
        (450, "robot1", "at a field switch"),
        (3506, "robot2", "at a field switch"),  # robot3's jump at the same sample, seen by robot2's field
    ],
)
def test_the_recorded_runs_causes_come_back_case_by_case(index, robot, cause):
    (row,) = [r for r in evaluate([FuzzCase(fuzz.DEFAULT_SEED, index)]) if r["robot"] == robot]
    assert row["blowup_1e3"] and row["status"] not in ("collision", "diverged")
    assert row["peak_cause"] == cause


@pytest.mark.parametrize("engine", ["batch", "control"])
def test_a_chunk_holds_one_run_at_a_time(engine, monkeypatch):
    # Each run is checked as it is made and dropped: when a run is checked, no earlier run is still alive.
    import weakref

    seen: list = []
    alive_at_each: list[int] = []
    real = fuzz.robot_rows

    def watched(case, result):
        alive_at_each.append(sum(ref() is not None for ref in seen))
        seen.append(weakref.ref(result))
        return real(case, result)

    monkeypatch.setattr(fuzz, "robot_rows", watched)
    chunk = [FuzzCase(7, i) for i in range(4)]
    if engine == "control":
        chunk = chunk[:2]
    rows = evaluate(chunk, engine)
    assert len(alive_at_each) == len(chunk) and max(alive_at_each) == 0
    assert {r["index"] for r in rows} == {c.index for c in chunk}
