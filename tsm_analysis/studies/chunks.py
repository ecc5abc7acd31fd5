"""Chunk files: a sweep's finished chunks on disk, written atomically, read back on resume.

Each finished chunk is written at once (a temporary file, then
:func:`os.replace`) with a digest of its cases and engine; a chunk whose file
exists with the same digest is read back instead of evaluated.

A write cut short (the sweep killed) leaves its temporary file behind;
:func:`remove_temporaries` deletes every such file of a chunk folder, which
the runner does when a run starts: one sweep owns its chunk folder (the
command line holds the output folder's lock, :mod:`~tsm_analysis.studies.lock`),
so no other writer can be half-way through a file there (checking the
writer's process id instead would trust ids that the system reuses).

A write that fails (a full disk, a quota) removes its temporary file and
leaves the destination as it was: the chunk files written before are never
touched, and the runner reports the failure as a :class:`ChunkWriteError`.
"""

from __future__ import annotations

import hashlib
import os
import pickle
from collections.abc import Sequence
from pathlib import Path

Rows = list[dict]


class ChunkWriteError(OSError):
    """A finished chunk could not be saved; its message says which and what is intact.

    Parameters
    ----------
    message : str
        One line: the file, the system's reason, and what is left on disk.
    errno : int, optional
        The failed write's error number (``errno.ENOSPC`` for a full disk).
    """

    def __init__(self, message: str, errno: int | None = None) -> None:
        super().__init__(message)
        self.errno = errno


def chunk_digest(chunk: Sequence, engine: str) -> str:
    """A digest that names what a chunk file holds.

    Parameters
    ----------
    chunk : sequence
        The chunk's cases (their ``repr`` must describe them, as dataclasses
        and tuples of numbers do).
    engine : str
        Engine name.

    Returns
    -------
    str
        Hex SHA-256 of the engine and the cases.
    """
    return hashlib.sha256(repr((engine, list(chunk))).encode()).hexdigest()


def chunk_path(folder: Path, index: int) -> Path:
    """The file of chunk `index` in `folder`.

    Parameters
    ----------
    folder : Path
        Chunk folder.
    index : int
        Chunk number (0-based).

    Returns
    -------
    Path
        ``folder / 'chunk-00000.pkl'`` etc.
    """
    return Path(folder) / f"chunk-{index:05d}.pkl"


def temporary_path(path: Path) -> Path:
    """Where :func:`write_atomic` writes `path` before renaming it.

    Parameters
    ----------
    path : Path
        Destination.

    Returns
    -------
    Path
        ``.NAME.PID.tmp`` next to it (hidden, and unique to this process).
    """
    path = Path(path)
    return path.with_name(f".{path.name}.{os.getpid()}.tmp")


def remove_temporaries(folder: Path) -> list[Path]:
    """Delete the temporary files that interrupted chunk writes left in `folder`.

    Parameters
    ----------
    folder : Path
        Chunk folder (it need not exist).

    Returns
    -------
    list of Path
        The files removed.
    """
    removed = []
    # temporary_path of chunk_path: .chunk-NNNNN.pkl.PID.tmp
    for tmp in sorted(Path(folder).glob(".chunk-*.pkl.*.tmp")):
        try:
            tmp.unlink()
        except FileNotFoundError:  # pragma: no cover - removed by someone else meanwhile
            continue
        removed.append(tmp)
    return removed


def write_atomic(path: Path, data: bytes) -> None:
    """Write `data` to `path` so that readers see all of it or nothing.

    Parameters
    ----------
    path : Path
        Destination (its folder is created).
    data : bytes
        Contents.

    Returns
    -------
    None
        The file is in place when this returns.

    Raises
    ------
    OSError
        If the write fails (a full disk: ``errno.ENOSPC``); the temporary
        file is removed and `path` is left as it was.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = temporary_path(path)
    try:
        with open(tmp, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def save_chunk(folder: Path, index: int, digest: str, rows: Rows) -> Path:
    """Write one finished chunk atomically.

    Parameters
    ----------
    folder : Path
        Chunk folder.
    index : int
        Chunk number.
    digest : str
        From :func:`chunk_digest`.
    rows : list of dict
        The chunk's rows.

    Returns
    -------
    Path
        The file written.
    """
    path = chunk_path(folder, index)
    write_atomic(path, pickle.dumps({"digest": digest, "rows": rows}, protocol=pickle.HIGHEST_PROTOCOL))
    return path


def load_chunk(folder: Path, index: int, digest: str) -> Rows | None:
    """Read a chunk written by an earlier run, if it holds these cases.

    Parameters
    ----------
    folder : Path
        Chunk folder.
    index : int
        Chunk number.
    digest : str
        Digest of the cases the caller wants.

    Returns
    -------
    list of dict or None
        The rows, or None if there is no file, it is unreadable, or it holds
        other cases (a stale file from a different sweep).
    """
    path = chunk_path(folder, index)
    try:
        payload = pickle.loads(path.read_bytes())
    except (OSError, pickle.UnpicklingError, EOFError, AttributeError, ImportError, IndexError, TypeError):
        return None
    if not isinstance(payload, dict) or payload.get("digest") != digest:
        return None
    return payload["rows"]


__all__ = [
    "ChunkWriteError",
    "Rows",
    "chunk_digest",
    "chunk_path",
    "load_chunk",
    "remove_temporaries",
    "save_chunk",
    "temporary_path",
    "write_atomic",
]
