"""Where a sweep's chunks run: this process, a local process pool, or a dask cluster.

A local pool's workers end when the sweep's process ends, however it ends
(even by SIGKILL, which runs no clean-up in the parent): see
:func:`exit_with_parent`.

A local pool has at most :func:`max_workers` processes,
:data:`WORKERS_PER_CORE` times the cores this process may run on
(:func:`usable_cores`): a chunk is CPU-bound work in one process, so workers
beyond the cores only queue for them while each holds a chunk's results in
memory, and a typo such as ``--workers 100000`` would fork until the machine
stalls. :func:`check_workers` refuses more, with the bound in the message.
"""

from __future__ import annotations

import ctypes
import os
import signal
import sys
import threading
import time
from collections.abc import Iterator
from concurrent.futures import Executor, ProcessPoolExecutor
from contextlib import contextmanager
from typing import Any

from tsm_analysis.scenario.errors import UserError

#: How long ``--dask ADDRESS`` waits for its scheduler before giving up.
DASK_TIMEOUT = "5s"
#: Seconds between two looks at the parent where ``prctl`` is unavailable.
PARENT_POLL_INTERVAL = 0.5
#: ``PR_SET_PDEATHSIG`` of ``<linux/prctl.h>``.
_PR_SET_PDEATHSIG = 1
#: Local worker processes allowed per usable core (:func:`max_workers`).
WORKERS_PER_CORE = 2


def usable_cores() -> int:
    """The cores this process may run on.

    Returns
    -------
    int
        ``len(os.sched_getaffinity(0))`` where the system has it (it honours
        ``taskset`` and container CPU sets), else ``os.cpu_count()``, at least 1.
    """
    if hasattr(os, "sched_getaffinity"):
        try:
            return max(1, len(os.sched_getaffinity(0)))
        except OSError:  # pragma: no cover - a system that lists no CPU set
            pass
    return max(1, os.cpu_count() or 1)


def max_workers() -> int:
    """The most local worker processes a sweep may start.

    Returns
    -------
    int
        :data:`WORKERS_PER_CORE` x :func:`usable_cores`.
    """
    return WORKERS_PER_CORE * usable_cores()


def check_workers(workers: object, flag: str = "workers") -> None:
    """Refuse a worker count below 1 or above :func:`max_workers`.

    Parameters
    ----------
    workers : int
        The count asked for.
    flag : str
        The name of the option, for the message (``--workers`` on the command line).

    Returns
    -------
    None
        Raises UserError naming `flag`, the value and, above the bound, the
        bound and the cores it comes from.
    """
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise UserError(f"{flag}: expected an integer >= 1, got {workers!r}")
    bound = max_workers()
    if workers > bound:
        raise UserError(
            f"{flag}: {workers} is above the bound of {bound} ({WORKERS_PER_CORE} x the {usable_cores()} usable "
            "cores): chunks are CPU-bound, so more workers than that only queue for the cores and hold memory"
        )


def _watch_parent(parent: int, interval: float) -> None:
    # An orphan is adopted by init (or a subreaper), so its parent id changes.
    while os.getppid() == parent:
        time.sleep(interval)
    os._exit(1)


def exit_with_parent(parent: int) -> None:
    """Make this process end when process `parent` ends (a pool worker's initializer).

    On Linux the kernel sends SIGTERM when the parent dies
    (``prctl(PR_SET_PDEATHSIG)``); elsewhere, or if that call fails, a daemon
    thread polls :func:`os.getppid` every :data:`PARENT_POLL_INTERVAL` seconds
    and exits when the parent changes (on Windows, where an orphan keeps its
    parent id, the thread never fires and the worker lives on as before).

    Parameters
    ----------
    parent : int
        The sweep's process id (``os.getpid()`` in the parent), to notice a
        parent that died before this ran.

    Returns
    -------
    None
        This process is set to follow its parent.
    """
    watched = os.getppid()
    if watched != parent and os.name == "posix":
        # Under fork and spawn the sweep is the parent, so a changed id means it already died
        # (under forkserver it is alive and the fork server is the parent to follow).
        try:
            os.kill(parent, 0)
        except ProcessLookupError:
            os._exit(1)
        except PermissionError:
            pass
    if sys.platform.startswith("linux"):
        try:
            libc = ctypes.CDLL(None, use_errno=True)
            # The signal comes when the thread that forked this process ends: the pool forks its
            # workers from the thread that submits, which outlives the pool (a `with` block).
            if libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGTERM), 0, 0, 0) == 0:
                if os.getppid() != watched:  # died between the two looks: no signal will come
                    os._exit(1)
                return
        except (OSError, AttributeError):
            pass
    threading.Thread(
        target=_watch_parent, args=(watched, PARENT_POLL_INTERVAL), name="exit-with-parent", daemon=True
    ).start()


@contextmanager
def make_executor(workers: int = 1, dask: str | None = None) -> Iterator[Executor | None]:
    """The executor a sweep's options ask for, shut down on exit.

    Parameters
    ----------
    workers : int
        Local worker processes, at most :func:`max_workers`; 1 runs in this
        process (yields None). The workers end with this process
        (:func:`exit_with_parent`).
    dask : str, optional
        A dask.distributed scheduler address, or ``'local'`` to start a
        ``LocalCluster(n_workers=2, threads_per_worker=1, processes=True)``
        (needs the ``dask`` extra). Takes precedence over `workers`. A
        scheduler that does not answer within :data:`DASK_TIMEOUT` is an error.

    Yields
    ------
    concurrent.futures.Executor or None
        The executor (dask: ``Client.get_executor()``).

    Raises
    ------
    UserError
        For `workers` < 1 or above :func:`max_workers`, a missing dask, or a
        scheduler that cannot be reached.
    """
    check_workers(workers)
    if dask is not None:
        try:
            from distributed import Client, LocalCluster
        except ImportError:  # pragma: no cover - depends on the environment
            raise UserError("--dask: dask.distributed is not installed (pip install 'tsm-analysis[dask]')") from None
        cluster: Any = None
        if dask == "local":
            cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
            client = Client(cluster)
        else:
            try:
                client = Client(dask, timeout=DASK_TIMEOUT)
            except (OSError, TimeoutError, ValueError) as exc:
                reason = (str(exc).splitlines() or [type(exc).__name__])[0]
                raise UserError(f"--dask: cannot reach scheduler at {dask!r} ({reason})") from None
        try:
            yield client.get_executor()
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    elif workers > 1:
        with ProcessPoolExecutor(max_workers=workers, initializer=exit_with_parent, initargs=(os.getpid(),)) as pool:
            yield pool
    else:
        yield None


__all__ = [
    "DASK_TIMEOUT",
    "PARENT_POLL_INTERVAL",
    "WORKERS_PER_CORE",
    "check_workers",
    "exit_with_parent",
    "make_executor",
    "max_workers",
    "usable_cores",
]
