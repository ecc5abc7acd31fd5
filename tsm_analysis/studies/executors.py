"""Where a sweep's chunks run: this process, a local process pool, or a dask cluster."""

from __future__ import annotations

from collections.abc import Iterator
from concurrent.futures import Executor, ProcessPoolExecutor
from contextlib import contextmanager
from typing import Any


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


__all__ = ["make_executor"]
