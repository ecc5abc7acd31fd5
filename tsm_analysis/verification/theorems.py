"""Theory against simulation: the checks behind ``tsm-analysis verify``.

Each case simulates a scene through the python-control closed loop and
compares a measured time with the closed form of :mod:`tsm_analysis.theory`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np
import pandas as pd

from tsm_analysis import theory
from tsm_analysis.core.sliding import sliding_state
from tsm_analysis.core.targets import LineTarget
from tsm_analysis.engines.control import simulate
from tsm_analysis.scenario import Scenario
from tsm_analysis.scenario.library import SlidingLaw, sliding_scenario
from tsm_analysis.verification.checks import TOLERANCES, Check
from tsm_analysis.verification.surface_checks import surface_checks


def _conv_time(sc: Scenario) -> float:
    t = simulate(sc).metrics["robot1"]["convergence_time"]
    return float("inf") if t is None else t


def _reach_time(sc: Scenario) -> float:
    t = simulate(sc).metrics["robot1"]["reaching_time"]
    return float("inf") if t is None else t


def _in_mode(sc: Scenario, mode: str) -> Scenario:
    return sc.replace(simulation=dataclasses.replace(sc.simulation, mode=mode))


def _lyapunov_excess(sc: Scenario, K: float) -> float:
    # Largest excess of sqrt(2 S) over sqrt(2 S0) - K t while reaching, relative to sqrt(2 S0).
    res = simulate(sc)
    tr = res.robot("robot1")
    root = np.hypot(tr.S1, tr.S2)
    reach = res.metrics["robot1"]["reaching_time"]
    during = tr.time < (reach if reach is not None else tr.time[-1])
    return float(np.max(root[during] - (root[0] - K * tr.time[during]), initial=0.0) / root[0])


def theory_checks(h: float = 1e-3, mode: str = "sampled") -> list[Check]:
    """The cases of ``tsm-analysis verify``, in one simulation mode.

    Parameters
    ----------
    h : float
        Sample time (sampled) or output spacing (ideal) of every simulation.
    mode : {'sampled', 'ideal'}
        The sampled-data loop, held to :data:`~tsm_analysis.verification.checks.TOLERANCES` ``['sampled']``, or
        the ideal continuous-time engine, held to ``['ideal']``.

    Returns
    -------
    list of Check
        Convergence time from the surface (stationary and moving targets,
        two exponents), and reaching time against its exact value and bound
        (and, in ideal mode, the Liapunov line ``sqrt(2 S0) - K t``).
    """
    tol = TOLERANCES[mode]
    eps = 1e-3
    moving = LineTarget((0.0, 0.0), (0.3, 0.2))
    checks = []
    for r0, beta, m, n in ((5.0, 1.0, 3, 5), (2.0, 0.5, 3, 5), (3.0, 1.0, 2, 3)):
        sc = _in_mode(sliding_scenario(r0, SlidingLaw(beta, m, n), h=h, capture_radius=eps), mode)
        checks.append(
            Check(
                f"{mode}: t_f stationary r0={r0:g} beta_r={beta:g} m/n={m}/{n}",
                theory.convergence_time(r0, beta, m, n, eps),
                lambda sc=sc: _conv_time(sc),
                tol,
            )
        )
    sc = _in_mode(sliding_scenario(5.0, h=h, capture_radius=eps, target=moving), mode)
    checks.append(
        Check(
            f"{mode}: t_f moving target r0=5", theory.convergence_time(5.0, 1.0, eps=eps), lambda: _conv_time(sc), tol
        )
    )
    # A target crossing the robot's bearing gives both S1(0) and S2(0) weight.
    crossing = LineTarget((0.0, 0.0), (1.2, -0.9))
    off = sliding_scenario(4.0, h=h, capture_radius=eps, target=crossing, on_surface=False, bearing=0.6)
    off = _in_mode(off, mode)
    start, target = off.robots[0], crossing(0.0)
    s1, s2 = sliding_state(start.position, start.velocity, target.position, target.velocity, beta_r=1.0)
    checks.append(
        Check(f"{mode}: reaching time (exact)", theory.reaching_time(s1, s2, 1.0), lambda: _reach_time(off), tol)
    )
    S0 = 0.5 * (s1**2 + s2**2)
    checks.append(
        Check(
            f"{mode}: reaching time <= Liapunov bound",
            theory.reaching_time_bound(S0, 1.0),
            lambda: _reach_time(off),
            0.0,
            bound=True,
        )
    )
    if mode == "ideal":
        checks.append(
            Check(
                f"{mode}: sqrt(2 S) above sqrt(2 S0) - K t while reaching, relative",
                0.0,
                lambda: _lyapunov_excess(off, 1.0),
                tol,
                absolute=True,
            )
        )
    return checks


def _value(x: object) -> Callable[[], float]:
    return lambda: float(x)  # type: ignore[arg-type]


def disturbance_checks(D: float = 0.3, seed: int = 2004) -> list[Check]:
    """Reaching under a matched disturbance ``|d| <= D < K`` against ``|S1(0)| / (K - D)``.

    The directionless scene (a robot at rest 5 from a stationary target,
    ``beta_r = 1``, ``K = 1``) with an acceleration disturbance at the
    plant's input: constant and outward along the radius (the bound is then
    met exactly, to 1e-2 in the sampled loop), and piecewise constant over
    0.5 s, uniform in ``|d| <= D`` from a seed (the bound holds); both are
    the scene's ``[robots.disturbance]``, run together on the batch engine.

    Parameters
    ----------
    D : float
        Disturbance bound, below ``K = 1``.
    seed : int
        Seed of the random disturbance.

    Returns
    -------
    list of Check
        Two checks.
    """
    import dataclasses
    from functools import cache

    from tsm_analysis.engines.batch import simulate_batch
    from tsm_analysis.scenario import DisturbanceSpec, load_scenario
    from tsm_analysis.scenario.edit import with_settings

    scene = with_settings(load_scenario("directionless"), horizon=8.0)
    bound = theory.disturbed_reaching_time_bound(5.0**0.6, 1.0, D)
    specs = [
        DisturbanceSpec(kind="constant", value=(0.6 * D, 0.8 * D)),  # outward along the radius
        DisturbanceSpec(kind="random", bound=D, hold=0.5, seed=seed),
    ]

    @cache
    def reaching() -> tuple[float, ...]:
        # Both runs are scene data of one shape: one batch.
        scenes = [scene.replace(robots=(dataclasses.replace(scene.robots[0], disturbance=d),)) for d in specs]
        times = [res.metrics["robot1"]["reaching_time"] for res in simulate_batch(scenes)]
        return tuple(float("inf") if t is None else t for t in times)

    return [
        Check(
            f"sampled: reaching time, constant disturbance D={D:g} against the law",
            bound,
            lambda: reaching()[0],
            1e-2,
        ),
        Check(
            f"sampled: reaching time bound, random bounded disturbance D={D:g}",
            bound,
            lambda: reaching()[1],
            1e-2,
            bound=True,
        ),
    ]


def convergence_study_checks(engine: str = "batch") -> list[Check]:
    """The convergence study's checks (:func:`study_checks`), its quick form run now.

    Parameters
    ----------
    engine : {'batch', 'control'}
        Simulation engine of the study.

    Returns
    -------
    list of Check
        Its checks, their measured values already computed.
    """
    from tsm_analysis.studies import convergence

    checks: list[Check] = []
    conv = convergence.run(quick=True, engine=engine)
    tf = conv[(conv["kind"] != "reaching") & (conv["h"] <= 1e-3)]
    checks.append(
        Check(
            "convergence study: max relative error of t_f (h <= 1e-3)",
            0.0,
            _value(tf["relative_error"].max()),
            1e-2,
            absolute=True,
        )
    )
    for _, row in conv[conv["kind"] == "reaching"].iterrows():
        where = f"r0={row['r0']:g} K={row['K']:g} {row['target']}"
        checks.append(Check(f"convergence study: reaching time {where}", row["theory"], _value(row["measured"]), 1e-2))
        checks.append(
            Check(
                f"convergence study: reaching time <= bound {where}",
                row["bound"],
                _value(row["measured"]),
                0.0,
                bound=True,
            )
        )
    for _, fit in convergence.convergence_order(conv).iterrows():
        checks.append(
            Check(
                f"convergence study: order in h, m/n={fit['m']}/{fit['n']} {fit['target']}",
                1.0,
                _value(fit["order"]),
                0.1,
            )
        )
    return checks


def singularity_study_checks(engine: str = "batch") -> list[Check]:
    """The singularity study's checks (:func:`study_checks`), its quick form run now.

    Parameters
    ----------
    engine : {'batch', 'control'}
        Simulation engine of the study.

    Returns
    -------
    list of Check
        Its checks, their measured values already computed.
    """
    from tsm_analysis.studies import singularity

    checks: list[Check] = []
    sing = singularity.run(quick=True, engine=engine)
    tolerances = {
        "ideal_sliding": 0.01,
        "ideal_off_surface": 0.01,
        "simulated_sliding": 0.02,
        "simulated_off_surface": 0.06,
    }
    for kind, tol in tolerances.items():
        sub = sing[sing["kind"] == kind]
        if len(sub):
            err = (sub["fitted_exponent"] - sub["theory_exponent"]).abs().max()
            checks.append(
                Check(
                    f"singularity study: max exponent error, {kind} ({len(sub)} m/n)",
                    0.0,
                    _value(err),
                    tol,
                    absolute=True,
                )
            )
    checks.append(
        Check(
            "singularity study: verdicts disagreeing with theory",
            0.0,
            _value((~sing["agrees"]).sum()),
            0.0,
            absolute=True,
        )
    )
    return checks


def lyapunov_study_checks(engine: str = "batch") -> list[Check]:
    """The Liapunov study's checks (:func:`study_checks`), its quick form run now.

    Parameters
    ----------
    engine : {'batch', 'control'}
        Simulation engine of the study.

    Returns
    -------
    list of Check
        Its checks, their measured values already computed.
    """
    from tsm_analysis.studies import lyapunov

    checks: list[Check] = []
    lyap = lyapunov.run(quick=True, engine=engine)
    checks.append(
        Check(
            "lyapunov study: max excess of sqrt(2S) over sqrt(2S0) - K t, in bands",
            0.0,
            _value((lyap["max_bound_excess"] / lyap["band"]).max()),
            1.0,
            absolute=True,
        )
    )
    for _, row in lyap[lyap["reaching_time"].notna()].iterrows():
        checks.append(
            Check(
                f"lyapunov study: reaching time <= sqrt(2 S0)/K, {row['scene']} {row['robot']}",
                row["reaching_bound"],
                _value(row["reaching_time"]),
                0.0,
                bound=True,
            )
        )
    checks.append(
        Check(
            "lyapunov study: tracking-mode samples with L' relative term > 0",
            0.0,
            _value(lyap["tracking_relative_violations"].sum()),
            0.0,
            absolute=True,
        )
    )
    return checks


#: The studies whose quick form :func:`study_checks` runs, each a builder of its checks.
STUDY_CHECKS: dict[str, Callable[[str], list[Check]]] = {
    "convergence": convergence_study_checks,
    "singularity": singularity_study_checks,
    "lyapunov": lyapunov_study_checks,
}


def study_checks(engine: str = "batch") -> list[Check]:
    """Checks from the quick form of the analysis studies 1-3.

    Runs the studies :mod:`~tsm_analysis.studies.convergence`,
    :mod:`~tsm_analysis.studies.singularity` and :mod:`~tsm_analysis.studies.lyapunov`
    at their quick sizes (this takes a few seconds) and states each comparison
    with its tolerance:

    * convergence: every ``t_f`` within 1 % of theory at ``h <= 1e-3``; every
      reaching time within 1 % of ``max |S_i(0)| / K`` and at most the
      Liapunov bound; the fitted order of the error in ``h`` within 10 % of 1;
    * singularity: fitted exponents of the range term of ``u_r`` within 0.01
      of theory for the pure law (on and off the surface), 0.02 for the
      simulation on the surface and 0.06 off it (the fit window there cannot
      reach ``r^(m/n) << |S1|``); every numerical verdict (vanishing,
      bounded, unbounded) equal to the theory's;
    * lyapunov: on the paper's scenes, ``sqrt(2 S)`` never above
      ``sqrt(2 S0) - K t`` by more than the sliding band during reaching,
      every reaching time at most ``sqrt(2 S0)/K``, and no tracking-mode
      sample where the relative term of ``L'`` is positive beyond the band's
      tolerance.

    Parameters
    ----------
    engine : {'batch', 'control'}
        Simulation engine of the studies.

    Returns
    -------
    list of Check
        The checks, their measured values already computed.
    """
    return [chk for build in STUDY_CHECKS.values() for chk in build(engine)]


def default_checks() -> list[Check | Callable[[], list[Check]]]:
    """What ``tsm-analysis verify`` runs, in order, the studies still to run.

    Returns
    -------
    list
        :func:`theory_checks` in both modes, the surface family's
        :func:`~tsm_analysis.verification.surface_checks.surface_checks` in both
        modes and :func:`disturbance_checks`, then one builder per study of
        :data:`STUDY_CHECKS` (called by :func:`run_checks`, which runs its study).
    """
    checks: list[Check | Callable[[], list[Check]]] = []
    checks += theory_checks() + theory_checks(mode="ideal") + surface_checks() + surface_checks(mode="ideal")
    checks += disturbance_checks()
    checks += list(STUDY_CHECKS.values())
    return checks


def check_error(chk: Check, measured: float) -> float:
    """The error a check compares with its tolerance.

    Parameters
    ----------
    chk : Check
        The check.
    measured : float
        Its measured value.

    Returns
    -------
    float
        ``|measured - theory| / |theory|`` (relative), ``|measured - theory|``
        (``absolute``), or for a bound how far the measured value lies above
        it, ``max(measured - theory, 0) / |theory|`` (0 when within the bound;
        a margin below the bound is no error).
    """
    if chk.bound:
        return max(measured - chk.theory, 0.0) / abs(chk.theory)
    err = abs(measured - chk.theory)
    return err if chk.absolute else err / abs(chk.theory)


def run_checks(checks: list | None = None, progress: bool = False) -> pd.DataFrame:
    """Run theory checks and tabulate them.

    Parameters
    ----------
    checks : list of Check, optional
        Checks, or builders ``build() -> list of Check`` of checks still to
        run; default :func:`default_checks`.
    progress : bool
        Show a bar of the checks (tqdm, on stderr), each named as it runs.

    Returns
    -------
    pandas.DataFrame
        Columns ``case, rule, theory, measured, error, tolerance, passed,
        result``: ``rule`` says what is compared, in words; ``error`` is
        :func:`check_error` (relative, absolute, or a bound's excess), passed
        when at most ``tolerance``; ``result`` is ``PASS`` or ``FAIL``.
    """
    from tqdm.auto import tqdm

    items = default_checks() if checks is None else list(checks)
    rows = []
    with tqdm(items, desc="verify", unit="check", disable=not progress, delay=0.5) as bar:
        for item in bar:
            if isinstance(item, Check):
                bar.set_postfix_str(item.case, refresh=False)
                rows.append(_row(item, item.measure()))
            else:
                name = getattr(item, "__name__", "study").removesuffix("_study_checks")
                bar.set_postfix_str(f"{name} study (quick)", refresh=True)
                rows += [_row(chk, chk.measure()) for chk in item()]
    return pd.DataFrame(rows, columns=["case", "rule", "theory", "measured", "error", "tolerance", "passed", "result"])


def _row(chk: Check, measured: float) -> dict:
    err = check_error(chk, measured)
    passed = bool(err <= chk.tolerance)
    return {
        "case": chk.case,
        "rule": _rule(chk),
        "theory": chk.theory,
        "measured": measured,
        "error": err,
        "tolerance": chk.tolerance,
        "passed": passed,
        "result": "PASS" if passed else "FAIL",
    }


def _rule(chk: Check) -> str:
    # What "passed" compares, in words a reader of the table can check.
    if chk.bound:
        return "measured <= theory" if chk.tolerance == 0 else f"measured <= theory (1 + {chk.tolerance:g})"
    if chk.absolute:
        return f"|measured - theory| <= {chk.tolerance:g}"
    return f"|measured - theory| / theory <= {chk.tolerance:g}"


__all__ = [
    "STUDY_CHECKS",
    "TOLERANCES",
    "Check",
    "check_error",
    "convergence_study_checks",
    "default_checks",
    "disturbance_checks",
    "lyapunov_study_checks",
    "run_checks",
    "singularity_study_checks",
    "study_checks",
    "theory_checks",
]
