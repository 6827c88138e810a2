"""The SAT engine's pair formulas: "is there a counterexample?" as CNF, with python-sat.

A counterexample to r-robustness (docs/definitions.md, *Reachability and
robustness*) is a pair of nonempty
disjoint sets S1, S2 in which every member i of S1 has at most r-1
in-neighbours outside S1, and likewise for S2. This module writes that
statement as clauses over one Boolean per (set, node) and lets a CDCL solver
either find such a pair (a certificate, re-checked by the front end) or prove
there is none (an UNSAT answer is a proof that D is r-robust).

Encoding
--------
Variables are named by meaning in a :class:`pysat.formula.IDPool`:
``("in", k, i)`` is "node i is in S_k" (k = 1, 2). For each node i and side k
a totalizer (:class:`pysat.card.ITotalizer`) counts the in-neighbours of i
outside S_k (the literals ``-("in", k, j)`` for j in V_i); its output
``rhs[t]`` is forced true as soon as at least t+1 of them are outside. Then

* disjoint: ``¬in(1,i) ∨ ¬in(2,i)``; nonempty: ``∨_i in(k,i)``;
* "S_k is not (t+1)-reachable" (every member has at most t outside
  in-neighbours): ``¬in(k,i) ∨ ¬rhs_{k,i}[t]`` for every i with d_i > t.

The level t varies between solver calls, so its clauses are guarded by a
selector literal ``("level", t)`` and switched on by an assumption. One solver
answers every level of a search and keeps the clauses it learned.

For (r,s)-robustness (r fixed per formula), ``("X", k, i)`` is forced true
when i is in S_k and has at least r outside in-neighbours (i in X_{S_k}^r);
``("stuck", k, i)`` picks a member of S_k with at most r-1 (so (a) and (b)
fail); a totalizer over all X variables bounds |X_S1^r| + |X_S2^r| <= s-1
(so (c) fails), again switched by an assumption on its output.

Constraints that hold without loss of generality
-------------------------------------------------
*Symmetry between S1 and S2.* Every condition in both definitions is
symmetric under swapping S1 and S2 (conditions (a) and (b) swap, (c) is a
sum). So if any counterexample exists, one exists in which the smallest node
of S1 ∪ S2 lies in S1; the formula requires this (``("first", i)`` is "some
node <= i is in S1").

*Maximality (r-robustness only).* If (S1, S2) is a counterexample at level t
and a node k outside both sets has at most t in-neighbours outside S1, then
(S1 ∪ {k}, S2) is one too: adding k can only lower the outside counts of
S1's members, and k itself has at most t. Repeating this reaches a pair
where no outside node can join either set, and swapping the sets keeps that
property, so it combines with the symmetry break. The formula therefore
requires every node outside S1 ∪ S2 to have at least t+1 in-neighbours
outside S1 and at least t+1 outside S2, i.e. at most d_k - t - 1 inside each
(a second totalizer per node over ``("in", k, j)``). It is not used for
(r,s): adding a node can increase |X_S^r| and break condition (c).

*Rotations of a circulant.* When D is a k-circulant (directed or undirected,
recognised by :func:`robustcheck.theorems.recognise_circulant` in any node
order, which returns the cyclic order), every rotation of the cyclic order,
position p -> p + c (mod n), is an automorphism, and automorphisms map
counterexamples to counterexamples (both definitions only count
in-neighbours). The rotations take any node to any other, so rotating a
member of S1 to node 0 gives a counterexample with 0 in S1, which also
satisfies the symmetry break above (0 is the smallest node). The node order
does not matter, only that D is a circulant under some order. Measured: 2 to 4
times faster final UNSAT proofs on C_50(1..20) and C_60(1..30).

*One pair per orbit of a circulant (:data:`LEX_LEADER`).* On top of the
rotation, the lex-leader constraints of :mod:`robustcheck.engines.symmetry`
keep only the largest word of each orbit of the pair under the rotations,
the reflections (undirected circulants) and the swap of S1 and S2; that word
has node 0 in S1, so it meets both constraints above (docs/definitions.md,
*Symmetry constraints*, 5).

*Implied sizes ((r,s), optional: :data:`IMPLIED_SIZE`).* A member i of S_k
with at most r-1 in-neighbours outside S_k (a ``stuck`` one) has at least
d_i - r + 1 in-neighbours inside S_k, none of them i itself, so
|S_k| >= d_i - r + 2. The formula forbids a stuck i when S_k is smaller
(a counter over the nodes outside S_k), and, since S1 and S2 are disjoint
(|S1| + |S2| <= n), forbids i stuck in S1 together with j stuck in S2 when
(d_i - r + 2) + (d_j - r + 2) > n. Every counterexample meets both: set
``stuck`` true for exactly its members with at most r-1 outside
in-neighbours (each set has one, since (a) and (b) fail), and the two
inequalities hold for them. So no counterexample, and no value of
|X_S1^r| + |X_S2^r|, is cut off (docs/definitions.md, *Implied sizes*).

None of these constraints can change an answer, only shrink the search; the tests
compare against the exhaustive engine with them on.

Searches
--------
r(D) is ``min over pairs of max(reach(S1), reach(S2))`` where
``reach(S) = max_{i in S} |V_i \\ S|``. The search starts from cheap pairs
(a node of least in-degree against the rest, and a bisection, which keeps
the value at most ⌈n/2⌉), then asks "is there a pair of value <= upper-1?"
on the same solver; each answer's own value becomes the new upper bound, and
the first UNSAT proves the optimum. s*(r) is searched the same way over
|X_S1^r| + |X_S2^r|.

Time limits
-----------
The solver runs under :func:`robustcheck.engines.solvers.solve_sat` (CaDiCaL
in conflict budgets that check the deadline). A limit is reported as
``limit``, never a guess.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from ...graph import Digraph
from ...pairs import known, r_value, rs_value
from ...properties import RRobust, RSRobust
from ...theorems import recognise_circulant
from .. import symmetry
from ..base import Deadline, Extremum, Search, Status
from ..solvers import SAT_SOLVER, sat_solver, solve_sat

__all__ = ["PairFormula", "RSFormula", "cheap_pairs",
           "decide_r_robust", "decide_rs_robust", "robustness", "s_star"]

#: Whether r-robustness formulas carry the maximality constraints. They are
#: valid (module docstring) and tested, but measured slower on dense G(n, p)
#: graphs (n = 40, p = 0.5: 54 s with, 43 s without, CaDiCaL 1.9.5), so off by default.
MAXIMALITY = False


#: Whether the formulas of a circulant keep one pair per orbit of its rotations, reflections (undirected)
#: and the swap of S1 and S2 (robustcheck/engines/symmetry.py). On held-out circulants (n = 18-24) the
#: hard (r,s) questions took a third to a sixth of the time (geometric mean) and the slowest 0.4-1.2 s
#: instead of 3.9-10 s (reports/rs_encoding.md, round 4).
LEX_LEADER = True

#: Whether (r,s) formulas carry the implied cardinality bounds (module docstring, *Implied sizes*).
#: Off: on held-out graphs (n = 21-24) they were 0.86-0.87 times as fast on all questions and
#: 1.09-1.16 on the hard ones, within noise (reports/rs_encoding.md, round 3).
IMPLIED_SIZE = False


# -- formulas -------------------------------------------------------------------

class _Formula:
    """The part shared by both formulas: sets, disjointness, nonemptiness, symmetry."""

    def __init__(self, D: Digraph, solver_name: str = SAT_SOLVER) -> None:
        from pysat.formula import IDPool

        self.D = D
        self.pool = IDPool()
        self.reserved_top = 0
        self.solver_name = solver_name
        self.solver = sat_solver(solver_name)
        n = D.n
        for i in range(n):
            self.add([-self.member(1, i), -self.member(2, i)])
        for k in (1, 2):
            self.add([self.member(k, i) for i in range(n)])
        # Symmetry break (module docstring): the smallest node of S1 ∪ S2 is in S1.
        first = lambda i: self.pool.id(("first", i))  # "some node <= i is in S1"
        for i in range(n):
            self.add([-first(i), self.member(1, i)] + ([first(i - 1)] if i else []))
            self.add([-self.member(2, i)] + ([first(i - 1)] if i else []))
        circ = recognise_circulant(D, relabel=True) if n >= 2 else None
        self.lex_clauses = 0
        if circ is not None:
            # Rotations of the cyclic order are automorphisms of a circulant, whatever its
            # node order, and they take any node to any other: rotate a member of S1 to
            # node 0, the smallest node, so the symmetry break above still holds (module
            # docstring).
            self.add([self.member(1, 0)])
            if LEX_LEADER and n <= symmetry.LEX_MAX_NODES:
                # One pair per orbit of the circulant's symmetries (robustcheck/engines/symmetry.py).
                inside = [self.member(k, node) for node in circ.positions for k in (1, 2)]
                start = self.top_variable() + 1  # the chain variables: start, start + 1, ...
                clauses, chains = symmetry.numbered(n, circ.kind == "undirected", inside, start)
                if chains:
                    self.pool.occupy(start, start + chains - 1)
                    self.reserved_top = max(self.reserved_top, start + chains - 1)
                self.solver.append_formula(clauses)
                self.lex_clauses = len(clauses)

    def top_variable(self) -> int:
        """The largest variable id in use, named or auxiliary."""
        return max(self.pool.top, self.reserved_top)

    def member(self, k: int, i: int) -> int:
        return self.pool.id(("in", k, i))

    def add(self, clause: Iterable[int]) -> None:
        self.solver.add_clause(list(clause))

    def counter(self, literals: list[int], bound: int):
        """A totalizer over ``literals``: ``rhs[t]`` is forced true when at least t+1 are true."""
        from pysat.card import ITotalizer

        top = self.top_variable()
        totalizer = ITotalizer(lits=literals, ubound=bound, top_id=top)
        # Reserve the totalizer's auxiliary variables, so named variables created later skip them.
        self.pool.occupy(top + 1, totalizer.top_id)
        self.reserved_top = max(self.reserved_top, totalizer.top_id)
        self.solver.append_formula(totalizer.cnf.clauses)
        return totalizer

    def pair(self, model: list[int]) -> tuple[frozenset[int], frozenset[int]]:
        true = {lit for lit in model if lit > 0}
        S1, S2 = (frozenset(i for i in range(self.D.n) if self.member(k, i) in true) for k in (1, 2))
        return S1, S2

    def solve(self, assumptions: list[int], deadline: Deadline) -> tuple[Status, Any]:
        answer = solve_sat(self.solver, assumptions, deadline, self.solver_name)
        if answer is None:
            return "limit", None
        if not answer:
            return "none", None
        return "violation", self.pair(self.solver.get_model())

    def close(self) -> None:
        self.solver.delete()


class PairFormula(_Formula):
    """Counterexamples to r-robustness, for every level t = r - 1 up to ``max_level``.

    Assume :meth:`level` (t) to ask for a pair in which neither set is
    (t+1)-reachable.
    """

    def __init__(self, D: Digraph, max_level: int, maximal: bool | None = None, solver_name: str = SAT_SOLVER) -> None:
        super().__init__(D, solver_name)
        self.maximal = MAXIMALITY if maximal is None else maximal
        maximal = self.maximal
        self.max_level = max_level
        self.outside: dict[tuple[int, int], Any] = {}
        self.inside: dict[tuple[int, int], Any] = {}
        self.levels: set[int] = set()
        for i in range(D.n):
            d = len(D.in_neighbors[i])
            for k in (1, 2):
                if d > 0:
                    neighbours = sorted(D.in_neighbors[i])
                    self.outside[k, i] = self.counter([-self.member(k, j) for j in neighbours], min(d, max_level + 1))
                    if maximal:
                        self.inside[k, i] = self.counter([self.member(k, j) for j in neighbours], d)

    def level(self, t: int) -> int:
        """The selector literal for level t, adding its clauses on first use."""
        selector = self.pool.id(("level", t))
        if t in self.levels:
            return selector
        self.levels.add(t)
        for i in range(self.D.n):
            d = len(self.D.in_neighbors[i])
            for k in (1, 2):
                if d > t:
                    # Not (t+1)-reachable: a member has at most t outside in-neighbours.
                    self.add([-selector, -self.member(k, i), -self.outside[k, i].rhs[t]])
            if self.maximal:
                # Maximality: a node outside both sets could not join either.
                clause = [-selector, self.member(1, i), self.member(2, i)]
                if d <= t:
                    self.add(clause)  # it could join S1: at most d <= t outside in-neighbours
                else:
                    for k in (1, 2):  # at most d - t - 1 in-neighbours inside S_k
                        self.add(clause + [-self.inside[k, i].rhs[d - t - 1]])
        return selector


class RSFormula(_Formula):
    """Counterexamples to (r,s)-robustness for one r >= 1 and any s.

    Assume :meth:`at_most` (m) to ask for a pair with |X_S1^r| + |X_S2^r| <= m.
    """

    def __init__(self, D: Digraph, r: int, solver_name: str = SAT_SOLVER, implied_size: bool | None = None) -> None:
        super().__init__(D, solver_name)
        self.r = r
        self.implied_size = IMPLIED_SIZE if implied_size is None else implied_size
        reached = []
        for k in (1, 2):
            stuck = []
            for i in range(D.n):
                d = len(D.in_neighbors[i])
                is_stuck = self.pool.id(("stuck", k, i))
                stuck.append(is_stuck)
                self.add([-is_stuck, self.member(k, i)])
                if d >= r:
                    outside = self.counter([-self.member(k, j) for j in sorted(D.in_neighbors[i])], r)
                    at_least_r = outside.rhs[r - 1]
                    # i in S_k with >= r outside in-neighbours must be counted in X_{S_k}^r.
                    in_x = self.pool.id(("X", k, i))
                    self.add([-self.member(k, i), -at_least_r, in_x])
                    reached.append(in_x)
                    self.add([-is_stuck, -at_least_r])
            # Not (a) / not (b): some member of S_k has at most r-1 outside in-neighbours.
            self.add(stuck)
        if self.implied_size:
            self._implied_size()
        self.reached = reached
        self.total = self.counter(reached, len(reached)) if reached else None

    def _implied_size(self) -> None:
        """The implied cardinality bounds (module docstring, *Implied sizes*): a stuck member i of S_k
        makes |S_k| >= d_i - r + 2, and stuck members i of S1 and j of S2 need room for both sets."""
        D, r, n = self.D, self.r, self.D.n
        need = [len(D.in_neighbors[i]) - r + 2 for i in range(n)]  # |S_k| >= need[i] when i is stuck in S_k
        for k in (1, 2):
            if max(need) < 2:
                break
            # rhs[t] of a counter over "j is not in S_k" is forced true when at least t+1 nodes are
            # outside S_k, i.e. when |S_k| <= n - t - 1; so |S_k| >= L forbids rhs[n - L].
            outside = self.counter([-self.member(k, j) for j in range(n)], n)
            for i in range(n):
                if need[i] >= 2:
                    self.add([-self.pool.id(("stuck", k, i)), -outside.rhs[n - need[i]]])
        for i in range(n):
            for j in range(n):
                if i != j and need[i] + need[j] > n:  # |S1| + |S2| <= n: not both stuck
                    self.add([-self.pool.id(("stuck", 1, i)), -self.pool.id(("stuck", 2, j))])

    def at_most(self, m: int) -> list[int]:
        """Assumptions bounding |X_S1^r| + |X_S2^r| <= m (not (c) for s = m + 1)."""
        if m < 0:
            return [self.pool.id("false"), -self.pool.id("false")]  # contradictory: no pair below 0
        if self.total is None or m >= len(self.reached):
            return []
        return [-self.total.rhs[m]]


# -- deciders and optimizers ------------------------------------------------------

def cheap_pairs(D: Digraph) -> list[tuple[frozenset[int], frozenset[int]]]:
    """Pairs whose value bounds r(D) from above: a least in-degree node vs the rest, and a bisection."""
    n = D.n
    everyone = frozenset(range(n))
    low = min(range(n), key=lambda i: len(D.in_neighbors[i]))
    half = frozenset(range(n // 2))
    return [(frozenset([low]), everyone - {low}), (half, everyone - half)]


def _stats(formula: _Formula, calls: int) -> dict[str, object]:
    return {"solver": formula.solver_name, "solver_calls": calls, "variables": formula.top_variable(),
            "clauses": formula.solver.nof_clauses()}


def decide_r_robust(D: Digraph, prop: RRobust, deadline: Deadline) -> Search:
    if prop.r == 0 or D.n < 2:
        return Search("none", stats={"solver_calls": 0})  # 0-robust always; no pair when n = 1
    formula = PairFormula(D, prop.r - 1)
    try:
        status, pair = formula.solve([formula.level(prop.r - 1)], deadline)
        witness = {"S1": pair[0], "S2": pair[1]} if pair else None
        return Search(status, witness, _stats(formula, 1))
    finally:
        formula.close()


def decide_rs_robust(D: Digraph, prop: RSRobust, deadline: Deadline) -> Search:
    if prop.r == 0 or D.n < 2:
        return Search("none", stats={"solver_calls": 0})  # X_S^0 = S: (a) always holds
    formula = RSFormula(D, prop.r)
    try:
        status, pair = formula.solve(formula.at_most(prop.s - 1), deadline)
        witness = {"S1": pair[0], "S2": pair[1]} if pair else None
        return Search(status, witness, _stats(formula, 1))
    finally:
        formula.close()


def robustness(D: Digraph, deadline: Deadline) -> Extremum:
    """r(D) by descending search from the best cheap pair; each model's own value is the next bound."""
    if D.n == 1:
        return Extremum(1, 1, None, {})
    best = min(cheap_pairs(D), key=lambda pair: known(r_value(D, *pair)))
    upper, lower = known(r_value(D, *best)), 0
    formula = PairFormula(D, max(upper - 1, 0))
    calls = 0
    try:
        while lower < upper:
            calls += 1
            status, pair = formula.solve([formula.level(upper - 1)], deadline)
            if status == "limit":
                break
            if status == "none":
                lower = upper  # no pair of value <= upper - 1: D is upper-robust
            else:
                best, upper = pair, known(r_value(D, *pair))
        return Extremum(lower, upper, {"S1": best[0], "S2": best[1]}, _stats(formula, calls))
    finally:
        formula.close()


def s_star(D: Digraph, deadline: Deadline, r: int) -> Extremum:
    """s*(r): the least |X_S1^r| + |X_S2^r| over pairs with neither set fully r-reachable (n if none)."""
    n = D.n
    if r == 0 or n < 2:
        return Extremum(n, n, None, {"solver_calls": 0})
    formula = RSFormula(D, r)
    try:
        status, pair = formula.solve([], deadline)
        calls = 1
        if status == "limit":
            return Extremum(0, n, None, _stats(formula, calls))
        if status == "none":
            return Extremum(n, n, None, _stats(formula, calls))  # no pair at all: (r, n)-robust
        best, upper, lower = pair, known(rs_value(D, r, *pair)), 0
        while lower < upper:
            calls += 1
            status, pair = formula.solve(formula.at_most(upper - 1), deadline)
            if status == "limit":
                break
            if status == "none":
                lower = upper
            else:
                best, upper = pair, known(rs_value(D, r, *pair))
        return Extremum(lower, upper, {"S1": best[0], "S2": best[1]}, _stats(formula, calls))
    finally:
        formula.close()
