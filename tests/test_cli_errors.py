"""A user's mistake is one line and exit 2; a bug keeps its traceback."""

import subprocess
import sys

import pytest

from tsm_analysis.cli import main
from tsm_analysis.scenario import ScenarioError, UserError

BAD_K = (
    '[controller]\nK = "1.5"\n[[robots]]\nposition = [1, 1]\n[robots.target]\nkind = "stationary"\nposition = [0, 0]\n'
)


def test_a_bad_scene_is_one_line_and_exit_2(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(BAD_K)
    assert main(["simulate", str(bad)]) == 2
    assert capsys.readouterr().err == f"error: {bad}: controller.K: expected a number, got '1.5' (str)\n"


def test_a_bad_argument_is_one_line_and_exit_2(tmp_path, capsys):
    assert main(["fuzz", "--seed", "-1", "--out", str(tmp_path)]) == 2
    assert capsys.readouterr().err == "error: --seed: expected an integer >= 0, got -1\n"


@pytest.mark.parametrize("error", [ValueError("a bug's message"), RuntimeError("a bug's message")])
def test_a_bug_is_not_taken_for_a_user_error(error, monkeypatch, capsys):
    import tsm_analysis.scenario

    def broken(name_or_path):
        raise error

    monkeypatch.setattr(tsm_analysis.scenario, "load_scenario", broken)
    with pytest.raises(type(error), match="a bug's message"):
        main(["simulate", "directionless"])
    assert "error:" not in capsys.readouterr().err


def test_a_bug_exits_non_zero_with_its_traceback():
    # The command as a user runs it, with a function it calls broken by a plain ValueError.
    code = (
        "import sys, tsm_analysis.scenario as s\n"
        "def broken(name_or_path):\n"
        "    raise ValueError('a bug in the loader')\n"
        "s.load_scenario = broken\n"
        "from tsm_analysis.cli import main\n"
        "sys.exit(main(['simulate', 'directionless']))\n"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert run.returncode not in (0, 2), run
    assert run.stderr.startswith("Traceback (most recent call last):"), run.stderr
    assert run.stderr.rstrip().endswith("ValueError: a bug in the loader"), run.stderr
    assert "error: " not in run.stderr


def test_user_errors_are_value_errors():
    assert issubclass(ScenarioError, UserError) and issubclass(UserError, ValueError)
