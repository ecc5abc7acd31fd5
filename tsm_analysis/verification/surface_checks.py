"""The sliding-surface family's theory against simulation: the surfaces' rows of ``tsm-analysis verify``.

For every surface of ``core.surfaces``: the time to slide from ``r0`` to
the capture radius on the surface against its closed form
(``theory.surface_convergence_time``, ``theory.cartesian_convergence_time``),
and the reaching time from rest against its exact value ``|S(0)| / K``
(for the NTSM, which has no uniform value, against Feng's bound at the
slowest ``|r'|`` of the phase). In the sampled loop, also Levant's
super-twisting law: the band it holds ``S1`` in is ``O(h^2)``, where the
sign law's is ``O(K h)``. Every case runs through the python-control closed
loop (sampled) or the ideal engine.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from tsm_analysis import theory
from tsm_analysis.core.polar import polar_state
from tsm_analysis.engines.control import simulate
from tsm_analysis.scenario import Scenario
from tsm_analysis.scenario.library import SlidingLaw, sliding_scenario
from tsm_analysis.theory.family import SURFACE_FAMILY, SURFACES, surface_state
from tsm_analysis.verification.checks import TOLERANCES, Check

#: The fast TSM's linear gain in the checks.
ALPHA = 0.5
R0, BEARING, EPS = 5.0, 0.6, 1e-3


def _metric(sc: Scenario, name: str) -> float:
    t = simulate(sc).metrics["robot1"][name]
    return float("inf") if t is None else t


def _ntsm_reaching_excess(sc: Scenario) -> float:
    # Measured reaching time over Feng's bound at the slowest |r'| of the reaching phase.
    res = simulate(sc)
    tr = res.robot("robot1")
    t_reach = res.metrics["robot1"]["reaching_time"]
    if t_reach is None:
        return float("inf")
    r_dot = polar_state(tr.position, tr.velocity, tr.target_position, tr.target_velocity).r_dot
    floor = float(np.min(np.abs(r_dot[tr.time <= t_reach])))
    s0 = R0 + np.sign(r_dot[0]) * abs(r_dot[0]) ** (sc.controller.n / sc.controller.m)
    return t_reach / theory.ntsm_reaching_time_bound(s0, 1.0, 1.0, sc.controller.m, sc.controller.n, floor)


#: The super-twisting row's bound on its band, in units of ``K h^2``.
TWISTING_BAND = 10.0


def _twisting_band(sc: Scenario) -> float:
    # Largest |S1| over the last half second of a run that has reached its surface and slides.
    res = simulate(sc)
    tr = res.robot("robot1")
    window = (tr.time > tr.time[-1] - 0.5) & (tr.r > 0.01)
    return float(np.max(np.abs(tr.S1[window]))) if np.any(window) else float("inf")


def surface_checks(h: float = 1e-3, mode: str = "sampled") -> list[Check]:
    """Each surface's convergence and reaching rows, in one simulation mode.

    Parameters
    ----------
    h : float
        Sample time (sampled) or output spacing (ideal).
    mode : {'sampled', 'ideal'}
        Held to ``verification.TOLERANCES[mode]``; the ideal engine has no
        ``cartesian-tsm`` (it slides on polar components).

    Returns
    -------
    list of Check
        Two per surface (and, sampled, one for super-twisting).
    """
    tol = TOLERANCES[mode]
    checks = []
    for surface in SURFACES:
        entry = SURFACE_FAMILY[surface]
        if mode == "ideal" and entry.no_ideal:
            continue

        def scene(on_surface: bool, surface: str = surface) -> Scenario:
            # A scene refuses alpha on a surface that does not read it.
            gain = {"alpha": ALPHA} if SURFACE_FAMILY[surface].uses_alpha else {}
            law = SlidingLaw(surface=surface, **gain)
            sc = sliding_scenario(R0, law, h=h, capture_radius=EPS, on_surface=on_surface, bearing=BEARING)
            return sc.replace(simulation=dataclasses.replace(sc.simulation, mode=mode))

        on = scene(True)
        checks.append(
            Check(
                f"{mode}: {surface} t_f on its surface r0={R0:g}",
                theory.surface_slide_time(surface, R0, BEARING, 1.0, 3, 5, eps=EPS, alpha=ALPHA),
                lambda sc=on: _metric(sc, "convergence_time"),
                tol,
            )
        )
        off = scene(False)
        if not entry.exact_reaching:
            # From r' = -0.5: a phase with |r'| > 0 throughout, so Feng's bound is finite.
            e_r = np.array([np.cos(BEARING), np.sin(BEARING)])
            off = off.replace(robots=(dataclasses.replace(off.robots[0], velocity=tuple(-0.5 * e_r)),))
            checks.append(
                Check(
                    f"{mode}: ntsm reaching time / Feng's bound at min |r'|",
                    1.0,
                    lambda sc=off: _ntsm_reaching_excess(sc),
                    0.0,
                    bound=True,
                )
            )
            continue
        rob, c = off.robots[0], off.controller
        s1, s2 = surface_state(surface, rob.position, rob.velocity, (0.0, 0.0), (0.0, 0.0), 1.0, 0.0, c.m, c.n, c.alpha)
        checks.append(
            Check(
                f"{mode}: {surface} reaching time from rest (exact)",
                theory.surface_reaching_time(surface, s1, s2, c.K),
                lambda sc=off: _metric(sc, "reaching_time"),
                tol,
            )
        )
    if mode == "sampled":
        st = sliding_scenario(R0, h=h, capture_radius=EPS, on_surface=False, bearing=BEARING, horizon=3.5)
        st = st.replace(controller=dataclasses.replace(st.controller, switching="super-twisting"))
        checks.append(
            Check(
                f"{mode}: super-twisting |S1| while sliding <= {TWISTING_BAND:g} K h^2",
                TWISTING_BAND * st.controller.K * h * h,
                lambda sc=st: _twisting_band(sc),
                0.0,
                bound=True,
            )
        )
    return checks


__all__ = ["ALPHA", "surface_checks"]
