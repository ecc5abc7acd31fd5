"""Receding-horizon nonlinear MPC of one robot: the optimiser a researcher would reach for, by CasADi.

Every ``step`` seconds the planner solves, with IPOPT through CasADi, for the
commands ``u_0 .. u_{N-1}`` of the robot's point mass over ``N`` steps of
``step`` (the exact zero-order-hold step of ``p'' = u``)::

    min  sum_{k=1}^{N} w_p |p_k - t_k|^2 + w_v |v_k - t'_k|^2  +  w_N (|p_N - t_N|^2 + |v_N - t'_N|^2)
         + w_u sum_{k=0}^{N-1} |u_k|^2
    s.t. every wall:  n . p_k >= n . q + margin
         every disc:  |p_k - c|^2 >= (rho + margin)^2          (k = 1 .. N)
         the others:  |p_k - c_k|^2 >= (rho + margin)^2,  c_k = c + k step c'
         the bound:   |u_k|^2 <= u_max^2 (norm) or |u_k,j| <= u_max (axis), when the robot has one

predicting its target from what the controller sees now (``t_k = t + k step
t' + (k step)^2 t'' / 2``) and the other robots at their present velocity.
It applies ``u_0`` and starts the next solve from the last solution shifted
one step (warm start). The obstacle conditions make the programme
non-convex: IPOPT finds a local solution, and a solve that does not converge
is recorded (``converged = False``) with the best point it reached, never a
NaN.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tsm_analysis.core.obstacles import Obstacles


@dataclass(frozen=True)
class MPCSettings:
    """The MPC's horizon, weights and margin.

    Parameters
    ----------
    horizon : int
        Steps ``N`` of the prediction, >= 1.
    step : float
        Seconds per prediction step, > 0; the planner re-solves this often.
    position_weight, velocity_weight, control_weight, terminal_weight : float
        ``w_p``, ``w_v``, ``w_u``, ``w_N``, >= 0 (``w_u > 0``).
    margin : float
        Extra clearance the constraints ask for, >= 0. The programme checks
        the clearance at its knots only, ``step`` apart; between them the
        robot's path bends and the held command starts a sample late, so
        with no margin a plan that grazes a disc at two knots cuts into it.
    max_iterations : int
        IPOPT's iteration limit per solve.
    """

    horizon: int = 20
    step: float = 0.05
    position_weight: float = 10.0
    velocity_weight: float = 1.0
    control_weight: float = 0.1
    terminal_weight: float = 50.0
    margin: float = 0.1
    max_iterations: int = 200


class MPCSolution(NamedTuple):
    """One solve.

    Attributes
    ----------
    command : ndarray
        ``u_0``, ``(2,)``.
    converged : bool
        IPOPT reported success.
    cost : float
        The objective at the returned point.
    iterations : int
        IPOPT's iterations.
    """

    command: NDArray
    converged: bool
    cost: float
    iterations: int


class MPCPlanner:
    """The programme of one robot, built once and solved at every planning instant.

    Parameters
    ----------
    obstacles : Obstacles
        What the robot sees (one robot's arrays, no batch axes).
    settings : MPCSettings
        Horizon, weights, margin.
    u_max : float, optional
        The actuator bound (None: none).
    bound : {'norm', 'axis'}
        Its shape.
    """

    def __init__(
        self, obstacles: Obstacles, settings: MPCSettings, u_max: float | None = None, bound: str = "norm"
    ) -> None:
        import casadi as ca

        self.settings = settings
        N, dt = settings.horizon, settings.step
        opti = ca.Opti()
        U = opti.variable(2, N)
        x0 = opti.parameter(4)
        target = opti.parameter(6)  # position, velocity, acceleration of the target now
        nm = obstacles.n_mobile
        others = opti.parameter(4, max(nm, 1))
        P, V = [x0[0:2]], [x0[2:4]]
        for k in range(N):
            P.append(P[-1] + dt * V[-1] + 0.5 * dt * dt * U[:, k])
            V.append(V[-1] + dt * U[:, k])
        cost = 0
        walls = [
            (np.asarray(n, float), float(np.dot(q, n)))
            for q, n in zip(obstacles.wall_points, obstacles.wall_normals, strict=True)
        ]
        discs = [
            (np.asarray(c, float), float(r)) for c, r in zip(obstacles.disc_centres, obstacles.disc_radii, strict=True)
        ]
        for k in range(1, N + 1):
            tau = k * dt
            tk = target[0:2] + tau * target[2:4] + 0.5 * tau * tau * target[4:6]
            tvk = target[2:4] + tau * target[4:6]
            cost += settings.position_weight * ca.sumsqr(P[k] - tk) + settings.velocity_weight * ca.sumsqr(V[k] - tvk)
            if k == N:
                cost += settings.terminal_weight * (ca.sumsqr(P[k] - tk) + ca.sumsqr(V[k] - tvk))
            for n, offset in walls:
                opti.subject_to(ca.dot(ca.DM(n), P[k]) >= offset + settings.margin)
            for c, rad in discs:
                opti.subject_to(ca.sumsqr(P[k] - ca.DM(c)) >= (rad + settings.margin) ** 2)
            for j in range(nm):
                ck = others[0:2, j] + tau * others[2:4, j]
                opti.subject_to(ca.sumsqr(P[k] - ck) >= (float(obstacles.mobile_radii[j]) + settings.margin) ** 2)
        cost += settings.control_weight * ca.sumsqr(U)
        if u_max is not None:
            for k in range(N):
                if bound == "axis":
                    opti.subject_to(opti.bounded(-u_max, U[:, k], u_max))
                else:
                    opti.subject_to(ca.sumsqr(U[:, k]) <= u_max**2)
        opti.minimize(cost)
        opti.solver(
            "ipopt",
            {"print_time": False},
            {"print_level": 0, "sb": "yes", "max_iter": settings.max_iterations, "tol": 1e-8},
        )
        self._opti, self._U, self._x0, self._target, self._others = opti, U, x0, target, others
        self._cost = cost
        self._guess = np.zeros((2, N))
        self.n_mobile = nm

    def solve(
        self,
        position: ArrayLike,
        velocity: ArrayLike,
        target_position: ArrayLike,
        target_velocity: ArrayLike,
        target_acceleration: ArrayLike,
        mobile_centres: ArrayLike,
        mobile_velocities: ArrayLike,
    ) -> MPCSolution:
        """Solve the programme from the present state, warm-started.

        Parameters
        ----------
        position, velocity : array_like
            The robot now, ``(2,)``.
        target_position, target_velocity, target_acceleration : array_like
            The target now, ``(2,)``.
        mobile_centres, mobile_velocities : array_like
            The other robots now, ``(nm, 2)``.

        Returns
        -------
        MPCSolution
            The first command and how the solve ended.
        """
        opti = self._opti
        opti.set_value(self._x0, np.concatenate([np.ravel(position), np.ravel(velocity)]))
        opti.set_value(
            self._target,
            np.concatenate([np.ravel(target_position), np.ravel(target_velocity), np.ravel(target_acceleration)]),
        )
        others = np.zeros((4, max(self.n_mobile, 1)))
        if self.n_mobile:
            others[0:2] = np.asarray(mobile_centres, dtype=float).reshape(self.n_mobile, 2).T
            others[2:4] = np.asarray(mobile_velocities, dtype=float).reshape(self.n_mobile, 2).T
        opti.set_value(self._others, others)
        opti.set_initial(self._U, self._guess)
        try:
            sol = opti.solve()
            U, converged, cost = np.array(sol.value(self._U)), True, float(sol.value(self._cost))
            iterations = int(sol.stats()["iter_count"])
        except RuntimeError:
            U = np.array(opti.debug.value(self._U))
            converged, cost = False, float(opti.debug.value(self._cost))
            iterations = int(opti.stats()["iter_count"])
        U = np.where(np.isfinite(U), U, 0.0).reshape(2, -1)
        self._guess = np.concatenate([U[:, 1:], U[:, -1:]], axis=1)
        return MPCSolution(U[:, 0].copy(), converged, cost, iterations)


__all__ = ["MPCPlanner", "MPCSettings", "MPCSolution"]
