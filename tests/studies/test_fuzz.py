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
