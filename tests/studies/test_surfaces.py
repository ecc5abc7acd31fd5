"""The surfaces study: its cases, its statistics against direct computations, and its slide times against theory."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from tsm_analysis.studies import surfaces
from tsm_analysis.studies.registry import get_study
from tsm_analysis.studies.surfaces import SurfaceCase
from tsm_analysis.theory.family import SURFACES


def test_random_scenes_are_seeded_and_paired():
    a, b = surfaces.scene(SurfaceCase("tsm", "random", 7)), surfaces.scene(SurfaceCase("ntsm", "random", 7))
    assert a.robots == b.robots and a.discs == b.discs  # the same scene for every surface
    assert (a.controller.surface, b.controller.surface) == ("tsm", "ntsm")
    assert surfaces.draw_scene(7) == surfaces.draw_scene(7)
    assert len(surfaces.draw_scene(2).robots) == 1 and len(surfaces.draw_scene(3).robots) == 2


def test_cases_cover_every_surface():
    cases = surfaces.cases(quick=False, scenes=3)
    assert {c.surface for c in cases} == set(SURFACES)
    per = [c for c in cases if c.surface == "ntsm"]
    assert [c.kind for c in per].count("paper") == 3 and [c.kind for c in per].count("random") == 3
    assert get_study("surfaces").cases(True) == surfaces.cases(True)
    with pytest.raises(ValueError, match="case.kind"):
        surfaces.scene(SurfaceCase("tsm", "grid", 0))


@pytest.mark.parametrize("surface", SURFACES)
def test_slide_times_meet_each_surfaces_closed_form(surface):
    """Started on its curve, each surface reaches the capture radius in its theory's time (sampled, O(h))."""
    chunk = [SurfaceCase(surface, "slide", i) for i in (1, 3)]
    rows = surfaces.evaluate(chunk)
    for row in rows:
        assert row["status"] == "converged"
        assert row["convergence_time"] == pytest.approx(row["theory_time"], rel=0.015)


def _table():
    # Two surfaces, five robots each, statuses and times chosen by hand.
    rows = []
    for surface, times in (("tsm", [1.0, 2.0, 3.0, None, None]), ("linear", [4.0, 6.0, None, None, None])):
        for i, t in enumerate(times):
            rows.append(
                {
                    "surface": surface,
                    "kind": "random",
                    "index": i,
                    "scene": f"s{i}",
                    "robot": "robot1",
                    "status": "converged" if t is not None else "collision",
                    "convergence_time": t,
                    "reaching_time": None if t is None else t / 2,
                    "peak_u_r": 1.0,
                    "peak_u_theta": 1.0,
                    "peak_accel": float(i),
                    "control_effort": 1.0,
                    "band": 1.0 if t is not None else np.nan,
                    "theory_time": np.nan,
                    "r0": np.nan,
                }
            )
    return surfaces.tabulate(rows)


def test_summary_rates_and_means_with_intervals():
    summ = surfaces.summary(_table()).set_index(["surface", "item"])
    rate = summ.loc[("tsm", "rate converged")]
    assert rate["value"] == pytest.approx(0.6) and rate["robots"] == 5
    # Wilson 95 % for 3 of 5, written out.
    z, n, p = 1.959963984540054, 5, 0.6
    centre, half = (
        (p + z * z / (2 * n)) / (1 + z * z / n),
        z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n),
    )
    assert (rate["low"], rate["high"]) == pytest.approx((centre - half, centre + half))
    mean = summ.loc[("tsm", "mean convergence_time")]
    assert (mean["value"], mean["robots"]) == (2.0, 3) and 1.0 <= mean["low"] < 2.0 < mean["high"] <= 3.0
    # peak_accel averages every robot, converged or not.
    assert summ.loc[("linear", "mean peak_accel"), "value"] == pytest.approx(2.0)
    assert summ.loc[("linear", "rate collision"), "value"] == pytest.approx(0.6)


def test_cartesian_ratio_of_the_paper_rows():
    table = pd.DataFrame(
        {
            "surface": ["tsm", "cartesian-tsm", "tsm", "cartesian-tsm"],
            "kind": "paper",
            "scene": ["paper-7.1"] * 4,
            "robot": ["robot1", "robot1", "robot2", "robot2"],
            "convergence_time": [3.0, 6.0, 2.0, None],
        }
    )
    ratio = surfaces.cartesian_ratio(table).set_index("robot")["ratio"]
    assert ratio["robot1"] == pytest.approx(0.5) and np.isnan(ratio["robot2"])


def test_figure_draws(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    rows = surfaces.evaluate([SurfaceCase(s, "slide", 1) for s in ("tsm", "linear")])
    table = pd.concat([surfaces.tabulate(rows), _table()], ignore_index=True)
    fig = surfaces.figure(table)
    fig.savefig(tmp_path / "surfaces.png")
    assert len(fig.axes) == 4


ROOT = Path(__file__).resolve().parents[2]
RECORDED = ROOT / "paper" / "figures" / "surfaces.csv.gz"


def _recorded() -> pd.DataFrame:
    return pd.read_csv(RECORDED)


def test_report_tables_are_the_recorded_run():
    """paper/README.md's surfaces block is rendered from the committed full run, which is full size."""
    table = _recorded()
    assert (table[table["kind"] == "random"].groupby("surface")["index"].nunique() == surfaces.FULL_SCENES).all()
    report = (ROOT / "paper" / "README.md").read_text()
    block = report.split("<!-- surfaces:begin -->\n")[1].split("<!-- surfaces:end -->")[0]
    assert block == surfaces.surfaces_markdown(surfaces.summary(table), surfaces.cartesian_ratio(table))


@pytest.mark.slow
def test_recorded_rows_rerun_to_the_same_numbers():
    """Slide cases of every surface, and a two-robot random scene of two surfaces, rerun to the committed rows."""
    table = _recorded()
    chunk = [SurfaceCase(s, "slide", 2) for s in SURFACES]
    chunk += [SurfaceCase(s, "random", 1) for s in ("tsm", "cartesian-tsm")]
    fresh = pd.DataFrame(surfaces.evaluate(chunk))
    for _, row in fresh.iterrows():
        old = table[(table["surface"] == row["surface"]) & (table["kind"] == row["kind"])]
        old = old[(old["index"] == row["index"]) & (old["robot"] == row["robot"])].iloc[0]
        assert old["status"] == row["status"]
        for col in ("convergence_time", "reaching_time", "peak_accel", "control_effort", "band"):
            assert float(old[col]) == pytest.approx(float(row[col]), rel=1e-9, nan_ok=True)
