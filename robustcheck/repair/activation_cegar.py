r"""The exact activation repair by counterexample-guided search.

Small graphs; exact.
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
"""

from __future__ import annotations

import time

from ..engines.base import Deadline
from ..errors import InternalError
from ..leaders.oracle import Oracle
from ..properties import LeaderProperty
from .activation_fixes import _drop_free, _fed_at, _holds, _leader_degree
from .activation_greedy import greedy_arcs
from .master import MasterLoop, make_master
from .outcome import Outcome
from .problem import Arc, Problem, with_arcs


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
