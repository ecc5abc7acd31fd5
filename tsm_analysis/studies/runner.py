"""Run a study's chunks on an executor, keeping every finished chunk on disk.

A study (:class:`~tsm_analysis.studies.study.Study`) is split into chunks of cases;
each chunk is evaluated where the caller says:

* in this process (``executor=None``);
* on any :class:`concurrent.futures.Executor`, e.g. a local
  :class:`~concurrent.futures.ProcessPoolExecutor` (``--workers N``);
* on a dask.distributed cluster through its ``concurrent.futures`` facade,
  ``Client.get_executor()`` (``--dask ADDRESS``, or ``--dask local`` for a
  LocalCluster of two single-threaded worker processes).

Rows come back in input order whatever order the chunks finish in, so the
table equals that of a single-process run. Each finished chunk is written to
the chunk folder at once (:mod:`~tsm_analysis.studies.chunks`); with
``resume=True`` a chunk already on disk with the same cases and engine is
read back instead of evaluated, so a killed sweep resumes where it stopped;
the temporary files of writes the kill cut short are removed when a run
starts (:func:`~tsm_analysis.studies.chunks.remove_temporaries`). A chunk
that cannot be saved (a full disk) stops the run with a
:class:`~tsm_analysis.studies.chunks.ChunkWriteError` that names the file and
the reason; the chunks not yet started are cancelled and the files saved
before are left as they were, so ``--resume`` goes on from them.
This is the one way studies run: the CLI's ``sweep``, the notebooks and each
study module's ``run`` all call :func:`~tsm_analysis.studies.runner.run_study`. How a run goes (engine,
chunk size, executor, output folder, resume, progress bars) is one object,
:class:`~tsm_analysis.studies.runner.RunOptions`, that :func:`~tsm_analysis.studies.runner.run_study`,
:func:`~tsm_analysis.studies.runner.run_chunks` and a multi-stage study's ``run`` take alike.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures import Executor, Future, as_completed
from contextlib import nullcontext
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from tsm_analysis.engines import check_engine
from tsm_analysis.engines.progress import scene_progress
from tsm_analysis.studies.chunks import (
    ChunkWriteError,
    Rows,
    chunk_digest,
    chunk_path,
    load_chunk,
    remove_temporaries,
    save_chunk,
)
from tsm_analysis.studies.study import Study

#: Cases per chunk unless a caller says otherwise. The batch engine advances
#: a chunk's scenes of one shape together, so a chunk must hold many of each
#: shape; the largest chunks' results (every case's signals, until
#: ``evaluate`` reduces them to rows) stay under about 1 GB.
DEFAULT_CHUNK_SIZE = 256


@dataclass(frozen=True)
class RunOptions:
    """How a study runs: engine, chunks, where, what is kept, what is shown.

    The options that travel together from the command line to
    :func:`~tsm_analysis.studies.runner.run_study`, :func:`~tsm_analysis.studies.runner.run_chunks`
    and a multi-stage study's ``run`` (:class:`~tsm_analysis.studies.study.Study`). The defaults are a run of
    the batch engine in this process, nothing kept on disk, with progress
    bars; :func:`~tsm_analysis.studies.runner.run_chunks` given no options shows no bars.

    Parameters
    ----------
    engine : {'batch', 'control'}
        Simulation engine (any name of :func:`~tsm_analysis.engines.engine_names`).
    chunk_size : int, optional
        Cases per chunk, >= 1; None: the study's own ``chunk_size``, else
        :data:`~tsm_analysis.studies.runner.DEFAULT_CHUNK_SIZE`
        (:func:`~tsm_analysis.studies.runner.study_chunk_size`). Not read by
        :func:`~tsm_analysis.studies.runner.run_chunks`, whose chunks are already cut.
    executor : concurrent.futures.Executor, optional
        Where chunks run; None: this process, chunk after chunk.
    out : Path, optional
        Output folder; chunk files go under ``out / 'chunks'``
        (:func:`~tsm_analysis.studies.runner.chunk_folder`). None keeps nothing on disk. Not read by
        :func:`~tsm_analysis.studies.runner.run_chunks`, which is given the chunk folder itself.
    resume : bool
        Read back the chunks already written (same cases and engine) instead
        of evaluating them; needs a chunk folder.
    progress : bool
        Show progress bars (:func:`~tsm_analysis.studies.runner.run_chunks`).

    Raises
    ------
    ValueError
        If `engine` is not an engine's name (the message names ``engine``).
    """

    engine: str = "batch"
    chunk_size: int | None = None
    executor: Executor | None = None
    out: Path | None = None
    resume: bool = False
    progress: bool = True

    def __post_init__(self) -> None:
        check_engine(self.engine)


def chunked(items: Sequence, size: int) -> list[list]:
    """Split `items` into consecutive chunks of at most `size`.

    Parameters
    ----------
    items : sequence
        The cases.
    size : int
        Chunk size, >= 1.

    Returns
    -------
    list of list
        Chunks in input order.
    """
    if size < 1:
        raise ValueError(f"size: expected a chunk size >= 1, got {size}")
    return [list(items[i : i + size]) for i in range(0, len(items), size)]


def run_chunks(
    evaluate: Callable[[list, str], Rows],
    chunks: Sequence[list],
    options: RunOptions | None = None,
    folder: Path | None = None,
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
    options : RunOptions, optional
        Its ``engine`` (passed to `evaluate`), ``executor`` (None: this
        process, chunk after chunk), ``resume`` (read back the chunks already
        in `folder`, same cases and engine, instead of evaluating them) and
        ``progress`` (a tqdm bar of the chunks; in this process also, inside
        each chunk, a bar of its scenes that lasts while the chunk runs,
        :func:`~tsm_analysis.engines.progress.scene_progress`, so a long chunk
        is not silent). Its ``chunk_size`` and ``out`` are not read. None:
        ``RunOptions(progress=False)``, the batch engine in this process
        without bars.
    folder : Path, optional
        Chunk folder; None keeps nothing on disk. Temporary files left in it
        by an interrupted run are removed first.
    desc : str
        Label of the bars.

    Returns
    -------
    list of list of dict
        Each chunk's rows, in the order of `chunks`.

    Raises
    ------
    ValueError
        If ``options.resume`` is set without a `folder` (the message names
        ``resume``).
    ChunkWriteError
        If a finished chunk cannot be written to `folder`; the chunks not yet
        started are cancelled, and every chunk file written before is intact.
    """
    from tqdm.auto import tqdm

    if options is None:
        options = RunOptions(progress=False)
    engine, executor, resume, progress = options.engine, options.executor, options.resume, options.progress
    if resume and folder is None:
        raise ValueError("resume: needs a chunk folder")
    if folder is not None:
        remove_temporaries(folder)
    digests = [chunk_digest(chunk, engine) for chunk in chunks]
    done: list[Rows | None] = [None] * len(chunks)
    if resume:
        for i, digest in enumerate(digests):
            done[i] = load_chunk(folder, i, digest)
    pending = [i for i, rows in enumerate(done) if rows is None]
    bar = tqdm(total=len(chunks), initial=len(chunks) - len(pending), desc=desc, disable=not progress, unit="chunk")

    saved = [False] * len(chunks)

    def finish(i: int, rows: Rows) -> None:
        if folder is not None:
            try:
                save_chunk(folder, i, digests[i], rows)
            except OSError as exc:
                kept = sum(saved) + len(chunks) - len(pending)
                reason = exc.strerror or str(exc)
                raise ChunkWriteError(
                    f"{chunk_path(folder, i)}: {reason}: chunk {i + 1} of {len(chunks)} not saved; the {kept} chunk "
                    "files saved before are intact, and --resume goes on from them",
                    exc.errno,
                ) from exc
            saved[i] = True
        done[i] = rows
        bar.update(1)

    futures: dict[Future, int] = {}
    try:
        if executor is None:
            with scene_progress(desc) if progress else nullcontext():
                for i in pending:
                    finish(i, evaluate(chunks[i], engine))
        else:
            futures = {executor.submit(evaluate, chunks[i], engine): i for i in pending}
            for fut in as_completed(futures):
                finish(futures[fut], fut.result())
    except BaseException:
        for fut in futures:  # what has not started yet will not be wanted
            fut.cancel()
        raise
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


def study_chunk_size(study: Study, chunk_size: int | None = None) -> int:
    """Cases per chunk for a study: the one asked for, else the study's own, else the default.

    Parameters
    ----------
    study : Study
        The study.
    chunk_size : int, optional
        What the caller asked for (``--chunk-size``).

    Returns
    -------
    int
        ``chunk_size``, or ``study.chunk_size``, or :data:`~tsm_analysis.studies.runner.DEFAULT_CHUNK_SIZE`.
    """
    if chunk_size is not None:
        return chunk_size
    return study.chunk_size if study.chunk_size is not None else DEFAULT_CHUNK_SIZE


def run_study(study: Study, quick: bool = False, options: RunOptions | None = None) -> pd.DataFrame:
    """Run a study chunk by chunk (see :func:`~tsm_analysis.studies.runner.run_chunks`) and tabulate.

    Parameters
    ----------
    study : Study
        The study.
    quick : bool
        Use the study's quick size.
    options : RunOptions, optional
        Engine, cases per chunk (None: :func:`~tsm_analysis.studies.runner.study_chunk_size`), executor,
        output folder (chunk files go to :func:`~tsm_analysis.studies.runner.chunk_folder`; None keeps
        none), resume (skip chunks already written under ``out``) and
        progress bars. None: ``RunOptions()``, the batch engine in this
        process with progress bars.

    Returns
    -------
    pandas.DataFrame
        ``study.tabulate`` of all rows in case order, whatever the executor.
    """
    if options is None:
        options = RunOptions()
    chunks = chunked(study.cases(quick), study_chunk_size(study, options.chunk_size))
    folder = None if options.out is None else chunk_folder(options.out, study, quick)
    per_chunk = run_chunks(study.evaluate, chunks, options, folder, desc=study.name)
    return study.tabulate([row for rows in per_chunk for row in rows])


def quick_runner(study: Study) -> Callable[..., pd.DataFrame]:
    """A ``run(quick=True, engine='batch')`` function for a study module.

    Parameters
    ----------
    study : Study
        The study.

    Returns
    -------
    callable
        ``run(quick=True, engine='batch') -> DataFrame``: the whole study in
        this process, without a progress bar.
    """

    def run(quick: bool = True, engine: str = "batch") -> pd.DataFrame:
        return run_study(study, quick, RunOptions(engine=engine, progress=False))

    described = study.description.replace("|", "\\|")  # a literal bar, not a reST substitution
    run.__doc__ = f"""Run the ``{study.name}`` study in this process: {described}.

    Parameters
    ----------
    quick : bool
        The study's quick size.
    engine : {{'batch', 'control'}}
        Simulation engine.

    Returns
    -------
    pandas.DataFrame
        The study's table.
    """
    return run


__all__ = [
    "DEFAULT_CHUNK_SIZE",
    "RunOptions",
    "chunk_folder",
    "chunked",
    "quick_runner",
    "run_chunks",
    "run_study",
    "study_chunk_size",
]
