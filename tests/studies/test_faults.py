"""Faults a sweep must survive: a full disk, a worker count beyond the cores, SIGKILL at random points."""

from __future__ import annotations

import errno
import multiprocessing
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from tsm_analysis.cli import main
from tsm_analysis.studies import RunOptions, chunked, chunks, run_study
from tsm_analysis.studies import demo as studies_demo
from tsm_analysis.studies.chunks import ChunkWriteError, chunk_digest, chunk_path, load_chunk, save_chunk
from tsm_analysis.studies.executors import WORKERS_PER_CORE, check_workers, max_workers, usable_cores
from tsm_analysis.studies.runner import chunk_folder, run_chunks

STUDY = studies_demo.STUDY
posix_only = pytest.mark.skipif(not Path("/dev/full").exists() or not hasattr(signal, "SIGKILL"), reason="POSIX")


def _square(chunk: list, engine: str) -> list[dict]:
    return [{"x": x, "sq": x * x, "engine": engine} for x in chunk]


def test_workers_above_the_cores_refused_with_the_bound():
    bound = max_workers()
    assert bound == WORKERS_PER_CORE * usable_cores() == WORKERS_PER_CORE * len(os.sched_getaffinity(0))
    check_workers(bound)
    with pytest.raises(ValueError, match=rf"^--workers: {bound + 1} is above the bound of {bound} \("):
        check_workers(bound + 1, "--workers")
    for bad in (0, -3, 2.0, True, "2"):
        with pytest.raises(ValueError, match="workers: expected an integer >= 1"):
            check_workers(bad)


def test_the_cli_refuses_100000_workers_before_forking(tmp_path, capsys):
    assert main(["sweep", "runner-demo", "--quick", "--workers", "100000", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (
        f"error: --workers: 100000 is above the bound of {max_workers()} ({WORKERS_PER_CORE} x the "
        f"{usable_cores()} usable cores): chunks are CPU-bound, so more workers than that only queue for the cores "
        "and hold memory"
    )
    assert not (tmp_path / "o").exists()


def _full_from(index: int, monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    """Writes of chunk `index` and later go to /dev/full, whose every write fails with ENOSPC."""
    plain = chunks.temporary_path

    def temporary(path: Path) -> Path:
        tmp = plain(path)
        if path.name.startswith("chunk-") and int(path.stem.split("-")[1]) >= index:
            tmp.symlink_to("/dev/full")
        return tmp

    monkeypatch.setattr(chunks, "temporary_path", temporary)


@posix_only
def test_a_full_disk_leaves_the_chunks_before_intact_and_names_the_file(tmp_path, monkeypatch):
    work = chunked(list(range(10)), 2)
    folder = tmp_path / "chunks"
    # A chunk file from an earlier run with other cases: the failed write must not touch it either.
    save_chunk(folder, 3, chunk_digest([99], "batch"), [{"x": 99}])
    before = chunk_path(folder, 3).read_bytes()
    _full_from(2, monkeypatch, tmp_path)
    with pytest.raises(ChunkWriteError) as caught:
        run_chunks(_square, work, folder=folder)
    message = str(caught.value)
    assert caught.value.errno == errno.ENOSPC
    assert message == (
        f"{chunk_path(folder, 2)}: No space left on device: chunk 3 of 5 not saved; the 2 chunk files saved "
        "before are intact, and --resume goes on from them"
    )
    assert [load_chunk(folder, i, chunk_digest(work[i], "batch")) for i in (0, 1)] == [
        _square(c, "batch") for c in work[:2]
    ]
    assert chunk_path(folder, 3).read_bytes() == before
    assert sorted(p.name for p in folder.iterdir()) == ["chunk-00000.pkl", "chunk-00001.pkl", "chunk-00003.pkl"]
    monkeypatch.undo()  # the disk has room again: resume from the two chunks kept
    calls = []
    resume = RunOptions(resume=True, progress=False)
    got = run_chunks(lambda c, e: calls.append(c[0]) or _square(c, e), work, resume, folder=folder)
    assert got == [_square(c, "batch") for c in work] and calls == [4, 6, 8]


@pytest.mark.slow
@posix_only
def test_a_full_disk_ends_a_sweep_with_one_line(tmp_path, monkeypatch, capsys):
    _full_from(1, monkeypatch, tmp_path)
    out = tmp_path / "out"
    assert main(["sweep", "runner-demo", "--quick", "--chunk-size", "12", "--out", str(out)]) == 1
    err = capsys.readouterr().err.strip().splitlines()[-1].split("\r")[-1]  # after the progress bar
    folder = chunk_folder(out, STUDY, quick=True)
    assert err.startswith(f"error: {chunk_path(folder, 1)}: No space left on device: chunk 2 of 2 not saved")
    assert sorted(p.name for p in folder.iterdir()) == ["chunk-00000.pkl"]
    assert sorted(p.name for p in out.iterdir()) == ["chunks"]  # no table, no lock left


_TINY_DISK = """
set -e
mount -t tmpfs -o size=48k tmpfs "$1"
status=0
"$2" -c 'import sys, tsm_analysis.studies.demo; from tsm_analysis.cli import main; sys.exit(main(sys.argv[1:]))' \
    sweep runner-demo --quick --chunk-size 1 --out "$1/out" 2>"$3/stderr" >/dev/null || status=$?
echo $status > "$3/status"
cp -r "$1/out" "$3/out"
"""


def _can_mount_tmpfs() -> bool:
    if shutil.which("unshare") is None:
        return False
    probe = subprocess.run(["unshare", "-rm", "sh", "-c", "mount -t tmpfs tmpfs /mnt"], capture_output=True)
    return probe.returncode == 0


@pytest.mark.slow
@posix_only
def test_a_sweep_into_a_real_tiny_tmpfs_ends_with_one_line_and_no_torn_chunk(tmp_path):
    """A 48 kB tmpfs in a private mount namespace: the kernel's own ENOSPC, part-way through a sweep."""
    if not _can_mount_tmpfs():
        pytest.skip("no unprivileged mount namespace here")
    mount, seen = tmp_path / "mnt", tmp_path / "seen"
    mount.mkdir()
    seen.mkdir()
    env = {**os.environ, "MPLBACKEND": "Agg"}
    done = subprocess.run(
        ["unshare", "-rm", "sh", "-c", _TINY_DISK, "sh", str(mount), sys.executable, str(seen)],
        env=env,
        timeout=300,
    )
    assert done.returncode == 0
    assert (seen / "status").read_text().strip() == "1"
    lines = (seen / "stderr").read_text().splitlines()
    last = lines[-1]
    assert last.startswith("error: ") and "No space left on device: chunk " in last and "of 24 not saved" in last
    assert not any("Traceback" in line for line in lines)
    folder = chunk_folder(seen / "out", STUDY, quick=True)
    written = sorted(folder.glob("chunk-*.pkl"))
    cases = chunked(STUDY.cases(True), 1)
    assert 0 < len(written) < 24
    for path in written:  # every file on the full disk is a whole chunk
        index = int(path.stem.split("-")[1])
        assert load_chunk(folder, index, chunk_digest(cases[index], "batch")) is not None
    assert not list(folder.glob(".*.tmp"))


def _sweep_in_child(out: str) -> None:
    # A forked copy of this process, with the kernels already loaded: a kill lands within the chunks, not at import.
    os.environ["MPLBACKEND"] = "Agg"
    code = main(["sweep", "runner-demo", "--quick", "--chunk-size", "1", "--resume", "--out", out])
    os._exit(code)


def _sweep_process(out: Path) -> multiprocessing.Process:
    proc = multiprocessing.get_context("fork").Process(target=_sweep_in_child, args=(str(out),))
    proc.start()
    return proc


@pytest.mark.slow
@posix_only
def test_twenty_sigkills_at_random_points_resume_to_a_byte_identical_table(tmp_path):
    """Kill a sweep with SIGKILL at seeded random times, resume each time, and compare the CSV's bytes."""
    import matplotlib

    matplotlib.use("Agg")
    # The kernels loaded here, inherited by each fork.
    run_study(STUDY, quick=True, options=RunOptions(chunk_size=24, progress=False))
    whole = tmp_path / "whole"
    started = time.monotonic()
    proc = _sweep_process(whole)
    proc.join(120)
    duration = time.monotonic() - started
    assert proc.exitcode == 0
    expected = (whole / "runner-demo.csv").read_bytes()

    out = tmp_path / "killed"
    folder = chunk_folder(out, STUDY, quick=True)
    rng = np.random.default_rng(32)
    kills = resumes = runs = 0
    since_start = 0  # kills since the folder was last empty
    at_kill = []
    while True:
        proc = _sweep_process(out)
        runs += 1
        resumes += since_start > 0
        proc.join(rng.uniform(0.0, duration))
        if proc.exitcode is None:
            os.kill(proc.pid, signal.SIGKILL)
            proc.join(30)
        if proc.exitcode == 0:  # finished before the kill landed
            if kills >= 20 and since_start > 0:
                break
            shutil.rmtree(out)  # finished before any kill: start over, so the table compared comes after kills
            since_start = 0
            continue
        assert proc.exitcode == -signal.SIGKILL
        kills += 1
        since_start += 1
        at_kill.append(len(list(folder.glob("chunk-*.pkl"))) if folder.is_dir() else 0)
        assert runs < 300
    assert kills >= 20 and resumes >= 1
    assert (out / "runner-demo.csv").read_bytes() == expected
    assert not list(folder.glob(".*.tmp"))
    print(f"kills {kills}, resumes {resumes}, runs {runs}, chunk files at each kill {at_kill}; table byte-identical")
