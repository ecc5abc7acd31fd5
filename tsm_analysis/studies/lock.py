"""One sweep per output folder: a lock file that names its owner, taken over only from the dead.

``tsm-analysis sweep`` and ``fuzz`` hold :data:`LOCK_NAME` in their ``--out``
folder while they run: a small JSON file with the owner's process id, host,
start time and command. A second sweep into the same folder is refused with
one line naming the owner (:class:`FolderInUseError`). The lock is *stale* when its
owner is gone: on this host, no process has that id, or it is a zombie (dead,
not yet reaped), or the process with that id started at another time than the
owner (the id was reused; Linux records the start in ``/proc/PID/stat``). A
stale lock, the trace of a sweep killed by SIGKILL or a power cut, is taken
over with a note on stderr. A lock held on another host is never taken over:
its owner cannot be checked from here, so the message says to delete the file
if no sweep runs there.

The lock appears whole or not at all: it is written to a temporary file and
linked into place (``os.link`` fails if the lock exists, so two sweeps cannot
both create it); a stale lock is first renamed aside, and restored if what was
renamed is not the stale lock that was judged (another sweep took it over
meanwhile).
"""

from __future__ import annotations

import contextlib
import datetime
import json
import os
import socket
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from tsm_analysis.scenario.errors import UserError

#: The lock file's name inside the output folder (hidden: it is not an output).
LOCK_NAME = ".tsm-analysis.lock"
#: How many times :func:`acquire` retries after losing a race for a stale lock.
ATTEMPTS = 5


class FolderInUseError(UserError):
    """The output folder is locked by a sweep that is (or may be) still running."""


def lock_path(folder: Path) -> Path:
    """The lock file of an output folder.

    Parameters
    ----------
    folder : Path
        The output folder.

    Returns
    -------
    Path
        ``folder / LOCK_NAME``.
    """
    return Path(folder) / LOCK_NAME


def process_start(pid: int) -> int | None:
    """When process `pid` started, in clock ticks since boot (Linux), to tell a reused id apart.

    Parameters
    ----------
    pid : int
        Process id.

    Returns
    -------
    int or None
        Field 22 of ``/proc/PID/stat``; None where there is no ``/proc`` or no such process.
    """
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    # The command name (field 2) is in parentheses and may hold spaces: split after its last ')'.
    fields = stat.rsplit(")", 1)[1].split()
    try:
        return int(fields[19])
    except (IndexError, ValueError):  # pragma: no cover - a kernel with another layout
        return None


def _zombie(pid: int) -> bool:
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat.rsplit(")", 1)[1].split()[0] in ("Z", "X")


def owner_record(command: str | None = None) -> dict[str, Any]:
    """What this process writes into a lock it takes.

    Parameters
    ----------
    command : str, optional
        The command line to record (default: ``sys.argv`` joined).

    Returns
    -------
    dict
        ``pid``, ``host``, ``start`` (:func:`process_start`, or None), ``since``
        (UTC, ISO 8601) and ``command``.
    """
    return {
        "pid": os.getpid(),
        "host": socket.gethostname(),
        "start": process_start(os.getpid()),
        "since": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
        "command": command if command is not None else " ".join(sys.argv),
    }


def owner_alive(owner: dict[str, Any]) -> bool:
    """Whether the owner a lock names may still be running.

    Parameters
    ----------
    owner : dict
        A lock's record (:func:`owner_record`).

    Returns
    -------
    bool
        False only when the owner is known to be gone: it ran on this host
        and no live process has its id and start time. A lock from another
        host, or one this process cannot check (another user's process), is
        taken as alive.
    """
    pid = owner.get("pid")
    if isinstance(pid, bool) or not isinstance(pid, int) or pid <= 0 or not isinstance(owner.get("host"), str):
        return False  # not a record any sweep wrote
    if owner["host"] != socket.gethostname():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True  # someone else's process has that id: it cannot be ours to judge
    if _zombie(pid):
        return False
    start = owner.get("start")
    return start is None or process_start(pid) in (None, start)


def read_owner(path: Path) -> dict[str, Any] | None:
    """The record of a lock file.

    Parameters
    ----------
    path : Path
        The lock file.

    Returns
    -------
    dict or None
        Its record; None if there is no such file. A file that is not a
        lock's JSON gives ``{}`` (no live owner: stale).

    Raises
    ------
    OSError
        If the file exists and cannot be read.
    """
    try:
        text = Path(path).read_text()
    except FileNotFoundError:
        return None
    try:
        record = json.loads(text)
    except ValueError:
        return {}
    return record if isinstance(record, dict) else {}


def describe(owner: dict[str, Any]) -> str:
    """The owner of a lock in words, for messages.

    Parameters
    ----------
    owner : dict
        A lock's record.

    Returns
    -------
    str
        ``pid 1234 on host h since 2026-01-01T00:00:00+00:00``.
    """
    return f"pid {owner.get('pid', '?')} on host {owner.get('host', '?')} since {owner.get('since', '?')}"


def _link_new(path: Path, data: bytes) -> bool:
    # Write the record aside, then link it into place: the lock is whole or absent, never half-written.
    tmp = path.with_name(f"{path.name}.{os.getpid()}.tmp")
    tmp.write_bytes(data)
    try:
        os.link(tmp, path)
        return True
    except FileExistsError:
        return False
    except OSError:
        # A file system without hard links: exclusive creation (a reader may then see it empty for an instant).
        try:
            fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
        except FileExistsError:
            return False
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        return True
    finally:
        tmp.unlink(missing_ok=True)


def _take_stale(path: Path, judged: dict[str, Any]) -> bool:
    # Move the stale lock aside; if what moved is not what was judged stale, put it back.
    aside = path.with_name(f"{path.name}.{os.getpid()}.stale")
    try:
        os.rename(path, aside)
    except FileNotFoundError:
        return True  # its owner released it meanwhile: try to create it again
    moved = read_owner(aside)
    if moved == judged:
        aside.unlink(missing_ok=True)
        return True
    with contextlib.suppress(FileExistsError):
        os.link(aside, path)  # restore the live lock another sweep took meanwhile
    aside.unlink(missing_ok=True)
    return False


def acquire(folder: Path, flag: str = "--out", command: str | None = None) -> dict[str, Any]:
    """Take the lock of an output folder, or refuse because another sweep holds it.

    Parameters
    ----------
    folder : Path
        The output folder (created).
    flag : str
        The option that named the folder, for the message.
    command : str, optional
        The command line recorded in the lock.

    Returns
    -------
    dict
        The record written (release it with :func:`release`).

    Raises
    ------
    FolderInUseError
        If a live sweep, or one on another host, holds the lock:
        ``--out DIR: in use by another sweep (pid 1234 on host h since ...; lock file DIR/.tsm-analysis.lock)``.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    path = lock_path(folder)
    record = owner_record(command)
    data = (json.dumps(record) + "\n").encode()
    for _attempt in range(ATTEMPTS):
        if _link_new(path, data):
            return record
        owner = read_owner(path)
        if owner is None:
            continue  # released between the two looks
        if owner_alive(owner):
            here = owner.get("host") == socket.gethostname()
            where = "" if here else " (another host: delete the file if no sweep runs there)"
            held = f"{describe(owner)}; lock file {path}"
            raise FolderInUseError(f"{flag} {folder}: in use by another sweep ({held}){where}")
        if _take_stale(path, owner):
            note = f"note: {flag} {folder}: took over the lock of a sweep that is gone ({describe(owner)})"
            print(note, file=sys.stderr)
    raise FolderInUseError(
        f"{flag} {folder}: the lock file {path} kept changing hands; is another sweep starting there?"
    )


def release(folder: Path, record: dict[str, Any]) -> None:
    """Remove the lock of an output folder if it is still the one `record` took.

    Parameters
    ----------
    folder : Path
        The output folder.
    record : dict
        From :func:`acquire`.

    Returns
    -------
    None
        The lock file is gone (left alone if another sweep has taken it).
    """
    path = lock_path(folder)
    with contextlib.suppress(OSError):
        if read_owner(path) == record:
            path.unlink()


@contextlib.contextmanager
def folder_lock(folder: Path, flag: str = "--out", command: str | None = None) -> Iterator[dict[str, Any]]:
    """Hold the lock of an output folder for the duration of a ``with`` block.

    Parameters
    ----------
    folder : Path
        The output folder (created).
    flag : str
        The option that named it, for messages.
    command : str, optional
        The command line recorded in the lock.

    Yields
    ------
    dict
        The lock's record.

    Raises
    ------
    FolderInUseError
        See :func:`acquire`.
    """
    record = acquire(folder, flag, command)
    try:
        yield record
    finally:
        release(folder, record)


__all__ = [
    "ATTEMPTS",
    "LOCK_NAME",
    "FolderInUseError",
    "acquire",
    "describe",
    "folder_lock",
    "lock_path",
    "owner_alive",
    "owner_record",
    "process_start",
    "read_owner",
    "release",
]
