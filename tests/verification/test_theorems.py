import re
from pathlib import Path

import pytest

from tsm_analysis.cli import main
from tsm_analysis.verification.theorems import Check, run_checks


@pytest.mark.slow
def test_verify_passes_and_prints_the_table(capsys):
    assert main(["verify"]) == 0
    out = capsys.readouterr().out
    assert " rule " in out and " error " in out and "failed" in out and " PASS" in out and "FAIL" not in out
    # The README quotes the last line.
    readme = (Path(__file__).resolve().parents[2] / "README.md").read_text()
    (quoted,) = re.findall(r"Its last\s+line reads `([^`]+)`", readme)
    assert out.rstrip().splitlines()[-1] == quoted


def test_a_failing_check_fails():
    table = run_checks([Check("wrong", 1.0, lambda: 1.5, 0.1)])
    assert not table["passed"].iloc[0]
    assert (table["result"].iloc[0], table["rule"].iloc[0]) == ("FAIL", "|measured - theory| / theory <= 0.1")
    bound = run_checks([Check("bound", 1.0, lambda: 0.5, 0.0, bound=True)])
    assert bound["passed"].iloc[0]
    assert (bound["result"].iloc[0], bound["rule"].iloc[0]) == ("PASS", "measured <= theory")
    exact = run_checks([Check("count", 0.0, lambda: 0.0, 0.5, absolute=True)])
    assert exact["rule"].iloc[0] == "|measured - theory| <= 0.5"
