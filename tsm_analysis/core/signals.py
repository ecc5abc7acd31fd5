"""The signal table: every per-robot signal of a simulation, named once.

Each engine records, for every robot ``R``, the signals listed here, in this
order, and every label, record width and offset in the project is derived
from this table (the closed loop's output labels ``R_p[0]``, ``R_u_theta``,
the controller block's outputs, the batch engine's record layout, the
attributes of :class:`~tsm_analysis.results.RobotTrace`). A signal has one
spelling everywhere: its ``name`` is the label stem and, for the controller's
diagnostics, also the field of :class:`~tsm_analysis.core.tsm.ControlOutput`.

=================  =====  ======================================================
group              width  signals
=================  =====  ======================================================
``plant``          2, 1   ``p`` position, ``v`` velocity; ``halted``
``target``         2      ``target_p``, ``target_v``, ``target_a``: the true target
``controller``     2, 1   ``a`` command; ``r``, ``S1``, ``S2``, ``u_r``,
                          ``u_theta``, ``beta_r``, ``beta_theta``, ``L``,
                          ``grad_L`` (``|grad L|``), ``clearance``, ``halt_at``
``estimator``      2, 1   ``est_p``, ``est_v``, ``est_a``, ``est_var_p``,
                          ``est_var_v``, ``est_var_a``, ``meas_z``; ``meas_valid``
``filter``         2, 1   ``a_nom`` the controller's command; ``cbf_slack``,
                          ``cbf_infeasible``
=================  =====  ======================================================

The estimator group is present only for a robot with a Kalman filter, the
filter group only in a scene with a safety filter (``[controller.filter]``),
whose ``a`` and ``halt_at`` are then the filter's: the command the plant
gets and the contact test along the step it makes.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple


class Signal(NamedTuple):
    """One per-robot signal.

    Attributes
    ----------
    name : str
        Label stem: the closed loop labels it ``{robot}_{name}`` (scalar) or
        ``{robot}_{name}[0]``, ``{robot}_{name}[1]`` (planar vector).
    width : int
        1 (scalar) or 2 (planar vector, fixed frame).
    group : str
        ``plant``, ``target``, ``controller``, ``estimator``, ``sensor`` or
        ``filter``: the block that produces it.
    port : str
        The producing block's output name (``p`` of the plant, ``u_theta``
        of the controller, ``var_p`` of the Kalman filter, ...).
    attribute : str
        Attribute of the per-robot trace (:class:`~tsm_analysis.results.RobotTrace`
        or :class:`~tsm_analysis.results.EstimateTrace`) and, for the
        controller, of :class:`~tsm_analysis.core.tsm.ControlOutput`.
    description : str
        What it is, with its unit where it has one.
    """

    name: str
    width: int
    group: str
    port: str
    attribute: str
    description: str


PLANT: tuple[Signal, ...] = (
    Signal("p", 2, "plant", "p", "position", "robot position"),
    Signal("v", 2, "plant", "v", "velocity", "robot velocity"),
    Signal("halted", 1, "plant", "halted", "halted", "1 once the robot has stopped (contact or divergence), else 0"),
)
TARGET: tuple[Signal, ...] = (
    Signal("target_p", 2, "target", "p", "target_position", "true target position"),
    Signal("target_v", 2, "target", "v", "target_velocity", "true target velocity"),
    Signal("target_a", 2, "target", "a", "target_acceleration", "true target acceleration"),
)
CONTROLLER: tuple[Signal, ...] = (
    Signal("a", 2, "controller", "a", "acceleration", "commanded acceleration (0 after contact)"),
    Signal("r", 1, "controller", "r", "r", "range to the (estimated) target"),
    Signal("S1", 1, "controller", "S1", "S1", "terminal sliding component r' + beta_r r^(m/n)"),
    Signal("S2", 1, "controller", "S2", "S2", "angular tracking component theta' - beta_theta"),
    Signal("u_r", 1, "controller", "u_r", "u_r", "radial relative acceleration r''"),
    Signal("u_theta", 1, "controller", "u_theta", "u_theta", "angular relative acceleration theta''"),
    Signal("beta_r", 1, "controller", "beta_r", "beta_r", "terminal sliding parameter"),
    Signal("beta_theta", 1, "controller", "beta_theta", "beta_theta", "angular tracking parameter"),
    Signal("L", 1, "controller", "L", "L", "potential L at the robot (0 without one)"),
    Signal("grad_L", 1, "controller", "grad_L", "grad_L", "|grad L| at the robot (0 without a potential)"),
    Signal("clearance", 1, "controller", "clearance", "clearance", "smallest clearance to an obstacle"),
    Signal(
        "halt_at",
        1,
        "controller",
        "halt_at",
        "halt_at",
        "where the robot stops in the coming step: 0-1 on contact, -1 diverged, 2 goes on",
    ),
)
ESTIMATOR: tuple[Signal, ...] = (
    Signal("est_p", 2, "estimator", "p", "position", "estimated target position"),
    Signal("est_v", 2, "estimator", "v", "velocity", "estimated target velocity"),
    Signal("est_a", 2, "estimator", "a", "acceleration", "estimated target acceleration (0 for kf-cv)"),
    Signal("est_var_p", 2, "estimator", "var_p", "var_position", "variance of the position estimate"),
    Signal("est_var_v", 2, "estimator", "var_v", "var_velocity", "variance of the velocity estimate"),
    Signal("est_var_a", 2, "estimator", "var_a", "var_acceleration", "variance of the acceleration estimate"),
    Signal("meas_z", 2, "sensor", "z", "measurement", "measured target position (0 during drop-outs)"),
    Signal("meas_valid", 1, "sensor", "valid", "valid", "1 measured, 0 drop-out"),
)
FILTER: tuple[Signal, ...] = (
    Signal("a_nom", 2, "filter", "u_nom", "nominal_acceleration", "the controller's command, before the safety filter"),
    Signal(
        "cbf_slack", 1, "filter", "slack", "slack",
        "largest slack a softened barrier condition needed (0: the programme was feasible)",
    ),
    Signal("cbf_infeasible", 1, "filter", "infeasible", "infeasible", "1 where no command met every barrier condition"),
)  # fmt: skip

#: What the batch engine records per robot: the plant and the controller
#: (the target's motion is known before stepping and joined in afterwards).
RECORDED: tuple[Signal, ...] = PLANT + CONTROLLER

#: Spellings used before the signal table, accepted with a DeprecationWarning
#: by :meth:`tsm_analysis.results.SimulationResult.signal` for one release.
OLD_NAMES: dict[str, str] = {
    "u_th": "u_theta",
    "b_r": "beta_r",
    "b_th": "beta_theta",
}


def robot_signals(estimator: bool = False, safety_filter: bool = False) -> tuple[Signal, ...]:
    """Every signal of one robot, in the closed loop's output order.

    Parameters
    ----------
    estimator : bool
        Whether the robot runs a Kalman filter (then the estimator group follows).
    safety_filter : bool
        Whether a safety filter sits after its controller (then the filter group follows).

    Returns
    -------
    tuple of Signal
        Plant, target, controller, the estimator group if `estimator`, the
        filter group if `safety_filter`.
    """
    return PLANT + TARGET + CONTROLLER + (ESTIMATOR if estimator else ()) + (FILTER if safety_filter else ())


def expand(signals: Sequence[Signal], attr: str = "name") -> list[str]:
    """Component labels of `signals`: ``x`` for a scalar, ``x[0], x[1]`` for a vector.

    Parameters
    ----------
    signals : sequence of Signal
        Signals in order.
    attr : {'name', 'port'}
        Which spelling to expand.

    Returns
    -------
    list of str
        One label per component.
    """
    out: list[str] = []
    for s in signals:
        stem = getattr(s, attr)
        out += [stem] if s.width == 1 else [f"{stem}[{i}]" for i in range(s.width)]
    return out


def width(signals: Sequence[Signal]) -> int:
    """Number of components of `signals`.

    Parameters
    ----------
    signals : sequence of Signal
        Signals.

    Returns
    -------
    int
        The sum of their widths.
    """
    return sum(s.width for s in signals)


def offsets(signals: Sequence[Signal]) -> dict[str, slice]:
    """Where each signal sits in a row of components laid out in `signals` order.

    Parameters
    ----------
    signals : sequence of Signal
        Signals in order.

    Returns
    -------
    dict
        Signal name -> slice of its components.
    """
    out, start = {}, 0
    for s in signals:
        out[s.name] = slice(start, start + s.width)
        start += s.width
    return out


def robot_signal_labels(name: str, estimator: bool = False, safety_filter: bool = False) -> list[str]:
    """Closed-loop output labels of robot `name`, in output order.

    Parameters
    ----------
    name : str
        Robot name.
    estimator : bool
        Whether the robot runs a Kalman filter.
    safety_filter : bool
        Whether a safety filter follows its controller.

    Returns
    -------
    list of str
        ``{name}_{label}`` for every component of :func:`~tsm_analysis.core.signals.robot_signals`.
    """
    return [f"{name}_{label}" for label in expand(robot_signals(estimator, safety_filter))]


__all__ = [
    "CONTROLLER",
    "ESTIMATOR",
    "FILTER",
    "OLD_NAMES",
    "PLANT",
    "RECORDED",
    "TARGET",
    "Signal",
    "expand",
    "offsets",
    "robot_signal_labels",
    "robot_signals",
    "width",
]
