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
    local names in the per-arc loop (this runs on 200,000 nodes).
    """
    n, base = problem.n, problem.base
    t, f, leaders = prop.threshold, _fed_at(prop), prop.leaders
    A = arrays(problem.D)
    start, targets = A.start.tolist(), A.targets.tolist()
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
    leader_list = sorted(leaders)
    # fgap[i]: leader arcs i still needs to be leader-fed (TLF); t for strong, so it never binds
    fgap = [t] * n if f is None else [f - fed[i] for i in range(n)]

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
        if low < 1:
            low = 1
        while True:  # the unplaced node of smallest deficit; stale entries are skipped
            bucket = buckets[low]
            while bucket:
                b = bucket[-1]
                if placed[b] or queued[b] or min(t - count[b], fgap[b]) != low:
                    bucket.pop()
                else:
                    break
            if bucket:
                break
            low += 1
        i = bucket.pop()
        by_count = t - count[i]
        use_leaders = f is not None and (fgap[i] < by_count or len(seq) - count[i] < by_count)
        need = fgap[i] if use_leaders else by_count
        pool = leader_list if use_leaders else seq
        got = 0
        Vi = base[i]
        for j in pool:
            if j != i and j not in Vi:
                arcs.append((j, i))
                got += 1
                if got == need:
                    break
        if got < need:
            raise InternalError("the greedy repair found too few sources (the feasibility check should prevent this)")
        count[i] += need
        if use_leaders:
            fed[i] += need
            fgap[i] -= need
        queued[i] = 1
        ready.append(i)
    return arcs, order


def _greedy_general(problem: Problem, prop: LeaderProperty, placed_from: frozenset[int]) -> tuple[list[Arc], list[int]]:
    """Heap greedy for costs or restricted candidates (each node's cheapest unlock refreshed lazily)."""
    n, base = problem.n, problem.base
    t, f, leaders = prop.threshold, _fed_at(prop), prop.leaders
    out = problem.D.out_neighbors
    cand_out: list[list[int]] = [[] for _ in range(n)]
    for j, i in problem.arcs:
        cand_out[j].append(i)
    placed = set(placed_from)
    count = [len(base[i] & placed) for i in range(n)]
    fed = [len(base[i] & leaders) for i in range(n)]
    order: list[int] = []
    arcs: list[Arc] = []
    version = [0] * n
    heap: list[tuple[float, int, int]] = []
    dirty = {i for i in range(n) if i not in placed}

    def unlock(i: int) -> tuple[float, list[Arc]] | None:
        options = []
        found = problem.cheapest_into(i, t - count[i], lambda j: j in placed)
        if found is not None:
            options.append(found)
        if f is not None:
            found = problem.cheapest_into(i, f - fed[i], lambda j: j in leaders)
            if found is not None:
                options.append(found)
        return min(options, key=lambda o: o[0]) if options else None

    def free(i: int) -> bool:
        return count[i] >= t or (f is not None and fed[i] >= f)

    ready = [i for i in range(n) if i not in placed and free(i)]
    in_ready = set(ready)
    while len(placed) < n:
        while ready:
            i = ready.pop()
            placed.add(i)
            order.append(i)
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
        if len(placed) == n:
            break
        for i in dirty:
            if i in placed or i in in_ready:
                continue
            found = unlock(i)
            version[i] += 1
            if found is not None:
                heapq.heappush(heap, (found[0], version[i], i))
        dirty.clear()
        while True:
            if not heap:
                raise InternalError("the greedy repair is stuck (the feasibility check should prevent this)")
            _, v, i = heapq.heappop(heap)
            if i not in placed and i not in in_ready and v == version[i]:
                break
        found = unlock(i)
        assert found is not None
        for j, _ in found[1]:
            count[i] += 1
            if j in leaders:
                fed[i] += 1
        arcs.extend(found[1])
        in_ready.add(i)
        ready.append(i)
    return arcs, order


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
