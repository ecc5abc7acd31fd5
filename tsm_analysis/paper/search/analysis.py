"""The joint search's tables: B, each claim's best margin, the conflicts, the shares, Sobol' indices.

Pure functions of the search's rows (a DataFrame with one row per evaluated
setting, as :func:`tsm_analysis.paper.search.cases.evaluate` gives), so a
written ``paper-search.csv`` can be analysed again without simulating.

* :func:`best_table`: assumption set B per example and potential (among the
  settings that are the example, the most claims held, then the largest
  smallest relative margin: :func:`~tsm_analysis.paper.search.scoring.b_key`),
  beside A;
* :func:`claim_table`: per sentence, the largest margin found where the
  setting is the example (and anywhere in the space), its verdict, how many
  settings were tried, where it was found;
* :func:`conflict_table`: per pair of claims, how many settings that are the
  example hold both, and the best of their smaller relative margins; a pair
  no setting holds together is a *conflict*;
* :func:`share_table`: the share of the design's base points where each
  sentence holds (a claim: with the scenes), with a Wilson 95 % interval;
* :func:`sobol_table`: first-order and total Sobol' indices of each
  sentence's ``asinh`` relative margin;
* :func:`alternative_table`: the sentences of B and of each claim's best
  setting with the alternative readings (a robot that stops at capture).
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pandas as pd

from tsm_analysis.paper.claims import holds_robustly, margin_text, sentences
from tsm_analysis.paper.search.cases import SEARCH_SEED
from tsm_analysis.paper.search.scoring import FLOOR, b_key, margin_column, relative_margin
from tsm_analysis.paper.search.space import load_space
from tsm_analysis.studies.stats import wilson_interval

#: Where a setting comes from, in the order ties are broken.
STAGES = ("A", "design", "evolve", "alternative")
#: The searched stages (the alternative readings are reported beside them, not searched).
SEARCHED = ("A", "design", "evolve")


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


def _ordered(part: pd.DataFrame) -> pd.DataFrame:
    # Earliest first: stage, job, index.
    part = part.copy()
    part["_order"] = stage_order(part["stage"])
    return part.sort_values(["_order", "job", "index"], kind="stable").drop(columns="_order")


def searched_rows(table: pd.DataFrame, example: str, potential: str) -> pd.DataFrame:
    """The feasible rows of one search (the paper's reading), earliest first.

    Parameters
    ----------
    table : pandas.DataFrame
        Search rows.
    example, potential : str
        Which search.

    Returns
    -------
    pandas.DataFrame
        Rows of stages A, design and evolve that are in the space.
    """
    sel = (
        (table["example"].astype(str) == example)
        & (table["potential"] == potential)
        & table["stage"].isin(SEARCHED)
        & table["feasible"].astype(bool)
    )
    return _ordered(table[sel])


def _pairs(table: pd.DataFrame) -> list[tuple[str, str]]:
    return sorted({(str(e), str(p)) for e, p in zip(table["example"], table["potential"], strict=True)})


def b_row(table: pd.DataFrame, example: str, potential: str) -> pd.Series | None:
    """Assumption set B of one search: the row with the largest :func:`~tsm_analysis.paper.search.scoring.b_key`.

    Parameters
    ----------
    table : pandas.DataFrame
        Search rows.
    example, potential : str
        Which search.

    Returns
    -------
    pandas.Series or None
        The earliest row of the largest key (None if no row is feasible).
    """
    part = searched_rows(table, example, potential)
    if part.empty:
        return None
    keys = [b_key(r, example) for r in part.to_dict("records")]
    best = max(range(len(keys)), key=lambda i: (keys[i], -i))
    return part.iloc[best]


def _sentence_cells(row: pd.Series | dict, example: str) -> dict:
    out = {}
    for s in sentences(example):
        for col in ("margin", "holds", "value"):
            c = f"{s.key}: {col}"
            out[c] = row.get(c) if hasattr(row, "get") else row[c]
    return out


def best_table(table: pd.DataFrame) -> pd.DataFrame:
    """B beside A: per example and potential, what each holds and B's setting.

    Parameters
    ----------
    table : pandas.DataFrame
        Search rows.

    Returns
    -------
    pandas.DataFrame
        ``example, potential, evaluated, infeasible, scene_settings``
        (settings that are the example), ``A_scene_ok, A_held, A_claims,
        B_scene_ok, B_held, B_claims, B_smallest`` (B's smallest relative
        margin over the claims it holds), ``B_stage, B_job, B_index``, B's
        parameters (``p:NAME``), ``unit``, and B's robust margin, verdict
        and value of every sentence.
    """
    rows = []
    for ex, pot in _pairs(table):
        part = searched_rows(table, ex, pot)
        b = b_row(table, ex, pot)
        if b is None:
            continue
        sel = (table["example"].astype(str) == ex) & (table["potential"] == pot) & table["stage"].isin(SEARCHED)
        a = part[part["stage"] == "A"]
        a = a.iloc[0] if len(a) else None
        row = {
            "example": ex,
            "potential": pot,
            "evaluated": int(sel.sum()),
            "infeasible": int((sel & ~table["feasible"].astype(bool)).sum()),
            "scene_settings": int(part["scene_ok"].astype(bool).sum()),
            "A_scene_ok": bool(a["scene_ok"]) if a is not None else False,
            "A_held": int(a["held"]) if a is not None else 0,
            "A_claims": str(a["held_claims"]) if a is not None and isinstance(a["held_claims"], str) else "",
            "B_scene_ok": bool(b["scene_ok"]),
            "B_held": int(b["held"]),
            "B_claims": b["held_claims"] if isinstance(b["held_claims"], str) else "",
            "B_smallest": float(b["smallest"]),
            "B_stage": b["stage"],
            "B_job": b["job"] if isinstance(b["job"], str) else "",
            "B_index": int(b["index"]),
        }
        row.update({c: b[c] for c in b.index if c.startswith("p:") and pd.notna(b[c])})
        row["unit"] = b["unit"]
        row.update(_sentence_cells(b, ex))
        rows.append(row)
    return pd.DataFrame(rows)


def claim_file(example: str, potential: str, key: str) -> str:
    """The scene file of a sentence's best setting (``tsm_analysis/paper/search/searched/scenes/``).

    Parameters
    ----------
    example, potential, key : str
        Which sentence.

    Returns
    -------
    str
        ``paper-7.x-KEY[-corrected].toml``.
    """
    return f"paper-{example}-{key}" + ("" if potential == "paper" else "-corrected") + ".toml"


def _verdict(margin: float, resolution: float) -> str:
    if holds_robustly(margin, resolution):
        return "found"
    return "at the edge" if margin > 0 else "not found"


def claim_table(table: pd.DataFrame) -> pd.DataFrame:
    """Per sentence: its largest robust margin in the example's scene, and in the whole space.

    Parameters
    ----------
    table : pandas.DataFrame
        Search rows.

    Returns
    -------
    pandas.DataFrame
        ``example, potential, key, claim, paper, kind, unit, resolution,
        tried`` (feasible settings), ``scene_settings, holds`` (settings
        that are the example and hold it; for a scene, settings that hold
        it), ``edge`` (passes at the edge), ``best_margin, verdict``
        (``found``, ``at the edge``, ``not found``), ``best_stage,
        best_job, best_index, best_unit``, ``any_margin`` (the largest
        margin over every feasible setting, the scenes aside), ``file``.
    """
    rows = []
    for ex, pot in _pairs(table):
        part = searched_rows(table, ex, pot)
        if part.empty:
            continue
        ok = part["scene_ok"].astype(bool).to_numpy()
        for s in sentences(ex):
            m = part[margin_column(s.key)].astype(float).to_numpy()
            pool = ok if s.kind == "claim" else np.ones(len(part), bool)
            holds = np.array([holds_robustly(x, s.resolution) for x in m])
            edge = (m > 0) & ~holds
            cand = np.where(pool, m, -np.inf)
            k = int(np.argmax(cand)) if pool.any() else int(np.argmax(m))
            best = float(cand[k]) if pool.any() else -math.inf
            at = part.iloc[k]
            rows.append(
                {
                    "example": ex,
                    "potential": pot,
                    "key": s.key,
                    "claim": s.claim,
                    "paper": s.paper,
                    "kind": s.kind,
                    "unit": s.unit,
                    "resolution": s.resolution,
                    "tried": len(part),
                    "scene_settings": int(ok.sum()),
                    "holds": int((holds & pool).sum()),
                    "edge": int((edge & pool).sum()),
                    "best_margin": best,
                    "verdict": _verdict(best, s.resolution),
                    "best_stage": at["stage"],
                    "best_job": at["job"] if isinstance(at["job"], str) else "",
                    "best_index": int(at["index"]),
                    "best_unit": at["unit"],
                    "any_margin": float(np.max(m)),
                    "file": claim_file(ex, pot, s.key) if s.kind == "claim" else "",
                }
            )
    return pd.DataFrame(rows)


def conflict_table(table: pd.DataFrame) -> pd.DataFrame:
    """Per pair of claims of an example: the settings that are the example and hold both.

    Parameters
    ----------
    table : pandas.DataFrame
        Search rows.

    Returns
    -------
    pandas.DataFrame
        ``example, potential, first, second, together`` (settings holding
        both), ``best_joint`` (the largest over settings of the smaller of
        the two relative margins), ``conflict`` (``together == 0``).
    """
    rows = []
    for ex, pot in _pairs(table):
        part = searched_rows(table, ex, pot)
        part = part[part["scene_ok"].astype(bool)]
        claims = sentences(ex, "claim")
        for a, b in itertools.combinations(claims, 2):
            ma = part[margin_column(a.key)].astype(float).to_numpy()
            mb = part[margin_column(b.key)].astype(float).to_numpy()
            both = np.array(
                [
                    holds_robustly(x, a.resolution) and holds_robustly(y, b.resolution)
                    for x, y in zip(ma, mb, strict=True)
                ]
            )
            joint = [min(relative_margin(x, a.scale), relative_margin(y, b.scale)) for x, y in zip(ma, mb, strict=True)]
            rows.append(
                {
                    "example": ex,
                    "potential": pot,
                    "first": a.key,
                    "second": b.key,
                    "settings": len(part),
                    "together": int(both.sum()),
                    "best_joint": float(max(joint)) if joint else FLOOR,
                    "conflict": bool(both.sum() == 0),
                }
            )
    return pd.DataFrame(rows)


def _design(table: pd.DataFrame, ex: str, pot: str) -> pd.DataFrame:
    part = table[(table["example"].astype(str) == ex) & (table["potential"] == pot) & (table["stage"] == "design")]
    return part.sort_values("index")


def share_table(table: pd.DataFrame) -> pd.DataFrame:
    """Per sentence: the share of the space where it holds, with a Wilson 95 % interval.

    Over the feasible ``A`` and ``B`` points of the design; a claim counts
    where it and every scene hold, a scene where it holds.

    Parameters
    ----------
    table : pandas.DataFrame
        Search rows.

    Returns
    -------
    pandas.DataFrame
        ``example, potential, key, kind, settings, infeasible, scene_settings,
        holds, edge, share, low, high``.
    """
    out = []
    for ex, pot in _pairs(table):
        part = _design(table, ex, pot)
        if part.empty:
            continue
        d = len(load_space().of(ex))
        n = len(part) // (d + 2)
        base = part[part["index"] < 2 * n]
        ok = base[base["feasible"].astype(bool)]
        scene = ok["scene_ok"].astype(bool).to_numpy()
        for s in sentences(ex):
            m = ok[margin_column(s.key)].astype(float).to_numpy()
            holds = np.array([holds_robustly(x, s.resolution) for x in m], dtype=bool)
            if s.kind == "claim":
                holds = holds & scene
            edge = (m > 0) & ~np.array([holds_robustly(x, s.resolution) for x in m], dtype=bool)
            yes = int(holds.sum())
            lo, hi = wilson_interval(yes, len(ok))
            out.append(
                {
                    "example": ex,
                    "potential": pot,
                    "key": s.key,
                    "kind": s.kind,
                    "settings": len(ok),
                    "infeasible": int(len(base) - len(ok)),
                    "scene_settings": int(scene.sum()),
                    "holds": yes,
                    "edge": int(edge.sum()),
                    "share": yes / max(len(ok), 1),
                    "low": float(lo),
                    "high": float(hi),
                }
            )
    return pd.DataFrame(out)


def sensitivity_output(margins: np.ndarray, scale: float) -> np.ndarray:
    """The output whose variance the Sobol' indices split: ``asinh`` of the relative margin.

    Parameters
    ----------
    margins : ndarray
        Robust margins (``-inf`` for a collision).
    scale : float
        The sentence's scale.

    Returns
    -------
    ndarray
        ``asinh(max(margin / scale, FLOOR))``: monotone in the margin, linear
        near 0 and logarithmic in the tails (a near-contact peak of hundreds
        would otherwise own the variance).
    """
    rel = np.maximum(np.asarray(margins, dtype=float) / scale, FLOOR)
    return np.arcsinh(np.where(np.isnan(rel), FLOOR, rel))


def sobol_table(table: pd.DataFrame, bootstrap: int = 999, seed: int = SEARCH_SEED) -> pd.DataFrame:
    """First-order and total Sobol' indices of every sentence's margin to every parameter.

    SALib's estimators (:func:`SALib.analyze.sobol.analyze`: Saltelli 2010
    for first order, Jansen for total) on the design's evaluations
    (:func:`sensitivity_output`), with bootstrap 95 % intervals.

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
        ``example, potential, claim`` (the sentence's key), ``parameter, S1,
        S1_low, S1_high, ST, ST_low, ST_high, rows, dropped`` (``rows`` base
        rows used, ``dropped`` those left out for an infeasible setting). An
        output with no variance has NaN indices.
    """
    import warnings

    from SALib.analyze import sobol as salib_sobol

    space = load_space()
    out = []
    for ex, pot in _pairs(table):
        part = _design(table, ex, pot)
        names = space.names(ex)
        d = len(names)
        n = len(part) // (d + 2)
        if n < 2:
            continue
        keep = part["feasible"].to_numpy(dtype=bool).reshape(d + 2, n).all(axis=0)
        m = int(keep.sum())
        if m < 2:
            continue
        problem = {"num_vars": d, "names": names, "bounds": [[0.0, 1.0]] * d}
        for s in sentences(ex):
            v = part[margin_column(s.key)].to_numpy(dtype=float)
            # Our stacking is A; B; AB_1..AB_d; SALib's is, per base row, A, AB_1..AB_d, B.
            v = sensitivity_output(np.where(np.isnan(v), -np.inf, v), s.scale).reshape(d + 2, n)[:, keep]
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
                        "claim": s.key,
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


def alternative_cases(table: pd.DataFrame, config) -> list:
    """The settings re-run with each alternative reading: B and every claim's best, per search.

    Parameters
    ----------
    table : pandas.DataFrame
        Search rows of the searched stages.
    config : SearchConfig
        The search (its horizon).

    Returns
    -------
    list of SearchCase
        Stage ``alternative``; ``job`` names what the setting is (``B`` or a
        claim's key), ``after_capture`` the alternative.
    """
    from tsm_analysis.paper.search.cases import SearchCase

    space = load_space()
    claims = claim_table(table)
    cases = []
    for alt in space.alternatives:
        if alt.name != "after_capture":
            continue
        for value in alt.values:
            for ex, pot in _pairs(table):
                picks: dict[str, str] = {}
                b = b_row(table, ex, pot)
                if b is not None:
                    picks["B"] = b["unit"]
                part = claims[(claims["example"] == ex) & (claims["potential"] == pot) & (claims["kind"] == "claim")]
                for _, c in part.iterrows():
                    picks[str(c["key"])] = c["best_unit"]
                for i, (what, unit) in enumerate(picks.items()):
                    u = tuple(float(x) for x in str(unit).split())
                    cases.append(SearchCase(ex, pot, "alternative", i, u, config.horizon, what, value))
    return cases


def alternative_table(table: pd.DataFrame) -> pd.DataFrame:
    """Each re-run setting's sentences under the alternative reading, beside the paper's reading.

    Parameters
    ----------
    table : pandas.DataFrame
        Search rows, with the ``alternative`` stage.

    Returns
    -------
    pandas.DataFrame
        ``example, potential, setting`` (``B`` or a claim's key),
        ``after_capture, key, margin, holds`` (the paper's reading),
        ``alt_margin, alt_holds`` and ``changed`` (the verdicts differ).
    """
    rows = []
    alt = table[table["stage"] == "alternative"]
    claims = claim_table(table)
    for _, r in alt.iterrows():
        ex, pot, what = str(r["example"]), str(r["potential"]), str(r["job"])
        if what == "B":
            ref = b_row(table, ex, pot)
        else:
            c = claims[(claims["example"] == ex) & (claims["potential"] == pot) & (claims["key"] == what)].iloc[0]
            part = searched_rows(table, ex, pot)
            ref = part[
                (part["stage"] == c["best_stage"])
                & (part["job"].fillna("") == c["best_job"])
                & (part["index"] == c["best_index"])
            ].iloc[0]
        for s in sentences(ex):
            col = margin_column(s.key)
            feasible = bool(r["feasible"])
            rows.append(
                {
                    "example": ex,
                    "potential": pot,
                    "setting": what,
                    "after_capture": r["after_capture"],
                    "key": s.key,
                    "margin": float(ref[col]),
                    "holds": ref[f"{s.key}: holds"],
                    "alt_margin": float(r[col]) if feasible else math.nan,
                    "alt_holds": r[f"{s.key}: holds"] if feasible else "infeasible",
                    "changed": (not feasible) or ref[f"{s.key}: holds"] != r[f"{s.key}: holds"],
                }
            )
    return pd.DataFrame(rows)


#: The committed outcome of the full search (``tsm-analysis sweep paper-search``), package data.
COMMITTED = ("best", "claims", "conflicts", "shares", "sobol", "alternatives")


def committed_table(name: str) -> pd.DataFrame:
    """A table of the committed full search.

    Parameters
    ----------
    name : {'best', 'claims', 'conflicts', 'shares', 'sobol', 'alternatives'}
        Which table (``tsm_analysis/paper/search/searched/paper-search-NAME.csv``).

    Returns
    -------
    pandas.DataFrame
        The table.
    """
    from importlib import resources

    if name not in COMMITTED:
        raise ValueError(f"name: expected one of {COMMITTED}, got {name!r}")
    with (resources.files("tsm_analysis.paper.search") / "searched" / f"paper-search-{name}.csv").open() as f:
        return pd.read_csv(f, keep_default_na=True)


def share_text(shares: pd.DataFrame | None, row) -> str:
    """The share of the space where a sentence holds, as the claims table shows it.

    Parameters
    ----------
    shares : pandas.DataFrame or None
        The share table.
    row : ClaimRow
        The sentence.

    Returns
    -------
    str
        ``"12 % (11-13 %)"``, or empty where the search did not measure it.
    """
    if shares is None or not row.key:
        return ""
    hit = shares[
        (shares["example"].astype(str) == row.example)
        & (shares["potential"] == row.potential)
        & (shares["key"] == row.key)
    ]
    if hit.empty:
        return ""
    h = hit.iloc[0]
    return f"{100 * h['share']:.2g} % ({100 * h['low']:.2g}-{100 * h['high']:.2g} %)"


def found_text(claims: pd.DataFrame | None, row) -> str:
    """The search's largest margin for a sentence, as the claims table shows it.

    Parameters
    ----------
    claims : pandas.DataFrame or None
        The claim table.
    row : ClaimRow
        The sentence.

    Returns
    -------
    str
        ``"+0.42 s (found)"``, ``"-0.3 (not found)"``; empty where not searched.
    """
    if claims is None or not row.key:
        return ""
    hit = claims[
        (claims["example"].astype(str) == row.example)
        & (claims["potential"] == row.potential)
        & (claims["key"] == row.key)
    ]
    if hit.empty:
        return ""
    h = hit.iloc[0]
    unit = h["unit"] if isinstance(h["unit"], str) else ""
    return f"{margin_text(float(h['best_margin']), unit)} ({h['verdict']})"


__all__ = [
    "COMMITTED",
    "SEARCHED",
    "STAGES",
    "alternative_cases",
    "alternative_table",
    "b_row",
    "best_table",
    "claim_file",
    "claim_table",
    "committed_table",
    "conflict_table",
    "found_text",
    "searched_rows",
    "sensitivity_output",
    "share_table",
    "share_text",
    "sobol_table",
    "stage_order",
    "unit_points",
]
