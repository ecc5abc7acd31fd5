"""Re-evaluating a recorded run: the direction field and the terms of the law along it.

A result holds every robot's state over time; these functions run the
scene's own core objects (:func:`~tsm_analysis.scenario.plan.robot_field`)
on those states, vectorised over time, to show what the controller saw.
"""

from __future__ import annotations

import numpy as np

from tsm_analysis.core.direction import Direction
from tsm_analysis.core.polar import polar_state
from tsm_analysis.results.result import SimulationResult
from tsm_analysis.scenario.plan import robot_field


def other_robots(result: SimulationResult, index: int) -> tuple[np.ndarray, np.ndarray]:
    """The other robots' positions and velocities over the run (robot `index`'s mobile obstacles).

    Parameters
    ----------
    result : SimulationResult
        The run.
    index : int
        Robot index.

    Returns
    -------
    centres, velocities : ndarray
        ``(T, R - 1, 2)`` each.
    """
    names = result.scenario.robot_names
    others = [result.robot(n) for j, n in enumerate(names) if j != index]
    if not others:
        empty = np.zeros((len(result.time), 0, 2))
        return empty, empty.copy()
    return np.stack([o.position for o in others], axis=-2), np.stack([o.velocity for o in others], axis=-2)


def direction_along(result: SimulationResult, index: int) -> Direction:
    """Re-evaluate robot `index`'s direction field along its recorded run.

    Parameters
    ----------
    result : SimulationResult
        The run.
    index : int
        Robot index.

    Returns
    -------
    Direction
        ``beta`` and their rates at every sample (vectorised over time).
    """
    sc = result.scenario
    tr = result.robot(sc.robot_names[index])
    centres, cvel = other_robots(result, index)
    polar = polar_state(tr.position, tr.velocity, tr.target_position, tr.target_velocity)
    field = robot_field(sc, index)
    return field(polar, tr.position, tr.velocity, tr.target_position, tr.target_velocity, centres, cvel)


def range_term(result: SimulationResult, index: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The range term ``beta_r (m/n) r^((m-n)/n) r'`` of ``u_r`` along a recorded run.

    Parameters
    ----------
    result : SimulationResult
        The run.
    index : int
        Robot index.

    Returns
    -------
    r, term, s1 : ndarray
        Range, the term's magnitude and ``|S1|`` at every sample.
    """
    sc = result.scenario
    tr = result.robot(sc.robot_names[index])
    m, n = sc.controller.m, sc.controller.n
    polar = polar_state(tr.position, tr.velocity, tr.target_position, tr.target_velocity)
    r = np.maximum(polar.r, 1e-12)
    term = np.abs(tr.beta_r * (m / n) * r ** ((m - n) / n) * polar.r_dot)
    return r, term, np.abs(tr.S1)


__all__ = ["direction_along", "other_robots", "range_term"]
