"""What each claim row of ``paper.claims`` says and decides, on hand-built results (no simulation)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from tsm_analysis.paper.claims import (
    EARLIER_CLAIM,
    EARLIER_SIGNAL,
    NOT_IN_IDEAL,
    PAPER_VALUES,
    ClaimRow,
    claims_markdown,
    diversion_claim,
    drop_claim,
    earlier_method_claim,
    example_claims,
    gain_claim,
    path_diversion,
    peak_claim,
    rows_frame,
    time_claim,
    untestable_rows,
    with_best,
)

T = np.arange(0.0, 4.0 + 1e-9, 0.5)  # 9 samples, 0 .. 4 s
AROUND = np.array([[-4, 0], [-3, 0.5], [-2, 1], [-1, 1.5], [0, 2], [1, 1.5], [2, 1], [3, 0.5], [4, 0]], float)
THROUGH = np.column_stack([np.linspace(-4, 4, 9), np.zeros(9)])
ABOVE = np.column_stack([np.linspace(-4, 4, 9), np.full(9, 3.0)])


def metrics(**kw) -> dict:
    base = {
        "status": "converged",
        "peak_u_r": 1.0,
        "peak_u_theta": 1.0,
        "peak_accel": 1.0,
        "reaching_time": 2.0,
        "convergence_time": None,
        "collision_time": None,
    }
    return {**base, **kw}


def trace(before: float = 1.0, after: float = 1.0, position=AROUND):
    u = np.where(T < 2.0, before, after)
    return SimpleNamespace(time=T, u_r=u, u_theta=u, acceleration=np.column_stack([u, 0 * u]), position=position)


def result(ms: dict, traces: dict | None = None, discs=None, radius: float = 0.1):
    traces = traces or {n: trace() for n in ms}
    names = list(ms)
    discs = discs or [SimpleNamespace(centre=(0.0, 0.0), radius=1.0)]
    robots = [SimpleNamespace(radius=radius) for _ in names]
    sc = SimpleNamespace(robot_names=names, robots=robots, discs=discs)
    return SimpleNamespace(scenario=sc, metrics=ms, robot=lambda n: traces[n])


def test_path_diversion_on_a_path_round_the_disc():
    """Round a unit disc at the origin by (0, 2): deviation 2, chord 1.1 into the grown disc, path clear."""
    res = result({"robot1": metrics()})
    dev, chord_gap, path_gap = path_diversion(res, "robot1")
    assert dev == pytest.approx(2.0)
    assert chord_gap == pytest.approx(-1.1)
    # The nearest samples to the origin are (-1, 1.5) and (1, 1.5).
    assert path_gap == pytest.approx(np.sqrt(3.25) - 1.1)


def test_path_diversion_stops_at_convergence_and_takes_the_named_disc():
    """The chord ends at the converged sample; disc picks the obstacle; the robot is found by name."""
    # Converged at 2 s: the path is the first five samples, up to (0, 2), a straight line from (-4, 0).
    res = result({"robot1": metrics(convergence_time=2.0)})
    dev, chord_gap, path_gap = path_diversion(res, "robot1")
    assert dev == pytest.approx(0.0, abs=1e-12)
    # The origin lies 4 / sqrt(5) from the line through (-4, 0) and (0, 2).
    assert chord_gap == pytest.approx(4.0 / np.sqrt(5.0) - 1.1)
    assert path_gap == pytest.approx(np.sqrt(3.25) - 1.1)
    # A second disc of radius 0.5 at (4, 3): beyond the end of the chord, so the gap is from (4, 0).
    discs = [SimpleNamespace(centre=(0.0, 0.0), radius=1.0), SimpleNamespace(centre=(4.0, 3.0), radius=0.5)]
    res = result({"robot1": metrics(), "robot2": metrics()}, {"robot1": trace(), "robot2": trace()}, discs, 0.0)
    res.scenario.robots[1] = SimpleNamespace(radius=0.25)
    dev, chord_gap, path_gap = path_diversion(res, "robot2", disc=1)
    assert chord_gap == pytest.approx(3.0 - 0.75)
    assert path_gap == pytest.approx(np.hypot(1.0, 2.5) - 0.75)


def test_diversion_holds_when_every_robot_turns_round_the_disc():
    """A robot diverts if its chord runs into the disc, its path does not, and it converged."""
    res = result({"robot1": metrics(), "robot2": metrics()}, {"robot1": trace(), "robot2": trace()})
    measured, holds, value = diversion_claim(res)
    assert holds == "yes" and value == pytest.approx(2.0)
    assert measured == "R1 2 off a chord through the disc, R2 2 off a chord through the disc"


def test_diversion_is_partly_for_one_robot_and_no_for_none():
    """A path through the disc, or a chord clear of it, or no convergence, does not count as diverting."""
    through = {"robot1": trace(), "robot2": trace(position=THROUGH)}
    measured, holds, value = diversion_claim(result({"robot1": metrics(), "robot2": metrics()}, through))
    assert holds == "partly" and value == pytest.approx(0.0)
    assert measured.endswith("R2 0 off a chord through the disc")
    clear = {"robot1": trace(position=ABOVE), "robot2": trace(position=THROUGH)}
    measured, holds, _ = diversion_claim(result({"robot1": metrics(), "robot2": metrics()}, clear))
    assert holds == "no" and measured.startswith("R1 0 off a chord clear of the disc")
    timeout = {"robot1": metrics(status="timeout"), "robot2": metrics(status="timeout")}
    assert diversion_claim(result(timeout, {"robot1": trace(), "robot2": trace()}))[1] == "no"


def test_diversion_fails_on_a_collision_and_says_so():
    """A collision in the run makes the diversion claim fail, and the note names the robot and the time."""
    ms = {"robot1": metrics(), "robot2": metrics(status="collision", collision_time=1.25)}
    measured, holds, _ = diversion_claim(result(ms, {"robot1": trace(), "robot2": trace()}))
    assert holds == "no"
    assert measured.endswith(" (robot2 collided at 1.25 s)")


def test_measured_text_of_the_bound_claims():
    """Peaks and times are listed robot by robot as 'R1 x, R2 y' (3 significant digits, times in s)."""
    res = result({"robot1": metrics(peak_u_r=5.9123), "robot2": metrics(peak_u_r=6.0)})
    assert peak_claim(res, "u_r", 6.0)[0] == "R1 5.91, R2 6"
    res = result({"robot1": metrics(reaching_time=1.5), "robot2": metrics(reaching_time=None)})
    assert time_claim(res, "reaching_time", bound=2.0)[0] == "R1 1.5 s, R2 -"
    hit = {"robot1": metrics(status="collision", collision_time=0.5), "robot2": metrics(peak_accel=2.0)}
    assert peak_claim(result(hit), "|a|", 6.0)[0] == "R1 1, R2 2 (robot1 collided at 0.5 s)"


def test_measured_text_and_value_of_the_drop_claim():
    """Ratios are listed with an x; the value is the smallest ratio, None when a robot never switched."""
    res = result({"robot1": metrics(), "robot2": metrics()}, {"robot1": trace(3.0, 1.0), "robot2": trace(2.0, 1.0)})
    measured, holds, value = drop_claim(res, "u_r")
    assert (measured, holds, value) == ("R1 3x, R2 2x", "yes", pytest.approx(2.0))
    res = result(
        {"robot1": metrics(), "robot2": metrics(reaching_time=None)},
        {"robot1": trace(3.0, 1.0), "robot2": trace(3.0, 1.0)},
    )
    measured, holds, value = drop_claim(res, "u_r")
    assert (measured, holds, value) == ("R1 3x, R2 -", "partly", None)


def test_the_untestable_row():
    """The beta-scaling remark is listed as not run, for both potentials, with no value."""
    (row,) = untestable_rows("B")
    assert (row.example, row.holds, row.assumptions, row.signal, row.potential, row.value) == (
        "7.1",
        "n/a",
        "B",
        "-",
        "both",
        None,
    )
    assert row.claim == "scaling beta near obstacles helps boundary avoidance more than raising K"
    assert row.paper == "better than K"
    assert row.measured == "not run: the paper gives no scaling rule"


def test_with_best_adds_the_twins_verdict_and_the_share():
    """with_best copies the twin's measured, holds and value with the share; another claim raises naming twin."""
    row = ClaimRow("7.1", "peak control", "< 6", "R1 9", "no", "A", "u_r", "paper", 9.0)
    twin = ClaimRow("7.1", "peak control", "< 6", "R1 2", "yes", "B", "u_r", "paper", 2.0)
    best = with_best(row, twin, "80 % (70-90)")
    assert (best.best_measured, best.best_holds, best.best_value, best.share) == ("R1 2", "yes", 2.0, "80 % (70-90)")
    assert (best.measured, best.holds, best.value) == ("R1 9", "no", 9.0)
    assert with_best(row, twin).share == ""
    for other in (
        ClaimRow("7.2", "peak control", "< 6", "R1 2", "yes", "B", "u_r", "paper", 2.0),
        ClaimRow("7.1", "convergence", "< 6", "R1 2", "yes", "B", "u_r", "paper", 2.0),
        ClaimRow("7.1", "peak control", "< 6", "R1 2", "yes", "B", "u_r", "corrected", 2.0),
    ):
        with pytest.raises(ValueError, match="^twin: '(peak control|convergence)'"):
            with_best(row, other)


def test_markdown_with_the_b_columns():
    """With a B verdict the table gains B's measured, holds and share columns; empty cells show '-'."""
    row = ClaimRow("7.1", "peak control", "< 6", "R1 9", "no", "A", "u_r", "paper", 9.0)
    best = with_best(row, ClaimRow("7.1", "peak control", "< 6", "R1 2", "yes", "B", "u_r", "paper", 2.0), "")
    header, rule, line = claims_markdown([best]).splitlines()
    assert header == (
        "| example | claim | paper | signal | potential | A: measured | holds "
        "| B: measured | holds | share of the space holding (95 %) |"
    )
    assert rule == "|" + "---|" * 10
    assert line == "| 7.1 | peak control | < 6 | u_r | paper | R1 9 | no | R1 2 | yes | - |"
    assert claims_markdown([]).splitlines()[0].startswith("| example | claim | paper | signal | potential | A: ")


def test_gain_claim_text_and_value():
    """The gain remark lists the largest safe multiple per K and its value is the gain from the first K to the last."""
    row = gain_claim({4.0: [True, True, False], 1.0: [False, False, False]}, (1.0, 2.0, 3.0), "corrected", "B")
    assert row.measured == "largest safe speed multiple K=1: 0, K=4: 2"
    assert (row.holds, row.value, row.potential, row.assumptions) == ("yes", 2.0, "corrected", "B")
    assert (row.example, row.signal, row.paper) == ("7.1", "collisions", "wider with K")
    assert row.claim == "raising K widens the range of safe initial velocities"


def test_earlier_method_text():
    """Claim 7.4 lists each ratio to 2 decimals; the n/a row says why by default."""
    tsm = {"7.1": result({"robot1": metrics(convergence_time=1.0), "robot2": metrics(convergence_time=3.0)})}
    cart = {"7.1": result({"robot1": metrics(convergence_time=4.0), "robot2": metrics(convergence_time=4.0)})}
    row = earlier_method_claim(tsm, cart, "paper", "A")
    assert row.measured == "against a reconstruction of [5]: 7.1 R1 0.25, 7.1 R2 0.75"
    assert (row.holds, row.value, row.claim, row.signal, row.paper) == (
        "partly",
        0.75,
        EARLIER_CLAIM,
        EARLIER_SIGNAL,
        "< 1/2",
    )
    none = earlier_method_claim(tsm, None, "corrected", "B")
    assert (none.measured, none.holds, none.potential, none.assumptions) == (NOT_IN_IDEAL, "n/a", "corrected", "B")
    slow = {"7.1": result({"robot1": metrics(convergence_time=3.0), "robot2": metrics(convergence_time=3.0)})}
    assert earlier_method_claim(slow, cart, "paper", "A").holds == "no"
    unconverged = {"7.1": result({"robot1": metrics(convergence_time=1.0), "robot2": metrics()})}
    row = earlier_method_claim(unconverged, cart, "paper", "A")
    assert row.holds == "partly" and row.measured.endswith(" (7.1 R2: not converged)")


def _example_result(**robot2):
    ms = {"robot1": metrics(convergence_time=3.0), "robot2": metrics(**{"convergence_time": 3.5, **robot2})}
    return result(ms, {"robot1": trace(3.0, 1.0), "robot2": trace(3.0, 1.0)})


def test_example_7_1_rows_in_the_papers_order():
    """7.1: a peak bound of 6 per signal, tracking mode within 2 s, convergence about 5 s, the drop per signal."""
    rows = example_claims("7.1", _example_result(peak_u_r=5.5), "paper", "A")
    claims = [(r.claim, r.signal) for r in rows]
    assert claims == [
        ("peak control", "u_r"),
        ("peak control", "u_theta"),
        ("peak control", "|a|"),
        ("tracking mode reached", "S1, S2"),
        ("convergence", "r"),
        ("controls drop sharply at the switch to tracking mode", "u_r"),
        ("controls drop sharply at the switch to tracking mode", "u_theta"),
        ("controls drop sharply at the switch to tracking mode", "|a|"),
    ]
    assert all((r.example, r.potential, r.assumptions) == ("7.1", "paper", "A") for r in rows)
    assert [r.paper for r in rows] == [PAPER_VALUES["7.1"][c] for c, _ in claims]
    assert rows[0].value == 5.5 and rows[0].holds == "yes"
    assert rows[3].holds == "yes"  # reached at 2 s: within 2 s
    assert rows[4].holds == "partly" and rows[4].value == 3.5  # 3.5 s is 30 % off 5 s
    assert [r.holds for r in rows[5:]] == ["yes"] * 3
    # A peak of 6.5 breaks 7.1's bound of 6.
    assert example_claims("7.1", _example_result(peak_u_r=6.5), "paper", "A")[0].holds == "partly"


def test_example_7_2_rows():
    """7.2: a peak bound of 4, convergence within 4 s, the diversion, the drop."""
    rows = example_claims("7.2", _example_result(peak_u_r=4.5), "corrected", "B")
    assert [r.claim for r in rows[:5]] == [
        "peak control",
        "peak control",
        "peak control",
        "convergence",
        "both robots divert round the origin disc",
    ]
    assert rows[0].holds == "partly"  # 4.5 breaks 4, 1 does not
    assert rows[3].holds == "yes" and rows[3].signal == "r"
    assert rows[4].holds == "yes" and rows[4].signal == "path"
    assert len(rows) == 8 and rows[-1].signal == "|a|"
    assert example_claims("7.2", _example_result(convergence_time=4.5), "paper", "A")[3].holds == "partly"


def test_example_7_3_rows_judge_robot2s_spike():
    """7.3: robot2's peak of each signal against about 17, convergence under 4 s; a collision fails and is noted."""
    rows = example_claims("7.3", _example_result(peak_u_r=17.0, peak_u_theta=12.0, peak_accel=30.0), "paper", "A")
    spike = rows[:3]
    assert [r.claim for r in spike] == ["robot2's angular-acceleration spike"] * 3
    assert [(r.signal, r.measured, r.holds, r.value) for r in spike] == [
        ("u_r", "R2 17", "yes", 17.0),
        ("u_theta", "R2 12", "partly", 12.0),
        ("|a|", "R2 30", "no", 30.0),
    ]
    assert rows[3].claim == "convergence" and rows[3].holds == "yes"
    assert len(rows) == 7
    hit = example_claims("7.3", _example_result(status="collision", collision_time=0.5, peak_u_r=17.0), "paper", "A")
    assert hit[0].holds == "no" and hit[0].measured == "R2 17 (robot2 collided at 0.5 s)"


def test_an_unknown_example_is_named():
    """An example outside 7.1-7.3 raises naming the argument."""
    with pytest.raises(ValueError, match="^example: expected one of"):
        example_claims("7.4", _example_result(), "paper", "A")


def test_gain_claim_value_spans_first_to_last_gain_and_needs_one_flag_per_speed():
    """With three gains the value is last minus first safe multiple; a flag list of the wrong length raises."""
    row = gain_claim({1.0: [True, False, False], 2.0: [True, True, True], 4.0: [True, True, False]}, (1.0, 2.0, 3.0),
                     "paper", "A")  # fmt: skip
    assert row.holds == "no" and row.value == pytest.approx(1.0)  # 1 -> 3 -> 2: shrinks at the end
    with pytest.raises(ValueError):
        gain_claim({1.0: [True, False]}, (1.0, 2.0, 3.0), "paper", "A")


def test_the_chords_nearest_point_is_clipped_to_the_chord():
    """A disc beyond either end of the chord is measured from that end; a short chord keeps its own length."""
    for centre, end in (((6.0, 3.0), (4.0, 0.0)), ((-6.0, 3.0), (-4.0, 0.0))):
        discs = [SimpleNamespace(centre=centre, radius=0.5)]
        _, chord_gap, _ = path_diversion(result({"robot1": metrics()}, discs=discs, radius=0.0), "robot1")
        assert chord_gap == pytest.approx(np.hypot(centre[0] - end[0], centre[1] - end[1]) - 0.5)
    # A chord of length 0.5 from (0, 0) to (0.5, 0); the disc at (0.25, 1) is nearest its middle.
    short = np.column_stack([np.linspace(0.0, 0.5, 9), np.zeros(9)])
    discs = [SimpleNamespace(centre=(0.25, 1.0), radius=0.5)]
    res = result({"robot1": metrics()}, {"robot1": trace(position=short)}, discs, 0.0)
    assert path_diversion(res, "robot1")[1] == pytest.approx(0.5)


def test_a_chord_or_path_exactly_touching_the_disc_does_not_divert():
    """Diverting needs the chord strictly into the disc and the path strictly clear; a chord 0.5 clear is 'clear of'."""
    # THROUGH runs along y = 0: a disc of radius 1 at (0, 1) touches it (gap 0 for chord and path).
    touch = [SimpleNamespace(centre=(0.0, 1.0), radius=1.0)]
    ms = {"robot1": metrics()}
    measured, holds, _ = diversion_claim(result(ms, {"robot1": trace(position=THROUGH)}, touch, 0.0))
    assert holds == "no" and "clear of the disc" in measured
    clear = [SimpleNamespace(centre=(0.0, 1.5), radius=1.0)]
    measured, _, _ = diversion_claim(result(ms, {"robot1": trace(position=THROUGH)}, clear, 0.0))
    assert measured == "R1 0 off a chord clear of the disc"
    # AROUND passes (0, 2) above a disc at (0, 0): radius 1.8 reaches the nearest samples (+-1, 1.5) exactly.
    grazed = [SimpleNamespace(centre=(0.0, 0.0), radius=np.sqrt(3.25))]
    assert diversion_claim(result(ms, {"robot1": trace()}, grazed, 0.0))[1] == "no"


def test_rows_frame_columns():
    """The frame has the table's columns, the value, the ideal and B columns and the share, in that order."""
    row = ClaimRow("7.1", "peak control", "< 6", "R1 9", "no", "A", "u_r", "paper", 9.0)
    frame = rows_frame([row])
    assert list(frame.columns) == [
        "example",
        "claim",
        "paper",
        "measured",
        "holds",
        "assumptions",
        "signal",
        "potential",
        "value",
        "ideal_measured",
        "ideal_holds",
        "ideal_value",
        "best_measured",
        "best_holds",
        "best_value",
        "share",
    ]
    assert frame.loc[0, "best_holds"] == "" and frame.loc[0, "value"] == 9.0
