"""Heuristic pair searches: upper bounds that come with certificates.

Nothing here proves a lower bound or a ``holds``. Every function returns
*candidate* counterexamples (pairs of disjoint node-index sets); the caller
recomputes their values and re-checks each one it reports through the
property's own checks (:mod:`robustcheck.definitions`), as
:mod:`robustcheck.api` does. A heuristic that returns a poor pair costs a
weaker bound, never a wrong one.

Pair values and shrinking
-------------------------
The values of a pair (r_value, rs_value, f_value, PairCounts, robust_core),
the fast counterexample test and :func:`shrink_pair` live in
:mod:`robustcheck.pairs`, with the dense arrays (:func:`robustcheck.pairs.arrays`)
the searches below work on. This module keeps only the searches; it
re-exports those names for :mod:`robustcheck.api.measurement` and
:mod:`robustcheck.api.ledger`.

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

:func:`rs_witness` looks for one pair of value at most a given bound (a
counterexample to (r, bound + 1)-robustness): a min-conflicts tabu search
over colourings, restarted from seeded random bisections, whose energy is the
members' total excess of outside in-neighbours over r - 1, less the largest
``bound`` excesses (the members allowed in X), plus, for a set whose every
member is in X, its least excess (4n for an empty set). Energy 0 is such a
pair. It searches graphs of at most :data:`RS_MAX_NODES` nodes. The portfolio
races it against the SAT engine on the second core (reports/rs_encoding.md,
round 7).

All searches are deterministic for a given seed, bounded by an iteration
count, and stop early when their deadline passes. They hold an n × n matrix,
so above :data:`~robustcheck.pairs.MAX_NODES` nodes they do nothing.
"""

from __future__ import annotations

import random
from collections.abc import Iterable, Sequence

import numpy as np

from ..errors import InternalError
from ..graph import Digraph

# Re-exported: robustcheck.api.measurement and api.ledger take shrink_pair and the pair values from here.
from ..pairs import (  # noqa: F401
    MAX_NODES,
    Arrays,
    Pair,
    PairCounts,
    as_set,
    f_value,
    r_value,
    robust_core,
    rs_value,
    shrink_pair,
    toggle_stats,
    valid_pair,
)
from ..pairs import arrays as _arrays
from .base import Deadline

__all__ = ["min_reach_subset", "r_pairs", "rs_pairs", "rs_witness"]

_NEVER = Deadline(None)


# -- r(D): bipartitions and the max-greedy peel ----------------------------------------

def _min_reach(a: Arrays, members: np.ndarray) -> tuple[float, int, np.ndarray | None]:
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
    return int(g), as_set(C)


_BIG = 1 << 20


def _peel_batch(a: Arrays, K: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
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


def _split_score(a: Arrays, side: np.ndarray) -> tuple[tuple[float, int, float], Pair | None]:
    """Score of the bipartition (side, ~side): (max(gA, gB), ties at the max, min(gA, gB)), and its pair."""
    gA, tA, CA = _min_reach(a, side)
    gB, tB, CB = _min_reach(a, ~side)
    if CA is None or CB is None:
        return (float("inf"), 0, float("inf")), None
    top = max(gA, gB)
    ties = (tA if gA == top else 0) + (tB if gB == top else 0)
    return (top, ties, min(gA, gB)), (as_set(CA), as_set(CB))


def _flip_scores(a: Arrays, side: np.ndarray) -> np.ndarray:
    """The score of every bipartition one node move away from (side, ~side), as rows (inf-like if a side empties)."""
    n = a.n
    flipped = np.broadcast_to(side[None, :], (n, n)).copy()
    flipped[np.arange(n), np.arange(n)] = ~side
    gA, tA = _peel_batch(a, flipped)
    gB, tB = _peel_batch(a, ~flipped)
    return _scores(gA, tA, gB, tB)


def _fiedler_order(a: Arrays) -> list[int]:
    """Nodes sorted along a Fiedler vector of the symmetrised graph's Laplacian."""
    W = ((a.M + a.M.T) > 0).astype(float)
    L = np.diag(W.sum(axis=1)) - W
    _, vectors = np.linalg.eigh(L)
    column = vectors[:, 1] if a.n > 1 else vectors[:, 0]
    return [int(i) for i in np.argsort(column, kind="stable")]


def _best_prefix_split(a: Arrays, order: Sequence[int], deadline: Deadline) -> np.ndarray:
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


def _tabu(a: Arrays, side: np.ndarray, rng: random.Random, deadline: Deadline, iterations: int,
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


def _conflicts(a: Arrays, colour: np.ndarray, target: int, rng: random.Random, deadline: Deadline,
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
            found.append((as_set(members[0]), as_set(members[1])))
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

def _rs_state(a: Arrays, r: int, members: np.ndarray) -> tuple[np.ndarray, int, bool]:
    out = a.outside(members)
    x = int((members & (out >= r)).sum())
    stuck = bool((members & (out < r)).any())
    return out, x, stuck


def _extend(a: Arrays, r: int, s1: np.ndarray, s2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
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


def _rs_descent(a: Arrays, r: int, s1: np.ndarray, s2: np.ndarray, rng: random.Random, deadline: Deadline,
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
        stats = [toggle_stats(a, r, sets[k], states[k][0]) for k in (0, 1)]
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
        if not valid_pair(D, S1, S2):
            continue
        m1, m2 = _extend(a, r, a.mask(S1), a.mask(S2))
        for start in ((a.mask(S1), a.mask(S2)), (m1, m2)):
            key = (as_set(start[0]), as_set(start[1]))
            if key in seen:
                continue
            seen.add(key)
            result = _rs_descent(a, r, start[0], start[1], rng, deadline, iterations)
            if result is not None:
                found.append((result[0], (as_set(result[1]), as_set(result[2]))))
    found.sort(key=lambda item: (-item[0], len(item[1][0]) + len(item[1][1])))
    return [pair for _, pair in found]


# -- one (r, s) counterexample: a min-conflicts search with exempt members -------------------------

#: Moves without a new least energy before :func:`rs_witness` restarts from a fresh bisection.
RS_STALE_MOVES = 2000
#: The most nodes :func:`rs_witness` searches: each move scores all 6 n^2 counts at once (about 4 MB of
#: arrays per step at 300 nodes, 190 MB at 2000).
RS_MAX_NODES = 300


def _rs_move_energies(MT: np.ndarray, deg: np.ndarray, colour: np.ndarray, r: int, bound: int,
                      moved: np.ndarray, eye: np.ndarray) -> np.ndarray:
    """The energy of every colouring one move from ``colour``: entry [j, t] is node j moved to colour t
    (0 outside, 1 in S1, 2 in S2); [j, colour[j]] is ``colour`` itself.

    For set k (index 0, 1 for S1, S2) and move (j, t), a member i's outside count is
    out_k[i] + M[i, j] when j leaves S_k, out_k[i] - M[i, j] when j joins it, else out_k[i];
    ``moved[k, t]`` is whether colour t puts a node in S_k. All 6 n^2 counts are built at once.
    """
    n = deg.shape[0]
    member = np.stack([colour == 1, colour == 2])  # (2, n)
    out = deg[None, :] - member.astype(np.int32) @ MT  # (2, n): out[k, i] = |V_i \ S_k|
    sign = member[:, None, :].astype(np.int32) - moved[..., None].astype(np.int32)  # (2, 3, n): +1 leaves, -1 joins
    counts = out[:, None, None, :] + sign[..., None] * MT[None, None, :, :]  # (2, 3, n, n): [k, t, j, i]
    members = np.where(eye[None, None], moved[:, :, None, None], member[:, None, None, :])
    excess = np.where(members, np.maximum(0, counts - (r - 1)), 0)
    energy = excess.sum(axis=(0, 3))  # (3, n)
    if bound == 1:
        energy = energy - excess.max(axis=(0, 3))
    elif bound > 1:
        flat = np.moveaxis(excess, 0, 2).reshape(3, n, 2 * n)
        keep = min(bound, 2 * n)
        energy = energy - np.partition(flat, 2 * n - keep, axis=2)[:, :, 2 * n - keep:].sum(axis=2)
    least = np.where(members, excess, _BIG).min(axis=3)  # (2, 3, n): a set's least excess (_BIG: empty)
    # An empty set is far from a pair; a set all in X is as far as its least excess from leaving X.
    energy = energy + np.where(least >= _BIG, 4 * n, least).sum(axis=0)
    return energy.T


def rs_witness(D: Digraph, r: int, bound: int, deadline: Deadline, *, seed: int = 0,
               moves: int | None = None) -> tuple[Pair | None, dict[str, int]]:
    """A pair in P_r with |X_S1^r| + |X_S2^r| <= ``bound`` (so D is not (r, bound + 1)-robust), or None.

    Runs until it finds one, the deadline passes or ``moves`` moves were made (None: no cap; then a
    deadline that never passes runs it forever, which is how the portfolio's racer uses it, stopped by
    the race). A pair it returns has been checked with :func:`robustcheck.pairs.rs_value`; callers
    re-check it by the definitions like any engine's. None proves nothing. Deterministic for a given
    seed when the deadline does not pass. Also returns ``{"restarts", "moves"}``.
    """
    n = D.n
    stats = {"restarts": 0, "moves": 0}
    if n < 2 or r < 1 or bound < 0 or n > RS_MAX_NODES:
        return None, stats
    a = _arrays(D)
    MT = np.ascontiguousarray(a.M.T)
    deg = a.deg.astype(np.int32)
    moved = np.arange(3)[None, :] == np.array([1, 2])[:, None]  # (2, 3): colour t puts a node in S_k
    eye = np.eye(n, dtype=bool)
    rng = np.random.default_rng(seed)
    rows = np.arange(n)
    tenure = max(3, n // 10)
    while moves is None or stats["moves"] < moves:
        if deadline.expired():
            break
        stats["restarts"] += 1
        colour = rng.integers(1, 3, size=n)
        tabu_until = np.zeros(n, dtype=np.int64)
        best, stale = float("inf"), 0
        for it in range(1, RS_STALE_MOVES * 1000):
            energy = _rs_move_energies(MT, deg, colour, r, bound, moved, eye).astype(np.float64)
            now = float(energy[0, colour[0]])
            if now == 0:
                pair = (as_set(colour == 1), as_set(colour == 2))
                value = rs_value(D, r, *pair)
                if value is None or value > bound:  # the energy promised a pair of this value
                    raise InternalError(f"rs_witness: a colouring of energy 0 has the value {value}, not <= {bound}")
                return pair, stats
            if (moves is not None and stats["moves"] >= moves) or (it % 16 == 0 and deadline.expired()):
                return None, stats
            energy[rows, colour] = np.inf
            allowed = (tabu_until < it)[:, None] | (energy < best)  # aspiration: a tabu move to a new best
            energy = np.where(allowed, energy, np.inf) + rng.random((n, 3)) * 0.5
            j, t = divmod(int(energy.argmin()), 3)
            if not np.isfinite(energy[j, t]):
                if it == 1:
                    return None, stats  # not one move from a fresh start (cannot happen: nothing is tabu yet)
                break
            colour[j] = t
            tabu_until[j] = it + tenure + int(rng.integers(3))
            stats["moves"] += 1
            if now < best:
                best, stale = now, 0
            else:
                stale += 1
                if stale > RS_STALE_MOVES:
                    break
    return None, stats
