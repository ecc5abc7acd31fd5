"""Every mode change of the ideal engine, each at a time derived here without the engine.

The ideal engine (``tsm_analysis.engines.ideal``, docs/method.md section 11) ends
a segment at each event and changes a mode there. Each test below builds a scene
whose transition time is known independently of the engine (a closed form, or a
``solve_ivp`` of the reduced dynamics written in the test) and holds the
engine's located event, read from its log (``run_ideal``'s ``Log``, the
segments' frozen modes, ``result.events``), to it within ``TOL``. Each docstring
names a planted change in the engine's rule that the test catches (each was
checked once by hand: planted, run, seen failing, restored).

The law (docs/method.md section 2), directionless (``beta_r`` constant,
``beta_theta = 0``): ``S1 = r' + b r^(m/n)``, ``S2 = theta'``, ``u_r = -K sw1 -
b (m/n) r^(m/n - 1) r'``, ``u_theta = -K sw2``. The command makes the relative
polar accelerations ``r'' = u_r``, ``theta'' = u_theta`` when the target's
acceleration ``a_t`` is fed forward. Without feed-forward the relative
acceleration is the command's minus ``a_t``, so ``r'' = u_r - a_t.e_r`` and
``theta'' = u_theta - a_t.e_theta / r``, and

    S1' = -K sw1 - a_t.e_r,    S2' = -K sw2 - a_t.e_theta / r.

On a surface (``S_j = 0`` held) the switching term takes the equivalent value
``sigma1 = -a_t.e_r / K``, ``sigma2 = -a_t.e_theta / (r K)``: the gain holds
the surface while ``|sigma_j| <= 1``. While both components slide, ``theta' =
0`` (the bearing ``e_r`` is fixed) and ``r^k = r0^k - k b t``, ``k = 1 - m/n``.

The reaching transition is also held by ``tests/engines/test_ideal.py``
(``|S(0)| / K`` for random scenes) and ``tests/engines/test_oracles.py``.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from tsm_analysis.core.targets import CircleTarget, LineTarget, StationaryTarget, WaypointTarget
from tsm_analysis.engines import ideal
from tsm_analysis.engines.ideal import REACHING, SLIDING
from tsm_analysis.scenario import (
    ControllerSpec,
    DiscSpec,
    FieldSpec,
    RobotSpec,
    Scenario,
    SimulationSpec,
    WallSpec,
)
from tsm_analysis.scenario.library import SlidingLaw, sliding_scenario

#: How close an event must land to its oracle (s).
TOL = 1e-6
M, N = 3, 5
KAPPA = 1.0 - M / N  # r^KAPPA falls at KAPPA * b while sliding


def _slide_time(r0: float, r1: float, beta: float) -> float:
    # Time to slide from range r0 to r1 on S1 = 0: (r0^k - r1^k) / (k b).
    return (r0**KAPPA - r1**KAPPA) / (KAPPA * beta)


def _slide_range(t, r0: float, beta: float):
    return (r0**KAPPA - KAPPA * beta * np.asarray(t)) ** (1.0 / KAPPA)


def _ideal(sc: Scenario, feedforward: bool = True, **sim) -> Scenario:
    return sc.replace(
        controller=dataclasses.replace(sc.controller, feedforward=feedforward),
        simulation=dataclasses.replace(sc.simulation, mode="ideal", **sim),
    )


def _run(sc: Scenario):
    """``simulate_ideal(sc)`` and the ``(segments, log)`` of the ``run_ideal`` it was built from."""
    seen = []
    real = ideal.run_ideal

    def spy(scenario):
        seen.append(real(scenario))
        return seen[-1]

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(ideal, "run_ideal", spy)
        res = ideal.simulate_ideal(sc)
    segments, log, _ = seen[0]
    return res, segments, log


def _lands(engine, oracle) -> None:
    """The engine's event time(s) within TOL of the oracle's."""
    engine, oracle = np.atleast_1d(np.asarray(engine, dtype=float)), np.atleast_1d(np.asarray(oracle, dtype=float))
    assert engine.shape == oracle.shape, f"events at {engine}, oracle {oracle}"
    assert np.all(np.abs(engine - oracle) <= TOL), f"events at {engine}, oracle {oracle}, off by {engine - oracle}"


def _switching(tr, K: float, beta: float) -> np.ndarray:
    # The switching values the engine applied, from its record: u_r = -K sw1 - b (m/n) r^(m/n - 1) r',
    # u_theta = -K sw2, with r' = (v - v_t).e_r from the recorded states.
    d, w = tr.position - tr.target_position, tr.velocity - tr.target_velocity
    r_dot = np.sum(d * w, axis=1) / tr.r
    return np.stack([-(tr.u_r + beta * (M / N) * tr.r ** (M / N - 1.0) * r_dot) / K, -tr.u_theta / K], axis=1)


def _mode_changes(segments, i: int, j: int) -> list[tuple[float, int, float]]:
    # (time, new surface mode, new sign) wherever component j of robot i changes mode or sign.
    out, last = [], None
    for t0, _, _, modes in segments:
        now = (int(modes.surface[i, j]), float(modes.sign[i, j]) if modes.surface[i, j] == REACHING else 0.0)
        if now != last:
            out.append((t0, *now))
        last = now
    return out


# --- reaching ---------------------------------------------------------------------------


def test_each_component_reaches_its_surface_at_its_own_S0_over_K():
    """Both components reach, each at ``|S_j(0)| / K``, logged per component.

    The robot starts at rest 3 from a target moving at ``v_t``: ``w = -v_t``,
    ``S1(0) = -v_t.e_r + b r0^(3/5)``, ``S2(0) = -v_t.e_theta / r0``. With the
    target's acceleration 0 (and fed forward), ``S_j' = -K sgn S_j`` exactly
    while reaching, so ``S_j`` reaches 0 at ``|S_j(0)| / K``; each is logged in
    ``log.reached`` and the later one is ``reaching_time``.

    Catches the reach event's direction ``-float(modes.sign[i, j])`` planted as
    ``float(modes.sign[i, j])`` in ``_events`` (never reached), and its
    ``getattr(...)[0, i]`` planted as ``getattr(...)[0, i] - 1e-4`` (the run
    stops: the event repeats without progress).
    """
    K, beta, r0, bearing, vt = 1.5, 1.0, 3.0, 0.6, np.array([0.6, -0.4])
    target = LineTarget((0.0, 0.0), tuple(vt))
    law = SlidingLaw(beta, M, N, K=K)
    sc = _ideal(sliding_scenario(r0, law, target=target, on_surface=False, bearing=bearing, horizon=2.0))
    e_r = np.array([np.cos(bearing), np.sin(bearing)])
    e_th = np.array([-e_r[1], e_r[0]])
    s1, s2 = -vt @ e_r + beta * r0 ** (M / N), -(vt @ e_th) / r0
    assert abs(s1) / K != pytest.approx(abs(s2) / K, abs=0.1)  # two distinct events
    res, segments, log = _run(sc)
    _lands(log.reached[0], [abs(s1) / K, abs(s2) / K])
    _lands(res.events["robot1"]["reaching_time"], max(abs(s1), abs(s2)) / K)
    # Reached once each, never left (no target acceleration to leave for; the horizon ends before the capture).
    assert log.exits == [[]] and log.equivalent_exits == 0
    assert [c[:2] for c in _mode_changes(segments, 0, 0)] == [(0.0, REACHING), (log.reached[0][0], SLIDING)]


# --- leaving the surface, and reaching it again ------------------------------------------


def _circling(A: float, omega: float, K: float, beta: float, r0: float, horizon: float, lag: float, bearing=0.6):
    """A robot on both surfaces, 'r0' from a target on a circle, feed-forward off.

    The target's acceleration has magnitude ``A = R omega^2`` and points to the
    circle's centre: ``a_t = -A (cos psi, sin psi)``, ``psi = phase + omega t``.
    With the phase ``bearing + lag``, ``a_t.e_r = -A cos(lag + omega t)`` and
    ``a_t.e_theta = -A sin(lag + omega t)`` while the bearing is fixed.
    """
    target = CircleTarget((0.0, 0.0), A / omega**2, omega, phase=bearing + lag)
    sc = sliding_scenario(r0, SlidingLaw(beta, M, N, K=K), target=target, bearing=bearing, horizon=horizon)
    return _ideal(sc, feedforward=False)


def test_the_radial_component_leaves_where_the_target_acceleration_passes_K_and_reaches_again():
    """S1 leaves at ``|sigma1| = 1``, reaches again on the closed form, and leaves again.

    Target acceleration ``A = 1.2 K`` turning at ``omega = 1``, a quarter turn
    ahead of the bearing (``lag = pi/2``): ``a_t.e_r = A sin(omega t)``, so on the
    surface ``sigma1 = -(A/K) sin(omega t)`` (module docstring), which passes
    -1 at ``t1 = arcsin(K/A) / omega``: S1 leaves there with ``sw1 = -1`` (the
    side the gain saturates on). Then ``S1' = K - A sin(omega t)``, so

        S1(t) = K (t - t1) + (A/omega) (cos(omega t) - cos(omega t1)),

    which dips and comes back to 0 at ``t2`` (a root of that closed form), where
    ``|sigma1| = 1.2 |sin(omega t2)| < 1``: it slides again, until ``sigma1``
    passes +1 at ``t3 = (pi + arcsin(K/A)) / omega`` and leaves with ``sw1 = +1``.
    S2 slides throughout (``|sigma2| = (A/K) |cos(omega t)| / r < 1`` for
    ``r > 1.2``), so the bearing stays fixed and none of this depends on ``r``.

    Catches ``abs(sigma) - 1.0`` planted as ``abs(sigma) - 1.001`` in the
    equivalent event of ``_events`` (both exits 1.5e-3 s late), or as ``- 1.1``.
    """
    A, omega, K = 1.2, 1.0, 1.0
    t1 = np.arcsin(K / A) / omega
    t3 = (np.pi + np.arcsin(K / A)) / omega
    s1 = lambda t: K * (t - t1) + (A / omega) * (np.cos(omega * t) - np.cos(omega * t1))  # noqa: E731
    t2 = brentq(s1, np.pi / omega - t1, 2 * np.pi / omega)
    assert (A / K) * abs(np.sin(omega * t2)) < 0.5  # it slides again where it reaches
    res, segments, log = _run(_circling(A, omega, K, beta=0.25, r0=10.0, horizon=4.3, lag=np.pi / 2))
    changes = _mode_changes(segments, 0, 0)
    assert [c[1:] for c in changes] == [(SLIDING, 0.0), (REACHING, -1.0), (SLIDING, 0.0), (REACHING, 1.0)]
    _lands([c[0] for c in changes], [0.0, t1, t2, t3])
    assert log.exits == [[changes[1][0], changes[3][0]]] and log.equivalent_exits == 2
    assert all(modes.surface[0, 1] == SLIDING for *_, modes in segments)
    assert res.events["robot1"]["surface_exits"] == 2
    # While reaching, the recorded S1 is the closed form.
    tr = res.robot("robot1")
    between = (tr.time > t1) & (tr.time < t2)
    np.testing.assert_allclose(tr.S1[between], s1(tr.time[between]), atol=1e-7)
    assert np.max(np.abs(_switching(tr, K, 0.25))) <= 1.0 + 1e-6


def test_a_component_that_reaches_its_surface_where_the_gain_cannot_hold_it_crosses():
    """Filippov at ``S1 = 0`` with ``|sigma1| > 1``: the solution crosses the surface.

    As the previous test with ``A = 2 K`` and ``omega = 2``: S1 leaves at
    ``t1 = arcsin(1/2) / omega`` with ``sw1 = -1`` and comes back to 0 at
    ``tc``, a root of ``K (t - t1) + (A/omega) (cos(omega t) - cos(omega t1))``.
    There ``sigma1 = -(A/K) sin(omega tc) = 1.25``: no ``|sw| <= 1`` holds the
    surface, ``S1`` goes on through 0 and reaches with ``sw1 = +1``, so
    ``S1(t) = -K (t - tc) + (A/omega) (cos(omega t) - cos(omega tc))``, whose
    next zero ``td`` has ``sigma1 = -1.24``: it crosses again, to ``sw1 = -1``.

    Catches ``if abs(sigma) > 1.0:`` planted as ``if abs(sigma) > 1e9:`` in the
    reach branch of ``_apply`` (the component then "slides" with
    ``|sigma1| > 1``, a command beyond the gain).
    """
    A, omega, K = 2.0, 2.0, 1.0
    t1 = np.arcsin(K / A) / omega
    back = lambda t: K * (t - t1) + (A / omega) * (np.cos(omega * t) - np.cos(omega * t1))  # noqa: E731
    tc = brentq(back, np.pi / omega - t1, 2 * np.pi / omega)
    on = lambda t: -K * (t - tc) + (A / omega) * (np.cos(omega * t) - np.cos(omega * tc))  # noqa: E731
    grid = np.linspace(tc + 1e-3, tc + 10.0 / omega, 20001)
    k = int(np.flatnonzero(np.diff(np.sign(on(grid))))[0])
    td = brentq(on, grid[k], grid[k + 1])
    assert -(A / K) * np.sin(omega * tc) > 1.2 and -(A / K) * np.sin(omega * td) < -1.2
    res, segments, log = _run(_circling(A, omega, K, beta=0.25, r0=10.0, horizon=td + 0.1, lag=np.pi / 2))
    changes = _mode_changes(segments, 0, 0)
    assert [c[1:] for c in changes] == [(SLIDING, 0.0), (REACHING, -1.0), (REACHING, 1.0), (REACHING, -1.0)]
    _lands([c[0] for c in changes], [0.0, t1, tc, td])
    assert log.equivalent_exits == 1 and log.reached == [[0.0, 0.0]]
    # Nowhere does the switching value the engine applies exceed 1 (the command, the gain).
    assert np.max(np.abs(_switching(res.robot("robot1"), K, 0.25))) <= 1.0 + 1e-6


def _theta_reaching(t0: float, t_end: float, sw: float, A: float, omega: float, K: float, r, bearing: float):
    # Reduced dynamics of S2 = theta' off its surface while S1 slides (r = r(t) known):
    # theta'' = -K sw - a_t.e_theta / r = -K sw + A sin(psi - theta) / r, psi = bearing + omega t.
    # Each time theta' returns to 0: slide if |sigma2| = A |sin(psi - theta)| / (r K) <= 1, else cross.
    times = []
    y = np.array([bearing, 0.0])
    while t0 < t_end:

        def f(t, y, sw=sw):
            return [y[1], -K * sw + A * np.sin(bearing + omega * t - y[0]) / r(t)]

        def zero(t, y):
            return y[1]

        zero.terminal, zero.direction = True, -sw
        sol = solve_ivp(f, (t0, t_end), y, events=zero, rtol=1e-12, atol=1e-14, method="DOP853")
        if not sol.t_events[0].size:
            break
        t0, y = float(sol.t_events[0][0]), sol.y_events[0][0]
        sigma = A * np.sin(bearing + omega * t0 - y[0]) / (r(t0) * K)
        if abs(sigma) <= 1.0:
            times.append((t0, SLIDING, 0.0))
            break
        sw = float(np.sign(sigma))
        times.append((t0, REACHING, sw))
    return times


def test_the_angular_component_leaves_where_the_tangential_acceleration_over_r_passes_K():
    """S2 leaves at ``|sigma2| = 1``, where ``r(t)`` has shrunk to ``(A/K) sin(omega t)``.

    ``A = K/2`` in phase with the bearing (``lag = 0``): ``a_t.e_r = -A cos(omega
    t)``, so ``|sigma1| <= 1/2`` and S1 slides for good, ``r(t)`` the closed
    form; ``a_t.e_theta = -A sin(omega t)``, so ``sigma2 = (A/K) sin(omega t) /
    r(t)``, which reaches +1 at a root ``te`` of ``(A/K) sin(omega t) - r(t)``:
    S2 leaves there with ``sw2 = +1``. Then ``theta`` follows
    ``theta'' = -K sw2 + A sin(psi - theta) / r(t)``, integrated here
    (``_theta_reaching``) to where ``theta'`` is next 0; there ``|sigma2| > 1``
    (r is small), so it crosses (previous test) and reaches on with the other
    sign. The capture at ``r = eps`` is still the closed form of S1's slide.

    Catches the exit's reaching sign ``np.copysign(1.0, sigma)`` planted as
    ``-np.copysign(1.0, sigma)`` in the equivalent branch of ``_apply``, and
    ``_resign`` taking the sign of ``S`` within ``SLIDING_TOLERANCE`` of 0
    (``S > 0.0``, the rule before this test: S's noise at an exit is on the
    far side, the component re-reached at once and slid on with ``|sigma2|``
    up to 5e3; now the run stops, the reach event repeating without progress).
    """
    A, omega, K, beta, r0, bearing = 0.5, 1.0, 1.0, 1.0, 2.0, 0.6
    r = lambda t: _slide_range(t, r0, beta)  # noqa: E731
    te = brentq(lambda t: (A / K) * np.sin(omega * t) - r(t), 0.5, 2.0)
    t_cap = _slide_time(r0, 1e-3, beta)
    horizon = 3.25  # before the riding radius (r = 3e-5 at 3.26)
    later = _theta_reaching(te, horizon, 1.0, A, omega, K, r, bearing)
    assert len(later) == 2 and later[0][0] < t_cap < later[1][0]  # two crossings, the capture between
    res, segments, log = _run(_circling(A, omega, K, beta, r0, horizon=horizon, lag=0.0, bearing=bearing))
    changes = _mode_changes(segments, 0, 1)
    expected = [(0.0, SLIDING, 0.0), (te, REACHING, 1.0), *later]
    assert [c[1:] for c in changes] == [e[1:] for e in expected]
    _lands([c[0] for c in changes], [e[0] for e in expected])
    assert all(modes.surface[0, 0] == SLIDING for *_, modes in segments)
    assert log.equivalent_exits == 1 and log.exits == [[changes[1][0]]]
    _lands(res.events["robot1"]["convergence_time"], t_cap)
    assert np.max(np.abs(_switching(res.robot("robot1"), K, beta))) <= 1.0 + 1e-6


# --- capture, the hold after it, and a capture lost ---------------------------------------


def test_the_capture_and_the_riding_hold_land_on_the_sliding_closed_form():
    """Entry into the capture disc at ``r = eps``, riding from ``r = hold``, on ``r^k = r0^k - k b t``.

    A robot on both surfaces of a target moving at constant velocity slides with
    the closed form range, so it enters the capture disc at ``t(eps)`` and
    falls through the riding radius (``controller.hold_radius``, default
    ``30 K h^2``) at ``t(hold)``, ``t(x) = (r0^k - x^k) / (k b)``. From then it
    moves with its target at the offset it reached: ``p - p_t`` stays
    ``hold e_r``. The riding event sets the robot's velocity to its target's,
    so ``S1 = b hold^(m/n) != 0``: the engine logs that as a surface exit.

    Catches ``r[0, i] - hold`` planted as ``r[0, i] - 0.9 * hold`` in the ride
    event of ``_events``, and the rider's velocity left unset (``y[...] = tv``
    deleted from the ride branch of ``_apply``).
    """
    beta, r0, bearing, eps = 1.0, 1.5, 0.6, 1e-3
    sc = _ideal(
        sliding_scenario(r0, SlidingLaw(beta, M, N), target=LineTarget((0.0, 0.0), (0.3, 0.2)), bearing=bearing)
    )
    hold = sc.hold_radius
    t_cap, t_ride = _slide_time(r0, eps, beta), _slide_time(r0, hold, beta)
    res, segments, log = _run(sc.replace(simulation=dataclasses.replace(sc.simulation, horizon=t_ride + 0.3)))
    assert len(log.captures[0]) == 1 and log.captures[0][0][1] is True
    _lands(log.captures[0][0][0], t_cap)
    _lands(log.riding[0], t_ride)
    assert log.exits == [[log.riding[0]]] and log.stopped == [None] and log.collision == [None]
    ev = res.events["robot1"]
    _lands(ev["convergence_time"], t_cap)
    _lands(ev["riding_time"], t_ride)
    assert res.metrics["robot1"]["status"] == "converged"
    tr = res.robot("robot1")
    after = tr.time > log.riding[0]
    e_r = np.array([np.cos(bearing), np.sin(bearing)])
    offset = tr.position[after] - tr.target_position[after]
    np.testing.assert_allclose(offset, np.broadcast_to(hold * e_r, offset.shape), rtol=0.0, atol=1e-9)


def test_stopping_at_capture_halts_the_robot_at_the_entry_for_good():
    """``after_capture = "stop"``: the robot stops where it crosses ``r = eps``, at ``t(eps)``.

    The scene of the previous test, stopping at capture: the stop is the
    located entry, ``t(eps) = (r0^k - eps^k) / (k b)``; the robot then stays at
    ``p_t(t(eps)) + eps e_r`` with zero velocity while its target moves on, and
    is ``converged`` from that entry (docs/method.md section 10). It never
    rides.

    Catches ``r[0, i] - sim.capture_radius`` planted as
    ``r[0, i] - 1.01 * sim.capture_radius`` in the capture event of ``_events``.
    """
    beta, r0, bearing, eps, vt = 1.0, 1.5, 0.6, 1e-3, np.array([0.3, 0.2])
    sc = _ideal(sliding_scenario(r0, SlidingLaw(beta, M, N), target=LineTarget((0.0, 0.0), tuple(vt)), bearing=bearing))
    t_cap = _slide_time(r0, eps, beta)
    sc = sc.replace(
        controller=dataclasses.replace(sc.controller, after_capture="stop"),
        simulation=dataclasses.replace(sc.simulation, horizon=t_cap + 0.5),
    )
    res, segments, log = _run(sc)
    _lands(log.stopped[0], t_cap)
    assert log.captures == [[(log.stopped[0], True)]] and log.riding == [None] and log.collision == [None]
    assert all(modes.halted[0] and modes.captured[0] for t0, _, _, modes in segments if t0 >= log.stopped[0])
    _lands(res.events["robot1"]["convergence_time"], t_cap)
    assert res.metrics["robot1"]["status"] == "converged"
    tr = res.robot("robot1")
    after = tr.time > log.stopped[0]
    e_r = np.array([np.cos(bearing), np.sin(bearing)])
    stop = vt * t_cap + eps * e_r
    np.testing.assert_allclose(tr.position[after], np.broadcast_to(stop, (after.sum(), 2)), atol=1e-9)
    assert np.all(tr.velocity[after] == 0.0)


def test_a_robot_thrown_out_of_the_capture_disc_loses_the_capture_and_enters_again():
    """Leaving the capture disc is logged as a capture lost; the entry after it is the convergence.

    The robot starts inside the disc (``r0 = 0.05 < eps = 0.1``) moving straight
    out at 1 m/s from a stationary target: ``theta' = 0`` (S2 slides),
    ``S1(0) = 1 + b r0^(m/n) > 0``, and while reaching ``r'' = -K - b (m/n)
    r^(m/n - 1) r'`` (integrated here), so it leaves the disc where that
    solution reaches ``eps`` and reaches its surface at ``S1(0) / K``, outside
    the disc, moving back in; it then slides on the closed form and enters at
    ``S1(0)/K + (r1^k - eps^k) / (k b)``. ``log.captures`` holds ``(exit,
    False), (entry, True)``; the convergence time is the entry.

    Catches ``bool(r_dot < 0.0)`` planted as ``bool(r_dot > 0.0)`` in
    ``run_ideal``'s capture log.
    """
    K, beta, r0, eps, bearing = 1.0, 1.0, 0.05, 0.1, 0.6
    e_r = np.array([np.cos(bearing), np.sin(bearing)])
    s1 = 1.0 + beta * r0 ** (M / N)
    t_reach = s1 / K

    def reaching(t, y):
        return [y[1], -K - beta * (M / N) * y[0] ** (M / N - 1.0) * y[1]]

    def out(t, y):
        return y[0] - eps

    out.direction = 1.0
    sol = solve_ivp(reaching, (0.0, t_reach), [r0, 1.0], events=out, rtol=1e-12, atol=1e-14, method="DOP853")
    t_out, r1 = float(sol.t_events[0][0]), float(sol.y[0, -1])
    assert r1 > eps and sol.y[1, -1] < 0.0  # outside, coming back, when it reaches the surface
    t_in = t_reach + _slide_time(r1, eps, beta)
    sc = Scenario(
        name="thrown-out",
        robots=(RobotSpec("robot1", tuple(r0 * e_r), tuple(e_r), StationaryTarget((0.0, 0.0))),),
        controller=ControllerSpec(K=K, m=M, n=N),
        field=FieldSpec(kind="directionless", beta_r=beta),
        simulation=SimulationSpec(mode="ideal", h=1e-3, horizon=t_in + 0.05, capture_radius=eps),
    )
    res, segments, log = _run(sc)
    (t_lost, lost), (t_again, entered) = log.captures[0]
    assert (lost, entered) == (False, True)
    _lands(t_lost, t_out)
    _lands(t_again, t_in)
    _lands(log.reached[0][0], t_reach)
    assert log.reached[0][1] == 0.0 and log.riding == [None]
    _lands(res.events["robot1"]["convergence_time"], t_in)


# --- contact: a disc, a wall, another robot -----------------------------------------------


def _on_surface(name: str, position, target_position, beta: float, radius: float = 0.0) -> RobotSpec:
    # A robot on S1 = S2 = 0 about a stationary target: r' = -b r^(m/n) along e_r.
    d = np.asarray(position, dtype=float) - np.asarray(target_position, dtype=float)
    r = float(np.hypot(*d))
    velocity = -beta * r ** (M / N) * d / r
    return RobotSpec(name, tuple(position), tuple(velocity), StationaryTarget(tuple(target_position)), radius=radius)


@pytest.mark.parametrize("obstacle", ["disc", "wall"])
def test_a_robot_halts_where_its_sliding_path_first_touches_a_disc_or_a_wall(obstacle):
    """Contact at the range where the straight sliding path meets the obstacle, at ``t(r_c)``.

    A robot of radius ``a = 0.1`` slides straight at a stationary target from
    ``r0 = 4`` along the bearing ``e_r``: ``p = r(t) e_r``. A disc centred on
    that ray at range 1.5, radius 0.4, is touched at ``r_c = 1.5 + 0.4 + a``; a
    wall through ``q = e_r`` whose inward normal ``n`` is 0.5 rad off the ray is
    touched where ``(p - q).n = a``, ``r_c = 1 + a / (e_r.n)``. The halt is at
    ``t(r_c) = (r0^k - r_c^k) / (k b)``, and the robot stays there at rest.

    Catches ``clearance[0, i]`` planted as ``clearance[0, i] - 1e-3`` in the
    contact event of ``_events`` (and, for the halt, ``modes.halted[i] = True``
    deleted from the contact branch of ``_apply``).
    """
    beta, r0, bearing, a = 1.0, 4.0, 0.6, 0.1
    e_r = np.array([np.cos(bearing), np.sin(bearing)])
    if obstacle == "disc":
        obstacles = {"discs": (DiscSpec(tuple(1.5 * e_r), 0.4),)}
        r_c = 1.5 + 0.4 + a
    else:
        n = np.array([np.cos(bearing + 0.5), np.sin(bearing + 0.5)])
        obstacles = {"walls": (WallSpec(tuple(e_r), tuple(n)),)}
        r_c = 1.0 + a / (e_r @ n)
    t_c = _slide_time(r0, r_c, beta)
    sc = Scenario(
        name=f"contact-{obstacle}",
        robots=(_on_surface("robot1", r0 * e_r, (0.0, 0.0), beta, radius=a),),
        controller=ControllerSpec(K=1.0, m=M, n=N),
        field=FieldSpec(kind="directionless", beta_r=beta),
        simulation=SimulationSpec(mode="ideal", h=1e-3, horizon=t_c + 0.5),
        **obstacles,
    )
    res, segments, log = _run(sc)
    _lands(log.collision[0], t_c)
    _lands(res.events["robot1"]["collision_time"], t_c)
    assert res.metrics["robot1"]["status"] == "collision" and log.captures == [[]]
    tr = res.robot("robot1")
    after = tr.time > log.collision[0]
    np.testing.assert_allclose(tr.position[after], np.broadcast_to(r_c * e_r, (after.sum(), 2)), atol=1e-9)
    assert np.all(tr.velocity[after] == 0.0) and np.all(tr.halted[after] == 1.0)
    assert all(modes.halted[0] for t0, _, _, modes in segments if t0 >= log.collision[0])


@pytest.mark.parametrize(
    "x1, t1, x2, t2, a1, a2",
    [
        (-4.0, 2.0, 3.0, -1.0, 0.2, 0.3),
        (-4.64, 1.36, 3.53, -2.99, 0.16, 0.11),
        (-2.42, 2.29, 4.01, -0.92, 0.19, 0.37),
        (-3.74, 1.82, 2.58, -1.81, 0.08, 0.39),
    ],
)
def test_two_robots_halt_together_where_their_sliding_paths_meet(x1, t1, x2, t2, a1, a2):
    """Two robots sliding head-on along a line touch where ``r1(t) + r2(t) = t1 - t2 + a1 + a2``.

    Robot 1 at ``x1`` slides towards its target at ``t1 > x1`` (``x = t1 -
    r1``), robot 2 at ``x2`` towards its target at ``t2 < x2`` (``x = t2 +
    r2``), on the same line: their gap is ``r1 + r2 - (t1 - t2) - (a1 + a2)``,
    each ``r_j`` the sliding closed form, so the contact is the root of that
    sum. It is one contact: both halt at that time, where they touched. (The
    second robot's event is found by ``_simultaneous``; in the second scene the
    root located is a few ulps past the second robot's own, whose gap is then
    already below 0.)

    Catches ``clearance[0, i]`` planted as ``clearance[0, i] - 1e-3`` in the
    contact event of ``_events``, and ``_simultaneous`` taking only latches
    whose value is still on the near side at the event (``now > 0.0 >= then``):
    the second robot then drives on through the first.
    """
    beta, y = 1.0, 0.3
    r1, r2 = t1 - x1, x2 - t2
    gap = lambda t: _slide_range(t, r1, beta) + _slide_range(t, r2, beta) - (t1 - t2) - (a1 + a2)  # noqa: E731
    t_c = brentq(gap, 0.0, _slide_time(min(r1, r2), 0.0, beta))
    sc = Scenario(
        name="head-on",
        robots=(
            _on_surface("robot1", (x1, y), (t1, y), beta, radius=a1),
            _on_surface("robot2", (x2, y), (t2, y), beta, radius=a2),
        ),
        controller=ControllerSpec(K=1.0, m=M, n=N),
        field=FieldSpec(kind="directionless", beta_r=beta),
        simulation=SimulationSpec(mode="ideal", h=1e-3, horizon=t_c + 0.5),
    )
    res, segments, log = _run(sc)
    _lands(log.collision, [t_c, t_c])
    assert log.collision[0] == log.collision[1]
    for name, x_c in (("robot1", t1 - _slide_range(t_c, r1, beta)), ("robot2", t2 + _slide_range(t_c, r2, beta))):
        _lands(res.events[name]["collision_time"], t_c)
        tr = res.robot(name)
        after = tr.time > t_c
        np.testing.assert_allclose(tr.position[after], np.broadcast_to((x_c, y), (after.sum(), 2)), atol=1e-9)
        assert np.all(tr.velocity[after] == 0.0)


# --- a target's velocity jump --------------------------------------------------------------


def test_a_waypoint_corner_knocks_both_components_off_and_each_reaches_again_at_its_jump_over_K():
    """At a waypoint time the integration restarts; the jump of ``w`` sets each ``S_j`` off 0.

    The target moves at ``v1 = (0.5, 0)`` until ``t_b = 2``, then at ``v2 = (0,
    1)``. The robot starts on both surfaces, so until ``t_b`` the bearing is
    fixed and ``r(t_b)`` the closed form, with ``w = r' e_r``. The target's
    velocity jumps by ``dv = v2 - v1``, so ``w`` by ``-dv``:
    ``S1 = -dv.e_r`` and ``S2 = -dv.e_theta / r(t_b)`` just after. Both are
    knocked off (logged as exits at ``t_b`` itself, not as equivalent exits)
    and, the target's acceleration being 0 elsewhere, each falls at exactly
    ``K``: they slide again at ``t_b + |S_j| / K``.

    Catches ``0.0 < t < horizon`` planted as ``0.0 < t < 0.0`` in
    ``_breakpoints`` (no restart at the corner: an equivalent exit 4e-16 s
    early). Before f637cc0 (the segment read the next leg at its own end) this
    scene ran to ``MAX_SEGMENTS`` and raised.
    """
    K, beta, r0, bearing, t_b = 2.0, 1.0, 4.0, 2.0, 2.0
    v1, v2 = np.array([0.5, 0.0]), np.array([0.0, 1.0])
    target = WaypointTarget(((0.0, 0.0), tuple(v1 * t_b), tuple(v1 * t_b + v2 * 2.0)), (0.0, t_b, t_b + 2.0))
    e_r = np.array([np.cos(bearing), np.sin(bearing)])
    e_th = np.array([-e_r[1], e_r[0]])
    dv, r_b = v2 - v1, float(_slide_range(t_b, r0, beta))
    jumps = np.array([-dv @ e_r, -(dv @ e_th) / r_b])
    again = t_b + np.abs(jumps) / K
    law = SlidingLaw(beta, M, N, K=K)
    sc = _ideal(sliding_scenario(r0, law, target=target, bearing=bearing, horizon=float(again.max()) + 0.1))
    res, segments, log = _run(sc)
    assert log.exits == [[t_b]] and log.equivalent_exits == 0
    assert res.events["robot1"]["surface_exits"] == 1
    for j in range(2):
        changes = _mode_changes(segments, 0, j)
        assert [c[1:] for c in changes] == [(SLIDING, 0.0), (REACHING, np.sign(jumps[j])), (SLIDING, 0.0)]
        assert changes[1][0] == t_b
        _lands(changes[2][0], again[j])
    assert log.captures == [[]] and log.riding == [None]


# --- a trapped robot ----------------------------------------------------------------------


def test_a_robot_is_trapped_where_grad_L_falls_to_the_tolerance_and_stays_trapped_when_the_field_changes():
    """The critical-point rule ``|grad L| <= tol r``, the hold after it, and no exit from it.

    Paper potential ``L = |d|^2/2 + lam / V``, one disc of radius 0.5 at ``(1,
    0)``, target at the origin, the robot on the x axis at ``x0 = 4`` on its
    surface. On the axis ``grad L = (x - lam / (x - 1.5)^2) e_x``: while that is
    positive the descent direction is ``-e_x = -e_r``, so ``beta_r = 1``,
    ``beta_theta = 0`` and their rates are 0: the robot slides on the
    closed form ``x(t)`` and enters the critical region at the root ``x*`` of
    ``(1 - tol) x = lam / (x - 1.5)^2``, at ``t* = t(x*)``. There both betas
    become 0, so ``S1 = r' = -x*^(3/5)``: it is knocked off and brakes at ``K``,
    reaching ``S1 = r' = 0`` at ``t* + x*^(3/5) / K``, and is held at ``x* -
    x*^(6/5) / (2K)``.

    At ``t_b`` the target starts moving at ``(0, v)``. The critical region is
    absorbing: the robot stays ``trapped`` (betas 0, held at its offset from the
    target) although ``|grad L| / r`` where it is rises well above the tolerance
    (it sat at sixty times the tolerance already, where braking carried it: a
    release rule at the robot would free it at once, into the relay oscillation
    about the critical point that the hold idealises), and its status says so.
    The velocity jump knocks S2 off (``S2 = theta' = -v / x_h``, ``S1 = -dv.e_r =
    0`` stays), and S2 reaches again at ``t_b + v / (x_h K)``.

    Catches ``tol * loop.at(...)["out"].r[0, i]`` planted as ``1.1 * tol * ...``
    in the critical event of ``_events``.
    """
    K, lam, tol, x0, t_b, v = 8.0, 0.1, 0.05, 4.0, 1.5, 0.5
    x_star = brentq(lambda x: (1.0 - tol) * x - lam / (x - 1.5) ** 2, 1.6, x0)
    t_star = _slide_time(x0, x_star, 1.0)
    t_stop = t_star + x_star ** (M / N) / K
    x_h = x_star - x_star ** (2 * M / N) / (2 * K)
    assert t_stop < t_b and x_h > 1.5 + 0.1  # held before the target moves, clear of the disc
    target = WaypointTarget(((0.0, 0.0), (0.0, 3.0 * v)), (t_b, t_b + 3.0))
    sc = Scenario(
        name="trapped",
        robots=(RobotSpec("robot1", (x0, 0.0), (-(x0 ** (M / N)), 0.0), target),),
        discs=(DiscSpec((1.0, 0.0), 0.5),),
        controller=ControllerSpec(K=K, m=M, n=N),
        field=FieldSpec(kind="paper", lam=lam, grad_tolerance=tol),
        simulation=SimulationSpec(mode="ideal", h=1e-3, horizon=t_b + 2.0),
    )
    res, segments, log = _run(sc)
    trapped = [t0 for t0, _, _, modes in segments if modes.trapped[0]]
    _lands(trapped[0], t_star)
    assert all(modes.trapped[0] for t0, _, _, modes in segments if t0 >= trapped[0])  # never leaves
    # Two exits: S1 at the entry, S2 at the corner. (The entry's exit is also counted in
    # log.equivalent_exits: the restoring term of sigma sees the betas' jump there.)
    assert log.exits == [[trapped[0], t_b]] and log.collision == [None]
    s1 = _mode_changes(segments, 0, 0)
    assert [c[1:] for c in s1] == [(SLIDING, 0.0), (REACHING, -1.0), (SLIDING, 0.0)]
    _lands([c[0] for c in s1], [0.0, t_star, t_stop])
    s2 = _mode_changes(segments, 0, 1)
    assert [c[1:] for c in s2] == [(SLIDING, 0.0), (REACHING, -1.0), (SLIDING, 0.0)]
    _lands([c[0] for c in s2], [0.0, t_b, t_b + v / (x_h * K)])
    tr = res.robot("robot1")
    held = (tr.time > t_stop) & (tr.time < t_b)
    np.testing.assert_allclose(tr.position[held], np.broadcast_to((x_h, 0.0), (held.sum(), 2)), atol=1e-7)
    late = tr.time > t_b + 0.5
    assert np.all(tr.beta_r[tr.time > t_star + 1e-3] == 0.0) and np.all(tr.beta_theta[late] == 0.0)
    assert np.min(tr.grad_L[late] / tr.r[late]) > 10 * tol  # the field has moved on; the robot has not
    assert np.ptp(tr.r[late]) < 1e-7  # still at its offset from the moving target
    _lands(res.events["robot1"]["trapped_time"], t_star)
    assert res.metrics["robot1"]["status"] == "trapped"


def test_a_robot_that_starts_in_the_critical_region_is_trapped_from_the_start():
    """The trap at t = 0: a segment that starts past a threshold has no crossing, so the start decides.

    The robot starts, at rest on the x axis, exactly where the paper potential's gradient vanishes
    beside the disc (``x = lam / (x - 1.5)^2``, solved by hand): it is trapped from t = 0, its betas 0,
    and held there. Catches the initial trap rule deleted from ``_initial_modes`` (checked by hand:
    the robot was then never trapped, ``log.trapped == [None]``: no crossing, no event).
    """
    lam = 0.1
    x_crit = brentq(lambda x: x - lam / (x - 1.5) ** 2, 1.6, 3.0)
    sc = Scenario(
        name="starts",
        robots=(RobotSpec("robot1", (x_crit, 0.0), (0.0, 0.0), StationaryTarget((0.0, 0.0))),),
        discs=(DiscSpec((1.0, 0.0), 0.5),),
        controller=ControllerSpec(K=2.0),
        field=FieldSpec(kind="paper", lam=lam, grad_tolerance=0.05),
        simulation=SimulationSpec(mode="ideal", h=1e-3, horizon=1.0),
    )
    res, segments, log = _run(sc)
    assert log.trapped[0] == 0.0 and all(modes.trapped[0] for _, _, _, modes in segments)
    tr = res.robot("robot1")
    assert np.all(tr.beta_r == 0.0) and np.max(np.abs(tr.position[:, 0] - x_crit)) < 1e-9
    assert res.metrics["robot1"]["status"] == "trapped" and res.events["robot1"]["trapped_time"] == 0.0
