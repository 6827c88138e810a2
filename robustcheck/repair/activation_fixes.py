"""What it costs to defuse one counterexample, the packing lower bound, and checks of a candidate repair.

Shared by the three activation repairs (:mod:`.activation`): the greedy's
lower bound is :func:`packing_bound`; every method checks D + arcs with
:func:`_holds` and drops free arcs that are not needed with :func:`_drop_free`.
"""

from __future__ import annotations

import math

from ..engines.base import Deadline
from ..engines.peel import peel_property
from ..leaders.oracle import Oracle
from ..properties import LeaderProperty
from .problem import Arc, Problem, with_arcs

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


def _holds(problem: Problem, prop: LeaderProperty, arcs: list[Arc]) -> bool:
    _, rest = peel_property(with_arcs(problem.D, arcs), prop)
    return not rest



def _drop_free(problem: Problem, prop: LeaderProperty, arcs: list[Arc]) -> list[Arc]:
    keep = list(arcs)
    for a in [a for a in arcs if problem.arc_cost(a) == 0]:
        trial = [b for b in keep if b != a]
        if _holds(problem, prop, trial):
            keep = trial
    return keep

