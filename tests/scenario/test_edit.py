import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from tsm_analysis.paper.examples import example_scenario
from tsm_analysis.scenario.edit import scale_lengths
from tsm_analysis.scenario.plan import robot_field


@given(st.floats(0.25, 4.0), st.floats(-3.0, 3.0), st.floats(-3.0, 3.0))
def test_scale_lengths_keeps_the_descent_direction(factor, x, y):
    base = example_scenario("7.2", "paper")
    scaled = scale_lengths(base, factor)
    p = np.array([x, y])
    t = np.asarray(base.robots[0].target(0.3).position)
    other = np.array([[0.7, -2.2]])
    assume(np.hypot(x, y) > 0.8 and np.hypot(x - 0.7, y + 2.2) > 0.6)
    g0 = robot_field(base, 0).potential.evaluate(p, t, other)
    g1 = robot_field(scaled, 0).potential.evaluate(factor * p, factor * t, factor * other)
    d0 = g0.gradient / np.linalg.norm(g0.gradient)
    d1 = g1.gradient / np.linalg.norm(g1.gradient)
    assert np.allclose(d0, d1, atol=1e-9)
    assert scaled.simulation.capture_radius == pytest.approx(factor * base.simulation.capture_radius)
    with pytest.raises(ValueError, match="factor"):
        scale_lengths(base, 0.0)
