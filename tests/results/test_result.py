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
    assert frame.index.name == "time" and "robot1_S1" in frame.columns and len(frame) == len(result.time)
    metrics = result.metrics_frame()
    assert list(metrics.index) == ["robot1"] and metrics.loc["robot1", "status"] == "trapped"
