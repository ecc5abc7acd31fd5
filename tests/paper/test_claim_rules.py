"""Every verdict rule of ``paper.claims`` on hand-built results, with examples at each threshold."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from tsm_analysis.paper.claims import (
    ABOUT_TOLERANCE,
    DROP_RATIO,
    DROP_WINDOW,
    HALF,
    about_verdict,
    drop_claim,
    drop_ratio,
    earlier_method_claim,
    peak_claim,
    time_claim,
)

T = np.arange(0.0, 4.0 + 1e-9, 0.01)


def trace(before: float, after: float, switch: float = 2.0):
    u = np.where(T < switch, before, after)
    return SimpleNamespace(time=T, u_r=u, u_theta=u, acceleration=np.column_stack([u, np.zeros_like(u)]))


def result(metrics: dict[str, dict], traces: dict | None = None):
    names = list(metrics)
    return SimpleNamespace(
        scenario=SimpleNamespace(robot_names=names),
        metrics=metrics,
        robot=lambda n: traces[n],
    )


def metrics(**kw) -> dict:
    base = {
        "status": "converged",
        "peak_u_r": 1.0,
        "peak_u_theta": 1.0,
        "peak_accel": 1.0,
        "reaching_time": 1.0,
        "convergence_time": 4.0,
        "collision_time": None,
    }
    return {**base, **kw}


@given(st.floats(0.1, 10.0))
@example(DROP_RATIO)  # exactly the ratio: a drop
@example(DROP_RATIO * 0.999)
@example(2.5)  # between 2 and 3: a drop at the stated ratio of 2
def test_drop_holds_at_a_before_after_ratio_of_at_least_two(ratio):
    tr = trace(ratio, 1.0)
    got = drop_ratio(tr, "u_r", 2.0)
    assert got == pytest.approx(ratio)
    res = result(
        {"robot1": metrics(reaching_time=2.0), "robot2": metrics(reaching_time=2.0)}, {"robot1": tr, "robot2": tr}
    )
    # The paper's "sharp" is read as a ratio of 2 (stated here, not taken from the module).
    assert drop_claim(res, "u_r")[1] == ("yes" if ratio >= 2.0 else "no")


def test_drop_window_is_half_a_second_either_side():
    assert DROP_WINDOW == 0.5
    # A spike 0.6 s before the switch lies outside the window and does not count.
    tr = trace(1.0, 1.0)
    tr.u_r = tr.u_r.copy()
    tr.u_r[(T > 1.35) & (T < 1.45)] = 100.0
    assert drop_ratio(tr, "u_r", 2.0) == pytest.approx(1.0)
    tr.u_r[(T > 1.75) & (T < 1.85)] = 100.0
    assert drop_ratio(tr, "u_r", 2.0) > 2.0
    assert drop_ratio(tr, "u_r", None) is None


def test_drop_by_one_robot_is_partly():
    good, flat = trace(3.0, 1.0), trace(1.0, 1.0)
    res = result(
        {"robot1": metrics(reaching_time=2.0), "robot2": metrics(reaching_time=2.0)}, {"robot1": good, "robot2": flat}
    )
    assert drop_claim(res, "u_r")[1] == "partly"


@given(st.floats(0.0, 1.0))
@example(ABOUT_TOLERANCE[0])
@example(ABOUT_TOLERANCE[0] + 1e-9)
@example(0.22)  # inside 25 % but outside 20 %
@example(ABOUT_TOLERANCE[1])
@example(ABOUT_TOLERANCE[1] + 1e-9)
def test_about_is_yes_within_20_percent_and_partly_within_50(err):
    assert ABOUT_TOLERANCE == (0.2, 0.5)
    for sign in (1, -1):
        v = 17.0 * (1 + sign * err)
        expected = "yes" if err <= 0.2 + 1e-12 else ("partly" if err <= 0.5 + 1e-12 else "no")
        if abs(err - 0.2) > 1e-10 and abs(err - 0.5) > 1e-10:
            assert about_verdict(v, 17.0) == expected
    assert about_verdict(None, 5.0) == "no"
    with pytest.raises(ValueError, match="target"):
        about_verdict(1.0, 0.0)


@pytest.mark.parametrize(("peaks", "verdict"), [((5.9, 5.9), "yes"), ((5.9, 6.0), "partly"), ((6.0, 6.1), "no")])
def test_a_bound_holds_if_every_robot_meets_it_strictly(peaks, verdict):
    res = result({"robot1": metrics(peak_u_r=peaks[0]), "robot2": metrics(peak_u_r=peaks[1])})
    measured, holds, value = peak_claim(res, "u_r", 6.0)
    assert holds == verdict and value == max(peaks)


@pytest.mark.parametrize(("times", "verdict"), [((2.0, 1.0), "yes"), ((2.0001, 1.0), "partly"), ((None, 3.0), "no")])
def test_a_time_bound_counts_robots_within_it(times, verdict):
    res = result({"robot1": metrics(reaching_time=times[0]), "robot2": metrics(reaching_time=times[1])})
    measured, holds, value = time_claim(res, "reaching_time", bound=2.0)
    assert holds == verdict
    assert value == (None if None in times else max(times))


def test_an_about_time_judges_the_latest_robot():
    res = result({"robot1": metrics(convergence_time=4.1), "robot2": metrics(convergence_time=5.9)})
    assert time_claim(res, "convergence_time", about=5.0)[1] == "yes"
    res = result({"robot1": metrics(convergence_time=4.1), "robot2": metrics(convergence_time=6.1)})
    assert time_claim(res, "convergence_time", about=5.0)[1] == "partly"


def test_a_collision_fails_every_claim_of_its_run():
    hit = metrics(status="collision", collision_time=0.5, peak_u_r=0.1, reaching_time=0.2, convergence_time=None)
    res = result({"robot1": hit, "robot2": metrics(peak_u_r=0.1, reaching_time=0.2)})
    assert peak_claim(res, "u_r", 6.0)[1] == "no"
    measured, holds, _ = time_claim(res, "reaching_time", bound=2.0)
    assert holds == "no" and "collided at 0.5 s" in measured


@given(st.floats(0.05, 2.0))
@example(HALF)  # exactly half: not "less than half"
@example(HALF * 0.999)
def test_the_earlier_method_claim_holds_below_half_the_reconstructions_time(ratio):
    tsm = {"7.1": result({"robot1": metrics(convergence_time=ratio * 4.0), "robot2": metrics(convergence_time=1.0)})}
    cart = {"7.1": result({"robot1": metrics(convergence_time=4.0), "robot2": metrics(convergence_time=4.0)})}
    row = earlier_method_claim(tsm, cart, "paper", "A")
    assert row.value == pytest.approx(max(ratio, 0.25))
    assert row.holds == ("yes" if ratio < HALF else "partly")
    assert "reconstruction" in row.measured and row.example == "7.4"


def test_the_earlier_method_claim_fails_on_collision_and_is_na_without_runs():
    hit = metrics(status="collision", collision_time=0.5, convergence_time=None)
    tsm = {"7.2": result({"robot1": metrics(convergence_time=1.0), "robot2": hit})}
    cart = {"7.2": result({"robot1": metrics(convergence_time=4.0), "robot2": metrics(convergence_time=4.0)})}
    row = earlier_method_claim(tsm, cart, "paper", "A")
    assert row.holds == "no" and "7.2 R2: not converged" in row.measured
    none = earlier_method_claim(tsm, None, "paper", "A", why="not run")
    assert (none.holds, none.measured, none.value) == ("n/a", "not run", None)
