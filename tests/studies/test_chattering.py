"""Study 4 (chattering): the O(K h) band of the sampled sgn law and the boundary-layer trade."""

import numpy as np
import pytest

from tsm_analysis.studies import chattering, write_outputs


@pytest.fixture(scope="module")
def table():
    return chattering.run(quick=True, engine="batch")


def test_sign_band_is_of_order_K_h(table):
    sign = table[table["switching"] == "sign"]
    assert len(sign) == 3
    print(chattering.band_order(table).to_dict("records"))
    assert np.all((sign["band_over_Kh"] > 0.5) & (sign["band_over_Kh"] < 2.0))
    assert sign["band_order"].iloc[0] == pytest.approx(1.0, abs=0.1)
    # The sgn law switches every sample: its variation grows like 1/h.
    tv = sign.sort_values("h")["tv_u_r_per_s"].to_numpy()
    assert np.all(np.diff(tv) < 0) and tv[0] > 100


def test_boundary_layer_trades_band_for_smoothness_and_time(table):
    for law in ("sat", "tanh"):
        sub = table[table["switching"] == law].sort_values("phi")
        assert np.all(np.diff(sub["band_S1"]) > 0)  # band grows with phi (no feed-forward: S ~ phi d / K)
        assert np.all(sub["tv_u_r_per_s"] < 1.0)  # no switching
        delay = sub["convergence_delay"].to_numpy()
        assert delay[0] < delay[1] or np.isnan(delay[1])  # a wider layer costs time
        assert sub["residual_r"].iloc[-1] > sub["residual_r"].iloc[0]
    sign = table[(table["switching"] == "sign") & (table["h"] == 1e-3)].iloc[0]
    assert sign["tv_u_r_per_s"] > 1000 * table.loc[table["switching"] == "sat", "tv_u_r_per_s"].max()


def test_total_variation_rate():
    t = np.linspace(0.0, 2.0, 5)
    assert chattering.total_variation_rate(np.array([0.0, 1.0, 0.0, 1.0, 0.0]), t) == pytest.approx(2.0)
    with pytest.raises(ValueError, match="u"):
        chattering.total_variation_rate(np.zeros(1), np.zeros(1))


def test_feedforward_case_is_built():
    sc = chattering.scenario_for(chattering.ChatterCase("tanh", 1e-3, 0.02, 2.0, feedforward=True))
    assert sc.controller.switching == "tanh" and sc.controller.phi == 0.02 and sc.controller.K == 2.0
    assert sc.controller.feedforward


def test_outputs_written(tmp_path, table):
    paths = write_outputs(chattering.STUDY, table, tmp_path)
    assert {p.suffix for p in paths} == {".csv", ".json", ".png"}
    fig = chattering.figure(table)
    assert all(ax.get_xlabel() and ax.get_ylabel() for ax in fig.axes)
