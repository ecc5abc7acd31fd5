"""The plausible space: the file's rules, assumption set A as one of its points, drawn scenes."""

from __future__ import annotations

import math
import tomllib
from importlib import resources

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tsm_analysis.paper.space import load_space, setting_scenario, space_from_dict, start_behind_disc, violations
from tsm_analysis.scenario import load_scenario

SPACE = load_space()
DOC = tomllib.loads((resources.files("tsm_analysis.paper") / "space.toml").read_text())


def _distance_to_segment(p, a, b) -> float:
    # Independent of the module's helper: the closest point by projection, written out.
    p, a, b = (np.asarray(x, float) for x in (p, a, b))
    ab = b - a
    t = np.clip(np.dot(p - a, ab) / np.dot(ab, ab), 0.0, 1.0)
    return float(np.linalg.norm(a + t * ab - p))


@pytest.mark.parametrize("example", ["7.1", "7.2", "7.3"])
@pytest.mark.parametrize("potential", ["paper", "corrected"])
def test_assumption_set_a_is_the_builtin_scene(example, potential):
    a = SPACE.assumption_a(example)
    scene = setting_scenario(example, potential, SPACE.from_unit(example, SPACE.to_unit(example, a)))
    base = load_scenario(f"paper-{example}")
    assert scene.field.kind == potential and violations(SPACE, example, scene) == []
    for got, want in zip(scene.robots, base.robots, strict=True):
        assert np.allclose(got.position, want.position, atol=1e-6)
        assert np.allclose(got.velocity, want.velocity, atol=1e-12)
        for t in (0.0, 3.0):
            assert np.allclose(got.target(t).position, want.target(t).position, atol=1e-6)
    assert scene.discs == base.discs and scene.walls == base.walls
    assert scene.simulation.h == base.simulation.h and scene.controller.K == base.controller.K


def test_every_parameter_says_why_and_a_lies_in_its_range():
    for p in SPACE.parameters:
        assert p.why
        assert p.to_unit(p.A) == pytest.approx(p.to_unit(p.from_unit(p.to_unit(p.A))))
        if p.kind != "choice":
            assert p.low <= p.A <= p.high


def test_the_stated_values_are_not_in_the_space():
    names = {p.name for p in SPACE.parameters}
    assert not names & {"K", "lam", "m", "n", "switching"}


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda d: d["parameters"][0].update(kind="normal"), r"parameters\[0\]\.kind"),
        (lambda d: d["parameters"][0].update(A=9.0), r"parameters\[0\]\.A"),
        (lambda d: d["parameters"][0].update(low=5.0), r"parameters\[0\]\.high"),
        (lambda d: d["parameters"][0].pop("why"), "missing 'why'"),
        (lambda d: d["parameters"][0].update(colour=1), "unknown key"),
        (lambda d: d["constraints"][0].update(name="nice"), r"constraints\[0\]\.name"),
        (lambda d: d["parameters"].append(dict(d["parameters"][0])), "more than once"),
    ],
)
def test_a_bad_space_file_names_the_entry(change, message):
    import copy

    doc = copy.deepcopy(DOC)
    change(doc)
    with pytest.raises(ValueError, match=message):
        space_from_dict(doc)


def test_a_missing_space_file_is_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError, match="path"):
        load_space(tmp_path / "nope.toml")


def test_start_behind_disc_passes_the_centre_at_the_miss():
    target = np.array([2.0 * math.cos(1.0), 2.0 * math.sin(1.0)])
    start = start_behind_disc(target, 3.0, 0.2)
    assert np.linalg.norm(start) == pytest.approx(3.0)
    assert _distance_to_segment((0.0, 0.0), start, target) == pytest.approx(0.2)


@settings(max_examples=60, deadline=None)
@given(st.sampled_from(["7.1", "7.2", "7.3"]), st.lists(st.floats(0.0, 1.0), min_size=16, max_size=16))
def test_every_drawn_scene_satisfies_the_papers_words(example, u):
    # Checked here from the geometry directly, not by the module's own rules.
    u = u[: len(SPACE.of(example))]
    scene = setting_scenario(example, "paper", SPACE.from_unit(example, u))
    if scene is None or violations(SPACE, example, scene):
        return
    rho = scene.discs[0].radius
    for rob in scene.robots:
        R = rob.target.radius
        assert rho + rob.radius < R < 6.0 - rob.radius
        assert np.all(np.abs(rob.position) < 6.0 - rob.radius)
        assert np.linalg.norm(rob.position) > rho + rob.radius
    if example == "7.2":
        for rob in scene.robots:
            assert _distance_to_segment((0, 0), rob.position, rob.target(0.0).position) < rho
            assert rob.velocity == (0.0, 0.0)
    if example == "7.3":
        r1, r2 = scene.robots
        assert np.linalg.norm(np.subtract(r1.position, r1.target(0.0).position)) <= 1.0 + 1e-9
        assert _distance_to_segment(r1.position, r2.position, r2.target(0.0).position) <= 1.6 + 1e-9
        # lateral = 0 or 1 makes the line tangent to the grown disc: equal to rounding, as the <= above.
        assert _distance_to_segment((0, 0), r2.position, r2.target(0.0).position) < rho + r2.radius + 1e-9


def test_most_of_the_space_has_a_scene():
    from scipy.stats import qmc

    for example in ("7.1", "7.2", "7.3"):
        pts = qmc.Sobol(len(SPACE.of(example)), seed=3).random(64)
        ok = sum(
            not violations(SPACE, example, setting_scenario(example, "paper", SPACE.from_unit(example, p))) for p in pts
        )
        assert ok >= 60, example
