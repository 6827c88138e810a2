r"""The warm oracle of the r-robust repair: one SAT formula over D + every candidate, arcs by assumption.

:class:`~robustcheck.repair.pairs.PairOracle` asks :func:`robustcheck.api.check`
about each repaired graph D + A afresh: it writes a new formula (20 of 28 ms
of a call on G(30, 0.3) plus 12 random arcs) and forgets what the solver
learnt. The cut loop asks hundreds of such questions about graphs that differ
in a few arcs. :class:`WarmPairOracle` writes one formula for all of them and
keeps its solver.

Encoding
--------
As in :mod:`robustcheck.engines.sat.pairs` (docs/definitions.md,
*Reachability and robustness*), ``in(k, i)`` is "node i is in S_k". Each
candidate arc a = (j, i) has a literal ``x_a`` ("a is added"), fixed by the
assumptions of each call (true for the arcs of A, false for the others), and
for each side k a literal ``y(k, a)``, "a is added and j is outside S_k":

    y(k, a) ⟺ x_a ∧ ¬in(k, j)      (three clauses).

For each node i and side k a totalizer counts the literals ``¬in(k, j)`` for
the in-neighbours j of i in D and ``y(k, a)`` for the candidates a into i; a
member of S_k may not have r of them: ``¬in(k, i) ∨ ¬rhs[r-1]``. With
disjoint, nonempty sets and the smallest node of S1 ∪ S2 in S1 (a symmetry
of the definition, as in the engine), the formula under the assumptions for
A is satisfiable iff D + A has a counterexample pair:

* a counterexample (S1, S2) of D + A gives a model: ``in`` from the pair
  (swapped if needed), ``y`` as defined; each count is |V'_i \ S_k| (V' the
  in-neighbours in D + A), below r for every member.
* a model gives a counterexample: each count is |V'_i \ S_k| (``y`` is
  the indicator itself), so every member has at most r - 1 in-neighbours
  outside its set in D + A.

The assumptions change between calls, the clauses never do, so what the
solver learnt stays valid. The rotation clause of the engine (circulants) is
left out: D + A is in general no circulant.

Trust
-----
A pair from the model is re-checked by the definitions on D + A before it is
returned (a pair that does not check is an
:class:`~robustcheck.errors.InternalError`), and every cut is checked again
as a counterexample of D, so the lower bound never rests on this formula. An
UNSAT answer ("D + A holds") is the same kind of proof as the engine's; the
repair that the search returns is decided again by an exact engine in
:func:`robustcheck.repair.repair` (exhaustive up to 20 nodes, the fresh SAT
formula above), and a repair that does not hold there is an InternalError.
Confirming every intermediate "holds" with the fresh engine as well was
measured: 8 calls of 0.35-0.39 s on G(30, 0.3) seed 5, 5 % of the run, and
dropped.

Measured (reports/repair.md, *Issue 22, the oracle*): the questions of one
run asked again of each oracle (benchmarks/bench_repair_rows.py --replay),
CPU seconds: G(20, 0.3) seed 9 to 5, 681-844 questions, fresh 8.3-17.2 s,
warm 1.1-2.6 s; G(30, 0.3) seed 5 to 6, 235-287 questions, fresh 14.2-19.6 s,
warm 6.6-10.5 s, nearly all of it inside CaDiCaL. Tried and dropped: a clause for
"the dropped arc's head is a member and its tail is outside that set" when
the completion drops one arc of a repair (valid, no gain above the noise),
and other solvers (none clearly faster than CaDiCaL 1.9.5 under the
machine's changing load).
"""

from __future__ import annotations

import time
from collections.abc import Iterable

from ..engines.base import Deadline
from ..engines.solvers import SAT_SOLVER, sat_solver, solve_sat
from ..errors import InternalError
from ..properties import PairProperty
from .problem import Arc, Problem, with_arcs

__all__ = ["WarmPairOracle"]

Pair = tuple[frozenset[int], frozenset[int]]


class WarmPairOracle:
    """Counterexamples to r-robustness of D + A for any A ⊆ the candidates, on one incremental solver
    (module docstring). Called like :class:`~robustcheck.repair.pairs.PairOracle`."""

    def __init__(self, problem: Problem, prop: PairProperty, solver_name: str = SAT_SOLVER) -> None:
        from pysat.card import ITotalizer
        from pysat.formula import IDPool

        r, s = prop.pair_level
        if s is not None:
            raise ValueError("the warm oracle decides r-robustness only")
        self.problem, self.prop, self.solver_name = problem, prop, solver_name
        self.engine = f"sat (warm, {solver_name})"
        self.calls = 0
        started = time.perf_counter()
        D, n = problem.D, problem.n
        pool = IDPool()
        member = lambda k, i: pool.id(("in", k, i))
        clauses: list[list[int]] = []
        self.x = {a: pool.id(("x", a)) for a in problem.arcs}
        into: list[list[Arc]] = [[] for _ in range(n)]
        for a in problem.arcs:
            into[a[1]].append(a)
        for i in range(n):
            clauses.append([-member(1, i), -member(2, i)])
        for k in (1, 2):
            clauses.append([member(k, i) for i in range(n)])
        first = lambda i: pool.id(("first", i))  # "some node <= i is in S1"
        for i in range(n):
            clauses.append([-first(i), member(1, i)] + ([first(i - 1)] if i else []))
            clauses.append([-member(2, i)] + ([first(i - 1)] if i else []))
        counted: list[tuple[int, int, list[int]]] = []
        for i in range(n):
            for k in (1, 2):
                literals = [-member(k, j) for j in sorted(D.in_neighbors[i])]
                for a in into[i]:
                    y = pool.id(("y", k, a))
                    clauses += [[-self.x[a], member(k, a[0]), y], [-y, self.x[a]], [-y, -member(k, a[0])]]
                    literals.append(y)
                if len(literals) >= r:
                    counted.append((k, i, literals))
        self.solver = sat_solver(solver_name, clauses)
        top = pool.top
        for k, i, literals in counted:
            if r == 0:
                self.solver.add_clause([-member(k, i)])
                continue
            totalizer = ITotalizer(lits=literals, ubound=r, top_id=top)
            top = totalizer.top_id
            self.solver.append_formula(totalizer.cnf.clauses)
            self.solver.add_clause([-member(k, i), -totalizer.rhs[r - 1]])
        self._member = {(k, i): member(k, i) for k in (1, 2) for i in range(n)}
        #: Seconds in this oracle: writing the formula, then every call.
        self.seconds = time.perf_counter() - started

    def __call__(self, arcs: Iterable[Arc], deadline: Deadline) -> Pair | str | None:
        """None when D + arcs holds, the pair (S1, S2) by index when it fails, ``"limit"`` at the deadline."""
        chosen = set(arcs)
        unknown = chosen - self.x.keys()
        if unknown:
            raise InternalError(f"the warm oracle was asked about arcs that are no candidates: {sorted(unknown)[:3]}")
        assumptions = [v if a in chosen else -v for a, v in self.x.items()]
        start = time.perf_counter()
        try:
            answer = solve_sat(self.solver, assumptions, deadline, self.solver_name)
            if answer is None:
                return "limit"
            if not answer:
                return None
            true = {lit for lit in self.solver.get_model() if lit > 0}
            S1, S2 = (frozenset(i for i in range(self.problem.n) if self._member[k, i] in true) for k in (1, 2))
            if not self.prop.is_counterexample(with_arcs(self.problem.D, chosen), {"S1": S1, "S2": S2}):
                raise InternalError("the warm oracle's pair is no counterexample of the repaired graph")
            return S1, S2
        finally:
            self.seconds += time.perf_counter() - start
            self.calls += 1

    def close(self) -> None:
        self.solver.delete()
