"""What each claim row of ``paper.claims`` says and decides, on hand-built runs (no simulation)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tsm_analysis.paper.claims import (
    EARLIER_CLAIM,
    EARLIER_SIGNAL,
    NOT_IN_IDEAL,
    PAPER_VALUES,
    ClaimRow,
    claims_markdown,
    claims_records,
    earlier_method_claim,
    example_claims,
    gain_claim,
    margin_text,
    rows_frame,
    sentence,
    untestable_rows,
    with_best,
    with_ideal,
)

T = np.arange(0.0, 4.0 + 1e-9, 0.5)


def _run(fake, **robot2):
    u = np.where(T < 2.0, 3.0, 1.0)
    p = np.column_stack([np.linspace(5.0, 1.0, 9), np.linspace(-3.5, 0.0, 9)])
    tr = fake.trace(T, p, np.zeros((9, 2)), u)
    ms = {
        "robot1": fake.metrics(convergence_time=3.0, reaching_time=2.0),
        "robot2": fake.metrics(**{"convergence_time": 3.5, "reaching_time": 2.0, **robot2}),
    }
    return fake.run({"robot1": tr, "robot2": tr}, ms, discs=[_disc()])


def _disc():
    from types import SimpleNamespace

    return SimpleNamespace(centre=(0.0, 0.0), radius=0.5)


def test_the_untestable_row():
    """The beta-scaling remark is listed as not run, for both potentials, with no value."""
    (row,) = untestable_rows("B")
    assert (row.example, row.holds, row.assumptions, row.signal, row.potential, row.value, row.margin) == (
        "7.1",
        "n/a",
        "B",
        "-",
        "both",
        None,
        None,
    )
    assert row.claim == "scaling beta near obstacles helps boundary avoidance more than raising K"
    assert row.measured == "not run: the paper gives no scaling rule"


def test_example_7_1_has_one_row_per_sentence_in_the_papers_order(fake):
    """7.1: the peak over all three signals, tracking mode within 2 s, convergence about 5 s, the drop, the walls."""
    rows = example_claims("7.1", _run(fake, peak_u_r=5.5), "paper", "A")
    assert [r.key for r in rows] == ["peak", "reaching", "convergence", "drop", "walls"]
    assert [r.kind for r in rows] == ["claim"] * 4 + ["scene"]
    assert [r.paper for r in rows] == [PAPER_VALUES["7.1"][r.claim] for r in rows]
    assert rows[0].signal == "u_r, u_theta, |a|" and rows[0].margin == pytest.approx(0.5)
    assert rows[0].holds == "yes" and rows[0].value == 5.5
    assert rows[1].margin == 0.0 and rows[1].holds == "no"  # reached at 2 s: "within 2 s" by nothing
    res = _run(fake)
    res.metrics["robot1"]["reaching_time"] = res.metrics["robot2"]["reaching_time"] = 1.998
    assert example_claims("7.1", res, "paper", "A")[1].holds == "at the edge"  # by less than a step
    assert rows[2].margin == pytest.approx(1.0 - 2.0) and rows[2].holds == "partly"  # 3 s is 40 % off 5 s
    assert rows[3].margin == pytest.approx(3.0 - 2.0) and rows[3].holds == "yes"
    assert all((r.example, r.potential, r.assumptions, r.worst_h) == ("7.1", "paper", "A", 1e-3) for r in rows)


def test_example_7_2_and_7_3_rows(fake):
    rows = example_claims("7.2", _run(fake, peak_accel=4.5), "corrected", "B")
    assert [r.key for r in rows] == ["peak", "convergence", "drop", "diversion"]
    assert rows[0].margin == pytest.approx(-0.5) and rows[0].holds == "partly"
    assert rows[1].margin == pytest.approx(0.5) and rows[1].unit == "s"
    rows = example_claims("7.3", _run(fake, peak_u_r=17.0, peak_u_theta=12.0, peak_accel=16.0), "paper", "A")
    assert [r.key for r in rows] == [
        "spike",
        "convergence",
        "drop",
        "round-r1",
        "disc-after",
        "converges",
        "spike-cause",
    ]
    assert rows[0].measured == "R2 u_r 17, u_theta 12, |a| 16"
    assert rows[0].margin == pytest.approx(3.4 - 5.0) and rows[0].value == 12.0
    with pytest.raises(ValueError, match="^example: expected one of"):
        example_claims("7.4", _run(fake), "paper", "A")


def test_with_best_and_with_ideal_copy_the_twins_numbers():
    row = ClaimRow("7.1", "peak control", "< 6", "R1 9", "no", "A", "s", "paper", 9.0, -3.0, -3.0, key="peak")
    twin = ClaimRow("7.1", "peak control", "< 6", "R1 2", "yes", "B", "s", "paper", 2.0, 4.0, 4.0, key="peak")
    best = with_best(row, twin, "80 % (70-90 %)", "+4.2 (found)")
    assert (best.best_measured, best.best_holds, best.best_value, best.best_margin) == ("R1 2", "yes", 2.0, 4.0)
    assert (best.share, best.found, best.margin) == ("80 % (70-90 %)", "+4.2 (found)", -3.0)
    ideal = with_ideal(row, twin)
    assert (ideal.ideal_holds, ideal.ideal_margin) == ("yes", 4.0)
    for other in (
        ClaimRow("7.2", "peak control", "< 6", "R1 2", "yes", "B", "s", "paper", 2.0),
        ClaimRow("7.1", "peak control", "< 6", "R1 2", "yes", "B", "s", "corrected", 2.0),
    ):
        with pytest.raises(ValueError, match="^twin: 'peak control'"):
            with_best(row, other)


def test_markdown_shows_each_margin_with_its_unit_and_the_search_columns():
    row = ClaimRow(
        "7.2", "convergence", "within 4 s", "R1 4.4 s", "no", "A", "r", "paper", 4.4, -0.4, -0.4, unit="s", key="c"
    )
    best = with_best(
        row,
        ClaimRow("7.2", "convergence", "within 4 s", "R1 3.9 s", "yes", "B", "r", "paper", 3.9, 0.1, 0.1, unit="s"),
        "",
        "+0.1 s (found)",
    )
    header, rule, line = claims_markdown([best]).splitlines()
    assert header == (
        "| example | claim | paper | signal | potential | A: measured | margin | holds "
        "| B: measured | margin | holds | share of the space holding (95 %) | largest margin found |"
    )
    assert rule == "|" + "---|" * 13
    assert line == (
        "| 7.2 | convergence | within 4 s | r | paper | R1 4.4 s | -0.4 s | no "
        "| R1 3.9 s | +0.1 s | yes | - | +0.1 s (found) |"
    )
    assert claims_markdown([ClaimRow("7.1", "x", "y", "|a|", "n/a", "A", "-", "both")]).splitlines()[2] == (
        "| 7.1 | x | y | - | both | \\|a\\| | - | n/a |"
    )


def test_margin_text_and_records_of_infinite_margins():
    assert margin_text(0.4213, "s") == "+0.421 s" and margin_text(-3.0, "") == "-3"
    assert margin_text(-math.inf, "") == "-inf" and margin_text(None, "s") == "-"
    row = ClaimRow("7.1", "c", "p", "m", "no", "A", "s", "paper", None, -math.inf, -math.inf)
    (rec,) = claims_records([row])
    assert rec["margin"] == "-inf" and rec["value"] is None


def test_gain_claim_text_and_value():
    """The gain remark lists the largest safe multiple per K and its value is the gain from the first K to the last."""
    row = gain_claim({4.0: [True, True, False], 1.0: [False, False, False]}, (1.0, 2.0, 3.0), "corrected", "B")
    assert row.measured == "largest safe speed multiple K=1: 0, K=4: 2"
    assert (row.holds, row.value, row.potential, row.assumptions) == ("yes", 2.0, "corrected", "B")
    assert row.claim == "raising K widens the range of safe initial velocities" and row.margin is None
    grows = gain_claim(
        {1.0: [True, False, False], 2.0: [True, True, True], 4.0: [True, True, False]}, (1.0, 2.0, 3.0), "paper", "A"
    )
    assert grows.holds == "no" and grows.value == pytest.approx(1.0)  # 1 -> 3 -> 2: shrinks at the end
    with pytest.raises(ValueError):
        gain_claim({1.0: [True, False]}, (1.0, 2.0, 3.0), "paper", "A")


def test_earlier_method_text(fake):
    """Claim 7.4 lists each ratio to 2 decimals; the n/a row says why by default."""
    tr = _run(fake).robot("robot1")

    def res(a, b):
        return fake.run(
            {"robot1": tr, "robot2": tr},
            {"robot1": fake.metrics(convergence_time=a), "robot2": fake.metrics(convergence_time=b)},
        )

    row = earlier_method_claim({"7.1": res(1.0, 3.0)}, {"7.1": res(4.0, 4.0)}, "paper", "A")
    assert row.measured == "against a reconstruction of [5]: 7.1 R1 0.25, 7.1 R2 0.75"
    assert (row.holds, row.value, row.claim, row.signal, row.paper) == (
        "partly",
        0.75,
        EARLIER_CLAIM,
        EARLIER_SIGNAL,
        "< 1/2",
    )
    none = earlier_method_claim({"7.1": res(1.0, 3.0)}, None, "corrected", "B")
    assert (none.measured, none.holds, none.potential, none.assumptions) == (NOT_IN_IDEAL, "n/a", "corrected", "B")
    row = earlier_method_claim({"7.1": res(1.0, None)}, {"7.1": res(4.0, 4.0)}, "paper", "A")
    assert row.holds == "partly" and row.measured.endswith(" (7.1 R2: not converged)")


def test_rows_frame_has_every_field():
    row = ClaimRow("7.1", "peak control", "< 6", "R1 9", "no", "A", "u_r", "paper", 9.0)
    frame = rows_frame([row])
    assert list(frame.columns)[:10] == [
        "example",
        "claim",
        "paper",
        "measured",
        "holds",
        "assumptions",
        "signal",
        "potential",
        "value",
        "margin",
    ]
    assert {"found", "share", "best_margin", "ideal_margin", "worst_h", "key", "kind"} <= set(frame.columns)
    assert frame.loc[0, "value"] == 9.0 and sentence("7.1", "peak").claim == "peak control"
