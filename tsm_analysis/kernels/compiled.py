"""The closed loop's per-step arithmetic, compiled by numba: one robot's law, contact, plant and actuator.

This is the same arithmetic as the numpy reference in :mod:`tsm_analysis.core`
(:func:`~tsm_analysis.core.tsm.tsm_controller` and everything it calls,
:func:`~tsm_analysis.core.tsm.with_others_steps`,
:func:`~tsm_analysis.core.plant.halting_step` and the stages of
:mod:`tsm_analysis.core.actuator`), written per robot on scalars, in the
reference's order of operations, so that the two agree to rounding (the
transcendental functions differ: numpy evaluates ``x ** q`` and ``tanh`` on
arrays with SIMD routines, this code with the C library's; a test holds the
two within 1e-12 on random scenes of every kind). The equations, their
derivations and the paper's equation numbers are in the reference's
docstrings; comments here name the reference function each block mirrors.

Everything numba compiles lives in this one module: numba's on-disk cache
checks only the source file of the function it compiled, so a kernel split
over several files could load a stale copy of its callees.

Layouts (:mod:`tsm_analysis.kernels.law` builds them):

* a robot's float parameters, a row of :data:`PARAMETERS`;
* the run's options, an integer row of :data:`OPTIONS` (codes of
  the ``code`` of each surface's and switching law's registry entry, :data:`FIELD_CODES`);
* a robot's obstacles, one row of floats: every wall's :data:`WALL` record,
  then every disc's :data:`DISC` record, then every mobile disc's
  :data:`MOBILE` record (their counts are options);
* the other robots a robot sees, ``(nm, 6)`` per robot: :data:`MOBILE_STATE`;
* a robot's output, a row of :data:`OUTPUT`: the controller's signals in the
  signal table's order, then the super-twisting rates.
"""

from __future__ import annotations

import math
import sys

import numba
from numba.core import event

from tsm_analysis.core.contact import NO_CONTACT
from tsm_analysis.core.obstacles import CLEARANCE_FAR, V_FLOOR
from tsm_analysis.core.polar import R_FLOOR
from tsm_analysis.core.surfaces import NTSM_BETA_FLOOR
from tsm_analysis.core.tsm import CAPTURED, DIVERGED

#: Columns of a robot's float parameters.
PARAMETERS = (
    "K",
    "phi",
    "hold_radius",
    "stop_radius",
    "alpha",
    "twisting_gain",
    "beta_r",
    "grad_tolerance",
    "scaling_distance",
)
#: Entries of the run's integer options.
OPTIONS = (
    "surface",
    "law",
    "field",
    "scaling",
    "feedforward",
    "m",
    "n",
    "defer_contact",
    "switch_given",
    "nw",
    "nd",
    "nm",
)
#: A wall's record: its offset ``dot(q, n)`` (the signed distance is ``dot(p, n)`` minus it), the inward
#: normal, 1 for ``V = s^2`` (0 for ``|s|``), lambda.
WALL = ("offset", "nx", "ny", "square", "lam")
#: A stationary disc's record.
DISC = ("cx", "cy", "radius", "lam")
#: A mobile disc's record (its centre and velocity are the other robot's state).
MOBILE = ("radius", "lam")
#: What a robot knows of each other robot: position, velocity, command (the command for the contact test only).
MOBILE_STATE = ("px", "py", "vx", "vy", "ax", "ay")
#: Columns of a robot's output: the controller block's signals, then super-twisting's ``z'``.
OUTPUT = (
    "a0",
    "a1",
    "r",
    "S1",
    "S2",
    "u_r",
    "u_theta",
    "beta_r",
    "beta_theta",
    "L",
    "grad_L",
    "clearance",
    "halt_at",
    "twisting_rate0",
    "twisting_rate1",
)
#: Direction-field codes of the ``field`` option: the constant-``beta_r`` field, or steepest descent
#: on the paper's or the corrected potential.
FIELD_CODES = {"directionless": 0, "paper": 1, "corrected": 2}
#: Actuator stage codes, in :data:`tsm_analysis.core.actuator.ACTUATOR_STAGES` order.
STAGE_CODES = {"delay": 0, "lag": 1, "rate_max": 2, "u_max": 3}
SATURATION_CODES = {"norm": 0, "axis": 1}

_K, _PHI, _HOLD, _STOP, _ALPHA, _TWIST, _BETA, _GTOL, _SCALE = range(len(PARAMETERS))
_SURF, _LAW, _FIELD, _SCALING, _FF, _M, _N, _DEFER, _SWITCH, _NW, _ND, _NM = range(len(OPTIONS))
_HALT = OUTPUT.index("halt_at")
WIDTH = len(OUTPUT)

# The step's branch per surface law and switching law; each registry entry's ``code`` is one of them.
_TSM, _NTSM, _FAST, _LINEAR, _CART = 0, 1, 2, 3, 4
_SIGN, _SAT, _TANH, _SUPER = 0, 1, 2, 3

# error_model="numpy": a division by zero gives inf or NaN, as the numpy reference does, and costs no check.
# No kernel allocates (callers pass scratch arrays), so none needs numba's reference counting (_nrt=False):
# counting every array argument up and down cost a third of the step. Helpers are inlined into the law:
# a call with array arguments costs more than most helpers' arithmetic. Arrays are passed whole with a
# row index, never sliced.
_jit = numba.njit(cache=True, nogil=True, error_model="numpy", _nrt=False)
#: What a process prints (to stderr, once) when numba compiles these kernels instead of loading them.
COMPILE_NOTICE = (
    "tsm-analysis: compiling the closed-loop kernels with numba, once per installation "
    "(a minute or two; later runs load them from numba's cache)"
)


class _CompileNotice(event.Listener):
    # A compile (not a load from the cache) of a kernel of this module: say so once, it takes a while.
    said = False

    def on_start(self, ev: event.Event) -> None:
        if not _CompileNotice.said and getattr(ev.data["dispatcher"].py_func, "__module__", "") == __name__:
            _CompileNotice.said = True
            print(COMPILE_NOTICE, file=sys.stderr, flush=True)

    def on_end(self, ev: event.Event) -> None:
        pass


event.register("numba:compile", _CompileNotice())
_inline = numba.njit(cache=True, nogil=True, error_model="numpy", _nrt=False, inline="always")


# --- numpy's elementwise semantics (NaN propagates through maximum, minimum, sign, clip) ---


@_inline
def _sign(x):
    if x > 0.0:
        return 1.0
    if x < 0.0:
        return -1.0
    return x  # 0 (with its sign) or NaN, as np.sign


@_inline
def _maximum(a, b):
    if a != a or b != b:
        return a + b
    return a if a >= b else b


@_inline
def _minimum(a, b):
    if a != a or b != b:
        return a + b
    return a if a <= b else b


@_inline
def _clip(x, lo, hi):
    return _minimum(_maximum(x, lo), hi)


@_inline
def _switch(s, law, phi):
    # core.sliding.switching_function ("sign", "sat", "tanh").
    if law == _SAT:
        return _clip(s / phi, -1.0, 1.0)
    if law == _TANH:
        return math.tanh(s / phi)
    return _sign(s)


@_inline
def _twisting_switch(s, z, K, gain):
    # core.sliding.super_twisting_switch.
    return (gain * math.sqrt(abs(s)) * _sign(s) - z) / K


@_inline
def _signed_power(x, p):
    # core.surfaces.signed_power.
    return _sign(x) * abs(x) ** p


# --- obstacles (core.obstacles, core.scaling, core.contact) ---


@_inline
def _repulsion_rate(px, py, vx, vy, mob, j, obs, o, nw, nd, nm):
    # core.obstacles.repulsion_rate: R, R', grad R, (grad R)' and the clearance; each family summed
    # over its terms in order, then the families added in turn.
    value, rate, gx, gy, rx, ry = 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    gap = CLEARANCE_FAR
    families = 0
    if nw:
        fv, fr, fgx, fgy, frx, fry, fgap = 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        for w in range(nw):
            b = 5 * w
            offset, nx, ny, square, lam = obs[o, b], obs[o, b + 1], obs[o, b + 2], obs[o, b + 3], obs[o, b + 4]
            s = (px * nx + py * ny) - offset
            nv = vx * nx + vy * ny
            if square:
                V, dV = s * s, 2.0 * s
            else:
                V, dV = abs(s), _sign(s)
            rV = 1.0 / _maximum(V, V_FLOOR)
            inv = lam * rV
            inv2 = inv * rV
            coef_g = inv2 * dV
            inv2_gx = coef_g * nv
            coef_u = 2.0 * inv2_gx * dV * rV
            if square:
                coef_u = coef_u - inv2 * nv * 2.0
            if w == 0:
                fv, fr, fgx, fgy, frx, fry, fgap = inv, inv2_gx, coef_g * nx, coef_g * ny, coef_u * nx, coef_u * ny, s
            else:
                fv += inv
                fr += inv2_gx
                fgx += coef_g * nx
                fgy += coef_g * ny
                frx += coef_u * nx
                fry += coef_u * ny
                fgap = _minimum(fgap, s)
        value, rate, gx, gy, rx, ry = value + fv, rate + fr, gx + fgx, gy + fgy, rx + frx, ry + fry
        gap = fgap
        families = 1
    for family in range(2):
        n_terms = nd if family == 0 else nm
        if n_terms == 0:
            continue
        fv, fr, fgx, fgy, frx, fry, fgap = 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        for q in range(n_terms):
            if family == 0:
                b = 5 * nw + 4 * q
                cx, cy, rad, lam = obs[o, b], obs[o, b + 1], obs[o, b + 2], obs[o, b + 3]
                xx, xy = vx, vy
            else:
                b = 5 * nw + 4 * nd + 2 * q
                cx, cy, rad, lam = mob[j, q, 0], mob[j, q, 1], obs[o, b], obs[o, b + 1]
                xx, xy = vx - mob[j, q, 2], vy - mob[j, q, 3]
            dx, dy = px - cx, py - cy
            rho = math.sqrt(dx * dx + dy * dy)
            dist = rho - rad
            r_inv = 1.0 / _maximum(rho, V_FLOOR)
            ux, uy = dx * r_inv, dy * r_inv
            ux_dot = ux * xx + uy * xy
            rV = 1.0 / _maximum(dist, V_FLOOR)
            inv = lam * rV
            inv2 = inv * rV
            coef_x = inv2 * r_inv
            coef_u = ux_dot * (2.0 * inv2 * rV + coef_x)
            tv, tr, tgx, tgy = inv, inv2 * ux_dot, inv2 * ux, inv2 * uy
            trx, try_ = coef_u * ux - coef_x * xx, coef_u * uy - coef_x * xy
            if q == 0:
                fv, fr, fgx, fgy, frx, fry, fgap = tv, tr, tgx, tgy, trx, try_, dist
            else:
                fv += tv
                fr += tr
                fgx += tgx
                fgy += tgy
                frx += trx
                fry += try_
                fgap = _minimum(fgap, dist)
        value, rate, gx, gy, rx, ry = value + fv, rate + fr, gx + fgx, gy + fgy, rx + frx, ry + fry
        gap = fgap if families == 0 else _minimum(gap, fgap)
        families += 1
    return value, -rate, -gx, -gy, rx, ry, gap


@_inline
def _disc_centre(mob, j, obs, o, nw, nd, family, q):
    # Centre and radius of stationary disc q (family 0) or mobile disc q (family 1).
    if family == 0:
        b = 5 * nw + 4 * q
        return obs[o, b], obs[o, b + 1], obs[o, b + 2]
    return mob[j, q, 0], mob[j, q, 1], obs[o, 5 * nw + 4 * nd + 2 * q]


@_inline
def _nearest_clearance(px, py, mob, j, obs, o, nw, nd, nm):
    # core.obstacles.nearest_clearance (distances by sqrt, as the reference).
    gap = CLEARANCE_FAR
    first = True
    for w in range(nw):
        b = 5 * w
        s = (px * obs[o, b + 1] + py * obs[o, b + 2]) - obs[o, b]
        gap = s if first else _minimum(gap, s)
        first = False
    for family in range(2):
        for q in range(nd if family == 0 else nm):
            cx, cy, rad = _disc_centre(mob, j, obs, o, nw, nd, family, q)
            dx, dy = px - cx, py - cy
            dist = math.sqrt(dx * dx + dy * dy) - rad
            gap = dist if first else _minimum(gap, dist)
            first = False
    return gap


@_inline
def _clearance_rate(px, py, vx, vy, mob, j, obs, o, nw, nd, nm):
    # core.scaling.clearance_rate: the nearest term's distance (discs by hypot, as
    # core.obstacles.obstacle_terms) and rate; the first of equal minima, a NaN first of all.
    best, best_rate = CLEARANCE_FAR, 0.0
    first = True
    found_nan = False
    for w in range(nw):
        b = 5 * w
        nx, ny = obs[o, b + 1], obs[o, b + 2]
        s = (px * nx + py * ny) - obs[o, b]
        rate = nx * vx + ny * vy
        if not found_nan and (first or s != s or s < best):
            best, best_rate, found_nan = s, rate, s != s
        first = False
    for family in range(2):
        for q in range(nd if family == 0 else nm):
            cx, cy, rad = _disc_centre(mob, j, obs, o, nw, nd, family, q)
            dx, dy = px - cx, py - cy
            rho = math.hypot(dx, dy)
            dist = rho - rad
            rs = _maximum(rho, V_FLOOR)
            ux, uy = dx / rs, dy / rs
            rate = ux * vx + uy * vy
            if family == 1:
                rate = rate - (ux * mob[j, q, 2] + uy * mob[j, q, 3])
            if not found_nan and (first or dist != dist or dist < best):
                best, best_rate, found_nan = dist, rate, dist != dist
            first = False
    return best, best_rate


@_inline
def _disc_entry(dx, dy, sx, sy, radius):
    # core.contact._disc_entry.
    A = sx * sx + sy * sy
    B = dx * sx + dy * sy
    C = dx * dx + dy * dy - radius * radius
    if C <= 0.0:
        return 0.0
    disc = B * B - A * C
    root = (-B - math.sqrt(_maximum(disc, 0.0))) / (A if A > 0.0 else 1.0)
    if disc >= 0.0 and A > 0.0 and root >= 0.0 and root <= 1.0:
        return root
    return NO_CONTACT


@_inline
def _step_contact(px, py, sx, sy, mob, j, true_steps, h, obs, o, nw, nd, nm):
    # core.contact.step_contact; the others step by h c' (+ h^2 c'' / 2 with their commands).
    out = NO_CONTACT
    families = 0
    if nw:
        hit = NO_CONTACT
        for w in range(nw):
            b = 5 * w
            nx, ny = obs[o, b + 1], obs[o, b + 2]
            f0 = (px * nx + py * ny) - obs[o, b]
            f1 = f0 + (sx * nx + sy * ny)
            if f0 <= 0.0:
                x = 0.0
            elif f1 <= 0.0:
                x = f0 / (f0 - f1 if f0 - f1 > 0.0 else 1.0)
            else:
                x = NO_CONTACT
            hit = x if w == 0 else _minimum(hit, x)
        out = hit
        families = 1
    for family in range(2):
        n_terms = nd if family == 0 else nm
        if n_terms == 0:
            continue
        hit = NO_CONTACT
        for q in range(n_terms):
            cx, cy, rad = _disc_centre(mob, j, obs, o, nw, nd, family, q)
            rx, ry = sx, sy
            if family == 1:
                if true_steps:
                    mx = h * mob[j, q, 2] + (0.5 * h * h) * mob[j, q, 4]
                    my = h * mob[j, q, 3] + (0.5 * h * h) * mob[j, q, 5]
                else:
                    mx, my = h * mob[j, q, 2], h * mob[j, q, 3]
                rx, ry = sx - mx, sy - my
            x = _disc_entry(px - cx, py - cy, rx, ry, rad)
            hit = x if q == 0 else _minimum(hit, x)
        out = hit if families == 0 else _minimum(out, hit)
        families += 1
    return out


# --- the law (core.tsm.tsm_controller) ---


@_inline
def _direction(px, py, vx, vy, dx, dy, wx, wy, r, ex, ey, theta_dot, mob, j, obs, prm, o, opt):
    # The field's beta_r, beta_theta, their rates, L, |grad L| and the clearance (core.direction,
    # core.potential's gradient_and_rate, core.scaling.ClearanceScaling).
    field, nw, nd, nm = opt[_FIELD], opt[_NW], opt[_ND], opt[_NM]
    if field == 0:
        br, bt, brd, btd, L, gL = prm[o, _BETA], 0.0, 0.0, 0.0, 0.0, 0.0
        gap = CLEARANCE_FAR
    else:
        R, Rdot, Gx, Gy, GRx, GRy, gap = _repulsion_rate(px, py, vx, vy, mob, j, obs, o, nw, nd, nm)
        if field == 1:
            L = 0.5 * (dx * dx + dy * dy) + R
            gx, gy = dx + Gx, dy + Gy
            gdx, gdy = wx + GRx, wy + GRy
        else:
            q = 0.5 * (dx * dx + dy * dy)
            one_r = 1.0 + R
            L = q * one_r
            gx, gy = dx * one_r + q * Gx, dy * one_r + q * Gy
            dw = dx * wx + dy * wy
            gdx = one_r * wx + Rdot * dx + dw * Gx + q * GRx
            gdy = one_r * wy + Rdot * dy + dw * Gy + q * GRy
        # core.direction._steepest_descent.
        etx, ety = -ey, ex
        gL = math.sqrt(gx * gx + gy * gy)
        defined = gL > prm[o, _GTOL] * r
        inv = 1.0 / gL if defined else 0.0
        lx, ly = gx * -inv, gy * -inv
        l_gd = lx * gdx + ly * gdy
        ldx, ldy = (lx * l_gd - gdx) * inv, (ly * l_gd - gdy) * inv
        l_r = lx * ex + ly * ey
        l_th = lx * etx + ly * ety
        brd = -(ldx * ex + ldy * ey + theta_dot * l_th) if defined else 0.0
        btd = ldx * etx + ldy * ety - theta_dot * l_r if defined else 0.0
        br, bt = -l_r, l_th
    if opt[_SCALING]:
        gap, gap_dot = _clearance_rate(px, py, vx, vy, mob, j, obs, o, nw, nd, nm)
        D = prm[o, _SCALE]
        x = _clip(gap / D, 0.0, 1.0)
        sigma = x * x * (3.0 - 2.0 * x)
        sigma_dot = 6.0 * x * (1.0 - x) / D * gap_dot
        br, bt, brd, btd = sigma * br, sigma * bt, sigma_dot * br + sigma * brd, sigma_dot * bt + sigma * btd
    elif field == 0:
        gap = _nearest_clearance(px, py, mob, j, obs, o, nw, nd, nm)
    return br, bt, brd, btd, L, gL, gap


@_inline
def _robot_law(px, py, vx, vy, tpx, tpy, tvx, tvy, tax, tay, mob, j, obs, prm, o, opt, h, lim, halted, sw1, sw2, z1,
               z2, out, row):  # fmt: skip
    """One evaluation of a robot's controller into ``out[row]`` (a row of :data:`OUTPUT`).

    The arithmetic of :func:`tsm_analysis.core.tsm.tsm_controller` for one
    robot: ``mob[j]`` holds the other robots (:data:`MOBILE_STATE`, ``(nm,
    6)``), ``obs[o]`` and ``prm[o]`` the robot's obstacles and parameters;
    `sw1`, `sw2` are the switching values when ``opt[switch_given]``, `z1`,
    `z2` the super-twisting integrators. With ``opt[defer_contact]`` the
    contact test along the step is left to :func:`contact_along_true_steps`.
    """
    surface, law, feedforward = opt[_SURF], opt[_LAW], opt[_FF]
    m, n = opt[_M], opt[_N]
    K, phi = prm[o, _K], prm[o, _PHI]
    # core.polar.polar_state.
    dx, dy = px - tpx, py - tpy
    wx, wy = vx - tvx, vy - tvy
    r = math.sqrt(dx * dx + dy * dy)
    inv = 1.0 / (r if r > 0.0 else 1.0)
    ex = dx * inv if r > 0.0 else 1.0
    ey = dy * inv
    etx, ety = -ey, ex
    r_dot = wx * ex + wy * ey
    theta_dot = (wy * ex - wx * ey) / _maximum(r, R_FLOOR)
    br, bt, brd, btd, L, gL, gap = _direction(px, py, vx, vy, dx, dy, wx, wy, r, ex, ey, theta_dot, mob, j, obs, prm,
                                              o, opt)  # fmt: skip
    fx, fy = (tax, tay) if feedforward else (0.0, 0.0)
    given = opt[_SWITCH] != 0
    super_twisting = law == _SUPER
    if surface == _CART:
        # core.surfaces.cartesian_surface_control, then polar_acceleration of the relative command.
        qq = m / n
        spx, spy = _signed_power(dx, qq), _signed_power(dy, qq)
        s1 = wx + br * spx + bt * dy
        s2 = wy + br * spy - bt * dx
        if given:
            swx, swy = sw1, sw2
        elif super_twisting:
            swx, swy = _twisting_switch(s1, z1, K, prm[o, _TWIST]), _twisting_switch(s2, z2, K, prm[o, _TWIST])
        else:
            swx, swy = _switch(s1, law, phi), _switch(s2, law, phi)
        gxx = _maximum(abs(dx), R_FLOOR) ** (qq - 1.0)
        gyy = _maximum(abs(dy), R_FLOOR) ** (qq - 1.0)
        relx = -K * swx - brd * spx - br * qq * gxx * wx - btd * dy - bt * wy
        rely = -K * swy - brd * spy - br * qq * gyy * wy + btd * dx + bt * wx
        ax, ay = relx + fx, rely + fy
        u_r = relx * ex + rely * ey + r * (theta_dot * theta_dot)
        u_th = (relx * etx + rely * ety - 2.0 * r_dot * theta_dot) / _maximum(r, R_FLOOR)
    else:
        if surface == _NTSM:
            # core.surfaces.ntsm_radial_control.
            qq, g = m / n, n / m
            directed = br > NTSM_BETA_FLOOR
            beta = br if directed else 1.0
            b = beta**g
            s1 = r_dot + beta * r**qq if directed else r_dot
            sa = sw1 if given else _switch(s1, law, phi)
            equivalent = -(b / g) * _signed_power(r_dot, 2.0 - g) + (brd / beta) * r_dot
            u_r = (equivalent if directed else 0.0) - K * sa
            s2 = theta_dot - bt
            sb = sw2 if given else _switch(s2, law, phi)
            u_th = -K * sb + btd
        else:
            # core.sliding.sliding_surface and tsm_control (fast-tsm adds alpha r).
            mm, nn = (1, 1) if surface == _LINEAR else (m, n)
            rp = r if surface == _LINEAR else r ** (m / n)
            s1 = r_dot + br * rp
            s2 = theta_dot - bt
            if surface == _FAST:
                s1 = s1 + prm[o, _ALPHA] * r
            if given:
                sa, sb = sw1, sw2
            elif super_twisting:
                sa, sb = _twisting_switch(s1, z1, K, prm[o, _TWIST]), _twisting_switch(s2, z2, K, prm[o, _TWIST])
            else:
                sa, sb = _switch(s1, law, phi), _switch(s2, law, phi)
            r_safe = _maximum(r, R_FLOOR)
            u_r = -K * sa - brd * rp - br * (mm / nn) * r_safe ** ((mm - nn) / nn) * r_dot
            u_th = -K * sb + btd
            if surface == _FAST:
                u_r = u_r - prm[o, _ALPHA] * r_dot
        # core.polar.cartesian_acceleration.
        if h == 0.0:
            radial = u_r - r * (theta_dot * theta_dot)
            tangential = r * u_th + 2.0 * r_dot * theta_dot
            ax = fx + radial * ex + tangential * etx
            ay = fy + radial * ey + tangential * ety
        else:
            r_dot_h = r_dot + h * u_r
            r_h = r + h * r_dot + 0.5 * h * h * u_r
            swing = r_h * (theta_dot + h * u_th)
            turn = h * theta_dot + 0.5 * h * h * u_th
            c, s = math.cos(turn), math.sin(turn)
            e1x, e1y = c * ex - s * ey, s * ex + c * ey
            qx = r_dot_h * e1x - swing * e1y - (r_dot * ex + r * theta_dot * etx)
            qy = r_dot_h * e1y + swing * e1x - (r_dot * ey + r * theta_dot * ety)
            ax, ay = fx + qx / h, fy + qy / h
    hold = prm[o, _HOLD]
    held = r < hold
    if h != 0.0 and not held:
        # core.contact.closest_approach of the step h w to the target.
        sx, sy = h * wx, h * wy
        ss = sx * sx + sy * sy
        t = _clip(-(dx * sx + dy * sy) / (ss if ss > 0.0 else 1.0), 0.0, 1.0)
        cx, cy = dx + t * sx, dy + t * sy
        held = math.sqrt(cx * cx + cy * cy) < hold
    if held:
        # core.tsm.hold_acceleration (the reference evaluates it everywhere and keeps it here).
        exponent = 1.0 if surface == _LINEAR else m / n
        rr = _maximum(math.sqrt(dx * dx + dy * dy), hold)
        cc = _maximum(abs(br), 1e-3) * rr ** (exponent - 1.0)
        hold_law = _SIGN if super_twisting else law
        hx = -cc * wx - K * _switch(wx + cc * dx, hold_law, phi)
        hy = -cc * wy - K * _switch(wy + cc * dy, hold_law, phi)
        u_r = hx * ex + hy * ey
        u_th = 0.0
        lx = hx + (fx if feedforward else 0.0)
        ly = hy + (fy if feedforward else 0.0)
    else:
        lx, ly = ax, ay
    overflow = not math.isfinite(lx + ly + s1 + s2 + u_r + u_th + L + gL + gap)
    diverged = not (r <= lim and math.sqrt(wx * wx + wy * wy) <= lim) or overflow
    positive = gap > 0.0
    captured = r < prm[o, _STOP] and not halted and positive
    stopped = halted or diverged or not positive or captured
    if stopped:
        lx, ly = 0.0, 0.0
    if diverged:
        halt_at = DIVERGED
    elif captured:
        halt_at = CAPTURED
    elif stopped:
        halt_at = 0.0
    elif h == 0.0:
        halt_at = NO_CONTACT
    elif opt[_DEFER]:
        halt_at = NO_CONTACT
    else:
        stx = h * vx + (0.5 * h * h) * lx
        sty = h * vy + (0.5 * h * h) * ly
        halt_at = _step_contact(px, py, stx, sty, mob, j, False, h, obs, o, opt[_NW], opt[_ND], opt[_NM])
    if overflow:
        r, s1, s2, u_r, u_th, br, bt, L, gL, gap = 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, CLEARANCE_FAR
    out[row, 0], out[row, 1], out[row, 2], out[row, 3], out[row, 4] = lx, ly, r, s1, s2
    out[row, 5], out[row, 6], out[row, 7], out[row, 8], out[row, 9] = u_r, u_th, br, bt, L
    out[row, 10], out[row, 11], out[row, 12] = gL, gap, halt_at
    if super_twisting and not (held or stopped):
        out[row, 13], out[row, 14] = -K * _sign(s1), -K * _sign(s2)
    else:
        out[row, 13], out[row, 14] = 0.0, 0.0


@_inline
def _contact_along_true_steps(px, py, vx, vy, mob, j, h, obs, o, opt, out, row):
    """Redo ``out[row]``'s contact test along the others' true steps (:func:`~tsm_analysis.core.tsm.with_others_steps`).

    ``mob[j]`` holds the other robots with their commands; a robot already
    stopping (``halt_at <= 0``) keeps its verdict.
    """
    if h == 0.0 or opt[_NM] == 0 or out[row, _HALT] <= 0.0:
        return
    stx = h * vx + (0.5 * h * h) * out[row, 0]
    sty = h * vy + (0.5 * h * h) * out[row, 1]
    out[row, _HALT] = _step_contact(px, py, stx, sty, mob, j, True, h, obs, o, opt[_NW], opt[_ND], opt[_NM])


@_jit
def robot_law(px, py, vx, vy, tpx, tpy, tvx, tvy, tax, tay, mob, j, obs, prm, o, opt, h, lim, halted, sw1, sw2, z1,
              z2, out, row):  # fmt: skip
    """``_robot_law`` as a call of its own, compiled once for every entry point.

    Inlining it into :func:`advance_steps` too would save the call (about a
    twentieth of a batch step) at the price of compiling the law twice.
    """
    _robot_law(px, py, vx, vy, tpx, tpy, tvx, tvy, tax, tay, mob, j, obs, prm, o, opt, h, lim, halted, sw1, sw2, z1,
               z2, out, row)  # fmt: skip


@_jit
def contact_along_true_steps(px, py, vx, vy, mob, j, h, obs, o, opt, out, row):
    """``_contact_along_true_steps`` as a call of its own."""
    _contact_along_true_steps(px, py, vx, vy, mob, j, h, obs, o, opt, out, row)


@_jit
def law_rows(P, V, TP, TV, TA, MOB, obs, prm, opt, h, lim, halted, SW, Z, true_steps, out):
    """:func:`robot_law` on ``M`` rows (then, with `true_steps`, the contact test along the others' true steps).

    Row ``m`` uses obstacle and parameter row ``m % Mo`` (``Mo`` their leading
    length): a stack of ``T`` evaluations of ``R`` robots passes the ``R``
    robots' rows once. `MOB` is ``(M, nm, 6)``; `SW` and `Z` are ``(M, 2)``
    (or empty when not used).
    """
    M, Mo = P.shape[0], obs.shape[0]
    for i in range(M):
        o = i % Mo
        sw1 = SW[i, 0] if SW.shape[0] else 0.0
        sw2 = SW[i, 1] if SW.shape[0] else 0.0
        z1 = Z[i, 0] if Z.shape[0] else 0.0
        z2 = Z[i, 1] if Z.shape[0] else 0.0
        robot_law(P[i, 0], P[i, 1], V[i, 0], V[i, 1], TP[i, 0], TP[i, 1], TV[i, 0], TV[i, 1], TA[i, 0], TA[i, 1], MOB,
                  i, obs, prm, o, opt, h, lim, halted[i], sw1, sw2, z1, z2, out, i)  # fmt: skip
        if true_steps:
            contact_along_true_steps(P[i, 0], P[i, 1], V[i, 0], V[i, 1], MOB, i, h, obs, o, opt, out, i)


@_jit
def block_law(u, z, mob, obs, prm, opt, h, lim, out):
    """The controller block's output from its input vector `u` (``blocks.controller.controller_inputs`` order).

    ``u``: own ``p, v, halted``, the target's ``p, v, a``, then each other
    robot's ``p, v, a`` (copied into `mob`, a ``(1, nm, 6)`` scratch array);
    `z` the super-twisting integrators (empty for the static laws); `out` a
    ``(1, len(OUTPUT))`` row. The contact test is along the others' true steps.
    """
    nm = opt[_NM]
    for k in range(nm):
        for c in range(6):
            mob[0, k, c] = u[11 + 6 * k + c]
    z1 = z[0] if z.shape[0] else 0.0
    z2 = z[1] if z.shape[0] else 0.0
    robot_law(u[0], u[1], u[2], u[3], u[5], u[6], u[7], u[8], u[9], u[10], mob, 0, obs, prm, 0, opt, h, lim,
              u[4] > 0.5, 0.0, 0.0, z1, z2, out, 0)  # fmt: skip
    contact_along_true_steps(u[0], u[1], u[2], u[3], mob, 0, h, obs, 0, opt, out, 0)


# --- plant and actuator stages (core.plant, core.actuator) ---


@_inline
def _actuate(i, j, ux, uy, stages, act, ring, delay_at, delay_len):
    # The applied acceleration of robot j in scene i through its stages (core.actuator), updating their states.
    # act[i, j]: lag state (2), lag factor, rate-limit state (2), rate_max h, u_max, saturation (1: per axis).
    for k in range(stages.shape[1]):
        stage = stages[j, k]
        if stage < 0:
            break
        if stage == 0:
            at = delay_at[i, j]
            yx, yy = ring[i, j, at, 0], ring[i, j, at, 1]
            ring[i, j, at, 0], ring[i, j, at, 1] = ux, uy
            delay_at[i, j] = (at + 1) % delay_len[j]
        elif stage == 1:
            yx, yy = act[i, j, 0], act[i, j, 1]
            f = act[i, j, 2]
            act[i, j, 0] = f * yx + (1.0 - f) * ux
            act[i, j, 1] = f * yy + (1.0 - f) * uy
        elif stage == 2:
            qx, qy = act[i, j, 3], act[i, j, 4]
            step = act[i, j, 5]
            ddx, ddy = ux - qx, uy - qy
            size = math.hypot(ddx, ddy)
            if size <= step:
                yx, yy = ux, uy
            else:
                scale = step / _maximum(size, step)
                yx, yy = qx + ddx * scale, qy + ddy * scale
            act[i, j, 3], act[i, j, 4] = yx, yy
        else:
            bound = act[i, j, 6]
            if act[i, j, 7]:
                yx, yy = _clip(ux, -bound, bound), _clip(uy, -bound, bound)
            else:
                scale = bound / _maximum(math.hypot(ux, uy), bound)
                yx, yy = ux * scale, uy * scale
        ux, uy = yx, yy
    return ux, uy


#: A robot's actuator row in :func:`advance_steps`: the lag's state and factor, the rate limit's state and
#: step ``rate_max h``, the bound ``u_max``, and 1 for a per-axis saturation (0: of the norm).
ACTUATOR = ("lag_x", "lag_y", "lag_factor", "rate_x", "rate_y", "rate_step", "u_max", "per_axis")


@_jit
def advance_steps(k0, k1, n_t, p, v, halted, twist, TP, TV, TA, t0, others, obs, prm, opt, h, lim, disturbance,
                  stages, act, ring, delay_at, delay_len, mob, rows, rec):  # fmt: skip
    """Steps ``k0 <= k < k1`` of ``N`` closed loops of ``R`` robots.

    The batch engine's :func:`~tsm_analysis.engines.batch.advance` calls it.

    At grid point ``k`` the controllers see the state and the targets
    ``TP[k - t0]`` (the true motion, or a filter's estimate of one step); the
    record ``rec[k]`` gets ``p, v, halted`` and the controller's signals (the
    signal table's ``RECORDED`` columns); before the last grid point
    ``n_t - 1`` the commands go through each robot's actuator stages (codes
    `stages`, states and parameters `act` of :data:`ACTUATOR`, the delay
    lines `ring`), the disturbance ``disturbance[k]`` (empty: none) is added
    and the plant takes :func:`~tsm_analysis.core.plant.halting_step`. `p`,
    `v`, `halted`, `twist` and the actuator states are updated in place;
    `mob` ``(R, nm, 6)`` and `rows` ``(R, len(OUTPUT))`` are scratch.
    """
    N, R = p.shape[0], p.shape[1]
    nm = others.shape[1]
    super_twisting = opt[_LAW] == _SUPER
    disturbed = disturbance.shape[0] > 0
    for k in range(k0, k1):
        kt = k - t0
        for i in range(N):
            for j in range(R):
                for q in range(nm):
                    other = others[j, q]
                    mob[j, q, 0], mob[j, q, 1] = p[i, other, 0], p[i, other, 1]
                    mob[j, q, 2], mob[j, q, 3] = v[i, other, 0], v[i, other, 1]
                robot_law(p[i, j, 0], p[i, j, 1], v[i, j, 0], v[i, j, 1], TP[kt, i, j, 0], TP[kt, i, j, 1],
                          TV[kt, i, j, 0], TV[kt, i, j, 1], TA[kt, i, j, 0], TA[kt, i, j, 1], mob, j, obs, prm,
                          i * R + j, opt, h, lim, halted[i, j], 0.0, 0.0, twist[i, j, 0], twist[i, j, 1], rows,
                          j)  # fmt: skip
            if opt[_DEFER]:
                for j in range(R):
                    for q in range(nm):
                        other = others[j, q]
                        mob[j, q, 4], mob[j, q, 5] = rows[other, 0], rows[other, 1]
                    _contact_along_true_steps(p[i, j, 0], p[i, j, 1], v[i, j, 0], v[i, j, 1], mob, j, h, obs,
                                             i * R + j, opt, rows, j)  # fmt: skip
            for j in range(R):
                rec[k, i, j, 0], rec[k, i, j, 1] = p[i, j, 0], p[i, j, 1]
                rec[k, i, j, 2], rec[k, i, j, 3] = v[i, j, 0], v[i, j, 1]
                rec[k, i, j, 4] = 1.0 if halted[i, j] else 0.0
                for c in range(WIDTH - 2):
                    rec[k, i, j, 5 + c] = rows[j, c]
            if k + 1 >= n_t:
                continue
            for j in range(R):
                ax, ay = _actuate(i, j, rows[j, 0], rows[j, 1], stages, act, ring, delay_at, delay_len)
                if disturbed:
                    ax, ay = ax + disturbance[k, i, j, 0], ay + disturbance[k, i, j, 1]
                # core.plant.halting_step.
                x0, y0, vx, vy = p[i, j, 0], p[i, j, 1], v[i, j, 0], v[i, j, 1]
                x1 = x0 + h * vx + 0.5 * h * h * ax
                y1 = y0 + h * vy + 0.5 * h * h * ay
                halt_at = rows[j, _HALT]
                if halt_at <= 1.0:
                    s = _maximum(halt_at, 0.0)
                    p[i, j, 0], p[i, j, 1] = x0 + s * (x1 - x0), y0 + s * (y1 - y0)
                    v[i, j, 0], v[i, j, 1] = 0.0, 0.0
                    halted[i, j] = True
                else:
                    p[i, j, 0], p[i, j, 1] = x1, y1
                    v[i, j, 0], v[i, j, 1] = vx + h * ax, vy + h * ay
                if super_twisting:
                    twist[i, j, 0] = twist[i, j, 0] + h * rows[j, 13]
                    twist[i, j, 1] = twist[i, j, 1] + h * rows[j, 14]


# --- the ideal engine's right-hand side (engines.ideal.IdealLoop.evaluate) ---


@_jit
def ideal_rows(P, V, TP, TV, TA, MOB, obs, prm, opt, h, lim, halted, SW, sliding, riding, any_sliding, tau, out,
               sigma):  # fmt: skip
    """The ideal engine's controller on ``M`` rows: the law with the given switching values, then Filippov's.

    :func:`robot_law` with ``sw`` from `SW` (a reaching component's sign, 0
    for a sliding one); where `any_sliding` (some component of the scene
    slides), each sliding component's equivalent value ``sigma_j`` (written
    to `sigma`, ``(M, 2)``) keeps ``S_j' = -S_j / tau``: the realised
    ``(r'', theta'')`` minus the commanded ``(u_r, u_theta)``, over ``K``, plus
    the restoring ``S_j / (K tau)``; the command then carries ``-K sigma``
    (``-K sigma_1 e_r - K sigma_2 r e_theta``). A riding robot (`riding`)
    moves with its target. `sliding` is ``(M, 2)``, `riding` ``(M,)``.
    """
    M, Mo = P.shape[0], obs.shape[0]
    for i in range(M):
        o = i % Mo
        px, py, vx, vy = P[i, 0], P[i, 1], V[i, 0], V[i, 1]
        tpx, tpy, tvx, tvy, tax, tay = TP[i, 0], TP[i, 1], TV[i, 0], TV[i, 1], TA[i, 0], TA[i, 1]
        robot_law(px, py, vx, vy, tpx, tpy, tvx, tvy, tax, tay, MOB, i, obs, prm, o, opt, h, lim, halted[i], SW[i, 0],
                  SW[i, 1], 0.0, 0.0, out, i)  # fmt: skip
        sigma[i, 0], sigma[i, 1] = 0.0, 0.0
        if any_sliding:
            K = prm[o, _K]
            # core.polar.polar_state and polar_acceleration of the command.
            dx, dy = px - tpx, py - tpy
            wx, wy = vx - tvx, vy - tvy
            r = math.sqrt(dx * dx + dy * dy)
            inv = 1.0 / (r if r > 0.0 else 1.0)
            ex = dx * inv if r > 0.0 else 1.0
            ey = dy * inv
            etx, ety = -ey, ex
            r_dot = wx * ex + wy * ey
            theta_dot = (wy * ex - wx * ey) / _maximum(r, R_FLOOR)
            relx, rely = out[i, 0] - tax, out[i, 1] - tay
            rdd = relx * ex + rely * ey + r * (theta_dot * theta_dot)
            tdd = (relx * etx + rely * ety - 2.0 * r_dot * theta_dot) / _maximum(r, R_FLOOR)
            on = not halted[i]
            s1 = (rdd - out[i, 5]) / K + out[i, 3] / (K * tau) if on and sliding[i, 0] else 0.0
            s2 = (tdd - out[i, 6]) / K + out[i, 4] / (K * tau) if on and sliding[i, 1] else 0.0
            dur, dut = -K * s1, -K * s2
            if halted[i]:
                out[i, 0], out[i, 1] = 0.0, 0.0
            else:
                out[i, 0] = out[i, 0] + (dur * ex + r * dut * etx)
                out[i, 1] = out[i, 1] + (dur * ey + r * dut * ety)
            out[i, 5], out[i, 6] = out[i, 5] + dur, out[i, 6] + dut
            sigma[i, 0], sigma[i, 1] = s1, s2
        if riding[i]:
            out[i, 0], out[i, 1] = tax, tay


# --- results (engines.batch.iter_results) ---


@_jit
def gather_scenes(src, i0, out):
    """``out[b, j, c, t] = src[t, i0 + b, j, c]``: a block of scenes' records, time last.

    The batch records time first, ``(T, N, R, C)``; a result wants each
    signal's samples together. Copying a block of ``B`` scenes at once,
    time outermost, reads the record in order and keeps the ``B R C``
    destination rows in cache (numpy's transposing copy of one scene strides
    across the whole record instead).
    """
    T, B, R, C = src.shape[0], out.shape[0], out.shape[1], out.shape[2]
    for t in range(T):
        for b in range(B):
            for j in range(R):
                for c in range(C):
                    out[b, j, c, t] = src[t, i0 + b, j, c]
