import control as ct
import numpy as np
import pytest

from tsm_analysis.blocks.measurement import MEASUREMENT_OUTPUTS, measurement_block
from tsm_analysis.core.sensor import noise_sequence


def _respond(block, U, h, steps):
    T = np.arange(steps + 1) * h
    return ct.input_output_response(block, T, U)


def test_noise_is_the_seeded_sequence_indexed_by_step():
    h, steps, std = 0.01, 50, 0.2
    block = measurement_block(std, 4, h, steps, name="meas")
    assert block.output_labels == MEASUREMENT_OUTPUTS and block.input_labels == ["tp[0]", "tp[1]"]
    truth = np.vstack([np.linspace(0, 1, steps + 1), np.full(steps + 1, 2.0)])
    resp = _respond(block, truth, h, steps)
    expected = truth + std * noise_sequence(4, steps).T
    np.testing.assert_array_equal(resp.outputs[:2], expected)
    np.testing.assert_array_equal(resp.outputs[2], 1.0)
    other = _respond(measurement_block(std, 5, h, steps), truth, h, steps)
    assert not np.array_equal(other.outputs[:2], resp.outputs[:2])


def test_time_windows_drop_measurements():
    h, steps = 0.01, 40
    block = measurement_block(0.1, 0, h, steps, windows=[(0.1, 0.2)])
    resp = _respond(block, np.ones((2, steps + 1)), h, steps)
    valid = resp.outputs[2]
    t = resp.time
    np.testing.assert_array_equal(valid, np.where((t >= 0.1 - 1e-9) & (t < 0.2 - 1e-9), 0.0, 1.0))
    assert np.all(resp.outputs[:2, valid == 0] == 0.0)  # no NaN on the wire


def test_line_of_sight_through_a_disc():
    h, steps = 0.1, 20
    block = measurement_block(0.0, 0, h, steps, disc_centres=[[0.0, 0.0]], disc_radii=[1.0])
    assert block.input_labels == ["tp[0]", "tp[1]", "p[0]", "p[1]"]
    # The target slides from y = 3 to y = -3 at x = 2, the observer sits at (-3, 0).
    ty = np.linspace(3.0, -3.0, steps + 1)
    U = np.vstack([np.full(steps + 1, 2.0), ty, np.full(steps + 1, -3.0), np.zeros(steps + 1)])
    valid = _respond(block, U, h, steps).outputs[2]
    # blocked while the segment passes within 1 of the origin: 3 |y| / sqrt(25 + y^2) < 1, so |y| < 5 / sqrt(8)
    np.testing.assert_array_equal(valid == 0.0, np.abs(ty) < 5.0 / np.sqrt(8.0))
    assert valid.min() == 0.0 and valid.max() == 1.0


def test_first_pass_and_bad_arguments():
    block = measurement_block(0.1, 0, 0.01, 10, disc_centres=[[0.0, 0.0]], disc_radii=[1.0])
    y = block._out(0.0, np.zeros(0), np.zeros(4))
    assert np.all(np.isfinite(y))
    with pytest.raises(ValueError, match="std"):
        measurement_block(-0.1, 0, 0.01, 10)
