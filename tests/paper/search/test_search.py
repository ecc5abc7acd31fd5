"""The joint search: its design, its optimiser on stand-in objectives, its tables on hand-built rows, a quick run."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from tsm_analysis.paper.claims import sentences
from tsm_analysis.paper.search.analysis import (
    b_row,
    best_table,
    claim_table,
    conflict_table,
    share_table,
    sobol_table,
)
from tsm_analysis.paper.search.run import FULL, QUICK, check_samples, design_matrices, design_points, run_stages
from tsm_analysis.paper.search.space import load_space, setting_scenario, violations
from tsm_analysis.studies import RunOptions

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


def test_full_design_is_the_smallest_power_of_two_reaching_the_minimum():
    from tsm_analysis.paper.search.cases import MIN_DESIGN

    for ex in ("7.1", "7.2", "7.3"):
        d = len(SPACE.of(ex))
        n = FULL.base_samples(d)
        assert n * (d + 2) >= MIN_DESIGN and n & (n - 1) == 0 and (n // 2) * (d + 2) < MIN_DESIGN


def test_shape_chunks_are_each_one_potential_and_feedforward_cut_evenly():
    """A chunk never mixes batch shapes (its steps aside: every case runs at every step)."""
    from tsm_analysis.paper.search.cases import design_cases, shape_chunks

    cases = design_cases(QUICK)
    chunks = shape_chunks(cases, 3)
    assert [c for chunk in chunks for c in chunk] == cases
    assert max(map(len, chunks)) <= 3
    runs = []
    for chunk in chunks:
        run = {(c.potential, SPACE.from_unit(c.example, c.unit)["feedforward"]) for c in chunk}
        assert len(run) == 1
        runs.append(run.pop())
    for run in set(runs):
        at = [i for i, r in enumerate(runs) if r == run]
        assert at == list(range(at[0], at[-1] + 1))
        sizes = [len(chunks[i]) for i in at]
        assert max(sizes) - min(sizes) <= 1 and len(sizes) == -(-sum(sizes) // 3)
    with pytest.raises(ValueError, match="^size: expected a chunk size >= 1"):
        shape_chunks(cases, 0)


def test_a_case_runs_at_every_step_of_the_space_and_nothing_else_differs():
    from tsm_analysis.paper.search.cases import SearchCase, case_scenarios

    unit = tuple(float(u) for u in SPACE.to_unit("7.2", SPACE.assumption_a("7.2")))
    _, scenes, broken = case_scenarios(SearchCase("7.2", "paper", "A", 0, unit), SPACE)
    assert broken == [] and [sc.simulation.h for sc in scenes] == list(SPACE.h_values)
    for sc in scenes[1:]:
        assert sc.replace(simulation={"h": scenes[0].simulation.h}) == scenes[0]


@pytest.mark.parametrize("bad", [0, 1, 3, 12, 2.0, True])
def test_samples_must_be_a_power_of_two(bad):
    with pytest.raises(ValueError, match="samples"):
        check_samples(bad)


# --- the optimiser --------------------------------------------------------------------------


def test_differential_evolution_finds_the_optimum_of_a_stand_in():
    """A shifted bowl on the unit cube, with a plateau coordinate (a choice): the minimum is found."""
    from tsm_analysis.paper.search.optimise import minimise

    target = np.array([0.21, 0.73, 0.4, 0.88, 0.1])
    calls = []

    def bowl(p):
        calls.append(len(p))
        choice = np.floor(p[:, 4] * 2)  # a two-way choice: the better option is the first cell
        return np.sum((p[:, :4] - target[:4]) ** 2, axis=1) + choice

    init = np.random.default_rng(7).random((12, 5))
    x, f = minimise(bowl, init, 60, seed=3)
    assert f < 1e-4 and np.allclose(x[:4], target[:4], atol=0.01) and x[4] < 0.5
    assert sum(calls) == 12 * 61  # the population, then one trial per member a generation
    x2, f2 = minimise(bowl, init, 60, seed=3)
    assert np.array_equal(x, x2) and f == f2  # seeded
    with pytest.raises(ValueError, match="^init"):
        minimise(bowl, init[:4], 3, seed=1)


def _fake_rows(cases, engine="batch"):
    # A deterministic stand-in for evaluate: 7.2 rows whose margins are functions of the unit point.
    out = []
    for c in cases:
        u = np.asarray(c.unit)
        out.append(
            {
                "example": c.example,
                "potential": c.potential,
                "stage": c.stage,
                "index": c.index,
                "job": c.job,
                "feasible": True,
                "unit": " ".join(map(str, u)),
                "peak: margin": 1.0 - 4 * abs(u[0] - 0.3),
                "convergence: margin": 0.5 - 2 * abs(u[1] - 0.6),
                "drop: margin": -1.0,
                "diversion: margin": 0.2 - abs(u[2] - 0.5),
            }
        )
    return out


def _jobs(config):
    from tsm_analysis.paper.search.optimise import evolve_jobs

    d = len(SPACE.of("7.2"))
    pts = np.random.default_rng(0).random((20, d))
    from tsm_analysis.paper.search.cases import SearchCase

    design = pd.DataFrame(_fake_rows([SearchCase("7.2", "paper", "design", i, tuple(u)) for i, u in enumerate(pts)]))
    return [j for j in evolve_jobs(design, config) if j.example == "7.2"], design


def test_restart_zero_starts_from_the_designs_best_for_its_target():
    import dataclasses

    from tsm_analysis.paper.search.optimise import B_TARGET, objective_of

    config = dataclasses.replace(QUICK, population=5, generations=1, restarts=2)
    jobs, design = _jobs(config)
    assert {j.target for j in jobs} == {"peak", "convergence", "drop", B_TARGET}
    peak0 = next(j for j in jobs if j.target == "peak" and j.restart == 0)
    best = sorted(design.to_dict("records"), key=lambda r: objective_of(r, "7.2", "peak"))[:5]
    assert [tuple(float(x) for x in r["unit"].split()) for r in best] == list(peak0.init)
    peak1 = next(j for j in jobs if j.target == "peak" and j.restart == 1)
    assert peak1.init != peak0.init and peak1.seed != peak0.seed


def test_runs_in_lockstep_give_what_each_gives_alone(monkeypatch):
    import dataclasses

    import tsm_analysis.paper.search.optimise as opt

    config = dataclasses.replace(QUICK, population=5, generations=2, restarts=1)
    jobs, _ = _jobs(config)
    calls = []

    def counting(cases, engine="batch"):
        calls.append(len(cases))
        return _fake_rows(cases, engine)

    monkeypatch.setattr(opt, "evaluate", counting)
    together = pd.DataFrame(opt.evolve(jobs))
    assert calls[0] == 5 * len(jobs)  # one generation of every run is one chunk
    alone = pd.DataFrame([row for job in jobs for row in opt.evolve([job])])
    pd.testing.assert_frame_equal(together, alone)
    assert set(together["job"]) == {j.name for j in jobs}


def test_a_failing_evaluation_reaches_every_run(monkeypatch):
    import dataclasses

    import tsm_analysis.paper.search.optimise as opt

    jobs, _ = _jobs(dataclasses.replace(QUICK, population=5, generations=1, restarts=1))

    def failing(cases, engine="batch"):
        raise RuntimeError("boom")

    monkeypatch.setattr(opt, "evaluate", failing)
    with pytest.raises(RuntimeError, match="boom"):
        opt.evolve(jobs)


# --- the tables on hand-built rows ------------------------------------------------------------


def _row72(stage, index, peak, conv, drop, div, job="", unit=None, after="track", potential="paper"):
    d = len(SPACE.of("7.2"))
    r = {
        "example": "7.2",
        "potential": potential,
        "stage": stage,
        "index": index,
        "job": job,
        "after_capture": after,
        "feasible": True,
        "unit": unit or " ".join(["0.5"] * d),
        "peak: margin": peak,
        "convergence: margin": conv,
        "drop: margin": drop,
        "diversion: margin": div,
    }
    from tsm_analysis.paper.search.scoring import held, scene_ok, smallest_held

    for k in ("peak", "convergence", "drop", "diversion"):
        r[f"{k}: holds"] = "yes" if r[f"{k}: margin"] > 0.05 else "no"
        r[f"{k}: value"] = 0.0
    r["scene_ok"] = scene_ok(r, "7.2")
    r["held"] = len(held(r, "7.2"))
    r["held_claims"] = " ".join(held(r, "7.2"))
    r["smallest"] = smallest_held(r, "7.2")
    return r


def test_b_is_the_example_with_the_most_claims_then_the_widest_smallest_margin():
    table = pd.DataFrame(
        [
            _row72("A", 0, 1.0, -1.0, -1.0, 0.3),  # A: peak only
            _row72("design", 0, 0.2, 0.1, -1.0, 0.3),  # two, thin: 0.1 / 4
            _row72("design", 1, 1.0, 0.8, -1.0, 0.3),  # two, wide: 0.8 / 4 = 0.2 (peak 0.25)
            _row72("evolve", 3, 3.0, 3.0, 3.0, -0.2, job="B/0"),  # all three, but not the example
        ]
    )
    b = b_row(table, "7.2", "paper")
    assert (b["stage"], b["index"]) == ("design", 1)
    best = best_table(table).iloc[0]
    assert best["B_held"] == 2 and best["B_claims"] == "peak convergence" and best["A_claims"] == "peak"
    assert best["scene_settings"] == 3 and best["B_smallest"] == pytest.approx(0.2)


def test_a_claims_best_margin_is_over_the_settings_that_are_the_example():
    table = pd.DataFrame(
        [
            _row72("design", 0, 0.5, 0.1, -1.0, 0.3),
            _row72("design", 1, 0.7, -0.2, -1.0, 0.3),
            _row72("evolve", 0, 9.0, 9.0, 9.0, -0.2, job="peak/0"),  # not the example
        ]
    )
    claims = claim_table(table).set_index("key")
    assert claims.loc["peak", "best_margin"] == 0.7 and claims.loc["peak", "any_margin"] == 9.0
    assert claims.loc["peak", "verdict"] == "found" and claims.loc["peak", "file"] == "paper-7.2-peak.toml"
    assert claims.loc["drop", "verdict"] == "not found" and claims.loc["drop", "best_margin"] == -1.0
    assert claims.loc["convergence", "holds"] == 1 and claims.loc["diversion", "holds"] == 2


def test_conflicts_are_pairs_no_setting_that_is_the_example_holds_together():
    table = pd.DataFrame(
        [
            _row72("design", 0, 0.5, 0.1, -1.0, 0.3),  # peak + convergence
            _row72("design", 1, -0.5, 0.1, 0.5, 0.3),  # convergence + drop
            _row72("design", 2, 0.5, -0.1, 0.5, -0.5),  # peak + drop, but not the example
        ]
    )
    c = conflict_table(table).set_index(["first", "second"])
    assert not c.loc[("peak", "convergence"), "conflict"] and c.loc[("peak", "convergence"), "together"] == 1
    assert not c.loc[("convergence", "drop"), "conflict"]
    assert c.loc[("peak", "drop"), "conflict"]


def _synthetic(example: str, n: int, f) -> pd.DataFrame:
    # A design table whose sentences' margins are a known function of the unit point.
    d = len(SPACE.of(example))
    pts = design_points(d, n, seed=5)
    rows = []
    for i, u in enumerate(pts):
        row = {
            "example": example,
            "potential": "paper",
            "stage": "design",
            "index": i,
            "job": "",
            "feasible": True,
            "unit": " ".join(map(str, u)),
        }
        for s in sentences(example):
            row[f"{s.key}: margin"] = f(u) * s.scale if s.kind == "claim" else 1.0
        row["scene_ok"] = True
        rows.append(row)
    return pd.DataFrame(rows)


def test_sobol_indices_of_a_linear_relative_margin_are_its_variance_shares():
    # asinh(x) ~ x near 0: y = 0.03 u0 + 0.01 u1, S1 = ST = 9/10 and 1/10 for the first two parameters.
    table = _synthetic("7.1", 256, lambda u: 0.03 * u[0] + 0.01 * u[1])
    s = sobol_table(table, bootstrap=99)
    s = s[s["claim"] == "peak"].set_index("parameter")
    names = SPACE.names("7.1")
    assert s.loc[names[0], "S1"] == pytest.approx(0.9, abs=0.05)
    assert s.loc[names[1], "S1"] == pytest.approx(0.1, abs=0.05)
    assert s.loc[names[0], "ST"] == pytest.approx(0.9, abs=0.05)
    assert s.drop(index=names[:2])["ST"].abs().max() < 0.02
    assert set(s["rows"]) == {256}


def test_sobol_leaves_out_base_rows_with_an_infeasible_setting():
    table = _synthetic("7.1", 64, lambda u: u[0])
    table.loc[(2 + 3) * 64 + 5, "feasible"] = False  # row 5 of AB_4
    s = sobol_table(table, bootstrap=9)
    assert set(s["rows"]) == {63} and set(s["dropped"]) == {1}


def test_share_is_the_fraction_of_base_points_where_a_claim_holds():
    table = _synthetic("7.1", 512, lambda u: 0.3 - u[0])  # holds (beyond its resolution) for u0 < ~0.3
    share = share_table(table).set_index("key").loc["peak"]
    assert share["settings"] == 1024  # A and B, not the radial matrices
    assert share["low"] <= share["share"] <= share["high"]
    assert share["share"] == pytest.approx(0.3 - 0.01, abs=0.03)


@pytest.mark.slow
def test_quick_search_end_to_end(tmp_path):
    outcome = run_stages(quick=True, options=RunOptions(out=tmp_path, progress=False))
    table = outcome.table
    assert set(table["stage"]) == {"A", "design", "evolve", "alternative"}
    assert set(outcome.best["example"].astype(str)) == {"7.1", "7.2", "7.3"}
    # Every setting evaluated satisfies the space's constraints; the others are marked.
    for _, r in table.iterrows():
        u = [float(x) for x in r["unit"].split()]
        sc = setting_scenario(r["example"], r["potential"], SPACE.from_unit(r["example"], u))
        assert (violations(SPACE, r["example"], sc) == []) == bool(r["feasible"])
    # Every margin is the smallest over the steps.
    ok = table[table["feasible"].astype(bool)]
    for s in sentences("7.1"):
        per_h = ok[ok["example"] == "7.1"][[f"{s.key}: margin h={h:g}" for h in SPACE.h_values]]
        assert np.array_equal(per_h.min(axis=1).to_numpy(), ok[ok["example"] == "7.1"][f"{s.key}: margin"].to_numpy())
    paths = {p.name for p in outcome.write(tmp_path / "out")}
    assert {"paper-search-best.csv", "paper-search-claims.csv", "paper-7.1-best.toml", "paper-7.2-peak.toml"} <= paths
