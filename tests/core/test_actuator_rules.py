"""The actuator's delay line (``core.actuator.delay_shift``) on one robot and on a stack."""

from __future__ import annotations

import numpy as np

from tsm_analysis.core.actuator import delay_shift


def test_the_delay_line_shifts_by_one_sample():
    """The oldest command comes out, the new one goes in at the end, as floats."""
    out, line = delay_shift([[1, 2], [3, 4]], [5, 6])
    assert out.dtype == float and line.dtype == float
    np.testing.assert_array_equal(out, [1.0, 2.0])
    np.testing.assert_array_equal(line, [[3.0, 4.0], [5.0, 6.0]])


def test_a_stack_of_delay_lines_shifts_each_along_its_own_samples():
    """Buffers (N, k, 2) and commands (N, 2): each robot's line shifts on its sample axis."""
    buf = np.arange(12.0).reshape(2, 3, 2)
    out, line = delay_shift(buf, [[100.0, 101.0], [200.0, 201.0]])
    np.testing.assert_array_equal(out, [[0.0, 1.0], [6.0, 7.0]])
    assert line.shape == (2, 3, 2)
    np.testing.assert_array_equal(line[0], [[2.0, 3.0], [4.0, 5.0], [100.0, 101.0]])
    np.testing.assert_array_equal(line[1], [[8.0, 9.0], [10.0, 11.0], [200.0, 201.0]])
