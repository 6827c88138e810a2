"""Minimum leader sets for strong r-robustness by an implicit hitting-set search on a SAT solver.

D is strongly r-robust w.r.t. L iff L meets every nonempty set C that is not
r-reachable (docs/definitions.md, *Leaders*; module docstring of
:mod:`robustcheck.leaders.design`). The search keeps one incremental SAT
solver over the variables ``y_i`` (i is a leader) holding only constraints
that every valid leader set satisfies:

* the fixed leaders and the allowed candidates (unit clauses);
* one clause ``OR_{i in C} y_i`` per *cut*: a counterexample C, re-checked
  by the definitions, found by the peel engine on a rejected candidate (shrunk
  to an inclusion-minimal one, with more disjoint ones besides), and up front
  every singleton and pair that is not r-reachable;
* the *rounds* relaxation: ``x_i^t`` (i infected by round t of the synchronous
  peel from L, ``x_i^0 = y_i``), monotone in t, a node newly infected at t+1
  having at least r in-neighbours infected at t, and for each of the first T
  rounds either every node infected or at least one newly infected. The true
  peel of a valid L satisfies all of it (a valid L never stalls before V), so
  it only removes sets that cannot be valid; it is what steers the solver
  towards sets that spread, where cuts alone enumerate sets one by one;
* ``sum_i y_i <= k`` under an assumption (an incremental totalizer).

For k = max(|fixed|, min(n, r)) upwards (a valid L != V has a first follower
with r leader in-neighbours, so |L| >= min(n, r)): solve; a model's leader set
is checked by the peel engine; if it fails, its counterexamples become cuts
and the solver is asked again; if it holds, it is a minimum, because every
smaller k was proved unsatisfiable by constraints every valid set satisfies.
Unsatisfiable at k proves the lower bound k + 1. A deadline reports the
proved lower bound and the best valid set known (the greedy's).
"""

from __future__ import annotations

from collections.abc import Callable

from ..engines.base import Deadline
from ..engines.solvers import SAT_SOLVER, sat_solver, solve_sat
from ..errors import InternalError
from .oracle import Oracle

__all__ = ["SatLeaderSearch", "ROUNDS"]

#: Rounds of the peel written into the model (the relaxation above); more rounds are a
#: tighter relaxation and a larger model. Chosen on directed G(40, 0.4) seeds 0-3 (reports/leaders.md).
ROUNDS = 8


class SatLeaderSearch:
    """The search of the module docstring on index sets (strong r-robustness only)."""

    def __init__(self, oracle: Oracle, fixed: frozenset[int], allowed: frozenset[int], deadline: Deadline,
                 rounds: int = ROUNDS) -> None:
        from pysat.card import CardEnc, EncType, ITotalizer
        from pysat.formula import IDPool

        if oracle.template.fed_at is not None:
            raise InternalError("the SAT leader search decides strong r-robustness only")
        self.oracle, self.fixed, self.allowed, self.deadline = oracle, fixed, allowed, deadline
        D = oracle.D
        n, r = D.n, oracle.template.threshold
        self.n, self.r = n, r
        self.pool = pool = IDPool()
        self.solver = solver = sat_solver(SAT_SOLVER)
        self.cuts: list[list[int]] = []
        x: Callable[[int, int], int] = lambda i, t: pool.id(("x", i, t))
        self.y = [x(i, 0) for i in range(n)]
        for i in range(n):
            if i in fixed:
                solver.add_clause([self.y[i]])
            elif i not in allowed:
                solver.add_clause([-self.y[i]])
        if r > 0:
            self._seed_cuts()
            for t in range(min(rounds, n)):
                progress = []
                for i in range(n):
                    solver.add_clause([-x(i, t), x(i, t + 1)])
                    new = pool.id(("new", i, t))
                    progress.append(new)
                    solver.add_clause([-new, x(i, t + 1)])
                    solver.add_clause([-new, -x(i, t)])
                    inputs = [x(j, t) for j in sorted(D.in_neighbors[i])]
                    if len(inputs) < r:
                        solver.add_clause([-x(i, t + 1), x(i, t)])
                        continue
                    # x_i^{t+1} and not x_i^t imply at least r infected in-neighbours at t
                    for clause in CardEnc.atleast(lits=inputs, bound=r, vpool=pool,
                                                  encoding=EncType.seqcounter).clauses:
                        solver.add_clause([*clause, -x(i, t + 1), x(i, t)])
                done = pool.id(("done", t))
                for i in range(n):
                    solver.add_clause([-done, x(i, t)])
                solver.add_clause([*progress, done])
        self.total = ITotalizer(lits=self.y, ubound=n, top_id=pool.top)
        pool.occupy(pool.top + 1, self.total.top_id)
        for clause in self.total.cnf.clauses:
            solver.add_clause(clause)

    def _seed_cuts(self) -> None:
        """Every singleton and pair that is not r-reachable (a counterexample for any L avoiding it)."""
        D, r, oracle = self.oracle.D, self.r, self.oracle
        inn = D.in_neighbors
        for i in range(self.n):
            if len(inn[i]) < r:
                self._cut([i])
        # A pair {i, j} not implied by a singleton has |V_i| = r with j in V_i, and the same for j:
        # linear in the arcs, where all pairs would be quadratic in n.
        for i in range(self.n):
            if len(inn[i]) == r:
                for j in inn[i]:
                    if j > i and len(inn[j]) == r and i in inn[j]:
                        self._cut([i, j])
        for C in self.cuts:
            if not oracle.is_counterexample(frozenset(), C):
                raise InternalError("a seed cut does not check against the definitions")

    def _cut(self, C: list[int]) -> None:
        self.solver.add_clause([self.y[i] for i in C])
        self.cuts.append(sorted(C))

    def add_cuts(self, leaders: frozenset[int], C: list[int]) -> None:
        """Cuts from disjoint minimal counterexamples for ``leaders``, the first one inside C."""
        for small in self.oracle.disjoint_cuts(leaders, C, self.deadline):
            self._cut(small)

    def run(self, best: frozenset[int]) -> tuple[frozenset[int], int, str, int]:
        """Improve on the valid set ``best``: (best set, proved lower bound, proof, iterations)."""
        oracle, n = self.oracle, self.n
        k = max(len(self.fixed), min(n, self.r))
        lower = k
        proof = (f"a valid leader set other than V has a first follower with r = {self.r} leader in-neighbours, "
                 f"so at least {k} leaders" if k > len(self.fixed) else f"the {k} fixed leaders")
        iterations = 0
        try:
            while k < len(best) and not self.deadline.expired():
                iterations += 1
                answer = solve_sat(self.solver, [-self.total.rhs[k]], self.deadline)
                if answer is None:
                    break
                if not answer:
                    k += 1
                    lower = k
                    proof = (f"the SAT solver proved that no leader set of at most {k - 1} nodes satisfies the "
                             f"peel's first rounds and hits the {len(self.cuts)} re-checked counterexamples, "
                             "as every valid set does")
                    continue
                model = self.solver.get_model()
                chosen = frozenset(i for i in range(n) if model[self.y[i] - 1] > 0)
                _, C = oracle.holds(chosen)
                if not C:
                    best = chosen
                    break
                self.add_cuts(chosen, C)
        finally:
            self.solver.delete()
        return best, min(lower, len(best)), proof, iterations
