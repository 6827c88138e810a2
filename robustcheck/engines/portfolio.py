"""The ``portfolio`` engine, which ``--engine auto`` uses for pair properties above the exhaustive range.

Every question (is D r-robust? (r,s)-robust?) is first *probed* in this
process for :data:`PROBE_S` seconds by the engine that is usually fastest for
it: the pb engine (Exact) for r-robustness, the SAT engine (CaDiCaL) for
(r,s)-robustness (reports/pb.md: Exact was the fastest in-process engine on
every small r-robust question measured, CaDiCaL the better one for (r,s)).
Most questions end there, at no overhead. An (r,s) question (s >= 2) still
open after the probe goes on with SAT, not pb (:data:`RS_SAT_ONLY`): in
reports/rs_encoding.md (issue 22) pb never won a raced (r,s) question and
the race's second process slowed SAT on the shared two cores. SAT goes on
in this process until :data:`RS_SEARCH_AFTER_S`; a question still open then
is raced against the local search of
:func:`robustcheck.engines.heuristics.rs_witness` (:data:`RS_SEARCH`), which
can only find a counterexample (round 7 of that report), except on
circulants; where no race is possible SAT goes on alone in this process.
An r-robustness question still open after the probe on a graph whose final
proof pb splits into cubes (``pb_model.uses_cubes``: dense, n >= 30, not a circulant) goes to pb's cubes on
local worker processes, one per core (:data:`SPLIT_DENSE`; in reports/cubes.md, round 4, the second
core proved 1.3-1.7 times more as a cube worker than as SAT's racer). Any other question still open
after the probe is *raced*: the racers of :data:`RACERS` run in separate processes
(``multiprocessing`` with the fork start method, so the child inherits the
loaded modules and even the probe's solver, which it continues where the
probe stopped), at most as many as this process may use cores. The first
proof or counterexample wins; the others get SIGTERM, then SIGKILL after
:data:`GRACE_S`, and are joined, so no process is left behind. A racer
also dies (SIGKILL) when this process dies, even by SIGKILL
(:func:`robustcheck.executor.die_with_parent`), and the race makes no
temporary files or folders, so a killed run leaves none behind.

Racers
------
``pb`` and ``sat``, and ``search`` (the local search, for (r,s) questions
only; its counterexample is re-checked like every other); ``ilp:highs``
(the published MILP) is not raced by default: it was never the fastest on any benchmark question (reports/pb.md,
reports/benchmarks.md), a third racer on two cores slows the winner two to
three times, and HiGHS's global thread pool does not survive a fork. A
racer answers as its engine would in-process; the answer (the verdict) does
not depend on who wins, because each is a proof, and every certificate is
re-checked by :mod:`robustcheck.api` as from any engine. The results name
the winner (``engine``: ``portfolio(pb)``) and ``stats`` the racers.

When the race is not possible (one core, or this process is a daemon, such
as a Dask or multiprocessing pool worker, which may not start processes)
the probe's engine simply continues in this process. Without Exact
installed the portfolio is the SAT engine.

Questions with a linear-time answer (1-robustness, r above ⌈n/2⌉, an
in-degree below r) are answered by :mod:`robustcheck.engines.linear` before
any model is built, so they never reach a solver, however large the graph.

Optimisation
------------
r(D): the best of the cheap pairs (a least in-degree node against the rest,
a bisection) or, for dense graphs that are not circulants with n >=
:data:`SEARCH_MIN_NODES`, the local search of
:func:`robustcheck.engines.heuristics.r_pairs` (at most :data:`SEARCH_S`
seconds; on the dense benchmark graphs it matched or beat the cheap pairs
by 1 to 5) after one question at the cheap pairs' value within
:data:`PROBE_S` (where that value is r(D) this proof ends the search before
it starts), then a descent: each level is one question as above, a
counterexample's own value is the next level, and the first proof ends it.
The lower bound comes from that proof and the upper bound from a
certificate, whichever engine gave them.

s*(r): a descent over |X_S1^r| + |X_S2^r|, one question per bound, each
asked of a new SAT formula (:data:`REUSE_RS_FORMULA` asks them all of one,
keeping what the solver learned, since the bound is an assumption; measured
no clear gain, so off); the last
bound, 0, is the r-robustness question (docs/definitions.md, *(r,s) versus
r*, 3), asked as such. ``lower=1`` (for callers that proved r-robustness)
skips it.

``parallel`` (``--workers N``, ``--dask ADDRESS``) splits each question's
proof into the cubes of :mod:`robustcheck.engines.cubes` on that many
workers instead of racing (it needs the pb engine).
"""

from __future__ import annotations

import math
import multiprocessing
import os
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from multiprocessing.connection import wait
from typing import Any

from ..errors import EngineUnavailable, InternalError
from ..executor import default_workers, interrupts_blocked, start_child
from ..graph import Digraph
from ..pairs import known, r_value, rs_value
from ..properties import RRobust, RSRobust
from ..theorems import recognise_circulant
from . import define_engine, heuristics, linear
from .base import Deadline, Extremum, Parallel, Search, Status
from .sat import pairs as sat_pairs

__all__ = ["ENGINE", "RACERS", "PROBE_S", "GRACE_S", "SEARCH_S", "worth_searching", "searches_rs", "race", "Racer", "can_race",
           "pb_available", "decide_r_robust", "decide_rs_robust", "robustness", "s_star", "preload"]

ENGINE = define_engine("portfolio", "probes, then races the exact engines (pb when installed, sat) in separate "
                                    "processes; what auto uses for pair properties on larger graphs",
                       requires=("pysat",))

#: The engines raced, in order of preference.
RACERS = ("pb", "sat")
#: Seconds a question is probed in-process before it is raced.
PROBE_S = 0.25
#: (r,s) questions whose bound, (s-1)/n, lies in [low, high) are not raced: after the probe the SAT
#: engine goes on alone in this process (None: every open (r,s) question is raced). Every bound, as
#: measured in reports/rs_encoding.md (issue 22).
RS_SAT_ONLY: tuple[float, float] | None = (0.0, math.inf)
#: Whether an (r,s) question that goes on with SAT alone (RS_SAT_ONLY) races SAT against the local search
#: of heuristics.rs_witness on the second core, which can only find a counterexample (reports/rs_encoding.md,
#: round 7: it found the counterexamples of dense G(n, 0.5) at small bounds that SAT and pb's cubes missed).
RS_SEARCH = True
#: ... once SAT has had this many seconds on it in this process (the probe's included): a race's fork and
#: stop cost about a tenth of a second, more than short questions take (round 7).
RS_SEARCH_AFTER_S = 2.0
#: Whether the s*(r) descent asks every bound of one SAT formula (learned clauses kept) instead of
#: building one per bound. Off: no clear gain in reports/rs_encoding.md (round 3, s* runs).
REUSE_RS_FORMULA = False
#: Seconds a losing racer gets to end after SIGTERM before SIGKILL.
GRACE_S = 0.2
#: Whether an r-robustness question still open after the probe, on a graph whose final proof pb
#: splits into cubes (pb_model.uses_cubes: dense, not a circulant), goes to pb's cubes on every core
#: (local worker processes) instead of racing pb against SAT. Measured in reports/cubes.md (round 4):
#: SAT never won such a race there, and the second core proves more as a cube worker.
SPLIT_DENSE = True
#: The local search for r(D) runs on dense graphs (arc density >= this) that are not circulants...
SEARCH_DENSITY = 0.4
#: ... with at least this many nodes, for at most this many seconds.
SEARCH_MIN_NODES = 40
SEARCH_S = 0.5

Pair = tuple[frozenset[int], frozenset[int]]


def pb_available() -> bool:
    """Whether the pb engine (the optional ``exact`` package) can run."""
    from . import get_engine

    try:
        get_engine("pb")
    except EngineUnavailable:
        return False
    return True


def preload() -> None:
    """Import the racers' modules and solver packages, so forked children start warm."""
    import pysat.card
    import pysat.solvers  # noqa: F401

    if pb_available():
        import exact  # noqa: F401

        from . import cubes, pb  # noqa: F401


# -- the race ------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Racer:
    """A named racer: ``run(deadline)`` answers the question in the child process.

    ``proves``: whether it can prove the question (``none``). A race ends once no such racer is left
    running: the others (the local search) only look for a counterexample, and would otherwise run on
    alone, without a deadline forever.
    """

    name: str
    run: Callable[[Deadline], Search]
    proves: bool = True


def can_race() -> bool:
    """Whether this process may start racers: fork exists, it is no daemon, and it has two cores."""
    if "fork" not in multiprocessing.get_all_start_methods():
        return False
    return not multiprocessing.current_process().daemon and default_workers() >= 2


def _child(conn: Any, racer: Racer, deadline: Deadline, parent: int) -> None:
    """The racer's process: die with the parent, answer, send one message, exit (multiprocessing then
    calls os._exit). SIGINT was blocked across the fork; it is ignored before it is unblocked."""
    start_child(parent)
    began, cpu = time.perf_counter(), time.process_time()
    try:
        search = racer.run(deadline)
        message: dict[str, Any] = {"status": search.status, "witness": search.witness, "stats": dict(search.stats)}
    except Exception as error:  # an engine failure is a non-answer here; the parent reports it
        message = {"status": "error", "error": f"{type(error).__name__}: {error}"}
    message["run_s"] = round(time.perf_counter() - began, 4)
    message["cpu_s"] = round(time.process_time() - cpu, 4)
    try:
        conn.send(message)
    finally:
        conn.close()


def _stop(processes: Sequence[Any], grace_s: float) -> None:
    processes = [process for process in processes if process.pid is not None]  # the ones started
    for process in processes:
        if process.is_alive():
            process.terminate()
    for process in processes:
        process.join(grace_s)
        if process.is_alive():
            process.kill()
            process.join()


def race(racers: Sequence[Racer], deadline: Deadline, grace_s: float = GRACE_S) -> tuple[Search, dict[str, Any]]:
    """Run the racers in parallel processes; the first conclusive answer wins.

    Returns (the winning Search, or ``limit`` when the deadline passed
    first, and ``info``: ``winner`` and per racer its status, seconds and CPU
    seconds). Every child is stopped and joined before this returns, also on
    an exception or Ctrl-C; a child dies with this process if it is killed
    (:func:`robustcheck.executor.die_with_parent`), and never prints a
    KeyboardInterrupt (it ignores SIGINT from its first instruction on). The
    race makes no files or folders (the racers, pb and sat, need none), so a
    killed run leaves none behind, and a race needs no writable temporary
    folder.

    The race also ends, with ``limit``, when every racer that can prove the question
    (:attr:`Racer.proves`) has answered ``limit`` or failed.

    Raises
    ------
    InternalError
        When every racer failed with an exception, or every racer that can prove the question did.
    """
    context = multiprocessing.get_context("fork")
    started = time.perf_counter()
    info: dict[str, Any] = {"winner": None, "racers": {}}
    readers: dict[Any, tuple[Racer, Any]] = {}
    result = Search("limit")
    try:
        for racer in racers:
            reader, writer = context.Pipe(duplex=False)
            process = context.Process(target=_child, args=(writer, racer, deadline, os.getpid()),
                                      name=f"robustcheck-{racer.name}", daemon=True)
            readers[reader] = (racer, process)  # before start: a Ctrl-C delivered as the block ends still stops it
            try:
                with interrupts_blocked():
                    process.start()
            finally:
                writer.close()
        pending = dict(readers)
        readers_of = {id(reader): reader for reader in readers}  # wait() returns them untyped
        errors: dict[str, str] = {}  # racer name -> its failure
        while pending and info["winner"] is None:
            remaining = deadline.remaining()
            ready = wait(list(pending), timeout=None if remaining is None else remaining + 0.05)
            if not ready:
                break  # the deadline passed
            for done in ready:
                racer, process = pending.pop(done)
                try:
                    message: dict[str, Any] = readers_of[id(done)].recv()
                except (EOFError, OSError):
                    message = {"status": "error", "error": f"the process died (exit code {process.exitcode})"}
                message["wall_s"] = round(time.perf_counter() - started, 4)
                info["racers"][racer.name] = {k: v for k, v in message.items() if k not in ("witness", "stats")}
                if message["status"] == "error":
                    errors[racer.name] = message["error"]
                elif message["status"] in ("violation", "none") and info["winner"] is None:
                    info["winner"] = racer.name
                    result = Search(message["status"], message.get("witness"), message.get("stats", {}))
            if info["winner"] is None and not any(racer.proves for racer, _ in pending.values()):
                break  # only counterexample searches are left, which the provers' end does not wait for
        provers = {racer.name for racer in racers if racer.proves}
        if info["winner"] is None and (len(errors) == len(racers) or (provers and provers <= set(errors))):
            raise InternalError(("every racer failed: " if len(errors) == len(racers) else
                                 "every racer that can prove the question failed: ")
                                + "; ".join(f"{name}: {error}" for name, error in errors.items()))
    finally:
        stopping = time.perf_counter()
        _stop([process for _, process in readers.values()], grace_s)
        for reader in readers:
            reader.close()
        info["stop_s"] = round(time.perf_counter() - stopping, 4)
        info["wall_s"] = round(time.perf_counter() - started, 4)
    for name, entry in info["racers"].items():
        entry["won"] = name == info["winner"]
    return result, info


def _answer(search: Search, winner: str, extra: dict[str, Any]) -> Search:
    return Search(search.status, search.witness, {**dict(search.stats), **extra, "winner": winner},
                  engine=f"portfolio({winner})")


def _run(racers: list[Racer], deadline: Deadline, extra: dict[str, Any]) -> Search:
    """Race the racers, or, where racing is not possible, run the first in this process."""
    if len(racers) == 1 or not can_race():
        began = time.perf_counter()
        search = racers[0].run(deadline)
        return _answer(search, racers[0].name, {**extra, "raced": False,
                                                "run_s": round(time.perf_counter() - began, 4)})
    search, info = race(racers, deadline)
    winner = info["winner"] or "none"
    return Search(search.status, search.witness,
                  {**dict(search.stats), **extra, "raced": True, "winner": winner, "racers": info["racers"],
                   "race_s": info["wall_s"]}, engine=f"portfolio({winner})" if info["winner"] else "portfolio")


def _probe_deadline(deadline: Deadline) -> Deadline:
    remaining = deadline.remaining()
    return Deadline(PROBE_S if remaining is None else min(PROBE_S, remaining))


# -- decisions -------------------------------------------------------------------------------------

def _decide_level(D: Digraph, t: int, deadline: Deadline, parallel: Parallel | None) -> Search:
    """A pair in which neither set is (t+1)-reachable (a counterexample to (t+1)-robustness)?"""
    if D.n < 2 or t < 0:
        return Search("none", stats={"solver_calls": 0}, engine="portfolio")
    quick = linear.decide_pairs(D, t + 1)
    if quick is not None:  # a linear-time answer: no solver, no model (engines/linear.py)
        return _answer(quick, "linear", {"solver_calls": 0})
    prop = RRobust(r=t + 1)
    if not pb_available():
        if parallel is not None and parallel.splits:
            raise EngineUnavailable("splitting the proof into cubes (workers, dask) needs the pb engine: "
                                    "pip install 'robustcheck-verifier[pb]'")
        return _answer(sat_pairs.decide_r_robust(D, prop, deadline), "sat", {})
    from . import pb

    if parallel is not None and parallel.splits:
        return _answer(pb.decide_level(D, t, deadline, parallel=parallel), "pb", {"split": True})
    began = time.perf_counter()
    model = pb.PairModel(D, t)
    status, pair = model.solve(_probe_deadline(deadline))
    probe = {"probe": "pb", "probe_s": round(time.perf_counter() - began, 4)}
    if status != "limit" or deadline.expired():
        witness = {"S1": pair[0], "S2": pair[1]} if pair else None
        return _answer(Search(status, witness, model.stats()), "pb", probe)
    if SPLIT_DENSE and pb.uses_cubes(D) and can_race():
        split = Parallel(workers=default_workers())
        return _answer(pb.finish_level(D, model, deadline, parallel=split), "pb", {**probe, "split": True, "raced": False})
    racers = [Racer("pb", lambda dl: pb.finish_level(D, model, dl)),
              Racer("sat", lambda dl: sat_pairs.decide_r_robust(D, prop, dl))]
    return _run(racers, deadline, probe)


def _decide_rs(D: Digraph, r: int, s: int, deadline: Deadline, parallel: Parallel | None,
               formulas: dict[int, sat_pairs.RSFormula] | None = None) -> Search:
    """A pair failing (a), (b) and (c) of (r,s)-robustness?

    ``formulas``: where the s* descent keeps its SAT formula for r, so each bound is asked of the
    same solver (its learned clauses hold for every bound: the bound is an assumption); the caller
    closes it. Without it the formula is built and closed here."""
    if r == 0 or D.n < 2:
        return Search("none", stats={"solver_calls": 0}, engine="portfolio")
    if s == 1:
        return _decide_level(D, r - 1, deadline, parallel)  # (r,1) is r (docs/definitions.md, *(r,s) versus r*, 1)
    quick = linear.decide_pairs(D, r, s)
    if quick is not None:
        return _answer(quick, "linear", {"solver_calls": 0})
    prop = RSRobust(r=r, s=s)
    if parallel is not None and parallel.splits:
        if not pb_available():
            raise EngineUnavailable("splitting the proof into cubes (workers, dask) needs the pb engine: "
                                    "pip install 'robustcheck-verifier[pb]'")
        from . import pb

        return _answer(pb.decide_rs_robust(D, prop, deadline, parallel=parallel), "pb", {"split": True})
    began = time.perf_counter()
    formula = formulas.get(r) if formulas is not None else None
    if formula is None:
        formula = sat_pairs.RSFormula(D, r)
        if formulas is not None:
            formulas[r] = formula
    try:
        assumptions = formula.at_most(s - 1)
        status, pair = formula.solve(assumptions, _probe_deadline(deadline))
        probe = {"probe": "sat", "probe_s": round(time.perf_counter() - began, 4)}

        def sat_search(status: Status, pair: Any) -> Search:
            return Search(status, {"S1": pair[0], "S2": pair[1]} if pair else None, {"solver": formula.solver_name})

        def continue_sat(dl: Deadline) -> Search:
            return sat_search(*formula.solve(assumptions, dl))

        if status != "limit" or deadline.expired():
            return _answer(sat_search(status, pair), "sat", {**probe, "raced": False})
        if pb_available() and not _sat_only(D.n, s):
            from . import pb

            racers = [Racer("sat", continue_sat), Racer("pb", lambda dl: pb.decide_rs_robust(D, prop, dl))]
            return _run(racers, deadline, probe)
        if searches_rs(D) and can_race():
            # SAT goes on in this process first: most questions end within seconds, where a race's fork and
            # stop would cost more than it could gain. Then SAT alone would leave the second core idle: the
            # local search takes it, and may find a counterexample. The forked SAT continues this solver.
            remaining = deadline.remaining()
            alone = max(0.0, RS_SEARCH_AFTER_S - PROBE_S)
            status, pair = formula.solve(assumptions, Deadline(alone if remaining is None else min(alone, remaining)))
            if status == "limit" and not deadline.expired():
                return _run([Racer("sat", continue_sat),
                             Racer("search", lambda dl: _search_rs(D, r, s, dl), proves=False)], deadline, probe)
            return _answer(sat_search(status, pair), "sat", {**probe, "raced": False})
        return _answer(continue_sat(deadline), "sat", {**probe, "raced": False})
    finally:
        if formulas is None:
            formula.close()


def searches_rs(D: Digraph) -> bool:
    """Whether the local search for (r,s) counterexamples runs on D (:data:`RS_SEARCH`): in the race
    against SAT of an open question here, and in ``measure``'s s* ladder. Not on circulants, whose SAT
    formula has one pair per orbit and where the search found nothing (reports/rs_encoding.md, round 7)."""
    return RS_SEARCH and 2 <= D.n <= heuristics.RS_MAX_NODES and recognise_circulant(D) is None


def _search_rs(D: Digraph, r: int, s: int, deadline: Deadline) -> Search:
    """The local-search racer: a counterexample to (r, s)-robustness, or ``limit`` (it never proves one)."""
    pair, stats = heuristics.rs_witness(D, r, s - 1, deadline)
    if pair is None:
        return Search("limit", stats=stats)
    return Search("violation", {"S1": pair[0], "S2": pair[1]}, stats)


def _sat_only(n: int, s: int) -> bool:
    """Whether the (r, s) question goes on with SAT alone after the probe (:data:`RS_SAT_ONLY`)."""
    if RS_SAT_ONLY is None:
        return False
    low, high = RS_SAT_ONLY
    return low <= (s - 1) / n < high


def decide_r_robust(D: Digraph, prop: RRobust, deadline: Deadline, *, parallel: Parallel | None = None) -> Search:
    return _decide_level(D, prop.r - 1, deadline, parallel)


def decide_rs_robust(D: Digraph, prop: RSRobust, deadline: Deadline, *, parallel: Parallel | None = None) -> Search:
    return _decide_rs(D, prop.r, prop.s, deadline, parallel)


# -- optimisation -----------------------------------------------------------------------------------

def _pair_of(search: Search) -> Pair:
    assert search.witness is not None
    return frozenset(search.witness["S1"]), frozenset(search.witness["S2"])


def _label(levels: list[dict[str, Any]], proved: bool) -> str:
    """portfolio(winner of the proof of the lower bound), else of the last certificate."""
    decisive = [x for x in levels if x["status"] == ("none" if proved else "violation")] or levels
    return f"portfolio({decisive[-1]['winner']})" if decisive and decisive[-1].get("winner") else "portfolio"


def _level_record(bound: int, search: Search, began: float) -> dict[str, Any]:
    return {"level": bound, "status": search.status, "winner": search.stats.get("winner"),
            "raced": search.stats.get("raced", False), "seconds": round(time.perf_counter() - began, 4)}


def robustness(D: Digraph, deadline: Deadline, *, parallel: Parallel | None = None) -> Extremum:
    """r(D): a local search or cheap pairs for the first upper bound, then one question per level."""
    if D.n == 1:
        return Extremum(1, 1, None, {}, engine="portfolio")
    best = min(sat_pairs.cheap_pairs(D), key=lambda p: known(r_value(D, *p)))
    upper, lower = known(r_value(D, *best)), 0
    stats: dict[str, Any] = {"start": upper}
    first: list[dict[str, Any]] = []
    searching = worth_searching(D)
    if searching and not (parallel is not None and parallel.splits):
        # One short decision at the cheap pairs' end before the search: where that end is r(D) it proves
        # it (an undirected G(43, 0.4): 0.05 s, where the search took 0.5 s), elsewhere it lowers the end.
        began = time.perf_counter()
        probe = _decide_level(D, upper - 1, _probe_deadline(deadline), parallel)
        first.append(_level_record(upper - 1, probe, began))
        if probe.status == "none":
            lower = upper
        elif probe.status == "violation":
            best = _pair_of(probe)
            upper = known(r_value(D, *best))
    if lower < upper and searching:
        began = time.perf_counter()
        for found in heuristics.r_pairs(D, Deadline(min(SEARCH_S, deadline.remaining() or SEARCH_S))):
            if known(r_value(D, *found)) < upper:
                best, upper = found, known(r_value(D, *found))
        stats["local_search"] = {"value": upper, "seconds": round(time.perf_counter() - began, 3)}
    lower, upper, last, levels = _descend(lambda bound: _decide_level(D, bound - 1, deadline, parallel),
                                          lambda pair: known(r_value(D, *pair)), deadline, lower, upper)
    best = last or best
    levels = first + levels
    return Extremum(lower, upper, {"S1": best[0], "S2": best[1]}, {**stats, "levels": levels},
                    engine=_label(levels, lower == upper))


def _descend(ask: Callable[[int], Search], value: Callable[[Pair], int], deadline: Deadline, lower: int,
             upper: int) -> tuple[int, int, Pair | None, list[dict[str, Any]]]:
    """The descent both optimizers share: ``ask(upper)`` whether a pair of value below ``upper`` exists;
    a pair's own value is the next bound, a proof (``none``) closes the gap, a limit stops it.
    Returns the bounds, the last pair found (None when none was) and one record per question."""
    best: Pair | None = None
    levels: list[dict[str, Any]] = []
    while lower < upper and not deadline.expired():
        began = time.perf_counter()
        search = ask(upper)
        levels.append(_level_record(upper - 1, search, began))
        if search.status == "limit":
            break
        if search.status == "none":
            lower = upper
        else:
            pair = _pair_of(search)
            found = value(pair)
            if found >= upper:
                raise InternalError("a racer returned a pair above its level")
            best, upper = pair, found
    return lower, upper, best, levels


def s_star(D: Digraph, deadline: Deadline, r: int, *, lower: int = 0, parallel: Parallel | None = None) -> Extremum:
    """s*(r), one question per bound (module docstring); ``lower``: a bound the caller proved
    (s*(r) >= 1 exactly when D is r-robust)."""
    n = D.n
    if r == 0 or n < 2:
        return Extremum(n, n, None, {"solver_calls": 0}, engine="portfolio")
    # A counterexample to (r, bound)-robustness has |X1| + |X2| <= bound - 1; with bound = n that is
    # any pair failing (a) and (b), and with bound = 1 it is a counterexample to r-robustness.
    formulas: dict[int, sat_pairs.RSFormula] | None = {} if REUSE_RS_FORMULA else None
    try:
        lower, upper, best, levels = _descend(lambda bound: _decide_rs(D, r, bound, deadline, parallel, formulas),
                                              lambda pair: known(rs_value(D, r, *pair)), deadline, lower, n)
    finally:
        for formula in (formulas or {}).values():
            formula.close()
    witness = {"S1": best[0], "S2": best[1]} if best is not None else None
    return Extremum(min(lower, upper), upper, witness, {"levels": levels}, engine=_label(levels, lower >= upper))


ENGINE.decider(RRobust, parallel=True)(decide_r_robust)
ENGINE.decider(RSRobust, parallel=True)(decide_rs_robust)
ENGINE.optimizer("r", parallel=True)(robustness)
ENGINE.optimizer("s", parallel=True, lower=True)(s_star)


# -- where the local search of engines/heuristics.py pays (the first upper bound on r(D)) ---------

def worth_searching(D: Digraph) -> bool:
    """Dense graphs that are not circulants, n >= SEARCH_MIN_NODES (elsewhere its CPU is a loss)."""
    if D.n < SEARCH_MIN_NODES or D.arc_count < SEARCH_DENSITY * D.n * (D.n - 1):
        return False
    return recognise_circulant(D, relabel=True) is None
