"""The plausible space: the file's rules, assumption set A as one of its points, drawn scenes."""

from __future__ import annotations

import math
import tomllib
from importlib import resources

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tsm_analysis.paper.search.space import load_space, setting_scenario, space_from_dict, start_behind_disc, violations
from tsm_analysis.scenario import load_scenario

SPACE = load_space()
DOC = tomllib.loads((resources.files("tsm_analysis.paper.search") / "space.toml").read_text())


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


def test_every_parameter_says_why_what_the_paper_says_and_a_lies_in_its_range():
    for ex in ("7.1", "7.2", "7.3"):
        a = SPACE.assumption_a(ex)
        u = SPACE.to_unit(ex, a)
        assert np.all((0 <= u) & (u <= 1))
        back = SPACE.from_unit(ex, u)
        for p in SPACE.of(ex):
            assert p.why and p.paper and p.status in ("implied", "open")
            if p.kind == "choice":
                assert back[p.name] == a[p.name]
            else:
                assert back[p.name] == pytest.approx(a[p.name]) and p.low <= p.A <= p.high


def test_the_stated_values_the_step_and_the_after_capture_reading_are_not_dimensions():
    names = {p.name for p in SPACE.parameters}
    assert not names & {"K", "lam", "m", "n", "switching", "h", "after_capture"}
    assert {f.status for f in SPACE.fixed} <= {"stated", "implied"} and any(f.name == "K" for f in SPACE.fixed)
    assert SPACE.reading("after_capture") == "track" and SPACE.alternatives[0].values == ("stop",)
    assert SPACE.h_values == (5e-4, 1e-3, 2e-3, 4e-3) and SPACE.h_reference == 1e-3


def test_the_time_resolution_is_one_step_of_the_largest_step():
    from tsm_analysis.paper.claims import TIME_RESOLUTION

    assert TIME_RESOLUTION == max(SPACE.h_values)


def test_target_speed_is_in_units_per_second_up_to_what_a_robot_can_follow():
    """speed1 runs log-uniform from 0.1 to sqrt(K radius1): the target's acceleration v^2 / R at most K = 1."""
    p = SPACE.parameter("7.1", "speed1")
    for radius in (1.5, 2.0, 4.0, 5.4):
        setting = {"radius1": radius}
        top = p.from_unit(1.0, setting)
        assert top == pytest.approx(min(2.4, math.sqrt(radius)))
        assert p.from_unit(0.0, setting) == pytest.approx(0.1)
        mid = p.from_unit(0.5, setting)
        assert mid == pytest.approx(math.sqrt(0.1 * top))  # log-uniform
        assert p.to_unit(mid, setting) == pytest.approx(0.5)
    a = SPACE.assumption_a("7.2")
    scene = setting_scenario("7.2", "paper", a)
    # A's 0.4 units/s on a circle of radius 2: 0.2 rad/s.
    assert abs(scene.robots[0].target.omega) * scene.robots[0].target.radius == pytest.approx(0.4)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda d: d["parameters"][0].update(kind="normal"), r"parameters\[0\]\.kind"),
        (lambda d: d["parameters"][0].update(A=9.0), r"parameters\[0\]\.A"),
        (lambda d: d["parameters"][0].update(low=5.0), r"parameters\[0\]\.high"),
        (lambda d: d["parameters"][0].pop("why"), "missing 'why'"),
        (lambda d: d["parameters"][0].update(colour=1), "unknown key"),
        (lambda d: d["parameters"][0].update(status="stated"), r"parameters\[0\]\.status"),
        (lambda d: d["parameters"][0].update(paper=" "), r"parameters\[0\]\.paper"),
        (lambda d: d["parameters"][0].update(upto="fast:radius1"), r"parameters\[0\]\.upto"),
        (lambda d: d["robustness"].update(reference=3e-3), r"robustness\.reference"),
        (lambda d: d["robustness"].update(h=[1e-3, 5e-4]), r"robustness\.h"),
        (lambda d: d["alternatives"][0].update(values=["track"]), r"alternatives\[0\]\.values"),
        (lambda d: d["fixed"][0].update(status="open"), r"fixed\[0\]\.status"),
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


def test_start_on_line_starts_beyond_the_disc_inside_the_window():
    from tsm_analysis.paper.search.space import start_on_line

    target = np.array([0.0, 2.0])
    near = start_on_line(target, 0.1, 0.0, 0.75, 5.65)
    far = start_on_line(target, 0.1, 1.0, 0.75, 5.65)
    assert np.linalg.norm(near) == pytest.approx(0.85)  # the grown disc's far side plus 0.1
    assert np.max(np.abs(far)) == pytest.approx(5.65)  # the window
    for p in (near, far):
        assert _distance_to_segment((0.0, 0.0), p, target) == pytest.approx(0.1)
        assert p[1] < 0  # beyond the origin from the target


def test_start_behind_disc_passes_the_centre_at_the_miss():
    target = np.array([2.0 * math.cos(1.0), 2.0 * math.sin(1.0)])
    start = start_behind_disc(target, 3.0, 0.2)
    assert np.linalg.norm(start) == pytest.approx(3.0)
    assert _distance_to_segment((0.0, 0.0), start, target) == pytest.approx(0.2)


@settings(max_examples=80, deadline=None)
@given(st.sampled_from(["7.1", "7.2", "7.3"]), st.lists(st.floats(0.0, 1.0), min_size=25, max_size=25))
def test_every_drawn_scene_satisfies_the_papers_words(example, u):
    # Checked here from the geometry directly, not by the module's own rules.
    u = u[: len(SPACE.of(example))]
    scene = setting_scenario(example, "paper", SPACE.from_unit(example, u))
    if scene is None or violations(SPACE, example, scene):
        return
    rho = scene.discs[0].radius
    for rob in scene.robots:
        R, c = rob.target.radius, np.linalg.norm(rob.target.centre)
        assert rho + rob.radius < R - c  # the circle goes round the grown disc
        assert R + c + rob.radius <= 6.0 - 0.1 + 1e-9  # and lies in the window
        assert rob.target.omega**2 * R <= 1.0 + 1e-9  # a target a robot can follow: v^2 / R <= K
        assert R * abs(rob.target.omega) >= 0.1 - 1e-9  # and visibly mobile
        assert np.all(np.abs(rob.position) < 6.0 - rob.radius)
        assert np.linalg.norm(rob.position) > rho + rob.radius
        if example != "7.1":  # 7.1's are stated; the others at most its largest, 1.84
            assert np.linalg.norm(rob.velocity) <= 1.84 + 1e-9
    if example == "7.1":
        assert [r.position for r in scene.robots] == [(5.0, -3.5), (-5.0, 3.5)]
        assert [r.velocity for r in scene.robots] == [(0.4, -1.8), (-1.2, 0.0)]
    if example == "7.3":
        r1, r2 = scene.robots
        assert np.linalg.norm(np.subtract(r1.position, r1.target(0.0).position)) <= 1.0 + 1e-9
        assert _distance_to_segment(r1.position, r2.position, r2.target(0.0).position) <= 1.6 + 1e-9
        # lateral = 0 or 1 makes the line tangent to the grown disc: equal to rounding, as the <= above.
        assert _distance_to_segment((0, 0), r2.position, r2.target(0.0).position) < rho + r2.radius + 1e-9


def test_most_of_the_space_has_a_scene():
    from scipy.stats import qmc

    for example in ("7.1", "7.2", "7.3"):
        pts = qmc.Sobol(len(SPACE.of(example)), seed=3).random(256)
        ok = sum(
            not violations(SPACE, example, setting_scenario(example, "paper", SPACE.from_unit(example, p))) for p in pts
        )
        assert ok >= 0.95 * len(pts), example
