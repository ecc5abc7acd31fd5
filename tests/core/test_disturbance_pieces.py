"""The random disturbance's pieces (``core.disturbance``): directions all round, piece times, defaults."""

from __future__ import annotations

import numpy as np

from tsm_analysis.core.disturbance import disturbance_signal, random_pieces


def test_pieces_point_every_way_and_stay_in_the_disc():
    """4000 pieces: each quadrant holds about a quarter of the directions, and every |d| <= bound."""
    pieces = random_pieces(2.0, 0.5, 7, 1999.75)
    assert pieces.shape == (4000, 2)
    assert np.all(np.hypot(pieces[:, 0], pieces[:, 1]) <= 2.0)
    angle = np.mod(np.arctan2(pieces[:, 1], pieces[:, 0]), 2 * np.pi)
    quarters = np.histogram(angle, bins=4, range=(0, 2 * np.pi))[0] / 4000
    assert np.all(np.abs(quarters - 0.25) < 0.03)
    # Uniform over the disc's area: half the pieces lie beyond 2 / sqrt(2).
    assert abs(np.mean(np.hypot(pieces[:, 0], pieces[:, 1]) > np.sqrt(2.0)) - 0.5) < 0.03


def test_each_piece_holds_for_hold_seconds():
    """Piece j acts on [j hold, (j + 1) hold); the last sample of the horizon gets the last piece."""
    t = np.array([0.0, 0.25, 0.5, 0.75, 1.0])
    d = disturbance_signal("random", t, bound=1.0, hold=0.5, seed=3)
    pieces = random_pieces(1.0, 0.5, 3, 1.0)
    np.testing.assert_array_equal(d, pieces[[0, 0, 1, 1, 2]])


def test_random_defaults_and_an_empty_grid():
    """The defaults are bound 0 (no disturbance), hold 0.5 s and seed 0; an empty grid gives no rows."""
    t = np.linspace(0.0, 2.0, 9)
    np.testing.assert_array_equal(disturbance_signal("random", t), np.zeros((9, 2)))
    d = disturbance_signal("random", t, bound=1.0)
    np.testing.assert_array_equal(d, random_pieces(1.0, 0.5, 0, 2.0)[np.floor(t / 0.5).astype(int)])
    assert disturbance_signal("random", np.zeros(0), bound=1.0).shape == (0, 2)
