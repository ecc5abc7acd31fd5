import numpy as np
import pytest

from tsm_analysis.engines import run_scenarios
from tsm_analysis.paper.examples import RunSize, example_scenario
from tsm_analysis.paper.search.sensitivity import (
    DEFAULTS,
    RANGES,
    claim_spread,
    evaluate_cases,
    remeasure,
    sensitivity_cases,
    sensitivity_figure,
    sensitivity_table,
    vary_unstated,
)
from tsm_analysis.studies import get_study

REQUIRED = {"target_radius", "target_speed", "disc_radius", "robot_radius", "h", "capture_radius", "wall_distance"}


def test_the_study_is_registered_and_covers_every_unstated_parameter():
    study = get_study("paper-sensitivity")
    assert REQUIRED <= set(RANGES)
    for par, values in RANGES.items():
        assert DEFAULTS[par] in values
    full, quick = study.cases(False), study.cases(True)
    assert len(quick) < len(full)
    assert {c[2] for c in quick} == set(RANGES)
    assert len(full) == 3 * 2 * sum(len(v) for v in RANGES.values())


def test_vary_unstated_changes_only_its_parameter():
    base = example_scenario("7.2", "paper")
    assert vary_unstated(base, "target_radius", 3.0).robots[1].target.radius == 3.0
    # 0.8 units/s on A's circle of radius 2, anticlockwise: 0.4 rad/s.
    assert vary_unstated(base, "target_speed", 0.8).robots[0].target.omega == pytest.approx(0.4)
    assert vary_unstated(base, "disc_radius", 1.0).discs[0].radius == 1.0
    assert {r.radius for r in vary_unstated(base, "robot_radius", 0.1).robots} == {0.1}
    assert vary_unstated(base, "h", 2e-3).simulation.h == 2e-3
    sq = vary_unstated(base, "wall_distance", "square")
    assert sq.field.wall_distance == "square" and sq.robots == base.robots
    with pytest.raises(ValueError, match="parameter"):
        vary_unstated(base, "capture_radius", 0.1)


def test_remeasure_keeps_the_motion_and_moves_convergence():
    sc = example_scenario("7.3", "paper", RunSize("t", 4e-3, 2.0, (), (), 0.0, ()))
    (res,) = run_scenarios([sc], "batch")
    wide, narrow = remeasure(res, 0.3), remeasure(res, 1e-3)
    assert np.array_equal(wide.outputs, res.outputs)
    t_wide = wide.metrics["robot1"]["convergence_time"]
    t_narrow = narrow.metrics["robot1"]["convergence_time"]
    assert t_wide is not None and (t_narrow is None or t_narrow >= t_wide)


def test_evaluate_tabulate_and_draw():
    cases = [c for c in sensitivity_cases(True) if c[0] == "7.3" and c[2] in ("capture_radius", "disc_radius")]
    rows = evaluate_cases(cases, "batch")
    table = sensitivity_table(rows)
    assert set(table["parameter"]) == {"capture_radius", "disc_radius"}
    assert {"claim", "key", "signal", "measured", "margin", "holds"} <= set(table.columns)
    spread = claim_spread(table)
    assert (spread["min"] <= spread["max"]).all()
    fig = sensitivity_figure(table)
    assert len(fig.axes) >= 6
