"""The signal table's derived labels, widths and offsets (``core.signals``) on hand-written layouts."""

from __future__ import annotations

from tsm_analysis.core.signals import (
    CONTROLLER,
    ESTIMATOR,
    PLANT,
    TARGET,
    Signal,
    expand,
    offsets,
    robot_signal_labels,
    robot_signals,
    width,
)

P = Signal("p", 2, "plant", "pos", "position", "")
R = Signal("r", 1, "controller", "range", "r", "")
A = Signal("a", 2, "controller", "acc", "acceleration", "")


def test_expand_names_each_component():
    """A scalar keeps its stem, a vector gets [0] and [1]; attr picks the port's spelling instead."""
    assert expand([P, R, A]) == ["p[0]", "p[1]", "r", "a[0]", "a[1]"]
    assert expand([P, R], attr="port") == ["pos[0]", "pos[1]", "range"]
    assert expand([]) == []


def test_width_and_offsets_follow_the_order():
    """width sums the widths; offsets give each signal the slice of its components in order."""
    assert width([P, R, A]) == 5 and width([]) == 0
    assert offsets([P, R, A]) == {"p": slice(0, 2), "r": slice(2, 3), "a": slice(3, 5)}
    assert offsets([R, P]) == {"r": slice(0, 1), "p": slice(1, 3)}


def test_robot_signals_and_labels():
    """A robot's signals are plant, target, controller, then the estimator group only with a filter."""
    assert robot_signals() == PLANT + TARGET + CONTROLLER
    assert robot_signals(estimator=True) == PLANT + TARGET + CONTROLLER + ESTIMATOR
    labels = robot_signal_labels("robot2")
    assert labels[:5] == ["robot2_p[0]", "robot2_p[1]", "robot2_v[0]", "robot2_v[1]", "robot2_halted"]
    assert labels[-1] == "robot2_halt_at" and len(labels) == width(PLANT + TARGET + CONTROLLER)
    with_filter = robot_signal_labels("R", estimator=True)
    assert with_filter[-1] == "R_meas_valid" and len(with_filter) == len(labels) + width(ESTIMATOR)
