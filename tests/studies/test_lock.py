"""The output folder's lock: one sweep per ``--out``, taken over only from a dead owner."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from tsm_analysis.cli import main
from tsm_analysis.studies import lock

posix_only = pytest.mark.skipif(not Path("/proc").is_dir(), reason="/proc")


def _dead_pid() -> int:
    """The id of a process that has ended and been reaped."""
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


def test_acquire_writes_the_owner_and_release_removes_it(tmp_path):
    with lock.folder_lock(tmp_path / "out", command="sweep x") as record:
        held = lock.read_owner(lock.lock_path(tmp_path / "out"))
        assert held == record
        assert record["pid"] == os.getpid() and record["command"] == "sweep x"
        assert lock.owner_alive(record)
    assert not lock.lock_path(tmp_path / "out").exists()
    assert list((tmp_path / "out").iterdir()) == []  # no temporary file left behind


def test_a_second_sweep_into_a_folder_in_use_is_refused_naming_the_owner(tmp_path):
    with lock.folder_lock(tmp_path) as record:
        with pytest.raises(
            lock.FolderInUseError, match=rf"--out {tmp_path}: in use by another sweep \(pid {record['pid']}"
        ):
            lock.acquire(tmp_path)
        assert lock.read_owner(lock.lock_path(tmp_path)) == record  # the owner's lock is untouched


@posix_only
def test_the_lock_of_a_dead_owner_is_taken_over_with_a_note(tmp_path, capsys):
    stale = {**lock.owner_record("killed sweep"), "pid": _dead_pid()}
    lock.lock_path(tmp_path).write_text(json.dumps(stale))
    assert not lock.owner_alive(stale)
    record = lock.acquire(tmp_path)
    assert lock.read_owner(lock.lock_path(tmp_path)) == record
    assert f"took over the lock of a sweep that is gone (pid {stale['pid']}" in capsys.readouterr().err
    lock.release(tmp_path, record)


@posix_only
def test_a_reused_pid_with_another_start_time_is_not_the_owner(tmp_path):
    me = lock.owner_record()
    assert lock.owner_alive(me)
    assert not lock.owner_alive({**me, "start": me["start"] + 1})  # same id, another process
    assert lock.owner_alive({**me, "host": "elsewhere"})  # cannot be checked from here: kept
    assert not lock.owner_alive({**me, "pid": "1"}) and not lock.owner_alive({})


def test_a_lock_from_another_host_is_kept_and_the_message_says_what_to_do(tmp_path):
    lock.lock_path(tmp_path).write_text(json.dumps({**lock.owner_record(), "host": "node-7"}))
    with pytest.raises(lock.FolderInUseError, match="on host node-7.*another host: delete the file"):
        lock.acquire(tmp_path)


def test_a_torn_lock_file_is_stale(tmp_path):
    lock.lock_path(tmp_path).write_text('{"pid": 12')
    assert lock.read_owner(lock.lock_path(tmp_path)) == {}
    record = lock.acquire(tmp_path)
    assert lock.read_owner(lock.lock_path(tmp_path)) == record


def test_release_leaves_a_lock_another_sweep_took(tmp_path):
    record = lock.acquire(tmp_path)
    other = {**record, "pid": record["pid"] + 1}
    lock.lock_path(tmp_path).write_text(json.dumps(other))
    lock.release(tmp_path, record)
    assert lock.read_owner(lock.lock_path(tmp_path)) == other


def test_the_cli_refuses_a_sweep_into_a_folder_in_use_before_any_work(tmp_path, capsys):
    with lock.folder_lock(tmp_path):
        assert main(["sweep", "convergence", "--quick", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"error: --out {tmp_path}: in use by another sweep (pid {os.getpid()}") and "\n" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == []  # nothing written, and the lock released


_HOLDER = """
import sys, time
from tsm_analysis.studies.lock import folder_lock
with folder_lock(sys.argv[1]):
    print("held", flush=True)
    time.sleep(60)
"""


@posix_only
def test_a_lock_held_by_a_live_process_then_taken_after_it_is_killed(tmp_path):
    proc = subprocess.Popen([sys.executable, "-c", _HOLDER, str(tmp_path)], stdout=subprocess.PIPE, text=True)
    try:
        assert proc.stdout.readline().strip() == "held"
        with pytest.raises(lock.FolderInUseError, match=f"pid {proc.pid} "):
            lock.acquire(tmp_path)
        proc.send_signal(signal.SIGKILL)  # no clean-up runs: the lock file stays behind
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        proc.stdout.close()
    assert lock.read_owner(lock.lock_path(tmp_path))["pid"] == proc.pid
    record = lock.acquire(tmp_path)
    assert record["pid"] == os.getpid()
    lock.release(tmp_path, record)
