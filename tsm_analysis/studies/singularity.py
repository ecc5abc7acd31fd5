"""Study 2, singularity: how ``u_r`` behaves as ``r -> 0`` (paper section 3.3, eqs. 6-7).

The last term of the radial law, the *range term*

    q(r) = -beta_r (m/n) r^((m-n)/n) r'          (u_r = -K sw(S1) - beta_r' r^(m/n) + q)

is the only one that can blow up. On the sliding surface ``r' = -beta_r r^(m/n)``
it is ``beta_r^2 (m/n) r^((2m-n)/n)``: vanishing for ``2m > n``, bounded but not
vanishing for ``2m = n``, unbounded for ``2m < n``. Off the surface (the
reaching phase, with ``S1 < 0`` so the robot closes at least at ``|S1|``) it
is ``~ |S1| beta_r (m/n) r^((m-n)/n)``, unbounded for every ``m < n``: the
``2m > n`` condition does not cure it (docs/method.md section 8, flaw 2).

Four kinds of case per ``(m, n)``, each fitted on log-log for the exponent of
``|q|`` against ``r``:

``ideal_sliding``
    The pure law :func:`~tsm_analysis.core.sliding.tsm_control` on the ideal
    sliding trajectory :func:`~tsm_analysis.theory.ideal_sliding_range`.
``simulated_sliding``
    A sampled-data simulation started on the surface; ``q = u_r + K sw(S1)``
    from the trace (``beta_r' = 0``), fitted where the ``O(K h)`` chattering of
    ``S1`` is negligible against ``beta_r r^(m/n)``.
``ideal_off_surface``
    The pure law at a frozen ``S1 = -S_OFF`` with ``r' = S1 - beta_r r^(m/n)``.
``simulated_off_surface``
    A simulation that starts closing faster than the surface allows
    (``S1(0) = -S_OFF``) with a small ``K``, so it arrives in the reaching phase.

Every surface of ``core.surfaces`` has the pure-law kinds too, with ``q``
its law minus the switching term (``u_r + K sw(S1)``; for
``cartesian-tsm`` the x-axis command on the diagonal approach, where
``|d_x| = r / sqrt 2``), and the NTSM and linear surfaces a simulated
off-surface case: the NTSM's exponent off the surface is 0 where the TSM's
is ``(m - n)/n``, which is what removing the negative powers of ``r`` buys
(``theory.surface_singularity_exponent``).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
import pandas as pd

from tsm_analysis import theory
from tsm_analysis.core.polar import PolarState
from tsm_analysis.core.sliding import switching_function
from tsm_analysis.core.surfaces import SlidingParameters, cartesian_surface_control
from tsm_analysis.core.tsm import TSMGains
from tsm_analysis.engines import run_scenarios
from tsm_analysis.scenario import RobotSpec, Scenario, SingularExponentWarning
from tsm_analysis.scenario.library import SlidingLaw, sliding_scenario
from tsm_analysis.studies.runner import quick_runner
from tsm_analysis.studies.stats import loglog_fit
from tsm_analysis.studies.study import Study
from tsm_analysis.theory.family import SURFACE_FAMILY, SURFACES, surface_entry

#: Every ``1 <= m < n <= 9``.
EXPONENTS = tuple((m, n) for n in range(2, 10) for m in range(1, n))
#: The four kinds of case per ``(m, n)``: the pure law or a simulation, on the sliding surface or off it.
KINDS = ("ideal_sliding", "simulated_sliding", "ideal_off_surface", "simulated_off_surface")
#: Radii at which the study tabulates ``max |q|`` over ``[rho/2, rho]``.
RADII = (0.3, 0.1, 0.03, 0.01, 0.003)
#: ``|S1|`` at the start of the off-surface cases.
S_OFF = 2.0
#: Sample time of the off-surface simulations (the robot closes at about ``S_OFF``).
H_OFF = 2.5e-4
#: A fitted exponent within this of 0 counts as "bounded, not vanishing".
VERDICT_TOLERANCE = 0.05
BETA_R = 1.0
R0 = 1.0
#: The fast TSM's linear gain here: small, so that its bounded ``alpha r'``
#: term does not mask the power of ``r`` within the fit windows.
FAST_ALPHA = 0.05


@dataclass(frozen=True)
class SingularityCase:
    """One case of the singularity study.

    Parameters
    ----------
    kind : str
        One of :data:`~tsm_analysis.studies.singularity.KINDS`.
    m, n : int
        Terminal exponent.
    h : float
        Sample time of the simulated kinds.
    surface : str
        The sliding surface (``theory.family.SURFACES``).
    """

    kind: str
    m: int
    n: int
    h: float = 1e-3
    surface: str = "tsm"


def exponent_class(exponent: float, tolerance: float = VERDICT_TOLERANCE) -> str:
    """Name the behaviour of ``r^exponent`` as ``r -> 0``.

    Parameters
    ----------
    exponent : float
        Power of ``r``.
    tolerance : float
        Band around 0 that counts as bounded, >= 0.

    Returns
    -------
    str
        ``'vanishing'`` (exponent > tolerance), ``'bounded'`` or ``'unbounded'``.
    """
    if tolerance < 0:
        raise ValueError(f"tolerance: expected >= 0, got {tolerance!r}")
    if exponent > tolerance:
        return "vanishing"
    if exponent < -tolerance:
        return "unbounded"
    return "bounded"


def theory_exponent(kind: str, m: int, n: int, surface: str = "tsm") -> float:
    """The exponent theory predicts for ``|q|`` in a case kind.

    Parameters
    ----------
    kind : str
        One of :data:`~tsm_analysis.studies.singularity.KINDS`.
    m, n : int
        Terminal exponent.
    surface : str
        The sliding surface.

    Returns
    -------
    float
        For ``tsm``: ``(2m - n)/n`` on the sliding surface, ``(m - n)/n`` off
        it; for the others :func:`~tsm_analysis.theory.surface_singularity_exponent`.
    """
    if kind not in KINDS:
        raise ValueError(f"kind: expected one of {KINDS}, got {kind!r}")
    return theory.surface_singularity_exponent(surface, m, n, on_surface=kind.endswith("sliding"))


def range_term_ideal(
    r: np.ndarray, m: int, n: int, on_surface: bool, K: float = 1.0, surface: str = "tsm", alpha: float = 1.0
) -> np.ndarray:
    """``|q|`` of the pure law at ranges `r`, on or off the surface.

    Parameters
    ----------
    r : ndarray
        Ranges, > 0.
    m, n : int
        Terminal exponent.
    on_surface : bool
        On the surface's curve ``r' = r'_s(r)`` (``S1 = 0``) or closing
        faster by ``S_OFF``.
    K : float
        Reaching gain (removed again: only ``q`` is returned).
    surface : str
        The sliding surface (``theory.family.SURFACES``).
    alpha : float
        Linear gain of ``fast-tsm``.

    Returns
    -------
    ndarray
        ``|u_r + K sgn(S1)|`` from the surface's law
        (its entry's law in :data:`~tsm_analysis.theory.family.SURFACE_FAMILY`); for
        ``cartesian-tsm``, the x-axis command plus its switching term on the
        diagonal approach.
    """
    entry = surface_entry(surface)
    r = np.asarray(r, dtype=float)
    s1 = np.zeros_like(r) if on_surface else np.full_like(r, -S_OFF)
    zero = np.zeros_like(r)
    gains = TSMGains(K=K, m=m, n=n, surface=surface, alpha=alpha)
    beta = SlidingParameters(BETA_R + zero, zero, zero, zero)
    if entry.cartesian:
        # Both axes at |d_j| = r / sqrt 2, each on (or S_OFF off) its own surface.
        dj = r / np.sqrt(2.0)
        wj = s1 - BETA_R * dj ** (m / n)
        d, w = np.stack([dj, dj], axis=-1), np.stack([wj, wj], axis=-1)
        _, _, a = cartesian_surface_control(gains, d, w, beta, switch=(zero, zero))
        return np.abs(a[..., 0])
    r_dot = s1 + entry.curve_rate(r, BETA_R, m, n, alpha)
    # The polar laws read r, r' and theta' only.
    polar = PolarState(r, zero, r_dot, zero, None, None)
    return np.abs(entry.law(gains, polar, beta, switch=(zero, zero)).u_r)


def _ideal_law(r: np.ndarray, m: int, n: int, on_surface: bool, surface: str) -> tuple[np.ndarray, np.ndarray]:
    """``|q|`` and ``|u_r|`` of the pure law (``K = 1``)."""
    q = range_term_ideal(r, m, n, on_surface, surface=surface, alpha=FAST_ALPHA)
    u = q if on_surface else np.abs(1.0 + q)  # S1 < 0: -K sgn(S1) = +K and q > 0
    return q, u


def _scenario(case: SingularityCase) -> Scenario:
    on_surface = case.kind == "simulated_sliding"
    K = 1.0 if on_surface else 0.2
    horizon = None if on_surface else 1.5 * R0 / S_OFF
    law = SlidingLaw(BETA_R, case.m, case.n, K=K, surface=case.surface)
    sc = sliding_scenario(R0, law, h=case.h, capture_radius=1e-4, horizon=horizon)
    if not on_surface:
        rob = sc.robots[0]
        e_r = np.asarray(rob.position) / R0
        # Closing S_OFF faster than the surface's curve: S1(0) = -S_OFF.
        v = (surface_entry(case.surface).curve_rate(R0, BETA_R, case.m, case.n, sc.controller.alpha) - S_OFF) * e_r
        sc = sc.replace(robots=(RobotSpec(rob.name, rob.position, tuple(v), rob.target),))
    return sc


def _fit_window(case: SingularityCase) -> tuple[float, float]:
    """Ranges over which the sampled trace resolves ``q`` (see module notes)."""
    if case.kind == "simulated_sliding":
        chatter = (case.h / BETA_R) ** (case.n / case.m)  # K h ~ beta_r r^(m/n)
        return max(2e-3, 30.0 * chatter), 0.3
    if case.kind == "simulated_off_surface":
        return max(2e-3, 10.0 * case.h * S_OFF), 0.05  # beta_r r^(m/n) << S_OFF
    if case.kind == "ideal_off_surface":
        return 1e-8, 1e-5  # where beta_r r^(m/n) << S_OFF
    return 1e-6, 1e-2


def _trace(case: SingularityCase, result) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    tr = result.robot("robot1")
    sc = result.scenario
    q = np.abs(tr.u_r + sc.controller.K * switching_function(tr.S1, sc.controller.switching, sc.controller.phi))
    rising = np.flatnonzero(np.diff(tr.r) > 0)
    stop = int(rising[0]) + 1 if rising.size else tr.r.size  # the first approach only
    return tr.r[:stop], q[:stop], np.abs(tr.u_r[:stop])


def _row(case: SingularityCase, r: np.ndarray, q: np.ndarray, u: np.ndarray) -> dict:
    lo, hi = _fit_window(case)
    sel = (r >= lo) & (r <= hi) & (q > 0)
    slope, _ = loglog_fit(r[sel], q[sel]) if np.unique(r[sel]).size >= 2 else (np.nan, np.nan)
    expected = theory_exponent(case.kind, case.m, case.n, case.surface)
    near = (r >= 1e-3) & (r <= 1e-2)
    row = {
        "surface": case.surface,
        "kind": case.kind,
        "m": case.m,
        "n": case.n,
        "h": case.h if case.kind.startswith("simulated") else np.nan,
        "class": exponent_class(theory.singularity_exponent(case.m, case.n), 0.0),
        "theory_exponent": expected,
        "fitted_exponent": slope,
        "fit_r_min": lo,
        "fit_r_max": hi,
        "theory_verdict": exponent_class(expected, 0.0),
        "numeric_verdict": exponent_class(slope) if np.isfinite(slope) else "none",
        "sup_u_r": float(np.max(u[near])) if np.any(near) else np.nan,
    }
    row["agrees"] = row["theory_verdict"] == row["numeric_verdict"]
    for rho in RADII:
        band = (r >= rho / 2) & (r <= rho)
        row[f"q_max_r{rho:g}"] = float(np.max(q[band])) if np.any(band) else np.nan
    return row


def evaluate(chunk: list[SingularityCase], engine: str = "batch") -> list[dict]:
    """Fit the exponent of ``|q|`` for a chunk of cases.

    Parameters
    ----------
    chunk : list of SingularityCase
        Cases.
    engine : {'batch', 'control'}
        Simulation engine of the simulated kinds.

    Returns
    -------
    list of dict
        One row per case: ``class`` (of ``2m`` against ``n``),
        ``theory_exponent``, ``fitted_exponent``, the verdicts, ``agrees``,
        ``sup_u_r`` (``max |u_r|`` for ``1e-3 <= r <= 1e-2``, the whole law) and
        ``q_max_r{rho}`` (``max |q|`` over ``[rho/2, rho]``).
    """
    sims = [c for c in chunk if c.kind.startswith("simulated")]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SingularExponentWarning)
        scenes = [_scenario(c) for c in sims]
    results = dict(zip(sims, run_scenarios(scenes, engine), strict=True)) if sims else {}
    rows = []
    for case in chunk:
        if case in results:
            rows.append(_row(case, *_trace(case, results[case])))
            continue
        r = np.geomspace(1.0, 1e-9, 500)
        ideal_range = SURFACE_FAMILY[case.surface].ideal_range
        if case.kind == "ideal_sliding" and ideal_range is not None:
            # Sample the ideal trajectory in time: r(t) from theory.
            t = np.linspace(0.0, theory.convergence_time(R0, BETA_R, case.m, case.n), 4001)[:-1]
            r = ideal_range(t, R0, BETA_R, case.m, case.n)
            r = r[r > 0]
        on = case.kind == "ideal_sliding"
        rows.append(_row(case, r, *_ideal_law(r, case.m, case.n, on_surface=on, surface=case.surface)))
    return rows


def cases(quick: bool) -> list[SingularityCase]:
    """The cases of the study.

    Parameters
    ----------
    quick : bool
        Quick size: the pure-law kinds for every ``(m, n)``, simulations for
        one pair of each class (and two off the surface).

    Returns
    -------
    list of SingularityCase
        Cases for every ``1 <= m < n <= 9``.
    """
    pure = ("ideal_sliding", "ideal_off_surface")
    # The NTSM's own law needs n/m < 2 (finite at r' = 0): only those exponents.
    out = [
        SingularityCase(k, m, n, surface=s)
        for s in SURFACES
        for m, n in EXPONENTS
        for k in pure
        if not SURFACE_FAMILY[s].law_needs_2m_gt_n or 2 * m > n
    ]
    others = [SingularityCase("simulated_off_surface", 3, 5, H_OFF, s) for s in ("ntsm", "linear")]
    if quick:
        out += [SingularityCase("simulated_sliding", m, n) for m, n in ((3, 5), (2, 4), (1, 3))]
        out += [SingularityCase("simulated_off_surface", m, n, H_OFF) for m, n in ((3, 5), (1, 3))]
        return out + others
    h = 2.5e-4
    out += [SingularityCase("simulated_sliding", m, n, h) for m, n in EXPONENTS]
    out += [SingularityCase("simulated_off_surface", m, n, min(h, H_OFF)) for m, n in EXPONENTS]
    return out + others


def tabulate(rows: list[dict]) -> pd.DataFrame:
    """The study's table, sorted by kind and exponent.

    Parameters
    ----------
    rows : list of dict
        From :func:`evaluate`.

    Returns
    -------
    pandas.DataFrame
        One row per case.
    """
    table = pd.DataFrame(rows)
    table["kind"] = pd.Categorical(table["kind"], KINDS, ordered=True)
    table["surface"] = pd.Categorical(table["surface"], SURFACES, ordered=True)
    order = ["surface", "kind", "n", "m"]
    return table.sort_values(order).reset_index(drop=True).astype({"kind": str, "surface": str})


def figure(table: pd.DataFrame):
    """``max |q|`` against ``r`` by class, and fitted against theory exponents.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`tabulate`.

    Returns
    -------
    matplotlib.figure.Figure
        Panels for ``2m > n`` (vanishing), ``2m = n`` (bounded) and
        ``2m < n`` (unbounded) on the sliding surface, one off the surface,
        and the fitted exponent against theory.
    """
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 5, figsize=(22, 4.5))
    titles = {"vanishing": "2m > n: bounded, vanishing", "bounded": "2m = n: bounded", "unbounded": "2m < n: unbounded"}
    cols = [f"q_max_r{rho:g}" for rho in RADII]
    for ax, (cls, title) in zip(axes[:3], titles.items(), strict=True):
        sub = table[(table["class"] == cls) & table["kind"].str.endswith("sliding") & (table["surface"] == "tsm")]
        for _, row in sub.iterrows():
            style = "-" if row["kind"].startswith("ideal") else "o--"
            plot = ax.semilogx if cls == "bounded" else ax.loglog  # a narrow range reads better on a linear axis
            plot(RADII, row[cols].to_numpy(float), style, ms=3, lw=1, label=f"{row['m']}/{row['n']} {row['kind']}")
        ax.set_title(f"on the surface, {title}")
        ax.set_xlabel("range r")
        ax.set_ylabel("max |range term of $u_r$| near r")
        if len(sub) <= 12:
            ax.legend(fontsize=6)
    ax = axes[3]
    sub = table[table["kind"].str.endswith("off_surface") & (table["m"] == 3) & (table["n"] == 5)]
    for i, (surface, grp) in enumerate(sub.groupby("surface", sort=False)):
        for j, (_, row) in enumerate(grp.iterrows()):
            style = "-" if row["kind"].startswith("ideal") else "o--"
            label = surface if j == 0 else None
            ax.loglog(RADII, row[cols].to_numpy(float), style, ms=3, lw=1, color=f"C{i}", label=label)
    ax.legend(fontsize=7)
    ax.set_title(f"off the surface (S1 = -{S_OFF:g}), m/n = 3/5: the NTSM and linear stay bounded")
    ax.set_xlabel("range r")
    ax.set_ylabel("max |range term of $u_r$| near r")
    ax = axes[4]
    for kind, grp in table.groupby("kind"):
        ax.plot(grp["theory_exponent"], grp["fitted_exponent"], "o", ms=4, mfc="none", label=kind)
    ax.plot([-1, 1], [-1, 1], "k--", lw=1)
    ax.axhline(0.0, color="grey", lw=0.5)
    ax.set_xlabel("theoretical exponent")
    ax.set_ylabel("fitted exponent")
    ax.set_title("exponent of |range term| in r, every surface")
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


STUDY = Study(
    name="singularity",
    description="sup |u_r| as r -> 0 on and off the sliding surface, every m < n <= 9",
    cases=cases,
    evaluate=evaluate,
    tabulate=tabulate,
    figure=figure,
)

#: Run the whole study in this process: ``run(quick=True, engine='batch')``.
run = quick_runner(STUDY)
