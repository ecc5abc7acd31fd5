"""Every validation branch of the scenario rules gives a ValueError naming the field and what was expected."""

from __future__ import annotations

import copy

import pytest

from tsm_analysis.scenario import load_scenario, scenario_from_dict, scenario_to_dict

BASE = scenario_to_dict(load_scenario("disc"))

CASES = {
    "no robots": (lambda d: d.update(robots=[]), r"^robots: expected at least one robot"),
    "phi <= 0": (lambda d: d["controller"].update(phi=0.0), r"^controller\.phi: expected a number > 0"),
    "beta_r <= 0": (lambda d: d["field"].update(beta_r=0.0), r"^field\.beta_r: expected a number > 0"),
    "negative grad tolerance": (
        lambda d: d["field"].update(grad_tolerance=-1.0),
        r"^field\.grad_tolerance: expected a number >= 0",
    ),
    "negative rtol": (lambda d: d["simulation"].update(rtol=-1.0), r"^simulation\.rtol: expected a number > 0"),
    "horizon below h": (
        lambda d: d["simulation"].update(horizon=1e-4),
        r"^simulation\.horizon: expected at least one step",
    ),
    "one waypoint": (
        lambda d: d["robots"][0].update(target={"kind": "waypoints", "points": [[0, 0]], "times": [0]}),
        r"^robots\[0\]\.target\.points: expected at least two waypoints",
    ),
    "lam <= 0": (lambda d: d["field"].update(lam=0.0), r"^field\.lam: expected a number > 0"),
    "disc lam <= 0": (lambda d: d["discs"][0].update(lam=-1.0), r"^discs\[0\]\.lam: expected a number > 0"),
    "robot without a target": (lambda d: d["robots"][0].pop("target"), r"^robots\[0\]\.target: every robot needs"),
    "duplicate robot names": (
        lambda d: d["robots"].append(copy.deepcopy(d["robots"][0])),
        r"^robots\[0\]\.name: duplicate robot name 'robot1'",
    ),
    "unknown surface": (
        lambda d: d["controller"].update(surface="integral"),
        r"^controller\.surface: expected one of \('tsm', 'ntsm'",
    ),
    "alpha <= 0": (lambda d: d["controller"].update(alpha=0.0), r"^controller\.alpha: expected a number > 0"),
    "ntsm with 2m <= n": (
        lambda d: d["controller"].update(surface="ntsm", m=1, n=3),
        r"^controller\.m: 2m > n is needed for a finite law at r' = 0 \(n/m < 2\) with surface 'ntsm'",
    ),
    "cartesian in ideal mode": (
        lambda d: d.update(
            controller={**d["controller"], "surface": "cartesian-tsm"}, simulation={**d["simulation"], "mode": "ideal"}
        ),
        r"^simulation\.mode: the ideal engine slides on polar components",
    ),
    "super-twisting in continuous mode": (
        lambda d: d.update(
            controller={**d["controller"], "switching": "super-twisting"},
            simulation={**d["simulation"], "mode": "continuous"},
        ),
        r"^simulation\.mode: super-twisting carries an integrator",
    ),
    "super-twisting with the ntsm": (
        lambda d: d["controller"].update(switching="super-twisting", surface="ntsm"),
        r"^controller\.switching: super-twisting needs S' = u",
    ),
    "super-twisting K at the bound": (
        lambda d: d["controller"].update(switching="super-twisting", twisting_bound=1.0),
        r"^controller\.K: super-twisting needs K > twisting_bound=1\.0",
    ),
    "super-twisting gain below Levant's": (
        lambda d: d["controller"].update(switching="super-twisting", K=2.0, twisting_bound=0.5, twisting_gain=1.0),
        r"^controller\.twisting_gain: Levant's condition needs twisting_gain\^2 >= 4 C \(K \+ C\) / \(K - C\) = 3\.333",
    ),
    "capture radius <= 0": (
        lambda d: d["simulation"].update(capture_radius=0.0),
        r"^simulation\.capture_radius: expected a number > 0",
    ),
    "K <= 0": (lambda d: d["controller"].update(K=0.0), r"^controller\.K: expected a number > 0"),
    "m >= n": (lambda d: d["controller"].update(m=5, n=5), r"^controller\.n: expected an integer greater than m=5"),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_each_rule_names_its_field(case):
    change, message = CASES[case]
    doc = copy.deepcopy(BASE)
    change(doc)
    with pytest.raises(ValueError, match=message):
        scenario_from_dict(doc)


def test_the_base_document_is_valid():
    assert scenario_from_dict(copy.deepcopy(BASE)) == load_scenario("disc")


def test_the_singular_warning_points_at_the_users_line():
    import dataclasses
    import warnings

    from tsm_analysis.scenario import SingularExponentWarning

    scene = load_scenario("directionless")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        scene.replace(controller=dataclasses.replace(scene.controller, m=2, n=4, allow_singular=True))
    (w,) = [w for w in caught if issubclass(w.category, SingularExponentWarning)]
    assert w.filename == __file__


def test_linear_sliding_takes_any_exponents_without_a_warning(recwarn):
    data = copy.deepcopy(BASE)
    data["controller"].update(surface="linear", m=1, n=3)
    assert scenario_from_dict(data).controller.surface == "linear"
    assert not recwarn.list
