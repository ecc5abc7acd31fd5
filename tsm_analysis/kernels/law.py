"""The compiled law's inputs: a robot's field, obstacles and gains as the arrays the kernel takes.

:func:`pack_law` turns what :func:`~tsm_analysis.core.tsm.tsm_controller`
takes (a :class:`~tsm_analysis.core.direction.DirectionField`, an
:class:`~tsm_analysis.core.obstacles.Obstacles` and
:class:`~tsm_analysis.core.tsm.TSMGains`, each with any leading batch axes)
into a :class:`LawArrays`; :func:`compiled_controller` then evaluates the law
with the same arguments and returns the same
:class:`~tsm_analysis.core.tsm.ControlOutput`, to rounding. A field the
kernel does not know (a user's own :class:`~tsm_analysis.core.direction.DirectionField` or
:class:`~tsm_analysis.core.potential.Potential`) gives None: its callers then
use the numpy reference.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from tsm_analysis.core.direction import DirectionField, Directionless, SteepestDescent
from tsm_analysis.core.obstacles import Obstacles
from tsm_analysis.core.potential import CorrectedPotential, PaperPotential
from tsm_analysis.core.scaling import ClearanceScaling
from tsm_analysis.core.sliding import SWITCHING, has_integrator
from tsm_analysis.core.tsm import ControlInput, ControlOutput, TSMGains
from tsm_analysis.kernels.compiled import (
    FIELD_CODES,
    MOBILE_STATE,
    OPTIONS,
    OUTPUT,
    PARAMETERS,
    WIDTH,
    law_rows,
)
from tsm_analysis.theory.family import SURFACE_FAMILY

_POTENTIAL_CODES = {PaperPotential: FIELD_CODES["paper"], CorrectedPotential: FIELD_CODES["corrected"]}
#: Obstacle arrays in the kernel's order, each with its per-term tail.
_OBSTACLE_TAILS = (
    ("wall_points", 2),
    ("wall_normals", 2),
    ("wall_power", 1),
    ("wall_lambda", 1),
    ("disc_centres", 2),
    ("disc_radii", 1),
    ("disc_lambda", 1),
    ("mobile_radii", 1),
    ("mobile_lambda", 1),
)


@dataclass(frozen=True)
class LawArrays:
    """A law's parameters as the kernel takes them, for ``Mo`` robot rows.

    Attributes
    ----------
    obstacles : ndarray
        ``(Mo, 5 nw + 4 nd + 2 nm)``: each robot's walls, discs and mobile
        discs as records of :data:`~tsm_analysis.kernels.compiled.WALL`,
        :data:`~tsm_analysis.kernels.compiled.DISC` and
        :data:`~tsm_analysis.kernels.compiled.MOBILE`.
    parameters : ndarray
        ``(Mo, len(PARAMETERS))``.
    options : ndarray
        ``(len(OPTIONS),)`` integers.
    h : float
        Sample time (0: continuous).
    divergence_limit : float
        Range or relative speed beyond which a robot diverges.
    lead : tuple of int
        The leading shape the rows were flattened from.
    twisting : bool
        Super-twisting: the law has integrator states.
    """

    obstacles: np.ndarray
    parameters: np.ndarray
    options: np.ndarray
    h: float
    divergence_limit: float
    lead: tuple[int, ...]
    twisting: bool

    @property
    def rows(self) -> int:
        """``Mo``, the robot rows."""
        return int(self.parameters.shape[0])

    @property
    def n_mobile(self) -> int:
        """Mobile discs (other robots) each row sees."""
        return int(self.options[OPTIONS.index("nm")])

    @property
    def kernel_arguments(self) -> tuple:
        """``obs, prm, opt, h, lim``: the law's arguments of every kernel, in their order."""
        return self.obstacles, self.parameters, self.options, self.h, self.divergence_limit


def _field_values(field: DirectionField, obstacles: Obstacles) -> tuple | None:
    # (field code, scaling, beta_r, grad_tolerance, scaling distance), or None for a field the kernel lacks.
    scaling, distance = 0, 1.0
    if type(field) is ClearanceScaling:
        if field.obstacles is not obstacles:
            return None
        scaling, distance, field = 1, field.distance, field.field
    if type(field) is Directionless:
        return FIELD_CODES["directionless"], scaling, field.beta_r, 0.0, distance
    if type(field) is SteepestDescent:
        code = _POTENTIAL_CODES.get(type(field.potential))
        if code is None or field.potential.obstacles is not obstacles:
            return None
        return code, scaling, 1.0, field.grad_tolerance, distance
    return None


def pack_law(
    field: DirectionField,
    obstacles: Obstacles,
    gains: TSMGains,
    defer_contact: bool = False,
    switch_given: bool = False,
) -> LawArrays | None:
    """The kernel's arrays for a law, or None if its field is not one the kernel knows.

    Parameters
    ----------
    field : DirectionField
        The built-in fields (:class:`~tsm_analysis.core.direction.Directionless`,
        :class:`~tsm_analysis.core.direction.SteepestDescent` on the paper or
        corrected potential, either wrapped in
        :class:`~tsm_analysis.core.scaling.ClearanceScaling`) built on `obstacles`.
    obstacles : Obstacles
        What the robots see, with any leading axes.
    gains : TSMGains
        Gains; ``K``, ``phi``, ``hold_radius``, ``stop_radius``, ``alpha`` and
        ``twisting_gain`` may be arrays over the leading axes.
    defer_contact : bool
        The caller redoes the contact test along the others' true steps
        (:func:`compiled_controller` with ``mobile_accelerations``), so the
        first one is skipped.
    switch_given : bool
        The switching values are passed in (the ideal engine's Filippov values).

    Returns
    -------
    LawArrays or None
        Rows over the broadcast leading shape of obstacles, gains and field.

    Raises
    ------
    ValueError
        For a surface, law or combination the law does not have.
    """
    values = _field_values(field, obstacles)
    if values is None:
        return None
    code, scaling, beta_r, grad_tolerance, distance = values
    if gains.surface not in SURFACE_FAMILY:
        raise ValueError(f"gains.surface: expected one of {tuple(SURFACE_FAMILY)}, got {gains.surface!r}")
    if gains.switching not in SWITCHING:
        raise ValueError(f"gains.switching: expected one of {tuple(SWITCHING)}, got {gains.switching!r}")
    refusal = SURFACE_FAMILY[gains.surface].no_super_twisting
    if refusal and has_integrator(gains.switching):
        raise ValueError(f"law: {refusal}")
    arrays = [np.asarray(getattr(obstacles, name), dtype=float) for name, _ in _OBSTACLE_TAILS]
    per_robot = {
        "K": gains.K,
        "phi": gains.phi,
        "hold_radius": gains.hold_radius,
        "stop_radius": gains.stop_radius,
        "alpha": gains.alpha,
        "twisting_gain": gains.twisting_gain,
        "beta_r": beta_r,
        "grad_tolerance": grad_tolerance,
        "scaling_distance": distance,
    }
    lead = np.broadcast_shapes(
        *(a.shape[: a.ndim - (2 if tail == 2 else 1)] for a, (_, tail) in zip(arrays, _OBSTACLE_TAILS, strict=True)),
        *(np.shape(x) for x in per_robot.values()),
    )
    rows = int(np.prod(lead, dtype=int))

    def flat(a: np.ndarray, tail: tuple[int, ...]) -> np.ndarray:
        return np.array(np.broadcast_to(a, lead + tail).reshape((rows,) + tail), dtype=float)

    points, normals, power, wall_lam, centres, radii, disc_lam, mobile_radii, mobile_lam = (
        flat(a, a.shape[a.ndim - tail :]) for a, (_, tail) in zip(arrays, _OBSTACLE_TAILS, strict=True)
    )
    nw, nd, nm = points.shape[1], centres.shape[1], mobile_radii.shape[1]
    # q . n as core.obstacles.front_layout computes it.
    offset = points[..., 0] * normals[..., 0] + points[..., 1] * normals[..., 1]
    walls = np.stack([offset, normals[..., 0], normals[..., 1], (power == 2.0).astype(float), wall_lam], axis=-1)
    discs = np.concatenate([centres, radii[..., None], disc_lam[..., None]], axis=-1)
    mobile = np.stack([mobile_radii, mobile_lam], axis=-1)
    packed = np.ascontiguousarray(
        np.concatenate([walls.reshape(rows, 5 * nw), discs.reshape(rows, 4 * nd), mobile.reshape(rows, 2 * nm)], axis=1)
    )
    parameters = np.stack([flat(np.asarray(per_robot[name], dtype=float), ()) for name in PARAMETERS], axis=-1)
    options = {
        "surface": SURFACE_FAMILY[gains.surface].code,
        "law": SWITCHING[gains.switching].code,
        "field": code,
        "scaling": scaling,
        "feedforward": int(bool(gains.feedforward)),
        "m": int(gains.m),
        "n": int(gains.n),
        "defer_contact": int(bool(defer_contact)),
        "switch_given": int(bool(switch_given)),
        "nw": nw,
        "nd": nd,
        "nm": nm,
    }
    return LawArrays(
        obstacles=packed,
        parameters=np.ascontiguousarray(parameters),
        options=np.array([options[name] for name in OPTIONS], dtype=np.int64),
        h=float(gains.sample_time),
        divergence_limit=float(gains.divergence_limit),
        lead=tuple(lead),
        twisting=has_integrator(gains.switching),
    )


def _rows(x: ArrayLike, lead: tuple[int, ...], tail: tuple[int, ...]) -> np.ndarray:
    # A writable copy: numba compiles a kernel again for read-only arrays (broadcast views).
    a = np.asarray(x, dtype=float)
    return np.array(np.broadcast_to(a, lead + tail).reshape((int(np.prod(lead, dtype=int)),) + tail), dtype=float)


_EMPTY2 = np.zeros((0, 2))


def compiled_controller(
    law: LawArrays,
    inputs: ControlInput,
    *,
    halted: ArrayLike = False,
    switch: tuple[ArrayLike, ArrayLike] | None = None,
    twisting: tuple[ArrayLike, ArrayLike] | None = None,
    mobile_accelerations: ArrayLike | None = None,
) -> ControlOutput:
    """:func:`~tsm_analysis.core.tsm.tsm_controller` by the compiled kernel.

    Parameters
    ----------
    law : LawArrays
        From :func:`pack_law`.
    inputs : ControlInput
        As for ``tsm_controller``; the leading shape of its ``(..., 2)`` arrays
        must end with the law's rows (``law.lead``, or a shape of the same size).
    halted : array_like of bool
        ``(...)``.
    switch : tuple of array_like, optional
        ``sw(S1)``, ``sw(S2)`` given (the law packed with ``switch_given``).
    twisting : tuple of array_like, optional
        Super-twisting's integrators.
    mobile_accelerations : array_like, optional
        The other robots' commands, ``(..., nm, 2)``: the contact test is then
        redone along their true steps, as
        :func:`~tsm_analysis.core.tsm.with_others_steps` does.

    Returns
    -------
    ControlOutput
        As the numpy reference returns it.
    """
    position, velocity, target_position, target_velocity, target_acceleration, mobile_centres, mobile_velocities = (
        inputs
    )
    p = np.asarray(position, dtype=float)
    lead = np.broadcast_shapes(
        p.shape[:-1],
        np.shape(velocity)[:-1],
        np.shape(target_position)[:-1],
        np.shape(target_velocity)[:-1],
        np.shape(halted),
    )
    size = int(np.prod(lead, dtype=int))
    if size % law.rows:
        raise ValueError(f"position: {size} rows do not repeat the law's {law.rows} robot rows")
    nm = law.n_mobile
    P, V = _rows(p, lead, (2,)), _rows(velocity, lead, (2,))
    TP, TV = _rows(target_position, lead, (2,)), _rows(target_velocity, lead, (2,))
    TA = _rows(target_acceleration, lead, (2,))
    MOB = np.zeros((size, nm, len(MOBILE_STATE)))
    MOB[..., 0:2] = _rows(np.reshape(mobile_centres, np.shape(mobile_centres)[:-2] + (nm, 2)), lead, (nm, 2))
    MOB[..., 2:4] = _rows(np.reshape(mobile_velocities, np.shape(mobile_velocities)[:-2] + (nm, 2)), lead, (nm, 2))
    if mobile_accelerations is not None:
        MOB[..., 4:6] = _rows(mobile_accelerations, lead, (nm, 2))
    SW = _EMPTY2 if switch is None else np.stack([_rows(s, lead, ()) for s in switch], axis=-1)
    Z = _EMPTY2 if twisting is None else np.stack([_rows(z, lead, ()) for z in twisting], axis=-1)
    H = np.array(np.broadcast_to(np.asarray(halted, dtype=bool), lead).reshape(-1))
    out = np.empty((size, WIDTH))
    law_rows(P, V, TP, TV, TA, MOB, *law.kernel_arguments, H, SW, Z, mobile_accelerations is not None, out)
    return output_of(out, lead, law.twisting)


def output_of(out: np.ndarray, lead: tuple[int, ...], twisting: bool) -> ControlOutput:
    """The :class:`~tsm_analysis.core.tsm.ControlOutput` of kernel rows.

    Parameters
    ----------
    out : ndarray
        ``(M, len(OUTPUT))`` rows.
    lead : tuple of int
        The leading shape of the ``M`` rows.
    twisting : bool
        Whether the law has super-twisting rates.

    Returns
    -------
    ControlOutput
        Fields shaped ``lead`` (``lead + (2,)`` for the command and rates).
    """
    # One transposing copy, then every signal is a view of its row.
    cols = np.ascontiguousarray(out.T).reshape((len(OUTPUT),) + tuple(lead))
    return ControlOutput(
        out[:, 0:2].reshape(tuple(lead) + (2,)),
        *cols[2 : len(ControlOutput._fields)],
        np.moveaxis(cols[13:15], 0, -1) if twisting else None,
    )


__all__ = ["LawArrays", "compiled_controller", "output_of", "pack_law"]
