"""A control-barrier-function safety filter: the command nearest the nominal one that keeps every clearance safe.

The robot is a double integrator, ``p'' = u``. Each obstacle ``i`` has a
barrier ``h_i(p)``, the robot's clearance to it in configuration space
(:mod:`tsm_analysis.core.obstacles`: a wall's signed distance, a disc's
``|p - c| - rho``, the other robots as discs), and ``h_i >= 0`` is safe.
``h_i`` has relative degree two, so the filter asks of the command the
exponential barrier condition (Nguyen and Sreenath 2016; Ames et al. 2019)::

    h_i'' + k1 h_i' + k0 h_i >= 0

with ``k0, k1 > 0`` such that ``s^2 + k1 s + k0`` is Hurwitz. With ``w = v - c'``
(``c'`` the obstacle's velocity, 0 for a wall or a stationary disc) and
``n_i = grad h_i``::

    h_i'  = n_i . w
    h_i'' = n_i . (u - c'') + w^T (hess h_i) w

a wall has ``n`` its normal and ``hess h = 0``; a disc has ``n = e = (p - c) /
|p - c|`` and ``w^T (hess h) w = (|w|^2 - (e . w)^2) / |p - c|``. The other
robots' accelerations ``c''`` are not known to the filter: it takes them as 0
(each robot filters its own command, decentralised). Every condition is
linear in ``u``, a row ``a_i . u >= b_i`` of :func:`barrier_constraints`.

:func:`safe_command` solves the filter's quadratic programme::

    min |u - u_nom|^2   subject to   a_i . u >= b_i (every i),  and |u| <= u_max (norm) or |u_j| <= u_max (axis)

exactly, by enumeration: in two dimensions the optimum is the nominal
command, or lies on one or two active constraints (a line, the bound's
circle), so it is the nearest feasible point among ``u_nom``, its projections
on each line and on the circle, the lines' pairwise intersections and each
line's intersections with the circle. Where no command meets every
condition (the programme is infeasible), the filter softens them instead,
minimising ``|u - u_nom|^2 + W sum_i s_i^2`` over ``a_i . u + s_i >= b_i``,
``s_i >= 0`` (``W`` the stated slack weight; the actuator bound is then left to
the actuator's saturation), and says so: the outcome is recorded, never a
silent NaN. :func:`clarabel_safe_command` solves the same programmes with the
Clarabel interior-point solver (the python-control block's path), parallel
rows merged into the most restrictive first (the same feasible set, without
the degeneracy); the two agree to 1e-8 (a test holds them).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tsm_analysis.core.obstacles import V_FLOOR, Obstacles

#: Saturation shapes of the actuator bound inside the programme.
BOUND_KINDS = ("norm", "axis")


@dataclass(frozen=True)
class CBFGains:
    """Gains of the safety filter.

    Parameters
    ----------
    k0, k1 : float
        The exponential barrier's gains, > 0: ``h'' + k1 h' + k0 h >= 0``
        (``k1^2 >= 4 k0`` makes its characteristic roots real).
    slack_weight : float
        ``W``, the weight of a softened condition's slack when the programme
        is infeasible, > 0.
    """

    k0: float = 4.0
    k1: float = 4.0
    slack_weight: float = 1e4


class FilterOutcome(NamedTuple):
    """What the filter made of a nominal command.

    Attributes
    ----------
    command : ndarray
        The safe command, ``(..., 2)``.
    slack : ndarray
        The largest slack a softened condition needed, ``(...)`` (0 when the
        programme was feasible).
    infeasible : ndarray of bool
        ``(...)``: no command met every condition; `command` is the softened
        programme's.
    active : ndarray of int
        ``(...)``: how many conditions are active at the command (0: the
        nominal command was safe and is returned untouched).
    """

    command: NDArray
    slack: NDArray
    infeasible: NDArray
    active: NDArray


def barrier_constraints(
    position: ArrayLike,
    velocity: ArrayLike,
    mobile_centres: ArrayLike,
    mobile_velocities: ArrayLike,
    obstacles: Obstacles,
    gains: CBFGains,
) -> tuple[NDArray, NDArray]:
    """The barrier conditions on the command, one row ``a @ u >= b`` per obstacle.

    Parameters
    ----------
    position, velocity : array_like
        Robot state, ``(..., 2)``.
    mobile_centres, mobile_velocities : array_like
        The other robots, ``(..., nm, 2)``.
    obstacles : Obstacles
        What the robot sees (configuration space).
    gains : CBFGains
        ``k0``, ``k1``.

    Returns
    -------
    A : ndarray
        ``(..., J, 2)``: walls, then discs, then mobile discs.
    b : ndarray
        ``(..., J)``.
    """
    p = np.asarray(position, dtype=float)
    v = np.asarray(velocity, dtype=float)
    lead = p.shape[:-1]
    rows_a, rows_b = [], []
    if obstacles.wall_points.shape[-2]:
        n = np.broadcast_to(obstacles.wall_normals, lead + obstacles.wall_normals.shape[-2:])
        q = np.broadcast_to(obstacles.wall_points, lead + obstacles.wall_points.shape[-2:])
        h = np.sum((p[..., None, :] - q) * n, axis=-1)
        h_dot = np.sum(v[..., None, :] * n, axis=-1)
        rows_a.append(n)
        rows_b.append(-gains.k1 * h_dot - gains.k0 * h)
    families = (
        (obstacles.disc_centres, None, obstacles.disc_radii),
        (np.asarray(mobile_centres, dtype=float), np.asarray(mobile_velocities, dtype=float), obstacles.mobile_radii),
    )
    for centres, cvel, radii in families:
        if centres.shape[-2] == 0:
            continue
        e = p[..., None, :] - centres
        rho = np.maximum(np.hypot(e[..., 0], e[..., 1]), V_FLOOR)
        unit = e / rho[..., None]
        w = v[..., None, :] - (0.0 if cvel is None else cvel)
        w = np.broadcast_to(w, unit.shape)
        h = rho - radii
        h_dot = np.sum(unit * w, axis=-1)
        curvature = (np.sum(w * w, axis=-1) - h_dot**2) / rho
        rows_a.append(unit)
        rows_b.append(-curvature - gains.k1 * h_dot - gains.k0 * h)
    if not rows_a:
        return np.zeros(lead + (0, 2)), np.zeros(lead + (0,))
    A = np.concatenate([np.broadcast_to(a, lead + a.shape[-2:]) for a in rows_a], axis=-2)
    b = np.concatenate([np.broadcast_to(x, lead + x.shape[-1:]) for x in rows_b], axis=-1)
    return A, b


def _bound_rows(u_max: float | None, kind: str) -> tuple[NDArray, NDArray]:
    # The 'axis' bound as four linear rows; the 'norm' bound is the circle, handled apart.
    if u_max is None or kind == "norm":
        return np.zeros((0, 2)), np.zeros(0)
    eye = np.eye(2)
    return np.concatenate([eye, -eye]), np.full(4, -float(u_max))


def _tolerance(b: NDArray) -> NDArray:
    return 1e-12 * (1.0 + np.abs(b))


def _candidates(u0: NDArray, A: NDArray, b: NDArray, radius: NDArray | None) -> NDArray:
    # Every point the hard programme's optimum can be, (M, C, 2), NaN or inf where a candidate does not
    # exist: u0, its projection on each line, each pair of lines' intersection, and with a norm bound
    # (radius (M,), inf: none) u0 on the circle and each line's two intersections with it.
    M, J = A.shape[:2]
    norms = np.einsum("mjk,mjk->mj", A, A)
    has = norms > 0
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        shift = np.where(has, (b - np.einsum("mjk,mk->mj", A, u0)) / np.where(has, norms, 1.0), np.nan)
        parts = [u0[:, None, :], u0[:, None, :] + shift[..., None] * A]
        j, k = np.triu_indices(J, 1)
        if j.size:
            a1, a2 = A[:, j], A[:, k]
            det = a1[..., 0] * a2[..., 1] - a1[..., 1] * a2[..., 0]
            ok = np.abs(det) > 1e-14 * np.maximum(norms[:, j] * norms[:, k], 1e-300)
            det = np.where(ok, det, np.nan)
            b1, b2 = b[:, j], b[:, k]
            x = (b1 * a2[..., 1] - b2 * a1[..., 1]) / det
            y = (a1[..., 0] * b2 - a2[..., 0] * b1) / det
            parts.append(np.stack([x, y], axis=-1))
        if radius is not None:
            size = np.hypot(u0[:, 0], u0[:, 1])
            on_axis = np.stack([radius, np.zeros_like(radius)], axis=-1)
            radial = np.where(size[:, None] > 0, u0 * (radius / np.where(size > 0, size, 1.0))[:, None], on_axis)
            parts.append(radial[:, None, :])
            # The line a . u = b meets the circle |u| = radius at its foot point +- along the line.
            foot = (b / np.where(has, norms, np.nan))[..., None] * A
            r2 = (radius**2)[:, None]
            rest = r2 - np.einsum("mjk,mjk->mj", foot, foot)
            rest = np.where(rest >= -1e-12 * r2, np.maximum(rest, 0.0), np.nan)  # tangent: once
            along = np.stack([-A[..., 1], A[..., 0]], axis=-1) / np.sqrt(np.where(has, norms, np.nan))[..., None]
            reach = np.sqrt(rest)[..., None] * along
            parts += [foot + reach, foot - reach]
    return np.concatenate(parts, axis=1)


def _hard(u0: NDArray, A: NDArray, b: NDArray, radius: NDArray | None) -> tuple[NDArray, NDArray, NDArray]:
    # The hard programme of every row by enumeration: (command (M, 2), solved (M,), active (M,)).
    points = _candidates(u0, A, b, radius)
    with np.errstate(invalid="ignore"):
        ok = np.all(np.einsum("mjk,mck->mcj", A, points) >= (b - _tolerance(b))[:, None, :], axis=-1)
        if radius is not None:
            ok &= np.hypot(points[..., 0], points[..., 1]) <= (radius * (1 + 1e-12))[:, None]
    ok &= np.all(np.isfinite(points), axis=-1)
    cost = np.where(ok, np.sum((points - u0[:, None, :]) ** 2, axis=-1), np.inf)
    best = np.argmin(cost, axis=1)  # the first of equal costs, in candidate order
    command = points[np.arange(len(best)), best]
    solved = ok[np.arange(len(best)), best]
    with np.errstate(invalid="ignore"):
        # An absent bound (b = -inf, radius inf) is never active.
        on = np.abs(np.einsum("mjk,mk->mj", A, command) - b) <= 1e-9 * (1.0 + np.abs(b))
        active = np.sum(on & np.isfinite(b), axis=-1)
        if radius is not None:
            size = np.hypot(command[:, 0], command[:, 1])
            active += (np.abs(size - radius) <= 1e-9 * (1.0 + radius)) & np.isfinite(radius)
    return command, solved, active


def _soft_one(u0: NDArray, A: NDArray, b: NDArray, weight: float) -> NDArray:
    # min f(u) = |u - u0|^2 + W sum max(0, b - A u)^2: convex, piecewise quadratic and C^1. Newton with a
    # backtracking line search converges from any start and settles its active set (the violated rows).
    def cost(u: NDArray) -> float:
        return float(np.sum((u - u0) ** 2) + weight * np.sum(np.maximum(b - A @ u, 0.0) ** 2))

    u = u0.copy()
    for _ in range(100):
        gap = b - A @ u
        on = gap > 0
        grad = 2.0 * (u - u0) - 2.0 * weight * A[on].T @ gap[on]
        hess = 2.0 * np.eye(2) + 2.0 * weight * A[on].T @ A[on]
        step = -np.linalg.solve(hess, grad)
        if np.abs(step).max() <= 1e-15 * (1.0 + np.abs(u).max()):
            break
        t, now = 1.0, cost(u)
        while cost(u + t * step) > now + 1e-4 * t * (grad @ step) and t > 1e-12:
            t /= 2.0
        u = u + t * step
    return u


def safe_command(
    nominal: ArrayLike,
    A: ArrayLike,
    b: ArrayLike,
    gains: CBFGains,
    u_max: float | None = None,
    bound: str = "norm",
) -> FilterOutcome:
    """The filter's quadratic programme, solved exactly (see the module docstring).

    Vectorised over the leading axes: every robot's candidates are formed
    and checked at once, so a batch of ``(N, R)`` programmes is a few array
    operations; only an infeasible programme (rare) is softened one by one.

    Parameters
    ----------
    nominal : array_like
        The nominal command ``u_nom``, ``(..., 2)``.
    A, b : array_like
        The conditions, ``(..., J, 2)`` and ``(..., J)`` (:func:`barrier_constraints`).
    gains : CBFGains
        The slack weight of an infeasible programme.
    u_max : float or array_like, optional
        The actuator bound (None: none), or one per programme (``(...)``,
        ``inf`` where a robot has none).
    bound : {'norm', 'axis'}
        Its shape, as the actuator's saturation.

    Returns
    -------
    FilterOutcome
        The command, the slack, whether it was infeasible, the active count.
        A nominal command that meets every condition is returned unchanged,
        bit for bit.
    """
    if bound not in BOUND_KINDS:
        raise ValueError(f"bound: expected one of {BOUND_KINDS}, got {bound!r}")
    u0 = np.asarray(nominal, dtype=float)
    A = np.asarray(A, dtype=float)
    b = np.asarray(b, dtype=float)
    lead = u0.shape[:-1]
    M, J = int(np.prod(lead, dtype=int)), A.shape[-2]
    flat_u = u0.reshape(M, 2)
    flat_A = np.broadcast_to(A, lead + A.shape[-2:]).reshape(M, J, 2)
    flat_b = np.broadcast_to(b, lead + b.shape[-1:]).reshape(M, J)
    limit = None if u_max is None else np.broadcast_to(np.asarray(u_max, dtype=float), lead).reshape(M)
    radius = limit if bound == "norm" else None
    full_A, full_b = flat_A, flat_b
    if limit is not None and bound == "axis":
        # |u_j| <= u_max as four rows (+-e_j . u >= -u_max).
        eye = np.concatenate([np.eye(2), -np.eye(2)])
        full_A = np.concatenate([flat_A, np.broadcast_to(eye, (M, 4, 2))], axis=1)
        full_b = np.concatenate([flat_b, np.repeat(-limit[:, None], 4, axis=1)], axis=1)
    safe = np.all(np.einsum("mjk,mk->mj", full_A, flat_u) >= full_b, axis=-1)
    if radius is not None:
        safe &= np.hypot(flat_u[:, 0], flat_u[:, 1]) <= radius
    out = flat_u.copy()  # a safe command untouched
    slack = np.zeros(M)
    infeasible = np.zeros(M, dtype=bool)
    active = np.zeros(M, dtype=int)
    rows = np.flatnonzero(~safe)
    if rows.size:
        command, solved, count = _hard(
            flat_u[rows], full_A[rows], full_b[rows], None if radius is None else radius[rows]
        )
        out[rows[solved]], active[rows[solved]] = command[solved], count[solved]
        for m in rows[~solved]:
            Am, bm = flat_A[m], flat_b[m]
            out[m] = _soft_one(flat_u[m], Am, bm, gains.slack_weight)
            slack[m] = float(np.max(np.maximum(bm - Am @ out[m], 0.0), initial=0.0))
            infeasible[m] = True
            active[m] = int(np.sum(bm - Am @ out[m] > 0))
    return FilterOutcome(out.reshape(u0.shape), slack.reshape(lead), infeasible.reshape(lead), active.reshape(lead))


def _polish(u: NDArray, u0: NDArray, A: NDArray, b: NDArray, radius: float | None) -> NDArray:
    # An interior-point answer is accurate in cost, less so in place: by the square root of its
    # tolerance off an active constraint, more where the cost is flat along the boundary (a circle's
    # tangent). The exact optimum on the constraints it left nearly active (every one within 1e-4: more
    # than three lines can pass near a degenerate vertex), where that is feasible and no worse (as OSQP
    # polishes its answers).
    residual = np.abs(A @ u - b) / (1.0 + np.abs(b))
    near = [j for j in np.argsort(residual) if residual[j] <= 1e-4]
    on_circle = radius is not None and np.hypot(*u) >= radius * (1.0 - 1e-4)
    candidates = []
    for j in near:
        a = A[j]
        candidates.append(u0 + (b[j] - a @ u0) / (a @ a) * a)
        if on_circle:
            foot, along = b[j] / (a @ a) * a, np.array([-a[1], a[0]]) / np.sqrt(a @ a)
            rest = radius**2 - foot @ foot
            if rest >= -1e-12 * radius**2:
                rest = max(rest, 0.0)
                candidates += [foot + np.sqrt(rest) * along, foot - np.sqrt(rest) * along]
    for i, j in ((i, j) for i in near for j in near if i < j):
        if abs(np.linalg.det(A[[i, j]])) > 1e-12:
            candidates.append(np.linalg.solve(A[[i, j]], b[[i, j]]))
    if on_circle and np.hypot(*u0) > 0:
        candidates.append(u0 * (radius / np.hypot(*u0)))
    # The solver's own point may be infeasible by its tolerance, and so cheaper by up to its square root.
    cost = float(np.sum((u - u0) ** 2))
    window = cost + 1e-6 * (1.0 + cost)
    feasible = [
        c
        for c in candidates
        if np.all(A @ c >= b - _tolerance(b)) and (radius is None or np.hypot(*c) <= radius * (1 + 1e-12))
    ]
    costs = [float(np.sum((c - u0) ** 2)) for c in feasible]
    if costs and min(costs) <= window:
        return feasible[int(np.argmin(costs))]
    return u


def _merge_parallel(A: NDArray, b: NDArray, tol: float = 1e-12) -> tuple[NDArray, NDArray]:
    """The rows ``a_i . u >= b_i`` with one row per direction: parallel rows merged into the most restrictive.

    Two rows whose unit normals ``a_i / |a_i|`` coincide (to `tol` in each
    component) bound the same half-plane family, and only the one of largest
    ``b_i / |a_i|`` binds; the others are dropped, so the feasible set is the
    same while the rows left are free of the duplicates (a wall seen twice, a
    wall and a disc along the same normal) that cost an interior-point solver
    its constraint qualification. A zero row is kept as it is.

    Parameters
    ----------
    A, b : ndarray
        ``(J, 2)`` and ``(J,)``.
    tol : float
        How near two unit normals are to count as one direction.

    Returns
    -------
    A, b : ndarray
        The rows kept, in their order (the first of equally restrictive
        rows); `A` and `b` themselves when no two rows are parallel.
    """
    norms = np.hypot(A[:, 0], A[:, 1])
    has = norms > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        unit = A / np.where(has, norms, 1.0)[:, None]
        reach = np.where(has, b / np.where(has, norms, 1.0), -np.inf)
    keep = np.ones(len(b), dtype=bool)
    for i in np.flatnonzero(has):
        if not keep[i]:
            continue
        group = np.flatnonzero(keep & has & np.all(np.abs(unit - unit[i]) <= tol, axis=-1))
        keep[group] = False
        keep[group[np.argmax(reach[group])]] = True
    if keep.all():
        return A, b
    return A[keep], b[keep]


def clarabel_safe_command(
    nominal: ArrayLike,
    A: ArrayLike,
    b: ArrayLike,
    gains: CBFGains,
    u_max: float | None = None,
    bound: str = "norm",
) -> FilterOutcome:
    """The same programmes as :func:`safe_command`, for one robot, by the Clarabel solver.

    Parameters
    ----------
    nominal : array_like
        ``(2,)``.
    A, b : array_like
        ``(J, 2)`` and ``(J,)``.
    gains : CBFGains
        The slack weight.
    u_max : float, optional
        The actuator bound.
    bound : {'norm', 'axis'}
        Its shape.

    Returns
    -------
    FilterOutcome
        As :func:`safe_command`'s, for one robot (``active`` counted the same way).
    """
    import clarabel
    from scipy import sparse

    u0 = np.asarray(nominal, dtype=float).reshape(2)
    A = np.asarray(A, dtype=float).reshape(-1, 2)
    b = np.asarray(b, dtype=float).reshape(-1)
    extra_A, extra_b = _bound_rows(u_max, bound)
    full_A, full_b = np.concatenate([A, extra_A]), np.concatenate([b, extra_b])
    inside = u_max is None or bound != "norm" or np.hypot(*u0) <= u_max
    if inside and np.all(full_A @ u0 >= full_b):
        return FilterOutcome(u0.copy(), np.float64(0.0), np.bool_(False), np.int64(0))
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    # Tight enough for 1e-8 agreement with the enumeration; 1e-12 ends 'almost solved' on some instances.
    settings.tol_gap_abs = settings.tol_gap_rel = settings.tol_feas = 1e-10
    solved = (clarabel.SolverStatus.Solved, clarabel.SolverStatus.AlmostSolved)
    infeasible = (clarabel.SolverStatus.PrimalInfeasible, clarabel.SolverStatus.AlmostPrimalInfeasible)

    def solve(P, q, G, h, cones):
        solver = clarabel.DefaultSolver(sparse.csc_matrix(P), q, sparse.csc_matrix(G), h, cones, settings)
        return solver.solve()

    # Hard: min |u - u0|^2 s.t. -A u <= -b (nonnegative slack cone) and the bound, on one row per
    # direction: parallel rows (the same feasible set) leave the interior-point iterates' linear systems
    # singular at a degenerate point (NumericalError) and crowd the polish's nearly active rows.
    hard_A, hard_b = _merge_parallel(full_A, full_b)
    G, h = -hard_A, -hard_b
    cones = [clarabel.NonnegativeConeT(G.shape[0])] if G.shape[0] else []
    if u_max is not None and bound == "norm":
        # (t, u) in the second-order cone with t = u_max: rows [0; -I] u + s = [u_max; 0].
        G = np.vstack([G, np.zeros((1, 2)), -np.eye(2)])
        h = np.concatenate([h, [float(u_max)], [0.0, 0.0]])
        cones.append(clarabel.SecondOrderConeT(3))
    sol = solve(2.0 * np.eye(2), -2.0 * u0, G, h, cones)
    if sol.status not in solved + infeasible:
        raise RuntimeError(f"Clarabel: the safety filter's programme ended {sol.status}")
    if sol.status in solved:
        u = _polish(np.array(sol.x), u0, hard_A, hard_b, u_max if bound == "norm" else None)
        active = int(np.sum(np.abs(full_A @ u - full_b) <= 1e-9 * (1.0 + np.abs(full_b))))
        if u_max is not None and bound == "norm" and abs(np.hypot(*u) - u_max) <= 1e-9 * (1.0 + u_max):
            active += 1
        return FilterOutcome(u, np.float64(0.0), np.bool_(False), np.int64(active))
    # Soft, on every row (each has its own slack, so a duplicate row weighs twice and is not merged):
    # variables (u, z) with the slack s = z / sqrt(W) (so the programme is well scaled):
    # min |u - u0|^2 + |z|^2 s.t. A u + z / sqrt(W) >= b, z >= 0.
    J = A.shape[0]
    P = 2.0 * np.eye(2 + J)
    q = np.concatenate([-2.0 * u0, np.zeros(J)])
    root = np.sqrt(gains.slack_weight)
    G = np.vstack([np.hstack([-A, -np.eye(J) / root]), np.hstack([np.zeros((J, 2)), -np.eye(J)])])
    h = np.concatenate([-b, np.zeros(J)])
    sol = solve(P, q, G, h, [clarabel.NonnegativeConeT(2 * J)])
    if sol.status not in solved:
        raise RuntimeError(f"Clarabel: the safety filter's softened programme ended {sol.status}")
    u = np.array(sol.x)[:2]
    # Polish: the exact minimiser for the rows it found violated (a Newton step of the piecewise
    # quadratic), kept where those are still the violated rows there (then it is the optimum). Where the
    # answer is too coarse for its violated rows (slacks near its tolerance: a nearly feasible programme)
    # the step is repeated from the rows violated at the last minimiser, a few times at most.
    violated = b - A @ u > 0
    for _ in range(8):
        Av, bv = A[violated], b[violated]
        exact = np.linalg.solve(np.eye(2) + gains.slack_weight * Av.T @ Av, u0 + gains.slack_weight * Av.T @ bv)
        there = b - A @ exact > 0
        if np.array_equal(there, violated):
            u = exact
            break
        violated = there
    return FilterOutcome(
        u,
        np.float64(np.max(np.maximum(b - A @ u, 0.0), initial=0.0)),
        np.bool_(True),
        np.int64(np.sum(b - A @ u > 0)),
    )


class FilteredOutput(NamedTuple):
    """A law's output after the safety filter.

    Attributes
    ----------
    out : ControlOutput
        The law's output with the safe command and the ``halt_at`` of its step.
    slack : ndarray
        As :class:`FilterOutcome`.
    infeasible : ndarray of bool
        As :class:`FilterOutcome`.
    """

    out: object
    slack: NDArray
    infeasible: NDArray


def filter_commands(
    out,
    position: ArrayLike,
    velocity: ArrayLike,
    mobile_centres: ArrayLike,
    mobile_velocities: ArrayLike,
    obstacles: Obstacles,
    cbf: CBFGains,
    u_max: float | None = None,
    bound: str = "norm",
    solver=None,
) -> FilterOutcome:
    """The safe commands of a law's output, robot by robot.

    A robot the law stops (``halt_at <= 0``: halted, in contact, diverged,
    captured) keeps its zero command, with no slack; every other robot gets
    the filter's command.

    Parameters
    ----------
    out : ControlOutput
        The law's output (``(...)`` leading shape).
    position, velocity : array_like
        Robot state, ``(..., 2)``.
    mobile_centres, mobile_velocities : array_like
        The other robots, ``(..., nm, 2)``.
    obstacles : Obstacles
        What the robot sees.
    cbf : CBFGains
        The filter's gains.
    u_max : float, optional
        The actuator bound.
    bound : {'norm', 'axis'}
        Its shape.
    solver : callable, optional
        One robot's programme, with :func:`safe_command`'s arguments (such as
        :func:`clarabel_safe_command`); default :func:`safe_command` on the whole stack.

    Returns
    -------
    FilterOutcome
        Per robot.
    """
    p = np.asarray(position, dtype=float)
    A, b = barrier_constraints(p, velocity, mobile_centres, mobile_velocities, obstacles, cbf)
    moving = np.asarray(out.halt_at) > 0.0
    if solver is None:
        outcome = safe_command(out.acceleration, A, b, cbf, u_max, bound)
    else:
        lead = p.shape[:-1]
        flat = [
            solver(u, a, c, cbf, u_max, bound)
            for u, a, c in zip(
                out.acceleration.reshape(-1, 2),
                A.reshape((-1,) + A.shape[-2:]),
                b.reshape(-1, b.shape[-1]),
                strict=True,
            )
        ]
        outcome = FilterOutcome(
            np.array([f.command for f in flat]).reshape(lead + (2,)),
            np.array([f.slack for f in flat], dtype=float).reshape(lead),
            np.array([f.infeasible for f in flat], dtype=bool).reshape(lead),
            np.array([f.active for f in flat], dtype=int).reshape(lead),
        )
    return FilterOutcome(
        np.where(moving[..., None], outcome.command, out.acceleration),
        np.where(moving, outcome.slack, 0.0),
        moving & outcome.infeasible,
        np.where(moving, outcome.active, 0),
    )


@dataclass(frozen=True)
class FilterSettings:
    """How the safety filter solves: its gains, the actuator bound it respects and its programme's solver.

    Parameters
    ----------
    cbf : CBFGains
        The filter's gains.
    u_max : float, optional
        The actuator bound.
    bound : {'norm', 'axis'}
        Its shape.
    solver : callable, optional
        One robot's programme, as for :func:`filter_commands`; default
        :func:`safe_command` on the whole stack.
    """

    cbf: CBFGains
    u_max: float | None = None
    bound: str = "norm"
    solver: Callable | None = None


def filter_output(
    out,
    position: ArrayLike,
    velocity: ArrayLike,
    mobile_centres: ArrayLike,
    mobile_velocities: ArrayLike,
    mobile_accelerations: ArrayLike,
    obstacles: Obstacles,
    settings: FilterSettings,
    sample_time: float,
    outcome: FilterOutcome | None = None,
) -> FilteredOutput:
    """Filter a law's command, then redo the contact test of the coming step with it.

    The commands are :func:`filter_commands`'; a moving robot's ``halt_at``
    becomes the contact test along the step its safe command makes, the
    other robots moving by their own steps (``h c' + h^2 c'' / 2``,
    `mobile_accelerations` their safe commands), as
    :func:`~tsm_analysis.core.tsm.with_others_steps` does.

    Parameters
    ----------
    out : ControlOutput
        The law's output (``(...)`` leading shape).
    position, velocity : array_like
        Robot state, ``(..., 2)``.
    mobile_centres, mobile_velocities, mobile_accelerations : array_like
        The other robots, ``(..., nm, 2)``.
    obstacles : Obstacles
        What the robot sees.
    settings : FilterSettings
        The filter's gains, actuator bound and solver.
    sample_time : float
        ``h`` (0: continuous time, no step to test).
    outcome : FilterOutcome, optional
        :func:`filter_commands`' result when already known (the batch engine
        filters every robot first, for the others' steps).

    Returns
    -------
    FilteredOutput
        The output, the slack and the infeasible flags.
    """
    from tsm_analysis.core.contact import NO_CONTACT, step_contact

    p = np.asarray(position, dtype=float)
    v = np.asarray(velocity, dtype=float)
    if outcome is None:
        outcome = filter_commands(
            out, p, v, mobile_centres, mobile_velocities, obstacles,
            settings.cbf, settings.u_max, settings.bound, settings.solver,
        )  # fmt: skip
    moving = np.asarray(out.halt_at) > 0.0
    halt_at = np.asarray(out.halt_at, dtype=float)
    if sample_time:
        h = sample_time
        step = h * v + (0.5 * h * h) * outcome.command
        steps = h * np.asarray(mobile_velocities, dtype=float) + (0.5 * h * h) * np.asarray(
            mobile_accelerations, dtype=float
        )
        halt_at = np.where(moving, step_contact(p, step, mobile_centres, steps, obstacles), halt_at)
    else:
        halt_at = np.where(moving, NO_CONTACT, halt_at)
    return FilteredOutput(
        out._replace(acceleration=outcome.command, halt_at=halt_at), outcome.slack, outcome.infeasible
    )


__all__ = [
    "BOUND_KINDS",
    "CBFGains",
    "FilterOutcome",
    "FilterSettings",
    "FilteredOutput",
    "barrier_constraints",
    "clarabel_safe_command",
    "filter_commands",
    "filter_output",
    "safe_command",
]
