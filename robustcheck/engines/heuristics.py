"""Heuristic pair searches: upper bounds that come with certificates, and smaller certificates.

Nothing here proves a lower bound or a ``holds``. Every function returns
*candidate* counterexamples (pairs of disjoint node-index sets); the caller
recomputes their values and re-checks each one it reports through the
property's own checks (:mod:`robustcheck.definitions`), as
:mod:`robustcheck.api` does. A heuristic that returns a poor pair costs a
weaker bound, never a wrong one.

Pair values (docs/definitions.md, *Reachability and robustness* and *Facts*)
---------------------------------------------------------------------------
With reach(S) = max_{i∈S} |V_i ∖ S|:

* :func:`r_value`: max(reach(S1), reach(S2)). The pair refutes r-robustness
  for every r above it, so r(D) <= r_value.
* :func:`rs_value`: for a fixed r, |X_S1^r| + |X_S2^r| when neither set is
  fully r-reachable (the pair is in P_r), else None. The pair then refutes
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

The r(D) search
---------------
For A ⊆ V let g(A) = min over nonempty C ⊆ A of reach(C). The max-greedy
peel computes it exactly: delete from K = A a node of largest |V_i ∖ K|,
and keep the K of least reach seen (docs/definitions.md, *Exact optimisation
by greedy peeling*, with K starting at A and key κ(i, K) = |V_i ∖ K|, which
only grows as K shrinks). Every pair (S1, S2) extends to a bipartition
(A, B) with S1 ⊆ A and S2 ⊆ B, and g(A) <= reach(S1), g(B) <= reach(S2);
hence r(D) = min over bipartitions of max(g(A), g(B)). :func:`r_pairs`
evaluates a least in-degree node against the rest, a bisection and the best
split along a Fiedler vector of the symmetrised graph this way, then runs a
min-conflicts tabu search for a pair below the best value so far
(:func:`_conflicts`: the energy is the total excess of the members' outside
counts over the target, and every single-node move is scored at once), from
the Fiedler split and from seeded random bisections, and finally a tabu
search over bipartitions scored by the peel. Measured on the bench graphs
(instances/bench): the bipartition tabu alone stopped at 12 on gnp_n40_p50
(r = 11) and at 10 on gnp_n30_p50 (r = 8), where the min-conflicts search
finds 11 and 8 in about 0.25 s per start; on the geometric graph rgg_n60_r30
only the peel-scored splits find 4.

The s*(r) search
----------------
:func:`rs_pairs` is a descent over pairs (each node outside, in S1 or in S2)
that keeps the pair in P_r and lowers |X_S1^r| + |X_S2^r|, evaluating every
single-node move at once with numpy, from given starting pairs and their
maximal extensions (docs/definitions.md, *Symmetry constraints*, 3: adding
an outside node with fewer than r in-neighbours outside S_k to S_k keeps a
counterexample and can only shrink X).

Shrinking
---------
:func:`shrink_pair` removes nodes while the pair stays a counterexample at
the same level, and returns the smallest |S1| + |S2| among the candidates it
tried. For r-robustness each side is shrunk alone (reach(S_k) depends on S_k
only): by greedy removal, and by growing a set from a seed inside S_k,
adding in-neighbours of the members that still reach, then greedy removal.
For (r, s)-robustness, greedy removal under the shared budget
|X_S1^r| + |X_S2^r| <= s - 1, in both side orders.

All searches are deterministic for a given seed, bounded by an iteration
count, and stop early when their deadline passes. They hold an n × n matrix,
so above :data:`MAX_NODES` nodes they do nothing.
"""

from __future__ import annotations

import random
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..graph import Digraph
from ..properties import Property, RRobust, RSRobust
from .base import Deadline

__all__ = ["Pair", "PairCounts", "r_value", "rs_value", "f_value", "robust_core", "min_reach_subset",
           "r_pairs", "rs_pairs", "shrink_pair"]

Pair = tuple[frozenset[int], frozenset[int]]

_NEVER = Deadline(None)

#: The searches and the shrinking hold an n x n matrix and take O(n^2) to O(n^3) steps:
#: above this many nodes they return nothing (searches) or the pair unchanged (shrinking).
MAX_NODES = 2000


# -- arrays -------------------------------------------------------------------------

@dataclass(frozen=True)
class _Arrays:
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


@lru_cache(maxsize=8)
def _arrays_cached(D: Digraph) -> _Arrays:
    n = D.n
    M = np.zeros((n, n), dtype=np.int32)
    start, sources = D.in_csr
    rows = np.repeat(np.arange(n), np.diff(start))
    M[rows, sources] = 1
    M.flags.writeable = False
    deg = M.sum(axis=1).astype(np.int32)
    deg.flags.writeable = False
    return _Arrays(M, deg)


def _arrays(D: Digraph) -> _Arrays:
    return _arrays_cached(D)


def _as_set(mask: np.ndarray) -> frozenset[int]:
    return frozenset(int(i) for i in np.flatnonzero(mask))


# -- values of a pair ------------------------------------------------------------

def _valid(D: Digraph, S1: frozenset[int], S2: frozenset[int]) -> bool:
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
        if not _valid(D, s1, s2):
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
    """|X_S1^r| + |X_S2^r| when (S1, S2) is a pair in P_r (neither set fully r-reachable), else None."""
    counts = PairCounts.of(D, S1, S2)
    return None if counts is None else counts.rs_value(r)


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


# -- r(D): bipartitions and the max-greedy peel ----------------------------------------

def _min_reach(a: _Arrays, members: np.ndarray) -> tuple[float, int, np.ndarray | None]:
    """(g, ties, C): g = min over nonempty C ⊆ members of reach(C), by the max-greedy peel.

    ``ties`` is the number of nodes of C attaining reach(C) (a tie-break for
    the search: fewer is closer to a lower value). (inf, 0, None) when
    ``members`` is empty.
    """
    K = members.copy()
    size = int(K.sum())
    out = a.outside(K)
    best: float = float("inf")
    best_ties = 0
    best_K: np.ndarray | None = None
    while size:
        key = np.where(K, out, -1)
        v = int(key.argmax())
        top = int(key[v])
        if top < best or (top == best and best_K is not None and int((key == top).sum()) < best_ties):
            best, best_ties, best_K = top, int((key == top).sum()), K.copy()
        K[v] = False
        size -= 1
        out = out + a.M[:, v]
    return best, best_ties, best_K


def min_reach_subset(D: Digraph, nodes: Iterable[int]) -> tuple[int, frozenset[int]] | None:
    """(g, C): the least reach of a nonempty subset C of ``nodes``, and such a C (None if ``nodes`` is empty)."""
    a = _arrays(D)
    g, _, C = _min_reach(a, a.mask(nodes))
    if C is None:
        return None
    return int(g), _as_set(C)


_BIG = 1 << 20


def _peel_batch(a: _Arrays, K: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`_min_reach` for every row of K at once: (g, ties) per row (g >= _BIG for an empty row)."""
    m = K.shape[0]
    rows = np.arange(m)
    out = a.deg[None, :] - K.astype(np.int32) @ a.M.T  # out[row, i] = |V_i \ K_row|
    key = np.where(K, out, -_BIG)
    best = np.full(m, _BIG, dtype=np.int64)
    ties = np.zeros(m, dtype=np.int64)
    MT = a.M.T
    steps = int(K.sum(axis=1).max()) if m else 0
    for _ in range(steps):
        v = key.argmax(axis=1)
        top = key[rows, v]
        count = (key == top[:, None]).sum(axis=1)
        better = (top > -_BIG // 2) & ((top < best) | ((top == best) & (count < ties)))
        best = np.where(better, top, best)
        ties = np.where(better, count, ties)
        key[rows, v] = -_BIG
        key += MT[v]
    return best, ties


def _scores(gA: np.ndarray, tA: np.ndarray, gB: np.ndarray, tB: np.ndarray) -> np.ndarray:
    """Scores (max, ties at the max, min) of bipartitions as rows, lexicographically comparable."""
    top = np.maximum(gA, gB)
    ties = np.where(gA == top, tA, 0) + np.where(gB == top, tB, 0)
    return np.stack([top, ties, np.minimum(gA, gB)], axis=1)


def _split_score(a: _Arrays, side: np.ndarray) -> tuple[tuple[float, int, float], Pair | None]:
    """Score of the bipartition (side, ~side): (max(gA, gB), ties at the max, min(gA, gB)), and its pair."""
    gA, tA, CA = _min_reach(a, side)
    gB, tB, CB = _min_reach(a, ~side)
    if CA is None or CB is None:
        return (float("inf"), 0, float("inf")), None
    top = max(gA, gB)
    ties = (tA if gA == top else 0) + (tB if gB == top else 0)
    return (top, ties, min(gA, gB)), (_as_set(CA), _as_set(CB))


def _flip_scores(a: _Arrays, side: np.ndarray) -> np.ndarray:
    """The score of every bipartition one node move away from (side, ~side), as rows (inf-like if a side empties)."""
    n = a.n
    flipped = np.broadcast_to(side[None, :], (n, n)).copy()
    flipped[np.arange(n), np.arange(n)] = ~side
    gA, tA = _peel_batch(a, flipped)
    gB, tB = _peel_batch(a, ~flipped)
    return _scores(gA, tA, gB, tB)


def _fiedler_order(a: _Arrays) -> list[int]:
    """Nodes sorted along a Fiedler vector of the symmetrised graph's Laplacian."""
    W = ((a.M + a.M.T) > 0).astype(float)
    L = np.diag(W.sum(axis=1)) - W
    _, vectors = np.linalg.eigh(L)
    column = vectors[:, 1] if a.n > 1 else vectors[:, 0]
    return [int(i) for i in np.argsort(column, kind="stable")]


def _best_prefix_split(a: _Arrays, order: Sequence[int], deadline: Deadline) -> np.ndarray:
    best_side, best = None, None
    for k in range(1, a.n):
        side = a.mask(order[:k])
        score, _ = _split_score(a, side)
        if best is None or score < best:
            best, best_side = score, side
        if deadline.expired():
            break
    assert best_side is not None
    return best_side


def _tabu(a: _Arrays, side: np.ndarray, rng: random.Random, deadline: Deadline, iterations: int,
          found: list[Pair]) -> None:
    """Tabu search over single-node moves between the two sides; every improvement is appended to ``found``."""
    n = a.n
    score, pair = _split_score(a, side)
    best = score
    if pair is not None:
        found.append(pair)
    tabu_until = np.zeros(n, dtype=np.int64)
    tenure = max(2, n // 8)
    stale = 0
    for it in range(1, iterations + 1):
        if deadline.expired() or stale > max(10, n):
            break
        scores = _flip_scores(a, side)
        beats = np.array([tuple(row) < best for row in scores.tolist()])
        allowed = (tabu_until < it) | beats  # aspiration: a tabu move that beats the best is allowed
        allowed &= scores[:, 0] < _BIG
        if not allowed.any():
            break
        candidates = np.flatnonzero(allowed)
        noise = np.array([rng.random() for _ in candidates])
        order = np.lexsort((noise, scores[candidates, 2], scores[candidates, 1], scores[candidates, 0]))
        j = int(candidates[order[0]])
        side[j] = not side[j]
        tabu_until[j] = it + tenure + rng.randrange(3)
        if tuple(scores[j].tolist()) < best:
            best, pair = _split_score(a, side)
            stale = 0
            if pair is not None:
                found.append(pair)
        else:
            stale += 1


def _conflicts(a: _Arrays, colour: np.ndarray, target: int, rng: random.Random, deadline: Deadline,
               iterations: int, found: list[Pair]) -> int:
    """Min-conflicts tabu search over colourings (0 outside, 1 in S1, 2 in S2) for a pair of value <= target.

    The energy is the total excess sum over members i of S_k of
    max(0, |V_i ∖ S_k| - target); a colouring of energy 0 is a pair of value
    at most ``target``, which is recorded before the target drops by one. The
    change of the energy under every single-node move is computed at once
    (four matrix-vector products). Returns the last target tried.
    """
    n = a.n
    M, MT = a.M, a.M.T
    c = colour.copy()
    tabu_until = np.zeros(n, dtype=np.int64)
    tenure = max(3, n // 10)
    never = 1 << 30
    for it in range(1, iterations + 1):
        if target < 0 or (it % 16 == 0 and deadline.expired()):
            break
        members = [c == 1, c == 2]
        outs = [a.deg - M @ m.astype(np.int32) for m in members]
        excess = [np.maximum(0, out - target) for out in outs]
        energy = int(sum((m * e).sum() for m, e in zip(members, excess)))
        if energy == 0:
            found.append((_as_set(members[0]), _as_set(members[1])))
            target -= 1
            continue
        leave, join = [], []
        for m, out, e in zip(members, outs, excess):
            rise = m * (np.maximum(0, out + 1 - target) - e)  # a member gains an outside in-neighbour
            fall = m * (np.maximum(0, out - 1 - target) - e)  # a member loses one
            leave.append(MT @ rise - e)
            join.append(MT @ fall + e)
        gone = np.where(c == 1, leave[0], np.where(c == 2, leave[1], 0))
        delta = np.stack([gone, gone + join[0], gone + join[1]], axis=1).astype(np.float64)
        delta[np.arange(n), c] = never
        for k in (1, 2):  # keep both sets nonempty
            if int(members[k - 1].sum()) == 1:
                delta[members[k - 1], [x for x in (0, 1, 2) if x != k]] = never
        allowed = (tabu_until < it)[:, None] | (energy + delta <= 0)
        delta = np.where(allowed, delta, never) + np.array([rng.random() for _ in range(3 * n)]).reshape(n, 3) * 0.5
        j, colour_j = divmod(int(delta.argmin()), 3)
        if delta[j, colour_j] >= never:
            break
        c[j] = colour_j
        tabu_until[j] = it + tenure + rng.randrange(3)
    return target


def r_pairs(D: Digraph, deadline: Deadline | None = None, *, seed: int = 0, restarts: int = 4,
            iterations: int = 2000, tabu_iterations: int = 100) -> list[Pair]:
    """Pairs of low r_value, best last: candidates for an upper bound on r(D).

    From a least in-degree node against the rest, a bisection and the best
    split along a Fiedler vector (each reduced to its best pair by the
    peel), then a min-conflicts search from the Fiedler split and from
    ``restarts`` seeded random bisections, and a tabu search over
    bipartitions from the best split. Deterministic for a given ``seed``
    when the deadline does not pass. Returns [] for n < 2 (there is no pair)
    and above :data:`MAX_NODES`.
    """
    deadline = deadline or _NEVER
    n = D.n
    if n < 2 or n > MAX_NODES:
        return []
    a = _arrays(D)
    found: list[Pair] = []
    rng = random.Random(seed)
    low = min(range(n), key=lambda i: (int(a.deg[i]), i))
    starts = [a.mask([low]), a.mask(range(n // 2))]
    if n >= 3:
        starts.append(_best_prefix_split(a, _fiedler_order(a), deadline))
    for side in starts:
        _, pair = _split_score(a, side)
        if pair is not None:
            found.append(pair)
        if deadline.expired():
            break
    best = min(r_value(D, *pair) or 0 for pair in found)
    colourings = []
    if len(starts) > 2:
        colourings.append(np.where(starts[2], 1, 2))
    for _ in range(restarts):
        order = list(range(n))
        rng.shuffle(order)
        colour = np.full(n, 2)
        colour[order[: n // 2]] = 1
        colourings.append(colour)
    for colour in colourings:
        if deadline.expired():
            break
        before = len(found)
        _conflicts(a, colour, best - 1, rng, deadline, iterations, found)
        for pair in found[before:]:
            best = min(best, r_value(D, *pair) or best)
    ranked = sorted(starts, key=lambda side: _split_score(a, side)[0])
    if not deadline.expired():
        _tabu(a, ranked[0].copy(), rng, deadline, tabu_iterations, found)
    # The peel may lower a found pair further: the least-reach subsets of its two sets.
    for S1, S2 in list(found):
        g1, g2 = min_reach_subset(D, S1), min_reach_subset(D, S2)
        if g1 is not None and g2 is not None and max(g1[0], g2[0]) < (r_value(D, S1, S2) or 0):
            found.append((g1[1], g2[1]))
    found.sort(key=lambda p: (-(r_value(D, *p) or 0), len(p[0]) + len(p[1])))
    return found


# -- s*(r): a descent over pairs in P_r ------------------------------------------------------

def _toggle_stats(a: _Arrays, r: int, members: np.ndarray, out: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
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


def _rs_state(a: _Arrays, r: int, members: np.ndarray) -> tuple[np.ndarray, int, bool]:
    out = a.outside(members)
    x = int((members & (out >= r)).sum())
    stuck = bool((members & (out < r)).any())
    return out, x, stuck


def _extend(a: _Arrays, r: int, s1: np.ndarray, s2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Add outside nodes with fewer than r in-neighbours outside S_k to S_k, until none is left (*Maximality*)."""
    s1, s2 = s1.copy(), s2.copy()
    changed = True
    while changed:
        changed = False
        for S, other in ((s1, s2), (s2, s1)):
            free = ~(S | other)
            if not free.any():
                continue
            joins = free & (a.outside(S) < r)
            if joins.any():
                S[int(np.flatnonzero(joins)[0])] = True
                changed = True
    return s1, s2


def _rs_descent(a: _Arrays, r: int, s1: np.ndarray, s2: np.ndarray, rng: random.Random, deadline: Deadline,
                iterations: int) -> tuple[int, np.ndarray, np.ndarray] | None:
    """Lower |X_S1^r| + |X_S2^r| by single-node moves that keep both sets stuck (not fully r-reachable)."""
    sets = [s1.copy(), s2.copy()]
    states = [_rs_state(a, r, S) for S in sets]
    if not (states[0][2] and states[1][2]) or (sets[0] & sets[1]).any():
        return None
    best = (states[0][1] + states[1][1], sets[0].copy(), sets[1].copy())
    stale = 0
    for _ in range(iterations):
        if deadline.expired() or best[0] == 0 or stale > 8:
            break
        stats = [_toggle_stats(a, r, sets[k], states[k][0]) for k in (0, 1)]
        x = [states[0][1], states[1][1]]
        moves: list[tuple[int, float, int, int]] = []
        colour = np.where(sets[0], 1, np.where(sets[1], 2, 0))
        for j in range(a.n):
            for target in (0, 1, 2):
                if target == colour[j]:
                    continue
                toggled = {k for k in (0, 1) if (colour[j] == k + 1) != (target == k + 1)}
                total, ok = 0, True
                for k in (0, 1):
                    if k in toggled:
                        xs, stuck_k, size = stats[k][0][j], stats[k][1][j], stats[k][2][j]
                        ok = ok and bool(stuck_k) and size > 0
                        total += int(xs)
                    else:
                        total += x[k]
                if ok:
                    moves.append((total, rng.random(), j, target))
        if not moves:
            break
        total, _, j, target = min(moves)
        for k in (0, 1):
            sets[k][j] = target == k + 1
        states = [_rs_state(a, r, S) for S in sets]
        if total < best[0]:
            best, stale = (total, sets[0].copy(), sets[1].copy()), 0
        else:
            stale += 1
    return best


def rs_pairs(D: Digraph, r: int, starts: Iterable[Pair], deadline: Deadline | None = None, *, seed: int = 0,
             iterations: int = 60, max_starts: int = 8) -> list[Pair]:
    """Pairs in P_r of low |X_S1^r| + |X_S2^r|, best last, by descent from ``starts``.

    Candidates for an upper bound on s*(r) (and, at r = F + 1, on F_total).
    Starting pairs that are not in P_r are first extended (*Maximality*).
    """
    deadline = deadline or _NEVER
    if D.n < 2 or r < 1 or D.n > MAX_NODES:
        return []
    a = _arrays(D)
    rng = random.Random(seed)
    found: list[tuple[int, Pair]] = []
    seen: set[Pair] = set()
    for S1, S2 in list(starts)[:max_starts]:
        if deadline.expired() and found:
            break
        if not _valid(D, S1, S2):
            continue
        m1, m2 = _extend(a, r, a.mask(S1), a.mask(S2))
        for start in ((a.mask(S1), a.mask(S2)), (m1, m2)):
            key = (_as_set(start[0]), _as_set(start[1]))
            if key in seen:
                continue
            seen.add(key)
            result = _rs_descent(a, r, start[0], start[1], rng, deadline, iterations)
            if result is not None:
                found.append((result[0], (_as_set(result[1]), _as_set(result[2]))))
    found.sort(key=lambda item: (-item[0], len(item[1][0]) + len(item[1][1])))
    return [pair for _, pair in found]


# -- shrinking certificates --------------------------------------------------------------------

def _shrink_reach(a: _Arrays, S: np.ndarray, limit: int, deadline: Deadline | None = None) -> np.ndarray:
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


def _grow(a: _Arrays, seed: int, allowed: np.ndarray, limit: int,
          deadline: Deadline | None = None) -> np.ndarray | None:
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


def _smallest_unreachable(a: _Arrays, S: np.ndarray, limit: int, seeds: int = 12,
                          deadline: Deadline | None = None) -> np.ndarray:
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


def _shrink_rs(a: _Arrays, r: int, s: int, sets: list[np.ndarray], first: int,
               deadline: Deadline | None = None) -> list[np.ndarray]:
    """Greedy removal keeping both sets stuck and |X_S1^r| + |X_S2^r| <= s - 1, side ``first`` first
    (each step keeps that, so the sets reached when the deadline passes are a counterexample too)."""
    sets = [S.copy() for S in sets]
    for k in (first, 1 - first):
        while int(sets[k].sum()) > 1 and not (deadline is not None and deadline.expired()):
            out_other = a.outside(sets[1 - k])
            x_other = int((sets[1 - k] & (out_other >= r)).sum())
            out = a.outside(sets[k])
            xs, stuck, _ = _toggle_stats(a, r, sets[k], out)
            members = np.flatnonzero(sets[k])
            ok = stuck[members] & (xs[members] + x_other <= s - 1)
            if not ok.any():
                break
            candidates = np.flatnonzero(ok)
            damage = a.M[np.ix_(members, members)].sum(axis=0)
            pick = candidates[np.lexsort((damage[candidates], xs[members][candidates]))[0]]
            sets[k][members[pick]] = False
    return sets


def shrink_pair(D: Digraph, prop: Property, S1: Iterable[int], S2: Iterable[int],
                deadline: Deadline | None = None) -> Pair:
    """A counterexample to ``prop`` inside (S1, S2), with |S1| + |S2| no larger (smaller where it can).

    Every step checks ``deadline``: when it passes, the smallest pair found
    so far comes back (at worst (S1, S2) itself), and an expired deadline
    skips the shrinking.

    ``prop`` is :class:`~robustcheck.properties.RRobust` or
    :class:`~robustcheck.properties.RSRobust` and (S1, S2) a counterexample
    to it; for any other property, or a pair that is not a counterexample,
    the pair comes back unchanged. The result is a counterexample at the
    same level (the caller re-checks it).
    """
    s1, s2 = frozenset(S1), frozenset(S2)
    if not isinstance(prop, (RRobust, RSRobust)) or D.n > MAX_NODES or (deadline is not None and deadline.expired()) \
            or not prop.is_counterexample(D, {"S1": s1, "S2": s2}):
        return s1, s2
    a = _arrays(D)
    m1, m2 = a.mask(s1), a.mask(s2)
    if isinstance(prop, RRobust):
        new = (_as_set(_smallest_unreachable(a, m1, prop.r - 1, deadline=deadline)),
               _as_set(_smallest_unreachable(a, m2, prop.r - 1, deadline=deadline)))
        candidates = [new]
    else:
        candidates = []
        for first in (0, 1):
            t1, t2 = _shrink_rs(a, prop.r, prop.s, [m1, m2], first, deadline)
            candidates.append((_as_set(t1), _as_set(t2)))
    best = (s1, s2)
    for pair in candidates:
        if len(pair[0]) + len(pair[1]) < len(best[0]) + len(best[1]) and \
                prop.is_counterexample(D, {"S1": pair[0], "S2": pair[1]}):
            best = pair
    return best
