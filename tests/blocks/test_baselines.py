"""The other methods' blocks: the MPC block's hold and delay, the filter block's two solvers."""

from __future__ import annotations

import numpy as np
import pytest

import tsm_analysis as ta
from tsm_analysis.blocks.baselines import FILTER_OUTPUTS, cbf_filter_block
from tsm_analysis.core.cbf import CBFGains
from tsm_analysis.core.obstacles import Obstacles
from tsm_analysis.core.tsm import TSMGains
from tsm_analysis.scenario.edit import with_method

pytest.importorskip("casadi")


def test_the_mpc_block_holds_each_solve_from_the_next_sample_for_one_planning_step():
    sc = with_method(ta.load_scenario("disc").replace(simulation={"horizon": 0.3}), "mpc", step=0.05)
    res = ta.simulate(sc)
    a = np.stack([res.signal("robot1_a[0]"), res.signal("robot1_a[1]")])
    changes = np.flatnonzero(np.any(np.diff(a, axis=1) != 0.0, axis=0)) + 1
    # 0 until the first solve takes effect at sample 1, then a new command every 50 samples.
    assert np.all(a[:, 0] == 0.0)
    assert list(changes) == [1, 51, 101, 151, 201, 251]


def test_the_mpc_block_refuses_continuous_time():
    from tsm_analysis.blocks.baselines import mpc_controller_block
    from tsm_analysis.core.mpc import MPCSettings

    with pytest.raises(ValueError, match="^dt: the MPC controller is a sampled-data block"):
        mpc_controller_block(Obstacles(), MPCSettings(), TSMGains(), dt=0.0)


def test_the_filter_blocks_solvers_agree_and_the_nominal_passes_through():
    disc = Obstacles(disc_centres=[[0.0, 0.0]], disc_radii=[1.0], disc_lambda=0.1)
    gains = TSMGains(sample_time=1e-3)
    blocks = {s: cbf_filter_block(disc, CBFGains(), gains, u_max=3.0, dt=1e-3, solver=s) for s in ("clarabel", "exact")}
    rng = np.random.default_rng(7)
    active = 0
    for _ in range(50):
        p = rng.uniform(-2.5, 2.5, 2)
        if np.hypot(*p) < 1.05:
            continue
        u = np.concatenate([rng.normal(0, 3, 2), p, rng.normal(0, 1, 2), [2.0]])
        outs = {s: b.output(0.0, [], u) for s, b in blocks.items()}
        np.testing.assert_allclose(outs["clarabel"], outs["exact"], atol=1e-8)
        np.testing.assert_array_equal(outs["exact"][3:5], u[0:2])  # a_nom is the controller's command
        active += bool(np.any(np.abs(outs["exact"][0:2] - u[0:2]) > 1e-9))
    assert active >= 5
    assert blocks["exact"].output_labels == FILTER_OUTPUTS
    with pytest.raises(ValueError, match="^solver: expected one of"):
        cbf_filter_block(disc, CBFGains(), gains, solver="osqp")
