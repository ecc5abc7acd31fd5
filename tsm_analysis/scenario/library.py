"""Scenes the theory checks and studies are built from."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from tsm_analysis import theory
from tsm_analysis.core.targets import StationaryTarget, Target
from tsm_analysis.scenario.spec import ControllerSpec, FieldSpec, RobotSpec, Scenario, SimulationSpec, WallSpec
from tsm_analysis.theory.family import surface_entry, surface_on_curve_velocity, surface_state


class SlidingLaw(NamedTuple):
    """The sliding-mode law of a :func:`sliding_scenario`: its surface and gains.

    Attributes
    ----------
    beta_r : float
        Constant terminal sliding parameter.
    m, n : int
        Terminal exponent.
    K : float
        Reaching gain.
    surface : str
        The controller's sliding surface (``theory.family.SURFACES``).
    alpha : float
        Linear gain of ``fast-tsm``.
    """

    beta_r: float = 1.0
    m: int = 3
    n: int = 5
    K: float = 1.0
    surface: str = "tsm"
    alpha: float = 1.0


def sliding_scenario(
    r0: float,
    law: SlidingLaw | None = None,
    *,
    h: float = 1e-3,
    capture_radius: float = 1e-3,
    target: Target | None = None,
    on_surface: bool = True,
    bearing: float = 0.6,
    horizon: float | None = None,
) -> Scenario:
    """A directionless scene that starts on (or at rest off) the sliding surface.

    Parameters
    ----------
    r0 : float
        Initial range to the target.
    law : SlidingLaw, optional
        The surface, its exponent and the gains (default ``SlidingLaw()``:
        the TSM with ``beta_r = 1``, ``m/n = 3/5``, ``K = 1``).
    h : float
        Sample time.
    capture_radius : float
        Range that counts as converged.
    target : Target, optional
        Target motion (default: stationary at the origin).
    on_surface : bool
        Start on the surface's curve relative to the target (``S = 0``:
        ``r' = -beta_r r0^(m/n)`` for ``tsm``, per axis for ``cartesian-tsm``)
        or at rest relative to the ground.
    bearing : float
        Angle of the robot seen from the target at ``t = 0`` (rad).
    horizon : float, optional
        Simulated time; default the theory's reaching plus sliding time, plus 10 %.

    Returns
    -------
    Scenario
        A validated one-robot scenario.
    """
    beta_r, m, n, K, surface, alpha = SlidingLaw() if law is None else law
    target = target or StationaryTarget((0.0, 0.0))
    state = target(0.0)
    e_r = np.array([np.cos(bearing), np.sin(bearing)])
    position = state.position + r0 * e_r
    if on_surface:
        offset = position - state.position
        velocity = state.velocity + surface_on_curve_velocity(surface, offset, r0, e_r, beta_r, m, n, alpha)
        reach = 0.0
    else:
        velocity = np.zeros(2)
        s1, s2 = surface_state(surface, position, velocity, state.position, state.velocity, beta_r, 0.0, m, n, alpha)
        # A surface without the exact reaching time (the NTSM) reaches no faster than S1(0) / K.
        reach = (1.0 if surface_entry(surface).exact_reaching else 2.0) * theory.reaching_time(s1, s2, K)
    if horizon is None:
        eps = 0.0 if surface_entry(surface).finite_time else capture_radius
        slide = theory.surface_slide_time(surface, r0, bearing, beta_r, m, n, eps=eps, alpha=alpha)
        horizon = 1.1 * (reach + slide) + 0.2
    return Scenario(
        name="sliding",
        robots=(RobotSpec("robot1", tuple(position), tuple(velocity), target),),
        controller=ControllerSpec(K=K, m=m, n=n, allow_singular=2 * m <= n, surface=surface, alpha=alpha),
        field=FieldSpec(kind="directionless", beta_r=beta_r),
        simulation=SimulationSpec(h=h, horizon=horizon, capture_radius=capture_radius),
    )


def window_walls(half_width: float = 6.0, count: int = 4) -> tuple[WallSpec, ...]:
    """The walls of the paper's square window ``|x|, |y| < half_width``, facing inwards.

    Parameters
    ----------
    half_width : float
        Half the window's side (the paper's examples: 6).
    count : int
        How many of the four walls, in the order right, left, top, bottom.

    Returns
    -------
    tuple of WallSpec
        The first `count` walls.
    """
    a = half_width
    window = (
        WallSpec((a, 0.0), (-1.0, 0.0)),
        WallSpec((-a, 0.0), (1.0, 0.0)),
        WallSpec((0.0, a), (0.0, -1.0)),
        WallSpec((0.0, -a), (0.0, 1.0)),
    )
    return window[:count]


__all__ = ["SlidingLaw", "sliding_scenario", "window_walls"]
