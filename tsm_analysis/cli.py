"""The ``tsm-analysis`` command line.

Each subcommand lives in a function ``add_<name>(subparsers)`` that builds its
parser and sets ``func``; :data:`COMMANDS` lists them in the order of
``--help``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import warnings
from collections.abc import Callable
from pathlib import Path

import pandas as pd

from tsm_analysis.results.metrics import METRIC_KEYS
from tsm_analysis.scenario.errors import UserError


def _scenario_message(message: str, given: str) -> str:
    # The library names its parameter; the user gave the SCENARIO argument.
    if message.startswith("name_or_path: "):
        return "SCENARIO: " + message.removeprefix("name_or_path: ")
    return f"{given}: {message}"


def _probe(flag: str, value: str, folder: Path, make_folder: bool = False) -> None:
    # Write (and remove) a file, or a folder, in `folder`: os.access answers for the permission bits
    # only, so root, a read-only mount or a pseudo file system (/proc) would pass it and fail later.
    try:
        if make_folder:
            os.rmdir(tempfile.mkdtemp(prefix=".tsm-analysis-probe-", dir=folder))
        else:
            fd, name = tempfile.mkstemp(prefix=".tsm-analysis-probe-", dir=folder)
            os.close(fd)
            os.unlink(name)
    except OSError as exc:
        what = "a folder" if make_folder else "a file"
        raise UserError(f"{flag}: {value}: cannot create {what} in {folder} ({exc.strerror or exc})") from None


def check_output_file(flag: str, value: str) -> None:
    """Check that a file can be written at `value` before any work starts.

    Parameters
    ----------
    flag : str
        The option that names it (``--json``), for the message.
    value : str
        The path the user gave.

    Returns
    -------
    None
        Raises UserError (``--json: /x/y.json: no such folder /x``) if the
        path is a folder, its folder is missing or not a folder, or the file
        or its folder is not writable: by its permissions, and by trying (a
        file is made and removed in the folder, an existing file opened for
        appending), which also catches what permissions do not say (a
        read-only mount, ``/proc``, root's writes).
    """
    path = Path(value)
    parent = path.parent
    try:
        if path.is_dir():
            raise UserError(f"{flag}: {value}: is a folder, not a file")
        if not parent.exists():
            raise UserError(f"{flag}: {value}: no such folder {parent}")
        if not parent.is_dir():
            raise UserError(f"{flag}: {value}: {parent} is not a folder")
        if path.exists():
            if not os.access(path, os.W_OK):
                raise UserError(f"{flag}: {value}: the file is not writable")
            with path.open("a"):  # opened for appending, so nothing in it changes
                pass
        elif not os.access(parent, os.W_OK | os.X_OK):
            raise UserError(f"{flag}: {value}: the folder {parent} is not writable")
        else:
            _probe(flag, value, parent)
    except OSError as exc:
        raise UserError(f"{flag}: {value}: {exc.strerror or exc}") from None


def check_output_folder(flag: str, value: str) -> None:
    """Check that files can be written under the folder `value` before any work starts.

    Parameters
    ----------
    flag : str
        The option that names it (``--out``), for the message.
    value : str
        The folder the user gave; it and its parents may not exist yet (they
        are created), but the nearest one that exists must be a writable folder.

    Returns
    -------
    None
        Raises UserError (``--out: x: is a file, not a folder``) otherwise,
        after trying: a file is made and removed in the folder, or a folder
        in the nearest one that exists.
    """
    path = Path(value)
    try:
        if path.exists() and not path.is_dir():
            raise UserError(f"{flag}: {value}: is a file, not a folder")
        existing = path
        while not existing.exists() and existing != existing.parent:
            existing = existing.parent
        if not existing.is_dir():
            raise UserError(f"{flag}: {value}: {existing} is a file, not a folder")
        if not os.access(existing, os.W_OK | os.X_OK):
            raise UserError(f"{flag}: {value}: the folder {existing} is not writable")
        _probe(flag, value, existing, make_folder=existing != path)
    except OSError as exc:
        raise UserError(f"{flag}: {value}: {exc.strerror or exc}") from None


def check_arguments(args: argparse.Namespace) -> None:
    """Check the options of any subcommand before it runs, naming each by its flag.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments: ``json`` (an output file), ``out`` (an output
        folder), ``workers``, ``chunk_size`` and ``scenes`` (integers >= 1),
        ``seed`` (an integer >= 0) where the subcommand has them; ``samples``
        (a power of two).

    Returns
    -------
    None
        Raises UserError naming the flag and the value.
    """
    if getattr(args, "json", None) is not None:
        check_output_file("--json", args.json)
    if getattr(args, "record", False):
        check_output_file("--history", args.history)
    if getattr(args, "out", None) is not None:
        check_output_folder("--out", args.out)
    for flag, dest in (("--workers", "workers"), ("--chunk-size", "chunk_size"), ("--scenes", "scenes")):
        value = getattr(args, dest, None)
        if value is not None and value < 1:
            raise UserError(f"{flag}: expected an integer >= 1, got {value}")
    if getattr(args, "workers", None) is not None:
        from tsm_analysis.studies.executors import check_workers

        check_workers(args.workers, "--workers")  # a bound on the cores, before any process is forked
    seed = getattr(args, "seed", None)
    if seed is not None and seed < 0:
        raise UserError(f"--seed: expected an integer >= 0, got {seed}")
    samples = getattr(args, "samples", None)
    if samples is not None:
        from tsm_analysis.paper.search.cases import check_samples

        try:
            check_samples(samples)
        except ValueError as exc:
            raise UserError("--samples: " + str(exc).removeprefix("samples: ")) from None


def _print_frame(frame: pd.DataFrame) -> None:
    # A value that does not exist (no collision, no obstacle to clear) reads "-", not None or NaN.
    shown = frame.astype(object).where(frame.notna(), "-")
    with pd.option_context("display.width", 200, "display.max_columns", 50, "display.float_format", "{:.6g}".format):
        print(shown.to_string())


def _cmd_simulate(args: argparse.Namespace) -> int:
    from tsm_analysis.engines.control import simulate
    from tsm_analysis.scenario import load_scenario
    from tsm_analysis.scenario.plan import check_memory

    try:
        scenario = load_scenario(args.scenario)
        check_memory(scenario)  # before the run, named like every other error of the scene
    except (UserError, OSError) as exc:
        raise UserError(_scenario_message(str(exc), args.scenario)) from None
    result = simulate(scenario, progress=True)
    _print_frame(result.metrics_frame())
    if args.json:
        doc = {
            "scenario": scenario.name,
            "robots": [
                {"name": name, **{k: result.metrics[name][k] for k in METRIC_KEYS}} for name in scenario.robot_names
            ],
        }
        Path(args.json).write_text(json.dumps(doc, indent=2) + "\n")
        print(f"wrote {args.json}")
    return 0


def add_simulate(sub: argparse._SubParsersAction) -> None:
    """Register ``simulate SCENARIO [--json FILE]``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subparsers of the main parser.

    Returns
    -------
    None
        The parser is added to `sub`.
    """
    p = sub.add_parser(
        "simulate",
        help="simulate a scenario and print each robot's metrics",
        description="Simulate a scenario through the python-control closed loop and print each robot's metrics.",
        epilog="example: tsm-analysis simulate disc --json disc.json",
    )
    p.add_argument("scenario", metavar="SCENARIO", help="a built-in name (directionless, disc, ...) or a TOML path")
    p.add_argument("--json", metavar="FILE", help="also write the metrics as JSON to FILE")
    p.set_defaults(func=_cmd_simulate)


def _cmd_verify(args: argparse.Namespace) -> int:
    from tsm_analysis.verification.theorems import run_checks

    table = run_checks(progress=True)  # a bar of the checks, each named as it runs
    _print_frame(table.drop(columns="passed"))
    failed = int((~table["passed"]).sum())
    print(f"{len(table) - failed} passed, {failed} failed")
    return 1 if failed else 0


def add_verify(sub: argparse._SubParsersAction) -> None:
    """Register ``verify``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subparsers of the main parser.

    Returns
    -------
    None
        The parser is added to `sub`.
    """
    p = sub.add_parser(
        "verify",
        help="check simulation against the paper's theory; exit 1 on any failure",
        description="Hold simulation against the paper's theory: convergence time from the sliding surface "
        "(stationary and moving targets, two exponents), reaching time against its exact value and its Liapunov "
        "bound, each in the sampled loop (to 1e-2) and in the ideal engine (to 1e-6), the reaching bound under a "
        "matched disturbance D < K, and the quick convergence, "
        "singularity and Liapunov studies. Prints per check the case, the rule compared, theory, measured, the "
        "error, the tolerance and PASS or FAIL; exits 1 if any check fails.",
        epilog="example: tsm-analysis verify",
    )
    p.set_defaults(func=_cmd_verify)


def _cmd_sweep(args: argparse.Namespace) -> int:
    from tsm_analysis.studies import RunOptions, get_study, run_study, write_outputs
    from tsm_analysis.studies.executors import make_executor
    from tsm_analysis.studies.runner import study_chunk_size

    try:
        study = get_study(args.study)
    except ValueError as exc:
        raise UserError("STUDY: " + str(exc).removeprefix("study: ")) from None
    if study.run is None and args.samples is not None:
        raise UserError(f"--samples: {study.name} has no sample count (paper-search has)")
    chunk_size = study_chunk_size(study, args.chunk_size)
    if study.run is not None:
        with make_executor(args.workers, args.dask) as executor:
            options = RunOptions(
                engine=args.engine,
                chunk_size=chunk_size,
                executor=executor,
                out=Path(args.out),
                resume=args.resume,
                progress=True,
            )
            outcome = study.run(quick=args.quick, options=options, samples=args.samples)
        _print_frame(outcome.best)
        for path in outcome.write(Path(args.out)):
            print(f"wrote {path}")
        return 0
    with make_executor(args.workers, args.dask) as executor:
        options = RunOptions(
            engine=args.engine, chunk_size=chunk_size, executor=executor, out=Path(args.out), resume=args.resume
        )
        table = run_study(study, quick=args.quick, options=options)
    paths = write_outputs(study, table, Path(args.out))
    if args.table:
        _print_frame(table)
    else:
        _print_summary(study.name, table, paths[0])
    for path in paths:
        print(f"wrote {path}")
    return 0


#: Rows and columns of a study's table ``sweep`` shows without ``--table``.
SUMMARY_ROWS = 5
SUMMARY_COLUMNS = 8


def _print_summary(name: str, table: pd.DataFrame, csv: Path) -> None:
    # A study's table runs to hundreds of lines and dozens of columns: its size, a corner, where the rest is.
    rows, columns = min(SUMMARY_ROWS, len(table)), min(SUMMARY_COLUMNS, len(table.columns))
    print(f"{name}: {len(table):,} rows x {len(table.columns)} columns; the first {rows} rows, {columns} columns:")
    _print_frame(table.iloc[:rows, :columns])
    print(f"the whole table: {csv} (or sweep --table to print it)")


def holding_out(command: Callable[[argparse.Namespace], int]) -> Callable[[argparse.Namespace], int]:
    """Run a command that writes into ``--out`` while holding that folder's lock.

    Parameters
    ----------
    command : callable
        A subcommand taking the parsed arguments (with ``out``).

    Returns
    -------
    callable
        The command, refused with one line (UserError naming ``--out`` and the
        owner's pid) while another sweep holds the folder
        (:mod:`tsm_analysis.studies.lock`).
    """

    def run(args: argparse.Namespace) -> int:
        from tsm_analysis.studies.lock import folder_lock

        with folder_lock(Path(args.out), "--out"):
            return command(args)

    return run


def _runner_options(p: argparse.ArgumentParser) -> None:
    # Where a study's chunks run and how they are kept: shared by sweep and fuzz.
    from tsm_analysis.studies import DEFAULT_CHUNK_SIZE

    p.add_argument("--workers", type=int, default=1, metavar="N", help="local worker processes (default 1: this one)")
    p.add_argument(
        "--dask",
        metavar="ADDRESS|local",
        help="run chunks on a dask.distributed scheduler at ADDRESS, or 'local' to start a 2-worker LocalCluster",
    )
    p.add_argument("--resume", action="store_true", help="skip the chunks already written under DIR/chunks")
    p.add_argument(
        "--chunk-size",
        type=int,
        default=None,
        metavar="K",
        help=f"cases per chunk, the unit of --workers, --dask and --resume (default {DEFAULT_CHUNK_SIZE}, or the "
        "study's own: paper-search takes at most 1100, cut along batch shapes; larger chunks batch more scenes "
        "and hold more in memory)",
    )


def _cmd_fuzz(args: argparse.Namespace) -> int:
    import dataclasses
    import functools

    from tsm_analysis.studies import RunOptions, fuzz, run_study, write_outputs
    from tsm_analysis.studies.executors import make_executor

    cases = functools.partial(fuzz.cases, scenes=args.scenes, seed=args.seed)
    study = dataclasses.replace(fuzz.STUDY, cases=lambda quick: cases(quick))
    with make_executor(args.workers, args.dask) as executor:
        options = RunOptions(chunk_size=args.chunk_size, executor=executor, out=Path(args.out), resume=args.resume)
        table = run_study(study, options=options)
    summary = fuzz.summary(table)
    _print_frame(summary)
    out = Path(args.out)
    paths = write_outputs(study, table, out)
    summary.to_csv(out / "fuzz-summary.csv", index=False)
    for path in [*paths, out / "fuzz-summary.csv"]:
        print(f"wrote {path}")
    return 0


def add_fuzz(sub: argparse._SubParsersAction) -> None:
    """Register ``fuzz [--scenes N] [--seed S] [--out DIR] [--workers N] [--dask ADDRESS] [--resume]``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subparsers of the main parser.

    Returns
    -------
    None
        The parser is added to `sub`.
    """
    from tsm_analysis.studies import fuzz

    p = sub.add_parser(
        "fuzz",
        help="run seeded random scenes of every kind on the batch engine and check them",
        description="Draw valid random scenes of every kind (robots, discs, walls, targets, gains, exponents, laws, "
        "fields, Kalman filters, step sizes) from a seed, run them on the batch engine and count, with 95 % "
        "intervals: statuses, non-finite values, peak commands above 1e3 and 1e6, tunnelling through obstacles "
        "(an independent check of the recorded paths), commands after a halt, and captures lost again.",
        epilog="example: tsm-analysis fuzz --scenes 4096 --seed 7 --workers 2 --out out/fuzz",
    )
    p.add_argument("--scenes", type=int, default=fuzz.QUICK_SCENES, metavar="N", help="scenes (default %(default)s)")
    p.add_argument("--seed", type=int, default=fuzz.DEFAULT_SEED, metavar="S", help="seed (default %(default)s)")
    p.add_argument("--out", default="out/fuzz", metavar="DIR", help="output folder (default out/fuzz)")
    _runner_options(p)
    p.set_defaults(func=holding_out(_cmd_fuzz))


def add_sweep(sub: argparse._SubParsersAction) -> None:
    """Register ``sweep STUDY [--quick] [--out DIR] [--engine ENGINE] [--workers N] [--dask ADDRESS] [--resume]``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subparsers of the main parser.

    Returns
    -------
    None
        The parser is added to `sub`.
    """
    from tsm_analysis.engines import engine_names
    from tsm_analysis.studies import study_names

    names = ", ".join(study_names())
    p = sub.add_parser(
        "sweep",
        help="run a parameter study and write its table (CSV, JSON) and figure (PNG)",
        description=f"Run a registered parameter study. Studies: {names}.",
        epilog="example: tsm-analysis sweep convergence --quick --out out/sweeps",
    )
    p.add_argument("study", metavar="STUDY", help="study name")
    p.add_argument("--quick", action="store_true", help="the small size the tests use")
    p.add_argument("--out", default="out/sweeps", metavar="DIR", help="output folder (default out/sweeps)")
    p.add_argument("--engine", choices=engine_names(), default="batch", help="simulation engine (default batch)")
    p.add_argument(
        "--samples",
        type=int,
        metavar="N",
        help="paper-search only: base Sobol' samples per example (a power of two; default: the smallest giving "
        "at least 4096 settings)",
    )
    p.add_argument(
        "--table", action="store_true", help="print the whole table (default: its size, first rows and where it is)"
    )
    _runner_options(p)
    p.set_defaults(func=holding_out(_cmd_sweep))


#: Where `bench` finds the recorded history by default (relative to the working directory: a clone's root).
BENCH_HISTORY = "benchmarks/history.csv"


def _cmd_bench(args: argparse.Namespace) -> int:
    from tsm_analysis.bench import print_report, run_bench, write_json
    from tsm_analysis.bench.history import append_history, compare, current_commit, history_row, read_history

    history_path = Path(args.history)
    history = read_history(history_path)
    report = run_bench(quick=args.quick)
    print_report(report)
    row = history_row(report, current_commit())
    if args.quick:
        print("quick sizes: not compared with the recorded history (its rates are of the full sizes)")
        drops = []
    else:
        lines, drops = compare(row, history)
        print("\n".join(lines + drops))
    if args.json:
        write_json(report, Path(args.json))
        print(f"wrote {args.json}")
    if args.record:
        append_history(history_path, row)
        print(f"recorded in {history_path}")
    return 1 if drops else 0


def add_bench(sub: argparse._SubParsersAction) -> None:
    """Register ``bench [--quick] [--json FILE] [--history FILE] [--record]``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subparsers of the main parser.

    Returns
    -------
    None
        The parser is added to `sub`.
    """
    p = sub.add_parser(
        "bench",
        help="time every engine on the same scenes, against the recorded history",
        description="Time, in this process and on the same scenes, the python-control interconnect, the batch "
        "engine (compiled) at N = 1, 100, 1000, 10000, its numpy reference, a per-scenario numpy loop and the "
        "compiled floor; print scenario-steps per second, ratios to python-control, cost against N and "
        "obstacles, memory, whole-scene runs, and each rate and ratio beside the last recorded bench. Exits 1 "
        "if a ratio of engines timed side by side fell by more than 15 %.",
        epilog="example: tsm-analysis bench --json benchmarks/bench.json --record",
    )
    p.add_argument("--quick", action="store_true", help="small N and few steps (seconds, for tests)")
    p.add_argument("--json", metavar="FILE", help="also write the rows as JSON to FILE")
    p.add_argument(
        "--history",
        metavar="FILE",
        default=BENCH_HISTORY,
        help=f"the recorded benches to compare with (default {BENCH_HISTORY})",
    )
    p.add_argument("--record", action="store_true", help="append this run to the history")
    p.set_defaults(func=_cmd_bench)


def _cmd_reproduce(args: argparse.Namespace) -> int:
    from tsm_analysis.paper.examples import FULL, QUICK
    from tsm_analysis.paper.reproduce import reproduce, run_record, summary

    reproduce(Path(args.out), QUICK if args.quick else FULL, animate=args.animate, engine=args.engine)
    print(summary(Path(args.out)))
    print(f"claims table: {Path(args.out) / 'claims.md'}; took {run_record(Path(args.out))['seconds']:.1f} s")
    return 0


def add_reproduce(sub: argparse._SubParsersAction) -> None:
    """Register ``reproduce [--out DIR] [--quick] [--animate] [--engine ENGINE]``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subparsers of the main parser.

    Returns
    -------
    None
        The parser is added to `sub`.
    """
    from tsm_analysis.engines import engine_names

    p = sub.add_parser(
        "reproduce",
        help="reproduce the paper's section 7: figures, claims table, per-run data",
        description="Run paper-7.1, 7.2, 7.3 with the paper's and the corrected potential (plus the gain and "
        "flaw runs) and write the figures (PNG, PDF), claims.md, claims.json and each run's metrics and time "
        "series to DIR.",
        epilog="example: tsm-analysis reproduce --out paper/figures",
    )
    p.add_argument("--out", default="out", metavar="DIR", help="output folder (default out)")
    p.add_argument("--quick", action="store_true", help="h = 2e-3, 8 s horizon, fewer flaw runs (under a minute)")
    p.add_argument("--animate", action="store_true", help="also write the 7.3 animation (GIF)")
    p.add_argument("--engine", choices=engine_names(), default="batch", help="simulation engine (default batch)")
    p.set_defaults(func=_cmd_reproduce)


COMMANDS: list[Callable[[argparse._SubParsersAction], None]] = [
    add_simulate,
    add_verify,
    add_sweep,
    add_fuzz,
    add_bench,
    add_reproduce,
]


def build_parser() -> argparse.ArgumentParser:
    """The main parser with every subcommand.

    Returns
    -------
    argparse.ArgumentParser
        The ``tsm-analysis`` parser.
    """
    parser = argparse.ArgumentParser(
        prog="tsm-analysis",
        description="Finite-time tracking with obstacle avoidance by terminal sliding modes (Stonier & Stonier 2004).",
        epilog="example: tsm-analysis simulate directionless",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for add in COMMANDS:
        add(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the command line.

    Parameters
    ----------
    argv : list of str, optional
        Arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit status: 2 for a mistake in the input (a
        :class:`~tsm_analysis.scenario.errors.UserError`, shown as one line
        ``error: ...``), 1 for an OSError no check foresaw (one line too).
        Any other exception is a bug and propagates with its traceback.
    """
    args = build_parser().parse_args(argv)
    with warnings.catch_warnings():
        warnings.showwarning = _show_warning
        try:
            # Before anything runs: a typo in an output path must not cost a whole sweep.
            check_arguments(args)
            return int(args.func(args) or 0)
        except UserError as exc:
            # A mistake in what the user gave: one line. Any other exception is a bug, and keeps its traceback.
            print(f"error: {exc}", file=sys.stderr)
            return 2
        except OSError as exc:
            # What no check foresaw (a disk full, a folder removed meanwhile): one line, not a traceback.
            print(f"error: {exc}", file=sys.stderr)
            return 1


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:  # noqa: ANN001
    # A warning is about the user's input: one line, without the line of code that raised it.
    print(f"warning: {message} ({category.__name__})", file=sys.stderr if file is None else file)


if __name__ == "__main__":
    sys.exit(main())
