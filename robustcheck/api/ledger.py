"""What :func:`~robustcheck.api.measurement.measure` knows: proved levels, counterexample pairs, and bounds.

The ledger holds two kinds of facts, proved levels ("D is (a, b)-robust") and
candidate counterexample pairs; every bound on r(D), s*(r(D)) and F_total is
read off it by one of the implications listed, each with the reason it is
sound, in docs/definitions.md, *Measured bounds*. :func:`_cheap_facts`
enters the polynomial proofs and pairs (implications 8, 9 and 10 there).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

from ..engines import linear
from ..engines.heuristics import PairCounts, robust_core
from ..graph import Digraph
from ..properties import Property, RRobust, RSRobust

Pair = tuple[frozenset[int], frozenset[int]]

_DEFS = "docs/definitions.md"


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
    """Proved levels and counterexample pairs (docs/definitions.md, *Measured bounds*)."""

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
        """Record a candidate counterexample (and, for one at (a, b), its core: *Measured bounds*, 5)."""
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



# -- the facts every measurement starts from ---------------------------------------------------

def _cheap_facts(D: Digraph, L: _Ledger) -> None:
    """Polynomial proofs and pairs (docs/definitions.md, *Measured bounds*, 8, 9 and 10)."""
    n = D.n
    if n < 2:
        return
    everyone = frozenset(range(n))
    half = frozenset(range(n // 2))
    L.add_pair(half, everyone - half, f"the bisection bound ({_DEFS}, *Extremal values*, 1)")
    low = min(range(n), key=lambda i: (len(D.in_neighbors[i]), i))
    L.add_pair({low}, everyone - {low}, f"a least in-degree node against the rest ({_DEFS}, *Degree bounds*)")
    # 1-robustness: a root of an out-branching, or two source components (the linear engine's traversals).
    one = linear.decide_pairs(D, 1)
    assert one is not None  # for r = s = 1 and n >= 2 there is always a linear answer
    if one.status == "none":
        L.prove(1, 1, f"node {D.labels[one.stats['root']]} reaches every node along directed paths, so D is "
                      f"1-robust ({_DEFS}, *One-robustness and out-branchings*)")
    else:
        assert one.witness is not None
        K1, K2 = sorted((one.witness["S1"], one.witness["S2"]), key=min)
        L.add_pair(K1, K2,
                   f"two source components of the condensation ({_DEFS}, *One-robustness and out-branchings*)")
    degrees = sorted(len(s) for s in D.in_neighbors)
    rho = min(min(degrees[k - 1] - k + 1 for k in range(1, n // 2 + 1)), (n + 1) // 2)
    if rho >= 2:
        L.prove(rho, 1, f"the in-degree bound: the smaller set of any pair has k <= ⌊n/2⌋ members, one of in-degree "
                        f"at least d_(k), so it is (d_(k)-k+1)-reachable; min over k = {rho} "
                        f"({_DEFS}, *Anytime measurement*, 1)")

