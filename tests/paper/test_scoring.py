"""Claim margins and the search's score, on hand-built claim rows."""

from __future__ import annotations

import math

import pytest

from tsm_analysis.paper.claims import ClaimRow
from tsm_analysis.paper.scoring import claim_key, claim_margin, claim_name, claims_held, score, sensitivity_value


def row(paper: str, value, holds: str = "yes", signal: str = "u_r", claim: str = "c") -> ClaimRow:
    return ClaimRow("7.1", claim, paper, "", holds, "A", signal, "paper", value)


@pytest.mark.parametrize(
    ("paper", "value", "margin"),
    [
        ("< 6", 3.0, 0.5),
        ("< 6", 9.0, -0.5),
        ("within 2 s", 1.0, 0.5),
        ("under 4 s", 5.0, -0.25),
        ("about 5 s", 5.5, 0.5),  # 10 % off, half the 20 % of a yes
        ("about 5 s", 4.0, 0.0),  # exactly at the 20 % edge
        ("about 17", 34.0, -4.0),
        ("sharp drop", 3.0, 0.5),
        ("sharp drop", 1.0, -0.5),
    ],
)
def test_margin_is_the_signed_relative_distance_inside_the_bound(paper, value, margin):
    assert claim_margin(row(paper, value)) == pytest.approx(margin)


def test_missing_values_and_collisions_are_minus_one():
    assert claim_margin(row("< 6", None)) == -1.0
    assert claim_margin(row("< 6", math.nan)) == -1.0
    assert claim_margin(row("< 6", 1.0), collided=True) == -1.0


def test_diversion_margin_follows_its_verdict():
    assert [claim_margin(row("both", 0.3, h)) for h in ("yes", "partly", "no")] == [0.5, 0.0, -0.5]


def test_unknown_claim_form_is_an_error():
    with pytest.raises(ValueError, match="row.paper"):
        claim_margin(row("roughly 3", 1.0))


def test_score_counts_claims_then_breaks_ties_by_margin():
    rows = [row("< 6", 1.0, "yes"), row("< 6", 1.0, "partly"), row("< 6", 1.0, "no")]
    assert claims_held(rows) == 1.5
    margins = [0.5, 0.0, -1.0]
    expected = 1.5 + 0.1 * (math.tanh(0.5) + math.tanh(-1.0)) / 3
    assert score(rows, margins) == pytest.approx(expected)
    # A whole claim outweighs any margins: 0.1 * mean(tanh) lies in (-0.1, 0.1).
    assert score(rows[:1], [-50.0]) > score(rows[1:2], [50.0])
    with pytest.raises(ValueError, match="margins"):
        score(rows, margins[:2])


def test_sensitivity_value_censors_missing_times_at_the_horizon():
    assert sensitivity_value(row("within 2 s", None, signal="S1, S2"), 10.0) == 10.0
    assert sensitivity_value(row("about 5 s", None, signal="r"), 8.0) == 8.0
    assert sensitivity_value(row("sharp drop", None), 10.0) == 0.0
    assert sensitivity_value(row("< 6", 2.5), 10.0) == 2.5
    assert claim_key(row("< 6", 1.0, claim="peak control")) == "peak control [u_r]"


def test_a_bound_with_a_decimal_point_is_read_whole():
    """'< 2.5' is a bound of 2.5 (not 25): a value of 2 is 0.2 inside it."""
    assert claim_margin(row("< 2.5", 2.0)) == pytest.approx(0.2)
    assert claim_margin(row("about 1.5 s", 1.5)) == pytest.approx(1.0)


def test_claim_name_strips_the_last_signal_only():
    """claim_name undoes claim_key, keeping brackets that belong to the claim's own text."""
    assert claim_name(claim_key(row("< 6", 1.0, signal="|a|", claim="peak control"))) == "peak control"
    assert claim_name("times less than [4, 5] [u_r]") == "times less than [4, 5]"
    assert claim_name("no signal") == "no signal"


@pytest.mark.parametrize(("rows", "margins"), [([], []), ([row("< 6", 1.0)], []), ([row("< 6", 1.0)], [0.1, 0.2])])
def test_score_needs_one_margin_per_row(rows, margins):
    """Mismatched or empty rows and margins raise a ValueError naming margins."""
    with pytest.raises(ValueError, match=r"^margins: expected one margin per row"):
        score(rows, margins)
