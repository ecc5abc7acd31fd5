"""Direction fields by name: the one builder both engines use.

A scenario's ``[field]`` table names a kind and a scaling rule; this module
turns them into a :class:`~tsm_analysis.core.direction.DirectionField`. Every
numeric parameter may be a scalar (one robot) or an array over batch axes
(the batch engine's ``(N, R)`` stacks), so the python-control blocks and the
batch engine build their fields with the same call.
"""

from __future__ import annotations

from numpy.typing import ArrayLike

from tsm_analysis.core.direction import DirectionField, Directionless, SteepestDescent
from tsm_analysis.core.obstacles import Obstacles
from tsm_analysis.core.potential import POTENTIALS, make_potential
from tsm_analysis.core.scaling import SCALING_RULES, ClearanceScaling

#: Field kinds: constant ``beta_r`` (paper section 4), or steepest descent on a potential (section 5).
FIELD_KINDS: tuple[str, ...] = ("directionless", *POTENTIALS)


def direction_field(
    kind: str,
    obstacles: Obstacles,
    beta_r: ArrayLike = 1.0,
    grad_tolerance: ArrayLike = 0.0,
    b_scaling: str = "none",
    scaling_distance: ArrayLike = 1.0,
) -> DirectionField:
    """The direction field of a robot (or a stack of robots).

    Parameters
    ----------
    kind : {'directionless', 'paper', 'corrected'}
        A name of :data:`FIELD_KINDS`.
    obstacles : Obstacles
        What the robot sees (stacked arrays for a batch).
    beta_r : float or array_like
        The constant ``beta_r`` of ``directionless``.
    grad_tolerance : float or array_like
        Critical-point tolerance of steepest descent.
    b_scaling : {'none', 'clearance'}
        A name of :data:`~tsm_analysis.core.scaling.SCALING_RULES`.
    scaling_distance : float or array_like
        Scaling distance of ``clearance`` scaling.

    Returns
    -------
    DirectionField
        :class:`~tsm_analysis.core.direction.Directionless` or
        :class:`~tsm_analysis.core.direction.SteepestDescent` on the named
        potential, wrapped in :class:`~tsm_analysis.core.scaling.ClearanceScaling` for ``clearance``.
    """
    if kind == "directionless":
        field: DirectionField = Directionless(beta_r)
    elif kind in POTENTIALS:
        field = SteepestDescent(make_potential(kind, obstacles), grad_tolerance)
    else:
        raise ValueError(f"kind: expected one of {FIELD_KINDS}, got {kind!r}")
    if b_scaling == "clearance":
        field = ClearanceScaling(field, obstacles, scaling_distance)
    elif b_scaling not in SCALING_RULES:
        raise ValueError(f"b_scaling: expected one of {SCALING_RULES}, got {b_scaling!r}")
    return field


__all__ = ["FIELD_KINDS", "direction_field"]
