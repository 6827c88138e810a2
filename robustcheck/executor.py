"""One way to run many independent tasks: a ``concurrent.futures`` executor.

By default the tasks go to a :class:`~concurrent.futures.ProcessPoolExecutor`
on all cores. With a Dask scheduler address they go to a dask.distributed
cluster through ``Client.get_executor()``, which is a
``concurrent.futures.Executor`` too, so the callers have a single code path.
Task functions must be importable module-level functions (the workers
import them), and their arguments and results plain picklable data.

It lives in the lowest layer (it needs nothing but :mod:`robustcheck.errors`)
so that both the catalogue (``regress``, ``sweep``) and the engines (the cube
split of :mod:`robustcheck.engines.cubes`) use the same one;
:mod:`robustcheck.catalogue.executor` re-exports it.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Executor, Future, ProcessPoolExecutor, ThreadPoolExecutor, as_completed
from contextlib import contextmanager
from typing import Any

from .errors import InvalidParameter

__all__ = ["open_executor", "run_tasks", "default_workers"]


def default_workers() -> int:
    """The number of cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


@contextmanager
def open_executor(workers: int | None = None, dask: str | None = None,
                  connect_timeout: float = 10.0) -> Iterator[Executor]:
    """An executor for the tasks: local processes, or a Dask cluster at ``dask``.

    Parameters
    ----------
    workers
        Local processes (default: all cores). 1 runs the tasks in a single
        thread of this process, which keeps tracebacks and debuggers simple.
        Ignored with ``dask``.
    dask
        A scheduler address such as ``tcp://10.0.0.5:8786``.
    connect_timeout
        Seconds to wait for the scheduler.

    Raises
    ------
    InvalidParameter
        When dask.distributed is not installed or the scheduler cannot be reached.
    """
    if dask is not None:
        try:
            from distributed import Client
        except ImportError:
            raise InvalidParameter("--dask needs dask.distributed: pip install 'robustcheck-verifier[dask]'") from None
        try:
            client = Client(dask, timeout=f"{connect_timeout}s")
        except (OSError, TimeoutError) as error:
            raise InvalidParameter(f"cannot reach the Dask scheduler at {dask}: {error}") from None
        try:
            # pure=False: the same task twice is two runs, never a cached result.
            yield client.get_executor(pure=False)
        finally:
            client.close()
        return
    if workers is not None and workers < 1:
        raise InvalidParameter(f"--workers must be at least 1 (got {workers})")
    count = workers or default_workers()
    pool: Executor = ThreadPoolExecutor(1) if count == 1 else ProcessPoolExecutor(count)
    try:
        yield pool
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def run_tasks(executor: Executor, function: Callable[..., Any], tasks: Sequence[tuple],
              progress: Callable[[int, int], None] | None = None) -> list[Any]:
    """``[function(*task) for task in tasks]``, run on ``executor``, in task order.

    ``progress(done, total)`` is called after each task finishes (in this
    process, so it may write to the terminal).
    """
    futures: dict[Future, int] = {executor.submit(function, *task): index for index, task in enumerate(tasks)}
    results: list[Any] = [None] * len(tasks)
    if progress:
        progress(0, len(tasks))
    for done, future in enumerate(as_completed(futures), start=1):
        results[futures[future]] = future.result()
        if progress:
            progress(done, len(tasks))
    return results

