"""Closed-loop behaviour against the theory, and the defined outcomes of degenerate cases."""

import dataclasses

import numpy as np
import pytest

from tsm_analysis import load_scenario, simulate


@pytest.fixture(scope="module")
def disc_runs():
    base = load_scenario("disc")
    return {
        kind: simulate(base.replace(field=dataclasses.replace(base.field, kind=kind)))
        for kind in ("paper", "corrected")
    }


def test_outputs_are_finite_and_the_result_converts_to_pandas(disc_runs):
    result = disc_runs["paper"]
    assert np.all(np.isfinite(result.outputs))
    frame = result.to_pandas()
    # As python-control's TimeResponseData.to_pandas(): time first, as a column.
    assert list(frame.columns[:2]) == ["time", result.output_labels[0]] and len(frame) == len(result.time)
    assert np.array_equal(frame["time"], result.time) and np.array_equal(frame["robot1_S1"], result.signal("robot1_S1"))
    by_time = result.to_pandas(index="time")
    assert by_time.index.name == "time" and "time" not in by_time.columns
    with pytest.raises(ValueError, match="index"):
        result.to_pandas(index="rows")
    metrics = result.metrics_frame()
    assert list(metrics.index) == ["robot1"] and metrics.loc["robot1", "status"] == "trapped"


def test_plot_draws_the_default_panels_from_the_robot_signals(disc_runs):
    """result.plot(): position, range (log), S and controls per robot, drawn from the signals themselves."""
    import matplotlib.pyplot as plt

    result = disc_runs["paper"]
    fig, axes = result.plot()
    assert axes.shape == (4, 1) and axes[0, 0].get_title() == "robot1"
    assert axes[1, 0].get_yscale() == "log"
    x, y = (line.get_ydata() for line in axes[0, 0].lines)
    assert np.array_equal(x, result.signal("robot1_p[0]")) and np.array_equal(y, result.signal("robot1_p[1]"))
    assert np.array_equal(axes[2, 0].lines[0].get_ydata(), result.signal("robot1_S1"))
    assert [line.get_label() for line in axes[3, 0].lines] == ["u_r", "u_theta"]
    plt.close(fig)
    fig, axes = result.plot(signals=["r"], robots=["robot1"])
    assert axes.shape == (1, 1)
    assert np.allclose(axes[0, 0].lines[0].get_ydata(), np.maximum(result.signal("robot1_r"), 1e-12))
    plt.close(fig)
    with pytest.raises(ValueError, match="signals"):
        result.plot(signals=["speed"])


def test_a_vector_signal_is_addressable_by_its_base_name(disc_runs):
    result = disc_runs["paper"]
    p = result.signal("robot1_p")
    assert p.shape == (2, len(result.time))
    assert np.array_equal(p[0], result.signal("robot1_p[0]")) and np.array_equal(p[1], result.signal("robot1_p[1]"))
    with pytest.raises(KeyError, match="robot1_nothing"):
        result.signal("robot1_nothing")
