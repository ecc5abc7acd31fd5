"""``controller.method``, the other methods' gains and ``[controller.filter]``: loaded, written, refused by name."""

from __future__ import annotations

import copy
import warnings

import pytest

from tsm_analysis.scenario import load_scenario, scenario_from_dict, scenario_to_dict
from tsm_analysis.scenario.edit import with_method

DISC = load_scenario("disc")


def build(controller: dict | None = None, simulation: dict | None = None, drop_tsm: bool = True):
    doc = copy.deepcopy(scenario_to_dict(DISC))
    if drop_tsm:  # the disc scene sets the TSM law's K, m, n, switching, phi
        for key in ("K", "m", "n", "switching", "phi"):
            doc["controller"].pop(key, None)
    doc["controller"].update(controller or {})
    doc["simulation"].update(simulation or {})
    return scenario_from_dict(doc)


def test_every_method_and_filter_round_trips_through_its_toml_tables():
    for sc in (
        build({"method": "pd", "pd": {"kp": 2.0, "kd": 3.0}, "filter": {"kind": "cbf", "k0": 1.0, "k1": 2.0}}),
        build({"method": "khatib", "khatib": {"eta": 0.2, "influence": 0.5}}),
        build({"method": "mpc", "mpc": {"horizon": 10, "step": 0.1}}),
        with_method(DISC, "tsm", "cbf"),
    ):
        doc = scenario_to_dict(sc)
        assert scenario_from_dict(doc) == sc
    assert "method" not in scenario_to_dict(DISC)["controller"]  # the default is not written


def test_a_nested_table_keeps_its_other_defaults():
    sc = build({"method": "khatib", "khatib": {"eta": 0.2}})
    assert (sc.controller.khatib.eta, sc.controller.khatib.kp, sc.controller.khatib.influence) == (0.2, 1.0, 1.0)


@pytest.mark.parametrize(
    ("controller", "simulation", "match"),
    [
        ({"method": "lqr"}, {}, r"^controller\.method: expected one of \('tsm', 'pd', 'khatib', 'mpc'\), got 'lqr'"),
        ({"method": "pd", "khatib": {"eta": 1.0}}, {}, r"^controller\.khatib: set, but controller\.method is 'pd'"),
        ({"pd": {"kp": 2.0}}, {}, r"^controller\.pd: set, but controller\.method is 'tsm'"),
        ({"method": "pd", "K": 2.0}, {}, r"^controller\.K: a setting of the TSM law, which method 'pd' does not use"),
        ({"method": "khatib"}, {"mode": "ideal"}, r"^controller\.method: the ideal engine slides the TSM law"),
        ({"method": "pd", "pd": {"kp": 0.0}}, {}, r"^controller\.pd\.kp: expected a number > 0"),
        ({"method": "pd", "pd": {"kd": -1.0}}, {}, r"^controller\.pd\.kd: expected a number > 0"),
        ({"method": "khatib", "khatib": {"influence": 0.0}}, {}, r"^controller\.khatib\.influence: expected"),
        ({"method": "khatib", "khatib": {"eta": -1.0}}, {}, r"^controller\.khatib\.eta: expected"),
        ({"method": "mpc"}, {"mode": "continuous"}, r"^controller\.method: MPC is a sampled-data planner"),
        ({"method": "mpc", "mpc": {"horizon": 0}}, {}, r"^controller\.mpc\.horizon: expected a number of steps >= 1"),
        ({"method": "mpc", "mpc": {"step": 0.0015}}, {}, r"^controller\.mpc\.step: the planner re-solves every step"),
        ({"method": "mpc", "mpc": {"control_weight": 0.0}}, {}, r"^controller\.mpc\.control_weight: expected"),
        ({"method": "mpc", "mpc": {"margin": -0.1}}, {}, r"^controller\.mpc\.margin: expected a number >= 0"),
        ({"method": "mpc", "mpc": {"max_iterations": 0}}, {}, r"^controller\.mpc\.max_iterations: expected"),
        (
            {"method": "pd", "filter": {"kind": "qp"}},
            {},
            r"^controller\.filter\.kind: expected one of \('none', 'cbf'\)",
        ),
        (
            {"method": "pd", "filter": {"k0": 2.0}},
            {},
            r"^controller\.filter: gains set, but controller\.filter\.kind is",
        ),
        (
            {"filter": {"kind": "cbf"}},
            {"mode": "ideal"},
            r"^controller\.filter\.kind: the ideal engine applies the law",
        ),
        ({"method": "pd", "filter": {"kind": "cbf", "k0": 0.0}}, {}, r"^controller\.filter\.k0: expected a number > 0"),
        ({"method": "pd", "filter": {"kind": "cbf", "k1": -1.0}}, {}, r"^controller\.filter\.k1: expected"),
        ({"method": "pd", "filter": {"kind": "cbf", "slack_weight": 0.0}}, {}, r"^controller\.filter\.slack_weight"),
    ],
)
def test_a_wrong_method_setting_is_refused_naming_its_field(controller, simulation, match):
    with pytest.raises(ValueError, match=match):
        build(controller, simulation, drop_tsm="K" not in controller)


def test_the_ideal_mode_keeps_the_tsm_law_and_no_filter_is_the_default():
    sc = build({}, {"mode": "ideal"}, drop_tsm=False)
    assert (sc.controller.method, sc.controller.filter.kind, sc.controller.filter.gains) == ("tsm", "none", None)


def test_barrier_gains_with_complex_roots_warn_once_naming_both():
    with pytest.warns(UserWarning, match=r"k1\^2 < 4 k0 \(k0 = 4, k1 = 1\)"):
        build({"method": "pd", "filter": {"kind": "cbf", "k0": 4.0, "k1": 1.0}})
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        build({"method": "pd", "filter": {"kind": "cbf", "k0": 4.0, "k1": 4.0}})  # critically damped: silent


def test_with_method_resets_the_tsm_settings_and_keeps_what_every_method_shares():
    paper = load_scenario("paper-7.3")
    sc = with_method(paper, "pd", "cbf", kp=2.0)
    assert sc.controller.method == "pd" and sc.controller.pd.kp == 2.0 and sc.controller.pd.kd == 2.0
    assert sc.controller.hold_radius is None and sc.controller.K == type(sc.controller)().K
    assert (sc.controller.feedforward, sc.controller.after_capture) == (
        paper.controller.feedforward,
        paper.controller.after_capture,
    )
    assert with_method(paper, "tsm", "cbf").controller == paper.controller.__class__(
        **{**paper.controller.__dict__, "filter": sc.controller.filter}
    )
    with pytest.raises(ValueError, match="^gains: method 'tsm' takes its settings from the scene"):
        with_method(paper, "tsm", kp=1.0)


def test_the_hold_radius_rule_is_the_tsm_laws_alone():
    # 30 K h^2 = 0.003 at h = 0.01 is above a 1e-3 capture radius: refused for the TSM law (its hold), not for
    # a method without that hold.
    with pytest.raises(ValueError, match=r"^simulation\.capture_radius: 0\.001 is inside the hold radius"):
        build({}, {"h": 0.01, "capture_radius": 1e-3}, drop_tsm=False)
    assert build({"method": "pd"}, {"h": 0.01, "capture_radius": 1e-3}).simulation.h == 0.01
