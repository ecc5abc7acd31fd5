"""Study 1 (convergence): quick form against the closed forms of theory."""

import numpy as np
import pytest

from tsm_analysis.cli import main
from tsm_analysis.studies import convergence, studies


@pytest.fixture(scope="module")
def table():
    return convergence.run(quick=True, engine="batch")


def test_registered():
    assert studies()["convergence"] is convergence.STUDY


def test_convergence_time_matches_theory(table):
    tf = table[table["kind"] != "reaching"]
    assert len(tf) >= 5 and set(tf["target"]) >= {"stationary", "circle"}
    at_1e3 = tf[tf["h"] <= 1e-3]
    assert np.all(at_1e3["relative_error"] < 1e-2)
    # A shorter slide carries the same absolute error of a few h: a larger relative one.
    assert at_1e3["relative_error"].iloc[np.argmin(at_1e3["r0"])] > at_1e3["relative_error"].min()


def test_reaching_time_exact_and_below_the_liapunov_bound(table):
    rc = table[table["kind"] == "reaching"]
    assert len(rc) == 2
    assert np.all(rc["relative_error"] < 1e-2)
    assert np.all(rc["measured"] <= rc["bound"])
    crossing = rc[rc["target"] == "line"].iloc[0]
    assert crossing["bound"] > crossing["theory"] * 1.1  # both S1 and S2 nonzero: a loose bound


def test_first_order_in_h(table):
    orders = convergence.convergence_order(table)
    assert len(orders) == 1
    print("fitted order of convergence:", orders.to_dict("records"))
    assert orders["order"].iloc[0] == pytest.approx(1.0, abs=0.1)
    od = table[table["kind"] == "order"].sort_values("h")
    assert np.all(np.diff(od["relative_error"]) > 0)
    assert od["fitted_order"].notna().all()


def test_control_engine_gives_the_same_row():
    case = convergence.ConvergenceCase("t_f", 0.1, 1.0, 3, 5, "stationary")
    (a,), (b,) = convergence.evaluate([case], "control"), convergence.evaluate([case], "batch")
    assert a["measured"] == pytest.approx(b["measured"], rel=1e-12)


def test_make_target_rejects_unknown_kind():
    with pytest.raises(ValueError, match="kind"):
        convergence.make_target("spiral")


def test_sweep_command_writes_outputs(tmp_path):
    assert main(["sweep", "convergence", "--quick", "--out", str(tmp_path)]) == 0
    assert {"convergence.csv", "convergence.json", "convergence.png"} <= {p.name for p in tmp_path.iterdir()}
    assert all((tmp_path / f"convergence.{ext}").stat().st_size > 0 for ext in ("csv", "json", "png"))


def test_figure_axes_labelled(table):
    fig = convergence.figure(table)
    assert all(ax.get_xlabel() and ax.get_ylabel() for ax in fig.axes)
