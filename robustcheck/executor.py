"""One way to run many independent tasks: a ``concurrent.futures`` executor.

By default the tasks go to a :class:`~concurrent.futures.ProcessPoolExecutor`
on all cores. With a Dask scheduler address they go to a dask.distributed
cluster through ``Client.get_executor()``, which is a
``concurrent.futures.Executor`` too, so the callers have a single code path.
Task functions must be importable module-level functions (the workers
import them), and their arguments and results plain picklable data.

Every child process robustcheck starts, here or in the portfolio's race,
dies with its parent (:func:`die_with_parent`) and ignores Ctrl-C
(:func:`quiet_interrupts`, with SIGINT blocked across the fork by
:func:`interrupts_blocked`); the pool's workers are at most the cores there
are (:func:`worker_count`), and a Dask scheduler is reached within a timeout
even when it accepts connections and never answers (:func:`connect_dask`).

It lives in the lowest layer (it needs nothing but :mod:`robustcheck.errors`)
so that both the catalogue (``regress``, ``sweep``) and the engines (the cube
split of :mod:`robustcheck.engines.cubes`) use the same one.
"""

from __future__ import annotations

import ctypes
import os
import re
import signal
import sys
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Executor, Future, ProcessPoolExecutor, ThreadPoolExecutor, as_completed
from contextlib import contextmanager
from typing import Any

from .errors import InvalidParameter, brief

__all__ = ["open_executor", "run_tasks", "default_workers", "worker_count", "die_with_parent", "start_child",
           "quiet_interrupts", "interrupts_blocked", "connect_dask", "check_dask_address"]

#: prctl(2) option: the signal this process gets when the thread that made it ends.
PR_SET_PDEATHSIG = 1


def default_workers() -> int:
    """The number of cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def worker_count(workers: object) -> int:
    """``workers`` local processes, checked, and capped at :func:`default_workers`.

    More processes than cores only slow one another (and a huge count would
    start thousands of them), so a larger request gets the cores there are;
    the callers report the count they used.

    Raises
    ------
    InvalidParameter
        When ``workers`` is not a whole number of at least 1.
    """
    if isinstance(workers, bool) or not isinstance(workers, int):
        raise InvalidParameter(f"workers must be a whole number of processes, got {brief(workers)}")
    if workers < 1:
        raise InvalidParameter(f"workers must be at least 1 (got {workers})")
    return min(workers, default_workers())


def die_with_parent(parent: int) -> None:
    """Call first thing in a child process: it is killed (SIGKILL) when its parent dies.

    On Linux this is ``prctl(PR_SET_PDEATHSIG, SIGKILL)``; then, as the
    parent may have died before that call, the child checks that its parent
    is still ``parent`` (the pid recorded before the fork) and exits at once
    if not. The kernel sends the signal when the *thread* that forked the
    child ends, so children must be started from a thread that outlives them
    (the race and the process pools start them from the waiting thread).
    Elsewhere only the check is made.
    """
    if sys.platform.startswith("linux"):
        try:
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
        except (OSError, AttributeError):  # pragma: no cover - no libc prctl
            pass
    if os.getppid() != parent:
        os._exit(1)


def quiet_interrupts() -> None:
    """In a child: Ctrl-C is the parent's to handle (it stops the children), so the child ignores it
    and never prints a KeyboardInterrupt traceback; SIGTERM ends it at once."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def start_child(parent: int | None) -> None:
    """A pool's initializer: :func:`die_with_parent`, then :func:`quiet_interrupts`, then unblock SIGINT
    (:func:`interrupts_blocked` blocked it in the parent across the fork, so no Ctrl-C reaches a child
    before it ignores it)."""
    if parent is not None:
        die_with_parent(parent)
    quiet_interrupts()
    if hasattr(signal, "pthread_sigmask"):
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})


@contextmanager
def interrupts_blocked() -> Iterator[None]:
    """SIGINT blocked in this thread while children are forked (they inherit the mask and unblock it
    once they ignore SIGINT); a Ctrl-C that comes meanwhile is delivered when the block ends."""
    if not hasattr(signal, "pthread_sigmask"):  # pragma: no cover - not POSIX
        yield
        return
    old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


@contextmanager
def open_executor(workers: int | None = None, dask: str | None = None,
                  connect_timeout: float = 10.0) -> Iterator[Executor]:
    """An executor for the tasks: local processes, or a Dask cluster at ``dask``.

    Parameters
    ----------
    workers
        Local processes (default, and at most: the cores this process may
        use, :func:`worker_count`). They die with this process (killed by
        SIGKILL when it dies, :func:`die_with_parent`) and ignore Ctrl-C,
        which is this process's to handle. 1 runs the tasks in a single
        thread of this process, which keeps tracebacks and debuggers simple.
        Ignored with ``dask``.
    dask
        A scheduler address such as ``tcp://10.0.0.5:8786``.
    connect_timeout
        Seconds to wait for the scheduler (:func:`connect_dask`), and for it
        to close the connection at the end.

    Raises
    ------
    InvalidParameter
        When dask.distributed is not installed or the scheduler cannot be reached.
    """
    if dask is not None:
        client = connect_dask(dask, connect_timeout)
        try:
            # pure=False: the same task twice is two runs, never a cached result.
            yield client.get_executor(pure=False)
        finally:
            _close_quietly(client, connect_timeout)
        return
    count = default_workers() if workers is None else worker_count(workers)
    pool: Executor = ThreadPoolExecutor(1) if count == 1 else _Pool(count)
    try:
        yield pool
    except BaseException:
        # Ctrl-C or an error: the workers ignore SIGINT, so stop them rather than wait for their tasks
        if isinstance(pool, _Pool):
            pool.stop_workers()
        raise
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


#: A Dask scheduler address: PROTOCOL://HOST:PORT or HOST:PORT (IPv6 hosts in brackets).
_DASK_ADDRESS = re.compile(r"((tcp|tls|ws|wss|ucx)://)?(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9_.-]+):[0-9]{1,5}")


def check_dask_address(address: object) -> str:
    """``address`` if it is a Dask scheduler address (``tcp://host:8786``, ``host:8786``).

    Raises
    ------
    InvalidParameter
        Otherwise, naming the address.
    """
    if not isinstance(address, str) or not _DASK_ADDRESS.fullmatch(address) or int(address.rsplit(":", 1)[1]) > 65535:
        raise InvalidParameter(f"{address!r} is not a Dask scheduler address (PROTOCOL://HOST:PORT, such as "
                               "tcp://10.0.0.5:8786, with PROTOCOL tcp, tls, ws, wss or ucx)")
    return address


def connect_dask(address: str, timeout: float) -> Any:
    """A ``distributed.Client`` of the scheduler at ``address``, connected within ``timeout`` seconds.

    The Client's own ``timeout`` does not cover a scheduler that accepts the
    connection and never answers (it waits forever), so the Client is made
    in a daemon thread that this thread waits for at most ``timeout``; a
    client that connects after that is closed by that thread.

    Raises
    ------
    InvalidParameter
        When dask.distributed is missing, the address is malformed, or the
        scheduler cannot be reached or does not answer in time.
    """
    import threading

    check_dask_address(address)
    try:
        from distributed import Client
    except ImportError:
        raise InvalidParameter("Dask needs dask.distributed: pip install 'robustcheck-verifier[dask]'") from None
    timeout = max(0.01, min(timeout, threading.TIMEOUT_MAX))
    box: dict[str, Any] = {}
    lock = threading.Lock()

    def connect() -> None:
        try:
            client = Client(address, timeout=f"{timeout}s", set_as_default=False)
        except Exception as error:  # reported by the waiting thread
            box["error"] = error
            return
        with lock:
            box["client"] = client
            abandoned = "abandoned" in box
        if abandoned:
            _close_quietly(client, timeout)

    thread = threading.Thread(target=connect, name="robustcheck-dask-connect", daemon=True)
    thread.start()
    thread.join(timeout + 1.0)
    with lock:
        if "client" not in box and "error" not in box:
            box["abandoned"] = True
    if "abandoned" in box:
        raise InvalidParameter(f"the Dask scheduler at {address} did not answer within {timeout:g} s")
    if "error" in box:
        raise InvalidParameter(f"cannot reach the Dask scheduler at {address}: "
                               f"{str(box['error']).splitlines()[0] if str(box['error']) else type(box['error']).__name__}")
    return box["client"]


def _close_quietly(client: Any, timeout: float) -> None:
    try:
        client.close(timeout=timeout)
    except Exception:  # a scheduler gone away: nothing to close
        pass


class _Pool(ProcessPoolExecutor):
    """A process pool whose workers are forked from this process and die with it (:func:`start_child`).

    With the fork start method (Linux) a worker's parent is this process, so
    it checks that; elsewhere the workers come from a server process and only
    ignore Ctrl-C. ``submit`` blocks SIGINT while it may fork workers.
    """

    def __init__(self, workers: int) -> None:
        import multiprocessing

        if "fork" in multiprocessing.get_all_start_methods():
            super().__init__(workers, mp_context=multiprocessing.get_context("fork"),
                             initializer=start_child, initargs=(os.getpid(),))
        else:  # pragma: no cover - not Linux
            super().__init__(workers, initializer=start_child, initargs=(None,))

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future:
        with interrupts_blocked():
            return super().submit(fn, *args, **kwargs)

    def _workers(self) -> list[Any]:
        return list((getattr(self, "_processes", None) or {}).values())

    def stop_workers(self) -> None:
        """SIGKILL every worker (their running tasks are abandoned; shutdown then reaps them)."""
        for process in self._workers():
            if process.is_alive():
                process.kill()

    def pause_workers(self) -> bool:
        """SIGSTOP every worker: its task stays where it is, using no CPU, until :meth:`resume_workers`.

        False (and nothing paused) where there is no SIGSTOP, or when a worker has ended, so that its
        pool can no longer finish its tasks. A paused worker still dies with this process: SIGKILL,
        which :func:`die_with_parent` asks for, ends a stopped process too.
        """
        workers = self._workers()
        if not hasattr(signal, "SIGSTOP") or not workers or not all(p.is_alive() for p in workers):
            return False
        try:
            for process in workers:
                os.kill(process.pid, signal.SIGSTOP)
        except ProcessLookupError:  # one ended meanwhile: the caller kills the rest, stopped or not
            return False
        return True

    def resume_workers(self) -> bool:
        """SIGCONT every worker paused by :meth:`pause_workers`; False when one of them has ended."""
        workers = self._workers()
        for process in workers:
            try:
                if process.is_alive():  # never signal the pid of a worker already reaped
                    os.kill(process.pid, signal.SIGCONT)
            except ProcessLookupError:  # ended just now: reported below
                pass
        return bool(workers) and all(p.is_alive() for p in workers)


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

