"""The joint search's tables: assumption set B, the share of the space where each claim holds, Sobol' indices.

Pure functions of the search's rows (a DataFrame with one row per evaluated
setting, as :func:`tsm_analysis.paper.search.evaluate` gives), so a written
``paper-search.csv`` can be analysed again without simulating.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from tsm_analysis.paper.scoring import claim_name
from tsm_analysis.paper.space import load_space
from tsm_analysis.studies.stats import wilson_interval

#: The search's seed (design scrambling, evolution, bootstrap).
SEARCH_SEED = 2004
#: Where a setting comes from, in the order ties between equal scores are broken.
STAGES = ("A", "design", "refine", "map")


def unit_points(table: pd.DataFrame) -> np.ndarray:
    """The unit-cube points of search rows (their ``unit`` column).

    Parameters
    ----------
    table : pandas.DataFrame
        Search rows.

    Returns
    -------
    ndarray
        ``(rows, d)``.
    """
    return np.array([[float(x) for x in u.split()] for u in table["unit"]])


def stage_order(stages: pd.Series) -> pd.Series:
    """Each row's stage as its position in :data:`STAGES` (the order ties are broken in).

    Parameters
    ----------
    stages : pandas.Series
        The ``stage`` column.

    Returns
    -------
    pandas.Series
        Integers.
    """
    return stages.map({s: i for i, s in enumerate(STAGES)})


def best_rows(table: pd.DataFrame) -> pd.DataFrame:
    """The best feasible row of each example and potential (highest score; earliest on a tie).

    Parameters
    ----------
    table : pandas.DataFrame
        Search rows.

    Returns
    -------
    pandas.DataFrame
        One row per (example, potential).
    """
    ok = table[table["feasible"]].copy()
    ok["_order"] = stage_order(ok["stage"])
    ok = ok.sort_values(["example", "potential", "score", "_order", "index"], ascending=[True, True, False, True, True])
    return ok.groupby(["example", "potential"], sort=True).head(1).drop(columns="_order").reset_index(drop=True)


def claim_keys(table: pd.DataFrame, example: str) -> list[str]:
    """The claim keys measured for an example, in the claims table's order.

    Parameters
    ----------
    table : pandas.DataFrame
        Search rows.
    example : str
        The example.

    Returns
    -------
    list of str
        Keys (``claim [signal]``).
    """
    part = table[(table["example"] == example) & table["feasible"]]
    return [c.removesuffix(": holds") for c in part.columns if c.endswith(": holds") and part[c].notna().any()]


def _design(table: pd.DataFrame, ex: str, pot: str) -> pd.DataFrame:
    part = table[(table["example"] == ex) & (table["potential"] == pot) & (table["stage"] == "design")]
    return part.sort_values("index")


def share_table(table: pd.DataFrame) -> pd.DataFrame:
    """Per claim: the share of the space where it holds, with a Wilson 95 % interval.

    Parameters
    ----------
    table : pandas.DataFrame
        Search rows.

    Returns
    -------
    pandas.DataFrame
        ``example, potential, claim, settings, infeasible, holds, partly,
        share, low, high, share_partly`` (shares of the feasible ``A`` and
        ``B`` settings; ``share`` counts ``yes``, ``share_partly`` ``yes`` or
        ``partly``).
    """
    out = []
    for (ex, pot), _ in table.groupby(["example", "potential"], sort=True):
        part = _design(table, str(ex), str(pot))
        d = len(load_space().of(str(ex)))
        n = len(part) // (d + 2)
        base = part[part["index"] < 2 * n]
        ok = base[base["feasible"]]
        for key in claim_keys(table, str(ex)):
            yes = int((ok[f"{key}: holds"] == "yes").sum())
            partly = int((ok[f"{key}: holds"] == "partly").sum())
            lo, hi = wilson_interval(yes, len(ok))
            out.append(
                {
                    "example": ex,
                    "potential": pot,
                    "claim": key,
                    "settings": len(ok),
                    "infeasible": int(len(base) - len(ok)),
                    "holds": yes,
                    "partly": partly,
                    "share": yes / max(len(ok), 1),
                    "low": float(lo),
                    "high": float(hi),
                    "share_partly": (yes + partly) / max(len(ok), 1),
                }
            )
    return pd.DataFrame(out)


#: Claims whose values are peaks of a control: heavy-tailed (a near-contact
#: spike dominates the variance), so their indices are of the logarithm.
LOG_CLAIMS = ("peak control", "robot2's angular-acceleration spike")


def sensitivity_output(key: str, x: np.ndarray) -> np.ndarray:
    """The output whose variance the Sobol' indices split, for one claim.

    Parameters
    ----------
    key : str
        The claim key (``claim [signal]``).
    x : ndarray
        Its sensitivity values (:func:`~tsm_analysis.paper.scoring.sensitivity_value`).

    Returns
    -------
    ndarray
        ``log10(x)`` for a peak (:data:`LOG_CLAIMS`), `x` otherwise (times,
        censored at the horizon; ratios; deviations).
    """
    if claim_name(key) in LOG_CLAIMS:
        return np.log10(np.maximum(x, 1e-12))
    return x


def sobol_table(table: pd.DataFrame, bootstrap: int = 999, seed: int = SEARCH_SEED) -> pd.DataFrame:
    """First-order and total Sobol' indices of every claim's value to every parameter.

    SALib's estimators (:func:`SALib.analyze.sobol.analyze`: Saltelli 2010
    for first order, Jansen for total) on the design's evaluations
    (:func:`sensitivity_output`: the logarithm of a peak), with bootstrap
    95 % intervals.

    Parameters
    ----------
    table : pandas.DataFrame
        Search rows (the design stage is used).
    bootstrap : int
        Resamples for the 95 % intervals.
    seed : int
        Bootstrap seed.

    Returns
    -------
    pandas.DataFrame
        ``example, potential, claim, parameter, S1, S1_low, S1_high, ST,
        ST_low, ST_high, rows, dropped`` (``rows`` base rows used, ``dropped``
        those left out for an infeasible setting). An output with no variance
        has NaN indices.
    """
    import warnings

    from SALib.analyze import sobol as salib_sobol

    space = load_space()
    out = []
    for (ex, pot), _ in table.groupby(["example", "potential"], sort=True):
        ex, pot = str(ex), str(pot)
        part = _design(table, ex, pot)
        names = space.names(ex)
        d = len(names)
        n = len(part) // (d + 2)
        keys = claim_keys(table, ex)
        if n < 2 or not keys:
            continue
        keep = part["feasible"].to_numpy(dtype=bool).reshape(d + 2, n).all(axis=0)
        m = int(keep.sum())
        if m < 2:
            continue
        problem = {"num_vars": d, "names": names, "bounds": [[0.0, 1.0]] * d}
        for key in keys:
            # Our stacking is A; B; AB_1..AB_d; SALib's is, per base row, A, AB_1..AB_d, B.
            v = sensitivity_output(key, part[f"{key}: x"].to_numpy(dtype=float)).reshape(d + 2, n)[:, keep]
            y = np.concatenate([v[:1], v[2:], v[1:2]]).T.ravel()
            if np.nanstd(y) == 0:
                res = {k: np.full(d, np.nan) for k in ("S1", "S1_conf", "ST", "ST_conf")}
            else:
                with warnings.catch_warnings(), np.errstate(divide="ignore", invalid="ignore"):
                    warnings.simplefilter("ignore")
                    res = salib_sobol.analyze(
                        problem, y, calc_second_order=False, num_resamples=bootstrap, conf_level=0.95, seed=seed
                    )
            for i, name in enumerate(names):
                s1, s1c, st, stc = (float(res[k][i]) for k in ("S1", "S1_conf", "ST", "ST_conf"))
                out.append(
                    {
                        "example": ex,
                        "potential": pot,
                        "claim": key,
                        "parameter": name,
                        "S1": s1,
                        "S1_low": s1 - s1c,
                        "S1_high": s1 + s1c,
                        "ST": st,
                        "ST_low": st - stc,
                        "ST_high": st + stc,
                        "rows": m,
                        "dropped": n - m,
                    }
                )
    return pd.DataFrame(out)


def summary_frame(table: pd.DataFrame) -> pd.DataFrame:
    """B beside A: per example and potential, the claims held and B's setting.

    Parameters
    ----------
    table : pandas.DataFrame
        Search rows.

    Returns
    -------
    pandas.DataFrame
        ``example, potential, evaluated, infeasible, A_held, B_held, B_score,
        B_stage, B_index``, B's parameters (``p:NAME``), ``unit``, and B's
        measured value and verdict of every claim (``KEY: value``, ``KEY: holds``).
    """
    best = best_rows(table)
    rows = []
    for _, b in best.iterrows():
        sel = (table["example"] == b["example"]) & (table["potential"] == b["potential"])
        a = table[sel & (table["stage"] == "A")]
        row = {
            "example": b["example"],
            "potential": b["potential"],
            "evaluated": int(sel.sum()),
            "infeasible": int((sel & ~table["feasible"]).sum()),
            "A_held": float(a["held"].iloc[0]) if len(a) else math.nan,
            "B_held": float(b["held"]),
            "B_score": float(b["score"]),
            "B_stage": b["stage"],
            "B_index": int(b["index"]),
        }
        row.update({c: b[c] for c in b.index if c.startswith("p:")})
        row["unit"] = b["unit"]
        row.update({c: b[c] for c in b.index if c.endswith((": value", ": holds")) and pd.notna(b[c])})
        rows.append(row)
    return pd.DataFrame(rows)


def evidence_table(table: pd.DataFrame) -> pd.DataFrame:
    """Per claim, what the whole search saw: how often it held and the best value found.

    Parameters
    ----------
    table : pandas.DataFrame
        Search rows; A, the design and the refinement count (not the maps).

    Returns
    -------
    pandas.DataFrame
        ``example, potential, claim, paper, tried, yes, partly, best_value,
        best_margin, best_stage, best_index``: the settings tried, those where
        the claim held or partly held, and the value at the largest margin
        (how near the space came to the claim's bound).
    """
    from tsm_analysis.paper.claims import PAPER_VALUES

    rows = []
    searched = table[(table["stage"] != "map") & table["feasible"]]
    for (ex, pot), part in searched.groupby(["example", "potential"], sort=True):
        for key in claim_keys(table, str(ex)):
            margin = part[f"{key}: margin"].to_numpy(dtype=float)
            k = int(np.nanargmax(margin))
            at = part.iloc[k]
            rows.append(
                {
                    "example": ex,
                    "potential": pot,
                    "claim": key,
                    "paper": PAPER_VALUES[str(ex)][claim_name(key)],
                    "tried": len(part),
                    "yes": int((part[f"{key}: holds"] == "yes").sum()),
                    "partly": int((part[f"{key}: holds"] == "partly").sum()),
                    "best_value": float(at[f"{key}: value"]),
                    "best_margin": float(margin[k]),
                    "best_stage": at["stage"],
                    "best_index": int(at["index"]),
                }
            )
    return pd.DataFrame(rows)


#: The committed outcome of the full search (``tsm-analysis sweep paper-search``), package data.
COMMITTED = ("best", "shares", "sobol", "maps", "evidence")


def committed_table(name: str) -> pd.DataFrame:
    """A table of the committed full search.

    Parameters
    ----------
    name : {'best', 'shares', 'sobol', 'maps', 'evidence'}
        Which table (``tsm_analysis/paper/searched/paper-search-NAME.csv``).

    Returns
    -------
    pandas.DataFrame
        The table.
    """
    from importlib import resources

    if name not in COMMITTED:
        raise ValueError(f"name: expected one of {COMMITTED}, got {name!r}")
    with (resources.files("tsm_analysis.paper") / "searched" / f"paper-search-{name}.csv").open() as f:
        return pd.read_csv(f)


def share_text(shares: pd.DataFrame | None, row) -> str:
    """The share of the space where a claim holds, as the claims table shows it.

    Parameters
    ----------
    shares : pandas.DataFrame or None
        The share table.
    row : ClaimRow
        The claim.

    Returns
    -------
    str
        ``"12 % (11-13 %)"`` (yes only), or empty where the search did not
        measure the claim.
    """
    from tsm_analysis.paper.scoring import claim_key

    if shares is None:
        return ""
    hit = shares[
        (shares["example"].astype(str) == row.example)
        & (shares["potential"] == row.potential)
        & (shares["claim"] == claim_key(row))
    ]
    if hit.empty:
        return ""
    h = hit.iloc[0]
    return f"{100 * h['share']:.2g} % ({100 * h['low']:.2g}-{100 * h['high']:.2g} %)"


__all__ = [
    "COMMITTED",
    "LOG_CLAIMS",
    "sensitivity_output",
    "stage_order",
    "evidence_table",
    "committed_table",
    "share_text",
    "SEARCH_SEED",
    "STAGES",
    "best_rows",
    "claim_keys",
    "share_table",
    "sobol_table",
    "summary_frame",
    "unit_points",
]
