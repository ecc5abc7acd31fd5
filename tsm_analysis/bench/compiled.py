"""The compiled floor of the benchmark: the bench scene's law as one hand-fused numba loop.

Not the toolkit's step (that is :mod:`tsm_analysis.kernels`): this is a
benchmark *reference*, a hand-fused copy of the law for the benchmark's scenes (paper potential on walls, discs and the
other robots as mobile discs; ``sign``, ``sat`` or ``tanh``; feed-forward;
the hold law; contact along the step, halting and divergence), compiled per
step, scenario and robot, recording the same signals per robot, in the same
columns, as the batch engine. It shows how far the vectorised numpy engine
is from compiled code written for one scene; the simulations of the project
never use it. ``tests/equivalence/test_compiled_vs_batch.py`` checks it
against the batch engine (to rounding).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numba
import numpy as np

from tsm_analysis.bench.timing import best_cpu_seconds
from tsm_analysis.core.contact import NO_CONTACT
from tsm_analysis.core.obstacles import CLEARANCE_FAR, V_FLOOR
from tsm_analysis.core.polar import R_FLOOR
from tsm_analysis.core.signals import RECORDED, offsets, width
from tsm_analysis.core.tsm import DIVERGED
from tsm_analysis.engines.batch import BatchLoop, prepare
from tsm_analysis.scenario import Scenario

_LAWS = {"sign": 0, "sat": 1, "tanh": 2}

# Record columns of the batch engine's layout (the signal table's RECORDED group).
_AT = {name: cols.start for name, cols in offsets(RECORDED).items()}
_WIDTH = width(RECORDED)
_P, _V, _A = _AT["p"], _AT["v"], _AT["a"]
_R, _S1, _S2, _UR, _UT = _AT["r"], _AT["S1"], _AT["S2"], _AT["u_r"], _AT["u_theta"]
_BR, _BT, _L, _GL, _GAP = _AT["beta_r"], _AT["beta_theta"], _AT["L"], _AT["grad_L"], _AT["clearance"]
_HALTED, _HALT_AT = _AT["halted"], _AT["halt_at"]


@numba.njit(cache=False)
def _disc_entry(dx: float, dy: float, sx: float, sy: float, rad: float) -> float:
    # First s in [0, 1] with |d + s step| = rad (core.contact's rule).
    A = sx * sx + sy * sy
    B = dx * sx + dy * sy
    C = dx * dx + dy * dy - rad * rad
    if C <= 0.0:
        return 0.0
    disc = B * B - A * C
    if disc < 0.0 or not A > 0.0:
        return NO_CONTACT
    root = (-B - math.sqrt(disc)) / A
    return root if 0.0 <= root <= 1.0 else NO_CONTACT


@numba.njit(cache=False)
def _sw(s: float, law: int, phi: float) -> float:
    if law == 0:
        return 0.0 if s == 0.0 else math.copysign(1.0, s)
    if law == 1:
        return min(1.0, max(-1.0, s / phi))
    return math.tanh(s / phi)


@numba.njit(cache=False)
def _kernel(
    p0,
    v0,
    tp,
    tv,
    ta,
    wq,
    wn,
    wpw,
    wlam,
    dc,
    drad,
    dlam,
    mrad,
    mlam,
    others,
    K,
    phi,
    hold,
    gtol,
    law,
    mn,
    ff,
    h,
    lim,
    steps,
):
    N, R = p0.shape[0], p0.shape[1]
    nw, nd, nm = wq.shape[2], dc.shape[2], others.shape[1]
    p = p0.copy()
    v = v0.copy()
    rec = np.empty((steps, N, R, _WIDTH))
    acc = np.empty((R, 2))
    halt = np.empty(R)
    halted = np.zeros((N, R))
    for k in range(steps):
        for i in range(N):
            for j in range(R):
                px, py, vx, vy = p[i, j, 0], p[i, j, 1], v[i, j, 0], v[i, j, 1]
                dx, dy = px - tp[k, i, j, 0], py - tp[k, i, j, 1]
                wx, wy = vx - tv[k, i, j, 0], vy - tv[k, i, j, 1]
                r = math.sqrt(dx * dx + dy * dy)
                erx, ery = (dx / r, dy / r) if r > 0.0 else (1.0, 0.0)
                etx, ety = -ery, erx
                rd = wx * erx + wy * ery
                thd = (wx * etx + wy * ety) / max(r, R_FLOOR)
                # L = |d|^2 / 2 + sum lam / V: gradient g, Hessian H, and g' = H v - t' + sum H_c c'.
                gx, gy, hxx, hxy, hyy, L = dx, dy, 1.0, 0.0, 1.0, 0.5 * (dx * dx + dy * dy)
                gdx, gdy = 0.0, 0.0
                gap = CLEARANCE_FAR
                for w in range(nw):
                    nx, ny = wn[i, j, w, 0], wn[i, j, w, 1]
                    s = (px - wq[i, j, w, 0]) * nx + (py - wq[i, j, w, 1]) * ny
                    gap = min(gap, s)
                    # |s| or s^2 selected, as the numpy path does (no power).
                    sgn = 0.0 if s == 0.0 else math.copysign(1.0, s)
                    if wpw[i, j, w] == 2.0:
                        V, dV, d2 = s * s, 2.0 * s, 2.0
                    else:
                        V, dV, d2 = abs(s), sgn, 0.0
                    gvx, gvy = dV * nx, dV * ny
                    Vf = max(V, V_FLOOR)
                    lam = wlam[i, j, w]
                    c1, c2, c3 = lam / (Vf * Vf), 2.0 * lam / (Vf * Vf * Vf), lam * d2 / (Vf * Vf)
                    L += lam / Vf
                    gx -= c1 * gvx
                    gy -= c1 * gvy
                    hxx += c2 * gvx * gvx - c3 * nx * nx
                    hxy += c2 * gvx * gvy - c3 * nx * ny
                    hyy += c2 * gvy * gvy - c3 * ny * ny
                for q in range(nd + nm):
                    if q < nd:
                        cx, cy, rad, lam = dc[i, j, q, 0], dc[i, j, q, 1], drad[i, j, q], dlam[i, j, q]
                    else:
                        o = others[j, q - nd]
                        cx, cy, rad, lam = p[i, o, 0], p[i, o, 1], mrad[i, j, q - nd], mlam[i, j, q - nd]
                    ex, ey = px - cx, py - cy
                    rho = math.sqrt(ex * ex + ey * ey)
                    rs = max(rho, V_FLOOR)
                    ux, uy = ex / rs, ey / rs
                    dist = rho - rad
                    gap = min(gap, dist)
                    Vf = max(dist, V_FLOOR)
                    c1, c2, c3 = lam / (Vf * Vf), 2.0 * lam / (Vf * Vf * Vf), lam / (Vf * Vf * rs)
                    L += lam / Vf
                    gx -= c1 * ux
                    gy -= c1 * uy
                    txx = c2 * ux * ux - c3 * (1.0 - ux * ux)
                    txy = c2 * ux * uy + c3 * ux * uy
                    tyy = c2 * uy * uy - c3 * (1.0 - uy * uy)
                    hxx += txx
                    hxy += txy
                    hyy += tyy
                    if q >= nd:
                        cvx, cvy = v[i, o, 0], v[i, o, 1]
                        gdx -= txx * cvx + txy * cvy
                        gdy -= txy * cvx + tyy * cvy
                gdx += hxx * vx + hxy * vy - tv[k, i, j, 0]
                gdy += hxy * vx + hyy * vy - tv[k, i, j, 1]
                gn = math.sqrt(gx * gx + gy * gy)
                inv = 1.0 / gn if gn > gtol[i] * r else 0.0
                lx, ly = -gx * inv, -gy * inv
                ldg = lx * gdx + ly * gdy
                ldx, ldy = -(gdx - lx * ldg) * inv, -(gdy - ly * ldg) * inv
                l_r, l_th = lx * erx + ly * ery, lx * etx + ly * ety
                brd = -(ldx * erx + ldy * ery + thd * l_th) if inv > 0.0 else 0.0
                btd = ldx * etx + ldy * ety - thd * l_r if inv > 0.0 else 0.0
                br, bt = -l_r, l_th
                rp = r**mn
                s1, s2 = rd + br * rp, thd - bt
                ur = -K[i] * _sw(s1, law, phi[i]) - brd * rp - br * mn * max(r, R_FLOOR) ** (mn - 1.0) * rd
                ut = -K[i] * _sw(s2, law, phi[i]) + btd
                fx, fy = (ta[k, i, j, 0], ta[k, i, j, 1]) if ff else (0.0, 0.0)
                # The command held over the step that gives the polar motion's end velocity.
                rd1, r1 = rd + h * ur, r + h * rd + 0.5 * h * h * ur
                sw, turn = r1 * (thd + h * ut), h * thd + 0.5 * h * h * ut
                c, sn = math.cos(turn), math.sin(turn)
                e1x, e1y = c * erx - sn * ery, sn * erx + c * ery
                ax = fx + (rd1 * e1x - sw * e1y - (rd * erx + r * thd * etx)) / h
                ay = fy + (rd1 * e1y + sw * e1x - (rd * ery + r * thd * ety)) / h
                # Held below the hold radius, or where the step passes that close to the target.
                ss = h * h * (wx * wx + wy * wy)
                tq = min(1.0, max(0.0, -(dx * wx + dy * wy) * h / ss)) if ss > 0.0 else 0.0
                qx, qy = dx + tq * h * wx, dy + tq * h * wy
                if r < hold[i] or math.sqrt(qx * qx + qy * qy) < hold[i]:
                    cc = max(abs(br), 1e-3) * max(r, hold[i]) ** (mn - 1.0)
                    hx = -cc * wx - K[i] * _sw(wx + cc * dx, law, phi[i])
                    hy = -cc * wy - K[i] * _sw(wy + cc * dy, law, phi[i])
                    ax, ay = fx + hx, fy + hy
                    ur, ut = hx * erx + hy * ery, 0.0
                diverged = not (r <= lim and math.sqrt(wx * wx + wy * wy) <= lim)
                stopped = halted[i, j] > 0.5 or diverged or not gap > 0.0
                if stopped:
                    ax, ay = 0.0, 0.0
                # Contact along the step's chord: walls, discs, and the others moving at their velocity.
                stx, sty = h * vx + 0.5 * h * h * ax, h * vy + 0.5 * h * h * ay
                hit = NO_CONTACT
                for w in range(nw):
                    nx, ny = wn[i, j, w, 0], wn[i, j, w, 1]
                    f0 = (px - wq[i, j, w, 0]) * nx + (py - wq[i, j, w, 1]) * ny
                    f1 = f0 + stx * nx + sty * ny
                    if f0 <= 0.0:
                        hit = 0.0
                    elif f1 <= 0.0:
                        hit = min(hit, f0 / (f0 - f1))
                for q in range(nd + nm):
                    if q < nd:
                        ex, ey, rad = px - dc[i, j, q, 0], py - dc[i, j, q, 1], drad[i, j, q]
                        mx, my = stx, sty
                    else:
                        o = others[j, q - nd]
                        ex, ey, rad = px - p[i, o, 0], py - p[i, o, 1], mrad[i, j, q - nd]
                        mx, my = stx - h * v[i, o, 0], sty - h * v[i, o, 1]
                    hit = min(hit, _disc_entry(ex, ey, mx, my, rad))
                halt[j] = DIVERGED if diverged else (0.0 if stopped else hit)
                acc[j, 0], acc[j, 1] = ax, ay
                out = rec[k, i, j]
                out[_P], out[_P + 1], out[_V], out[_V + 1], out[_A], out[_A + 1] = px, py, vx, vy, ax, ay
                out[_R], out[_S1], out[_S2], out[_UR], out[_UT] = r, s1, s2, ur, ut
                out[_BR], out[_BT], out[_L], out[_GL], out[_GAP] = br, bt, L, gn, gap
                out[_HALTED], out[_HALT_AT] = halted[i, j], halt[j]
            if k + 1 < steps:
                for j in range(R):
                    dpx = h * v[i, j, 0] + 0.5 * h * h * acc[j, 0]
                    dpy = h * v[i, j, 1] + 0.5 * h * h * acc[j, 1]
                    if halt[j] <= 1.0:
                        frac = max(halt[j], 0.0)
                        p[i, j, 0] += frac * dpx
                        p[i, j, 1] += frac * dpy
                        v[i, j, 0], v[i, j, 1] = 0.0, 0.0
                        halted[i, j] = 1.0
                    else:
                        p[i, j, 0] += dpx
                        p[i, j, 1] += dpy
                        v[i, j, 0] += h * acc[j, 0]
                        v[i, j, 1] += h * acc[j, 1]
    return rec


def compiled_advance(loop: BatchLoop, steps: int | None = None) -> np.ndarray:
    """Run the compiled loop on a prepared batch.

    Parameters
    ----------
    loop : BatchLoop
        From :func:`tsm_analysis.engines.batch.prepare`: paper potential, no
        ``beta`` scaling, oracle targets.
    steps : int, optional
        Grid points (default all).

    Returns
    -------
    ndarray
        ``(T, N, R, S)``, laid out as :func:`tsm_analysis.engines.batch.advance`.
    """
    return _kernel(*floor_arguments(loop, steps))


def floor_arguments(loop: BatchLoop, steps: int | None = None) -> tuple:
    """The floor kernel's arguments for a prepared batch (what :func:`compiled_advance` passes it).

    Parameters
    ----------
    loop : BatchLoop
        As for :func:`compiled_advance`.
    steps : int, optional
        Grid points (default all).

    Returns
    -------
    tuple
        The arrays and scalars of the kernel, in order.
    """
    sc = loop.scenarios[0]
    if sc.field.kind != "paper" or sc.field.b_scaling != "none" or loop.filters:
        raise ValueError("loop: the compiled floor covers the paper potential, no b scaling, oracle targets")
    n_t = len(loop.time) if steps is None else int(steps)
    ob, g = loop.obstacles, loop.gains
    N, R = loop.n_scenarios, loop.n_robots

    def col(a: object) -> np.ndarray:
        # One value per scene (the batch's gains repeat it for each robot).
        # Always a writable copy: numba compiles read-only arrays (a broadcast view) separately.
        return np.array(np.broadcast_to(np.asarray(a, dtype=float), (N, R))[:, 0], dtype=float)

    def arr(a: np.ndarray, tail: tuple[int, ...]) -> np.ndarray:
        return np.array(np.broadcast_to(a, (N, R) + tail), dtype=float)

    nw, nd, nm = ob.wall_points.shape[-2], ob.disc_centres.shape[-2], ob.n_mobile
    return (
        loop.position,
        loop.velocity,
        loop.target_position,
        loop.target_velocity,
        loop.target_acceleration,
        arr(ob.wall_points, (nw, 2)),
        arr(ob.wall_normals, (nw, 2)),
        arr(ob.wall_power, (nw,)),
        arr(ob.wall_lambda, (nw,)),
        arr(ob.disc_centres, (nd, 2)),
        arr(ob.disc_radii, (nd,)),
        arr(ob.disc_lambda, (nd,)),
        arr(ob.mobile_radii, (nm,)),
        arr(ob.mobile_lambda, (nm,)),
        np.ascontiguousarray(loop.others),
        col(g.K),
        col(g.phi),
        col(g.hold_radius),
        col(loop.field.grad_tolerance),
        _LAWS[g.switching],
        g.m / g.n,
        bool(g.feedforward),
        float(loop.h),
        float(g.divergence_limit),
        n_t,
    )


def floor_run(scenes: list[Scenario], steps: int | None = None) -> Callable[[], np.ndarray]:
    """The floor kernel on prepared scenes, compiled and packed, ready to time.

    Parameters
    ----------
    scenes : list of Scenario
        Scenes of one shape.
    steps : int, optional
        Grid points to run (default all).

    Returns
    -------
    callable
        One run of the kernel, nothing else.
    """
    arguments = floor_arguments(prepare(scenes), steps)
    compiled_advance(prepare(scenes[:1]), 2)  # compile
    return lambda: _kernel(*arguments)


def compiled_rate(scenes: list[Scenario], steps: int, repeat: int = 1) -> float:
    """Scenario-steps per CPU second of the compiled loop (compilation and packing excluded).

    Parameters
    ----------
    scenes : list of Scenario
        Scenes of one shape with at least `steps` grid points.
    steps : int
        Grid points to run.
    repeat : int
        Timed runs; the fastest counts.

    Returns
    -------
    float
        ``len(scenes) * steps / seconds``.
    """
    return len(scenes) * steps / best_cpu_seconds(floor_run(scenes, steps), repeat)


__all__ = ["compiled_advance", "compiled_rate", "floor_arguments", "floor_run"]
