r"""Exact repair for r-robustness and (r,s)-robustness by counterexample-guided search.

A *master* (:mod:`.master`) chooses candidate arcs x_ji (1 = add j -> i); the
verification engine (:func:`robustcheck.api.decide`, engine ``sat``) decides
the repaired graph D + A; each counterexample pair becomes a *cut* that every
repair satisfies and the current choice does not. Definitions as in
docs/definitions.md, *r-robustness* and *(r,s)-robustness*.

Monotonicity
------------
Let D' = D + A, so V'_i ⊇ V_i and |V'_i \ S| >= |V_i \ S| for every S and i
(docs/definitions.md, *Monotonicity* 5).

* r-robust: if (S1, S2) is a counterexample of D', every i in S_k has
  |V_i \ S_k| <= |V'_i \ S_k| < r, so it is a counterexample of D.
* (r,s): X_S^r(D) ⊆ X_S^r(D'); a counterexample of D' fails (a), (b) and
  (c) with the larger sets X', so it fails them with the smaller X: it is a
  counterexample of D.

Hence CE(D + A) ⊆ CE(D): a repair must *defuse* every counterexample of D,
a finite covering problem; a repair exists iff D + (all candidates) has the
property (otherwise the pair that survives all candidates is the proof); and
every cut below, though found on some D + A_t, is a statement about a
counterexample of D itself, valid for every repair.

The cut
-------
For a set S met in a counterexample and i in S, counted **in D**:
d(S,i) = r - |V_i \ S| (how many new in-neighbours from outside S node i
still needs) and O(S,i) = {j not in S : (j, i) a candidate}. Candidates are
not arcs of D, so for any repair A

    (★)  i ∈ X_S^r(D + A)  ⟺  Σ_{j ∈ O(S,i)} x_ji >= d(S,i).

The master has a member indicator m[S,i] with d(S,i) m[S,i] <= Σ_{O(S,i)} x_ji
(m ≡ 1 when d <= 0, ≡ 0 when d > |O(S,i)|), shared by every cut mentioning
S. By (★), m[S,i] = 1 only if i ∈ X_S^r(D + A): m under-estimates X, and
the true indicator always satisfies its row.

*r-robust cut* for a counterexample (S1, S2) of D + A_t:
rho[S1] + rho[S2] >= 1 with 0 <= rho[S] <= Σ_{i ∈ S} m[S,i] ("S1 or S2
becomes r-reachable").

*(r,s) cut*: full[S1] or full[S2] or at least s of the m[S1,·], m[S2,·]
are 1, where full[S] <= m[S,i] for every member ("all of S1 reaches", "all
of S2 reaches", "s members of S1 ∪ S2 reach": (a), (b), (c)).

*Validity* (every repair A* satisfies every cut). Set every m to its true
indicator, rho[S] = min(1, Σ m[S,·]), full[S] = [S ⊆ X_S^r(D + A*)]. The rows
of m hold by (★). D + A* is r-robust, so of the nonempty disjoint S1, S2 one
is r-reachable there: some member has m = 1, so that rho is 1. Likewise
D + A* is (r,s)-robust, so the pair meets (a) (full[S1] = 1), (b), or (c)
(Σ m = |X'_1| + |X'_2| >= s). ∎

*Cut-off* (the current A_t violates it). (S1, S2) is a counterexample of
D + A_t. For r-robust no member of S1 ∪ S2 is in X there, so with x = A_t
every m of the pair is 0 (m under-estimates X) and both rho are 0. For
(r,s): not (a) and not (b) leave a member outside X in each set, whose m is
0, so both full are 0; and Σ m <= |X_1| + |X_2| <= s - 1. ∎ Conversely any x
meeting a cut defuses its pair: the cut is exactly "(S1, S2) is no
counterexample of D + A".

*Stronger variants*, each a counterexample of D + A_t and so as valid:

* **Degree cuts** (up front; docs/definitions.md, *Degree bounds*): for
  r >= 2 and |V_i| < r, ({i}, V \ {i}) is a counterexample of D whose second
  set can never reach, so its cut is the row Σ_j x_ji >= r - |V_i|.
* **Grown pairs**: add outside nodes to S2 (then S1), and the other way
  round, while the pair stays a counterexample; a partner that can never be
  fixed turns the cut into "S1 must become reachable".
* **Shrunk pairs**: drop members while the pair stays a counterexample
  (fewer, smaller disjuncts).

Symmetry (circulants with every arc allowed at cost 1)
-------------------------------------------------------
An automorphism σ of D that maps candidates to candidates of the same cost
maps counterexamples of D to counterexamples of D and repairs to repairs of
the same cost. So (i) the image of every cut under σ is a valid cut (the
*orbit cuts*), and (ii) the SAT master may keep only choices x with
x <=lex σ(x) for every such σ (*lex-leader* constraints): the lex-least
member of the orbit of an optimal repair meets all of them, so the optimum
is unchanged, and the master stays a relaxation of "valid and lex-leader".
The symmetries used are the rotations (and, undirected, the reflections) of
a circulant in file order, each checked to be an automorphism.

Termination and bounds
----------------------
Every pair the oracle returns is a counterexample of D; once its cut is in,
every later choice defuses it, so no pair comes back, and D has at most 3^n
pairs: the loop ends. The master is a relaxation (every repair satisfies
every cut), so its proved optimum (SAT: "cost <= k - 1" is UNSAT; HiGHS: its
optimum or dual bound) is a lower bound on the cheapest repair; with the
cutoff "cost <= best - 1" (integer costs) an infeasible master proves the
best repair optimal. The upper bound is always a repaired graph the engine
proved robust. A greedy *completion* after each master solve (fix the pair
cheaply, ask again, until the graph holds; then drop arcs that are not
needed) gives more cuts per solve and upper bounds before the proof.
"""

from __future__ import annotations

import time
from collections.abc import Iterable
from typing import Any

from ..api import check
from ..definitions import outside_in_degree
from ..engines.base import Deadline
from ..errors import InternalError
from ..graph import Digraph
from ..pairs import refutes, shrink_pair
from ..properties import PairProperty
from .master import Master, MasterLoop, make_master
from .oracle import WarmPairOracle
from .outcome import Outcome
from .problem import Arc, Problem, with_arcs

__all__ = ["repair_pairs", "PairOracle", "oracle_engine", "grow_pair"]

Pair = tuple[frozenset[int], frozenset[int]]


#: With symmetries (:func:`symmetries`), every image of a cut under them is a cut too: an automorphism
#: maps counterexamples of D to counterexamples of D (C_16(±1..±3) to 4-robust: optimal in 44 s with
#: them, 8..12 after 45 s without).
ORBIT_CUTS = True

#: r-robust with the SAT engine: one warm formula over D + every candidate answers every oracle call
#: (:mod:`.oracle`), instead of a fresh formula per repaired graph.
WARM_ORACLE = True

#: ... up to this many candidate arcs: its formula has about six clauses and two totalizer inputs per
#: candidate and is written in Python at 8,000-22,000 arcs a second (G(100, 0.3) with every arc
#: allowed, 6,930 arcs: 0.9 s), before the deadline is first looked at; above, the fresh formula per
#: graph, which grows only with the arcs of D + A.
WARM_MAX_ARCS = 20_000


def oracle_engine(n: int) -> str:
    """The engine that decides each repaired graph: SAT (milliseconds per call at n = 20..30)."""
    return "sat"


class PairOracle:
    """D + A decided by :func:`robustcheck.api.decide` (counterexamples re-checked there), timed."""

    def __init__(self, problem: Problem, prop: PairProperty, engine: str) -> None:
        self.problem, self.prop, self.engine = problem, prop, engine
        self.calls = 0
        self.seconds = 0.0

    def __call__(self, arcs: Iterable[Arc], deadline: Deadline) -> Pair | str | None:
        """None when D + arcs holds, the pair (S1, S2) by index when it fails, ``"limit"`` at the deadline."""
        G = with_arcs(self.problem.D, arcs)
        start = time.perf_counter()
        answer = check(G, self.prop, Deadline(deadline.remaining()), engine=self.engine)
        self.seconds += time.perf_counter() - start
        self.calls += 1
        if answer.holds:
            return None
        if not answer.fails or answer.witness is None:
            return "limit"
        # G is D with arcs added: the same nodes at the same indices.
        return frozenset(answer.witness["S1"]), frozenset(answer.witness["S2"])


def grow_pair(G: Digraph, prop: PairProperty, S1: frozenset[int], S2: frozenset[int], first: int = 1) -> Pair:
    """Add outside nodes to the sets (``first``'s set first) while the pair stays a counterexample of G
    (:func:`robustcheck.pairs.refutes`)."""
    n = G.n
    sets = [set(S1), set(S2)]
    for k in ((1, 0) if first == 1 else (0, 1)):
        changed = True
        while changed:
            changed = False
            for v in range(n):
                if v in sets[0] or v in sets[1]:
                    continue
                trial = [frozenset(sets[0]), frozenset(sets[1])]
                trial[k] = trial[k] | {v}
                if refutes(G, prop, trial[0], trial[1]):
                    sets[k].add(v)
                    changed = True
    return frozenset(sets[0]), frozenset(sets[1])


def symmetries(problem: Problem) -> list[list[int]]:
    """Automorphisms of D (node permutations, the identity left out) that map candidate arcs to
    candidate arcs of the same cost: the rotations, and for an undirected one the reflections, of a
    circulant in file order (docs/definitions.md, *Paper theorems*) with every arc allowed at cost 1.
    Each is checked to map every in-neighbour set onto the image's. None for any other graph."""
    from ..theorems import recognise_circulant

    D, n = problem.D, problem.n
    if not problem.implicit_unit or n < 3:
        return []
    found = recognise_circulant(D)
    if found is None:
        return []
    perms = [[(i + t) % n for i in range(n)] for t in range(1, n)]
    if found.kind == "undirected":
        perms += [[(t - i) % n for i in range(n)] for t in range(n)]
    return [p for p in perms
            if all(frozenset(p[j] for j in D.in_neighbors[i]) == D.in_neighbors[p[i]] for i in range(n))]


def _fix(problem: Problem, G: Digraph, prop: PairProperty, pair: Pair, current: set[Arc]) -> list[Arc] | None:
    """The cheapest arcs (greedily) that defuse ``pair`` in G = D + current, or None."""
    r, s = prop.pair_level  # s is None for r-robustness: no member may reach
    S1, S2 = pair
    in_sets = G.in_neighbors

    def member_fix(i: int, S: frozenset[int]) -> tuple[float, list[Arc]] | None:
        need = r - outside_in_degree(G, i, S)
        return problem.cheapest_into(i, need, lambda j: j not in S and j not in in_sets[i], current)

    if s is None:  # one member of either set reaching r defuses the pair
        found = [f for S in (S1, S2) for i in S if (f := member_fix(i, S)) is not None]
        return min(found, key=lambda f: f[0])[1] if found else None
    fixes = {(k, i): member_fix(i, S) for k, S in ((0, S1), (1, S2)) for i in S if outside_in_degree(G, i, S) < r}
    have = sum(1 for S in (S1, S2) for i in S if outside_in_degree(G, i, S) >= r)
    best = _whole_set_fix(fixes, (S1, S2))
    # (c): s - have more members of either set reaching r
    usable = sorted((o for o in fixes.values() if o is not None), key=lambda o: o[0])
    need = s - have
    if len(usable) >= need:
        total = sum(o[0] for o in usable[:need])
        if best is None or total < best[0]:
            best = (total, [a for o in usable[:need] for a in o[1]])
    return None if best is None else best[1]


def _whole_set_fix(fixes: dict[tuple[int, int], tuple[float, list[Arc]] | None], sets: tuple[frozenset[int], ...]
                   ) -> tuple[float, list[Arc]] | None:
    """(a) or (b) of (r, s)-robustness: every member of one set made to reach r (the fixes of different members
    are disjoint), the cheaper of the two sets; None when neither can be."""
    best: tuple[float, list[Arc]] | None = None
    for k, S in enumerate(sets):
        options = [fixes[(k, i)] for i in S if (k, i) in fixes]
        if all(o is not None for o in options):
            total = sum(o[0] for o in options if o is not None)
            if best is None or total < best[0]:
                best = (total, [a for o in options if o is not None for a in o[1]])
    return best


def _add_cut(master: Master, prop: PairProperty, S1: frozenset[int], S2: frozenset[int]) -> bool:
    r, s = prop.pair_level
    return master.add_pair_cut(S1, S2, r) if s is None else master.add_rs_cut(S1, S2, r, s)


def repair_pairs(problem: Problem, prop: PairProperty, first: Pair, deadline: Deadline, *,
                 engine: str = "auto", master_name: str = "auto", variants: str = "both",
                 completion: bool = True) -> Outcome:
    """The cheapest repair of D for ``prop`` (r-robust or rs-robust), exact unless the deadline hits.

    ``first`` is a counterexample of D (from the before verdict). The caller
    has checked that D fails and that D + all candidates holds. Returns the
    best verified repair, the proved lower bound and the cut pairs behind it.
    """
    D, n = problem.D, problem.n
    r = prop.r
    engine = oracle_engine(n) if engine == "auto" else engine
    fresh = PairOracle(problem, prop, engine)
    # r-robust with the SAT engine: one warm formula for every repaired graph (.oracle).
    warm = (WarmPairOracle(problem, prop) if WARM_ORACLE and engine == "sat" and prop.pair_level[1] is None
            and len(problem.arcs) <= WARM_MAX_ARCS else None)
    oracle: PairOracle | WarmPairOracle = fresh if warm is None else warm
    master = make_master(problem, problem.arcs, master_name)
    group = symmetries(problem)
    broken = sum(master.add_lex_leader(p) for p in group)
    keys: set[Pair] = set()
    cut_pairs: list[Pair] = []

    def cut(pair: Pair, current: Iterable[Arc]) -> None:
        G = with_arcs(D, current)
        S1, S2 = pair
        found = []
        if variants in ("shrink", "both"):
            found.append(shrink_pair(G, prop, S1, S2))
        if variants in ("grow", "both"):
            found.append(grow_pair(G, prop, S1, S2, first=1))
            found.append(grow_pair(G, prop, S1, S2, first=0))
        if not found:
            found.append((S1, S2))
        for T1, T2 in found:
            key = (T1, T2) if min(T1) < min(T2) else (T2, T1)
            if key in keys:
                continue
            if not refutes(G, prop, T1, T2):
                raise InternalError("a grown or shrunk pair is no counterexample of the graph it came from")
            keys.add(key)
            cut_pairs.append(key)
            if not _add_cut(master, prop, T1, T2):
                raise InternalError("a counterexample that no candidate arc can defuse, after the feasibility check")
            if ORBIT_CUTS:
                for perm in group:
                    U1, U2 = frozenset(perm[i] for i in T1), frozenset(perm[i] for i in T2)
                    image = (U1, U2) if min(U1) < min(U2) else (U2, U1)
                    if image not in keys:
                        keys.add(image)
                        cut_pairs.append(image)
                        _add_cut(master, prop, U1, U2)

    if r >= 2 and n >= 2:
        everyone = frozenset(range(n))
        for i in range(n):
            if len(problem.base[i]) < r:
                cut((frozenset({i}), everyone - {i}), [])
    cut(first, [])
    loop = MasterLoop(master, problem.arcs)
    completions = 0
    try:
        while not deadline.expired():
            current = loop.ask(deadline, len(cut_pairs))
            if current is None:
                break
            pair = oracle(current, deadline)
            if pair == "limit":
                break
            if pair is None:
                if loop.verified(current, len(cut_pairs)):
                    break
                continue
            assert isinstance(pair, tuple)
            cut(pair, current)
            if not completion:
                continue
            completions += 1
            chosen = set(current)
            while isinstance(pair, tuple) and not deadline.expired():
                fix = _fix(problem, with_arcs(D, chosen), prop, pair, chosen)
                if fix is None:
                    break
                chosen.update(problem.close(fix))  # an undirected repair adds each edge's two arcs
                pair = oracle(chosen, deadline)
                if isinstance(pair, tuple):
                    cut(pair, chosen)
            if pair is not None:
                continue
            for a in sorted(chosen, key=lambda a: (-problem.edge_cost(a), a)):
                if deadline.expired():
                    break
                if a not in chosen:
                    continue  # dropped with its twin
                trial = problem.without(chosen, a)
                found = oracle(trial, deadline)
                if found is None:
                    chosen = trial
                elif isinstance(found, tuple):
                    cut(found, trial)
            if loop.improve(sorted(chosen)):
                break
    finally:
        lower = loop.finish(deadline)
        if warm is not None:
            warm.close()
    # Every cut is a counterexample of D itself (monotonicity), re-checked by the definitions.
    for S1, S2 in cut_pairs:
        if not prop.is_counterexample(D, {"S1": S1, "S2": S2}):
            raise InternalError("a cut's pair is not a counterexample of the original graph")
    status, proof, kind = loop.status, loop.proof, loop.kind
    best = _drop_free_arcs(problem, fresh, loop.best, deadline)
    calls = fresh.calls + (0 if warm is None else warm.calls)
    seconds = fresh.seconds + (0.0 if warm is None else warm.seconds)
    stats: dict[str, Any] = {
        "oracle engine": engine if warm is None else warm.engine, "oracle calls": calls,
        "oracle seconds": round(seconds, 3),
        "master": master.backend, "master seconds": round(loop.seconds, 3), "iterations": loop.iterations,
        "completions": completions, "cuts": len(cut_pairs), "symmetries broken": broken,
    }
    return Outcome(status=status, arcs=sorted(best), lower=lower, proof=proof, proof_kind=kind,
                   method=f"exact: counterexample-guided search ({master.backend} master, {engine} oracle)",
                   master=master.backend, engine=engine, cuts=[{"S1": a, "S2": b} for a, b in cut_pairs],
                   stats=stats)


def _drop_free_arcs(problem: Problem, oracle: PairOracle, arcs: list[Arc], deadline: Deadline) -> list[Arc]:
    """Drop zero-cost arcs (edges) the repair does not need (a master may switch free arcs on at will)."""
    kept = list(arcs)
    for a in [a for a in arcs if problem.edge_cost(a) == 0]:
        if a not in kept:
            continue  # dropped with its twin
        trial = sorted(problem.without(kept, a))
        if oracle(trial, Deadline(None)) is None:
            kept = trial
    return kept
