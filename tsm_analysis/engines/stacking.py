"""Stacking plans along a batch axis: obstacles, direction field, gains.

What the batch engine and the ideal engine both do to turn one or many
:class:`~tsm_analysis.scenario.plan.Plan` objects into the stacked arrays
:func:`tsm_analysis.core.tsm.tsm_controller` takes: leading axes ``(N, R)``
for ``N`` scenes of ``R`` robots.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np

from tsm_analysis.core.direction import DirectionField
from tsm_analysis.core.obstacles import Obstacles
from tsm_analysis.core.tsm import TSMGains
from tsm_analysis.scenario import Scenario
from tsm_analysis.scenario.plan import Plan

#: TSMGains fields that may differ inside a batch (passed as (N, R) arrays);
#: all other fields of the plan's gains are part of :func:`~tsm_analysis.engines.batch.shape_key`.
COLUMN_GAINS = ("K", "phi", "hold_radius", "stop_radius", "alpha")

#: Field parameters that may differ inside a batch, stacked as (N, R) arrays.
COLUMN_FIELD = ("beta_r", "grad_tolerance", "scaling_distance")

OBSTACLE_FIELDS = (
    "wall_points",
    "wall_normals",
    "wall_power",
    "disc_centres",
    "disc_radii",
    "mobile_radii",
    "wall_lambda",
    "disc_lambda",
    "mobile_lambda",
)


def per_robot(scenarios: Sequence[Scenario], values: list[float]) -> np.ndarray:
    """One value per scene, repeated for each of its robots.

    Contiguous, because equal-shape products are numpy's fast path and
    broadcasts are not.

    Parameters
    ----------
    scenarios : sequence of Scenario
        Scenes with the same number of robots ``R``.
    values : list of float
        One value per scene.

    Returns
    -------
    ndarray
        ``(N, R)``.
    """
    n_robots = len(scenarios[0].robots)
    return np.repeat(np.asarray(values, dtype=float).reshape(-1, 1), n_robots, axis=1)


def stack_obstacles(plans: Sequence[Plan]) -> Obstacles:
    """Stack what every robot of every plan sees into one Obstacles.

    Parameters
    ----------
    plans : sequence of Plan
        Plans of one shape (:func:`~tsm_analysis.engines.batch.shape_key`).

    Returns
    -------
    Obstacles
        Each robot's obstacle arrays stacked to leading axes ``(N, R)``: e.g.
        ``wall_points`` ``(N, R, nw, 2)``.
    """
    return Obstacles(
        **{
            name: np.stack([np.stack([getattr(rob.obstacles, name) for rob in pl.robots]) for pl in plans])
            for name in OBSTACLE_FIELDS
        }
    )


def stacked_field(plans: Sequence[Plan], obstacles: Obstacles) -> DirectionField:
    """The direction field of every robot of the plans, on their stacked obstacles.

    Parameters
    ----------
    plans : sequence of Plan
        Plans of one shape.
    obstacles : Obstacles
        From :func:`stack_obstacles`.

    Returns
    -------
    DirectionField
        The plans' own field parameters, the numeric ones as ``(N, R)``
        arrays, built by the same :meth:`~tsm_analysis.scenario.plan.FieldParameters.build`.
    """
    scenes = [pl.scenario for pl in plans]
    columns = {name: per_robot(scenes, [getattr(pl.field, name) for pl in plans]) for name in COLUMN_FIELD}
    return dataclasses.replace(plans[0].field, **columns).build(obstacles)


def stacked_gains(plans: Sequence[Plan]) -> TSMGains:
    """The gains of the plans, those that may differ as ``(N, R)`` arrays.

    Parameters
    ----------
    plans : sequence of Plan
        Plans of one shape (every other gain is part of the shape key).

    Returns
    -------
    TSMGains
        The first plan's gains with :data:`~tsm_analysis.engines.stacking.COLUMN_GAINS` stacked.
    """
    scenes = [pl.scenario for pl in plans]
    columns = {name: per_robot(scenes, [getattr(pl.gains, name) for pl in plans]) for name in COLUMN_GAINS}
    return dataclasses.replace(plans[0].gains, **columns)


__all__ = [
    "COLUMN_FIELD",
    "COLUMN_GAINS",
    "OBSTACLE_FIELDS",
    "per_robot",
    "stack_obstacles",
    "stacked_field",
    "stacked_gains",
]
