import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest

from tsm_analysis.studies import get_study, studies, write_outputs
from tsm_analysis.studies.kalman import (
    FF_TARGET,
    NOISE_LEVELS,
    ROBUST_HOLD,
    FeedforwardCase,
    NoiseCase,
    OcclusionCase,
    dropout_intervals,
    evaluate_feedforward,
    evaluate_noise,
    evaluate_occlusion,
    feedforward_figure,
    feedforward_table,
    noise_cases,
    noise_figure,
    noise_scenario,
    occlusion_figure,
    occlusion_scenario,
)


@pytest.fixture(scope="module")
def paper_rows():
    """Scene 7.1 with both filters at sigma = 0.01 (10 s at h = 0.01)."""
    cases = [NoiseCase("kf-cv", 0.01, "robust"), NoiseCase("kf-ca", 0.01, "robust")]
    return evaluate_noise(cases, "control")


def test_studies_are_registered():
    names = set(studies())
    assert {"kf-noise", "kf-feedforward", "kf-occlusion"} <= names
    full = noise_cases(False)
    for kind in ("kf-cv", "kf-ca"):
        assert len({c.sigma for c in full if c.kind == kind}) == len(NOISE_LEVELS) >= 5
    assert any(c.kind == "oracle" for c in full)
    assert {c.hold for c in full} == {"default", "robust"}
    sc = noise_scenario(full[-1])
    assert sc.field.kind == "corrected" and all(r.estimator.kind == full[-1].kind for r in sc.robots)
    assert sc.hold_radius == ROBUST_HOLD
    assert len({r.estimator.seed for r in sc.robots}) == len(sc.robots)


def test_robots_converge_on_the_paper_scene_with_both_filters(paper_rows):
    assert len(paper_rows) == 4  # two filters x two robots
    for row in paper_rows:
        assert row["status"] == "converged", row
        assert row["tracking_holds"], row
        assert row["convergence_time"] < 8.0
        assert row["steady_error"] < 0.02
        assert row["rmse_position"] < 0.01  # sigma_z = 0.01, filtered
        assert row["peak_control"] < 10.0


def test_noise_outputs_are_written(paper_rows, tmp_path):
    oracle = [{**r, "kind": "oracle", "sigma": 0.0} for r in paper_rows[:2]]
    table = pd.DataFrame(oracle + paper_rows)
    paths = write_outputs(get_study("kf-noise"), table, tmp_path)
    assert {p.suffix for p in paths} == {".csv", ".json", ".png"}
    assert all(p.stat().st_size > 0 for p in paths)
    plt.close(noise_figure(table))


def test_feedforward_disturbance_and_threshold(tmp_path):
    cases = [
        FeedforwardCase("oracle-ff", 1.0),
        FeedforwardCase("oracle-none", 1.0),
        FeedforwardCase("oracle-none", 2.0),
        FeedforwardCase("kf-ca-ff", 1.0),
    ]
    table = feedforward_table(evaluate_feedforward(cases, "control"))
    a = FF_TARGET.radius * FF_TARGET.omega**2
    rows = {(r.mode, r.K): r for r in table.itertuples()}
    # True feed-forward: no residual disturbance, tracking holds at K = 1 < |a_t|.
    assert rows[("oracle-ff", 1.0)].peak_d_r == 0.0 and rows[("oracle-ff", 1.0)].tracking_holds
    # Without it the radial disturbance reaches |a_t| = 1.5 > K = 1: tracking fails; K = 2 dominates it.
    assert a - 0.05 < rows[("oracle-none", 1.0)].peak_d_r <= a + 1e-9
    assert not rows[("oracle-none", 1.0)].tracking_holds
    assert rows[("oracle-none", 2.0)].tracking_holds
    assert rows[("oracle-none", 2.0)].peak_d_theta > rows[("oracle-none", 2.0)].K  # a_t.e_th / r outgrows K
    assert rows[("oracle-none", 1.0)].K_threshold == 2.0
    # The estimated acceleration removes most of the disturbance, so K = 1 is enough again.
    assert rows[("kf-ca-ff", 1.0)].median_d_theta < 0.5 * rows[("oracle-none", 2.0)].median_d_theta
    assert rows[("kf-ca-ff", 1.0)].tracking_holds
    plt.close(feedforward_figure(table))


def test_dropout_intervals():
    t = np.arange(8) * 0.5
    valid = np.array([1, 0, 0, 1, 1, 0, 1, 0], dtype=bool)
    assert dropout_intervals(t, valid) == [(0.5, 1.0), (2.5, 2.5), (3.5, 3.5)]
    assert dropout_intervals(t, np.ones(8, dtype=bool)) == []


def test_occlusion_run_coasts_and_recovers():
    case = OcclusionCase("kf-ca", horizon=6.0)
    sc = occlusion_scenario(case)
    assert sc.robots[0].estimator.line_of_sight
    table = pd.DataFrame(evaluate_occlusion([case], "control"))
    t, valid, std = table.t.to_numpy(), table.valid.to_numpy(dtype=bool), table.std_p.to_numpy()
    intervals = dropout_intervals(t, valid)
    assert len(intervals) == 1
    start, stop = intervals[0]
    assert 1.0 < start < stop < 4.0 and stop - start > 1.0
    inside = (t >= start) & (t <= stop)
    assert np.all(np.diff(std[inside]) > 0)  # the covariance grows while the filter coasts
    assert std[inside][-1] > 10 * std[t < start][-1]
    assert std[t >= stop + 0.5][0] < 0.2 * std[inside][-1]  # and shrinks once the target is seen again
    assert table.true_range.iloc[-1] < 0.1 * table.true_range.iloc[0]  # the robot kept going
    plt.close(occlusion_figure(table))
