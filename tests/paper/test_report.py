"""paper/README.md: every rendered block is current, and every number of its prose is backed."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from tsm_analysis.paper.report import ALLOWED, BACKED, RENDERERS, blocks, prose, unbacked_numbers

ROOT = Path(__file__).resolve().parents[2]
REPORT = ROOT / "paper" / "README.md"


@pytest.mark.parametrize("name", sorted(RENDERERS))
def test_every_rendered_block_is_current(name):
    """Each block is its renderer's output from the committed tables (python -m tsm_analysis.paper.report)."""
    found = blocks(REPORT.read_text())
    assert name in found, f"paper/README.md has no {name} block"
    assert found[name] == RENDERERS[name](ROOT), name


def test_the_prose_holds_no_number_that_nothing_backs():
    """Outside the blocks only the paper's own values and structural numbers may stand (ALLOWED)."""
    left = unbacked_numbers(REPORT.read_text())
    assert left == [], "\n".join(f"prose line {i}: {n!r} in {line!r}" for i, n, line in left)


@pytest.mark.parametrize(
    ("planted", "number"),
    [
        ("They move the times by under 0.1 s.", "0.1"),  # 0.1 is the paper's lambda_i, not a time
        ("The table moves 7.2 by -0.60 s.", "0.60"),
        ("A's spike is 2-10.", "10"),
        ("The ratios are 0.3-1.2.", "0.3"),
        ("It converged at 3.89 s, 6.44 from its target.", "3.89"),
        ("Tracking mode within 2 s holds in 12 settings.", "12"),
    ],
)
def test_a_planted_number_is_found(planted, number):
    text = REPORT.read_text()
    # Planted in the prose after the first heading, outside every block.
    at = text.index("\n## 1.")
    planted_text = text[:at] + "\n" + planted + "\n" + text[at:]
    found = [n for _, n, _ in unbacked_numbers(planted_text)]
    assert number in found


def test_the_papers_own_values_and_structural_numbers_pass():
    ok = (
        "Section 7.2 says (eq. 4, Figures 4-6, flaw 3, refs [4, 5]): peaks < 6 and < 4, a spike of about 17, "
        "tracking mode within 2 s, convergence in about 5 s and within 4 s, with K = 1.0, lambda_i = 0.1, "
        "m = 3, n = 5 and 7.1's p = (5.0, -3.5), v = (0.4, -1.8)."
    )
    assert unbacked_numbers("# t\n\n" + ok + "\n") == []
    assert all(reason for _, reason in ALLOWED)


@pytest.mark.parametrize(("pattern", "what", "check"), BACKED)
def test_every_backed_number_is_its_records(pattern, what, check):
    assert check(), f"{pattern!r} is no longer what {what} says"


def test_prose_drops_blocks_comments_and_link_targets():
    text = "a 1.5\n<!-- x:begin -->\n3.7\n<!-- x:end -->\n[see](../docs/method.md#11-x) <!-- 9.9 -->\n"
    assert "3.7" not in prose(text) and "9.9" not in prose(text) and "method" not in prose(text)
    assert [n for _, n, _ in unbacked_numbers(text)] == ["1.5"]


def test_the_report_says_found_or_not_found_never_cannot_hold():
    """A finite search cannot show a claim impossible; the report says what it found and in how many evaluations."""
    text = REPORT.read_text()
    for phrase in ("cannot hold", "does not hold in the plausible space", "the space does not support"):
        assert phrase not in text.lower(), phrase
    assert (
        re.search(r"not found in [\d,]+ settings", blocks(text)["findings"], re.I)
        or "Not found" not in blocks(text)["findings"]
    )
