"""The ladders of :func:`~robustcheck.api.measurement.measure`: the engine calls that narrow r, s*(r) and F_total.

A :class:`_Search` makes and times the engine calls of one measurement and
enters each answer into its :class:`~robustcheck.api.ledger._Ledger`; one
:class:`_Ladder` per quantity decides which level to ask next. What each
answer proves is in docs/definitions.md, *Measured bounds*.

Schedule
--------
Cheap proofs first (:func:`~robustcheck.api.ledger._cheap_facts`: *Measured
bounds*, 9, 10 and the pairs of 8), then, quantity by quantity, a *ladder*
between the proved lower end lo and the upper end hi:

* for r, where its search runs, first one decision at the upper end hi,
  capped at :data:`PROBE_SECONDS`: where the cheap pairs already give the
  value (an undirected G(43, 0.4): the proof took 0.05 s, the search 0.9 s)
  this ends the ladder, and elsewhere it usually returns a counterexample
  below hi in a hundredth of a second;
* a heuristic search for pairs (for r: a tabu search over bipartitions, on
  the graphs where the portfolio's optimizer runs it,
  :func:`~robustcheck.engines.portfolio.worth_searching`: elsewhere it took
  2-3 s where the exact answer took 0.3 s; for s*(r) and F_total: a descent
  over pairs in P_r), within a fraction :data:`HEURISTIC_SHARE` of the
  quantity's share. It runs to its end: cut to the optimizer's 0.5 s on a
  loaded machine it missed the value of a G(50, 0.5) by one, which cost a
  50 s search for a counterexample;
* for s*(r) in a limited run, a *deferred* search: once the ladder's engine
  steps have spent :data:`DEFER_SECONDS` without making s*(r) exact, the
  min-conflicts search of :func:`~robustcheck.engines.heuristics.rs_witness`
  (where :func:`~robustcheck.engines.portfolio.searches_rs`: not on
  circulants) lowers the upper end one bound at a time, each within
  :data:`RS_SEARCH_MOVES` moves, with the heuristic step's time. Until then
  every upper step, and every lower step across a gap hi - lo >= 3, is
  capped so that the ladder reaches that point. A lower step across a gap
  of 2 or the step at hi = lo + 1 is not: its proof is needed whatever the
  search finds short of a pair of value lo, which under auto the portfolio's
  race inside the step looks for, and a step cut there started again from
  scratch after the search (a held-out G(34, 0.35): 5.9-6.4 s against 2-4 s). The
  upper steps' short caps leave the portfolio's race no time; without a
  limit the portfolio races it in every uncapped step. Run before every
  step, it cost 0.3-1.7 s on graphs whose whole ladder took SAT 0.2 s (the
  last bound, where no pair exists, always takes all its moves);
* for r, one proof at the upper end hi first, with :data:`TOP_FRACTION` of
  the rest of the share: the heuristic's pair is usually the value, and this
  proof alone makes it exact, where climbing to it level by level first
  cost about a tenth more on G(50, 0.5) (levels 8 to 12 took 13 s of 122 s,
  the proof at 13 the rest). If it is cut short the ladder goes on below;
  a split proof keeps its open cubes (``measure`` runs inside
  :func:`robustcheck.engines.cubes.resuming`), so when the climb reaches
  hi - 1 and asks hi again, that step goes on from the cubes the first proof
  had not refuted instead of starting over; the cubes that were running on
  local workers at the cut go on where they were (their workers are paused
  in between, using no CPU). No upper step is taken at the
  level of a cut top proof: on gnp_n60_p50 with a 400 s limit, after the top
  proof was cut at 300 s, eight upper steps there (capped at 0.05 s and
  doubling) took 56 s, each ending its cubes unfinished, and left the final
  step 3 s;
* then **lower steps** (decide the level lo + 1: ``none`` raises lo, a
  counterexample lowers hi), cheapest first, interleaved with **upper
  steps** (decide the level hi: a counterexample has a value below hi,
  ``none`` makes the value exact). A lower step may use the rest of the
  share: each level costs more than the one below it, and a step cut short
  proves nothing, so retrying it with less time would be wasted (measured on
  G(50, 0.5): a lower step capped at four times the previous one's cost was
  cut after 28 s and its retry had 2 s left). An upper step's cap starts at
  :data:`MIN_CALL` and doubles after each limit, and one is taken only while
  all upper steps together stay within :data:`UPPER_FRACTION` of the time
  the lower steps used, so the lower end, which only engines can prove, gets
  most of the time (the heuristic usually finds the upper end; upper steps
  capped at half the lower cap took two thirds of r's share on G(50, 0.5)).
  When hi = lo + 1 the two steps coincide and get the rest of the share.
* Without a time limit only upper steps run (a descending search from the
  heuristic's pair, each answer's own value the next bound), which is the
  fastest way to an exact value.

With the exhaustive engine (small graphs) r and s*(r) are each found by one
call of its optimizer, which is faster than several decisions.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Protocol, cast

from ..engines import Deadline, resolve_engine
from ..engines.heuristics import r_pairs as heuristic_r_pairs
from ..engines.heuristics import rs_pairs, rs_witness
from ..engines.portfolio import searches_rs, worth_searching
from ..graph import Digraph
from ..properties import QUANTITIES, PairProperty, Property, RRobust, RSRobust
from ..result import Bound
from .core import check, optimize_indices
from .ledger import _Bounds, _f_total_bounds, _Ledger, _level, _r_bounds, _s_bounds, _s_bounds_inexact


class Budget(Protocol):
    """What the ladders use of measure's clock (:class:`robustcheck.api.measurement.Budget`, which stays beside
    ``measure``: tests patch its Deadline). A Protocol, so this module does not import the one that imports it."""

    def now(self) -> float: ...
    def expired(self) -> bool: ...
    def call(self, cap: float | None) -> Deadline: ...

#: Fraction of a quantity's share its heuristic search may use, and the most seconds it may use
#: (r's search runs only on the graphs where the portfolio's optimizer runs it: :func:`worth_searching`).
HEURISTIC_SHARE = 0.15
HEURISTIC_SECONDS = 10.0
#: Moves of the min-conflicts search (heuristics.rs_witness) per bound in s*'s deferred search of a limited run.
RS_SEARCH_MOVES = 1000
#: Seconds of engine steps after which a limited ladder runs its deferred search (module docstring, *Schedule*):
#: the portfolio's wait before it races the same search (portfolio.RS_SEARCH_AFTER_S).
DEFER_SECONDS = 2.0
#: Seconds of the decision at r's upper end that comes before its search (module docstring, *Schedule*).
PROBE_SECONDS = 0.25
#: Fraction of the rest of r's share the first proof at the top level may use (module docstring, *Schedule*).
TOP_FRACTION = 0.75
#: Upper steps may use at most this fraction of the time the lower steps used (after a first try).
UPPER_FRACTION = 0.25
#: The smallest cap a step gets, in seconds.
MIN_CALL = 0.05

Progress = Callable[[dict[str, Any]], None]


class _Search:
    """Shared machinery: the engine calls of one measurement, timed and attributed to a quantity."""

    def __init__(self, D: Digraph, engine: str, budget: Budget, progress: Progress | None) -> None:
        self.D = D
        self.engine = engine
        self.budget = budget
        self.ledger = _Ledger(D)
        self.progress = progress
        self.seconds: dict[str, float] = {}
        self.engines: dict[str, str] = {}
        self.calls = 0
        self.overrun = 0.0
        self.activity = ""
        self.snapshot: Callable[[], dict[str, Any]] = dict
        #: Ctrl-C ended the search; the deadline of the final shrinking of the witnesses.
        self.interrupted = False
        self.finishing: Deadline | None = None

    def engine_of(self, name: str) -> str:
        """The engine that searched ``name``, or the one that would have (no search was needed)."""
        if name in self.engines:
            return self.engines[name]
        # F_total is (F+1, F+1)-robustness and F_local (2F+1)-robustness: the properties of s and r.
        kind = QUANTITIES[{"F_total": "s", "F_local": "r"}.get(name, name)].property
        return resolve_engine(self.engine, self.D, kind).name

    def charge(self, name: str, seconds: float) -> None:
        self.seconds[name] = self.seconds.get(name, 0.0) + seconds

    def report(self, activity: str | None = None) -> None:
        if activity is not None:
            self.activity = activity
        if self.progress is not None:
            self.progress({"elapsed": self.budget.now(), "activity": self.activity, "bounds": self.snapshot()})

    def decide(self, name: str, prop: Property, cap: float | None, step: str) -> str:
        """Decide ``prop`` within ``cap`` seconds and record the answer; returns the status.

        ``step`` names the step for the progress line: ``lower`` (proving
        the level) or ``upper`` (looking for a counterexample at it).
        """
        what = "proving" if step == "lower" else "looking for a counterexample to"
        self.report(f"{name}: {what} {prop.describe()}")
        start = self.budget.now()
        asked = None if cap is None else max(MIN_CALL, cap - self.overrun)
        answer = check(self.D, prop, self.budget.call(asked), engine=self.engine, shrink=False)
        self.calls += 1
        cost = self.budget.now() - start
        self.charge(name, cost)
        if answer.status == "limit" and asked is not None:
            # An engine stops between chunks of work, a little after its deadline; ask for less next time.
            self.overrun = max(self.overrun, min(cost - asked, 0.1 * asked))
        self.engines[name] = answer.engine
        a, b = _pair_levels(prop)
        if answer.holds:
            self.ledger.prove(a, b, f"{answer.engine} proved D {_level(a, b)} (no counterexample exists)")
        elif answer.fails:
            assert answer.witness is not None
            self.ledger.add_pair(answer.witness["S1"], answer.witness["S2"],
                                 f"{answer.engine}, deciding {prop.describe()}", (a, b))
        self.report()
        return answer.status


def _pair_levels(prop: Property) -> tuple[int, int]:
    """The (r, s) of a pair property: r-robust is (r, 1)-robust (docs/definitions.md, *Facts*)."""
    pair = cast(PairProperty, prop)
    return pair.r, pair.pair_s


class _Ladder:
    """Alternating lower and upper steps between the proved ends of one quantity (module docstring, *Schedule*)."""

    name = ""
    #: Whether a limited run first asks the top level with :data:`TOP_FRACTION` of the share (r only: measured
    #: there, reports/class_gnp50.md; s*(r) and F_total keep the climb).
    top_first = False
    #: Whether one decision at the top level, capped at :data:`PROBE_SECONDS`, comes before the heuristic
    #: search (r only: its search is the one that costs more than the answer on some graphs).
    probes_first = False

    def __init__(self, search: _Search) -> None:
        self.search = search
        self.cap_up = MIN_CALL
        self.spent_low = 0.0
        self.spent_up = 0.0
        self.heuristics_done = False
        self.deferred_done = False
        #: Whether this run has a time limit (set by :meth:`run`; the heuristics may use it).
        self.limited = False
        self.top_tried = False
        #: The level whose first proof at the top was cut at its limit (None: not cut, or not tried).
        self.top_cut: int | None = None

    # what each quantity defines
    def bounds(self) -> _Bounds:
        raise NotImplementedError

    def at(self, level: int) -> Property:
        """The property that holds iff the quantity is at least ``level``."""
        raise NotImplementedError

    def heuristics(self, deadline: Deadline) -> None:
        """Add heuristic pairs to the ledger."""

    def defers(self) -> bool:
        """Whether this ladder has a :meth:`deferred` search for a limited run on this graph."""
        return False

    def deferred(self, deadline: Deadline) -> None:
        """Add the pairs of a search that waits until the engine steps have spent :data:`DEFER_SECONDS`."""

    def searches(self) -> bool:
        """Whether :meth:`heuristics` is worth its time on this graph."""
        return True

    def ready(self) -> bool:
        return True

    def whole(self, deadline: Deadline) -> bool:
        """Solve at once with the engine's optimizer when that is faster; True if it did."""
        return False

    # the schedule
    def exact(self) -> bool:
        b = self.bounds()
        return b.lower >= b.upper

    def run(self, share: float | None) -> int:
        """Work on the quantity for at most ``share`` seconds (None: until exact); returns the engine calls made."""
        s = self.search
        budget = s.budget
        calls = s.calls
        end = None if share is None else budget.now() + share
        self.limited = share is not None
        left = lambda: None if end is None else end - budget.now()
        if not self.exact() and self.whole(budget.call(left())):
            return s.calls - calls
        waiting = lambda: self.limited and not self.deferred_done and self.defers()

        def capped(cap: float) -> float:
            # While the deferred search waits, no step may run past the point where it is due.
            if not waiting():
                return cap
            return min(cap, max(MIN_CALL, DEFER_SECONDS - self.spent_low - self.spent_up))

        def heuristic(search: Callable[[Deadline], None]) -> None:
            # A heuristic search within its share, its time charged to the quantity.
            start = budget.now()
            s.report(f"{self.name}: heuristic search")
            search(budget.call(HEURISTIC_SECONDS if share is None else min(HEURISTIC_SECONDS, share * HEURISTIC_SHARE)))
            s.charge(self.name, budget.now() - start)
            s.report()

        searching = not self.heuristics_done and not self.exact() and self.searches()
        if searching and self.probes_first:
            # A short look at the top level before the search: where the cheap pairs already give the
            # value it proves it, and elsewhere its counterexample lowers the end (module docstring).
            rest = left()
            s.decide(self.name, self.at(self.bounds().upper),
                     PROBE_SECONDS if rest is None else min(PROBE_SECONDS, rest), "upper")
        if searching and not self.exact():
            self.heuristics_done = True
            heuristic(self.heuristics)
        if self.top_first and not self.top_tried and not self.exact() and end is not None:
            # The top level first, with part of the share: usually the heuristic's end is the value, and
            # one proof there makes it exact without the climb below it (module docstring, *Schedule*).
            self.top_tried = True
            b, rest = self.bounds(), left()
            if b.upper - b.lower > 1 and rest is not None and rest > 0:
                start = budget.now()
                if s.decide(self.name, self.at(b.upper), TOP_FRACTION * rest, "lower") == "limit":
                    self.top_cut = b.upper
                self.spent_low += budget.now() - start
        while not self.exact() and not budget.expired():
            rest = left()
            if rest is not None and rest <= 0:
                break
            if waiting() and self.spent_low + self.spent_up >= DEFER_SECONDS:
                self.deferred_done = True
                heuristic(self.deferred)
                continue
            b = self.bounds()
            if rest is None:
                s.decide(self.name, self.at(b.upper), None, "upper")  # descending only
                continue
            if b.upper - b.lower == 1:
                # Not capped for the deferred search: this step's question (a pair of value <= lower?) is the
                # one that search would ask, and under auto the portfolio races it inside the step after its
                # own wait; a cut here threw away the proof's first seconds (reports/rs_encoding.md, round 8).
                if s.decide(self.name, self.at(b.upper), rest, "lower") == "limit":
                    break
                continue
            allowance = UPPER_FRACTION * self.spent_low - self.spent_up
            # Not at the level whose top proof was just cut: short steps there end its cubes unfinished
            # again and again; the climb goes first, and the step at hi = lo + 1 resumes those cubes.
            if b.upper != self.top_cut and (self.spent_up == 0 or allowance >= self.cap_up):
                # An upper step, when the upper steps' part of the time allows its cap.
                cap = capped(min(rest, self.cap_up))
                start = budget.now()
                status = s.decide(self.name, self.at(b.upper), cap, "upper")
                self.spent_up += budget.now() - start
                if status == "limit":
                    self.cap_up = 2 * cap
                continue
            # A lower step, with the rest of the share: a level costs more than the one below it,
            # and a step cut short proves nothing, so it is not retried with less.
            # Cut for the deferred search only where it could lower the upper end past a level still to
            # prove: with hi = lo + 2 this step's proof is needed whatever it finds short of a pair of value
            # lo, which the portfolio's race inside the step looks for too (reports/rs_encoding.md, round 8).
            start = budget.now()
            cap = capped(rest) if b.upper - b.lower >= 3 else rest
            status = s.decide(self.name, self.at(b.lower + 1), cap, "lower")
            self.spent_low += budget.now() - start
            if status == "limit" and cap >= rest:
                break
        return s.calls - calls


def _uses_optimizer(search: _Search, prop: type[Property]) -> bool:
    return resolve_engine(search.engine, search.D, prop).name == "exhaustive"


class _RLadder(_Ladder):
    name = "r"
    top_first = True
    probes_first = True

    def bounds(self) -> _Bounds:
        return _r_bounds(self.search.ledger)

    def at(self, level: int) -> Property:
        return RRobust(r=level)

    def searches(self) -> bool:
        # Elsewhere the cheap pairs' bound stands, and the descent's own counterexamples lower it sooner.
        return worth_searching(self.search.D)

    def heuristics(self, deadline: Deadline) -> None:
        for S1, S2 in heuristic_r_pairs(self.search.D, deadline):
            self.search.ledger.add_pair(S1, S2, "a tabu search over bipartitions")

    def whole(self, deadline: Deadline) -> bool:
        s = self.search
        if not _uses_optimizer(s, RRobust):
            return False
        s.report("r: exhaustive optimizer")
        start = s.budget.now()
        bound = optimize_indices(s.D, "r", engine=s.engine, deadline=deadline, shrink=False)
        s.calls += 1
        s.charge("r", s.budget.now() - start)
        s.engines["r"] = bound.engine
        _record_optimum(s, bound, lambda v: (v, 1))
        return True


class _SLadder(_Ladder):
    name = "s"

    def R(self) -> int | None:
        b = _r_bounds(self.search.ledger)
        return b.lower if b.lower == b.upper else None

    def ready(self) -> bool:
        return self.R() is not None

    def bounds(self) -> _Bounds:
        R = self.R()
        if R is None:
            return _s_bounds_inexact(self.search.ledger)
        return _s_bounds(self.search.ledger, R)

    def at(self, level: int) -> Property:
        R = self.R()
        assert R is not None
        return RSRobust(r=R, s=level)

    def heuristics(self, deadline: Deadline) -> None:
        R = self.R()
        L = self.search.ledger
        assert R is not None
        starts = sorted(L.entries, key=lambda e: (e.rs_value(R) is None, e.rs_value(R) or 0, abs(e.r_value - R), e.size))
        for S1, S2 in rs_pairs(self.search.D, R, [e.pair for e in starts[:8]], deadline):
            L.add_pair(S1, S2, f"a descent over pairs in P_{R}", (R, 1))

    def defers(self) -> bool:
        # Without a limit the portfolio (auto) races this search against SAT in every uncapped upper step;
        # searches_rs leaves out circulants, where it found nothing (reports/rs_encoding.md, round 7).
        return self.R() is not None and searches_rs(self.search.D)

    def deferred(self, deadline: Deadline) -> None:
        # With a limit the upper steps get short caps, so the min-conflicts search lowers the upper end
        # here, a bound at a time, each within RS_SEARCH_MOVES moves (reports/rs_encoding.md, round 7).
        R = self.R()
        L = self.search.ledger
        assert R is not None
        while not deadline.expired():
            b = self.bounds()
            if b.lower >= b.upper:
                return
            pair, _ = rs_witness(self.search.D, R, b.upper - 1, deadline, moves=RS_SEARCH_MOVES)
            if pair is None:
                return
            L.add_pair(pair[0], pair[1], f"a min-conflicts search over pairs in P_{R}", (R, 1))

    def whole(self, deadline: Deadline) -> bool:
        s = self.search
        R = self.R()
        if R is None or not _uses_optimizer(s, RSRobust):
            return False
        s.report("s: exhaustive optimizer")
        start = s.budget.now()
        # R = r(D) is exact, so D is R-robust, s*(R) >= 1: the optimizer gets that proof (docs/definitions.md, *Measured bounds*, 7).
        bound = optimize_indices(s.D, "s", engine=s.engine, deadline=deadline, shrink=False, r=R,
                                 lower=1 if R >= 1 and s.D.n >= 2 else None)
        s.calls += 1
        s.charge("s", s.budget.now() - start)
        s.engines["s"] = bound.engine
        _record_optimum(s, bound, lambda v: (R, v))
        return True


class _FTotalLadder(_Ladder):
    name = "F_total"

    def bounds(self) -> _Bounds:
        return _f_total_bounds(self.search.ledger)

    def at(self, level: int) -> Property:
        return RSRobust(r=level + 1, s=level + 1)

    def heuristics(self, deadline: Deadline) -> None:
        L = self.search.ledger
        while not deadline.expired():
            b = self.bounds()
            if b.lower >= b.upper:
                return
            r = b.upper + 1  # refuting (hi+1, hi+1) lowers the upper end
            starts = sorted(L.entries, key=lambda e: (e.rs_value(r) is None, e.rs_value(r) or 0, e.size))
            before = b.upper
            for S1, S2 in rs_pairs(self.search.D, r, [e.pair for e in starts[:8]], deadline):
                L.add_pair(S1, S2, f"a descent over pairs in P_{r}", (r, 1))
            if self.bounds().upper >= before:
                return


def _record_optimum(s: _Search, bound: Bound, level: Callable[[int], tuple[int, int]]) -> None:
    """Enter an optimizer's proved lower bound and its witness into the ledger."""
    a, b = level(bound.lower)
    if a >= 1 and b >= 1:
        s.ledger.prove(a, b, f"{bound.engine} proved D {_level(a, b)} (search over every pair)")
    if bound.witness is not None and bound.witness_params is not None:
        S1, S2 = (s.D.resolve(bound.witness[k], "the counterexample") for k in ("S1", "S2"))
        params = bound.witness_params
        s.ledger.add_pair(S1, S2, f"the {bound.engine} optimizer",
                          (int(params["r"]), int(params.get("s", 1))))

