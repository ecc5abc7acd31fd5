"""Run a study's chunks on an executor, keeping every finished chunk on disk.

A study (:class:`tsm_analysis.sweeps.Study`) is split into chunks of cases;
each chunk is evaluated where the caller says:

* in this process (``executor=None``);
* on any :class:`concurrent.futures.Executor`, e.g. a local
  :class:`~concurrent.futures.ProcessPoolExecutor` (``--workers N``);
* on a dask.distributed cluster through its ``concurrent.futures`` facade,
  ``Client.get_executor()`` (``--dask ADDRESS``, or ``--dask local`` for a
  LocalCluster of two single-threaded worker processes).

Rows come back in input order whatever order the chunks finish in, so the
table equals that of a single-process run. Each finished chunk is written to
the chunk folder at once and atomically (a temporary file, then
:func:`os.replace`), with a digest of its cases and engine; with
``resume=True`` a chunk whose file exists with the same digest is read back
instead of evaluated, so a killed sweep resumes where it stopped.
"""

from __future__ import annotations

import hashlib
import os
import pickle
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Executor, Future, ProcessPoolExecutor, as_completed
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import pandas as pd

from tsm_analysis.engines import ENGINES
from tsm_analysis.sweeps import DEFAULT_CHUNK_SIZE, Study, chunked

Rows = list[dict]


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
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with open(tmp, "wb") as fh:
        fh.write(data)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)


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


def run_chunks(
    evaluate: Callable[[list, str], Rows],
    chunks: Sequence[list],
    engine: str = "batch",
    executor: Executor | None = None,
    folder: Path | None = None,
    resume: bool = False,
    progress: bool = False,
    desc: str = "chunks",
) -> list[Rows]:
    """Evaluate chunks, in this process or on an executor, saving each as it ends.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(chunk, engine) -> rows``; a module-level function when an
        executor in other processes runs it (it is pickled by reference).
    chunks : sequence of list
        The chunks, in order.
    engine : {'batch', 'control'}
        Engine passed to `evaluate`.
    executor : concurrent.futures.Executor, optional
        Where to run; None runs in this process, chunk after chunk.
    folder : Path, optional
        Chunk folder; None keeps nothing on disk.
    resume : bool
        Read back the chunks already in `folder` (same cases and engine)
        instead of evaluating them.
    progress : bool
        Show a tqdm bar.
    desc : str
        Label of the bar.

    Returns
    -------
    list of list of dict
        Each chunk's rows, in the order of `chunks`.
    """
    from tqdm.auto import tqdm

    if engine not in ENGINES:
        raise ValueError(f"engine: expected one of {ENGINES}, got {engine!r}")
    if resume and folder is None:
        raise ValueError("resume: needs a chunk folder")
    digests = [chunk_digest(chunk, engine) for chunk in chunks]
    done: list[Rows | None] = [None] * len(chunks)
    if resume:
        for i, digest in enumerate(digests):
            done[i] = load_chunk(folder, i, digest)
    pending = [i for i, rows in enumerate(done) if rows is None]
    bar = tqdm(total=len(chunks), initial=len(chunks) - len(pending), desc=desc, disable=not progress, unit="chunk")

    def finish(i: int, rows: Rows) -> None:
        if folder is not None:
            save_chunk(folder, i, digests[i], rows)
        done[i] = rows
        bar.update(1)

    try:
        if executor is None:
            for i in pending:
                finish(i, evaluate(chunks[i], engine))
        else:
            futures: dict[Future, int] = {executor.submit(evaluate, chunks[i], engine): i for i in pending}
            for fut in as_completed(futures):
                finish(futures[fut], fut.result())
    finally:
        bar.close()
    return done  # type: ignore[return-value]


def chunk_folder(out: Path, study: Study, quick: bool) -> Path:
    """Where a study's chunk files go under an output folder.

    Parameters
    ----------
    out : Path
        The sweep's output folder.
    study : Study
        The study.
    quick : bool
        Quick size (kept apart from the full size).

    Returns
    -------
    Path
        ``out / 'chunks' / NAME`` (``NAME-quick`` for the quick size).
    """
    return Path(out) / "chunks" / (f"{study.name}-quick" if quick else study.name)


def run_study_chunked(
    study: Study,
    quick: bool = False,
    engine: str = "batch",
    chunk_size: int = DEFAULT_CHUNK_SIZE,
    executor: Executor | None = None,
    out: Path | None = None,
    resume: bool = False,
    progress: bool = True,
) -> pd.DataFrame:
    """Run a study chunk by chunk (see :func:`run_chunks`) and tabulate.

    Parameters
    ----------
    study : Study
        The study.
    quick : bool
        Use the study's quick size.
    engine : {'batch', 'control'}
        Simulation engine.
    chunk_size : int
        Cases per chunk, >= 1 (:data:`~tsm_analysis.sweeps.DEFAULT_CHUNK_SIZE`).
    executor : concurrent.futures.Executor, optional
        Where chunks run; None: this process.
    out : Path, optional
        Output folder; chunk files go to :func:`chunk_folder`. None keeps none.
    resume : bool
        Skip chunks already written under `out`.
    progress : bool
        Show a progress bar.

    Returns
    -------
    pandas.DataFrame
        ``study.tabulate`` of all rows in case order: the same table as
        :func:`tsm_analysis.sweeps.run_study`.
    """
    chunks = chunked(study.cases(quick), chunk_size)
    folder = None if out is None else chunk_folder(out, study, quick)
    per_chunk = run_chunks(study.evaluate, chunks, engine, executor, folder, resume, progress, desc=study.name)
    return study.tabulate([row for rows in per_chunk for row in rows])


@contextmanager
def make_executor(workers: int = 1, dask: str | None = None) -> Iterator[Executor | None]:
    """The executor a sweep's options ask for, shut down on exit.

    Parameters
    ----------
    workers : int
        Local worker processes; 1 runs in this process (yields None).
    dask : str, optional
        A dask.distributed scheduler address, or ``'local'`` to start a
        ``LocalCluster(n_workers=2, threads_per_worker=1, processes=True)``
        (needs the ``dask`` extra). Takes precedence over `workers`.

    Yields
    ------
    concurrent.futures.Executor or None
        The executor (dask: ``Client.get_executor()``).
    """
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers: expected an integer >= 1, got {workers!r}")
    if dask is not None:
        try:
            from distributed import Client, LocalCluster
        except ImportError:  # pragma: no cover - depends on the environment
            raise ValueError("dask: dask.distributed is not installed (pip install 'tsm-analysis[dask]')") from None
        cluster: Any = None
        if dask == "local":
            cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
            client = Client(cluster)
        else:
            client = Client(dask)
        try:
            yield client.get_executor()
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    elif workers > 1:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            yield pool
    else:
        yield None
