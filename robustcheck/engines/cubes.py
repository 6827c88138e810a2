"""Cube-and-conquer for the pb engine: one "no pair at this level" proof as independent parts.

A *cube* is a partial assignment of the pb model's variables (``x{k}``: node
k of the model in S1, ``y{k}``: in S2), solved as assumptions on an Exact
solver: "none" under the assumptions refutes the cube, a solution is a
counterexample. The cubes of one question partition its search space, so
the question is refuted exactly when every cube is, and any cube's solution
answers it.

The partition
-------------
With the swap symmetry break "the smallest node of S1 ∪ S2 lies in S1"
(docs/definitions.md, *Symmetry constraints*, 1), which every pb model
carries by default, a pair is determined by the state of each node (in S1,
in S2, in neither) and its first non-empty state is "in S1".

* :func:`first_node_cubes`: C_i = {x_i = 1, x_j = y_j = 0 for j < i}, one per
  possible smallest node i (i = n-1 would leave S2 empty). Geometrically
  unbalanced: C_i holds about 3^-i of the space (the issue measured the
  first of 36 cubes at 10.0 of 13.2 s).
* :func:`prefix_cubes` (k): every state of nodes 0..k-1 whose first
  non-empty state is "in S1", plus C_i for i >= k (nodes 0..k-1 all
  outside). With the rotation break of a circulant (x_0 = 1) only the states
  with node 0 in S1 remain.
* :func:`split` (cube, node): three cubes, the node in S1, in S2, in
  neither; they partition the cube. A cube that runs longer than its time
  slice is split on its first free node (the model's node order: highest
  in-degree first) and the parts are queued first (depth-first), each with
  twice the slice: the heavy cubes get split further, the light ones never.
  (A look-ahead choice of the split node, scored by propagation, was
  measured against this order and dropped: reports/cubes.md.)
* Which cubes get a slice (:data:`SLICES`): splitting costs work. A cube cut
  off at its slice is solved again as three parts, and on a hard proof the
  parts together took far longer than the whole (reports/cubes.md: one
  worker slicing every cube ended unknown at 300 s where one process
  solving the same cubes whole took 120 s). A split only pays when a
  worker would otherwise wait, at the end of the queue. So with
  ``"tail"`` (the default) a cube runs whole while the queue still holds
  at least one cube per worker after it, and only the cubes taken after
  that (and their parts) have slices; one worker never slices. With
  ``"every"`` every cube has a slice (the rule before).

tests/test_cubes.py checks by brute force, on every assignment of small n,
that the cubes of each scheme and of a split cover each admissible pair
exactly once.

Running them
------------
:func:`solve_cubes` runs the cubes in this process, one after another on one
solver (learned constraints are consequences of the formula alone, so they
stay valid for the next cube), or, with a :class:`~robustcheck.engines.base.Parallel`
that splits, on the executor of :mod:`robustcheck.executor`: local worker
processes or a Dask cluster (``--workers N``, ``--dask ADDRESS``). Each
worker builds the model once per question and keeps it for every cube it
gets (:func:`run_cube` caches it per thread). The first counterexample
stops the search: cubes not started are cancelled; local workers still
running one are killed. A Dask cluster's workers belong to whoever started
them, so they are not killed: each Dask task is given the name of a Dask
``Event`` (:func:`task_deadline`), which its solver asks between its
chunks of at most a second (``solvers.PB_CHUNK``), every
:data:`STOP_POLL_S` at most, and the driver sets it and returns the answer
without waiting (the scheduler keeps the set event, a name and a flag, as
long as it runs). A worker that cannot reach the scheduler runs on to its
limit (the time left, or its slice).

Resuming
--------
Within :func:`resuming` (``measure`` runs its ladders inside it), a split
proof that stops at its limit keeps its *open cubes*: those waiting, those
still running, and the parts of the cubes it split. Asking the same
question again (the same arcs, level, options and prefix) starts from them
instead of the prefix cubes, so the cubes it refuted are not solved again.
This is sound because the cubes refuted and the open cubes together always
cover the question's whole space: a cube leaves the queue only refuted,
split into parts that cover it, or still open. It matters when ``measure``
cuts its first proof at the top level and asks the same level again at the
end of its climb (robustcheck/api/ladders.py, *Schedule*). Outside the block,
and for cubes a caller passes in, nothing is kept.

On local worker processes the proof keeps its workers too: at the limit
they are stopped (SIGSTOP) rather than killed, with their cubes where they
were, and the same question asked again continues them (SIGCONT), so a cube
that had run for minutes is not started again from nothing (a worker's
solver, which keeps what it learnt, is the cube's whole state). For this,
a whole cube on such workers gets no time limit of its own: the driver
stops it, by pausing or killing its worker. Stopped workers use no CPU, so
the steps in between (which open their own workers) have the cores; they
still die with this process (SIGKILL ends a stopped process too). At most
:data:`MAX_PAUSED` proofs keep paused workers; past it, and for the same
question asked in this process, on a Dask cluster or with another worker
count, a paused proof is reduced to its open cubes and its workers are
killed, as are those still paused when the block ends.
"""

from __future__ import annotations

import itertools
import math
import os
import threading
import time
import uuid
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, wait
from contextlib import ExitStack, contextmanager
from contextvars import ContextVar
from dataclasses import dataclass
from typing import Any

from ..graph import Digraph
from .base import Deadline, Parallel, Search
from .pb_model import DEFAULTS, Options, PairModel, RSModel

__all__ = ["Cube", "Question", "first_node_cubes", "prefix_cubes", "split", "next_free", "initial_cubes",
           "solve_cubes", "run_cube", "task_deadline", "resuming", "SLICE_S", "SLICES", "SLICE_CHOICES",
           "STOP_POLL_S", "MAX_PAUSED"]

Cube = tuple[tuple[str, int], ...]

#: At most this many cut proofs keep their worker processes paused at once (module docstring,
#: *Resuming*); past it, the one paused longest keeps only its open cubes.
MAX_PAUSED = 2


class _Paused:
    """A split proof cut at its limit on local worker processes, kept with its workers stopped (SIGSTOP):
    asked again, its running cubes continue where they were (module docstring, *Resuming*)."""

    def __init__(self, executor: Any, closer: ExitStack, workers: int | None, capacity: int,
                 running: dict[Future, Cube], queue: deque, cut: list[Cube], slices: dict[Cube, float],
                 paused_s: dict[Future, float]) -> None:
        self.executor, self.closer, self.workers, self.capacity = executor, closer, workers, capacity
        self.running, self.queue, self.cut, self.slices, self.paused_s = running, queue, cut, slices, paused_s
        self.pid = os.getpid()
        self.since = time.perf_counter()
        self.stopped = [future for future in running if not future.done()]  # those the pause held up

    def cubes(self) -> list[Cube]:
        """The proof's open cubes: together with those it refuted, they cover its whole space."""
        return [*self.cut, *self.running.values(), *self.queue]

    def fits(self, parallel: Parallel | None) -> bool:
        """Whether a proof asked with ``parallel`` may continue on these workers (they are this process's)."""
        return (parallel is not None and parallel.splits and parallel.dask is None
                and parallel.workers == self.workers and os.getpid() == self.pid)

    def go_on(self) -> bool:
        """Continue the workers; False when one of them has ended (the pool cannot finish its cubes)."""
        for future in self.stopped:
            self.paused_s[future] = self.paused_s.get(future, 0.0) + time.perf_counter() - self.since
        return bool(self.executor.resume_workers())

    def close(self) -> None:
        """Kill the workers and reap them (in a forked child, which does not own them, do nothing)."""
        if os.getpid() != self.pid:
            return
        try:
            self.executor.stop_workers()
        finally:
            self.closer.close()


#: While :func:`resuming` is active: the open cubes of each split proof that stopped at its limit, or the
#: proof itself with its workers paused, by question (module docstring, *Resuming*).
_OPEN: ContextVar[dict[tuple[Any, ...], list[Cube] | _Paused] | None] = ContextVar("robustcheck_open_cubes",
                                                                                     default=None)


@contextmanager
def resuming() -> Iterator[None]:
    """Within this block, a split proof cut at its limit keeps its open cubes (and, on local worker
    processes, its paused workers), and the same question asked again goes on from them (module
    docstring, *Resuming*). Paused workers still kept at the end are killed."""
    kept: dict[tuple[Any, ...], list[Cube] | _Paused] = {}
    token = _OPEN.set(kept)
    try:
        yield
    finally:
        _OPEN.reset(token)
        with ExitStack() as closing:
            for entry in kept.values():
                if isinstance(entry, _Paused):
                    closing.callback(entry.close)


def _keep(kept: dict[tuple[Any, ...], list[Cube] | _Paused], key: tuple[Any, ...], entry: list[Cube] | _Paused) -> None:
    """Keep a cut proof's open cubes or paused proof; past :data:`MAX_PAUSED` paused proofs, the one paused
    longest is reduced to its open cubes and its workers are killed."""
    kept[key] = entry
    paused = [k for k, v in kept.items() if isinstance(v, _Paused)]
    for old in paused[:max(0, len(paused) - MAX_PAUSED)]:
        entry = kept[old]
        assert isinstance(entry, _Paused)
        kept[old] = entry.cubes()
        entry.close()

#: Seconds a cube may run on a worker before it is split (doubling at each split).
SLICE_S = 2.0
#: Seconds to wait for a Dask scheduler to answer (less when the deadline is nearer).
CONNECT_S = 10.0
#: How often (seconds) at most a cube on a Dask worker asks whether the search has ended.
STOP_POLL_S = 0.25
#: Which cubes run with a time slice (:data:`SLICE_CHOICES`; module docstring).
SLICES = "tail"
SLICE_CHOICES = ("tail", "every")


@dataclass(frozen=True)
class Question:
    """``Question("r", t)``: a pair in which neither set is (t+1)-reachable?
    ``Question("rs", r, m)``: a pair failing (a) and (b) with |X_S1^r| + |X_S2^r| <= m?"""

    kind: str
    level: int
    bound: int | None = None

    def model(self, D: Digraph, opts: Options) -> PairModel | RSModel:
        if self.kind == "r":
            return PairModel(D, self.level, opts)
        if self.kind == "rs" and self.bound is not None:
            model = RSModel(D, self.level, opts)
            model.bound(self.bound)
            return model
        raise ValueError(f"unknown question {self!r}")


# -- the partition ------------------------------------------------------------------------------

def _outside(j: int) -> list[tuple[str, int]]:
    return [(f"x{j}", 0), (f"y{j}", 0)]


def first_node_cubes(n: int, rotation_fixed: bool = False) -> list[Cube]:
    """C_i for every possible smallest node i of S1 ∪ S2 (only C_0 when x_0 = 1 is fixed)."""
    if rotation_fixed:
        return [(("x0", 1),)]
    return [tuple([(f"x{i}", 1)] + [lit for j in range(i) for lit in _outside(j)]) for i in range(n - 1)]


def prefix_cubes(n: int, k: int, rotation_fixed: bool = False) -> list[Cube]:
    """Every state of nodes 0..k-1 whose first non-empty state is "in S1", then C_i for i >= k."""
    k = min(max(k, 1) if rotation_fixed else k, n)  # with x_0 = 1 fixed, node 0's state is part of every cube
    state_literals = {1: lambda j: [(f"x{j}", 1)], 2: lambda j: [(f"y{j}", 1)], 0: _outside}
    out: list[Cube] = []
    for states in itertools.product((1, 2, 0), repeat=k):
        nonempty = [a for a in states if a]
        if not nonempty or nonempty[0] != 1 or (rotation_fixed and states[0] != 1):
            continue
        out.append(tuple(lit for j, a in enumerate(states) for lit in state_literals[a](j)))
    if not rotation_fixed:
        out += [tuple([(f"x{i}", 1)] + [lit for j in range(i) for lit in _outside(j)]) for i in range(k, n - 1)]
    return out


def _fixed(cube: Cube) -> set[int]:
    return {int(name[1:]) for name, _ in cube}


def next_free(cube: Cube, n: int) -> int | None:
    """The first node (in model order) whose state the cube does not fix, or None."""
    fixed = _fixed(cube)
    return next((k for k in range(n) if k not in fixed), None)


def split(cube: Cube, node: int) -> list[Cube]:
    """The cube with ``node`` in S1, in S2, and in neither: a partition of the cube."""
    return [cube + ((f"x{node}", 1),), cube + ((f"y{node}", 1),), cube + tuple(_outside(node))]


def initial_cubes(model: PairModel | RSModel, prefix: int = 3) -> list[Cube]:
    """The prefix cubes of a model (it must carry the "first" symmetry break)."""
    if model.opts.sym != "first":
        raise ValueError("the cubes partition the space only under the 'first' symmetry break")
    return prefix_cubes(model.D.n, prefix, rotation_fixed=model.circulant is not None)


# -- one worker ------------------------------------------------------------------------------------

_LOCAL = threading.local()


def _cached_model(D: Digraph, question: Question, opts: Options) -> PairModel | RSModel:
    # Every task gets its own unpickled copy of D, and a Digraph compares by identity: the key is
    # its arcs (compared in O(m), far less than a cube's solve), so equal copies share the model.
    key = (D.directed, D.in_neighbors, question, opts)
    cached = getattr(_LOCAL, "cached", None)
    if cached is None or cached[0] != key:
        _LOCAL.cached = cached = (key, question.model(D, opts))
    return cached[1]


class _StoppableDeadline(Deadline):
    """A cube's time limit on a Dask worker, which also ends once the driver sets the Dask ``Event``
    named ``stop`` (asked at most every :data:`STOP_POLL_S`; an unreachable scheduler leaves the limit)."""

    def __init__(self, seconds: float | None, stop: str) -> None:
        super().__init__(seconds)
        from distributed import Event

        self._event = Event(stop)
        self._asked = -math.inf
        self._stopped = False

    def _stop_seen(self) -> bool:
        now = time.monotonic()
        if not self._stopped and now - self._asked >= STOP_POLL_S:
            self._asked = now
            try:
                self._stopped = bool(self._event.is_set())
            except Exception:  # the scheduler is unreachable: the cube keeps its own limit
                pass
        return self._stopped

    def remaining(self) -> float | None:
        return 0.0 if self._stop_seen() else super().remaining()

    def expired(self) -> bool:
        return self._stop_seen() or super().expired()


def task_deadline(limit: float | None, stop: str | None = None) -> Deadline:
    """The deadline a cube task solves under: ``limit`` seconds, and on a Dask worker (``stop``: the
    name of the search's Dask ``Event``) also until the driver sets that event (module docstring)."""
    return Deadline(limit) if stop is None else _StoppableDeadline(limit, stop)


def run_cube(D: Digraph, question: Question, opts: Options, cube: Cube, limit: float | None,
             stop: str | None = None) -> dict[str, Any]:
    """Solve one cube within ``limit`` seconds (a task for :mod:`robustcheck.executor`); ``stop``:
    see :func:`task_deadline`.

    Returns ``{"status", "pair", "seconds", "worker", "calls"}``; the model
    is built once per question in each worker thread and reused for its next
    cubes (``calls``: the cubes its solver has been given, this one included,
    so 1 means the model was built for this cube).
    """
    model = _cached_model(D, question, opts)
    started = time.perf_counter()
    status, pair = model.solve(task_deadline(limit, stop), cube)
    return {"status": status, "pair": pair, "seconds": time.perf_counter() - started,
            "worker": f"{os.getpid()}:{threading.get_ident()}", "calls": model.calls}


# -- the driver -----------------------------------------------------------------------------------

def _answer(status: str, pair: Any, stats: dict[str, Any]) -> Search:
    witness = {"S1": frozenset(pair[0]), "S2": frozenset(pair[1])} if pair else None
    return Search(status, witness, {"cubes": stats})  # type: ignore[arg-type]


def solve_cubes(D: Digraph, question: Question, deadline: Deadline, *, opts: Options = DEFAULTS,
                parallel: Parallel | None = None, model: PairModel | RSModel | None = None,
                cubes: Sequence[Cube] | None = None, slice_s: float = SLICE_S, prefix: int = 3,
                task: Callable[..., dict[str, Any]] | None = None) -> Search:
    """Answer ``question`` cube by cube (module docstring).

    ``model``: an existing model of the question to reuse (in-process only).
    ``cubes``: the starting cubes (default: the prefix cubes of length ``prefix``).
    ``task``: what a worker runs per cube (default :func:`run_cube`, whose
    arguments it takes: on a Dask cluster also ``stop``; tests substitute
    one that makes chosen cubes time out).
    """
    kept = _OPEN.get() if cubes is None else None
    key = (D.directed, D.in_neighbors, question, opts, prefix)
    found = kept.pop(key, None) if kept is not None else None
    paused: _Paused | None = None
    resumed: list[Cube] | None = None
    if isinstance(found, _Paused):
        if found.fits(parallel) and found.go_on():
            paused = found
        else:  # asked in this process, elsewhere, or a worker has ended: the open cubes start again
            found.close()
        resumed = found.cubes()
    else:
        resumed = found
    if model is None:
        model = question.model(D, opts)
    queue = deque(cubes if cubes is not None else resumed if resumed is not None else initial_cubes(model, prefix))
    n = model.D.n
    stats: dict[str, Any] = {"initial": len(queue), "done": 0, "splits": 0, "largest_s": 0.0, "workers": 1}
    if resumed is not None:
        stats["resumed"] = True
    started = time.perf_counter()
    open_cubes: list[Cube] | _Paused = []
    if parallel is None or not parallel.splits:
        status, pair = "none", None
        while queue:
            cube = queue.popleft()
            t0 = time.perf_counter()
            status, pair = model.solve(deadline, cube)
            stats["largest_s"] = max(stats["largest_s"], round(time.perf_counter() - t0, 3))
            if status != "none":
                open_cubes = [cube, *queue]
                break
            stats["done"] += 1
        stats["seconds"] = round(time.perf_counter() - started, 3)
    else:
        status, pair, open_cubes = _solve_on_executor(D, question, deadline, opts, parallel, queue, n, slice_s,
                                                      stats, started, task or run_cube, paused, kept is not None)
    if status == "limit" and kept is not None and open_cubes:  # a limit always leaves a cube open
        _keep(kept, key, open_cubes)
    return _answer(status, pair, stats)


def _solve_on_executor(D: Digraph, question: Question, deadline: Deadline, opts: Options, parallel: Parallel,
                       queue: deque, n: int, slice_s: float, stats: dict[str, Any], started: float,
                       task: Callable[..., dict[str, Any]], paused: _Paused | None = None,
                       may_pause: bool = False) -> tuple[str, Any, list[Cube] | _Paused]:
    """The cubes of ``queue`` on the executor, or those of the ``paused`` proof on its workers: (status,
    pair, the cubes still open at a limit, or with ``may_pause`` on local workers, the proof paused)."""
    from ..executor import default_workers, open_executor, worker_count

    if SLICES not in SLICE_CHOICES:
        raise ValueError(f"unknown slice rule {SLICES!r}: use one of {', '.join(SLICE_CHOICES)}")
    # a Dask task also gets the name of the event that ends its cube once the search has ended
    stop = () if parallel.dask is None else (f"robustcheck-cubes-{uuid.uuid4().hex}",)
    per_worker: dict[str, float] = {}
    status, pair = "none", None
    kept: _Paused | None = None
    with ExitStack() as stack:
        if paused is not None:  # its workers go on with the cubes they had; the others are queued again
            executor, capacity = paused.executor, paused.capacity
            stack.enter_context(paused.closer)
            running, slices, paused_s = paused.running, paused.slices, paused.paused_s
            queue = deque([*paused.cut, *paused.queue])
            cut: list[Cube] = []
            stats["continued"] = len(running)
        else:
            remaining = deadline.remaining()
            # every Dask call waits at most the time left (and the connection at most CONNECT_S)
            connect_s = CONNECT_S if remaining is None else min(CONNECT_S, remaining)
            executor = stack.enter_context(open_executor(parallel.workers, parallel.dask,
                                                         connect_timeout=connect_s))
            if parallel.dask is None:
                capacity = worker_count(parallel.workers)  # at most the cores there are
            else:
                capacity = _dask_threads(executor, default_workers(), connect_s)
            running = {}
            cut = []  # cubes that came back at their limit once the search's own had passed
            slices = dict.fromkeys(queue, slice_s)
            paused_s = {}  # seconds each running cube spent paused
        stats["workers"] = capacity
        # local workers that a limit pauses rather than kills: their whole cubes need no limit of their own
        pausable = may_pause and hasattr(executor, "pause_workers")
        try:
            while queue or running:
                while queue and len(running) < capacity and not deadline.expired():
                    cube = queue.popleft()
                    remaining = deadline.remaining()
                    # a cube fixing every node cannot be split, and under the "tail" rule a cube runs whole
                    # while every worker still has a cube waiting after it: these get the time left (none on
                    # workers that the limit pauses)
                    whole = SLICES == "tail" and (capacity == 1 or len(queue) >= capacity)
                    if next_free(cube, n) is None or whole:
                        limit = None if pausable else remaining
                    else:
                        limit = slices[cube] if remaining is None else min(slices[cube], remaining)
                    running[executor.submit(task, D, question, opts, cube, limit, *stop)] = cube
                if not running:
                    status = "limit"
                    break
                finished, _ = wait(list(running), timeout=deadline.remaining(), return_when=FIRST_COMPLETED)
                if not finished:
                    status = "limit"
                    break
                for future in finished:
                    cube = running.pop(future)
                    result = future.result()
                    seconds = max(0.0, result["seconds"] - paused_s.pop(future, 0.0))
                    per_worker[result["worker"]] = per_worker.get(result["worker"], 0.0) + seconds
                    stats["models"] = stats.get("models", 0) + (result.get("calls") == 1)
                    stats["largest_s"] = max(stats["largest_s"], round(seconds, 3))
                    if result["status"] == "violation":
                        status, pair = "violation", result["pair"]
                    elif result["status"] == "none":
                        stats["done"] += 1
                    elif deadline.expired():
                        status = "limit"
                        cut.append(cube)
                    else:  # a heavy cube: split it, the parts first, each with twice the slice
                        node = next_free(cube, n)
                        assert node is not None  # a cube fixing every node ran without a slice
                        parts = split(cube, node)
                        for part in parts:
                            slices[part] = 2 * slices[cube]
                        queue.extendleft(reversed(parts))
                        stats["splits"] += 1
                if status != "none":
                    break
            if (status == "limit" and pausable and any(not future.done() for future in running)
                    and executor.pause_workers()):
                kept = _Paused(executor, stack.pop_all(), parallel.workers, capacity, running, queue, cut, slices,
                               paused_s)
        finally:
            if kept is None:
                for future in running:
                    future.cancel()
                # a cube still running once the answer is known (a whole cube may run long) is abandoned:
                # local workers are killed rather than awaited; a Dask cluster's are told to stop (a Dask
                # task cancelled here goes on running in its worker thread, so each is told)
                if running and stop:
                    _stop_dask_cubes(executor, stop[0])
                elif any(not future.done() for future in running) and hasattr(executor, "stop_workers"):
                    executor.stop_workers()
    stats["seconds"] = round(time.perf_counter() - started, 3)
    stats["busy_s"] = round(sum(per_worker.values()), 3)
    if kept is not None:
        stats["paused"] = len(running)
        return status, pair, kept
    return status, pair, [*cut, *running.values(), *queue]


def _stop_dask_cubes(executor: Any, stop: str) -> None:
    """Set the search's stop event, which every cube still running on the cluster asks after."""
    from distributed import Event

    try:
        Event(stop, client=executor._client).set()
    except Exception:  # the scheduler went away: there is nothing left to stop
        pass


def _dask_threads(executor: Any, fallback: int, timeout: float) -> int:
    """How many tasks a Dask cluster runs at once (its total threads), asked within ``timeout`` seconds."""
    client = getattr(executor, "_client", None)
    try:
        return max(1, sum(client.nthreads(callback_timeout=max(0.01, timeout)).values()))  # type: ignore[union-attr]
    except Exception:
        return fallback
