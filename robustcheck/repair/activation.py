r"""Repair for strong r-robustness and TLF robustness: arcs that let the activation from L reach everyone.

Both properties hold iff the followers V \ L have an order certificate
(docs/definitions.md, *Order certificates*): each i has t in-neighbours among
L and the nodes before it (strong: t = r; TLF: t = 2F+1, unless i has F+1
leader in-neighbours). An added arc j -> i only enters i's own requirement,
and only if j is a leader or placed before i; arcs into leaders never help.
So a repair is an order plus, per node, the arcs covering its deficit from
the nodes before it. Repair is NP-hard even with unit costs and every arc
allowed (from a digraph H, followers H and r = Δ_in(H) leaders without
out-arcs: the cost of an order is r|V(H)| minus the arcs of H it runs
forward, so a cheapest repair is a maximum acyclic subgraph).

Monotonicity (docs/definitions.md, *Monotonicity* 4 and 5): adding arcs or
leaders never creates a counterexample C (|V_i \ C| and |V_i ∩ L| only
grow). So a repair exists iff D + all candidates has the property, and every
cut below holds for every repair.

Methods
-------
:func:`greedy` (any size; **an upper bound only** unless it meets its bound)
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
:func:`exact_cegar` (small graphs; exact)
    A master over the candidate arcs into followers (:mod:`.master`, SAT for
    integer costs) with one cut per counterexample C of some D + A_t:
    ``some i in C gets d(C,i) = t - |V_i \ C| new in-neighbours from outside
    C, or (TLF) F+1 - |V_i ∩ L| new leader in-neighbours``. *Valid*: D + A*
    has the property, so C (a counterexample of D by monotonicity) is not one
    of D + A*: some member reaches or is leader-fed there, which is exactly
    one disjunct, counted from D. *Cuts off* A_t: C is a counterexample of
    D + A_t, so no disjunct holds for x = A_t. The peel gives the largest
    counterexample, shrunk to a minimal one (:class:`~robustcheck.leaders.oracle.Oracle`),
    and disjoint ones in the rest. The loop ends (D has finitely many
    counterexamples, none returns); the master's proof is the lower bound.
:func:`exact_order` (small graphs; exact; also new leaders)
    The order formulation as a MILP (HiGHS): positions p_i, "j before i"
    b_ji, arcs x_ji <= b_ji from followers, each follower's t counted
    in-arcs (or leader-fed), and optionally new leaders y_i at a cost (the
    leader/arc mix). Any solution sorted by p is an order certificate of
    D + A; a repair's peel order gives a solution of no greater cost.
"""

from __future__ import annotations

import heapq
import math
import time
from collections.abc import Mapping
from dataclasses import replace
from typing import Any

from ..engines.base import Deadline
from ..engines.peel import arrays, peel_property
from ..engines.solvers import milp_backend, new_variable, solve_milp
from ..errors import InternalError
from ..leaders.oracle import Oracle
from ..properties import LeaderProperty
from .master import MasterLoop, make_master
from .outcome import Outcome
from .problem import Arc, Problem, scale_costs, with_arcs

__all__ = ["greedy", "exact_cegar", "exact_order", "packing_bound", "PRUNE_WORK"]

#: The greedy's prune pass (one peel of D + A per added arc) runs while |A| * (n + m) stays below this.
PRUNE_WORK = 5_000_000

#: Counterexamples are shrunk to minimal ones for the packing bound (one peel per member) while
#: |C| * (n + m) stays below this.
MINIMISE_WORK = 5_000_000


def _fed_at(prop: LeaderProperty) -> int | None:
    return prop.fed_at


def _leader_degree(problem: Problem, prop: LeaderProperty, i: int) -> int:
    return len(problem.base[i] & prop.leaders)


# -- the lower bound ----------------------------------------------------------------------

def fix_cost(problem: Problem, prop: LeaderProperty, i: int, C: frozenset[int]) -> float:
    """The cost in whole units (problem.scale_costs) of the cheapest arcs that stop C (containing i)
    being a counterexample through i (inf if none): exact integers, so the packing bound is exact."""
    t, f, base, L = prop.threshold, _fed_at(prop), problem.base, prop.leaders
    best = math.inf
    outside = len(base[i] - C)
    if problem.implicit_unit:
        need = t - outside
        if need <= (problem.n - len(C)) - outside:
            best = float(max(need, 0))
        if f is not None:
            fed = len(base[i] & L)
            if f - fed <= len(L) - fed:
                best = min(best, float(max(f - fed, 0)))
        return best
    found = problem.cheapest_into(i, t - outside, lambda j: j not in C)
    if found is not None:
        best = problem.total_units(found[1])
    if f is not None:
        found = problem.cheapest_into(i, f - len(base[i] & L), lambda j: j in L)
        if found is not None:
            best = min(best, problem.total_units(found[1]))
    return best


def _cheapest_fix(problem: Problem, prop: LeaderProperty, C: frozenset[int]) -> float:
    """min over the members i of C of fix_cost(i, C) (units), stopping at 1 with unit costs (no fix is cheaper)."""
    best = math.inf
    floor = 1.0 if problem.uniform else 0.0
    for i in C:
        best = min(best, fix_cost(problem, prop, i, C))
        if best <= floor:
            break
    return best


def packing_bound(problem: Problem, prop: LeaderProperty, largest: frozenset[int] | None,
                  deadline: Deadline) -> tuple[float, list[frozenset[int]]]:
    """A packing of disjoint counterexamples of D, and the lower bound it proves.

    Each counterexample C of D needs, in every repair, arcs into one of its
    own members enough to defuse C (from outside C, or from leaders), costing
    at least ``min_{i in C} fix_cost(i, C)``; arcs into disjoint sets are
    distinct, so the costs add up. Singletons {i} first (a follower with too
    few in-neighbours), then the largest counterexample of the rest, shrunk
    to a minimal one while small, repeatedly. ``largest`` (the before
    verdict's counterexample, the largest of D) saves the first peel. The
    bound is summed in whole units (exact) and returned as a cost.
    """
    D, L, t, f = problem.D, prop.leaders, prop.threshold, _fed_at(prop)
    total: float = 0
    packed: list[frozenset[int]] = []
    taken: set[int] = set()
    for i in range(problem.n):
        if i in L:
            continue
        if len(problem.base[i]) < t and (f is None or len(problem.base[i] & L) < f):
            single = frozenset({i})
            total += fix_cost(problem, prop, i, single)
            packed.append(single)
            taken.add(i)
    oracle: Oracle | None = None
    while not deadline.expired():
        K: list[int]
        if not taken and largest is not None and not packed:
            K = sorted(largest)
        else:
            if oracle is None:
                oracle = Oracle(D, prop)
            K = oracle.largest_within(L, [i for i in range(problem.n) if i not in L and i not in taken])
        if not K:
            break
        C = list(K)
        small = len(C) * (problem.n + D.arc_count) <= MINIMISE_WORK
        if small:
            oracle = oracle or Oracle(D, prop)
            C = oracle.minimal(L, C, deadline)
        Cs = frozenset(C)
        total += _cheapest_fix(problem, prop, Cs)
        packed.append(Cs)
        taken |= Cs
        if not small:
            break  # a large counterexample: one is all the bound gets at this size
    return (total if math.isinf(total) else problem.cost_of_units(int(total))), packed


# -- greedy -----------------------------------------------------------------------------------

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


def _holds(problem: Problem, prop: LeaderProperty, arcs: list[Arc]) -> bool:
    _, rest = peel_property(with_arcs(problem.D, arcs), prop)
    return not rest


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


# -- exact: counterexample-guided search ------------------------------------------------------

def _fed_need(problem: Problem, prop: LeaderProperty, C: frozenset[int]) -> dict[int, int] | None:
    f = _fed_at(prop)
    if f is None:
        return None
    return {i: f - _leader_degree(problem, prop, i) for i in C}


def _counterexamples(problem: Problem, prop: LeaderProperty, current: list[Arc], deadline: Deadline
                     ) -> list[frozenset[int]]:
    """Disjoint minimal counterexamples of D + current (empty when it has the property)."""
    G = with_arcs(problem.D, current)
    oracle = Oracle(G, prop)
    L = prop.leaders
    _, K = oracle.holds(L)
    found = []
    remaining = [i for i in range(problem.n) if i not in L]
    while K:
        C = oracle.minimal(L, K, deadline)
        if not oracle.is_counterexample(L, C):
            raise InternalError("a minimal counterexample does not check against the definitions")
        Cs = frozenset(C)
        found.append(Cs)
        remaining = [i for i in remaining if i not in Cs]
        K = oracle.largest_within(L, remaining) if not deadline.expired() else []
    return found


def exact_cegar(problem: Problem, prop: LeaderProperty, deadline: Deadline, *, upper_arcs: list[Arc],
                master_name: str = "auto") -> Outcome:
    """The cheapest repair by cuts from peel counterexamples (module docstring); ``upper_arcs`` is a
    valid repair (the greedy's) to start from."""
    L, t, n = prop.leaders, prop.threshold, problem.n
    arcs = [a for a in problem.arcs if a[1] not in L]
    master = make_master(problem, arcs, master_name)
    cut_sets: list[frozenset[int]] = []
    seen: set[frozenset[int]] = set()

    def cut(C: frozenset[int]) -> None:
        if C in seen:
            return
        seen.add(C)
        cut_sets.append(C)
        if not master.add_set_cut(C, t, _fed_need(problem, prop, C), L):
            raise InternalError("a counterexample that no candidate arc can defuse, after the feasibility check")

    f = _fed_at(prop)
    for i in range(n):  # singletons up front: a follower with too few in-neighbours
        if i not in L and len(problem.base[i]) < t and (f is None or _leader_degree(problem, prop, i) < f):
            cut(frozenset({i}))
    loop = MasterLoop(master, upper_arcs)
    peel_seconds = 0.0
    try:
        for C in _counterexamples(problem, prop, [], deadline):
            cut(C)
        while not deadline.expired():
            current = loop.ask(deadline, len(cut_sets))
            if current is None:
                break
            current.sort()
            started = time.perf_counter()
            found = _counterexamples(problem, prop, current, deadline)
            peel_seconds += time.perf_counter() - started
            if not found:
                if loop.verified(current, len(cut_sets)):
                    break
                continue
            for C in found:
                cut(C)
            # Completion: the greedy from D + current gives a repair containing it (an upper bound).
            extra = greedy_arcs(Problem(with_arcs(problem.D, current), _rest(problem, current),
                                        _rest_costs(problem, current)), prop, deadline)
            trial = _prune(problem, prop, current + extra, deadline)
            if loop.improve(trial):
                break
    finally:
        lower = loop.finish(deadline)
    for C in cut_sets:
        if not prop.is_counterexample(problem.D, {"C": C}):
            raise InternalError("a cut's set is not a counterexample of the original graph")
    status, proof, kind, best = loop.status, loop.proof, loop.kind, loop.best
    return Outcome(status=status, arcs=sorted(_drop_free(problem, prop, best)), lower=lower, proof=proof,
                   proof_kind=kind,
                   method=f"exact: counterexample-guided search ({master.backend} master, peel oracle)",
                   master=master.backend, engine="peel", cuts=[{"C": C} for C in cut_sets],
                   stats={"iterations": loop.iterations, "cuts": len(cut_sets), "master seconds": round(loop.seconds, 3),
                          "oracle seconds": round(peel_seconds, 3)})


def _rest(problem: Problem, current: list[Arc]) -> list[Arc]:
    chosen = set(current)
    return [a for a in problem.arcs if a not in chosen]


def _rest_costs(problem: Problem, current: list[Arc]) -> dict[Arc, float]:
    return {a: problem.arc_cost(a) for a in _rest(problem, current)}


def _prune(problem: Problem, prop: LeaderProperty, arcs: list[Arc], deadline: Deadline) -> list[Arc]:
    keep = list(arcs)
    for a in sorted(arcs, key=lambda a: (-problem.arc_cost(a), a)):
        if deadline.expired():
            break
        trial = [b for b in keep if b != a]
        if _holds(problem, prop, trial):
            keep = trial
    return keep


def _drop_free(problem: Problem, prop: LeaderProperty, arcs: list[Arc]) -> list[Arc]:
    keep = list(arcs)
    for a in [a for a in arcs if problem.arc_cost(a) == 0]:
        trial = [b for b in keep if b != a]
        if _holds(problem, prop, trial):
            keep = trial
    return keep


# -- exact: the order MILP (and new leaders) ------------------------------------------------------

def exact_order(problem: Problem, prop: LeaderProperty, deadline: Deadline, *,
                leader_cost: Mapping[int, float] | None = None, upper_arcs: list[Arc] | None = None,
                backend: str = "auto") -> Outcome:
    """The cheapest arcs (and, with ``leader_cost``, new leaders) by the order formulation (module docstring).

    ``leader_cost`` maps each follower that may become a leader to its cost.
    Variables: x for candidate arcs into followers; positions p_i in [0, M];
    b_ji ("j before i": p_j + 1 <= p_i + M (1 - b_ji)) for every existing or
    candidate arc between followers; a candidate arc from a follower counts
    only if placed before (x_ji <= b_ji: an optimal repair never pays for an
    arc that does not count). Each follower needs t counted in-arcs, or is
    leader-fed (TLF: z_i), or becomes a leader (y_i): its row is multiplied
    by 1 - z_i - y_i. New leaders can go first, so their arcs count through
    b; for TLF their arcs feed through u_ji <= y_j (and <= x_ji for new
    arcs). The valid row |L| + Σ y >= min(n, t or F+1) (the first follower in
    any order needs that many leader in-neighbours) makes the mix fast.
    """
    import pulp

    n, base, L = problem.n, problem.base, prop.leaders
    t, f = prop.threshold, _fed_at(prop)
    followers = [i for i in range(n) if i not in L]
    fset = set(followers)
    M = len(followers) + 1
    model = pulp.LpProblem("repair_order", pulp.LpMinimize)
    counter = [0]

    def var(prefix: str, cat: str = "Binary", high: float = 1) -> Any:
        counter[0] += 1
        return new_variable(model, f"{prefix}{counter[0]}", 0, high, cat)

    def row(expr: Any) -> None:
        counter[0] += 1
        model.addConstraint(expr, f"r{counter[0]}")

    x = {a: var("x") for a in problem.arcs if a[1] in fset}
    lc = dict(leader_cost or {})
    y = {i: var("y") for i in followers if i in lc}
    # The objective is in whole units, the arcs' and the new leaders' costs scaled together exactly
    # (problem.scale_costs), so no solver tolerance exceeds the difference between two repairs.
    unit, units = scale_costs([problem.arc_cost(a) for a in x] + list(lc.values()) + [1.0])

    def weight(a: Arc) -> int:
        return units[problem.arc_cost(a)]

    def in_units(arcs: list[Arc], new: list[int]) -> int:
        return sum(weight(a) for a in arcs) + sum(units[lc[i]] for i in new)

    def as_cost(whole: int) -> float:
        return float(whole * unit)

    model += (pulp.lpSum(weight(a) * v for a, v in x.items())
              + pulp.lpSum(units[lc[i]] * v for i, v in y.items()))
    if y:
        row(pulp.lpSum(y.values()) >= min(n, t if f is None else f) - len(L))
    p = {i: var("p", "Continuous", M) for i in followers}
    b: dict[Arc, Any] = {}

    def before(j: int, i: int) -> Any:
        if (j, i) not in b:
            b[(j, i)] = var("b")
            row(p[j] + 1 <= p[i] + M * (1 - b[(j, i)]))
            if (i, j) in b:
                row(b[(j, i)] + b[(i, j)] <= 1)
        return b[(j, i)]

    for i in followers:
        counted: list[Any] = []
        const = 0
        for j in base[i]:
            if j in L:
                const += 1
            else:
                counted.append(before(j, i))
        for _, j in problem.cand_in[i]:
            if (j, i) not in x:
                continue
            if j not in L:
                row(x[(j, i)] <= before(j, i))
            counted.append(x[(j, i)])
        exempt: list[Any] = [y[i]] if i in y else []
        if f is not None:
            fed_terms = [x[(j, i)] for _, j in problem.cand_in[i] if j in L and (j, i) in x]
            fed_const = len(base[i] & L)
            for j in base[i]:
                if j in y:
                    u = var("u")
                    row(u <= y[j])
                    fed_terms.append(u)
            for _, j in problem.cand_in[i]:
                if j in y and (j, i) in x:
                    w = var("w")
                    row(w <= y[j])
                    row(w <= x[(j, i)])
                    fed_terms.append(w)
            if fed_const >= f:
                continue  # leader-fed already
            if fed_terms and fed_const + len(fed_terms) >= f:
                z = var("z")
                row(f * z <= fed_const + pulp.lpSum(fed_terms))
                exempt.append(z)
        total = const + pulp.lpSum(counted)
        row(total >= t * (1 - pulp.lpSum(exempt)) if exempt else total >= t)
    if upper_arcs is not None:
        row(pulp.lpSum(weight(a) * v for a, v in x.items())
            + pulp.lpSum(units[lc[i]] * v for i, v in y.items()) <= in_units(upper_arcs, []))
    started = time.perf_counter()
    answer = solve_milp(model, milp_backend(backend), deadline, integral=True)
    seconds = time.perf_counter() - started
    stats = {"variables": len(model.variables()), "constraints": model.numConstraints(),
             "solver seconds": round(seconds, 3)}
    method = "exact: order MILP" + (" with new leaders" if y else "") + f" ({milp_backend(backend)})"
    if answer.state == "infeasible":
        return Outcome(status="impossible", arcs=None, lower=0.0, proof="the order MILP is infeasible",
                       proof_kind="solver proof of infeasibility", method=method, master=milp_backend(backend),
                       reason="the solver proved that no order, arcs and new leaders meet the requirements",
                       stats=stats)
    def proved(bound: float | None) -> int:
        """The solver's bound on the objective, as the whole number of units it proves."""
        if bound is None or not math.isfinite(bound):
            return 0
        return max(0, math.ceil(bound - 1e-6))

    if not answer.has_point:
        lower = as_cost(proved(answer.bound))
        return Outcome(status="unknown", arcs=None if upper_arcs is None else list(upper_arcs), lower=lower,
                       proof="the solver's dual bound when the limit stopped it", proof_kind="MILP dual bound",
                       method=method, master=milp_backend(backend), stats=stats)
    arcs = sorted(a for a, v in x.items() if (v.value() or 0) > 0.5)
    added = sorted(i for i, v in y.items() if (v.value() or 0) > 0.5)
    whole = in_units(arcs, added)
    bound = answer.objective if answer.state == "optimal" and answer.bound is None else answer.bound
    lower_units = whole if bound is None else min(whole, proved(bound))
    optimal = answer.state == "optimal" and lower_units >= whole  # exact: the choice meets the bound
    if upper_arcs is not None and in_units(upper_arcs, []) < whole:  # keep the better repair
        arcs, added, whole = sorted(upper_arcs), [], in_units(upper_arcs, [])
    value, lower = as_cost(whole), as_cost(lower_units)
    arcs = _drop_free(problem, replace(prop, leaders=L | frozenset(added)), arcs)
    return Outcome(status="optimal" if optimal else "unknown", arcs=arcs, lower=min(lower, value),
                   proof=(f"the solver ({milp_backend(backend)}) proved the order MILP's optimum {value:g}" if optimal
                          else "the solver's dual bound when the limit stopped it"),
                   proof_kind="MILP optimum" if optimal else "MILP dual bound", method=method,
                   master=milp_backend(backend), leaders_added=added if y else None, stats=stats)
