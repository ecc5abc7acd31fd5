"""A real dask cluster: a scheduler and two workers as separate processes, one killed mid-sweep."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tsm_analysis.studies import RunOptions, run_study
from tsm_analysis.studies import demo as studies_demo
from tsm_analysis.studies.outputs import write_table
from tsm_analysis.studies.runner import chunk_folder

pytest.importorskip("distributed")
DASK = Path(sys.executable).with_name("dask")
STUDY = studies_demo.STUDY
SWEEP = "import sys, tsm_analysis.studies.demo; from tsm_analysis.cli import main; sys.exit(main(sys.argv[1:]))"


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _wait_for_workers(address: str, count: int, seconds: float) -> None:
    from distributed import Client

    with Client(address, timeout="10s") as client:
        client.wait_for_workers(count, timeout=seconds)


@pytest.fixture
def cluster(tmp_path):
    """``dask scheduler`` and two ``dask worker`` processes on 127.0.0.1 (no nanny: a killed worker stays dead)."""
    if not DASK.exists():
        pytest.skip("no dask command in this environment")
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = {**os.environ, "MPLBACKEND": "Agg", "PYTHONUNBUFFERED": "1"}
    logs = tmp_path / "logs"
    logs.mkdir()
    started: list[subprocess.Popen] = []

    def start(name: str, *argv: str) -> subprocess.Popen:
        log = open(logs / f"{name}.log", "w")  # noqa: SIM115 - closed with the process below
        proc = subprocess.Popen([str(DASK), *argv], env=env, stdout=log, stderr=subprocess.STDOUT)
        proc.log = log  # type: ignore[attr-defined]
        started.append(proc)
        return proc

    try:
        start("scheduler", "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard", "--no-show")
        common = ("--nthreads", "1", "--no-nanny", "--no-dashboard", "--host", "127.0.0.1")
        workers = [start(f"worker{k}", "worker", address, *common, "--name", f"w{k}") for k in (1, 2)]
        deadline = time.monotonic() + 60
        while True:
            try:
                _wait_for_workers(address, 2, 60)
                break
            except OSError:
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.2)
        yield address, workers, logs
    finally:
        for proc in reversed(started):  # every process this fixture started, by its own handle
            if proc.poll() is None:
                proc.send_signal(signal.SIGTERM)
        for proc in started:
            try:
                proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
            proc.log.close()
        assert all(proc.poll() is not None for proc in started)


@pytest.mark.slow
def test_a_sweep_on_a_real_cluster_survives_a_killed_worker(cluster, tmp_path):
    address, workers, logs = cluster
    reference = tmp_path / "reference.csv"
    write_table(run_study(STUDY, quick=False, options=RunOptions(chunk_size=1, progress=False)), reference)

    out = tmp_path / "sweep"
    folder = chunk_folder(out, STUDY, quick=False)
    env = {**os.environ, "MPLBACKEND": "Agg"}
    argv = [sys.executable, "-c", SWEEP, "sweep", "runner-demo", "--chunk-size", "1", "--dask", address]
    sweep = subprocess.Popen([*argv, "--out", str(out)], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 180
        while time.monotonic() < deadline and sweep.poll() is None:
            if folder.is_dir() and len(list(folder.glob("chunk-*.pkl"))) >= 10:
                break
            time.sleep(0.005)
        at_kill = len(list(folder.glob("chunk-*.pkl")))
        assert sweep.poll() is None, "the sweep ended before a worker could be killed"
        workers[0].send_signal(signal.SIGKILL)  # mid-sweep: the scheduler must move its chunks to the other
        stdout, stderr = sweep.communicate(timeout=300)
    finally:
        if sweep.poll() is None:
            sweep.kill()
            sweep.wait()
    assert workers[0].wait(timeout=10) == -signal.SIGKILL and workers[1].poll() is None
    assert sweep.returncode == 0, stderr.decode()[-2000:]
    assert 10 <= at_kill < 200
    assert (out / "runner-demo.csv").read_bytes() == reference.read_bytes()
    scheduler = (logs / "scheduler.log").read_text()
    assert "Remove worker" in scheduler and "name: w1" in scheduler, scheduler[-2000:]
    print(f"worker killed after {at_kill} of 200 chunks; the table is the single process's, byte for byte")
