"""Scenes the theory checks and studies are built from."""

from __future__ import annotations

import numpy as np

from tsm_analysis import theory
from tsm_analysis.core.sliding import sliding_state
from tsm_analysis.core.targets import StationaryTarget, Target
from tsm_analysis.scenario.spec import ControllerSpec, FieldSpec, RobotSpec, Scenario, SimulationSpec


def sliding_scenario(
    r0: float,
    beta_r: float = 1.0,
    m: int = 3,
    n: int = 5,
    K: float = 1.0,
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
    beta_r : float
        Constant terminal sliding parameter.
    m, n : int
        Terminal exponent.
    K : float
        Reaching gain.
    h : float
        Sample time.
    capture_radius : float
        Range that counts as converged.
    target : Target, optional
        Target motion (default: stationary at the origin).
    on_surface : bool
        Start with ``r' = -beta_r r0^(m/n)`` relative to the target (``S = 0``)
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
    target = target or StationaryTarget((0.0, 0.0))
    state = target(0.0)
    e_r = np.array([np.cos(bearing), np.sin(bearing)])
    position = state.position + r0 * e_r
    if on_surface:
        velocity = state.velocity - beta_r * r0 ** (m / n) * e_r
        reach = 0.0
    else:
        velocity = np.zeros(2)
        s1, s2 = sliding_state(position, velocity, state.position, state.velocity, beta_r, 0.0, m, n)
        reach = theory.reaching_time(s1, s2, K)
    if horizon is None:
        horizon = 1.1 * (reach + theory.convergence_time(r0, beta_r, m, n)) + 0.2
    return Scenario(
        name="sliding",
        robots=(RobotSpec("robot1", tuple(position), tuple(velocity), target),),
        controller=ControllerSpec(K=K, m=m, n=n, allow_singular=2 * m <= n),
        field=FieldSpec(kind="directionless", beta_r=beta_r),
        simulation=SimulationSpec(h=h, horizon=horizon, capture_radius=capture_radius),
    )


__all__ = ["sliding_scenario"]
