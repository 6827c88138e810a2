"""The peel engine: strong r-robustness and TLF robustness in linear time.

Both leader-follower properties ask whether some nonempty C ⊆ V \\ L is a
*counterexample* (docs/definitions.md, *Leaders*). Their counterexample
families are closed under union, so there is a largest counterexample, and
it is found by repeatedly deleting the nodes that cannot belong to any.

Closure under union
-------------------
*Strong r-robustness.* C is a counterexample iff C ⊆ V \\ L is nonempty and
not r-reachable, i.e. every i in C has |V_i \\ C| < r (definition of
r-reachable, docs/definitions.md). Let C1, C2 be counterexamples and i in
C1 ∪ C2, say i in C1. Then V_i \\ (C1 ∪ C2) ⊆ V_i \\ C1, so
|V_i \\ (C1 ∪ C2)| <= |V_i \\ C1| < r. Hence C1 ∪ C2 ⊆ V \\ L is a nonempty
set that is not r-reachable: a counterexample.

*TLF robustness with parameter F.* C is a counterexample iff C ⊆ V \\ L is
nonempty, no i in C has |V_i ∩ L| >= F+1, and C is not (2F+1)-reachable
(definition of TLF robust, docs/definitions.md). The first condition is a property
of each node alone, so it holds on C1 ∪ C2 when it holds on C1 and C2; the
second holds on the union by the argument above with r = 2F+1.

The peeling
-----------
Start from the candidate set K = V \\ L. Every counterexample lies in K. A
node i of K with at least r in-neighbours outside K (strong), or with at
least F+1 leader in-neighbours or at least 2F+1 in-neighbours outside K
(TLF), belongs to no counterexample C ⊆ K: outside C includes outside K, so
i would make C reachable (or leader-fed). Delete i from K and repeat. The
invariant "every counterexample lies in K" survives each deletion, so when
no node can be deleted either

* K is empty: there is no counterexample, the property **holds**, and the
  deletion order is a certificate. Each node had, when deleted, enough
  in-neighbours outside K, and outside K is exactly the leaders and the nodes
  deleted before it (:func:`robustcheck.definitions.is_strong_order`,
  :func:`robustcheck.definitions.is_tlf_order`); or
* K is nonempty and every node of K fails the deletion test, so K itself is
  a counterexample, and it contains every counterexample: the **largest**.

Each node is deleted at most once and each deletion touches its out-arcs
once, so the running time is O(n + m). Counters of "in-neighbours outside K"
grow by one per touched arc; a node is queued the moment its counter reaches
the threshold.

The optimizers use the same invariant: a max-greedy peel that always deletes
a node with the largest counter computes strong_r (and tlf_F) exactly in one
pass. See :func:`largest_strong_r`.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import numpy as np

from ..graph import Digraph
from ..properties import LeaderProperty, StrongRobust, TLFRobust
from . import define_engine
from .base import Deadline, Extremum, Search

__all__ = ["Arrays", "arrays", "mask_of", "peel", "peel_property", "peel_strong", "peel_tlf",
           "largest_strong_r", "largest_tlf_F"]

ENGINE = define_engine("peel", "exact polynomial peeling for strong and tlf (linear in edges), any size")


@dataclass(frozen=True)
class Arrays:
    """A digraph in compressed sparse rows of *out*-arcs.

    ``targets[start[j]:start[j+1]]`` are the out-neighbours of j (the nodes
    that receive j).
    """

    n: int
    start: np.ndarray
    targets: np.ndarray

    def count_from(self, members: np.ndarray) -> np.ndarray:
        """For every node i, the number of in-neighbours j with ``members[j]``."""
        sources = np.repeat(np.arange(self.n), np.diff(self.start))
        return np.bincount(self.targets[members[sources]], minlength=self.n)


#: Digraph -> its Arrays; weak, so a cached graph is freed with its digraph.
_ARRAYS: weakref.WeakKeyDictionary[Digraph, Arrays] = weakref.WeakKeyDictionary()


def arrays(D: Digraph) -> Arrays:
    """The out-arc arrays of ``D``, built once per digraph from its in-arc rows.

    Each node's out-neighbours come in increasing order, so the arrays (and
    the peel order) depend only on the arc set, not on how ``D`` was built.
    """
    cached = _ARRAYS.get(D)
    if cached is None:
        n = D.n
        start_in, sources = D.in_csr
        receivers = np.repeat(np.arange(n, dtype=np.int64), np.diff(start_in))
        # One sort of the keys source*n + receiver groups the arcs by source
        # with receivers increasing (a plain sort is much faster than a
        # stable argsort, and the keys are distinct).
        key = sources * n + receivers
        key.sort()
        by_source = key // n if n else key
        start = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(np.bincount(by_source, minlength=n), out=start[1:])
        cached = Arrays(n, start, key - by_source * n)
        _ARRAYS[D] = cached
    return cached


def mask_of(n: int, nodes) -> np.ndarray:
    """A boolean array of length n, True at ``nodes``."""
    mask = np.zeros(n, dtype=bool)
    mask[list(nodes)] = True
    return mask


def peel(A: Arrays, leader_mask: np.ndarray, threshold: int, ready: np.ndarray | None = None,
         deadline: Deadline | None = None) -> tuple[list[int], list[int] | None]:
    """Delete nodes from K = V \\ L while one has ``threshold`` in-neighbours outside K.

    Parameters
    ----------
    A
        Out-arc arrays.
    leader_mask
        Boolean array, True for leaders.
    threshold
        A node is deleted once this many of its in-neighbours are leaders or
        deleted nodes.
    ready
        Optional boolean array: nodes deletable regardless of the counter
        (TLF: at least F+1 leader in-neighbours).
    deadline
        Polled every few thousand deletions.

    Returns
    -------
    (order, rest)
        ``order`` is the deletion order; ``rest`` is the remaining set K
        (the largest counterexample) as a sorted list, empty when the
        property holds, or None when the deadline expired.
    """
    n = A.n
    outside = A.count_from(leader_mask)  # |V_i \ K| with K = V \ L
    queued = leader_mask.copy()
    due = ~queued & (outside >= threshold)
    if ready is not None:
        due |= ~queued & ready
    queued |= due
    queue = np.flatnonzero(due).tolist()
    # Python lists beat numpy scalars in the per-arc loop below.
    count = outside.tolist()
    flag = bytearray(queued.tobytes())
    start = A.start.tolist()
    targets = A.targets.tolist()
    order: list[int] = []
    pop, push, record = queue.pop, queue.append, order.append
    while queue:
        i = pop()
        record(i)
        if deadline is not None and len(order) % 8192 == 0 and deadline.expired():
            return order, None
        for t in targets[start[i]:start[i + 1]]:
            if not flag[t]:
                c = count[t] + 1
                count[t] = c
                if c >= threshold:
                    flag[t] = 1
                    push(t)
    rest = [i for i in range(n) if not flag[i]] if len(order) + int(leader_mask.sum()) < n else []
    return order, rest


def peel_property(D: Digraph, prop: LeaderProperty, deadline: Deadline | None = None):
    """:func:`peel` for a leader property: threshold and barred (leader-fed) followers from ``prop``."""
    A = arrays(D)
    mask = mask_of(D.n, prop.leaders)
    ready = A.count_from(mask) >= prop.fed_at if prop.fed_at is not None else None
    return peel(A, mask, prop.threshold, ready=ready, deadline=deadline)


def peel_strong(D: Digraph, r: int, leaders, deadline: Deadline | None = None):
    """:func:`peel` for strong r-robustness w.r.t. ``leaders`` (indices)."""
    return peel_property(D, StrongRobust(r=r, leaders=frozenset(leaders)), deadline)


def peel_tlf(D: Digraph, F: int, leaders, deadline: Deadline | None = None):
    """:func:`peel` for TLF robustness with parameter F w.r.t. ``leaders`` (indices)."""
    return peel_property(D, TLFRobust(F=F, leaders=frozenset(leaders)), deadline)


def _search(order, rest) -> Search:
    stats = {"deleted": len(order)}
    if rest is None:
        return Search("limit", stats=stats)
    if rest:
        return Search("violation", {"C": frozenset(rest)}, stats={**stats, "largest counterexample": len(rest)})
    return Search("none", {"order": tuple(order)}, stats=stats)


@ENGINE.decider(StrongRobust, TLFRobust)
def decide(D: Digraph, prop: LeaderProperty, deadline: Deadline) -> Search:
    """The largest counterexample, or a deletion order."""
    return _search(*peel_property(D, prop, deadline))


def _max_greedy(A: Arrays, leader_mask: np.ndarray, key, key_max: int, deadline: Deadline | None):
    """Delete, one at a time, a remaining follower whose key is largest.

    ``key(i, c)`` is node i's key when ``c`` of its in-neighbours are leaders
    or already deleted; it must be non-decreasing in ``c``, with values in
    ``0..key_max``. Returns ``(value, level_set)``: ``value`` is the smallest
    key seen at a deletion and ``level_set`` the remaining set just before
    that deletion, or ``(key_max, None)`` when there are no followers, or
    None when the deadline expired.

    Why this is exact: for a threshold t, "every nonempty R ⊆ V \\ L has a
    node with key >= t" (counts taken outside R) holds iff the greedy never
    deletes a node of key < t. If it holds, each remaining set R offers a
    node of key >= t and the greedy takes the largest. If the greedy deletes
    a node of key < t at remaining set R, every node of R has key < t, so R
    refutes it. Keys only grow, so a bucket queue with stale entries skipped
    keeps the whole run O(n + m).
    """
    n = A.n
    count = A.count_from(leader_mask).tolist()
    alive = bytearray((~leader_mask).astype(np.uint8).tobytes())
    followers = [i for i in range(n) if alive[i]]
    if not followers:
        return key_max, None
    buckets: list[list[int]] = [[] for _ in range(key_max + 1)]
    keys = [0] * n
    for i in followers:
        keys[i] = key(i, count[i])
        buckets[keys[i]].append(i)
    top = max(keys[i] for i in followers)
    start = A.start.tolist()
    targets = A.targets.tolist()
    best, best_step = key_max + 1, 0
    order: list[int] = []
    for step in range(len(followers)):
        while True:
            bucket = buckets[top]
            while bucket and (not alive[bucket[-1]] or keys[bucket[-1]] != top):
                bucket.pop()
            if bucket:
                break
            top -= 1
        if top < best:
            best, best_step = top, step
        i = bucket.pop()
        alive[i] = 0
        order.append(i)
        if deadline is not None and step % 8192 == 8191 and deadline.expired():
            return None
        for t in targets[start[i]:start[i + 1]]:
            if alive[t]:
                c = count[t] + 1
                count[t] = c
                k = key(t, c)
                if k != keys[t]:
                    keys[t] = k
                    buckets[k].append(t)
                    if k > top:
                        top = k
    # The nodes deleted from best_step on are exactly the set remaining then.
    return best, order[best_step:]


def largest_strong_r(D: Digraph, leaders, deadline: Deadline | None = None):
    """The largest r with D strongly r-robust w.r.t. ``leaders``, and the set refuting r+1.

    The greedy key is the count itself: a node is deletable at r iff at least
    r of its in-neighbours are leaders or deleted. Returns ``(r, C)``, with
    C None when there are no followers (the property then holds vacuously
    for every r and the value is the cap n), or None on the deadline.
    """
    return _max_greedy(arrays(D), mask_of(D.n, leaders), lambda i, c: c, D.n, deadline)


def largest_tlf_F(D: Digraph, leaders, deadline: Deadline | None = None):
    """The largest F with D TLF robust w.r.t. ``leaders``, and the set refuting F+1.

    A node is deletable at F iff |V_i ∩ L| >= F+1 or its count >= 2F+1, that
    is iff F <= max(|V_i ∩ L| - 1, ⌊(c-1)/2⌋). That bound plus one (so keys
    start at 0) is the greedy key, max(|V_i ∩ L|, ⌊(c+1)/2⌋). Returns
    ``(F, C)`` as :func:`largest_strong_r` does; F = -1 means not even F = 0
    holds, and F = n is the cap for the vacuous case.
    """
    A = arrays(D)
    mask = mask_of(D.n, leaders)
    fed = A.count_from(mask).tolist()
    found = _max_greedy(A, mask, lambda i, c: max(fed[i], (c + 1) // 2), D.n, deadline)
    if found is None or found[1] is None:
        return found
    return found[0] - 1, found[1]


def _extremum(found) -> Extremum:
    value, level_set = found
    if level_set is None:
        return Extremum(value, value, None, {"followers": 0})
    return Extremum(value, value, {"C": frozenset(level_set)}, {"method": "max-greedy peeling"})


@ENGINE.optimizer("strong_r")
def optimize_strong_r(D: Digraph, deadline: Deadline, leaders) -> Extremum:
    """strong_r exactly, with the set that is not (strong_r+1)-reachable."""
    found = largest_strong_r(D, leaders, deadline)
    if found is None:
        return Extremum(0, D.n, None, {"stopped": "time limit"})
    return _extremum(found)


@ENGINE.optimizer("tlf_F")
def optimize_tlf_F(D: Digraph, deadline: Deadline, leaders) -> Extremum:
    """tlf_F exactly, with the counterexample at F = tlf_F + 1."""
    found = largest_tlf_F(D, leaders, deadline)
    if found is None:
        return Extremum(-1, D.n, None, {"stopped": "time limit"})
    return _extremum(found)
