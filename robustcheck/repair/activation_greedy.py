"""The greedy activation repair (strong r-robustness and TLF robustness), with its packing lower bound.

Any size; **an upper bound only** unless it meets its bound.
Run the peel (:mod:`robustcheck.engines.peel`); when it stalls, pay for
the unplaced follower that is cheapest to unlock (the fewest or cheapest
arcs from placed nodes, or for TLF from leaders), place it, go on. It
never gets stuck when a repair exists: by union closure the peel of
D + all candidates, run from the current placed set, frees some stalled
node, whose arcs from placed nodes are candidates. Unit costs with every
arc allowed use bucket queues, O(n + m + |A|). Its lower bound is a
packing of disjoint counterexamples of D: each needs arcs into its own
members costing at least its cheapest member fix, and disjoint sets need
disjoint arcs.
"""

from __future__ import annotations

import heapq
import time

from ..engines.base import Deadline
from ..engines.peel import arrays
from ..errors import InternalError
from ..properties import LeaderProperty
from .activation_fixes import _fed_at, _holds, packing_bound
from .outcome import Outcome
from .problem import Arc, Problem

#: The greedy's prune pass (one peel of D + A per added arc) runs while |A| * (n + m) stays below this.
PRUNE_WORK = 5_000_000


def _greedy_uniform(problem: Problem, prop: LeaderProperty, placed_from: frozenset[int]) -> tuple[list[Arc], list[int]]:
    """Bucket-queue greedy for unit costs with every arc allowed: O(n + m + added arcs).

    A node's *deficit* is min(t - count, F+1 - fed) (fed only for TLF): the
    arcs it still needs, from placed nodes or from leaders. Python lists and
    local names in the per-arc loop (this runs on 200,000 nodes); the setup
    and the step that pays for a stalled node are helpers.
    """
    n, base = problem.n, problem.base
    t, f, leaders = prop.threshold, _fed_at(prop), prop.leaders
    A = arrays(problem.D)
    start, targets = A.start.tolist(), A.targets.tolist()
    placed, count, fed = _placed_counts(n, placed_from, leaders, start, targets)
    leader_list = sorted(leaders)
    # fgap[i]: leader arcs i still needs to be leader-fed (TLF); t for strong, so it never binds
    fgap = [t] * n if f is None else [f - fed[i] for i in range(n)]
    buckets, ready, queued = _deficit_buckets(n, t, placed, count, fgap)
    seq = [j for j in range(n) if placed[j]]  # every placed node, in placement order
    order: list[int] = []
    arcs: list[Arc] = []
    remaining = n - len(seq)
    low = 1
    push_ready, record, place = ready.append, order.append, seq.append
    while remaining:
        while ready:
            i = ready.pop()
            placed[i] = 1
            remaining -= 1
            record(i)
            place(i)
            for u in targets[start[i]:start[i + 1]]:
                if not placed[u] and not queued[u]:
                    c = count[u] + 1
                    count[u] = c
                    d = t - c
                    g = fgap[u]
                    if g < d:
                        d = g
                    if d <= 0:
                        queued[u] = 1
                        push_ready(u)
                    else:
                        buckets[d].append(u)
                        if d < low:
                            low = d
        if not remaining:
            break
        i, low = _least_deficit(buckets, max(low, 1), placed, queued, count, fgap, t)
        by_count = t - count[i]
        use_leaders = f is not None and (fgap[i] < by_count or len(seq) - count[i] < by_count)
        need = fgap[i] if use_leaders else by_count
        _pay(arcs, i, need, leader_list if use_leaders else seq, base[i])
        count[i] += need
        if use_leaders:
            fed[i] += need
            fgap[i] -= need
        queued[i] = 1
        ready.append(i)
    return arcs, order


def _placed_counts(n: int, placed_from: frozenset[int], leaders: frozenset[int], start: list[int],
                   targets: list[int]) -> tuple[bytearray, list[int], list[int]]:
    """The placed flags, and each node's in-neighbours among the placed nodes and among the leaders."""
    placed = bytearray(n)
    for j in placed_from:
        placed[j] = 1
    count = [0] * n
    fed = [0] * n
    for j in placed_from:
        is_leader = j in leaders
        for u in targets[start[j]:start[j + 1]]:
            count[u] += 1
            if is_leader:
                fed[u] += 1
    return placed, count, fed


def _deficit_buckets(n: int, t: int, placed: bytearray, count: list[int], fgap: list[int]
                     ) -> tuple[list[list[int]], list[int], bytearray]:
    """The unplaced nodes by deficit (bucket d holds deficit d), the free ones (ready), and the queued flags."""
    buckets: list[list[int]] = [[] for _ in range(t + 1)]
    ready: list[int] = []
    queued = bytearray(n)
    for i in range(n):
        if not placed[i]:
            d = min(t - count[i], fgap[i])
            if d <= 0:
                ready.append(i)
                queued[i] = 1
            else:
                buckets[d].append(i)
    return buckets, ready, queued


def _least_deficit(buckets: list[list[int]], low: int, placed: bytearray, queued: bytearray, count: list[int],
                   fgap: list[int], t: int) -> tuple[int, int]:
    """The unplaced node of smallest deficit, taken from its bucket, and that deficit; stale entries are skipped."""
    while True:
        bucket = buckets[low]
        while bucket:
            b = bucket[-1]
            if placed[b] or queued[b] or min(t - count[b], fgap[b]) != low:
                bucket.pop()
            else:
                break
        if bucket:
            return bucket.pop(), low
        low += 1


def _pay(arcs: list[Arc], i: int, need: int, pool: list[int], Vi: frozenset[int] | set[int]) -> None:
    """Add ``need`` arcs j -> i from ``pool`` (placed nodes, or leaders), skipping i's in-neighbours."""
    got = 0
    for j in pool:
        if j != i and j not in Vi:
            arcs.append((j, i))
            got += 1
            if got == need:
                break
    if got < need:
        raise InternalError("the greedy repair found too few sources (the feasibility check should prevent this)")


def _greedy_general(problem: Problem, prop: LeaderProperty, placed_from: frozenset[int]) -> tuple[list[Arc], list[int]]:
    """Heap greedy for costs or restricted candidates (each node's cheapest unlock refreshed lazily)."""
    return _HeapGreedy(problem, prop, placed_from).run()


class _HeapGreedy:
    """The state of :func:`_greedy_general`: placed nodes, each node's counts, and a heap of unlock costs.

    A node's entry in the heap is current while its ``version`` is; a node whose
    counts changed is ``dirty`` and gets a fresh entry before the next pick.
    """

    def __init__(self, problem: Problem, prop: LeaderProperty, placed_from: frozenset[int]) -> None:
        n, base = problem.n, problem.base
        self.problem, self.n = problem, n
        self.t, self.f, self.leaders = prop.threshold, _fed_at(prop), prop.leaders
        self.out = problem.D.out_neighbors
        self.cand_out: list[list[int]] = [[] for _ in range(n)]
        for j, i in problem.arcs:
            self.cand_out[j].append(i)
        self.placed = set(placed_from)
        self.count = [len(base[i] & self.placed) for i in range(n)]
        self.fed = [len(base[i] & self.leaders) for i in range(n)]
        self.order: list[int] = []
        self.arcs: list[Arc] = []
        self.version = [0] * n
        self.heap: list[tuple[float, int, int]] = []
        self.dirty = {i for i in range(n) if i not in self.placed}
        self.ready = [i for i in range(n) if i not in self.placed and self.free(i)]
        self.in_ready = set(self.ready)

    def unlock(self, i: int) -> tuple[float, list[Arc]] | None:
        """The cheapest arcs that free i: from placed nodes, or (TLF) from leaders; None if none do."""
        options = []
        placed, leaders = self.placed, self.leaders
        found = self.problem.cheapest_into(i, self.t - self.count[i], lambda j: j in placed)
        if found is not None:
            options.append(found)
        if self.f is not None:
            found = self.problem.cheapest_into(i, self.f - self.fed[i], lambda j: j in leaders)
            if found is not None:
                options.append(found)
        return min(options, key=lambda o: o[0]) if options else None

    def free(self, i: int) -> bool:
        return self.count[i] >= self.t or (self.f is not None and self.fed[i] >= self.f)

    def run(self) -> tuple[list[Arc], list[int]]:
        placed, n = self.placed, self.n
        while len(placed) < n:
            self._place_ready()
            if len(placed) == n:
                break
            self._refresh()
            i = self._cheapest_stalled()
            found = self.unlock(i)
            assert found is not None
            for j, _ in found[1]:
                self.count[i] += 1
                if j in self.leaders:
                    self.fed[i] += 1
            self.arcs.extend(found[1])
            self.in_ready.add(i)
            self.ready.append(i)
        return self.arcs, self.order

    def _place_ready(self) -> None:
        """Place every free node, and the nodes that become free as they are placed."""
        placed, ready, in_ready, dirty, count = self.placed, self.ready, self.in_ready, self.dirty, self.count
        free, out, cand_out = self.free, self.out, self.cand_out
        while ready:
            i = ready.pop()
            placed.add(i)
            self.order.append(i)
            dirty.discard(i)
            for u in out[i]:
                if u not in placed:
                    count[u] += 1
                    dirty.add(u)
                    if u not in in_ready and free(u):
                        in_ready.add(u)
                        ready.append(u)
            for u in cand_out[i]:
                if u not in placed:
                    dirty.add(u)

    def _refresh(self) -> None:
        """A fresh heap entry for every dirty stalled node."""
        for i in self.dirty:
            if i in self.placed or i in self.in_ready:
                continue
            found = self.unlock(i)
            self.version[i] += 1
            if found is not None:
                heapq.heappush(self.heap, (found[0], self.version[i], i))
        self.dirty.clear()

    def _cheapest_stalled(self) -> int:
        """The stalled node cheapest to unlock (stale heap entries are skipped)."""
        while True:
            if not self.heap:
                raise InternalError("the greedy repair is stuck (the feasibility check should prevent this)")
            _, v, i = heapq.heappop(self.heap)
            if i not in self.placed and i not in self.in_ready and v == self.version[i]:
                return i


def greedy_order(problem: Problem, prop: LeaderProperty, deadline: Deadline,
                 prune: bool = True) -> tuple[list[Arc], list[int] | None]:
    """The greedy repair's arcs (module docstring), pruned while the work stays small, and the order in
    which it placed the followers: an order certificate of D + arcs (each node was placed once it had
    its t in-neighbours among the leaders and the nodes placed before it, new arcs included, or was
    leader-fed). None after a prune pass that dropped arcs (the caller then decides D + arcs afresh).
    """
    if problem.implicit_unit:
        arcs, order = _greedy_uniform(problem, prop, prop.leaders)
    else:
        arcs, order = _greedy_general(problem, prop, prop.leaders)
    certificate: list[int] | None = order
    if prune and arcs and len(arcs) * (problem.n + problem.D.arc_count) <= PRUNE_WORK:
        keep = list(arcs)
        for a in sorted(arcs, key=lambda a: -problem.arc_cost(a)):
            if deadline.expired():
                break
            trial = [b for b in keep if b != a]
            if _holds(problem, prop, trial):
                keep = trial
        if len(keep) < len(arcs):
            certificate = None
        arcs = keep
    return arcs, certificate


def greedy_arcs(problem: Problem, prop: LeaderProperty, deadline: Deadline, prune: bool = True) -> list[Arc]:
    """The arcs of :func:`greedy_order`."""
    return greedy_order(problem, prop, deadline, prune)[0]


def greedy(problem: Problem, prop: LeaderProperty, deadline: Deadline, *, largest: frozenset[int] | None = None,
           bound: bool = True) -> Outcome:
    """The greedy repair, with the packing lower bound (an upper bound only unless the two meet)."""
    started = time.perf_counter()
    arcs, order = greedy_order(problem, prop, deadline)
    greedy_seconds = time.perf_counter() - started
    cost = problem.total(arcs)
    started = time.perf_counter()
    lower, packed = packing_bound(problem, prop, largest, deadline) if bound else (0.0, [])
    bound_seconds = time.perf_counter() - started
    optimal = lower >= cost  # both exact sums of whole units, as the nearest floats (monotone)
    proof = (f"a packing of {len(packed)} disjoint counterexample(s) of D, each needing its own arcs, proves "
             f"cost >= {lower:g}") if packed else "none (no packing computed)"
    return Outcome(status="optimal" if optimal else "upper-bound", arcs=arcs, lower=min(lower, cost), proof=proof,
                   proof_kind="packing of disjoint counterexamples", method="greedy (peel and pay to unlock)",
                   engine="peel", cuts=[{"C": C} for C in packed], order=order,
                   stats={"greedy seconds": round(greedy_seconds, 3), "bound seconds": round(bound_seconds, 3),
                          "packed counterexamples": len(packed)})
