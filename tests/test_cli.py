import json
import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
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
    # One rule for the CLI and the runner: a chunk is what the batch engine
    # advances together, so a drift would change sweep speed silently.
    from tsm_analysis.paper.search.run import SEARCH_CHUNK_SIZE
    from tsm_analysis.paper.search.run import STUDY as SEARCH
    from tsm_analysis.studies import DEFAULT_CHUNK_SIZE, get_study
    from tsm_analysis.studies.runner import study_chunk_size

    assert build_parser().parse_args(["sweep", "convergence"]).chunk_size is None  # the study decides
    assert study_chunk_size(get_study("convergence")) == DEFAULT_CHUNK_SIZE >= 1
    assert study_chunk_size(SEARCH) == SEARCH_CHUNK_SIZE != DEFAULT_CHUNK_SIZE
    assert study_chunk_size(SEARCH, 7) == study_chunk_size(get_study("convergence"), 7) == 7


@pytest.fixture
def no_work(monkeypatch):
    """Every entry point that simulates raises if a command reaches it."""
    import tsm_analysis.bench
    import tsm_analysis.engines.control
    import tsm_analysis.paper.reproduce
    import tsm_analysis.studies
    import tsm_analysis.studies.demo  # noqa: F401  (registers runner-demo)

    def refuse(*args, **kwargs):
        raise AssertionError("the command ran before its arguments were checked")

    monkeypatch.setattr(tsm_analysis.engines.control, "simulate", refuse)
    monkeypatch.setattr(tsm_analysis.studies, "run_study", refuse)
    monkeypatch.setattr(tsm_analysis.bench, "run_bench", refuse)
    monkeypatch.setattr(tsm_analysis.paper.reproduce, "reproduce", refuse)


@pytest.fixture
def read_only(tmp_path, monkeypatch):
    """A folder nobody may write to."""
    folder = tmp_path / "locked"
    folder.mkdir()
    folder.chmod(0o555)
    if getattr(os, "geteuid", lambda: -1)() == 0:
        # root writes anywhere, so os.access says yes: answer as it does for a user.
        real = os.access
        monkeypatch.setattr(
            os, "access", lambda p, mode, **kw: False if Path(p) == folder and mode & os.W_OK else real(p, mode, **kw)
        )
    yield folder
    folder.chmod(0o755)


def _error_line(capsys) -> str:
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    return err.rstrip("\n")


def _outputs(tmp_path, read_only):
    file = tmp_path / "plain.txt"
    file.write_text("x")
    missing = tmp_path / "missing"
    return [
        (
            ["simulate", "directionless", "--json", f"{missing}/m.json"],
            f"--json: {missing}/m.json: no such folder {missing}",
        ),
        (["simulate", "directionless", "--json", str(tmp_path)], f"--json: {tmp_path}: is a folder"),
        (["simulate", "directionless", "--json", f"{file}/m.json"], f"--json: {file}/m.json: {file} is not a folder"),
        (["simulate", "directionless", "--json", f"{read_only}/m.json"], f"--json: {read_only}/m.json: the folder"),
        (["bench", "--quick", "--json", f"{missing}/b.json"], f"--json: {missing}/b.json: no such folder {missing}"),
        (["bench", "--quick", "--json", f"{read_only}/b.json"], f"--json: {read_only}/b.json: the folder"),
        (["sweep", "runner-demo", "--quick", "--out", str(file)], f"--out: {file}: is a file, not a folder"),
        (["sweep", "runner-demo", "--out", f"{file}/sub/dir"], f"--out: {file}/sub/dir: {file} is a file"),
        (
            ["sweep", "runner-demo", "--out", str(read_only)],
            f"--out: {read_only}: the folder {read_only} is not writable",
        ),
        (
            ["sweep", "runner-demo", "--out", f"{read_only}/new"],
            f"--out: {read_only}/new: the folder {read_only} is not",
        ),
        (["reproduce", "--quick", "--out", str(file)], f"--out: {file}: is a file, not a folder"),
        (["reproduce", "--quick", "--out", f"{read_only}/figs"], f"--out: {read_only}/figs: the folder {read_only}"),
    ]


def test_unwritable_outputs_are_refused_before_any_work(tmp_path, read_only, no_work, capsys):
    for argv, message in _outputs(tmp_path, read_only):
        assert main(argv) == 2, argv
        assert _error_line(capsys).startswith(f"error: {message}"), argv
    assert not (tmp_path / "missing").exists() and not (read_only / "new").exists()


def test_outputs_that_do_not_exist_yet_are_accepted(tmp_path):
    from tsm_analysis.cli import check_output_file, check_output_folder

    check_output_file("--json", str(tmp_path / "new.json"))
    check_output_folder("--out", str(tmp_path / "a" / "b"))
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["sweep", "runner-demo", "--workers", "0"], "error: --workers: expected an integer >= 1, got 0"),
        (["sweep", "runner-demo", "--chunk-size", "0"], "error: --chunk-size: expected an integer >= 1, got 0"),
        (["sweep", "no-such-study"], "error: STUDY: unknown study 'no-such-study'"),
        (["sweep", "paper-search", "--samples", "12"], "error: --samples: expected a power of two >= 2"),
        (["sweep", "convergence", "--samples", "8"], "error: --samples: convergence has no sample count"),
        (["simulate", "no-such-scene"], "error: SCENARIO: unknown scenario 'no-such-scene'"),
    ],
)
def test_errors_name_the_flag_the_user_gave(argv, message, tmp_path, no_work, capsys):
    assert main([*argv, *(["--out", str(tmp_path)] if argv[0] == "sweep" else [])]) == 2
    assert _error_line(capsys).startswith(message)


def test_a_missing_scenario_file_is_named(tmp_path, no_work, capsys):
    missing = tmp_path / "x.toml"
    assert main(["simulate", str(missing)]) == 2
    assert _error_line(capsys) == f"error: SCENARIO: no scenario file at {str(missing)!r}"


def test_a_bad_scenario_field_is_prefixed_with_the_file(tmp_path, no_work, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(
        '[controller]\nK = "1.5"\n'
        '[[robots]]\nposition = [1, 1]\n[robots.target]\nkind = "stationary"\nposition = [0, 0]\n'
    )
    assert main(["simulate", str(bad)]) == 2
    assert _error_line(capsys) == f"error: {bad}: controller.K: expected a number, got '1.5' (str)"


def test_an_unreachable_dask_scheduler_is_one_line(tmp_path, no_work, monkeypatch, capsys):
    pytest.importorskip("distributed")
    from tsm_analysis.studies import executors

    monkeypatch.setattr(executors, "DASK_TIMEOUT", "1s")
    argv = ["sweep", "runner-demo", "--quick", "--out", str(tmp_path), "--dask", "tcp://127.0.0.1:1"]
    assert main(argv) == 2
    assert _error_line(capsys).startswith("error: --dask: cannot reach scheduler at 'tcp://127.0.0.1:1'")


@pytest.mark.skipif(not Path("/proc/self").exists(), reason="needs Linux's /proc")
@pytest.mark.parametrize(
    ("argv", "flag", "what"),
    [
        (["sweep", "runner-demo", "--quick", "--out", "/proc/tsm-out"], "--out", "a folder"),
        (["reproduce", "--quick", "--out", "/proc/tsm-out/figures"], "--out", "a folder"),
        (["fuzz", "--scenes", "2", "--out", "/proc/tsm-out"], "--out", "a folder"),
        (["simulate", "directionless", "--json", "/proc/tsm.json"], "--json", "a file"),
        (["bench", "--quick", "--json", "/proc/tsm.json"], "--json", "a file"),
    ],
)
def test_an_output_that_cannot_be_created_is_refused_up_front_even_where_permissions_say_yes(
    argv, flag, what, no_work, capsys
):
    # /proc takes no new file or folder, whatever os.access says (and it says yes to root).
    assert main(argv) == 2
    line = _error_line(capsys)
    assert line.startswith(f"error: {flag}: /proc/tsm") and f"cannot create {what} in /proc" in line, line


def test_the_output_checks_try_what_they_check(tmp_path, monkeypatch):
    import tempfile

    from tsm_analysis.cli import check_output_file, check_output_folder

    def refuse(*args, **kwargs):
        raise PermissionError(13, "Read-only file system")

    monkeypatch.setattr(tempfile, "mkstemp", refuse)
    monkeypatch.setattr(tempfile, "mkdtemp", refuse)
    with pytest.raises(
        ValueError, match=rf"^--json: {tmp_path}/a.json: cannot create a file in {tmp_path} \(Read-only"
    ):
        check_output_file("--json", str(tmp_path / "a.json"))
    with pytest.raises(ValueError, match=rf"^--out: {tmp_path}/new: cannot create a folder in {tmp_path} \(Read-only"):
        check_output_folder("--out", str(tmp_path / "new"))
    with pytest.raises(ValueError, match=rf"^--out: {tmp_path}: cannot create a file in {tmp_path}"):
        check_output_folder("--out", str(tmp_path))
    monkeypatch.undo()
    existing = tmp_path / "kept.json"
    existing.write_text("kept")
    check_output_file("--json", str(existing))
    assert existing.read_text() == "kept" and sorted(p.name for p in tmp_path.iterdir()) == ["kept.json"]


def test_an_os_error_after_the_checks_is_one_line(tmp_path, monkeypatch, capsys):
    import tsm_analysis.studies
    import tsm_analysis.studies.demo  # noqa: F401  (registers runner-demo)

    def full(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(tsm_analysis.studies, "write_outputs", full)
    assert main(["sweep", "runner-demo", "--quick", "--out", str(tmp_path)]) == 1
    assert capsys.readouterr().err.splitlines()[-1] == "error: [Errno 28] No space left on device"


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["fuzz", "--seed", "-1"], "error: --seed: expected an integer >= 0, got -1"),
        (["fuzz", "--scenes", "0"], "error: --scenes: expected an integer >= 1, got 0"),
    ],
)
def test_fuzz_names_its_flags(argv, message, tmp_path, no_work, capsys):
    assert main([*argv, "--out", str(tmp_path)]) == 2
    assert _error_line(capsys) == message


def test_a_memory_guard_error_starts_with_the_file_like_every_scene_error(tmp_path, no_work, capsys):
    big = tmp_path / "big.toml"
    big.write_text(
        "[simulation]\nh = 1e-6\nhorizon = 1000.0\n"
        '[[robots]]\nposition = [1, 1]\n[robots.target]\nkind = "stationary"\nposition = [0, 0]\n'
    )
    assert main(["simulate", str(big)]) == 2
    assert _error_line(capsys).startswith(f"error: {big}: simulation.h, simulation.horizon: 1,000,000,000 steps")


def test_a_warning_at_the_command_line_is_one_line_without_code(tmp_path, capsys):
    singular = tmp_path / "singular.toml"
    singular.write_text(
        "[controller]\nm = 2\nn = 5\nallow_singular = true\n[simulation]\nhorizon = 0.01\n"
        '[[robots]]\nposition = [1, 1]\n[robots.target]\nkind = "stationary"\nposition = [0, 0]\n'
    )
    assert main(["simulate", str(singular)]) == 0
    warned = [line for line in capsys.readouterr().err.splitlines() if "singular" in line]
    assert warned == ["warning: singular: 2m <= n (m=2, n=5): u_r is singular as r -> 0 (SingularExponentWarning)"]
    import warnings

    assert warnings.showwarning.__name__ != "_show_warning"  # put back after the command


@pytest.mark.parametrize("command", ["fuzz", "bench", "sweep", "verify", "reproduce", "simulate"])
def test_help_shows_percent_signs_once(command, capsys):
    with pytest.raises(SystemExit):
        main([command, "--help"])
    assert "%%" not in capsys.readouterr().out


def test_sweep_prints_a_summary_and_where_the_table_is_unless_asked(tmp_path, capsys):
    import tsm_analysis.studies.demo  # noqa: F401  (registers runner-demo)

    assert main(["sweep", "runner-demo", "--quick", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out.splitlines()
    columns = len(pd.read_csv(tmp_path / "runner-demo.csv").columns)
    shown = min(columns, 8)
    assert out[0] == f"runner-demo: 24 rows x {columns} columns; the first 5 rows, {shown} columns:"
    written = sorted(p for p in tmp_path.iterdir() if p.is_file())
    assert len(out[1].split()) == shown and sorted(out[8:]) == [f"wrote {p}" for p in written]  # 5 rows at 2-6
    assert out[7] == f"the whole table: {tmp_path / 'runner-demo.csv'} (or sweep --table to print it)"
    assert main(["sweep", "runner-demo", "--quick", "--out", str(tmp_path), "--table"]) == 0
    whole = capsys.readouterr().out.splitlines()
    table = pd.read_csv(tmp_path / "runner-demo.csv")
    assert len(whole) == len(table) + 1 + len([p for p in tmp_path.iterdir() if p.is_file()])


def test_verify_shows_a_bar_of_its_checks_each_named(monkeypatch, capsys):
    import time

    import tsm_analysis.verification.theorems as verification

    def slow() -> float:
        time.sleep(0.6)  # past the bar's half-second delay, so it is drawn
        return 1.0

    checks = [
        verification.Check("slow case", 1.0, slow, 0.1),
        verification.Check("quick case", 2.0, lambda: 2.0, 0.1),
        verification.Check("bound case", 1.0, lambda: 0.61, 0.0, bound=True),  # 0.39 inside its bound
    ]
    monkeypatch.setattr(verification, "default_checks", lambda: checks)
    assert main(["verify"]) == 0
    captured = capsys.readouterr()
    bar = captured.err.replace("\r", "\n")
    assert "verify: " in bar and "3/3 [" in bar and "check/s, slow case]" in bar, bar
    header, *rows, last = captured.out.rstrip().splitlines()
    assert header.split() == ["case", "rule", "theory", "measured", "error", "tolerance", "result"]
    # A bound's row shows how far above the bound the value lies (0 inside it), never the margin below.
    assert rows[2].split()[-5:] == ["1", "0.61", "0", "0", "PASS"], rows
    assert last == "3 passed, 0 failed"
