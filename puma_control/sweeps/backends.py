"""Where the points of a sweep run: in this process, on a local process pool, or on Dask.

Each backend maps a picklable function over a list of arguments and yields the results as
they finish (any order; the runner sorts the rows). The function and its arguments travel to
the workers by pickle (cloudpickle on Dask), so the evaluation must be importable there:
a module-level function, or a ``functools.partial`` of one.

- :class:`SerialBackend`: one after the other, here (for debugging and as the reference).
- :class:`ProcessPoolBackend`: ``concurrent.futures.ProcessPoolExecutor``, one worker per core
  by default; nothing to start.
- :class:`DaskBackend`: ``dask.distributed``, either an existing scheduler
  (``tcp://HOST:PORT``) or a ``LocalCluster`` of N single-threaded worker processes that it
  starts on 127.0.0.1 and stops afterwards. Needs the ``distributed`` extra
  (``pip install "puma-control[distributed]"``).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import Any, Protocol

from puma_control.errors import InvalidInputError, MissingDependencyError


class Backend(Protocol):
    """Something that runs ``function(*arguments)`` for each tuple of arguments."""

    def map_unordered(self, function: Callable[..., Any], arguments: Sequence[tuple[Any, ...]]) -> Iterator[Any]:
        """Yield ``function(*args)`` for each ``args``, in the order they finish.

        Args:
            function: Picklable callable.
            arguments: One tuple of positional arguments per call.
        """
        ...

    def describe(self) -> dict[str, Any]:
        """A JSON-compatible description (for the table's metadata)."""
        ...


class SerialBackend:
    """Run every call in this process, in order."""

    def map_unordered(self, function: Callable[..., Any], arguments: Sequence[tuple[Any, ...]]) -> Iterator[Any]:
        """Yield ``function(*args)`` for each ``args``, in order.

        Args:
            function: Any callable.
            arguments: One tuple of positional arguments per call.
        """
        for args in arguments:
            yield function(*args)

    def describe(self) -> dict[str, Any]:
        """``{"kind": "serial"}``."""
        return {"kind": "serial"}


def _worker_count(workers: int | None) -> int:
    if workers is None:
        return os.cpu_count() or 1
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise InvalidInputError(f"workers must be an integer >= 1, got {workers!r}")
    return workers


class ProcessPoolBackend:
    """A local pool of worker processes.

    Args:
        workers: Number of processes (default: one per core, ``os.cpu_count()``).
    """

    def __init__(self, workers: int | None = None) -> None:
        self.workers = _worker_count(workers)

    def map_unordered(self, function: Callable[..., Any], arguments: Sequence[tuple[Any, ...]]) -> Iterator[Any]:
        """Yield ``function(*args)`` as the workers finish; on an interruption the calls not
        started are cancelled.

        Args:
            function: Picklable callable.
            arguments: One tuple of positional arguments per call.
        """
        pool = ProcessPoolExecutor(max_workers=min(self.workers, max(1, len(arguments))))
        try:
            futures = [pool.submit(function, *args) for args in arguments]
            for future in as_completed(futures):
                yield future.result()
        finally:
            pool.shutdown(wait=True, cancel_futures=True)

    def describe(self) -> dict[str, Any]:
        """``{"kind": "process-pool", "workers": N}``."""
        return {"kind": "process-pool", "workers": self.workers}


def _distributed() -> Any:
    try:
        import distributed
    except ImportError as exc:
        raise MissingDependencyError(
            'Dask sweeps need dask.distributed: pip install "puma-control[distributed]"'
        ) from exc
    return distributed


class DaskBackend:
    """Dask distributed: an existing scheduler, or a local cluster started for the sweep.

    Args:
        scheduler: Scheduler address ``tcp://HOST:PORT`` (exclusive with ``local_workers``).
        local_workers: Start a ``LocalCluster`` with this many single-threaded worker
            processes on 127.0.0.1 (no dashboard), and stop it when the sweep ends.
    """

    def __init__(self, scheduler: str | None = None, *, local_workers: int | None = None) -> None:
        if (scheduler is None) == (local_workers is None):
            raise InvalidInputError("give either a scheduler address or a number of local workers, not both or neither")
        if scheduler is not None and not (isinstance(scheduler, str) and "://" in scheduler):
            raise InvalidInputError(f"the scheduler address must look like tcp://HOST:PORT, got {scheduler!r}")
        self.scheduler = scheduler
        self.local_workers = None if local_workers is None else _worker_count(local_workers)
        _distributed()  # fail before the sweep starts

    def map_unordered(self, function: Callable[..., Any], arguments: Sequence[tuple[Any, ...]]) -> Iterator[Any]:
        """Yield ``function(*args)`` as the Dask workers finish.

        Args:
            function: Callable that cloudpickle can send.
            arguments: One tuple of positional arguments per call.
        """
        distributed = _distributed()
        cluster = None
        if self.local_workers is not None:
            cluster = distributed.LocalCluster(
                n_workers=self.local_workers,
                threads_per_worker=1,
                processes=True,
                host="127.0.0.1",
                dashboard_address=None,
            )
            client = distributed.Client(cluster)
        else:
            client = distributed.Client(self.scheduler)
        try:
            futures = [client.submit(function, *args, pure=False) for args in arguments]
            for future in distributed.as_completed(futures):
                yield future.result()
        finally:
            client.close()
            if cluster is not None:
                cluster.close()

    def describe(self) -> dict[str, Any]:
        """``{"kind": "dask", "scheduler": ..., "local_workers": ...}``."""
        return {"kind": "dask", "scheduler": self.scheduler, "local_workers": self.local_workers}
