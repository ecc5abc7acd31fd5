"""Study 2 (singularity): the range term of u_r as r -> 0, fitted against theory."""

import numpy as np
import pytest

from tsm_analysis import theory
from tsm_analysis.studies import singularity, write_outputs


@pytest.fixture(scope="module")
def table():
    return singularity.run(quick=True, engine="batch")


def test_every_pair_and_kind_present(table):
    for kind in ("ideal_sliding", "ideal_off_surface"):
        pairs = set(map(tuple, table.loc[table["kind"] == kind, ["m", "n"]].to_numpy()))
        assert pairs == set(singularity.EXPONENTS) and len(pairs) == 36
    assert set(table.loc[table["kind"] == "simulated_sliding", "class"]) == {"vanishing", "bounded", "unbounded"}


@pytest.mark.parametrize(
    ("kind", "tol"),
    [
        ("ideal_sliding", 1e-6),
        ("ideal_off_surface", 0.01),
        ("simulated_sliding", 0.02),
        ("simulated_off_surface", 0.06),
    ],
)
def test_fitted_exponents_match_theory(table, kind, tol):
    sub = table[table["kind"] == kind]
    err = (sub["fitted_exponent"] - sub["theory_exponent"]).abs()
    labels = sub["surface"] + " " + sub["m"].astype(str) + "/" + sub["n"].astype(str)
    print(kind, dict(zip(labels, sub["fitted_exponent"].round(4), strict=True)))
    # On its surface the fast TSM's term is a sum of two powers of r, the others one.
    two_powers = (sub["surface"] == "fast-tsm") & (kind == "ideal_sliding")
    assert err[~two_powers].max() <= tol
    assert not two_powers.any() or err[two_powers].max() <= 0.01


def test_verdicts_agree_and_off_surface_is_unbounded_but_for_ntsm_and_linear(table):
    assert table["agrees"].all()
    off = table[table["kind"].str.endswith("off_surface")]
    bounded = off["surface"].isin(["ntsm", "linear"])
    assert (off.loc[~bounded, "numeric_verdict"] == "unbounded").all()
    assert (off.loc[bounded, "numeric_verdict"] == "bounded").all() and bounded.sum() >= 2 * 21
    on = table[table["kind"] == "ideal_sliding"]
    expected = [
        "vanishing" if s == "linear" or theory.is_nonsingular(m, n) else "bounded" if 2 * m == n else "unbounded"
        for s, m, n in zip(on["surface"], on["m"], on["n"], strict=True)
    ]
    assert list(on["numeric_verdict"]) == expected


def test_sup_u_r_grows_off_the_surface(table):
    sim = table[(table["kind"] == "simulated_off_surface") & (table["m"] == 3)].iloc[0]
    q = [sim[f"q_max_r{rho:g}"] for rho in (0.1, 0.03, 0.01)]
    assert q[0] < q[1] < q[2]  # 2m > n, yet the reaching phase blows up
    on = table[(table["kind"] == "simulated_sliding") & (table["m"] == 3)].iloc[0]
    q_on = [on[f"q_max_r{rho:g}"] for rho in (0.1, 0.03, 0.01)]
    assert q_on[0] > q_on[1] > q_on[2]


def test_range_term_ideal_is_the_closed_form():
    r = np.geomspace(1e-6, 1.0, 7)
    q = singularity.range_term_ideal(r, 3, 5, on_surface=True)
    np.testing.assert_allclose(q, 0.6 * r**0.2, rtol=1e-12)


def test_exponent_class_and_validation():
    assert singularity.exponent_class(0.2) == "vanishing"
    assert singularity.exponent_class(0.01) == "bounded"
    assert singularity.exponent_class(-0.2) == "unbounded"
    assert singularity.theory_exponent("ideal_off_surface", 3, 5) == pytest.approx(-0.4)
    with pytest.raises(ValueError, match="tolerance"):
        singularity.exponent_class(0.1, -1.0)
    with pytest.raises(ValueError, match="kind"):
        singularity.theory_exponent("bogus", 3, 5)


def test_outputs_written(table, tmp_path):
    paths = write_outputs(singularity.STUDY, table, tmp_path)
    assert {p.suffix for p in paths} == {".csv", ".json", ".png"}
    fig = singularity.figure(table)
    assert all(ax.get_xlabel() and ax.get_ylabel() for ax in fig.axes)
