import json
import subprocess
import sys

import pytest

from tsm_analysis.cli import build_parser, main


def test_simulate_prints_metrics_and_writes_json(tmp_path, capsys):
    out = tmp_path / "m.json"
    assert main(["simulate", "directionless", "--json", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "converged" in printed and "robot1" in printed
    doc = json.loads(out.read_text())
    assert doc["scenario"] == "directionless"
    robot = doc["robots"][0]
    assert robot["name"] == "robot1" and robot["status"] == "converged"
    for key in (
        "convergence_time",
        "reaching_time",
        "peak_u_r",
        "peak_u_theta",
        "peak_accel",
        "min_clearance",
        "control_effort",
    ):
        assert key in robot


def test_bad_scenario_is_a_clear_error(capsys, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(
        "[controller]\nK = -1.0\n"
        "[[robots]]\nposition = [1, 1]\n"
        '[robots.target]\nkind = "stationary"\nposition = [0, 0]\n'
    )
    assert main(["simulate", str(bad)]) == 2
    assert "controller.K" in capsys.readouterr().err


def test_every_subcommand_has_help_with_an_example():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    assert {"simulate", "verify", "sweep"} <= set(sub.choices)
    for name, p in sub.choices.items():
        assert p.epilog and "example: tsm-analysis" in p.epilog, name


@pytest.mark.parametrize("module", [["-m", "tsm_analysis"]])
def test_python_dash_m(module):
    proc = subprocess.run([sys.executable, *module, "--help"], capture_output=True, text=True, check=True)
    assert "simulate" in proc.stdout


def test_sweep_chunk_size_defaults_agree():
    # One default for the CLI and the runner: a chunk is what the batch
    # engine advances together, so a drift would change sweep speed silently.
    import inspect

    from tsm_analysis.studies import DEFAULT_CHUNK_SIZE, run_study

    args = build_parser().parse_args(["sweep", "convergence"])
    assert args.chunk_size == DEFAULT_CHUNK_SIZE
    assert inspect.signature(run_study).parameters["chunk_size"].default == DEFAULT_CHUNK_SIZE
    assert DEFAULT_CHUNK_SIZE >= 1
