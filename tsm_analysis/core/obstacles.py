"""Obstacle distance functions ``V_i`` with analytic gradients and Hessians.

The paper (section 5, eqs. 10-12) uses, for a robot at ``p``:

* a straight wall through ``q`` with inward unit normal ``n``, signed
  distance ``s = (p - q) . n``: ``V = |s|`` (``power=1``) or ``V = s^2``
  (``power=2``);
* a disc with centre ``c`` and radius ``rho``: ``V = |p - c| - rho``;
* a mobile disc: the same with a moving centre (the other robots).

Geometry is in configuration space: a robot of radius ``a`` sees walls moved
in by ``a`` and discs grown by ``a``, so ``V = 0`` is physical contact and a
point robot (``a = 0``) is the paper's model.

Everything broadcasts over leading axes: ``p`` is ``(..., 2)``, wall arrays
``(..., nw, 2)``, disc arrays ``(..., nd, 2)``, mobile centres ``(..., nm, 2)``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tsm_analysis.core.polar import norm2, vec2

#: Smallest distance used inside ``1/V``; below it the robot is in collision
#: and the controller no longer uses the potential (see ``core.tsm``).
V_FLOOR = 1e-9

#: Clearance reported when there is no obstacle at all. It is finite on
#: purpose: python-control multiplies outputs by a 0/1 connection map, and
#: ``inf * 0`` would turn into NaN there.
CLEARANCE_FAR = 1e9


def _arr(x: ArrayLike, shape_tail: tuple[int, ...]) -> NDArray:
    a = np.asarray(x, dtype=float)
    if a.size == 0:
        return np.zeros((0, *shape_tail[1:]))
    return a


class WallFront(NamedTuple):
    """Walls with the term axis first, ``(nw,) + lead`` each.

    Attributes
    ----------
    nx, ny : ndarray
        Inward normal components.
    offset : ndarray
        ``q . n``, so the signed distance is ``p . n - offset``.
    lam : ndarray
        Penalty multipliers.
    square : bool or ndarray
        True if every wall is ``s^2``, False if every wall is ``|s|``,
        otherwise the per-wall boolean array.
    """

    nx: NDArray
    ny: NDArray
    offset: NDArray
    lam: NDArray
    square: bool | NDArray


class DiscFront(NamedTuple):
    """Discs (stationary or mobile) with the term axis first, ``(nd,) + lead``.

    Attributes
    ----------
    cx, cy : ndarray or None
        Centres (None for mobile discs, whose centres are inputs).
    radius, lam : ndarray
        Inflated radii and penalty multipliers.
    """

    cx: NDArray | None
    cy: NDArray | None
    radius: NDArray
    lam: NDArray


class FrontLayout(NamedTuple):
    """An :class:`Obstacles` rearranged for the per-step computations.

    Every array has the term axis first, ``(J,) + lead``, and is contiguous,
    so per-term arithmetic runs on whole arrays and a sum over the few terms
    is a leading-axis reduction (a reduction over a short trailing axis costs
    more than the arithmetic on a batch). A family is None when empty.

    Attributes
    ----------
    walls : WallFront or None
    discs, mobile : DiscFront or None
    """

    walls: WallFront | None
    discs: DiscFront | None
    mobile: DiscFront | None


def _to_front(a: NDArray) -> NDArray:
    return np.ascontiguousarray(np.moveaxis(a, -1, 0))


def _pad(a: NDArray, ndim: int) -> NDArray:
    # (J,) + lead -> (J, 1, ..., 1) + lead with `ndim` axes after J, so the
    # term arrays broadcast against robot arrays of `ndim` axes.
    extra = ndim - (a.ndim - 1)
    return a.reshape(a.shape[:1] + (1,) * extra + a.shape[1:]) if extra > 0 else a


def _sum_front(x: NDArray) -> NDArray:
    return x[0] if x.shape[0] == 1 else np.add.reduce(x, axis=0)


def _min_front(x: NDArray) -> NDArray:
    return x[0] if x.shape[0] == 1 else np.minimum.reduce(x, axis=0)


def _signed_distance(px: NDArray, py: NDArray, walls: WallFront, ndim: int) -> NDArray:
    # s = p . n - q . n of every wall, (nw,) + lead.
    return px * _pad(walls.nx, ndim) + py * _pad(walls.ny, ndim) - _pad(walls.offset, ndim)


def _nearest(gaps: list[NDArray], lead: tuple[int, ...]) -> NDArray:
    # The smallest of the families' clearances; CLEARANCE_FAR with no family.
    if not gaps:
        return np.full(lead, CLEARANCE_FAR)
    return gaps[0] if len(gaps) == 1 else np.minimum.reduce(np.broadcast_arrays(*gaps))


def front_layout(obstacles: Obstacles) -> FrontLayout:
    """Rearrange `obstacles` with the term axis first (see :class:`FrontLayout`).

    Parameters
    ----------
    obstacles : Obstacles
        The obstacle set.

    Returns
    -------
    FrontLayout
        Walls, discs and mobile discs; use :attr:`Obstacles.front`, which
        caches this.
    """
    ob = obstacles
    walls = discs = mobile = None
    if ob.wall_points.shape[-2]:
        full = np.broadcast_shapes(
            ob.wall_points.shape[:-1], ob.wall_normals.shape[:-1], ob.wall_power.shape, ob.wall_lambda.shape
        )
        n = np.broadcast_to(ob.wall_normals, full + (2,))
        q = np.broadcast_to(ob.wall_points, full + (2,))
        square = np.broadcast_to(ob.wall_power == 2.0, full)
        walls = WallFront(
            _to_front(n[..., 0]),
            _to_front(n[..., 1]),
            _to_front(q[..., 0] * n[..., 0] + q[..., 1] * n[..., 1]),
            _to_front(np.broadcast_to(ob.wall_lambda, full)),
            bool(square.all()) if square.all() or not square.any() else _to_front(square),
        )
    if ob.disc_centres.shape[-2]:
        full = np.broadcast_shapes(ob.disc_centres.shape[:-1], ob.disc_radii.shape, ob.disc_lambda.shape)
        c = np.broadcast_to(ob.disc_centres, full + (2,))
        discs = DiscFront(
            _to_front(c[..., 0]),
            _to_front(c[..., 1]),
            _to_front(np.broadcast_to(ob.disc_radii, full)),
            _to_front(np.broadcast_to(ob.disc_lambda, full)),
        )
    if ob.n_mobile:
        full = np.broadcast_shapes(ob.mobile_radii.shape, ob.mobile_lambda.shape)
        mobile = DiscFront(
            None,
            None,
            _to_front(np.broadcast_to(ob.mobile_radii, full)),
            _to_front(np.broadcast_to(ob.mobile_lambda, full)),
        )
    return FrontLayout(walls, discs, mobile)


def _centres_front(discs: DiscFront, centres: ArrayLike | None, n_mobile: int, ndim: int) -> tuple[NDArray, NDArray]:
    # Stationary centres from the layout; mobile ones (inputs, (..., nm, 2))
    # moved to (nm,) + lead as views.
    if centres is None:
        return _pad(discs.cx, ndim), _pad(discs.cy, ndim)
    c = np.asarray(centres, dtype=float)
    c = c.reshape(c.shape[:-2] + (n_mobile, 2))
    # (..., nm, 2) -> (2, nm, ...): both components, term axis first, one view.
    c = c.transpose((c.ndim - 1, c.ndim - 2, *range(c.ndim - 2)))
    return _pad(c[0], ndim), _pad(c[1], ndim)


@dataclass(frozen=True)
class Obstacles:
    """The obstacles one robot sees, in configuration space.

    Parameters
    ----------
    wall_points, wall_normals : array_like
        A point on each wall and its inward unit normal, ``(..., nw, 2)``.
    wall_power : array_like
        1 for ``V = |s|``, 2 for ``V = s^2``, broadcast to ``(..., nw)``.
    disc_centres : array_like
        Stationary disc centres, ``(..., nd, 2)``.
    disc_radii : array_like
        Their (already inflated) radii, ``(..., nd)``.
    mobile_radii : array_like
        Radii of the mobile discs (the other robots, inflated), ``(..., nm)``;
        their centres arrive at run time.
    wall_lambda, disc_lambda, mobile_lambda : array_like
        Penalty multipliers ``lambda_i``, broadcast to each family's shape.
    """

    wall_points: NDArray = field(default_factory=lambda: np.zeros((0, 2)))
    wall_normals: NDArray = field(default_factory=lambda: np.zeros((0, 2)))
    wall_power: NDArray = field(default_factory=lambda: np.ones(0))
    disc_centres: NDArray = field(default_factory=lambda: np.zeros((0, 2)))
    disc_radii: NDArray = field(default_factory=lambda: np.zeros(0))
    mobile_radii: NDArray = field(default_factory=lambda: np.zeros(0))
    wall_lambda: NDArray = field(default_factory=lambda: np.zeros(0))
    disc_lambda: NDArray = field(default_factory=lambda: np.zeros(0))
    mobile_lambda: NDArray = field(default_factory=lambda: np.zeros(0))

    def __post_init__(self) -> None:
        for name, tail in (
            ("wall_points", (0, 2)),
            ("wall_normals", (0, 2)),
            ("disc_centres", (0, 2)),
            ("wall_power", (0,)),
            ("disc_radii", (0,)),
            ("mobile_radii", (0,)),
            ("wall_lambda", (0,)),
            ("disc_lambda", (0,)),
            ("mobile_lambda", (0,)),
        ):
            object.__setattr__(self, name, _arr(getattr(self, name), tail))
        # Each family's arrays must broadcast over its terms: found here, by
        # name, rather than as a shape error inside a controller step.
        for first, others in (
            ("wall_points", ("wall_normals", "wall_power", "wall_lambda")),
            ("disc_centres", ("disc_radii", "disc_lambda")),
            ("mobile_radii", ("mobile_lambda",)),
        ):
            reference = self._term_shape(first)
            for name in others:
                # An empty array would broadcast one term to none: the obstacle would vanish.
                if reference[-1:] != (0,) and self._term_shape(name)[-1:] == (0,):
                    raise ValueError(f"{name}: expected one value per term of {first}, or one for all; got none")
                try:
                    np.broadcast_shapes(reference, self._term_shape(name))
                except ValueError:
                    raise ValueError(
                        f"{name}: shape {getattr(self, name).shape} does not broadcast with "
                        f"{first} {getattr(self, first).shape} (one value per term, or one for all)"
                    ) from None

    def _term_shape(self, name: str) -> tuple[int, ...]:
        # The array's shape without its vector axis: (..., J).
        a = getattr(self, name)
        return a.shape[:-1] if name in ("wall_points", "wall_normals", "disc_centres") else a.shape

    @property
    def n_mobile(self) -> int:
        """Number of mobile discs (their centres are run-time inputs)."""
        return int(self.mobile_radii.shape[-1])

    @property
    def n_terms(self) -> int:
        """Total number of obstacle terms ``V_i``."""
        return int(self.wall_points.shape[-2] + self.disc_centres.shape[-2] + self.n_mobile)

    @cached_property
    def front(self) -> FrontLayout:
        """The obstacle arrays with the term axis first, for the per-step rates.

        Computed once per instance (the arrays are never modified).

        Returns
        -------
        FrontLayout
            Each family's arrays as ``(J,) + lead``, contiguous.
        """
        return front_layout(self)


class ObstacleTerms(NamedTuple):
    """Every obstacle term at one position, stacked walls, discs, mobiles.

    Attributes
    ----------
    distance : ndarray
        Signed clearance to each obstacle, ``(..., J)``; ``<= 0`` is contact.
    V, grad, hess : ndarray
        ``V_i``, its gradient ``(..., J, 2)`` and Hessian ``(..., J, 2, 2)`` in p.
    lam : ndarray
        Penalty multipliers, ``(..., J)``.
    n_mobile : int
        The last `n_mobile` terms are the mobile discs.
    """

    distance: NDArray
    V: NDArray
    grad: NDArray
    hess: NDArray
    lam: NDArray
    n_mobile: int


def _disc_terms(p: NDArray, centres: NDArray, radii: NDArray) -> tuple[NDArray, ...]:
    delta = p[..., None, :] - centres
    rho = np.hypot(delta[..., 0], delta[..., 1])
    rho_safe = np.maximum(rho, V_FLOOR)
    u = delta / rho_safe[..., None]
    dist = rho - radii
    eye = np.eye(2)
    hess = (eye - u[..., :, None] * u[..., None, :]) / rho_safe[..., None, None]
    return dist, dist, u, hess


def _wall_distance(p: NDArray, points: NDArray, normals: NDArray) -> NDArray:
    # s = p . n - q . n, written out: q . n has no robot axis, and a two-term
    # sum needs no reduction (whose overhead dominates on small arrays).
    offset = points[..., 0] * normals[..., 0] + points[..., 1] * normals[..., 1]
    return p[..., None, 0] * normals[..., 0] + p[..., None, 1] * normals[..., 1] - offset


def _wall_terms(p: NDArray, points: NDArray, normals: NDArray, power: NDArray) -> tuple[NDArray, ...]:
    s = _wall_distance(p, points, normals)
    # power is 1 (|s|) or 2 (s^2): select rather than raise to an array power,
    # which costs more than the rest of the wall terms together.
    square = np.broadcast_to(power == 2.0, s.shape)
    a = np.abs(s)
    V = np.where(square, a * a, a)
    dV = np.where(square, 2.0 * s, np.sign(s))
    grad = dV[..., None] * normals
    d2V = np.where(square, 2.0, 0.0)
    hess = d2V[..., None, None] * normals[..., :, None] * normals[..., None, :]
    return s, V, grad, hess


def obstacle_terms(p: ArrayLike, mobile_centres: ArrayLike, obstacles: Obstacles) -> ObstacleTerms:
    """Evaluate every obstacle distance function at position `p`.

    Parameters
    ----------
    p : array_like
        Robot position, ``(..., 2)``.
    mobile_centres : array_like
        Centres of the mobile discs, ``(..., nm, 2)``.
    obstacles : Obstacles
        The obstacle set.

    Returns
    -------
    ObstacleTerms
        Stacked walls, then discs, then mobile discs.
    """
    p = np.asarray(p, dtype=float)
    mobile_centres = np.asarray(mobile_centres, dtype=float).reshape(
        np.shape(mobile_centres)[:-2] + (obstacles.n_mobile, 2)
    )
    parts, lams = [], []
    if obstacles.wall_points.shape[-2]:
        parts.append(_wall_terms(p, obstacles.wall_points, obstacles.wall_normals, obstacles.wall_power))
        lams.append(obstacles.wall_lambda)
    if obstacles.disc_centres.shape[-2]:
        parts.append(_disc_terms(p, obstacles.disc_centres, obstacles.disc_radii))
        lams.append(obstacles.disc_lambda)
    if obstacles.n_mobile:
        parts.append(_disc_terms(p, mobile_centres, obstacles.mobile_radii))
        lams.append(obstacles.mobile_lambda)
    if not parts:
        lead = p.shape[:-1]
        return ObstacleTerms(
            np.zeros(lead + (0,)),
            np.zeros(lead + (0,)),
            np.zeros(lead + (0, 2)),
            np.zeros(lead + (0, 2, 2)),
            np.zeros(lead + (0,)),
            0,
        )
    lead = np.broadcast_shapes(*(part[0].shape[:-1] for part in parts), *(lam.shape[:-1] for lam in lams))

    def cat(items: list[NDArray], tail: int) -> NDArray:
        if len(items) == 1 and items[0].shape[: len(lead)] == lead:
            return items[0]
        shaped = [np.broadcast_to(x, lead + x.shape[x.ndim - 1 - tail :]) for x in items]
        return np.concatenate(shaped, axis=len(lead))

    lam = cat(
        [
            np.broadcast_to(lm, np.broadcast_shapes(lm.shape, part[0].shape))
            for lm, part in zip(lams, parts, strict=True)
        ],
        0,
    )
    return ObstacleTerms(
        distance=cat([part[0] for part in parts], 0),
        V=cat([part[1] for part in parts], 0),
        grad=cat([part[2] for part in parts], 1),
        hess=cat([part[3] for part in parts], 2),
        lam=lam,
        n_mobile=obstacles.n_mobile,
    )


def nearest_clearance(p: ArrayLike, mobile_centres: ArrayLike, obstacles: Obstacles) -> NDArray:
    """Smallest signed clearance, from the distances alone (no derivatives).

    Equal to ``clearance(obstacle_terms(p, mobile_centres, obstacles))`` at a
    fraction of its cost.

    Parameters
    ----------
    p : array_like
        Robot position, ``(..., 2)``.
    mobile_centres : array_like
        Centres of the mobile discs, ``(..., nm, 2)``.
    obstacles : Obstacles
        The obstacle set.

    Returns
    -------
    ndarray
        Shape ``(...)``; :data:`CLEARANCE_FAR` when there are no obstacles.
    """
    p = np.asarray(p, dtype=float)
    px, py = p[..., 0], p[..., 1]
    k = px.ndim
    lay = obstacles.front
    gaps = []
    if lay.walls is not None:
        w = lay.walls
        gaps.append(_min_front(_signed_distance(px, py, w, k)))
    for discs, centres in ((lay.discs, None), (lay.mobile, mobile_centres)):
        if discs is None:
            continue
        cx, cy = _centres_front(discs, centres, obstacles.n_mobile, k)
        gaps.append(_min_front(norm2(px - cx, py - cy) - _pad(discs.radius, k)))
    return _nearest(gaps, p.shape[:-1])


def clearance(terms: ObstacleTerms) -> NDArray:
    """Smallest signed clearance over all obstacles.

    Parameters
    ----------
    terms : ObstacleTerms
        From :func:`obstacle_terms`.

    Returns
    -------
    ndarray
        Shape ``(...)``; ``<= 0`` means the robot touches an obstacle;
        :data:`CLEARANCE_FAR` when there are no obstacles.
    """
    if terms.distance.shape[-1] == 0:
        return np.full(terms.distance.shape[:-1], CLEARANCE_FAR)
    return np.min(terms.distance, axis=-1)


class RepulsionRate(NamedTuple):
    """``R``, its gradient, and their time derivatives along the motion.

    Attributes
    ----------
    value, value_rate : ndarray
        ``R`` and ``R'``, shape ``(...)``.
    grad, grad_rate : ndarray
        ``grad R`` and its time derivative, ``(..., 2)``.
    clearance : ndarray
        Smallest signed clearance, as :func:`nearest_clearance` computes it
        (the distances are at hand), ``(...)``.
    """

    value: NDArray
    value_rate: NDArray
    grad: NDArray
    grad_rate: NDArray
    clearance: NDArray


def repulsion_rate(
    p: ArrayLike,
    velocity: ArrayLike,
    mobile_centres: ArrayLike,
    mobile_velocities: ArrayLike,
    obstacles: Obstacles,
) -> RepulsionRate:
    """``R = sum_i lambda_i / V_i`` and its rates, by Hessian-vector products.

    Term ``i`` depends on ``p - c_i`` (``c_i' = 0`` for a stationary
    obstacle), so along the motion, with ``x_i = v - c_i'``,

        R' = sum_i grad f_i . x_i,   (grad R)' = sum_i hess f_i x_i,
        hess f_i x = lambda_i (2 grad V_i (grad V_i . x) / V_i^3 - (hess V_i x) / V_i^2)

    with ``hess V x = 2 n (n . x)`` for a squared wall, 0 for an ``|s|`` wall
    and ``(x - u (u . x)) / |p - c|`` for a disc. Equal to contracting
    :func:`repulsion`'s Hessians with the velocities, without forming any
    ``2 x 2`` matrix: this is what a controller step needs, at a fraction of
    the cost.

    Parameters
    ----------
    p, velocity : array_like
        Robot position and velocity, ``(..., 2)``.
    mobile_centres, mobile_velocities : array_like
        Mobile disc centres and velocities, ``(..., nm, 2)``.
    obstacles : Obstacles
        The obstacle set.

    Returns
    -------
    RepulsionRate
        ``R, R', grad R, (grad R)'``.

    Notes
    -----
    Computed per Cartesian component with the term axis first
    (:attr:`Obstacles.front`): every product is a whole-array operation and
    every sum over the terms a leading-axis reduction.
    """
    p = np.asarray(p, dtype=float)
    v = np.asarray(velocity, dtype=float)
    # Contiguous components: each enters several products below.
    px, py, vx, vy = (a.copy() for a in (p[..., 0], p[..., 1], v[..., 0], v[..., 1]))
    k = px.ndim
    lay = obstacles.front
    # Per component: R, R', grad R, (grad R)', then the clearance.
    sums: list = [0.0] * 6
    gaps = []

    def add(terms):
        for i, term in enumerate(terms):
            sums[i] = sums[i] + _sum_front(term)

    if lay.walls is not None:
        w = lay.walls
        nx, ny = _pad(w.nx, k), _pad(w.ny, k)
        s = _signed_distance(px, py, w, k)
        gaps.append(_min_front(s))
        nv = vx * nx + vy * ny
        # V = |s| (dV = sign s, d2V = 0) or s^2 (dV = 2 s, d2V = 2), selected
        # per wall only when a scene mixes the two.
        if w.square is True:
            V, dV, d2V = s * s, 2.0 * s, 2.0
        elif w.square is False:
            V, dV, d2V = np.abs(s), np.sign(s), None
        else:
            sq = _pad(w.square, k)
            a = np.abs(s)
            V, dV, d2V = np.where(sq, a * a, a), np.where(sq, 2.0 * s, np.sign(s)), np.where(sq, 2.0, 0.0)
        rV = 1.0 / np.maximum(V, V_FLOOR)
        inv = _pad(w.lam, k) * rV
        inv2 = inv * rV
        coef_g = inv2 * dV
        inv2_gx = coef_g * nv
        # hess f x = n lambda nv (2 dV^2 / V^3 - d2V / V^2).
        coef_u = 2.0 * inv2_gx * dV * rV
        if d2V is not None:
            coef_u = coef_u - inv2 * nv * d2V
        add((inv, inv2_gx, coef_g * nx, coef_g * ny, coef_u * nx, coef_u * ny))
    for discs, centres, velocities in ((lay.discs, None, None), (lay.mobile, mobile_centres, mobile_velocities)):
        if discs is None:
            continue
        cx, cy = _centres_front(discs, centres, obstacles.n_mobile, k)
        dx, dy = px - cx, py - cy
        rho = norm2(dx, dy)
        gap = rho - _pad(discs.radius, k)
        gaps.append(_min_front(gap))
        r_inv = 1.0 / np.maximum(rho, V_FLOOR)
        ux, uy = dx * r_inv, dy * r_inv
        if velocities is None:  # stationary: x = v
            xx, xy = vx, vy
        else:
            cvx, cvy = _centres_front(discs, velocities, obstacles.n_mobile, k)
            xx, xy = vx - cvx, vy - cvy
        ux_dot = ux * xx + uy * xy
        rV = 1.0 / np.maximum(gap, V_FLOOR)
        inv = _pad(discs.lam, k) * rV
        inv2 = inv * rV
        # hess V x = (x - u (u.x)) / rho: its u part joins 2 u (u.x) / V.
        coef_x = inv2 * r_inv
        coef_u = ux_dot * (2.0 * inv2 * rV + coef_x)
        add((inv, inv2 * ux_dot, inv2 * ux, inv2 * uy, coef_u * ux - coef_x * xx, coef_u * uy - coef_x * xy))
    lead = p.shape[:-1]
    value, rate, gx, gy, rx, ry = (a + np.zeros(lead) if np.ndim(a) < len(lead) else a for a in sums)
    gap = _nearest(gaps, lead)
    return RepulsionRate(value, -rate, -vec2(gx, gy), vec2(rx, ry), gap)


class Repulsion(NamedTuple):
    """``R = sum_i lambda_i / V_i`` with its derivatives.

    Attributes
    ----------
    value : ndarray
        ``R``, shape ``(...)``.
    grad, hess : ndarray
        Gradient ``(..., 2)`` and Hessian ``(..., 2, 2)`` of R in p.
    term_grad, term_hess : ndarray
        Per-term gradient ``(..., J, 2)`` and Hessian ``(..., J, 2, 2)`` of
        ``lambda_i / V_i``: a mobile disc's term depends on ``p - c_i``, so its
        derivative in ``c_i`` is minus these.
    """

    value: NDArray
    grad: NDArray
    hess: NDArray
    term_grad: NDArray
    term_hess: NDArray


def repulsion(terms: ObstacleTerms) -> Repulsion:
    """Sum the penalty terms ``lambda_i / V_i`` and differentiate them.

    ``grad(lambda/V) = -lambda grad V / V^2`` and
    ``hess(lambda/V) = lambda (2 grad V grad V^T / V^3 - hess V / V^2)``.

    Parameters
    ----------
    terms : ObstacleTerms
        From :func:`obstacle_terms`.

    Returns
    -------
    Repulsion
        The summed value, gradient, Hessian and the per-term parts.

    Notes
    -----
    ``V`` is floored at ``V_FLOOR`` so contact gives large but finite values;
    the controller stops using the potential once clearance reaches 0.
    """
    V = np.maximum(terms.V, V_FLOOR)
    lam = terms.lam
    g = terms.grad
    V2 = V**2
    term_grad = -(lam / V2)[..., None] * g
    term_hess = lam[..., None, None] * (
        2.0 * g[..., :, None] * g[..., None, :] / (V**3)[..., None, None] - terms.hess / V2[..., None, None]
    )
    return Repulsion(
        value=np.sum(lam / V, axis=-1),
        grad=np.sum(term_grad, axis=-2),
        hess=np.sum(term_hess, axis=-3),
        term_grad=term_grad,
        term_hess=term_hess,
    )
