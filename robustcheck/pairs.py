"""Pairs of node sets: their values, the fast counterexample test, and shrinking a counterexample.

One module for the arithmetic of a pair (S1, S2) of nonempty disjoint node
sets that every pair engine, the heuristics, the measurement and repair
share (docs/definitions.md, *Reachability and robustness* and *Facts*). It
sits at the definitions layer: it imports :mod:`robustcheck.definitions`,
:mod:`robustcheck.graph`, :mod:`robustcheck.errors` and numpy, nothing
above. The trusted checker stays :mod:`robustcheck.definitions`; what comes
out of here is re-checked there before it is reported.

Values
------
With reach(S) = max_{i∈S} |V_i ∖ S|:

* :func:`r_value`: max(reach(S1), reach(S2)). The pair refutes r-robustness
  for every r above it, so r(D) <= r_value.
* :func:`rs_value`: for a fixed r, |X_S1^r| + |X_S2^r| when neither set is
  fully r-reachable (the pair is in P_r). The pair then refutes
  (r, s)-robustness for every s above it, so s*(r) <= rs_value
  (*(r,s) versus r*, 3).
* :func:`f_value`: the least F >= 0 for which the pair refutes
  (F+1, F+1)-robustness (None if there is none with F <= n-1), so
  F_total <= f_value - 1. A pair that refutes (F+1, F+1) also refutes
  (F+2, F+2): X^{F+2} ⊆ X^{F+1}, so (a) and (b) still fail and the sum
  does not grow while the bound F+2 does.
* :func:`robust_core`: from a counterexample to (r, s)-robustness, the pair
  T_k = S_k ∖ X_{S_k}^r, a counterexample to (r+s-1)-robustness: the
  construction in the proof of *(r,s) versus r*, 2.

**The None convention.** A value is None exactly when the question has no
answer for the pair: :func:`r_value` when (S1, S2) is not a pair (a set
empty, the sets overlapping, a node out of range); :func:`rs_value` in that
case and also when a side is fully r-reachable (the pair is not in P_r, so
it refutes no (r, s)-robustness whatever s). It is never a count of a pair
outside P_r. An engine whose model is a pair in P_r by construction takes
its value with :func:`known`, which makes a None an internal error instead
of a number.

Every value follows from the sorted outside counts of the two sides
(:class:`PairCounts`), which the measurement keeps per pair.

Counterexamples
---------------
:func:`refutes` is the fast test "(S1, S2) is a counterexample to the
property" for r-robustness and (r, s)-robustness, from the counts; it
agrees with :func:`robustcheck.definitions.is_robust_counterexample` and
:func:`~robustcheck.definitions.is_rs_counterexample` (tested). Properties
are recognised by their names, ``r-robust`` and ``rs-robust``
(:mod:`robustcheck.properties` imports this layer, not the other way).

Shrinking
---------
:func:`shrink_pair` removes nodes while the pair stays a counterexample at
the same level, and returns the smallest |S1| + |S2| among the candidates it
tried. For r-robustness each side is shrunk alone (reach(S_k) depends on S_k
only): by greedy removal, and by growing a set from a seed inside S_k,
adding in-neighbours of the members that still reach, then greedy removal.
For (r, s)-robustness, greedy removal under the shared budget
|X_S1^r| + |X_S2^r| <= s - 1, in both side orders. The result is re-checked
by the definitions before it is returned.

Arrays
------
The shrinking and the searches of :mod:`robustcheck.engines.heuristics`
work on the dense in-neighbour matrix of :func:`arrays`, built once per
digraph and cached weakly (freed with the digraph, the policy of
:func:`robustcheck.engines.peel.arrays`). It is n × n, so above
:data:`MAX_NODES` nodes the shrinking returns the pair unchanged and the
searches do nothing.
"""

from __future__ import annotations

import weakref
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from . import definitions as defs
from .errors import InternalError
from .graph import Digraph

__all__ = ["Pair", "PairCounts", "r_value", "rs_value", "f_value", "known", "robust_core", "pair_level", "refutes",
           "shrink_pair", "Arrays", "arrays", "as_set", "valid_pair", "toggle_stats", "MAX_NODES"]

Pair = tuple[frozenset[int], frozenset[int]]

#: The dense arrays hold an n x n matrix and the shrinking takes O(n^2) to O(n^3) steps:
#: above this many nodes it returns the pair unchanged (and the heuristic searches return nothing).
MAX_NODES = 2000


class _Deadline(Protocol):
    def expired(self) -> bool: ...


# -- arrays -------------------------------------------------------------------------

@dataclass(frozen=True)
class Arrays:
    """M[i, j] = 1 iff j -> i (j ∈ V_i); deg[i] = d_i."""

    M: np.ndarray
    deg: np.ndarray

    @property
    def n(self) -> int:
        return int(self.deg.shape[0])

    def mask(self, nodes: Iterable[int]) -> np.ndarray:
        m = np.zeros(self.n, dtype=bool)
        m[list(nodes)] = True
        return m

    def outside(self, members: np.ndarray) -> np.ndarray:
        """|V_i ∖ S| for every node i (members of S or not)."""
        return self.deg - self.M @ members.astype(np.int32)


#: Digraph -> its Arrays; weak, so the matrix is freed with its digraph.
_ARRAYS: weakref.WeakKeyDictionary[Digraph, Arrays] = weakref.WeakKeyDictionary()


def arrays(D: Digraph) -> Arrays:
    """The dense in-neighbour matrix and in-degrees of ``D`` (read-only), built once per digraph."""
    cached = _ARRAYS.get(D)
    if cached is None:
        n = D.n
        M = np.zeros((n, n), dtype=np.int32)
        start, sources = D.in_csr
        rows = np.repeat(np.arange(n), np.diff(start))
        M[rows, sources] = 1
        M.flags.writeable = False
        deg = M.sum(axis=1).astype(np.int32)
        deg.flags.writeable = False
        cached = Arrays(M, deg)
        _ARRAYS[D] = cached
    return cached


def as_set(mask: np.ndarray) -> frozenset[int]:
    """The nodes where ``mask`` is True."""
    return frozenset(int(i) for i in np.flatnonzero(mask))


# -- values of a pair ------------------------------------------------------------

def valid_pair(D: Digraph, S1: frozenset[int], S2: frozenset[int]) -> bool:
    """S1 and S2 are nonempty, disjoint sets of nodes of D."""
    return bool(S1) and bool(S2) and not (S1 & S2) and all(0 <= i < D.n for i in S1 | S2)


@dataclass(frozen=True)
class PairCounts:
    """The outside counts |V_i ∖ S_k| of the members of each side of a pair, sorted.

    Every value of the pair follows from them (module docstring).
    """

    first: tuple[int, ...]
    second: tuple[int, ...]

    @classmethod
    def of(cls, D: Digraph, S1: Iterable[int], S2: Iterable[int]) -> PairCounts | None:
        s1, s2 = frozenset(S1), frozenset(S2)
        if not valid_pair(D, s1, s2):
            return None
        count = lambda S: tuple(sorted(len(D.in_neighbors[i] - S) for i in S))
        return cls(count(s1), count(s2))

    def r_value(self) -> int:
        return max(self.first[-1], self.second[-1])

    def rs_value(self, r: int) -> int | None:
        if self.first[0] >= r or self.second[0] >= r:
            return None  # a side is fully r-reachable: (a) or (b) holds
        return sum(1 for side in (self.first, self.second) for c in side if c >= r)

    def f_value(self, n: int) -> int | None:
        for F in range(max(self.first[0], self.second[0]), n):
            x = self.rs_value(F + 1)
            if x is not None and x <= F:
                return F
        return None


def r_value(D: Digraph, S1: Iterable[int], S2: Iterable[int]) -> int | None:
    """max(reach(S1), reach(S2)), or None when (S1, S2) is not a pair."""
    counts = PairCounts.of(D, S1, S2)
    return None if counts is None else counts.r_value()


def rs_value(D: Digraph, r: int, S1: Iterable[int], S2: Iterable[int]) -> int | None:
    """|X_S1^r| + |X_S2^r| when (S1, S2) is a pair in P_r (neither set fully r-reachable), else None
    (the module's None convention: also None when (S1, S2) is not a pair)."""
    counts = PairCounts.of(D, S1, S2)
    return None if counts is None else counts.rs_value(r)


def known(value: int | None) -> int:
    """A value an engine's pair has by construction (a model of a pair formula is a pair in P_r).

    Raises InternalError for None: the pair was not what the encoding promised.
    """
    if value is None:
        raise InternalError("an engine's pair has no value: it is not a pair (in P_r) as its encoding promises")
    return value


def f_value(D: Digraph, S1: Iterable[int], S2: Iterable[int]) -> int | None:
    """The least F in 0..n-1 for which (S1, S2) refutes (F+1, F+1)-robustness, or None.

    The search starts at F = max over the sides of their least outside count:
    below it a side is fully (F+1)-reachable.
    """
    counts = PairCounts.of(D, S1, S2)
    return None if counts is None else counts.f_value(D.n)


def robust_core(D: Digraph, r: int, S1: Iterable[int], S2: Iterable[int]) -> Pair | None:
    """(S1 ∖ X_S1^r, S2 ∖ X_S2^r): for a counterexample to (r, s)-robustness, one to (r+s-1)-robustness.

    docs/definitions.md, *(r,s) versus r*, 2 (the proof's construction). None
    when a side would be empty (the pair is not in P_r).
    """
    s1, s2 = frozenset(S1), frozenset(S2)
    T = tuple(frozenset(i for i in S if len(D.in_neighbors[i] - S) < r) for S in (s1, s2))
    return (T[0], T[1]) if T[0] and T[1] else None


def toggle_stats(a: Arrays, r: int, members: np.ndarray, out: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For every node j, the set S △ {j}: (|X^r|, whether some member is stuck below r, its size)."""
    n = a.n
    sign = np.where(members, 1, -1).astype(np.int32)  # removing j raises its out-neighbours' counts
    new_out = out[:, None] + a.M * sign[None, :]
    member = np.broadcast_to(members[:, None], (n, n)).copy()
    member[np.arange(n), np.arange(n)] = ~members
    X = member & (new_out >= r)
    stuck = member & (new_out < r)
    size = int(members.sum()) - sign
    return X.sum(axis=0), stuck.any(axis=0), size



# -- counterexamples ------------------------------------------------------------

def pair_level(prop: Any) -> tuple[int, int | None] | None:
    """(r, None) for r-robustness, (r, s) for (r, s)-robustness, None for any other property: the type's own
    ``pair_level`` (:class:`robustcheck.properties.PairProperty`; this module sits below the property types,
    so it reads the attribute instead of importing them)."""
    level = getattr(prop, "pair_level", None)
    return None if level is None else (int(level[0]), None if level[1] is None else int(level[1]))


def refutes(D: Digraph, prop: Any, S1: Iterable[int], S2: Iterable[int]) -> bool:
    """Whether (S1, S2) is a counterexample to ``prop`` (r-robust or rs-robust) on ``D``, from the counts.

    r-robust: a pair of r_value below r (neither set is r-reachable).
    (r, s): a pair in P_r with |X_S1^r| + |X_S2^r| <= s - 1. False for any
    other property.
    """
    level = pair_level(prop)
    counts = None if level is None else PairCounts.of(D, S1, S2)
    if level is None or counts is None:
        return False
    r, s = level
    if s is None:
        return counts.r_value() < r
    x = counts.rs_value(r)
    return x is not None and x < s


def _checked(D: Digraph, level: tuple[int, int | None], S1: frozenset[int], S2: frozenset[int]) -> bool:
    """The trusted definitions' verdict on (S1, S2) (what every shrunk pair is held to)."""
    r, s = level
    if s is None:
        return defs.is_robust_counterexample(D, r, S1, S2)
    return defs.is_rs_counterexample(D, r, s, S1, S2)


# -- shrinking certificates --------------------------------------------------------------------

def _shrink_reach(a: Arrays, S: np.ndarray, limit: int, deadline: _Deadline | None = None) -> np.ndarray:
    """Greedy removal keeping every member at most ``limit`` in-neighbours outside S (each step keeps
    that, so the set reached when the deadline passes is one too)."""
    S = S.copy()
    while int(S.sum()) > 1 and not (deadline is not None and deadline.expired()):
        out = a.outside(S)
        members = np.flatnonzero(S)
        # Removing j adds M[i, j] to the count of every other member i.
        rise = out[members][:, None] + a.M[np.ix_(members, members)]
        np.fill_diagonal(rise, -1)
        ok = (rise <= limit).all(axis=0)
        if not ok.any():
            break
        damage = a.M[np.ix_(members, members)].sum(axis=0)  # members that would lose an inside in-neighbour
        candidates = np.flatnonzero(ok)
        pick = candidates[np.lexsort((-out[members][candidates], damage[candidates]))[0]]
        S[members[pick]] = False
    return S


def _grow(a: Arrays, seed: int, allowed: np.ndarray, limit: int,
          deadline: _Deadline | None = None) -> np.ndarray | None:
    """A set ⊆ allowed containing ``seed`` whose members have at most ``limit`` outside in-neighbours
    (None when there is none, or the deadline passed first)."""
    G = a.mask([seed])
    while True:
        if deadline is not None and deadline.expired():
            return None
        out = a.outside(G)
        deficient = G & (out > limit)
        if not deficient.any():
            return G
        candidates = allowed & ~G
        if not candidates.any():
            return None
        helps = a.M[deficient][:, candidates].sum(axis=0)
        inside = (a.M[candidates][:, G]).sum(axis=1)
        cand = np.flatnonzero(candidates)
        order = np.lexsort((cand, -inside, -helps))
        if helps[order[0]] == 0:
            return None
        G[cand[order[0]]] = True


def _smallest_unreachable(a: Arrays, S: np.ndarray, limit: int, seeds: int = 12,
                          deadline: _Deadline | None = None) -> np.ndarray:
    """A small nonempty subset of S whose members all have at most ``limit`` in-neighbours outside it."""
    best = _shrink_reach(a, S, limit, deadline)
    members = np.flatnonzero(S)
    for u in members[np.argsort(a.deg[members], kind="stable")][:seeds]:
        if int(best.sum()) == 1 or (deadline is not None and deadline.expired()):
            break
        grown = _grow(a, int(u), S, limit, deadline)
        if grown is None:
            continue
        grown = _shrink_reach(a, grown, limit, deadline)
        if int(grown.sum()) < int(best.sum()):
            best = grown
    return best


def _shrink_rs(a: Arrays, r: int, s: int, sets: list[np.ndarray], first: int,
               deadline: _Deadline | None = None) -> list[np.ndarray]:
    """Greedy removal keeping both sets stuck and |X_S1^r| + |X_S2^r| <= s - 1, side ``first`` first
    (each step keeps that, so the sets reached when the deadline passes are a counterexample too)."""
    sets = [S.copy() for S in sets]
    for k in (first, 1 - first):
        while int(sets[k].sum()) > 1 and not (deadline is not None and deadline.expired()):
            out_other = a.outside(sets[1 - k])
            x_other = int((sets[1 - k] & (out_other >= r)).sum())
            out = a.outside(sets[k])
            xs, stuck, _ = toggle_stats(a, r, sets[k], out)
            members = np.flatnonzero(sets[k])
            ok = stuck[members] & (xs[members] + x_other <= s - 1)
            if not ok.any():
                break
            candidates = np.flatnonzero(ok)
            damage = a.M[np.ix_(members, members)].sum(axis=0)
            pick = candidates[np.lexsort((damage[candidates], xs[members][candidates]))[0]]
            sets[k][members[pick]] = False
    return sets


def shrink_pair(D: Digraph, prop: Any, S1: Iterable[int], S2: Iterable[int],
                deadline: _Deadline | None = None) -> Pair:
    """A counterexample to ``prop`` inside (S1, S2), with |S1| + |S2| no larger (smaller where it can).

    Every step checks ``deadline``: when it passes, the smallest pair found
    so far comes back (at worst (S1, S2) itself), and an expired deadline
    skips the shrinking.

    ``prop`` is an r-robustness or (r, s)-robustness property
    (:func:`pair_level`) and (S1, S2) a counterexample to it; for any other
    property, or a pair that is not a counterexample, the pair comes back
    unchanged. The result is a counterexample at the same level, checked by
    :mod:`robustcheck.definitions`.
    """
    s1, s2 = frozenset(S1), frozenset(S2)
    level = pair_level(prop)
    if level is None or D.n > MAX_NODES or (deadline is not None and deadline.expired()) \
            or not _checked(D, level, s1, s2):
        return s1, s2
    r, s = level
    a = arrays(D)
    m1, m2 = a.mask(s1), a.mask(s2)
    if s is None:
        new = (as_set(_smallest_unreachable(a, m1, r - 1, deadline=deadline)),
               as_set(_smallest_unreachable(a, m2, r - 1, deadline=deadline)))
        candidates = [new]
    else:
        candidates = []
        for first in (0, 1):
            t1, t2 = _shrink_rs(a, r, s, [m1, m2], first, deadline)
            candidates.append((as_set(t1), as_set(t2)))
    best = (s1, s2)
    for pair in candidates:
        if len(pair[0]) + len(pair[1]) < len(best[0]) + len(best[1]) and _checked(D, level, *pair):
            best = pair
    return best
