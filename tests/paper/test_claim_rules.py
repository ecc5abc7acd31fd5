"""Every margin and verdict rule of ``paper.claims`` on hand-built runs, with examples at each threshold."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from tsm_analysis.paper.claims import (
    ABOUT_TOLERANCE,
    DROP_RATIO,
    DROP_WINDOW,
    HALF,
    RELATIVE_RESOLUTION,
    TIME_RESOLUTION,
    ClaimRow,
    about_verdict,
    drop_measure,
    drop_ratio,
    earlier_method_claim,
    peak_measure,
    robust_rows,
    sentence,
    spike_measure,
    time_measure,
    verdict,
)

T = np.arange(0.0, 4.0 + 1e-9, 0.01)


def _flat(fake, before=1.0, after=1.0, switch=2.0):
    u = np.where(T < switch, before, after)
    return fake.trace(T, np.zeros((len(T), 2)), np.ones((len(T), 2)), u)


@pytest.mark.parametrize(
    ("margin", "partial", "resolution", "expected"),
    [
        (0.5, 0.5, 0.1, "yes"),
        (0.1, 0.1, 0.1, "at the edge"),  # a pass the metric cannot resolve
        (1e-9, 1.0, 0.1, "at the edge"),
        (0.0, 0.3, 0.1, "partly"),  # fails, but one robot holds
        (-1.0, 0.0, 0.1, "no"),
        (-math.inf, -math.inf, 0.1, "no"),
        (None, None, 0.1, "n/a"),
    ],
)
def test_verdict_of_a_margin(margin, partial, resolution, expected):
    assert verdict(margin, partial, resolution) == expected


def test_a_negative_resolution_is_refused():
    with pytest.raises(ValueError, match="^resolution"):
        verdict(1.0, 1.0, -0.1)


def test_one_sentence_over_three_signals_holds_only_where_all_hold(fake):
    """'Controls < 6' measured on u_r, u_theta, |a|: one claim, the smallest margin (6 - 7 = -1)."""
    ms = {
        "robot1": fake.metrics(peak_u_r=1.0, peak_u_theta=1.0, peak_accel=7.0),
        "robot2": fake.metrics(peak_u_r=2.0, peak_u_theta=3.0, peak_accel=4.0),
    }
    m = peak_measure(6.0)(fake.run({"robot1": _flat(fake), "robot2": _flat(fake)}, ms))
    assert m.margin == pytest.approx(-1.0) and m.value == 7.0
    assert m.partial == pytest.approx(2.0)  # robot 2 holds on every signal: 6 - 4
    assert verdict(m.margin, m.partial, 0.06) == "partly"
    assert m.measured == "u_r R1 1, R2 2; u_theta R1 1, R2 3; |a| R1 7, R2 4"
    # Every signal of every robot under 6: holds, by the smallest margin.
    ms["robot1"]["peak_accel"] = 5.0
    m = peak_measure(6.0)(fake.run({"robot1": _flat(fake), "robot2": _flat(fake)}, ms))
    assert m.margin == pytest.approx(1.0)


def test_a_peak_just_under_its_bound_is_at_the_edge(fake):
    ms = {n: fake.metrics(peak_accel=5.97) for n in ("robot1", "robot2")}
    m = peak_measure(6.0)(fake.run({"robot1": _flat(fake), "robot2": _flat(fake)}, ms))
    resolution = sentence("7.1", "peak").resolution
    assert resolution == pytest.approx(RELATIVE_RESOLUTION * 6.0)
    assert m.margin == pytest.approx(0.03) and verdict(m.margin, m.partial, resolution) == "at the edge"


@pytest.mark.parametrize(
    ("times", "margin", "partial"),
    [((1.9, 1.5), 0.1, 0.5), ((2.0, 1.5), 0.0, 0.5), ((2.5, 2.1), -0.5, -0.1)],
)
def test_a_time_bound_is_the_bound_less_the_latest_time(fake, times, margin, partial):
    ms = {"robot1": fake.metrics(reaching_time=times[0]), "robot2": fake.metrics(reaching_time=times[1])}
    m = time_measure("reaching_time", bound=2.0)(fake.run({"robot1": _flat(fake), "robot2": _flat(fake)}, ms))
    assert (m.margin, m.partial) == (pytest.approx(margin), pytest.approx(partial))


@pytest.mark.parametrize("horizon", [10.0, 1.5])
def test_a_time_never_reached_fails_whatever_the_horizon(fake, horizon):
    """Counted as the horizon, but never a pass: a horizon inside the bound would otherwise pass it."""
    ms = {"robot1": fake.metrics(reaching_time=None), "robot2": fake.metrics(reaching_time=1.0)}
    m = time_measure("reaching_time", bound=2.0)(
        fake.run({"robot1": _flat(fake), "robot2": _flat(fake)}, ms, horizon=horizon)
    )
    assert m.margin == pytest.approx(min(2.0 - horizon, -TIME_RESOLUTION)) and m.value is None
    assert m.measured == "R1 -, R2 1 s"


def test_about_five_seconds_is_one_second_less_the_worst_error(fake):
    ms = {"robot1": fake.metrics(convergence_time=4.5), "robot2": fake.metrics(convergence_time=5.9)}
    m = time_measure("convergence_time", about=5.0)(fake.run({"robot1": _flat(fake), "robot2": _flat(fake)}, ms))
    assert m.margin == pytest.approx(ABOUT_TOLERANCE[0] * 5.0 - 0.9) and m.value == 5.9
    ms["robot2"]["convergence_time"] = 6.1
    m = time_measure("convergence_time", about=5.0)(fake.run({"robot1": _flat(fake), "robot2": _flat(fake)}, ms))
    assert m.margin == pytest.approx(-0.1) and m.partial == pytest.approx(2.5 - 1.1)
    assert verdict(m.margin, m.partial, TIME_RESOLUTION) == "partly"
    with pytest.raises(ValueError, match="^bound"):
        time_measure("convergence_time", bound=1.0, about=5.0)


#: The builders are stateless, so a function-scoped fixture is safe under hypothesis.
STATELESS = settings(suppress_health_check=[HealthCheck.function_scoped_fixture])


@STATELESS
@given(ratio=st.floats(0.1, 10.0))
@example(ratio=DROP_RATIO)  # exactly the ratio: margin 0, not a pass
@example(ratio=DROP_RATIO * 1.5)
def test_drop_margin_is_the_ratio_less_two_on_every_signal(fake, ratio):
    tr = _flat(fake, ratio, 1.0)
    ms = {n: fake.metrics(reaching_time=2.0) for n in ("robot1", "robot2")}
    m = drop_measure(fake.run({"robot1": tr, "robot2": tr}, ms))
    assert drop_ratio(tr, "u_r", 2.0) == pytest.approx(ratio)
    assert m.margin == pytest.approx(ratio - DROP_RATIO) and m.value == pytest.approx(ratio)


def test_drop_window_is_half_a_second_either_side(fake):
    assert DROP_WINDOW == 0.5
    tr = _flat(fake)
    tr.u_r = tr.u_r.copy()
    tr.u_r[(T > 1.35) & (T < 1.45)] = 100.0  # 0.6 s before the switch: outside the window
    assert drop_ratio(tr, "u_r", 2.0) == pytest.approx(1.0)
    tr.u_r[(T > 1.75) & (T < 1.85)] = 100.0
    assert drop_ratio(tr, "u_r", 2.0) > 2.0
    assert drop_ratio(tr, "u_r", None) is None
    with pytest.raises(ValueError, match="^window"):
        drop_ratio(tr, "u_r", 2.0, window=0.0)


def test_drop_of_one_robot_is_partly_and_a_robot_that_never_switched_has_ratio_zero(fake):
    good, flat = _flat(fake, 3.0, 1.0), _flat(fake)
    ms = {n: fake.metrics(reaching_time=2.0) for n in ("robot1", "robot2")}
    m = drop_measure(fake.run({"robot1": good, "robot2": flat}, ms))
    assert (m.margin, m.partial) == (pytest.approx(1.0 - DROP_RATIO), pytest.approx(3.0 - DROP_RATIO))
    ms["robot2"]["reaching_time"] = None
    m = drop_measure(fake.run({"robot1": good, "robot2": flat}, ms))
    assert m.margin == pytest.approx(-DROP_RATIO) and m.value is None
    assert m.measured == "u_r R1 3x, R2 -; u_theta R1 3x, R2 -; |a| R1 3x, R2 -"


def test_the_spike_is_about_17_on_every_signal(fake):
    ms = {"robot1": fake.metrics(), "robot2": fake.metrics(peak_u_r=16.0, peak_u_theta=17.0, peak_accel=18.5)}
    m = spike_measure(17.0)(fake.run({"robot1": _flat(fake), "robot2": _flat(fake)}, ms))
    assert m.margin == pytest.approx(0.2 * 17.0 - 1.5) and m.value == 18.5
    ms["robot2"]["peak_accel"] = 30.0
    m = spike_measure(17.0)(fake.run({"robot1": _flat(fake), "robot2": _flat(fake)}, ms))
    assert m.margin == pytest.approx(3.4 - 13.0) and m.partial == pytest.approx(8.5 - 13.0)


def test_a_collision_fails_every_claim_of_its_run(fake):
    hit = fake.metrics(status="collision", collision_time=0.5, peak_accel=0.1, reaching_time=0.2)
    res = fake.run({"robot1": _flat(fake), "robot2": _flat(fake)}, {"robot1": hit, "robot2": fake.metrics()})
    for measure in (peak_measure(6.0), time_measure("reaching_time", bound=2.0), drop_measure, spike_measure(17.0)):
        m = measure(res)
        assert m.margin == -math.inf and m.measured.endswith("(robot1 collided at 0.5 s)")


def _row(margin, partial, h, text="x"):
    return ClaimRow("7.1", "c", "< 6", text, "", "A", "s", "paper", margin, margin, partial, "claim", "", 0.06, "k", h)


def test_robust_rows_take_the_smallest_margin_over_the_steps():
    """A claim holding at one step and failing at another does not hold; the reference step's text is shown."""
    fine, coarse = [_row(0.5, 0.5, 5e-4, "fine")], [_row(-0.1, 0.2, 4e-3, "coarse")]
    (row,) = robust_rows([fine, coarse], reference=0)
    assert (row.margin, row.partial, row.worst_h, row.measured) == (-0.1, 0.2, 4e-3, "fine")
    assert row.holds == "partly"
    (row,) = robust_rows([fine, [_row(0.04, 0.04, 4e-3)]], reference=1)
    assert (row.margin, row.holds, row.worst_h) == (0.04, "at the edge", 4e-3)
    (row,) = robust_rows([fine, [_row(0.3, 0.3, 4e-3)]])
    assert (row.margin, row.holds) == (0.3, "yes")
    with pytest.raises(ValueError, match="^runs"):
        robust_rows([])


@given(st.floats(0.0, 1.0))
@example(ABOUT_TOLERANCE[0])
@example(ABOUT_TOLERANCE[1] + 1e-9)
def test_about_verdict_alone_is_yes_within_20_percent_and_partly_within_50(err):
    assert ABOUT_TOLERANCE == (0.2, 0.5)
    v = 17.0 * (1 + err)
    expected = "yes" if err <= 0.2 + 1e-12 else ("partly" if err <= 0.5 + 1e-12 else "no")
    if abs(err - 0.2) > 1e-10 and abs(err - 0.5) > 1e-10:
        assert about_verdict(v, 17.0) == expected
    assert about_verdict(None, 5.0) == "no"
    with pytest.raises(ValueError, match="target"):
        about_verdict(1.0, 0.0)


@STATELESS
@given(ratio=st.floats(0.05, 2.0))
@example(ratio=HALF)  # exactly half: not "less than half"
@example(ratio=HALF * 0.999)
def test_the_earlier_method_claim_holds_below_half_the_reconstructions_time(fake, ratio):
    tr = _flat(fake)
    ms = {"robot1": fake.metrics(convergence_time=ratio * 4.0), "robot2": fake.metrics(convergence_time=1.0)}
    tsm = {"7.1": fake.run({"robot1": tr, "robot2": tr}, ms)}
    cart = {"7.1": fake.run({"robot1": tr, "robot2": tr})}
    row = earlier_method_claim(tsm, cart, "paper", "A")
    assert row.value == pytest.approx(max(ratio, 0.25))
    assert row.holds == ("yes" if ratio < HALF else "partly")
    assert "reconstruction" in row.measured and row.example == "7.4"


def test_the_earlier_method_claim_fails_on_collision_and_is_na_without_runs(fake):
    tr = _flat(fake)
    hit = fake.metrics(status="collision", collision_time=0.5, convergence_time=None)
    tsm = {"7.2": fake.run({"robot1": tr, "robot2": tr}, {"robot1": fake.metrics(convergence_time=1.0), "robot2": hit})}
    cart = {"7.2": fake.run({"robot1": tr, "robot2": tr})}
    row = earlier_method_claim(tsm, cart, "paper", "A")
    assert row.holds == "no" and "7.2 R2: not converged" in row.measured
    none = earlier_method_claim(tsm, None, "paper", "A", why="not run")
    assert (none.holds, none.measured, none.value) == ("n/a", "not run", None)
