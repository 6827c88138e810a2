"""Measuring a digraph, anytime: r(D), s*(r(D)), F_total, F_local (and strong_r, tlf_F).

Each value is a :class:`~robustcheck.result.Bound`: a proved lower bound and a
proved upper bound, equal when the value is exact, with the re-checked
counterexample one level up and, in ``proofs``, how each bound was obtained.
A time limit leaves the narrowest interval the schedule reached. Nothing here
prints; a ``progress`` callback receives the current bounds.

What counts as a proof
----------------------
Everything :func:`measure` knows is in a ledger of two kinds of facts:

* **proved levels** "D is (a, b)-robust" ((a, 1) is a-robust,
  docs/definitions.md, *(r,s) versus r*, 1): an engine's ``none`` answer for
  the property at that level (through :func:`~robustcheck.api.core.decide`),
  or a polynomial proof listed below;
* **counterexample pairs** (S1, S2): from an engine's ``violation`` answer,
  from a heuristic (:mod:`robustcheck.engines.heuristics`), or from the
  cheap constructions below. A pair is only a candidate until it is reported:
  the pair reported for a bound is re-checked with the property's own check
  (:meth:`~robustcheck.properties.Property.check`, which calls
  :mod:`robustcheck.definitions`) at the level it refutes, after shrinking.

Every bound is read off the ledger by one of these implications, each proved
in docs/definitions.md (section named) or here:

1. (a, b)-robust ⇒ (a', b')-robust for a' <= a, b' <= b (*Monotonicity*, 2).
   In particular (a, b)-robust ⇒ a-robust (*(r,s) versus r*, 1).
2. ρ-robust ⇒ (a, b)-robust whenever a + b − 1 <= ρ (*(r,s) versus r*, 2);
   with a = b = F + 1: (2F+1)-robust ⇒ (F+1, F+1)-robust, so
   F_total >= F_local (*Extremal values*, 4), and F_total >= 0 once D is
   1-robust.
3. (0, b)-robust for every b, since X_S^0 = S (*(r,s)-robustness*); so
   s*(0) = n.
4. A pair refuting (a, b)-robustness refutes (a', b') for a' >= a, b' >= b
   (*Anytime measurement*, 2). A pair of value v = max(reach(S1), reach(S2))
   refutes every level above v, and (a, b) for every a > v and every b.
5. From a pair refuting (a, b)-robustness, T_k = S_k ∖ X_{S_k}^a is a pair
   refuting (a+b−1)-robustness (the construction in the proof of *(r,s)
   versus r*, 2); :func:`~robustcheck.engines.heuristics.robust_core`.
6. s*(r) never equals n − 1 (*(r,s) versus r*, 3): a proof of
   (r, n−1)-robustness gives s*(r) = n.
7. s*(r(D)) >= 1 when n >= 2, as D is r(D)-robust (1).
8. r(D) <= ⌈n/2⌉ by the bisection pair; r(D) <= max(d_v, 1) by the pair
   ({v}, V ∖ {v}) (*Degree bounds*); both pairs are in the ledger from the
   start.
9. D is 1-robust iff some node reaches every node (*One-robustness and
   out-branchings*): a root found by a search is the proof; otherwise two
   source components of the condensation are the counterexample, and
   r(D) = 0, s = n, F_total = F_local = −1.
10. r(D) >= min over k = 1..⌊n/2⌋ of (d_(k) − k + 1), d_(k) the k-th least
    in-degree, capped at ⌈n/2⌉ (*Anytime measurement*, 1).
11. F_local = ⌊(r(D) − 1)/2⌋ (*Extremal values*, 3): bounds on r(D) give
    bounds on F_local, and the pair refuting (hi+1)-robustness refutes
    (2F+3)-robustness at the upper bound F.
12. With the same leaders (L ≠ V), tlf_F + 1 <= strong_r and
    ⌊(strong_r − 1)/2⌋ <= tlf_F (*Leader-property relations*); a strong
    counterexample C at level r is a TLF counterexample at F = r − 1, and a
    TLF counterexample at F is a strong one at 2F + 1 (same section, and
    *Anytime measurement*, 3).

Schedule
--------
Cheap proofs first (9, 10 and the pairs of 8), then, quantity by quantity,
a *ladder* between the proved lower end lo and the upper end hi:

* a heuristic search for pairs (for r: a tabu search over bipartitions; for
  s*(r) and F_total: a descent over pairs in P_r), within a fraction
  :data:`HEURISTIC_SHARE` of the quantity's share;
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
  capped at half the lower cap took two thirds of r's share on G(50, 0.5)). When hi = lo + 1 the two steps coincide and get the rest of the
  share.
* Without a time limit only upper steps run (a descending search from the
  heuristic's pair, each answer's own value the next bound), which is the
  fastest way to an exact value.

With the exhaustive engine (small graphs) r and s*(r) are each found by one
call of its optimizer, which is faster than several decisions.

Budget
------
With ``--time-limit T``, the quantities take turns in the order r, s,
F_total, strong_r, tlf_F (F_local costs nothing: it is read off r). At its
turn a quantity gets ``remaining × w / W`` seconds, where w is its weight in
:data:`WEIGHTS` and W the sum of the weights of itself and the quantities
after it that still need work; time a quantity does not use is therefore
carried forward to the ones after it. s*(r(D)) waits until r(D) is exact.
When every quantity has had its turn and time is left, the unfinished ones
take turns again, by the same rule, until the time runs out, every value is
exact, or a round makes no engine call.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Iterable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import networkx as nx

from ..engines import Deadline, resolve_engine
from ..engines.heuristics import PairCounts, robust_core, rs_pairs, shrink_pair
from ..engines.heuristics import r_pairs as heuristic_r_pairs
from ..errors import InternalError, Interrupted, InvalidParameter, brief
from ..graph import Digraph, as_digraph
from ..properties import QUANTITIES, Property, RRobust, RSRobust, StrongRobust, TLFRobust
from ..result import Bound, Measurement, Verdict
from .core import decide, optimize_indices

__all__ = ["measure", "Budget", "MEASURED", "WEIGHTS"]

#: Quantities ``measure`` reports, in the order it reports them.
MEASURED = ("r", "s", "F_total", "F_local", "strong_r", "tlf_F")

#: Relative share of the time limit per quantity (module docstring, *Budget*).
WEIGHTS = {"r": 6.0, "s": 2.0, "F_total": 2.0, "strong_r": 1.0, "tlf_F": 1.0}

#: Fraction of a quantity's share its heuristic search may use (and its seconds without a limit).
HEURISTIC_SHARE = 0.15
HEURISTIC_SECONDS = 10.0
#: Upper steps may use at most this fraction of the time the lower steps used (after a first try).
UPPER_FRACTION = 0.25
#: The smallest cap a step gets, in seconds.
MIN_CALL = 0.05

Pair = tuple[frozenset[int], frozenset[int]]
Progress = Callable[[dict[str, Any]], None]

_DEFS = "docs/definitions.md"


class Budget:
    """measure's clock: a total time limit, handed out as one deadline per engine call.

    ``Budget(None)`` never runs out. Tests replace it by a subclass whose
    time is a count of calls, so that schedules are deterministic.
    """

    def __init__(self, seconds: float | None) -> None:
        self._deadline = Deadline(seconds)
        self.limit = self._deadline.seconds  # checked: a limit past MAX_TIME_LIMIT_S is none

    def now(self) -> float:
        """Seconds since the measurement began."""
        return self._deadline.elapsed()

    def remaining(self) -> float | None:
        """Seconds left, or None without a limit."""
        return self._deadline.remaining()

    def expired(self) -> bool:
        return self._deadline.expired()

    def call(self, cap: float | None) -> Deadline:
        """The deadline of one engine or heuristic call: at most ``cap`` seconds, and never past the limit."""
        remaining = self.remaining()
        if cap is None:
            return Deadline(remaining)
        return Deadline(max(0.0, cap if remaining is None else min(cap, remaining)))


# -- the ledger ----------------------------------------------------------------------------

@dataclass(frozen=True)
class _Proof:
    """D is (r, s)-robust; ``how`` says why."""

    r: int
    s: int
    how: str


@dataclass
class _Entry:
    pair: Pair
    source: str
    counts: PairCounts
    r_value: int
    f_value: int | None
    rs: dict[int, int | None] = field(default_factory=dict)

    def rs_value(self, r: int) -> int | None:
        if r not in self.rs:
            self.rs[r] = self.counts.rs_value(r)
        return self.rs[r]

    @property
    def size(self) -> int:
        return len(self.pair[0]) + len(self.pair[1])


class _Ledger:
    """Proved levels and counterexample pairs (module docstring)."""

    def __init__(self, D: Digraph) -> None:
        self.D = D
        self.n = D.n
        self.proofs: list[_Proof] = []
        self.entries: list[_Entry] = []
        self._seen: set[Pair] = set()

    # -- adding facts
    def prove(self, r: int, s: int, how: str) -> None:
        if not self.holds(r, s):
            self.proofs.append(_Proof(r, s, how))

    def add_pair(self, S1: Iterable[int], S2: Iterable[int], source: str, level: tuple[int, int] | None = None) -> None:
        """Record a candidate counterexample (and, for one at (a, b), its core: implication 5)."""
        pair = (frozenset(S1), frozenset(S2))
        self._add(pair, source)
        entry = self._find(pair)
        if entry is None:
            return
        cores = []
        if level is not None:
            cores.append(level[0])
        if entry.f_value is not None:
            cores.append(entry.f_value + 1)
        for a in cores:
            core = robust_core(self.D, a, *pair)
            if core is not None:
                self._add(core, f"{source}, then taking S_k ∖ X^{a} ({_DEFS}, *(r,s) versus r*, 2)")

    def _add(self, pair: Pair, source: str) -> None:
        if pair in self._seen:
            return
        counts = PairCounts.of(self.D, *pair)
        if counts is None:
            return
        self._seen.add(pair)
        self.entries.append(_Entry(pair, source, counts, counts.r_value(), counts.f_value(self.n)))

    def _find(self, pair: Pair) -> _Entry | None:
        for entry in reversed(self.entries):
            if entry.pair == pair:
                return entry
        return None

    # -- reading them
    def holds(self, a: int, b: int) -> str | None:
        """Why D is (a, b)-robust, or None when nothing proved says so."""
        if a <= 0:
            return f"every digraph is (0, s)-robust: X_S^0 = S, so (a) holds ({_DEFS}, *(r,s)-robustness*)"
        if self.n == 1:
            return "with one node there is no pair, so every pair property holds vacuously"
        for p in self.proofs:
            if p.r >= a and p.s >= b:
                if (p.r, p.s) == (a, b):
                    return p.how
                return f"{p.how}; {_level(p.r, p.s)} implies {_level(a, b)} ({_DEFS}, *Monotonicity*, 2)"
        for p in self.proofs:
            if p.r >= a + b - 1:
                head = p.how if p.s == 1 else f"{p.how}, hence {p.r}-robust"
                return f"{head}; ({a}+{b}-1)-robust implies {_level(a, b)} ({_DEFS}, *(r,s) versus r*, 2)"
        return None

    def best(self, value: Callable[[_Entry], int | None]) -> tuple[int, list[_Entry]] | None:
        """The least value over the pairs, and the pairs attaining it (smallest first)."""
        scored = [(v, e) for e in self.entries if (v := value(e)) is not None]
        if not scored:
            return None
        low = min(v for v, _ in scored)
        return low, sorted((e for v, e in scored if v == low), key=lambda e: e.size)


def _level(a: int, b: int) -> str:
    return f"{a}-robust" if b == 1 else f"({a},{b})-robust"


# -- bounds read off the ledger ---------------------------------------------------------------

@dataclass
class _Bounds:
    """Bounds with the reason for each, and the pairs refuting the level above ``upper``."""

    lower: int
    upper: int
    lower_how: str
    upper_how: str
    above: Property | None = None
    pairs: list[_Entry] = field(default_factory=list)


def _r_bounds(L: _Ledger) -> _Bounds:
    n = L.n
    if n == 1:
        how = f"one node: no pair, and r(D) = 1 by convention ({_DEFS}, *r-robustness*)"
        return _Bounds(1, 1, how, how)
    lower, lower_how = 0, "every digraph is 0-robust"
    for p in L.proofs:
        if p.r > lower:
            lower = p.r
            lower_how = p.how if p.s == 1 else f"{p.how}, hence {p.r}-robust ({_DEFS}, *(r,s) versus r*, 1)"
    found = L.best(lambda e: e.r_value)
    assert found is not None  # the bisection pair is always there
    upper, pairs = found
    return _Bounds(lower, upper, lower_how, _pair_how(pairs[0], RRobust(r=upper + 1)), RRobust(r=upper + 1), pairs)


def _s_bounds(L: _Ledger, R: int) -> _Bounds:
    n = L.n
    if n == 1:
        how = f"one node: s ranges over 1..n = {{1}} and the pair properties hold vacuously ({_DEFS}, *(r,s)-robustness*)"
        return _Bounds(1, 1, how, how)
    if R == 0:
        how = f"r(D) = 0 and every digraph is (0, s)-robust for every s (X_S^0 = S), so s*(0) = n ({_DEFS}, *(r,s)-robustness*)"
        return _Bounds(n, n, how, how)
    lower, lower_how = 1, f"D is {R}-robust, hence ({R},1)-robust ({_DEFS}, *(r,s) versus r*, 1)"
    for b in range(n, 1, -1):
        why = L.holds(R, b)
        if why is not None:
            lower, lower_how = b, why
            break
    if lower == n - 1:
        lower, lower_how = n, f"{lower_how}; and s*(r) is never n-1 ({_DEFS}, *(r,s) versus r*, 3)"
    found = L.best(lambda e: e.rs_value(R))
    if found is None:
        return _Bounds(lower, n, lower_how, f"s*(r) <= n by definition ({_DEFS}, *(r,s)-robustness*)")
    upper, pairs = found
    above = RSRobust(r=R, s=upper + 1)
    return _Bounds(lower, upper, lower_how, _pair_how(pairs[0], above), above, pairs)


def _s_bounds_inexact(L: _Ledger) -> _Bounds:
    """Bounds on s*(r(D)) while r(D) is only known to lie in [lo, hi], lo < hi.

    Lower: D is r(D)-robust, hence (r(D), 1)-robust. Upper: a pair refuting
    (lo, b)-robustness shows s*(r(D)) <= b - 1, because r(D) >= lo and
    (r(D), b)-robust would imply (lo, b)-robust (*Monotonicity*, 2).
    """
    n = L.n
    r = _r_bounds(L)
    lower_how = f"D is r(D)-robust, hence (r(D),1)-robust ({_DEFS}, *(r,s) versus r*, 1)"
    found = L.best(lambda e: e.rs_value(r.lower)) if r.lower >= 1 else None
    if found is None or found[0] >= n:
        return _Bounds(1, n, lower_how, f"s*(r) <= n by definition ({_DEFS}, *(r,s)-robustness*)")
    upper, pairs = found
    above = RSRobust(r=r.lower, s=upper + 1)
    how = (f"r(D) >= {r.lower}, and {_pair_how(pairs[0], above)}; (r(D),{upper + 1})-robust would imply it "
           f"({_DEFS}, *Monotonicity*, 2)")
    return _Bounds(1, upper, lower_how, how, above, pairs)


def _f_total_bounds(L: _Ledger) -> _Bounds:
    n = L.n
    if n == 1:
        how = f"one node: F ranges over 0..n-1 = {{0}}, and (1,1)-robustness holds vacuously ({_DEFS}, *Adversary tolerance*)"
        return _Bounds(0, 0, how, how)
    lower, lower_how = -1, "F_total >= -1 by definition"
    for F in range(n - 1, -1, -1):
        why = L.holds(F + 1, F + 1)
        if why is not None:
            lower, lower_how = F, why
            break
    found = L.best(lambda e: e.f_value)
    if found is None:
        return _Bounds(lower, n - 1, lower_how, "F_total <= n-1 by definition (s <= n)")
    f, pairs = found
    upper = f - 1
    above = RSRobust(r=f + 1, s=f + 1)
    return _Bounds(lower, upper, lower_how, _pair_how(pairs[0], above), above, pairs)


def _pair_how(entry: _Entry, above: Property) -> str:
    return f"a counterexample to {above.describe()} (found by {entry.source})"


# -- the ladders --------------------------------------------------------------------------------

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
        kinds: dict[str, type[Property]] = {"s": RSRobust, "F_total": RSRobust, "strong_r": StrongRobust,
                                            "tlf_F": TLFRobust}
        kind = kinds.get(name, RRobust)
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
        result = decide(self.D, prop, engine=self.engine, deadline=self.budget.call(asked), shrink=False)
        self.calls += 1
        cost = self.budget.now() - start
        self.charge(name, cost)
        if result.verdict is Verdict.UNKNOWN and asked is not None:
            # An engine stops between chunks of work, a little after its deadline; ask for less next time.
            self.overrun = max(self.overrun, min(cost - asked, 0.1 * asked))
        self.engines[name] = result.engine
        a, b = _pair_levels(prop)
        if result.verdict is Verdict.HOLDS:
            self.ledger.prove(a, b, f"{result.engine} proved D {_level(a, b)} (no counterexample exists)")
        elif result.verdict is Verdict.FAILS:
            cert = result.certificate
            S1, S2 = (self.D.resolve(cert[k], "the counterexample") for k in ("S1", "S2"))
            self.ledger.add_pair(S1, S2, f"{result.engine}, deciding {prop.describe()}", (a, b))
        self.report()
        return "none" if result.verdict is Verdict.HOLDS else "violation" if result.verdict is Verdict.FAILS else "limit"


def _pair_levels(prop: Property) -> tuple[int, int]:
    if isinstance(prop, RSRobust):
        return prop.r, prop.s
    assert isinstance(prop, RRobust)
    return prop.r, 1


class _Ladder:
    """Alternating lower and upper steps between the proved ends of one quantity (module docstring)."""

    name = ""

    def __init__(self, search: _Search) -> None:
        self.search = search
        self.cap_up = MIN_CALL
        self.spent_low = 0.0
        self.spent_up = 0.0
        self.heuristics_done = False

    # what each quantity defines
    def bounds(self) -> _Bounds:
        raise NotImplementedError

    def at(self, level: int) -> Property:
        """The property that holds iff the quantity is at least ``level``."""
        raise NotImplementedError

    def heuristics(self, deadline: Deadline) -> None:
        """Add heuristic pairs to the ledger."""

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
        left = lambda: None if end is None else end - budget.now()
        if not self.exact() and self.whole(budget.call(left())):
            return s.calls - calls
        if not self.heuristics_done and not self.exact():
            self.heuristics_done = True
            start = budget.now()
            s.report(f"{self.name}: heuristic search")
            self.heuristics(budget.call(HEURISTIC_SECONDS if share is None else share * HEURISTIC_SHARE))
            s.charge(self.name, budget.now() - start)
            s.report()
        while not self.exact() and not budget.expired():
            rest = left()
            if rest is not None and rest <= 0:
                break
            b = self.bounds()
            if rest is None:
                s.decide(self.name, self.at(b.upper), None, "upper")  # descending only
                continue
            if b.upper - b.lower == 1:
                if s.decide(self.name, self.at(b.upper), rest, "lower") == "limit":
                    break
                continue
            allowance = UPPER_FRACTION * self.spent_low - self.spent_up
            if self.spent_up == 0 or allowance >= self.cap_up:
                # An upper step, when the upper steps' part of the time allows its cap.
                cap = min(rest, self.cap_up)
                start = budget.now()
                status = s.decide(self.name, self.at(b.upper), cap, "upper")
                self.spent_up += budget.now() - start
                if status == "limit":
                    self.cap_up = 2 * cap
                continue
            # A lower step, with the rest of the share: a level costs more than the one below it,
            # and a step cut short proves nothing, so it is not retried with less.
            start = budget.now()
            status = s.decide(self.name, self.at(b.lower + 1), rest, "lower")
            self.spent_low += budget.now() - start
            if status == "limit":
                break
        return s.calls - calls


def _uses_optimizer(search: _Search, prop: type[Property]) -> bool:
    return resolve_engine(search.engine, search.D, prop).name == "exhaustive"


class _RLadder(_Ladder):
    name = "r"

    def bounds(self) -> _Bounds:
        return _r_bounds(self.search.ledger)

    def at(self, level: int) -> Property:
        return RRobust(r=level)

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

    def whole(self, deadline: Deadline) -> bool:
        s = self.search
        R = self.R()
        if R is None or not _uses_optimizer(s, RSRobust):
            return False
        s.report("s: exhaustive optimizer")
        start = s.budget.now()
        # R = r(D) is exact, so D is R-robust, s*(R) >= 1: the optimizer gets that proof (docstring, 7).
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


# -- leader quantities ------------------------------------------------------------------------

class _LeaderQuantity:
    """strong_r or tlf_F: one optimizer call at its turn; until then the bounds true of every digraph.

    ``bound`` is never None, so a measurement whose time ran out before this
    quantity's turn still reports it (as its widest proved bounds).
    """

    def __init__(self, search: _Search, name: str, leaders: frozenset[int]) -> None:
        self.search, self.name, self.leaders = search, name, leaders
        self.bound: Bound = _leader_start(search.D, name, leaders, search.engine_of(name))
        self.ran = False

    def ready(self) -> bool:
        return True

    def exact(self) -> bool:
        return self.ran and self.bound.exact

    def run(self, share: float | None) -> int:
        s = self.search
        s.report(f"{self.name}: searching")
        start = s.budget.now()
        bound = optimize_indices(s.D, self.name, engine=s.engine, deadline=s.budget.call(share),
                                 leaders=self.leaders)
        self.bound = replace(bound, proofs=_leader_proofs(s.D, self.name, bound, self.leaders))
        self.ran = True
        s.charge(self.name, s.budget.now() - start)
        s.calls += 1
        s.report()
        return 1


def _leader_start(D: Digraph, name: str, leaders: frozenset[int], engine: str) -> Bound:
    """The bounds of ``name`` before any search: floor..n (n..n when L = V, by convention)."""
    floor = 0 if name == "strong_r" else -1
    lower = D.n if len(leaders) == D.n else floor
    bound = Bound(name, lower, D.n, None, None, engine, 0.0,
                  None if lower == D.n else "limit reached: proved bounds only")
    return replace(bound, proofs=_leader_proofs(D, name, bound, leaders))


def _leader_proofs(D: Digraph, name: str, bound: Bound, leaders: frozenset[int]) -> dict[str, str]:
    make = (lambda v: StrongRobust(r=v, leaders=leaders)) if name == "strong_r" else \
        (lambda v: TLFRobust(F=v, leaders=leaders))
    floor = 0 if name == "strong_r" else -1
    if len(leaders) == D.n:
        lower = upper = f"L = V: the property holds vacuously, and {name} = n by convention ({_DEFS}, *Edge cases*)"
        return {"lower": lower, "upper": upper}
    if bound.lower <= floor:
        lower = f"{name} >= {floor} by definition"
    else:
        lower = f"{bound.engine} proved D {make(bound.lower).describe()}"
    if bound.witness is not None:
        upper = f"a counterexample to {make(bound.upper + 1).describe()} (found by {bound.engine})"
    else:
        upper = f"{name} <= {bound.upper}, the largest value it can take"
    return {"lower": lower, "upper": upper}


# -- measure -------------------------------------------------------------------------------------

def _wanted(only: Iterable[str] | None, leaders: bool) -> tuple[str, ...]:
    names = MEASURED if leaders else MEASURED[:4]
    if only is None:
        return names
    if isinstance(only, str):
        only = only.split(",")
    asked = [name.strip() for name in only if name.strip()]
    unknown = [name for name in asked if name not in MEASURED]
    if unknown:
        raise InvalidParameter(f"only: unknown quantity {brief(unknown[0])}; choose from {', '.join(MEASURED)}")
    needs_leaders = [name for name in asked if name not in names]
    if needs_leaders:
        raise InvalidParameter(f"{needs_leaders[0]} needs leaders")
    if not asked:
        raise InvalidParameter("only needs at least one quantity")
    return tuple(name for name in MEASURED if name in asked)


def _cheap_facts(D: Digraph, L: _Ledger) -> None:
    """Polynomial proofs and pairs (implications 8, 9, 10 of the module docstring)."""
    n = D.n
    if n < 2:
        return
    everyone = frozenset(range(n))
    half = frozenset(range(n // 2))
    L.add_pair(half, everyone - half, f"the bisection bound ({_DEFS}, *Extremal values*, 1)")
    low = min(range(n), key=lambda i: (len(D.in_neighbors[i]), i))
    L.add_pair({low}, everyone - {low}, f"a least in-degree node against the rest ({_DEFS}, *Degree bounds*)")
    # 1-robustness: a root of an out-branching, or two source components.
    G = nx.DiGraph()
    G.add_nodes_from(range(n))
    G.add_edges_from((j, i) for i in range(n) for j in D.in_neighbors[i])
    C = nx.condensation(G)
    sources = [c for c in C.nodes if C.in_degree(c) == 0]
    if len(sources) == 1:
        root = min(C.nodes[sources[0]]["members"])
        L.prove(1, 1, f"node {D.labels[root]} reaches every node along directed paths, so D is 1-robust "
                      f"({_DEFS}, *One-robustness and out-branchings*)")
    else:
        K1, K2 = (frozenset(C.nodes[c]["members"]) for c in sorted(sources, key=lambda c: min(C.nodes[c]["members"]))[:2])
        L.add_pair(K1, K2, f"two source components of the condensation ({_DEFS}, *One-robustness and out-branchings*)")
    degrees = sorted(len(s) for s in D.in_neighbors)
    rho = min(min(degrees[k - 1] - k + 1 for k in range(1, n // 2 + 1)), (n + 1) // 2)
    if rho >= 2:
        L.prove(rho, 1, f"the in-degree bound: the smaller set of any pair has k <= ⌊n/2⌋ members, one of in-degree "
                        f"at least d_(k), so it is (d_(k)-k+1)-reachable; min over k = {rho} "
                        f"({_DEFS}, *Anytime measurement*, 1)")


def measure(G: Any, *, engine: str = "auto", time_limit: float | None = None,
            leaders: Iterable[Hashable] | None = None, only: Iterable[str] | None = None,
            progress: Progress | None = None, budget: Budget | None = None) -> Measurement:
    """Measure r(D), s*(r(D)), F_total and F_local (and the leader values), each as proved bounds.

    * ``r``: r(D), the largest r for which D is r-robust.
    * ``s``: s*(r(D)), the largest s for which D is (r(D), s)-robust.
    * ``F_total``: the largest F with D (F+1, F+1)-robust (LeBlanc et al. 2013).
    * ``F_local``: the largest F with D (2F+1)-robust, i.e. ⌊(r(D) - 1)/2⌋.

    With ``leaders`` (labels), also:

    * ``strong_r``: the largest r with D strongly r-robust w.r.t. the leaders.
    * ``tlf_F``: the largest F with D TLF robust w.r.t. the leaders.

    -1 for F_total, F_local or tlf_F means not even the F = 0 condition holds.
    Each :class:`Bound` carries the re-checked counterexample one level up and
    ``proofs``, how each end was obtained. With ``time_limit`` the search is
    anytime (module docstring): the bounds proved when the time runs out.

    Parameters
    ----------
    only
        Names of the quantities to report (default: all). s*(r(D)) and
        F_local need r(D), which is then searched but not reported.
    progress
        Called with ``{"elapsed", "activity", "bounds"}`` after each step
        (``bounds``: name -> (lower, upper)).
    budget
        A :class:`Budget` in place of ``time_limit`` (tests use one that
        counts calls).

    Raises
    ------
    Interrupted
        On Ctrl-C (a KeyboardInterrupt): its ``partial`` is the measurement
        of the bounds proved by then, marked ``interrupted`` (witnesses
        re-checked, not shrunk).

    Examples
    --------
    >>> import networkx as nx
    >>> m = measure(nx.complete_graph(4, nx.DiGraph))
    >>> m.values["r"].value, m.values["s"].value, m.values["F_total"].value, m.values["F_local"].value
    (2, 4, 1, 0)
    """
    D = as_digraph(G)
    if budget is not None and time_limit is not None:
        raise InvalidParameter("give time_limit or budget, not both")
    L = D.resolve(leaders, "the leader set") if leaders is not None else None
    wanted = _wanted(only, L is not None)
    budget = budget or Budget(time_limit)
    search = _Search(D, engine, budget, progress)
    needs_r = any(name in wanted for name in ("r", "s", "F_local"))
    for name in wanted:  # refuse an engine that cannot answer before any work
        if name in ("r", "s", "F_total", "F_local"):
            resolve_engine(engine, D, RSRobust if name in ("s", "F_total") else RRobust)
    _cheap_facts(D, search.ledger)
    workers: dict[str, Any] = {}
    if needs_r:
        workers["r"] = _RLadder(search)
    if "s" in wanted:
        workers["s"] = _SLadder(search)
    if "F_total" in wanted:
        workers["F_total"] = _FTotalLadder(search)
    for name in ("strong_r", "tlf_F"):
        if name in wanted:
            assert L is not None
            workers[name] = _LeaderQuantity(search, name, L)
    search.snapshot = lambda: _snapshot(search, workers, wanted)
    try:
        search.report("cheap bounds")
        while not budget.expired():
            calls = 0
            for name, worker in workers.items():
                # Readiness is checked at each turn: s*(r(D)) can start as soon as r(D) became exact.
                if budget.expired() or not worker.ready() or worker.exact():
                    continue
                remaining = budget.remaining()
                later = list(workers)[list(workers).index(name):]
                weights = [WEIGHTS[q] for q in later if workers[q].ready() and not workers[q].exact()]
                share = None if remaining is None else remaining * WEIGHTS[name] / sum(weights)
                calls += worker.run(share)
            if calls == 0 or budget.remaining() is None:
                break  # without a limit every quantity ran to the end in one round
    except KeyboardInterrupt:  # Ctrl-C: what the ledger proved so far is still proved
        search.interrupted = True
    # the witnesses are shrunk within the time left (not at all after Ctrl-C)
    search.finishing = Deadline(0) if search.interrupted else budget.call(None)
    values = {name: _final(search, workers, name) for name in wanted}
    _leader_relations(D, values, L)
    result = Measurement(graph=D.summary(), values=values, leaders=D.label_list(L) if L is not None else None,
                         seconds=budget.now(), time_limit=budget.limit, interrupted=search.interrupted)
    if search.interrupted:
        raise Interrupted(result)
    return result


def _snapshot(search: _Search, workers: dict[str, Any], wanted: Sequence[str]) -> dict[str, tuple[int, int]]:
    out: dict[str, tuple[int, int]] = {}
    L = search.ledger
    r = _r_bounds(L)
    for name in wanted:
        if name == "r":
            out[name] = (r.lower, r.upper)
        elif name == "s":
            b = workers["s"].bounds()
            out[name] = (b.lower, b.upper)
        elif name == "F_total":
            b = _f_total_bounds(L)
            out[name] = (b.lower, b.upper)
        elif name == "F_local":
            out[name] = ((r.lower - 1) // 2, (r.upper - 1) // 2)
        else:
            bound = workers[name].bound
            out[name] = (bound.lower, bound.upper)
    return out


def _witness(D: Digraph, b: _Bounds, above: Property | None = None,
             deadline: Deadline | None = None) -> tuple[Any, Any]:
    """The smallest re-checked pair (shrunk within ``deadline``) among those refuting the level above, by label."""
    above = above or b.above
    if above is None or not b.pairs:
        return None, None
    best = None
    for entry in b.pairs[:6]:
        S1, S2 = shrink_pair(D, above, *entry.pair, deadline=deadline)
        if best is None or len(S1) + len(S2) < len(best[0]) + len(best[1]):
            best = (S1, S2)
    assert best is not None
    witness = {"S1": best[0], "S2": best[1]}
    above.check(D, "violation", witness)  # InternalError unless the definitions agree
    return above.certificate(D, "violation", witness), above.params(D)


def _final(search: _Search, workers: dict[str, Any], name: str) -> Bound:
    D, L = search.D, search.ledger
    if name in ("strong_r", "tlf_F"):
        bound = workers[name].bound
        if bound is None:  # its turn never came (Ctrl-C, or no time left): the bounds that hold by definition
            q = QUANTITIES[name]
            low, high = q.minimum, q.maximum(D.n)
            return _bound(name, low, high, None, None, search.engine, 0.0,
                          {"lower": f"{name} >= {low} by definition",
                           "upper": f"{name} <= {high}, the largest value it can take"},
                          "interrupted: proved bounds only" if search.interrupted
                          else "no time was left for it: the bounds that hold by definition")
        if search.interrupted and not bound.exact:
            return replace(bound, note="interrupted: proved bounds only")
        return bound
    if name == "F_local":
        r = _r_bounds(L)
        low, high = (r.lower - 1) // 2, (r.upper - 1) // 2
        how = f"F_local = ⌊(r(D)-1)/2⌋ ({_DEFS}, *Extremal values*, 3)"
        witness = params = None
        if r.pairs and D.n >= 2:
            witness, params = _witness(D, r, RRobust(r=2 * high + 3), search.finishing)
        return _bound("F_local", low, high, witness, params, search.engine_of("r"), 0.0,
                      {"lower": f"r(D) >= {r.lower}; {how}", "upper": f"r(D) <= {r.upper}; {how}"},
                      "from r(D): the largest F with D (2F+1)-robust")
    if name == "r":
        b = _r_bounds(L)
    elif name == "s":
        b = workers["s"].bounds()
    else:
        b = _f_total_bounds(L)
    if b.lower > b.upper:
        raise InternalError(f"measure proved contradictory bounds {b.lower} > {b.upper} on {name}")
    witness, params = _witness(D, b, deadline=search.finishing)
    note = None if b.lower == b.upper else \
        "interrupted: proved bounds only" if search.interrupted else "limit reached: proved bounds only"
    if name == "s" and workers["s"].R() is None and b.lower != b.upper:
        note = "r(D) is not known exactly: these bounds hold for every value it can take"
    return _bound(name, b.lower, b.upper, witness, params, search.engine_of(name),
                  search.seconds.get(name, 0.0), {"lower": b.lower_how, "upper": b.upper_how}, note)


def _bound(name: str, lower: int, upper: int, witness: Any, params: Any, engine: str, seconds: float,
           proofs: dict[str, str], note: str | None) -> Bound:
    return Bound(name, lower, upper, witness, params, engine, seconds, note, proofs)


def _leader_relations(D: Digraph, values: dict[str, Bound], L: frozenset[int] | None) -> None:
    """Tighten strong_r and tlf_F against each other (implication 12) when either is not exact."""
    if L is None or len(L) == D.n or "strong_r" not in values or "tlf_F" not in values:
        return
    strong, tlf = values["strong_r"], values["tlf_F"]
    if strong.exact and tlf.exact:
        return
    section = f"({_DEFS}, *Leader-property relations*)"
    new: dict[str, dict[str, Any]] = {"strong_r": {}, "tlf_F": {}}
    if tlf.lower + 1 > strong.lower:
        new["strong_r"].update(lower=tlf.lower + 1, lower_how=f"tlf_F >= {tlf.lower} and tlf_F + 1 <= strong_r {section}")
    if (strong.lower - 1) // 2 > tlf.lower:
        new["tlf_F"].update(lower=(strong.lower - 1) // 2,
                            lower_how=f"strong_r >= {strong.lower} and ⌊(strong_r-1)/2⌋ <= tlf_F {section}")
    if tlf.witness is not None and 2 * tlf.upper + 2 < strong.upper:
        C = D.resolve(tlf.witness["C"], "the counterexample")
        prop: Property = StrongRobust(r=2 * tlf.upper + 3, leaders=L)
        prop.check(D, "violation", {"C": C})
        new["strong_r"].update(upper=2 * tlf.upper + 2, witness={"C": D.label_list(C)}, witness_params=prop.params(D),
                               upper_how=f"the counterexample to TLF robustness with F = {tlf.upper + 1} is one to "
                                         f"{prop.describe()} ({_DEFS}, *Anytime measurement*, 3)")
    if strong.witness is not None and strong.upper - 1 < tlf.upper:
        C = D.resolve(strong.witness["C"], "the counterexample")
        prop = TLFRobust(F=strong.upper, leaders=L)
        prop.check(D, "violation", {"C": C})
        new["tlf_F"].update(upper=strong.upper - 1, witness={"C": D.label_list(C)}, witness_params=prop.params(D),
                            upper_how=f"the counterexample to strong {strong.upper + 1}-robustness is one to "
                                      f"{prop.describe()} ({_DEFS}, *Anytime measurement*, 3)")
    for name, change in new.items():
        if not change:
            continue
        b = values[name]
        proofs = dict(b.proofs or {})
        if "lower_how" in change:
            proofs["lower"] = change.pop("lower_how")
        if "upper_how" in change:
            proofs["upper"] = change.pop("upper_how")
        b = replace(b, **change, proofs=proofs)
        values[name] = replace(b, note=None if b.exact else b.note or "limit reached: proved bounds only")
