"""The joint search: its design, its analysis on functions with known answers, a quick run end to end."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from tsm_analysis.paper.search import FULL, QUICK, check_samples, design_matrices, design_points, run_stages
from tsm_analysis.paper.search_analysis import best_rows, share_table, sobol_table
from tsm_analysis.paper.space import load_space, setting_scenario, violations

SPACE = load_space()


def test_design_is_saltelli_a_b_and_the_radial_matrices():
    d, n = 3, 8
    A, B = design_matrices(d, n, seed=1)
    pts = design_points(d, n, seed=1)
    assert pts.shape == (n * (d + 2), d)
    assert np.array_equal(pts[:n], A) and np.array_equal(pts[n : 2 * n], B)
    for i in range(d):
        ab = pts[(2 + i) * n : (3 + i) * n]
        assert np.array_equal(ab[:, i], B[:, i])
        assert np.array_equal(np.delete(ab, i, axis=1), np.delete(A, i, axis=1))
    assert np.array_equal(design_points(d, n, seed=1), pts)  # seeded


def test_full_design_has_at_least_4096_settings_per_example():
    for ex in ("7.1", "7.2", "7.3"):
        d = len(SPACE.of(ex))
        n = FULL.base_samples(d)
        assert n * (d + 2) >= 4096 and n & (n - 1) == 0 and (n // 2) * (d + 2) < 4096


def test_shape_chunks_are_each_one_batch_cut_evenly():
    """Every chunk of the quick design is one batch shape of the engine; a shape's run is cut evenly."""
    from tsm_analysis.engines.batch import group_by_shape
    from tsm_analysis.paper.search_cases import case_scenario, design_cases, shape_chunks

    cases = design_cases(QUICK)
    chunks = shape_chunks(cases, 3)
    assert [c for chunk in chunks for c in chunk] == cases
    assert max(map(len, chunks)) <= 3
    runs = []
    for chunk in chunks:
        scenes = [sc for _, sc, _ in (case_scenario(c, SPACE) for c in chunk) if sc is not None]
        assert len(group_by_shape(scenes)) <= 1
        settings = [SPACE.from_unit(c.example, c.unit) for c in chunk]
        run = {(c.potential, s["h"], s["feedforward"]) for c, s in zip(chunk, settings, strict=True)}
        assert len(run) == 1
        runs.append(run.pop())
    # A run's chunks are consecutive, as many as a chunk size of 3 needs, their sizes within one.
    for run in set(runs):
        at = [i for i, r in enumerate(runs) if r == run]
        assert at == list(range(at[0], at[-1] + 1))
        sizes = [len(chunks[i]) for i in at]
        assert max(sizes) - min(sizes) <= 1 and len(sizes) == -(-sum(sizes) // 3)
    with pytest.raises(ValueError, match="^size: expected a chunk size >= 1"):
        shape_chunks(cases, 0)


@pytest.mark.parametrize("bad", [0, 1, 3, 12, 2.0, True])
def test_samples_must_be_a_power_of_two(bad):
    with pytest.raises(ValueError, match="samples"):
        check_samples(bad)


def _synthetic(example: str, n: int, f) -> pd.DataFrame:
    # A design table whose one "claim" is a known function of the unit point.
    d = len(SPACE.of(example))
    pts = design_points(d, n, seed=5)
    rows = []
    for i, u in enumerate(pts):
        y = f(u)
        rows.append(
            {
                "example": example,
                "potential": "paper",
                "stage": "design",
                "index": i,
                "feasible": True,
                "unit": " ".join(map(str, u)),
                "score": y,
                "held": 0.0,
                "fake [x]: x": y,
                "fake [x]: holds": "yes" if u[0] < 0.3 else "no",
            }
        )
    return pd.DataFrame(rows)


def test_sobol_indices_of_a_linear_function_are_its_variance_shares():
    # y = 3 u0 + u1 with independent uniform u: S1 = ST = 9/10 and 1/10, zero elsewhere.
    table = _synthetic("7.1", 256, lambda u: 3 * u[0] + u[1])
    s = sobol_table(table, bootstrap=99).set_index("parameter")
    assert s.loc["target_radius", "S1"] == pytest.approx(0.9, abs=0.05)
    assert s.loc["target_speed", "S1"] == pytest.approx(0.1, abs=0.05)
    assert s.loc["target_radius", "ST"] == pytest.approx(0.9, abs=0.05)
    assert s.drop(index=["target_radius", "target_speed"])["ST"].abs().max() < 0.02
    assert (s["S1_low"] <= s["S1_high"]).all() and set(s["rows"]) == {256}


def test_sobol_leaves_out_base_rows_with_an_infeasible_setting():
    table = _synthetic("7.1", 64, lambda u: u[0])
    d = len(SPACE.of("7.1"))
    table.loc[(2 + 3) * 64 + 5, "feasible"] = False  # row 5 of AB_4
    s = sobol_table(table, bootstrap=9)
    assert set(s["rows"]) == {63} and set(s["dropped"]) == {1}
    assert len(s) == d


def test_share_is_the_fraction_of_base_points_where_a_claim_holds():
    table = _synthetic("7.1", 512, lambda u: u[0])
    share = share_table(table).iloc[0]
    assert share["settings"] == 1024  # A and B, not the radial matrices
    assert share["low"] <= 0.3 <= share["high"]
    assert share["share"] == pytest.approx(0.3, abs=0.03)


def test_best_row_is_the_highest_score_and_the_earliest_on_a_tie():
    table = pd.DataFrame(
        {
            "example": ["7.1"] * 4,
            "potential": ["paper"] * 4,
            "stage": ["refine", "design", "design", "A"],
            "index": [0, 7, 3, 0],
            "feasible": [True, True, True, True],
            "score": [2.0, 2.0, 1.0, 2.0],
        }
    )
    best = best_rows(table).iloc[0]
    assert (best["stage"], best["index"]) == ("A", 0)


@pytest.mark.slow
def test_quick_search_end_to_end(tmp_path):
    outcome = run_stages(quick=True, out=tmp_path, progress=False)
    table = outcome.table
    assert set(table["stage"]) == {"A", "design", "refine", "map"}
    # B makes at least as many claims hold as A, for every example searched.
    assert (outcome.best["B_held"] >= outcome.best["A_held"]).all()
    assert set(outcome.best["example"]) == {"7.1", "7.2", "7.3"}
    # Every setting evaluated satisfies the space's constraints; the others are marked.
    for _, r in table.iterrows():
        u = [float(x) for x in r["unit"].split()]
        sc = setting_scenario(r["example"], r["potential"], SPACE.from_unit(r["example"], u))
        assert (violations(SPACE, r["example"], sc) == []) == bool(r["feasible"])
    paths = {p.name for p in outcome.write(tmp_path / "out")}
    assert {"paper-search-best.csv", "paper-7.1-best.toml", "search-map-7.1.png", "search-sobol-7.2.png"} <= paths
    header = (tmp_path / "out" / "scenarios" / "paper-7.3-best.toml").read_text().splitlines()[0]
    assert header == "# Assumption set B of section 7.3 (paper potential)."
    # The chunks on disk give the same search back.
    again = run_stages(quick=True, out=tmp_path, resume=True, progress=False)
    pd.testing.assert_frame_equal(again.table, table)
    assert QUICK.potentials == ("paper",)


def _refine_jobs(h: float, ff: bool, population: int = 5):
    # One short run per example whose start has step h and feed-forward ff (held by the run).
    from tsm_analysis.paper.search_cases import design_cases
    from tsm_analysis.paper.search_refine import RefineCase

    jobs = []
    for ex in ("7.1", "7.2"):
        units = [
            c.unit
            for c in design_cases(QUICK)
            if c.example == ex
            and SPACE.from_unit(ex, c.unit)["h"] == h
            and SPACE.from_unit(ex, c.unit)["feedforward"] == ff
        ][:population]
        jobs.append(RefineCase(ex, "paper", units[0], tuple(units), 1, 0.4, 7))
    return jobs


def test_refine_in_lockstep_gives_each_run_the_rows_it_gets_alone(monkeypatch):
    """Two runs of one batch shape share each generation's batch; their rows are those of each run alone."""
    import tsm_analysis.paper.search_refine as search_refine

    jobs = _refine_jobs(4e-3, False)
    calls = []
    real = search_refine.evaluate

    def counting(cases, engine="batch"):
        calls.append(len(cases))
        return real(cases, engine)

    monkeypatch.setattr(search_refine, "evaluate", counting)
    together = pd.DataFrame(search_refine.refine(jobs))
    assert calls == [10, 10]  # the initial populations, then one generation: both runs in each
    alone = pd.DataFrame([row for job in jobs for row in search_refine.refine([job])])
    assert calls[2:] == [5, 5, 5, 5]
    pd.testing.assert_frame_equal(together, alone)
    assert list(together["example"]) == ["7.1"] * 10 + ["7.2"] * 10 and set(together["stage"]) == {"refine"}


def test_refine_in_lockstep_passes_an_evaluation_error_to_every_run(monkeypatch):
    import tsm_analysis.paper.search_refine as search_refine

    def failing(cases, engine="batch"):
        raise RuntimeError("simulation failed")

    monkeypatch.setattr(search_refine, "evaluate", failing)
    with pytest.raises(RuntimeError, match="^simulation failed$"):
        search_refine.refine(_refine_jobs(4e-3, False))


def test_refine_chunks_put_runs_of_one_shape_together_costliest_first():
    from tsm_analysis.paper.search_refine import refine_chunks

    cheap, dear = _refine_jobs(4e-3, False), _refine_jobs(5e-4, True)
    other = _refine_jobs(5e-4, False)[:1]
    chunks = refine_chunks([*cheap, other[0], *dear])
    # Steps of each chunk's generations: population / h.
    assert chunks == [dear, other, cheap]
