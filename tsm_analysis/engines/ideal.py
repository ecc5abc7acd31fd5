"""The ideal engine: the continuous-time system the paper reasons about, with exact sliding.

``simulation.mode = "ideal"`` integrates the closed loop with scipy's
``solve_ivp`` (``simulation.solver``, ``simulation.rtol``, ``simulation.atol``)
and the discontinuous ``sign`` law of eq. 4 as written. Each sliding
component ``S_j`` of each robot is in one of two modes:

reaching
    ``sw(S_j)`` is the sign of ``S_j`` at the start of the segment, so the
    right-hand side is smooth; an event at ``S_j = 0`` ends the segment.
sliding
    ``sw(S_j)`` is the *equivalent* value ``sigma_j`` that keeps
    ``S_j' = 0`` (the Filippov solution on the surface). Every term of
    ``S_j'`` but ``-K sigma_j`` is what the realised relative acceleration
    adds to the command (``delta_j``, 0 when the target's acceleration is fed
    forward), so ``sigma_j = delta_j / K``; the component slides while
    ``|sigma_j| <= 1`` (a restoring ``S_j / (K tau)``, :data:`SLIDING_TIME`,
    takes back the integrator's drift). An event at ``|sigma_j| = 1`` returns it to
    reaching with ``sw = sgn(sigma_j)``, the side the gain saturates on (a
    component that reaches its surface where ``|sigma_j| > 1`` crosses it and
    reaches on with that sign), and so does an event that makes the betas jump
    (a robot trapped, a target's corner) if it leaves ``|S_j|`` above
    :data:`SLIDING_TOLERANCE`; the result records each exit.

Further events end a segment at the hold radius (the robot then rides its
target at the offset it reached, where the polar frame would be singular),
at contact (the robot halts where it touched, an obstacle to the others), at
divergence, and where a robot enters the critical-point region of its
potential (the field is discontinuous at the region's edge, which a sampled
loop chatters across: the ideal robot is held there, ``trapped``, for the
rest of the run, relative to its target); waypoint
times split the integration too. Every
evaluation is :func:`tsm_analysis.core.tsm.tsm_controller` on the robots
stacked as in the batch engine; the only code here is the mode logic and
the event functions. The dense output is resampled on the time grid, so
results, plots and claims read as for the other engines; the reaching,
convergence and collision times are the located event times themselves.

:func:`run_ideal` returns the times the events located, per robot, in a :class:`Log`.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp

from tsm_analysis.core.contact import NO_CONTACT
from tsm_analysis.core.polar import polar_acceleration, polar_state
from tsm_analysis.core.signals import robot_signal_labels
from tsm_analysis.core.sliding import SWITCHING
from tsm_analysis.core.targets import WaypointTarget
from tsm_analysis.core.tsm import CAPTURED, ControlInput, ControlOutput, tsm_controller
from tsm_analysis.engines.stacking import stack_obstacles, stacked_field, stacked_gains
from tsm_analysis.kernels import output_of, pack_law
from tsm_analysis.kernels.compiled import MOBILE_STATE, PARAMETERS, WIDTH, ideal_rows
from tsm_analysis.results import SimulationResult
from tsm_analysis.scenario import Scenario
from tsm_analysis.scenario.plan import build_plan, check_memory, time_grid

#: How far from 0 a sliding component may be when an event restarts the
#: integration before it counts as knocked off its surface.
SLIDING_TOLERANCE = 1e-8
#: Time constant of the restoring term that keeps a sliding component on its
#: surface against the integrator's drift (S' = -S / tau for the drift alone).
SLIDING_TIME = 1e-2
#: Latching events (contact, riding, divergence, the critical-point region)
#: that cross within this many seconds of the event that ended a segment
#: count as simultaneous with it: the solver reports one root per step, and
#: one event's discontinuity can hide another's crossing by a few ulps.
EVENT_WINDOW = 1e-10
#: Segments (event restarts) beyond which a run is stopped as Zeno-like.
MAX_SEGMENTS = 20_000

REACHING, SLIDING = 0, 1
#: Index of ``halt_at`` in ControlOutput: the recorded diagnostics sit between the command and it.
HALT_FIELD = ControlOutput._fields.index("halt_at")


@dataclass
class Modes:
    """The discrete state of the ideal loop between two events.

    Attributes
    ----------
    surface : ndarray
        ``(R, 2)``: ``REACHING`` (0) or ``SLIDING`` (1) per component.
    sign : ndarray
        ``(R, 2)``: the sign used while reaching.
    riding, halted : ndarray of bool
        ``(R,)``: riding its target below the hold radius; stopped.
    diverged : ndarray of bool
        ``(R,)``: stopped because it diverged.
    captured : ndarray of bool
        ``(R,)``: stopped at its target (``controller.after_capture = "stop"``).
    trapped : ndarray of bool
        ``(R,)``: entered the critical-point region of its potential and is
        held there (the region's edge is a discontinuity of the field).
    """

    surface: np.ndarray
    sign: np.ndarray
    riding: np.ndarray
    halted: np.ndarray
    diverged: np.ndarray
    trapped: np.ndarray
    captured: np.ndarray

    def copy(self) -> Modes:
        """A copy.

        Returns
        -------
        Modes
            Independent arrays.
        """
        arrays = (self.surface, self.sign, self.riding, self.halted, self.diverged, self.trapped, self.captured)
        return Modes(*(a.copy() for a in arrays))


@dataclass
class Log:
    """What the events located, per robot (times in seconds)."""

    reached: list[list[float | None]]
    exits: list[list[float]]
    captures: list[list[tuple[float, bool]]]
    collision: list[float | None]
    diverged: list[float | None]
    riding: list[float | None]
    stopped: list[float | None] = field(default_factory=list)
    trapped: list[float | None] = field(default_factory=list)
    equivalent_exits: int = 0
    segments: list = field(default_factory=list)


class IdealLoop:
    """The stacked closed loop of one scene in continuous time.

    Parameters
    ----------
    scenario : Scenario
        An ideal-mode scene.
    """

    def __init__(self, scenario: Scenario) -> None:
        self.scenario = scenario
        plan = build_plan(scenario)
        self.plan = plan
        self.R = len(plan.robots)
        self.obstacles = stack_obstacles([plan])
        self.field = stacked_field([plan], self.obstacles)
        # The polar law down to the riding radius: the Cartesian hold law of the
        # sampled loop is not needed, so its radius sits below the riding event.
        self.riding_radius = scenario.hold_radius
        gains = stacked_gains([plan])
        self.gains = dataclasses.replace(gains, hold_radius=np.asarray(gains.hold_radius) / 2)
        self.others = np.array([rob.others for rob in plan.robots], dtype=int).reshape(self.R, self.R - 1)
        # A law without a boundary layer slides exactly here (the sign law: super-twisting is sampled only).
        self.sign_law = not SWITCHING[scenario.controller.switching].boundary_layer
        inner = getattr(self.field, "field", self.field)
        self.descent = inner if hasattr(inner, "grad_tolerance") else None
        self.base_tolerance = None if self.descent is None else np.asarray(self.descent.grad_tolerance).copy()
        self.law = pack_law(self.field, self.obstacles, self.gains, switch_given=self.sign_law)
        self._modes_key: bytes | None = None
        self._modes_value: tuple = ()
        self._cache: tuple | None = None
        self.offset = np.zeros((self.R, 2))
        #: The breakpoint that ends the segment being integrated: the targets are read as their left limit there.
        self.until: float | None = None

    def _target_time(self, t: float) -> float:
        # As targets(): the segment ending at a breakpoint sees the leg before it.
        return t if self.until is None else min(t, math.nextafter(self.until, -math.inf))

    def targets(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Every target's motion at times `t`.

        Parameters
        ----------
        t : ndarray
            ``(T,)`` times.

        Returns
        -------
        position, velocity, acceleration : ndarray
            ``(T, R, 2)`` each.
        """
        if self.until is not None:
            # A waypoint's velocity jumps at the breakpoint: the segment ending there sees the leg before it.
            t = np.minimum(t, np.nextafter(self.until, -np.inf))
        states = [rob.target(t) for rob in self.plan.robots]
        return tuple(np.stack([st[k] for st in states], axis=1) for k in range(3))

    def _mode_arrays(self, modes: Modes) -> tuple:
        # What the kernel takes of the discrete state, per robot; one entry cached by value.
        key = b"".join(a.tobytes() for a in (modes.surface, modes.sign, modes.riding, modes.halted, modes.trapped))
        if self._modes_key != key:
            prm = self.law.parameters
            if self.descent is not None and modes.trapped.any():
                # A trapped robot's critical-point test always holds: beta = 0, held still.
                prm = prm.copy()
                prm[modes.trapped, PARAMETERS.index("grad_tolerance")] = np.inf
            sliding = modes.surface == SLIDING
            sw = np.where(sliding, 0.0, modes.sign) if self.sign_law else np.zeros((self.R, 2))
            any_sliding = bool(self.sign_law and sliding.any())
            self._modes_key = key
            self._modes_value = (prm, modes.halted.copy(), sw, sliding, modes.riding.copy(), any_sliding)
        return self._modes_value

    def _kernel(self, P, V, TP, TV, TA, modes: Modes) -> tuple[np.ndarray, np.ndarray]:
        # ideal_rows on M = T R rows (robot-major within each time), the modes repeated over T.
        M, R = P.shape[0], self.R
        T = M // R
        prm, halted, sw, sliding, riding, any_sliding = self._mode_arrays(modes)
        mobile = np.zeros((T, R, R - 1, len(MOBILE_STATE)))
        mobile[..., 0:2] = np.take(P.reshape(T, R, 2), self.others, axis=1)
        mobile[..., 2:4] = np.take(V.reshape(T, R, 2), self.others, axis=1)
        if T > 1:
            halted, riding = np.tile(halted, T), np.tile(riding, T)
            sw, sliding = np.tile(sw, (T, 1)), np.tile(sliding, (T, 1))
        out, sigma = np.empty((M, WIDTH)), np.empty((M, 2))
        law = self.law
        ideal_rows(P, V, TP, TV, TA, mobile.reshape(M, R - 1, len(MOBILE_STATE)), law.obstacles, prm, law.options,
                   law.h, law.divergence_limit, halted, sw, sliding, riding, any_sliding, SLIDING_TIME, out,
                   sigma)  # fmt: skip
        return out, sigma

    def evaluate(self, t: np.ndarray, y: np.ndarray, modes: Modes) -> dict:
        """The controller and the applied acceleration at states `y` (``(T, 4R)``) and times `t`.

        The compiled kernel :func:`~tsm_analysis.kernels.compiled.ideal_rows`
        (the arithmetic of :meth:`reference_evaluate`).

        Parameters
        ----------
        t : ndarray
            ``(T,)``.
        y : ndarray
            ``(T, 4R)``: every robot's position, then every robot's velocity.
        modes : Modes
            The discrete state.

        Returns
        -------
        dict
            ``out`` (ControlOutput with the applied command and controls),
            ``accel`` ``(T, R, 2)``, ``sigma`` ``(T, R, 2)`` (equivalent
            switching values), ``targets``, ``p`` and ``v``.
        """
        R = self.R
        p = y[:, : 2 * R].reshape(-1, R, 2)
        v = y[:, 2 * R :].reshape(-1, R, 2)
        T = p.shape[0]
        if T == 1:
            # One time (the right-hand side, the events): the targets in floats, no broadcasting.
            motion = np.array([rob.target.at(self._target_time(float(t[0]))) for rob in self.plan.robots])
            tp, tv, ta = (np.ascontiguousarray(motion[None, :, k : k + 2]) for k in (0, 2, 4))
        else:
            tp, tv, ta = self.targets(t)
        # Writable contiguous rows (numba compiles a kernel again for read-only arrays).
        flat = [np.array(x.reshape(T * R, 2)) for x in (p, v, tp, tv, ta)]
        out, sigma = self._kernel(*flat, modes)
        control = output_of(out, (T, R), False)
        targets = (tp, tv, ta)
        return {"out": control, "accel": control.acceleration, "sigma": sigma.reshape(T, R, 2), "targets": targets,
                "p": p, "v": v}  # fmt: skip

    def reference_evaluate(self, t: np.ndarray, y: np.ndarray, modes: Modes) -> dict:
        """:meth:`evaluate` in numpy (:func:`~tsm_analysis.core.tsm.tsm_controller`): the reference it is held to.

        Parameters
        ----------
        t : ndarray
            ``(T,)``.
        y : ndarray
            ``(T, 4R)``: every robot's position, then every robot's velocity.
        modes : Modes
            The discrete state.

        Returns
        -------
        dict
            ``out`` (ControlOutput with the applied command and controls),
            ``accel`` ``(T, R, 2)``, ``sigma`` ``(T, R, 2)`` (equivalent
            switching values), ``targets`` and ``polar``.
        """
        R = self.R
        p = y[:, : 2 * R].reshape(-1, R, 2)
        v = y[:, 2 * R :].reshape(-1, R, 2)
        tp, tv, ta = self.targets(t)
        centres, cvel = np.take(p, self.others, axis=1), np.take(v, self.others, axis=1)
        switch = None
        if self.sign_law:
            sw = np.where(modes.surface == SLIDING, 0.0, modes.sign)
            switch = (np.broadcast_to(sw[:, 0], p.shape[:-1]), np.broadcast_to(sw[:, 1], p.shape[:-1]))
        halted = np.broadcast_to(modes.halted, p.shape[:-1])
        if self.descent is not None:
            # A trapped robot's critical-point test always holds: beta = 0, held still.
            self.descent.grad_tolerance = np.where(modes.trapped, np.inf, self.base_tolerance)
        seen = ControlInput(p, v, tp, tv, ta, centres, cvel)
        out = tsm_controller(seen, self.field, self.obstacles, self.gains, halted=halted, switch=switch)
        accel = out.acceleration
        sigma = np.zeros(p.shape)
        if self.sign_law and np.any(modes.surface == SLIDING):
            polar = polar_state(p, v, tp, tv)
            # delta: what the realised relative acceleration adds to the commanded (u_r, u_theta).
            rdd, tdd = polar_acceleration(accel, polar, ta)
            K = np.asarray(self.gains.K, dtype=float)
            # The equivalent value, plus a restoring S / (K tau) against the integrator's drift.
            drift = np.stack([out.S1, out.S2], axis=-1) / (K[..., None] * SLIDING_TIME)
            sigma = np.stack([(rdd - out.u_r) / K, (tdd - out.u_theta) / K], axis=-1) + drift
            sliding = (modes.surface == SLIDING) & ~modes.halted[:, None]
            sigma = np.where(sliding, sigma, 0.0)
            # The command with sw = sigma: -K sigma_1 e_r - K sigma_2 r e_theta (the continuous map).
            dur, dut = -K * sigma[..., 0], -K * sigma[..., 1]
            corr = dur[..., None] * polar.e_r + (polar.r * dut)[..., None] * polar.e_theta
            accel = np.where(halted[..., None], 0.0, accel + corr)
            out = out._replace(acceleration=accel, u_r=out.u_r + dur, u_theta=out.u_theta + dut)
        riding = np.broadcast_to(modes.riding[:, None], accel.shape)
        accel = np.where(riding, ta, accel)
        out = out._replace(acceleration=accel)
        return {"out": out, "accel": accel, "sigma": sigma, "targets": (tp, tv, ta), "p": p, "v": v}

    def at(self, t: float, y: np.ndarray, modes: Modes) -> dict:
        """:meth:`evaluate` at one state, memoised for the event functions.

        Parameters
        ----------
        t : float
            Time.
        y : ndarray
            ``(4R,)`` state.
        modes : Modes
            The discrete state.

        Returns
        -------
        dict
            As :meth:`evaluate`, with the leading axis of length 1.
        """
        key = (t, y.tobytes(), id(modes))
        if self._cache is None or self._cache[0] != key:
            self._cache = (key, self.evaluate(np.array([t]), y[None, :], modes))
        return self._cache[1]

    def rhs(self, t: float, y: np.ndarray, modes: Modes) -> np.ndarray:
        """``(p', v') = (v, a)``, halted robots still.

        Parameters
        ----------
        t : float
            Time.
        y : ndarray
            ``(4R,)`` state.
        modes : Modes
            The discrete state.

        Returns
        -------
        ndarray
            ``(4R,)``.
        """
        ev = self.at(t, y, modes)
        v, a = ev["v"][0], ev["accel"][0]
        if modes.halted.any():
            v = np.where(modes.halted[:, None], 0.0, v)
            a = np.where(modes.halted[:, None], 0.0, a)
        return np.concatenate([v.reshape(-1), a.reshape(-1)])


def _events(loop: IdealLoop, modes: Modes, sim) -> tuple[list, list]:
    # Event functions of one segment and what each means.
    R, events, kinds = loop.R, [], []
    hold = loop.riding_radius

    def add(fn, terminal: bool, direction: float, kind: tuple) -> None:
        fn.terminal, fn.direction = terminal, direction
        events.append(fn)
        kinds.append(kind)

    for i in range(R):
        if modes.halted[i]:
            continue
        # With after_capture = "stop" the entry into the capture disc stops the robot.
        stops = loop.scenario.controller.after_capture == "stop"
        add(
            lambda t, y, i=i: loop.at(t, y, modes)["out"].r[0, i] - sim.capture_radius,
            stops,
            -1.0 if stops else 0.0,
            ("capture", i),
        )
        add(lambda t, y, i=i: loop.at(t, y, modes)["out"].clearance[0, i], True, -1.0, ("contact", i))
        add(
            lambda t, y, i=i: (
                max(
                    loop.at(t, y, modes)["out"].r[0, i],
                    float(np.hypot(*(loop.at(t, y, modes)["v"][0, i] - loop.at(t, y, modes)["targets"][1][0, i]))),
                )
                - sim.divergence_limit
            ),
            True,
            1.0,
            ("diverge", i),
        )
        if modes.riding[i]:
            continue
        add(lambda t, y, i=i: loop.at(t, y, modes)["out"].r[0, i] - hold, True, -1.0, ("ride", i))
        if loop.descent is not None and not modes.trapped[i]:
            tol = loop.scenario.field.grad_tolerance
            add(
                lambda t, y, i=i, tol=tol: (
                    loop.at(t, y, modes)["out"].grad_L[0, i] - tol * loop.at(t, y, modes)["out"].r[0, i]
                ),
                True,
                -1.0,
                ("critical", i),
            )
        if not loop.sign_law:
            continue
        for j, name in enumerate(("S1", "S2")):
            if modes.surface[i, j] == REACHING:
                # S reaches 0 from the side of its sign: a crossing the other way is the noise of an exit.
                add(
                    lambda t, y, i=i, name=name: getattr(loop.at(t, y, modes)["out"], name)[0, i],
                    True,
                    -float(modes.sign[i, j]),
                    ("reach", i, j),
                )
            else:
                add(
                    lambda t, y, i=i, j=j: abs(loop.at(t, y, modes)["sigma"][0, i, j]) - 1.0,
                    True,
                    1.0,
                    ("equivalent", i, j),
                )
    return events, kinds


def _breakpoints(loop: IdealLoop, horizon: float) -> list[float]:
    # Times where a target's velocity jumps: the integration restarts there.
    times = {0.0, horizon}
    for rob in loop.plan.robots:
        if isinstance(rob.target, WaypointTarget):
            times |= {float(t) for t in rob.target.times if 0.0 < t < horizon}
    return sorted(times)


def _initial_modes(loop: IdealLoop, y0: np.ndarray) -> Modes:
    R = loop.R
    none = np.zeros(R, bool)
    modes = Modes(np.zeros((R, 2), dtype=int), np.ones((R, 2)), *(none.copy() for _ in range(5)))
    out = loop.at(0.0, y0, modes)["out"]
    # A component that starts on its surface slides from t = 0; a robot inside the riding radius rides.
    S = np.stack([out.S1[0], out.S2[0]], axis=-1)
    modes.surface = np.where(np.abs(S) <= SLIDING_TOLERANCE, SLIDING, REACHING)
    modes.riding = out.r[0] <= loop.riding_radius
    if loop.scenario.controller.after_capture == "stop":
        inside = out.r[0] < loop.scenario.simulation.capture_radius
        modes.halted, modes.captured = inside.copy(), inside.copy()
    # A robot that starts inside the critical-point region is trapped there, as the event would have
    # decided had it crossed (a segment that starts past a threshold has no crossing; a scene cannot
    # start a robot in contact).
    if loop.descent is not None:
        modes.trapped = out.grad_L[0] <= loop.scenario.field.grad_tolerance * out.r[0]
    _resign(loop, 0.0, y0, modes)
    return modes


def _resign(loop: IdealLoop, t: float, y: np.ndarray, modes: Modes) -> list[int]:
    # At the start of a segment: a sliding component that an event knocked off
    # its surface (the betas jump where a robot is trapped, or a target's
    # velocity jumps) reaches again; each reaching component's sign from S.
    loop._cache = None
    out = loop.at(t, y, modes)["out"]
    S = np.stack([out.S1[0], out.S2[0]], axis=-1)
    off = (modes.surface == SLIDING) & (np.abs(S) > SLIDING_TOLERANCE) & ~modes.halted[:, None]
    modes.surface = np.where(off, REACHING, modes.surface)
    # Within the tolerance S has no side (an equivalent exit set the sign from sigma).
    modes.sign = np.where(S > SLIDING_TOLERANCE, 1.0, np.where(S < -SLIDING_TOLERANCE, -1.0, modes.sign))
    loop._cache = None
    return [int(i) for i in np.flatnonzero(off.any(axis=1))]


def run_ideal(scenario: Scenario) -> tuple[list[tuple], Log, IdealLoop]:
    """Integrate an ideal-mode scene, segment by segment between events.

    Parameters
    ----------
    scenario : Scenario
        The scene.

    Returns
    -------
    segments : list of tuple
        ``(t0, t1, dense, modes)`` per segment.
    log : Log
        Located event times.
    loop : IdealLoop
        The stacked loop.
    """
    loop = IdealLoop(scenario)
    sim = scenario.simulation
    R = loop.R
    y = np.concatenate(
        [
            np.array([rob.position for rob in loop.plan.robots]).reshape(-1),
            np.array([rob.velocity for rob in loop.plan.robots]).reshape(-1),
        ]
    ).astype(float)
    modes = _initial_modes(loop, y)
    log = Log(
        reached=[[0.0 if modes.surface[i, j] == SLIDING else None for j in range(2)] for i in range(R)],
        exits=[[] for _ in range(R)],
        captures=[[] for _ in range(R)],
        collision=[None] * R,
        diverged=[None] * R,
        riding=[0.0 if modes.riding[i] else None for i in range(R)],
        stopped=[0.0 if modes.captured[i] else None for i in range(R)],
        trapped=[0.0 if modes.trapped[i] else None for i in range(R)],
    )
    segments = []
    # To the grid's last sample (round(horizon / h) steps of h).
    breaks = _breakpoints(loop, float(time_grid(scenario)[-1]))
    t, last_fired = 0.0, None
    for b in breaks[1:]:
        while t < b:
            if len(segments) >= MAX_SEGMENTS:
                raise RuntimeError(f"{scenario.name}: more than {MAX_SEGMENTS} events: the modes switch without end")
            events, kinds = _events(loop, modes, sim)
            frozen = modes.copy()
            loop._cache, loop.until = None, b
            sol = solve_ivp(
                lambda tt, yy, frozen=frozen: loop.rhs(tt, yy, frozen),
                (t, b),
                y,
                method=sim.solver,
                rtol=sim.rtol,
                atol=sim.atol,
                events=events,
                dense_output=True,
            )
            loop._cache, loop.until = None, None
            if sol.status == -1:
                raise RuntimeError(f"{scenario.name}: solve_ivp failed at t = {sol.t[-1]:.6g}: {sol.message}")
            t_end = float(sol.t[-1])
            segments.append((t, t_end, sol.sol, frozen))
            for k, kind in enumerate(kinds):
                if kind[0] == "capture":
                    for te, ye in zip(sol.t_events[k], sol.y_events[k], strict=True):
                        # Entering where the range is falling through the capture radius.
                        ev = loop.evaluate(np.array([te]), ye[None, :], frozen)
                        i = kind[1]
                        tp, tv, _ = ev["targets"]
                        r_dot = polar_state(ev["p"][0, i], ev["v"][0, i], tp[0, i], tv[0, i]).r_dot
                        log.captures[i].append((float(te), bool(r_dot < 0.0)))
            y = sol.y[:, -1].copy()
            fired = [kinds[k] for k in range(len(kinds)) if events[k].terminal and len(sol.t_events[k])]
            if sol.status == 1:
                fired += _simultaneous(loop, events, kinds, fired, t_end, y, frozen)
            if sol.status == 1 and t_end == t and fired == last_fired:
                raise RuntimeError(f"{scenario.name}: event {fired} repeats at t = {t:.9g} without progress")
            last_fired = fired
            t = t_end
            if sol.status == 1:
                _apply(loop, modes, fired, t, y, log)
            for i in _resign(loop, t, y, modes):
                log.exits[i].append(t)
    return segments, log, loop


_LATCHES = ("contact", "ride", "diverge", "critical", "capture")


def _simultaneous(loop: IdealLoop, events: list, kinds: list, fired: list, t: float, y: np.ndarray, modes: Modes):
    # Latching events that cross within EVENT_WINDOW after t (Euler predictor), or have
    # crossed already: where two robots touch, the other's root can land a few ulps
    # before t, and a latch that starts a segment past its threshold never fires.
    y_next = y + EVENT_WINDOW * loop.rhs(t, y, modes)
    extra = []
    for fn, kind in zip(events, kinds, strict=True):
        if kind[0] not in _LATCHES or not fn.terminal or kind in fired:
            continue
        then = fn(t + EVENT_WINDOW, y_next)
        if (then <= 0.0) if fn.direction < 0 else (then >= 0.0):
            extra.append(kind)
    loop._cache = None
    return extra


def _apply(loop: IdealLoop, modes: Modes, fired: list, t: float, y: np.ndarray, log: Log) -> None:
    # The mode changes of the events that ended a segment.
    R = loop.R
    for kind in fired:
        what, i = kind[0], kind[1]
        if what == "reach":
            modes.surface[i, kind[2]] = SLIDING
            sigma = loop.evaluate(np.array([t]), y[None, :], modes)["sigma"][0, i, kind[2]]
            if abs(sigma) > 1.0:
                # The gain cannot hold the surface here: the solution crosses it (Filippov) and reaches on.
                modes.surface[i, kind[2]], modes.sign[i, kind[2]] = REACHING, np.copysign(1.0, sigma)
            elif log.reached[i][kind[2]] is None:
                log.reached[i][kind[2]] = t
        elif what == "equivalent":
            # It leaves on the side the gain saturates on: sw = sgn(sigma), not the sign of S's noise.
            sigma = loop.evaluate(np.array([t]), y[None, :], modes)["sigma"][0, i, kind[2]]
            modes.surface[i, kind[2]], modes.sign[i, kind[2]] = REACHING, np.copysign(1.0, sigma)
            log.exits[i].append(t)
            log.equivalent_exits += what == "equivalent"
        elif what == "ride":
            modes.riding[i] = True
            log.riding[i] = t
            tv = loop.targets(np.array([t]))[1][0, i]
            y[2 * R + 2 * i : 2 * R + 2 * i + 2] = tv  # rides with its target from here
        elif what == "critical":
            modes.trapped[i] = True
            log.trapped[i] = t
        elif what == "contact":
            modes.halted[i] = True
            log.collision[i] = t
            y[2 * R + 2 * i : 2 * R + 2 * i + 2] = 0.0
        elif what == "capture":
            modes.halted[i] = modes.captured[i] = True
            log.stopped[i] = t
            y[2 * R + 2 * i : 2 * R + 2 * i + 2] = 0.0
        elif what == "diverge":
            modes.halted[i] = modes.diverged[i] = True
            log.diverged[i] = t
            y[2 * R + 2 * i : 2 * R + 2 * i + 2] = 0.0


def _record(loop: IdealLoop, segments: list, time: np.ndarray) -> np.ndarray:
    # Every signal of every robot on the grid, from each segment's dense output.
    R = loop.R
    rows = []
    for k, (t0, t1, dense, modes) in enumerate(segments):
        last = k == len(segments) - 1
        sel = (time >= t0) & ((time < t1) | (last & (time <= t1)))
        if not sel.any():
            continue
        ts = time[sel]
        ys = dense(ts).T
        ev = loop.evaluate(ts, ys, modes)
        out: ControlOutput = ev["out"]
        tp, tv, ta = ev["targets"]
        halted = np.broadcast_to(modes.halted, ts.shape + (R,)).astype(float)
        captured = np.broadcast_to(modes.captured, ts.shape + (R,))
        halt_at = np.where(captured, CAPTURED, np.where(halted > 0.5, 0.0, NO_CONTACT))
        per_robot = []
        for i in range(R):
            cols = [ev["p"][:, i], np.where(halted[:, i, None] > 0.5, 0.0, ev["v"][:, i]), halted[:, i, None]]
            cols += [tp[:, i], tv[:, i], ta[:, i], out.acceleration[:, i]]
            cols += [x[:, i, None] for x in out[1:HALT_FIELD]]
            cols += [halt_at[:, i, None]]
            per_robot.append(np.concatenate(cols, axis=1))
        rows.append(np.concatenate(per_robot, axis=1))
    return np.concatenate(rows, axis=0).T


def simulate_ideal(scenario: Scenario) -> SimulationResult:
    """Simulate a scene in ideal mode (see the module docstring).

    Parameters
    ----------
    scenario : Scenario
        A scene with ``simulation.mode = "ideal"`` and oracle targets.

    Returns
    -------
    SimulationResult
        Signals on the time grid; reaching, convergence, collision and
        divergence times from the located events (``result.events``).

    Raises
    ------
    ValueError
        If the scene is not in ideal mode, or its record would exceed
        ``simulation.max_memory_mb``.
    """
    if scenario.simulation.mode != "ideal":
        raise ValueError(f"scenario: expected simulation.mode 'ideal', got {scenario.simulation.mode!r}")
    check_memory(scenario)
    segments, log, loop = run_ideal(scenario)
    time = time_grid(scenario)
    outputs = _record(loop, segments, time)
    labels = [label for rob in scenario.robots for label in robot_signal_labels(rob.name)]
    events = {}
    eps = scenario.simulation.capture_radius
    for i, rob in enumerate(scenario.robots):
        reached = log.reached[i]
        captures = log.captures[i]
        end_inside = bool(outputs[labels.index(f"{rob.name}_r"), -1] <= eps)
        entry = log.stopped[i]
        if entry is None and end_inside:
            entries = [te for te, inside in captures if inside]
            entry = entries[-1] if entries else 0.0
        events[rob.name] = {
            "reaching_time": None if any(r is None for r in reached) else float(max(reached)),
            "convergence_time": entry,
            "collision_time": log.collision[i],
            "diverged_time": log.diverged[i],
            "riding_time": log.riding[i],
            "trapped_time": log.trapped[i],
            "surface_exits": len(log.exits[i]),
        }
    return SimulationResult(scenario, time, outputs, labels, events=events)


__all__ = [
    "MAX_SEGMENTS",
    "SLIDING_TIME",
    "SLIDING_TOLERANCE",
    "IdealLoop",
    "Log",
    "Modes",
    "run_ideal",
    "simulate_ideal",
]
