"""The estimator's one-sample step (``core.kalman.filter_step``) against filterpy, case by case."""

from __future__ import annotations

import numpy as np
import pytest
from filterpy.kalman import predict, update

from tsm_analysis.core.kalman import filter_step, initial_covariance, motion_model

MODEL = motion_model("kf-cv", 0.1, 0.5, 0.2)
P0 = initial_covariance("kf-cv", 0.2, 1.5, 0.0)
X = np.array([1.0, -2.0, 0.5, 0.25])
P = np.diag([0.3, 0.2, 0.9, 0.7]) + 0.05
Z = np.array([1.2, -1.7])


def _predicted(x, P):
    return predict(np.asarray(x, float), np.asarray(P, float), MODEL.F, MODEL.Q)


def _updated(x, P, z):
    x1, P1 = update(np.asarray(x, float), np.asarray(P, float), z, MODEL.R, MODEL.H)
    return x1, P1


def test_an_initialised_filter_outputs_its_prior_then_updates_and_predicts():
    """Initialised and valid: the output is the prior; the next prior is predict(update(prior, z))."""
    out = filter_step(X, P, True, Z, True, MODEL, P0)
    np.testing.assert_allclose(out.mean, X)
    np.testing.assert_allclose(out.covariance, P)
    want_x, want_P = _predicted(*_updated(X, P, Z))
    np.testing.assert_allclose(out.next_mean, want_x, rtol=1e-12)
    np.testing.assert_allclose(out.next_covariance, want_P, rtol=1e-12)
    assert bool(out.next_init)


def test_the_first_valid_measurement_initialises_the_filter():
    """Not initialised and valid: the output is (z, 0, 0) with P0, and that posterior is predicted."""
    out = filter_step(X, P, False, Z, True, MODEL, P0)
    np.testing.assert_allclose(out.mean, [1.2, -1.7, 0.0, 0.0])
    np.testing.assert_allclose(out.covariance, P0)
    want_x, want_P = _predicted([1.2, -1.7, 0.0, 0.0], P0)
    np.testing.assert_allclose(out.next_mean, want_x, rtol=1e-12)
    np.testing.assert_allclose(out.next_covariance, want_P, rtol=1e-12)
    assert bool(out.next_init)


@pytest.mark.parametrize(("z", "valid"), [(Z, False), (np.array([np.nan, 1.0]), True), (np.array([1.0, np.nan]), True)])
def test_a_dropout_before_initialisation_keeps_the_state(z, valid):
    """Not initialised and no measurement (flagged, or NaN): the state is kept and output, still uninitialised."""
    out = filter_step(X, P, False, z, valid, MODEL, P0)
    for got, want in ((out.mean, X), (out.covariance, P), (out.next_mean, X), (out.next_covariance, P)):
        np.testing.assert_array_equal(got, want)
    assert not bool(out.next_init)


@pytest.mark.parametrize(("z", "valid"), [(Z, False), (np.array([np.nan, np.nan]), True)])
def test_a_dropout_after_initialisation_only_predicts(z, valid):
    """Initialised and no measurement: the output is the prior, the next prior is predict(prior), no update."""
    out = filter_step(X, P, True, z, valid, MODEL, P0)
    np.testing.assert_allclose(out.mean, X)
    np.testing.assert_allclose(out.covariance, P)
    want_x, want_P = _predicted(X, P)
    np.testing.assert_allclose(out.next_mean, want_x, rtol=1e-12)
    np.testing.assert_allclose(out.next_covariance, want_P, rtol=1e-12)
    assert bool(out.next_init)


def test_a_stack_of_filters_takes_each_case_at_once():
    """Four filters in one call, one per case, each gets the result it gets alone."""
    x = np.stack([X, X + 1.0, X - 1.0, 2.0 * X])
    Ps = np.stack([P, 2.0 * P, P, 0.5 * P])
    init = np.array([True, False, False, True])
    z = np.stack([Z, Z + 0.5, Z, Z - 0.5])
    valid = np.array([True, True, False, False])
    out = filter_step(x, Ps, init, z, valid, MODEL, P0)
    for k in range(4):
        one = filter_step(x[k], Ps[k], init[k], z[k], valid[k], MODEL, P0)
        for got, want in zip(out, one, strict=True):
            np.testing.assert_allclose(got[k], want, rtol=1e-12, atol=1e-15)
    np.testing.assert_array_equal(out.next_init, [True, True, False, True])
