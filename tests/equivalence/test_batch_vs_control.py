"""The batch engine against the python-control closed loop (the contract)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st
from strategies import H, scenes

from tsm_analysis.core.signals import robot_signal_labels
from tsm_analysis.engines.batch import group_by_shape, prepare, simulate_batch
from tsm_analysis.engines.control import simulate
from tsm_analysis.scenario import (
    ControllerSpec,
    EstimatorSpec,
    FieldSpec,
    Scenario,
    SimulationSpec,
    load_scenario,
)


def _short(sc: Scenario, horizon: float) -> Scenario:
    return sc.replace(simulation=dataclasses.replace(sc.simulation, h=H, horizon=horizon))


#: What the README states for the random scenes with filters (see _assert_equivalent).
FILTERED_RANDOM = 1e-6


def _assert_equivalent(ref, got) -> None:
    assert got.output_labels == ref.output_labels
    np.testing.assert_array_equal(got.time, ref.time)
    filtered = any(rob.estimator.is_filter for rob in ref.scenario.robots)
    # With a Kalman filter the batch's step and filterpy's round differently (the same maths in
    # another order), and a sensitive loop amplifies that: one drawn scene differed by 1.2e-8
    # m/s, where a 1e-15 relative shift of a start position moves python-control's own run by
    # 1.3e-9.
    tol = FILTERED_RANDOM if filtered else 1e-9
    for name in ref.scenario.robot_names:
        a, b = ref.robot(name), got.robot(name)
        assert np.max(np.abs(a.position - b.position)) <= tol
        assert np.max(np.abs(a.velocity - b.velocity)) <= tol
    if not filtered:
        # Oracle targets: the same arithmetic in the same order, bit for bit.
        np.testing.assert_array_equal(got.outputs, ref.outputs)
        assert got.metrics == ref.metrics
        return
    # Kalman filters: the block runs filterpy (np.dot), the batch core.kalman
    # (einsum): equal to rounding, amplified as above, so float metrics agree to tol.
    for name, metrics in ref.metrics.items():
        for key, value in metrics.items():
            other = got.metrics[name][key]
            if isinstance(value, float) and isinstance(other, float):
                assert math.isclose(other, value, rel_tol=tol, abs_tol=1e-12), (name, key, value, other)
            else:
                assert other == value, (name, key)


@settings(
    max_examples=4,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
    phases=[Phase.explicit, Phase.reuse, Phase.generate],
)
@given(st.lists(scenes(), min_size=2, max_size=3))
def test_batch_equals_python_control_on_random_scenes(batch):
    """Random scenes (walls, discs, two robots, moving targets, Kalman filters with seeded
    noise, drop-outs, line of sight, actuator stages, disturbances) advanced together match
    python-control one by one."""
    results = simulate_batch(batch)
    assert [r.scenario for r in results] == batch
    for sc, got in zip(batch, results, strict=True):
        _assert_equivalent(simulate(sc), got)


def test_paper_scene_with_collision_and_capture_outcomes():
    """Outcomes other than timeout agree too: a robot driven into a wall, one captured."""
    base = load_scenario("paper-7.1")
    fast = base.replace(
        simulation=dataclasses.replace(base.simulation, horizon=0.6),
        robots=(dataclasses.replace(base.robots[0], velocity=(0.0, -9.0)), base.robots[1]),
    )
    near = load_scenario("directionless")
    near = near.replace(
        simulation=dataclasses.replace(near.simulation, horizon=2.0, capture_radius=0.05),
        robots=(dataclasses.replace(near.robots[0], position=(0.3, 0.2)),),
    )
    got = simulate_batch([fast, near])
    assert got[0].metrics["robot1"]["status"] == "collision"
    assert got[1].metrics["robot1"]["status"] == "converged"
    for sc, res in zip([fast, near], got, strict=True):
        _assert_equivalent(simulate(sc), res)


def test_gains_vary_inside_one_group():
    """K, phi, beta_r and lambda differ per scenario yet share one batch, same as alone."""
    base = _short(load_scenario("disc"), 0.4)
    variants = [
        base.replace(controller=ControllerSpec(K=k, switching="sat", phi=phi), field=FieldSpec(lam=lam))
        for k, phi, lam in [(0.5, 0.05, 0.1), (2.0, 0.2, 0.3), (1.0, 0.1, 0.05)]
    ]
    assert len(group_by_shape(variants)) == 1
    # One value per scene, repeated for each robot: (N, R), never an (N, 1) column.
    loop = prepare(variants)
    for name, expected in (("K", [0.5, 2.0, 1.0]), ("phi", [0.05, 0.2, 0.1])):
        value = getattr(loop.gains, name)
        assert value.shape == (3, loop.n_robots) and value.flags.c_contiguous, name
        np.testing.assert_array_equal(value, np.repeat(np.array(expected)[:, None], loop.n_robots, axis=1))
    together = simulate_batch(variants)
    for sc, res in zip(variants, together, strict=True):
        alone = simulate_batch([sc])[0]
        np.testing.assert_array_equal(res.outputs, alone.outputs)
    assert len({float(r.robot("robot1").position[-1, 0]) for r in together}) == 3


def test_hold_law_with_gains_that_differ_inside_one_batch():
    """Captured robots on the hold law, hold radius K-dependent, one batch, equal to python-control."""
    near = load_scenario("directionless")
    scenes_in = [
        near.replace(
            name=f"K{K}",
            controller=ControllerSpec(K=K),
            simulation=SimulationSpec(h=H, horizon=1.2, capture_radius=0.05),
            robots=(dataclasses.replace(near.robots[0], position=(0.05, 0.02)),),
        )
        for K in (1.0, 2.5)
    ]
    assert len(group_by_shape(scenes_in)) == 1
    for sc, res in zip(scenes_in, simulate_batch(scenes_in), strict=True):
        assert np.sum(res.robot("robot1").r < sc.hold_radius) > 100
        _assert_equivalent(simulate(sc), res)


def test_kalman_filters_in_the_batch_match_the_estimator_blocks():
    """cv and ca filters on two robots, a drop-out window and line of sight through a disc."""
    base = _short(load_scenario("paper-7.1"), 0.7)
    e1 = EstimatorSpec(kind="kf-cv", measurement_std=0.02, seed=3, dropout_windows=((0.2, 0.35),), line_of_sight=True)
    e2 = EstimatorSpec(kind="kf-ca", measurement_std=0.05, seed=4, process_noise=2.0)
    both = base.replace(
        robots=(dataclasses.replace(base.robots[0], estimator=e1), dataclasses.replace(base.robots[1], estimator=e2))
    )
    one = base.replace(robots=(base.robots[0], dataclasses.replace(base.robots[1], estimator=e2)))
    got = simulate_batch([both, one])
    plain, filtered = len(robot_signal_labels("r")), len(robot_signal_labels("r", estimator=True))
    assert len(got[0].output_labels) == 2 * filtered and len(got[1].output_labels) == plain + filtered
    valid = got[0].signal("robot1_meas_valid")
    assert not np.all(valid) and np.any(valid)
    for sc, res in zip([both, one], got, strict=True):
        ref = simulate(sc)
        assert np.max(np.abs(ref.outputs - res.outputs)) <= 1e-9
        _assert_equivalent(ref, res)


#: What the README states for filtered scenes: the vectorised filter orders its matrix
#: products differently from filterpy's, so the two engines agree to rounding, not bit for bit.
FILTERED_POSITIONS, FILTERED_RELATIVE = 1e-12, 1e-9


def test_filtered_random_scenes_agree_to_the_stated_rounding():
    from tsm_analysis.studies import fuzz

    checked = 0
    for family in range(40):
        shape = fuzz.draw_shape(11, family)
        if all(e == "oracle" for e in shape.estimators) or shape.horizon > 2.0 or shape.h < 1e-3:
            continue
        sc = fuzz.draw_scene(fuzz.FuzzCase(11, family * fuzz.FAMILY_SIZE))
        (batch,) = simulate_batch([sc])
        ref = simulate(sc)
        rows = [k for k, label in enumerate(ref.output_labels) if label.endswith(("_p[0]", "_p[1]"))]
        assert np.max(np.abs(batch.outputs[rows] - ref.outputs[rows])) <= FILTERED_POSITIONS
        np.testing.assert_allclose(batch.outputs, ref.outputs, rtol=FILTERED_RELATIVE, atol=FILTERED_POSITIONS)
        assert [m["status"] for m in batch.metrics.values()] == [m["status"] for m in ref.metrics.values()]
        checked += 1
        if checked == 3:
            break
    assert checked == 3


def test_every_surface_agrees_with_python_control():
    """Each sliding surface on a two-robot paper scene and near capture, alpha varying inside one batch."""
    from tsm_analysis.theory.family import SURFACES

    paper = _short(load_scenario("paper-7.2"), 0.5)
    near = load_scenario("directionless")
    near = near.replace(
        simulation=dataclasses.replace(near.simulation, horizon=1.0, capture_radius=0.05),
        robots=(dataclasses.replace(near.robots[0], position=(0.3, 0.2)),),
    )
    scenes = []
    for surface in SURFACES:
        for alpha in (0.5, 2.0) if surface == "fast-tsm" else (1.0,):
            for sc in (paper, near):
                scenes.append(sc.replace(controller=dataclasses.replace(sc.controller, surface=surface, alpha=alpha)))
    results = simulate_batch(scenes)
    assert results[4].outputs.tolist() != results[6].outputs.tolist()  # alpha is in force per scene
    for sc, res in zip(scenes, results, strict=True):
        _assert_equivalent(simulate(sc), res)


def test_super_twisting_controllers_agree_with_python_control():
    """The controller block's integrator states against the batch engine's, for every surface that takes the law."""
    paper = _short(load_scenario("paper-7.2"), 0.5)
    scenes = [
        paper.replace(controller=dataclasses.replace(paper.controller, surface=s, switching="super-twisting"))
        for s in ("tsm", "fast-tsm", "linear", "cartesian-tsm")
    ]
    for sc, res in zip(scenes, simulate_batch(scenes), strict=True):
        _assert_equivalent(simulate(sc), res)


def test_the_readme_states_the_tolerances_these_tests_hold():
    from pathlib import Path

    def sci(x: float) -> str:  # 1e-9, as the README writes it
        return f"{x:.0e}".replace("e-0", "e-")

    text = " ".join((Path(__file__).resolve().parents[2] / "README.md").read_text().split())
    pos, rel = sci(FILTERED_POSITIONS), sci(FILTERED_RELATIVE)
    assert f"positions agree within {pos} and every signal within {rel} relative" in text
    assert f"with filters the test allows {sci(FILTERED_RANDOM)}." in text
