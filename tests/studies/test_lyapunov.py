"""Study 3 (lyapunov): S against its reaching bound, and why L rises, on the paper scenes."""

import dataclasses

import numpy as np
import pytest

from tsm_analysis.engines import run_scenarios
from tsm_analysis.studies import lyapunov, write_outputs


@pytest.fixture(scope="module")
def table():
    return lyapunov.run(quick=True, engine="batch")


def test_one_row_per_robot_and_scene(table):
    assert len(table) == 6 and set(table["scene"]) == set(lyapunov.SCENES)


def test_S_stays_below_its_bound_during_reaching(table):
    assert np.all(table["max_bound_excess"] <= table["band"])
    reached = table[table["reaching_time"].notna()]
    assert len(reached) >= 4
    assert np.all(reached["reaching_time"] <= reached["reaching_bound"])


def test_L_decreases_in_tracking_mode_away_from_the_target(table):
    assert table["tracking_samples"].sum() > 100
    assert table["tracking_relative_violations"].sum() == 0
    assert np.nanmax(table["max_tracking_relative"]) < 0


def test_rises_of_L_are_explained(table):
    seconds = table[[c for c in table.columns if c.startswith("rise_s_")]].sum(axis=1)
    total = table["L_rising_fraction"] * 5.0
    np.testing.assert_allclose(seconds, total, atol=2 * table["h"].max())
    causes = set(table["worst_rise_cause"]) - {""}
    assert causes <= set(lyapunov.CAUSES)
    # In 7.3 robot1 starts beside its target and robot2 passes it: the mobile obstacle raises its L.
    r1 = table[(table["scene"] == "paper-7.3") & (table["robot"] == "robot1")].iloc[0]
    print(r1[[c for c in table.columns if c.startswith(("rise_s_", "worst_"))]].to_dict())
    assert r1["rise_s_mobile_obstacle"] > 0


def test_rate_terms_add_up_to_the_measured_rate_of_L():
    sc = lyapunov.scenario_for(lyapunov.LyapunovCase("paper-7.3", "corrected", 2e-3, 1.0))
    res = run_scenarios([sc], "batch")[0]
    r1, r2 = res.robot("robot1"), res.robot("robot2")
    pot = lyapunov._potential(sc, 1)
    terms = lyapunov.potential_rate(
        pot,
        r2.position,
        r2.velocity,
        r2.target_position,
        r2.target_velocity,
        r1.position[:, None, :],
        r1.velocity[:, None, :],
    )
    np.testing.assert_allclose(terms["L"], r2.L)
    total = terms["relative"] + terms["target"] + terms["mobile"]
    measured = np.gradient(terms["L"], r2.time)
    scale = np.max(np.abs(measured))
    assert np.max(np.abs(total[5:-5] - measured[5:-5])) < 2e-2 * scale
    assert np.max(np.abs(terms["mobile"])) > 0 and np.max(np.abs(terms["target"])) > 0


def test_classify_increase_orders_the_causes():
    n = 7
    terms = {
        "relative": np.array([1.0, 1.0, 1.0, 1.0, 0.0, 0.0, -1.0]),
        "target": np.array([0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0]),
        "mobile": np.array([0.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0]),
        "grad_L": np.ones(n),
    }
    r = np.array([1.0, 1.0, 1.0, 0.01, 1.0, 1.0, 1.0])
    in_band = np.array([False, True, False, True, True, True, True])
    critical = np.array([False, True, False, False, False, False, False])
    cause = lyapunov.classify_increase(terms, r, in_band, critical, band=1e-3, capture_radius=0.05)
    assert list(cause) == [
        "reaching",
        "offset minimum",
        "off surface",
        "captured",
        "mobile obstacle",
        "target motion",
        "",
    ]


def test_scene_without_potential_is_rejected():
    sc = lyapunov.scenario_for(lyapunov.LyapunovCase("paper-7.1", "paper", 2e-3, 0.1))
    flat = sc.replace(field=dataclasses.replace(sc.field, kind="directionless"))
    with pytest.raises(ValueError, match="no potential"):
        lyapunov._potential(flat, 0)


def test_outputs_written(table, tmp_path):
    assert len(table.attrs["series"]) == len(table) and not any(c.startswith("series") for c in table.columns)
    paths = write_outputs(lyapunov.STUDY, table, tmp_path)
    assert {p.suffix for p in paths} == {".csv", ".json", ".png"}
    fig = lyapunov.figure(table)
    assert all(ax.get_xlabel() and ax.get_ylabel() for ax in fig.axes)
    assert all(len(ax.get_lines()) >= 2 for ax in fig.axes)
