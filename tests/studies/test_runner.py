"""The sweep runner: executors, dask, atomic chunk files, resume after a kill."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor
from pathlib import Path

import pandas as pd
import pytest

from tsm_analysis.studies import RunOptions, chunked, get_study, run_study, runner
from tsm_analysis.studies import demo as studies_demo
from tsm_analysis.studies.chunks import chunk_digest, chunk_path, load_chunk, save_chunk
from tsm_analysis.studies.executors import make_executor
from tsm_analysis.studies.runner import chunk_folder, run_chunks

STUDY = studies_demo.STUDY


@pytest.fixture(scope="module")
def reference() -> pd.DataFrame:
    return run_study(STUDY, quick=True, options=RunOptions(chunk_size=24, progress=False))


def _square(chunk: list, engine: str) -> list[dict]:
    return [{"x": x, "sq": x * x, "engine": engine} for x in chunk]


def test_registered_and_in_order_on_a_process_pool(reference):
    assert get_study("runner-demo") is STUDY
    assert len(reference) == 24 and list(reference["case"]) == list(range(24))
    with ProcessPoolExecutor(max_workers=2) as pool:
        table = run_study(STUDY, quick=True, options=RunOptions(chunk_size=5, executor=pool, progress=False))
    pd.testing.assert_frame_equal(table, reference)


@pytest.mark.slow
def test_dask_local_cluster_gives_the_single_process_table(reference):
    """``--dask local``: a LocalCluster of two worker processes, same table."""
    distributed = pytest.importorskip("distributed")
    with make_executor(dask="local") as executor:
        assert isinstance(executor, distributed.cfexecutor.ClientExecutor)
        assert len(executor._client.scheduler_info()["workers"]) == 2
        table = run_study(STUDY, quick=True, options=RunOptions(chunk_size=4, executor=executor, progress=False))
    pd.testing.assert_frame_equal(table, reference)


def test_chunks_gathered_in_input_order_whatever_finishes_first():
    chunks = chunked(list(range(17)), 3)

    def slow_first(chunk, engine):
        if chunk[0] == 0:
            time.sleep(0.2)
        return _square(chunk, engine)

    with ThreadPoolExecutor(max_workers=4) as pool:
        got = run_chunks(slow_first, chunks, RunOptions(engine="control", executor=pool, progress=False))
    assert [row["x"] for rows in got for row in rows] == list(range(17))
    assert got[0][0]["engine"] == "control"


def test_chunk_files_atomic_and_resume_skips_finished(tmp_path):
    chunks = chunked(list(range(10)), 4)
    calls = []

    def counted(chunk, engine):
        calls.append(chunk[0])
        return _square(chunk, engine)

    first = run_chunks(counted, chunks, folder=tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["chunk-00000.pkl", "chunk-00001.pkl", "chunk-00002.pkl"]
    # A stale file (other cases) and a torn temporary file are not taken as done.
    save_chunk(tmp_path, 1, chunk_digest([99], "batch"), [{"x": 99}])
    (tmp_path / ".chunk-00002.pkl.123.tmp").write_bytes(b"torn")
    chunk_path(tmp_path, 2).write_bytes(b"not a pickle")
    calls.clear()
    second = run_chunks(counted, chunks, RunOptions(resume=True, progress=False), folder=tmp_path)
    assert calls == [4, 8]
    assert second == first
    assert load_chunk(tmp_path, 0, chunk_digest(chunks[0], "control")) is None
    assert load_chunk(tmp_path, 0, chunk_digest(chunks[0], "batch")) == first[0]
    calls.clear()
    run_chunks(counted, chunks, RunOptions(resume=True, progress=False), folder=tmp_path)
    assert calls == []
    with pytest.raises(ValueError, match="resume"):
        run_chunks(counted, chunks, RunOptions(resume=True))
    with pytest.raises(ValueError, match="resume"):
        run_study(STUDY, quick=True, options=RunOptions(resume=True, progress=False))
    with pytest.raises(ValueError, match="engine"):
        RunOptions(engine="fast")


def test_make_executor_options():
    with make_executor(1) as ex:
        assert ex is None
    with make_executor(2) as ex:
        assert isinstance(ex, ProcessPoolExecutor)
    with pytest.raises(ValueError, match="workers"):
        with make_executor(0):
            pass


def _sweep_command(out, *extra):
    code = "import sys, tsm_analysis.studies.demo; from tsm_analysis.cli import main; sys.exit(main(sys.argv[1:]))"
    return [
        sys.executable,
        "-c",
        code,
        "sweep",
        "runner-demo",
        "--quick",
        "--out",
        str(out),
        "--chunk-size",
        "1",
        *extra,
    ]


@pytest.mark.slow
def test_killed_sweep_resumes_to_the_uninterrupted_table(tmp_path, reference):
    out = tmp_path / "sweep"
    folder = chunk_folder(out, STUDY, quick=True)
    env = {**os.environ, "MPLBACKEND": "Agg"}
    proc = subprocess.Popen(_sweep_command(out), env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and proc.poll() is None:
            if folder.is_dir() and len(list(folder.glob("chunk-*.pkl"))) >= 3:
                break
            time.sleep(0.005)
        assert proc.poll() is None, "the sweep ended before it could be killed"
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait(timeout=30)
    written = sorted(folder.glob("chunk-*.pkl"))
    assert 3 <= len(written) < 24
    assert not (out / "runner-demo.csv").exists()
    stamps = {p.name: p.stat().st_mtime_ns for p in written}
    done = subprocess.run(_sweep_command(out, "--resume"), env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert len(list(folder.glob("chunk-*.pkl"))) == 24
    assert {p.name: p.stat().st_mtime_ns for p in written} == stamps
    resumed = pd.read_csv(out / "runner-demo.csv")
    reference.to_csv(tmp_path / "reference.csv", index=False)
    pd.testing.assert_frame_equal(resumed, pd.read_csv(tmp_path / "reference.csv"))


def test_resume_removes_the_temporary_files_of_cut_short_writes(tmp_path):
    chunks = chunked(list(range(6)), 3)
    run_chunks(_square, chunks, folder=tmp_path)
    # What a kill during write_atomic leaves: one per writer, whatever its process id.
    stale = [tmp_path / ".chunk-00001.pkl.4242.tmp", tmp_path / f".chunk-00002.pkl.{os.getpid()}.tmp"]
    for path in stale:
        path.write_bytes(b"torn")
    other = tmp_path / "notes.tmp"
    other.write_text("not a chunk")
    assert run_chunks(_square, chunks, RunOptions(resume=True, progress=False), folder=tmp_path) == [
        _square(c, "batch") for c in chunks
    ]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["chunk-00000.pkl", "chunk-00001.pkl", "notes.tmp"]


def _descendants(pid: int) -> list[int]:
    """Process ids of every descendant of `pid` (psutil if installed, else /proc)."""
    try:
        import psutil
    except ImportError:
        psutil = None
    if psutil is not None:
        return [p.pid for p in psutil.Process(pid).children(recursive=True)]
    parents = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                status = (entry / "status").read_text()
            except OSError:
                continue
            parents[int(entry.name)] = int(next(ln for ln in status.splitlines() if ln.startswith("PPid:")).split()[1])
    found, frontier = [], [pid]
    while frontier:
        kids = [p for p, ppid in parents.items() if ppid in frontier]
        found += kids
        frontier = kids
    return found


def _running(pid: int) -> bool:
    """Whether `pid` is a live process (a zombie, dead but not reaped, is not)."""
    try:
        import psutil
    except ImportError:
        psutil = None
    if psutil is not None:
        try:
            return psutil.Process(pid).status() != psutil.STATUS_ZOMBIE
        except psutil.NoSuchProcess:
            return False
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat.rsplit(")", 1)[1].split()[0] not in ("Z", "X")


def _wait_until_gone(pids: list[int], seconds: float) -> list[int]:
    """The `pids` still running after waiting up to `seconds` for them to end."""
    deadline = time.monotonic() + seconds
    alive = list(pids)
    while alive and time.monotonic() < deadline:
        time.sleep(0.05)
        alive = [p for p in alive if _running(p)]
    return alive


posix_only = pytest.mark.skipif(
    not hasattr(signal, "SIGKILL") or not Path("/proc").is_dir(), reason="SIGKILL and /proc"
)


@posix_only
@pytest.mark.slow
def test_workers_end_when_a_killed_sweep_leaves_them(tmp_path):
    out = tmp_path / "sweep"
    folder = chunk_folder(out, STUDY, quick=True)
    env = {**os.environ, "MPLBACKEND": "Agg"}
    proc = subprocess.Popen(
        _sweep_command(out, "--workers", "2"), env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    workers: list[int] = []
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and proc.poll() is None:
            workers = _descendants(proc.pid)
            if len(workers) >= 2 and folder.is_dir() and list(folder.glob("chunk-*.pkl")):
                break
            time.sleep(0.005)
        assert proc.poll() is None, "the sweep ended before it could be killed"
        assert len(workers) >= 2, workers
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait(timeout=30)
    left = _wait_until_gone(workers, 10.0)
    for pid in left:  # do not leave them to the next test
        os.kill(pid, signal.SIGKILL)
    assert left == []


_ORPHAN = """
import multiprocessing as mp, os, sys, time
from tsm_analysis.studies import executors

def child(ready):
    sys.platform = "darwin"  # no prctl: the polling thread must do it
    executors.exit_with_parent(os.getppid())
    ready.set()
    time.sleep(120)

if __name__ == "__main__":
    ready = mp.get_context("fork").Event()
    p = mp.get_context("fork").Process(target=child, args=(ready,))
    p.start()
    ready.wait(60)
    print(p.pid, flush=True)
    time.sleep(120)
"""


@posix_only
def test_without_prctl_a_worker_polls_its_parent_and_ends_with_it():
    proc = subprocess.Popen([sys.executable, "-c", _ORPHAN], stdout=subprocess.PIPE, text=True)
    try:
        child = int(proc.stdout.readline())
        assert _running(child)
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait(timeout=30)
        proc.stdout.close()
    left = _wait_until_gone([child], 10.0)
    for pid in left:
        os.kill(pid, signal.SIGKILL)
    assert left == []


def test_the_old_name_is_gone_and_run_study_gives_the_same_table(reference):
    assert not hasattr(runner, "run_study_chunked") and "run_study_chunked" not in runner.__all__
    table = run_study(STUDY, quick=True, options=RunOptions(chunk_size=5, progress=False))
    pd.testing.assert_frame_equal(table, reference)


def test_run_options_keep_each_functions_old_defaults(monkeypatch):
    import dataclasses

    import tqdm.auto

    assert RunOptions() == RunOptions("batch", None, None, None, False, True)
    with pytest.raises(dataclasses.FrozenInstanceError):
        RunOptions().engine = "control"  # type: ignore[misc]
    given, real_run_chunks = [], runner.run_chunks
    monkeypatch.setattr(runner, "run_chunks", lambda *a, **k: given.append(a[2]) or real_run_chunks(*a, **k))
    run_study(STUDY, quick=True)
    assert given == [RunOptions()]  # run_study without options: progress bars, as before
    monkeypatch.undo()
    disabled, real_tqdm = [], tqdm.auto.tqdm
    monkeypatch.setattr(tqdm.auto, "tqdm", lambda *a, **k: disabled.append(k["disable"]) or real_tqdm(*a, **k))
    run_chunks(_square, chunked(list(range(4)), 2))
    run_chunks(_square, chunked(list(range(4)), 2), RunOptions())
    assert disabled == [True, False]  # run_chunks without options: no bar, as before


def test_a_chunk_run_here_shows_its_own_scenes(monkeypatch, capsys):
    # One chunk of 24 scenes on the python-control engine: the chunk bar alone would sit at 0/1.
    from tsm_analysis.engines import progress

    monkeypatch.setattr(progress, "DELAY", 0.0)
    made, real = [], progress.scenes_bar
    monkeypatch.setattr(progress, "scenes_bar", lambda count: made.append(real(count)) or made[-1])
    study = get_study("runner-demo")
    table = run_study(study, quick=True, options=RunOptions(engine="control", chunk_size=24, progress=True))
    assert "runner-demo (scenes)" in capsys.readouterr().err
    assert [bar.n for bar in made] == [24] and len(table) == 24
    run_study(study, quick=True, options=RunOptions(engine="control", chunk_size=24, progress=False))
    assert made[-1] is None and capsys.readouterr().err == ""  # no bar without progress
