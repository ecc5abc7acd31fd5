"""Study 5 (robustness): seeded success rates near obstacles against K and beta scaling."""

import numpy as np
import pytest

from tsm_analysis.engines import run_scenarios
from tsm_analysis.studies import robustness, write_outputs
from tsm_analysis.studies.stats import loglog_fit, wilson_interval


@pytest.fixture(scope="module")
def table():
    return robustness.run(quick=True, engine="batch")


def test_rates_and_intervals(table):
    assert len(table) == 8 and np.all(table["runs"] == 12)
    print(table[["start", "K", "rule", "success_rate", "success_low", "success_high", "collision_rate"]].to_string())
    print(robustness.verdict(table))
    for lo, rate, hi in (
        ("success_low", "success_rate", "success_high"),
        ("collision_low", "collision_rate", "collision_high"),
    ):
        assert np.all((table[lo] <= table[rate]) & (table[rate] <= table[hi]))
    assert np.all(table["success_rate"] + table["collision_rate"] <= 1.0)
    base = table[(table["K"] == 1.0) & (table["rule"] == "none")]
    assert np.allclose(base["success_gain"], 0.0)


def test_verdict_names_a_remedy_per_start(table):
    text = robustness.verdict(table)
    parts = text.split("; ")
    assert len(parts) == 2 and parts[0].startswith("obstacle") and parts[1].startswith("wall")
    assert all(("helps more" in p) or ("no significant difference" in p) for p in parts)
    fake = table.copy()
    fake.loc[(fake["K"] == 4.0) & (fake["rule"] == "none"), ["success_gain", "success_low", "success_high"]] = [
        0.5,
        0.99,
        1.0,
    ]
    assert robustness.verdict(fake).count("raising K helps more") == 2


def test_seeded_velocities_are_reproducible_and_shared():
    a = robustness.initial_velocity("wall", 3)
    assert a == robustness.initial_velocity("wall", 3)
    assert a != robustness.initial_velocity("obstacle", 3)
    speeds = [np.hypot(*robustness.initial_velocity("wall", i)) for i in range(200)]
    assert 0 <= min(speeds) and max(speeds) <= robustness.V_MAX
    with pytest.raises(ValueError, match="start"):
        robustness.initial_velocity("roof", 0)
    cases = robustness.cases(quick=True)
    same = {robustness.scenario_for(c).robots[0].velocity for c in cases if c.sample == 0 and c.start == "wall"}
    assert len(same) == 1  # common random numbers across settings


def test_batch_with_scaling_equals_the_control_path():
    cases = [robustness.RobustCase("wall", 1.0, rule, 1.0, 2, 4e-3, 0.4) for rule in ("none", "clearance")]
    scenes = [robustness.scenario_for(c) for c in cases]
    fast, slow = run_scenarios(scenes, "batch"), run_scenarios(scenes, "control")
    for a, b in zip(fast, slow, strict=True):
        np.testing.assert_allclose(a.robot("robot1").position, b.robot("robot1").position, atol=1e-12)
        np.testing.assert_allclose(a.robot("robot1").beta_r, b.robot("robot1").beta_r, atol=1e-12)
    assert not np.allclose(fast[0].robot("robot1").beta_r, fast[1].robot("robot1").beta_r)
    with pytest.raises(ValueError, match="engine"):
        run_scenarios(scenes, "gpu")


def test_wilson_interval_known_values():
    lo, hi = wilson_interval(0, 10)
    assert lo == 0.0 and hi == pytest.approx(0.2775, abs=1e-4)
    lo, hi = wilson_interval(50, 100)
    assert (lo, hi) == pytest.approx((0.4038, 0.5962), abs=1e-4)
    with pytest.raises(ValueError, match="successes"):
        wilson_interval(11, 10)
    with pytest.raises(ValueError, match="trials"):
        wilson_interval(0, 0)


def test_loglog_fit():
    x = np.geomspace(1e-3, 1.0, 5)
    assert loglog_fit(x, 3 * x**-0.4)[0] == pytest.approx(-0.4)
    with pytest.raises(ValueError, match="positive"):
        loglog_fit([1.0, 2.0], [0.0, 1.0])


def test_outputs_written(table, tmp_path):
    paths = write_outputs(robustness.STUDY, table, tmp_path)
    assert {p.suffix for p in paths} == {".csv", ".json", ".png"}
    fig = robustness.figure(table)
    assert all(ax.get_xlabel() and ax.get_ylabel() for ax in fig.axes)
