"""Actuator stages as python-control systems (the math: :mod:`tsm_analysis.core.actuator`).

Each stage is its own block with inputs ``u[0], u[1]`` and outputs ``y[0],
y[1]``, wired in :data:`~tsm_analysis.core.actuator.ACTUATOR_STAGES` order
between the controller's ``a`` and the plant's ``a``::

    R_delay.u <- R_ctrl.a;  R_lag.u <- R_delay.y;  R_rate.u <- R_lag.y;
    R_saturation.u <- R_rate.y;  R.a <- R_saturation.y

(only the stages the scene asks for). :func:`actuator_blocks` builds the
chain from a scene's :class:`~tsm_analysis.scenario.ActuatorSpec`.
"""

from __future__ import annotations

import control as ct
import numpy as np

from tsm_analysis.core.actuator import delay_shift, lag_factor, lag_rate, lag_step, rate_limit, saturate

STAGE_INPUTS = ["u[0]", "u[1]"]
STAGE_OUTPUTS = ["y[0]", "y[1]"]


def saturation_block(
    u_max: float, kind: str = "norm", name: str = "saturation", dt: float = 0.0
) -> ct.NonlinearIOSystem:
    """A static saturation ``|y| <= u_max`` (:func:`~tsm_analysis.core.actuator.saturate`).

    Parameters
    ----------
    u_max : float
        The bound, > 0.
    kind : {'norm', 'axis'}
        Of the vector's norm or of each axis.
    name : str
        System name.
    dt : float
        Time base of the loop (a static block must be given it).

    Returns
    -------
    control.NonlinearIOSystem
        Inputs ``u[0], u[1]``, outputs ``y[0], y[1]``, no state.
    """

    def output(t, x, u, params):
        return saturate(u[:2], u_max, kind)

    return ct.nlsys(None, output, inputs=STAGE_INPUTS, outputs=STAGE_OUTPUTS, dt=dt, name=name)


def rate_limit_block(rate_max: float, h: float, name: str = "rate") -> ct.NonlinearIOSystem:
    """A sampled rate limit ``|y_k - y_(k-1)| <= rate_max h`` (:func:`~tsm_analysis.core.actuator.rate_limit`).

    Parameters
    ----------
    rate_max : float
        Largest rate of change of the acceleration, > 0.
    h : float
        Sample time (the block is discrete).
    name : str
        System name.

    Returns
    -------
    control.NonlinearIOSystem
        Inputs ``u``, outputs ``y``, states ``y_prev[0], y_prev[1]`` (the
        last output; start them at 0).
    """
    step = rate_max * h

    def output(t, x, u, params):
        return rate_limit(u[:2], x[:2], step)

    def update(t, x, u, params):
        return output(t, x, u, params)

    states = ["y_prev[0]", "y_prev[1]"]
    return ct.nlsys(update, output, inputs=STAGE_INPUTS, outputs=STAGE_OUTPUTS, states=states, dt=h, name=name)


def lag_block(tau: float, name: str = "lag", dt: float = 0.0) -> ct.NonlinearIOSystem:
    """A first-order lag of time constant ``tau``, sampled or continuous.

    Parameters
    ----------
    tau : float
        Time constant, > 0.
    name : str
        System name.
    dt : float
        ``h > 0``: the discrete pole ``exp(-h / tau)``
        (:func:`~tsm_analysis.core.actuator.lag_step`); 0: ``x' = (u - x) / tau``.

    Returns
    -------
    control.NonlinearIOSystem
        Inputs ``u``, outputs ``y`` (the state: no direct feedthrough),
        states ``x[0], x[1]`` (start them at 0).
    """
    if dt:
        factor = lag_factor(tau, dt)

        def update(t, x, u, params):
            return lag_step(x[:2], u[:2], factor)
    else:

        def update(t, x, u, params):
            return lag_rate(x[:2], u[:2], tau)

    def output(t, x, u, params):
        return np.asarray(x[:2], dtype=float)

    states = ["x[0]", "x[1]"]
    return ct.nlsys(update, output, inputs=STAGE_INPUTS, outputs=STAGE_OUTPUTS, states=states, dt=dt, name=name)


def delay_block(samples: int, h: float, name: str = "delay") -> ct.NonlinearIOSystem:
    """A delay of ``samples`` steps: ``y_k = u_(k - samples)`` (:func:`~tsm_analysis.core.actuator.delay_shift`).

    Parameters
    ----------
    samples : int
        The delay ``k >= 1`` in samples.
    h : float
        Sample time.
    name : str
        System name.

    Returns
    -------
    control.NonlinearIOSystem
        Inputs ``u``, outputs ``y``, states ``buf{j}[i]`` (the last ``k``
        commands, oldest first; start them at 0).
    """
    k = int(samples)

    def output(t, x, u, params):
        return np.asarray(x[:2], dtype=float)

    def update(t, x, u, params):
        _, line = delay_shift(np.reshape(x, (k, 2)), u[:2])
        return line.ravel()

    states = [f"buf{j}[{i}]" for j in range(k) for i in (0, 1)]
    return ct.nlsys(update, output, inputs=STAGE_INPUTS, outputs=STAGE_OUTPUTS, states=states, dt=h, name=name)


def actuator_stage_names(robot: str, actuator) -> list[tuple[str, str]]:
    """The stages a robot's actuator has, in order, with their block names.

    Parameters
    ----------
    robot : str
        The robot's name ``R``.
    actuator : ActuatorSpec
        The scene's actuator of that robot.

    Returns
    -------
    list of (stage, block name)
        ``('delay', 'R_delay')``, ``('lag', 'R_lag')``, ``('rate_max',
        'R_rate')``, ``('u_max', 'R_saturation')``, for the stages set.
    """
    names = {"delay": "delay", "lag": "lag", "rate_max": "rate", "u_max": "saturation"}
    return [(stage, f"{robot}_{names[stage]}") for stage in actuator.stages]


def actuator_blocks(robot: str, actuator, dt: float) -> list[ct.NonlinearIOSystem]:
    """The blocks of a robot's actuator chain, in order (empty for an ideal actuator).

    Parameters
    ----------
    robot : str
        The robot's name.
    actuator : ActuatorSpec
        Its actuator.
    dt : float
        Time base of the loop (delay and rate limit need ``dt = h > 0``).

    Returns
    -------
    list of control.NonlinearIOSystem
        Named as :func:`~tsm_analysis.blocks.actuator.actuator_stage_names` says.
    """
    blocks = []
    for stage, name in actuator_stage_names(robot, actuator):
        if stage == "delay":
            blocks.append(delay_block(actuator.delay, dt, name))
        elif stage == "lag":
            blocks.append(lag_block(actuator.lag, name, dt))
        elif stage == "rate_max":
            blocks.append(rate_limit_block(actuator.rate_max, dt, name))
        else:
            blocks.append(saturation_block(actuator.u_max, actuator.saturation, name, dt))
    return blocks


__all__ = [
    "STAGE_INPUTS",
    "STAGE_OUTPUTS",
    "actuator_blocks",
    "actuator_stage_names",
    "delay_block",
    "lag_block",
    "rate_limit_block",
    "saturation_block",
]
