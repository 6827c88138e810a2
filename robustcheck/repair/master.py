"""The masters of the counterexample-guided repairs: which arcs to add, given the cuts found so far.

A master holds one 0/1 decision ``x_a`` per candidate arc a and minimises
``sum_a cost(a) x_a`` subject to *cuts*, each the statement "this
counterexample of D is no counterexample of D + A" (the cuts and the proofs
that they are valid are in :mod:`.pairs` and :mod:`.activation`). Two
backends give the same answers:

* :class:`SatMaster` (integer costs; the default): the cuts as clauses, the
  objective as a totalizer (``pysat.card.ITotalizer``) over unit literals,
  each repeated ``cost`` times: in a directed problem the literals of each
  node's exact count of chosen in-arcs (:meth:`SatMaster.node_count`, also
  linked to every cut member of that node), else the arc literals; linear
  search from below, so an UNSAT answer at cost k is the solver's proof that
  every repair costs more than k.
* :class:`MilpMaster` (any nonnegative costs, through PuLP and HiGHS): the
  cuts as rows; the solver's optimum (or, at a time limit, its dual bound)
  is the lower bound. For integer costs a *cutoff* row ``cost <= best - 1``
  makes "infeasible" the proof that the best repair is optimal.

Both build their solvers only through :mod:`robustcheck.engines.solvers`.

The building blocks (a *handle* is True, False or a solver variable):

``reach(S, t)``
    "some member of S gets at least t in-neighbours outside S": one handle
    ``m[S,i]`` per member i with ``d(S,i) m[S,i] <= sum_{j in O(S,i)} x_ji``
    (``d(S,i) = t - |V_i \\ S|`` counted in D, ``O(S,i)`` the candidate
    sources of i outside S); m is True when d <= 0 and False when
    d > |O(S,i)|. Created once per (S, t) and shared by every cut that
    mentions S.
``full(S, t)``
    "every member of S gets there" (the conditions (a) and (b) of
    (r,s)-robustness).
``fed(i, k)``
    "i gets k more leader in-neighbours" (TLF), the same counter over the
    candidate arcs from leaders.
"""

from __future__ import annotations

import math
import time
from abc import ABC, abstractmethod
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any

from ..engines.base import Deadline
from ..engines.solvers import SAT_SOLVER, new_variable, sat_solver, solve_milp, solve_sat
from .problem import Arc, Problem

__all__ = ["MasterAnswer", "Master", "SatMaster", "MilpMaster", "make_master", "MasterLoop", "SAT_OBJECTIVE_MAX",
           "SAT_UNIT_MAX", "weighted_at_most"]

#: The SAT master repeats each arc literal ``cost`` times in its objective; above this many literals
#: (large integer costs) the MILP master is used instead.
SAT_OBJECTIVE_MAX = 20_000

#: ... and ``auto`` uses it only while no arc costs more than this many units: the unary objective's
#: totalizer grows with the costs (integer costs near 1000 and 5000 took 80 s where HiGHS, with the
#: exact re-proof of its optimum, takes under a second).
SAT_UNIT_MAX = 100

Handle = Any  # True, False, a SAT literal or a PuLP variable

#: The SAT master's solves run in slices of at most this many seconds, each a fresh
#: :func:`~robustcheck.engines.solvers.solve_sat` call (the solver keeps what it learnt): its conflict
#: budget then restarts small, so a time limit is overrun by at most about one slice, not by one
#: full-size conflict chunk (which on the larger master formulas took up to 25 s on a loaded machine).
SAT_SLICE_SECONDS = 2.0


def solve_sliced(solver: Any, assumptions: list[int], deadline: Deadline, name: str) -> bool | None:
    """:func:`~robustcheck.engines.solvers.solve_sat` within ``deadline``, in slices of at most
    :data:`SAT_SLICE_SECONDS`; None when the deadline passes first."""
    while True:
        remaining = deadline.remaining()
        if remaining is None:
            return solve_sat(solver, assumptions, deadline, name)
        if remaining <= 0:
            return None
        answer = solve_sat(solver, assumptions, Deadline(min(remaining, SAT_SLICE_SECONDS)), name)
        if answer is not None:
            return answer


@dataclass(frozen=True)
class MasterAnswer:
    """A master solve: ``optimal`` (``arcs`` is a solution of the master and every solution costs at
    least ``lower`` units; the choice is the cheapest only when its exact cost in units equals
    ``lower``), ``infeasible`` (no solution below the cutoff: the best known repair is optimal) or
    ``limit`` (``lower`` is still a bound). Costs are in the problem's integer units
    (:func:`~robustcheck.repair.problem.scale_costs`)."""

    state: str
    lower: int
    arcs: list[Arc] | None = None


class Master(ABC):
    """Cuts over the candidate arcs; subclasses provide the solver primitives."""

    backend: str = ""

    def __init__(self, problem: Problem, arcs: Sequence[Arc]) -> None:
        self.problem = problem
        self.arcs = list(arcs)
        self._members: dict[tuple[frozenset[int], int], dict[int, Handle]] = {}
        self._reach: dict[tuple[frozenset[int], int], Handle] = {}
        self._full: dict[tuple[frozenset[int], int], Handle] = {}
        self._fed: dict[tuple[int, int], Handle] = {}
        self.x: dict[Arc, Handle] = {}
        self.sources: list[list[int]] = [[] for _ in range(problem.n)]
        for j, i in self.arcs:
            self.sources[i].append(j)
        self.cuts = 0
        #: Every cut added, as (method name, arguments), so that another master can be given the same
        #: cuts (:meth:`MasterLoop.finish` re-proves a MILP master's optimum with the SAT master).
        self.log: list[tuple[str, tuple[Any, ...]]] = []

    def replay(self, log: Iterable[tuple[str, tuple[Any, ...]]]) -> None:
        """Add the cuts of another master's :attr:`log`."""
        for name, args in log:
            getattr(self, name)(*args)

    def _shared(self, arc: Arc, make: Any) -> Handle:
        """The decision of ``arc``: its twin's in an undirected repair (one edge, one variable; the twin's
        cost is 0, so the objective counts the edge once: :mod:`.problem`), else a new one from ``make``."""
        twin = self.problem.twin(arc)
        return self.x[twin] if twin is not None and twin in self.x else make()

    # -- primitives --------------------------------------------------------------
    @abstractmethod
    def _at_least(self, handles: list[Handle], d: int) -> Handle:
        """A handle that can be True only if at least d of ``handles`` (variables) are."""

    @abstractmethod
    def _any(self, handles: list[Handle]) -> Handle:
        """A handle that can be True only if one of ``handles`` (variables) is."""

    @abstractmethod
    def _all(self, handles: list[Handle]) -> Handle:
        """A handle that can be True only if all of ``handles`` (variables) are."""

    @abstractmethod
    def _require(self, handles: list[Handle]) -> None:
        """At least one of ``handles`` (variables) is True."""

    @abstractmethod
    def set_cutoff(self, upper: int) -> None:
        """Only solutions cheaper than ``upper`` units (so of at most ``upper - 1``) are of interest."""

    @abstractmethod
    def solve(self, deadline: Deadline) -> MasterAnswer: ...

    def close(self) -> None:  # noqa: B027 (a master with nothing to free need not override it)
        """Free the solver."""

    # -- combinators over constants -------------------------------------------------
    def _or(self, handles: Iterable[Handle]) -> Handle:
        live = []
        for h in handles:
            if h is True:
                return True
            if h is not False:
                live.append(h)
        return self._any(live) if live else False

    def _and(self, handles: Iterable[Handle]) -> Handle:
        live = []
        for h in handles:
            if h is False:
                return False
            if h is not True:
                live.append(h)
        return self._all(live) if live else True

    def _clause(self, handles: Iterable[Handle]) -> bool:
        """Require one of ``handles``; False when none can ever be True (nothing is added then)."""
        live = []
        for h in handles:
            if h is True:
                return True
            if h is not False:
                live.append(h)
        if not live:
            return False
        self._require(live)
        return True

    # -- the building blocks of the module docstring ---------------------------------
    def members(self, S: frozenset[int], t: int) -> dict[int, Handle]:
        """``m[S,i]`` for every member i: i gets t in-neighbours outside S."""
        key = (S, t)
        found = self._members.get(key)
        if found is None:
            base = self.problem.base
            found = {}
            for i in sorted(S):
                need = t - len(base[i] - S)
                found[i] = self._at_least([self.x[(j, i)] for j in self.sources[i] if j not in S], need)
            self._members[key] = found
        return found

    def reach(self, S: frozenset[int], t: int) -> Handle:
        key = (S, t)
        if key not in self._reach:
            self._reach[key] = self._or(self.members(S, t).values())
        return self._reach[key]

    def full(self, S: frozenset[int], t: int) -> Handle:
        key = (S, t)
        if key not in self._full:
            self._full[key] = self._and(self.members(S, t).values())
        return self._full[key]

    def fed(self, i: int, leaders: frozenset[int], need: int) -> Handle:
        """i gets ``need`` more leader in-neighbours (candidate arcs from leaders)."""
        key = (i, need)
        if key not in self._fed:
            self._fed[key] = self._at_least([self.x[(j, i)] for j in self.sources[i] if j in leaders], need)
        return self._fed[key]

    def add_lex_leader(self, perm: Sequence[int]) -> bool:
        """Symmetry breaking: keep only choices x with x <=lex sigma(x) for the node permutation ``perm``.

        Valid when sigma is an automorphism of D that maps candidates to
        candidates of the same cost: then sigma maps repairs to repairs of the
        same cost, and the lex-least member of each orbit meets every such
        constraint, so no cost is lost. Returns False when this backend does
        not break symmetries.
        """
        return False

    # -- cuts ------------------------------------------------------------------------
    def add_pair_cut(self, S1: frozenset[int], S2: frozenset[int], r: int) -> bool:
        """r-robust cut: S1 or S2 becomes r-reachable. False if it never can."""
        self.cuts += 1
        self.log.append(("add_pair_cut", (S1, S2, r)))
        return self._clause([self.reach(S1, r), self.reach(S2, r)])

    def add_rs_cut(self, S1: frozenset[int], S2: frozenset[int], r: int, s: int) -> bool:
        """(r,s) cut: all of S1 reaches, or all of S2, or s members of S1 ∪ S2 do. False if impossible."""
        self.cuts += 1
        self.log.append(("add_rs_cut", (S1, S2, r, s)))
        handles = list(self.members(S1, r).values()) + list(self.members(S2, r).values())
        have = sum(1 for h in handles if h is True)
        live = [h for h in handles if h is not True and h is not False]
        count: Handle = True if have >= s else (self._at_least(live, s - have) if live else False)
        return self._clause([self.full(S1, r), self.full(S2, r), count])

    def add_set_cut(self, C: frozenset[int], t: int, fed_need: dict[int, int] | None = None,
                    leaders: frozenset[int] = frozenset()) -> bool:
        """Strong/TLF cut: some member of C becomes t-reachable from outside C, or (TLF) gets
        ``fed_need[i]`` more leader in-neighbours. False if it never can."""
        self.cuts += 1
        self.log.append(("add_set_cut", (C, t, fed_need, leaders)))
        handles = [self.reach(C, t)]
        if fed_need:
            handles += [self.fed(i, leaders, fed_need[i]) for i in sorted(C) if i in fed_need]
        return self._clause(handles)


class SatMaster(Master):
    """The cuts as CNF; the objective as a totalizer; linear search on the cost (module docstring)."""

    backend = "sat"

    def __init__(self, problem: Problem, arcs: Sequence[Arc], solver_name: str = SAT_SOLVER) -> None:
        super().__init__(problem, arcs)
        self.solver_name = solver_name
        self.solver = sat_solver(solver_name)
        self.top = 0
        for a in self.arcs:
            self.x[a] = self._shared(a, self._fresh)
        self._objective: list[int] | None = None
        #: ``counts[i][t - 1]`` is true exactly when at least t of the arcs into i are chosen (built lazily).
        self.counts: dict[int, list[int]] = {}
        self.totalizer: Any = None
        self.cap = 0
        self.k = 0  # every cost below k has been refuted (UNSAT)
        self.upper: int | None = None
        self.clauses = 0

    def _fresh(self) -> int:
        self.top += 1
        return self.top

    def _add(self, clause: list[int]) -> None:
        self.clauses += 1
        self.solver.add_clause(clause)

    def _at_least(self, handles: list[Handle], d: int) -> Handle:
        # A lower-bound sequential counter: c[j][t] -> c[j-1][t] or lit_j, c[j][t] -> c[j-1][t] or
        # c[j-1][t-1]; by induction c[k][d] forces at least d true literals (the only direction a cut needs).
        if d <= 0:
            return True
        if d > len(handles):
            return False
        if d == 1:
            g = self._fresh()
            self._add([-g] + list(handles))
            return g
        previous: list[int | None] = [None] * (d + 1)
        for j, literal in enumerate(handles, start=1):
            current: list[int | None] = [None] * (d + 1)
            for t in range(1, min(j, d) + 1):
                c = self._fresh()
                below = previous[t]
                self._add([-c] + ([below] if below else []) + [literal])
                if t >= 2:
                    lower = previous[t - 1]
                    self._add([-c] + ([below] if below else []) + ([lower] if lower else []))
                current[t] = c
            previous = current
        return previous[d]

    def _any(self, handles: list[Handle]) -> Handle:
        g = self._fresh()
        self._add([-g] + list(handles))
        return g

    def _merge(self, a: list[int], b: list[int]) -> list[int]:
        """Unary sum of two unary counts (``a[s - 1]`` true exactly when the first count is at least s),
        both directions: the totalizer's "at least" clauses and its "at most" clauses."""
        p, q = len(a), len(b)
        c = [self._fresh() for _ in range(p + q)]
        for s in range(p + 1):
            for t in range(q + 1):
                if s + t:  # a >= s and b >= t  ->  c >= s + t
                    self._add([c[s + t - 1]] + ([-a[s - 1]] if s else []) + ([-b[t - 1]] if t else []))
                if s + t < p + q:  # a <= s and b <= t  ->  c <= s + t
                    self._add([-c[s + t]] + ([a[s]] if s < p else []) + ([b[t]] if t < q else []))
        return c

    def _count(self, literals: list[int]) -> list[int]:
        if len(literals) <= 1:
            return list(literals)
        half = len(literals) // 2
        return self._merge(self._count(literals[:half]), self._count(literals[half:]))

    def node_count(self, i: int) -> list[int]:
        """The exact unary count of the chosen arcs into i: entry t - 1 is true iff at least t are chosen."""
        found = self.counts.get(i)
        if found is None:
            found = self.counts[i] = self._count([self.x[(j, i)] for j in self.sources[i]])
        return found

    def members(self, S: frozenset[int], t: int) -> dict[int, Handle]:
        """As :meth:`Master.members`, each new member literal also linked to its node's count: m[S,i]
        needs d(S,i) chosen arcs into i from outside S, so at least d(S,i) into i (an implied clause).
        Conflicts are then learnt over the counts, shared by every set that holds i (the counts'
        relaxation alone, "some member of each cut gets d more in-arcs", bounds G(20, 0.3) seed 9's
        master within 2 of its optimum at once), not over each choice of sources."""
        fresh = (S, t) not in self._members
        found = super().members(S, t)
        if fresh:
            base = self.problem.base
            for i, h in found.items():
                if h is not True and h is not False:
                    self._add([-h, self.node_count(i)[t - len(base[i] - S) - 1]])
        return found

    def _all(self, handles: list[Handle]) -> Handle:
        g = self._fresh()
        for h in handles:
            self._add([-g, h])
        return g

    def _require(self, handles: list[Handle]) -> None:
        self._add(list(handles))

    def set_cutoff(self, upper: int) -> None:
        self.upper = upper

    @property
    def objective(self) -> list[int]:
        """The unary objective, one literal per unit of cost (built when first used).

        In a directed problem, a node whose candidate in-arcs all cost u units contributes its count's
        literals (:meth:`node_count`), each u times: "t arcs into i" is then one literal the cost
        bound and the cuts' links share. The counts are exact (both directions), so the number of true
        literals is the cost either way. Any other arc (an undirected problem's shared edge variables,
        or a node with mixed costs) contributes its own literal once per unit, as before.
        """
        if self._objective is None:
            units = self.problem.arc_units
            into: dict[int, list[Arc]] = {}
            for a in self.arcs:
                into.setdefault(a[1], []).append(a)
            lits: list[int] = []
            for i, arcs in sorted(into.items()):
                costs = {units(a) for a in arcs}
                if not self.problem.undirected and len(costs) == 1:
                    (u,) = costs
                    lits += [lit for lit in self.node_count(i) for _ in range(u)]
                else:
                    lits += [self.x[a] for a in arcs for _ in range(units(a))]
            self._objective = lits
        return self._objective

    def refute(self, k: int, deadline: Deadline) -> bool | None:
        """True when no choice of cost <= ``k`` units meets the cuts (the solver's UNSAT proof, exact
        integer arithmetic), False when one does, None at the deadline.

        The bound is added as clauses by :func:`weighted_at_most` (binary adders, exact for any size of
        costs), so this needs no unary objective; the solver is used for nothing else afterwards.
        """
        if k < 0:
            return True
        weighted_at_most(self._add, self._fresh, [(self.x[a], self.problem.arc_units(a)) for a in self.arcs], k)
        answer = solve_sliced(self.solver, [], deadline, self.solver_name)
        return None if answer is None else not answer

    def add_lex_leader(self, perm: Sequence[int]) -> bool:
        # x <=lex y with y_k = x_{sigma(arc_k)}: a[k] "equal so far" (a[0] true);
        # a[k-1] -> (x_k -> y_k); a[k-1] and x_k = y_k -> a[k], that is (given x_k <= y_k)
        # a[k-1] and not y_k -> a[k], and a[k-1] and x_k -> a[k].
        pairs = [(self.x[(j, i)], self.x[(perm[j], perm[i])]) for j, i in self.arcs]
        equal: int | None = None  # None: true
        for position, (x, y) in enumerate(pairs):
            if x == y:
                continue
            prefix = [] if equal is None else [-equal]
            self._add(prefix + [-x, y])
            if position == len(pairs) - 1:
                break
            nxt = self._fresh()
            self._add(prefix + [y, nxt])
            self._add(prefix + [-x, nxt])
            equal = nxt
        return True

    def _at_most(self, k: int) -> list[int]:
        """The assumption "cost <= k" (empty when every solution qualifies)."""
        from pysat.card import ITotalizer

        lits = self.objective
        if k >= len(lits):
            return []
        if self.totalizer is None:
            self.cap = min(max(k + 1, 8), len(lits))
            self.totalizer = ITotalizer(lits=lits, ubound=self.cap, top_id=self.top)
            self.top = self.totalizer.top_id
            for clause in self.totalizer.cnf.clauses:
                self._add(clause)
        elif k + 1 > self.cap:
            old = len(self.totalizer.cnf.clauses)
            self.cap = min(max(k + 1, 2 * self.cap), len(lits))
            self.totalizer.increase(ubound=self.cap, top_id=self.top)
            self.top = self.totalizer.top_id
            for clause in self.totalizer.cnf.clauses[old:]:
                self._add(clause)
        return [-self.totalizer.rhs[k]]

    def solve(self, deadline: Deadline) -> MasterAnswer:
        """The cheapest choice meeting the cuts: probe "cost <= p" from the refuted bound k upwards in
        growing steps (k, k+1, k+3, k+7, ...) until one is satisfiable, then bisect between the last
        refuted bound and that model's exact cost (in units).

        Every UNSAT answer at p is the solver's proof that every choice costs
        more than p; cuts are only ever added, so a refuted cost stays refuted
        (``k`` only grows). The answer is "optimal" only when the model's
        exact cost equals the refuted bound. The steps keep the totalizer's
        bound within twice the optimum, as the one-by-one search did, with
        logarithmically many solves instead of one per unit of cost.
        """
        best: list[Arc] | None = None
        high: int | None = None  # the exact cost of ``best``
        step = 1
        while True:
            cap = None if self.upper is None else self.upper - 1
            if high is not None and self.k >= high:
                return MasterAnswer("optimal", high, best)
            if cap is not None and self.k > cap:
                return MasterAnswer("infeasible", self.k)
            if high is None:
                probe = self.k if step == 1 else self.k + step - 1
                if cap is not None:
                    probe = min(probe, cap)
            else:
                probe = (self.k + high - 1) // 2
            answer = solve_sliced(self.solver, self._at_most(probe), deadline, self.solver_name)
            if answer is None:
                return MasterAnswer("limit", self.k)
            if not answer:
                self.k = probe + 1
                step *= 2
                continue
            model = self.solver.get_model()
            true = {literal for literal in model if literal > 0}
            best = [a for a, v in self.x.items() if v in true]
            high = self.problem.total_units(best)

    def close(self) -> None:
        self.solver.delete()


def weighted_at_most(add: Callable[[list[int]], None], fresh: Callable[[], int],
                     terms: Sequence[tuple[int, int]], k: int) -> None:
    """Clauses that hold exactly when ``sum(weight for literal, weight in terms if literal) <= k``.

    The weights are added in binary: each weight's set bits put its literal
    in the column of that power of two, and full and half adders (Tseitin
    encodings of both directions, so every sum bit is a function of the
    literals) reduce each column to one bit, carrying into the next. Then,
    for every bit position i where k has a 0, the clause "not (bit i is 1 and
    every higher bit equals k's)" forbids exactly the sums above k (at the
    highest bit where a larger sum differs from k, it has a 1 and k a 0).
    Integer arithmetic throughout; the size is about the number of set bits
    of the weights times a small constant, whatever the weights' magnitude.
    """
    if k < 0:
        add([])
        return
    columns: dict[int, list[int]] = {}
    for literal, weight in terms:
        position = 0
        while weight:
            if weight & 1:
                columns.setdefault(position, []).append(literal)
            weight >>= 1
            position += 1
    bits: dict[int, int] = {}
    position = 0
    while columns:
        column = columns.pop(position, [])
        while len(column) >= 2:
            a, b = column.pop(), column.pop()
            c = column.pop() if column else None
            total, carry = fresh(), fresh()
            if c is None:  # half adder: total = a xor b, carry = a and b
                for clause in ([-a, -b, -total], [a, b, -total], [a, -b, total], [-a, b, total],
                               [-carry, a], [-carry, b], [carry, -a, -b]):
                    add(clause)
            else:  # full adder: total = a xor b xor c, carry = majority(a, b, c)
                for x in (a, -a):
                    for y in (b, -b):
                        for z in (c, -c):
                            odd = (x > 0) + (y > 0) + (z > 0)
                            add([-x, -y, -z, total if odd % 2 else -total])
                for clause in ([-a, -b, carry], [-a, -c, carry], [-b, -c, carry],
                               [a, b, -carry], [a, c, -carry], [b, c, -carry]):
                    add(clause)
            column.insert(0, total)
            columns.setdefault(position + 1, []).append(carry)
        if column:
            bits[position] = column[0]
        position += 1
    top = max(bits, default=-1)
    for i in range(top + 1):
        if k >> i & 1 or i not in bits:
            continue
        clause = [-bits[i]]
        trivially_true = False
        for j in range(i + 1, max(top, k.bit_length()) + 1):
            if k >> j & 1:
                if j not in bits:
                    trivially_true = True  # bit j is 0 < 1: the sum is below k there
                    break
                clause.append(-bits[j])
            elif j in bits:
                clause.append(bits[j])
        if not trivially_true:
            add(clause)


class MilpMaster(Master):
    """The cuts as rows of a PuLP problem solved by HiGHS (or CBC), the objective in integer units.

    The solver's answers are floating point: its bound is read as a whole
    number of units (after a tolerance of 1e-6 units), and a choice counts as
    the cheapest only when its exact cost reaches that bound. An optimum that
    the loop ends with is re-proved by the SAT master (:meth:`MasterLoop.finish`).
    """

    def __init__(self, problem: Problem, arcs: Sequence[Arc], backend: str = "highs") -> None:
        import pulp

        super().__init__(problem, arcs)
        self.backend = backend
        self.pulp = pulp
        self.model = pulp.LpProblem("repair_master", pulp.LpMinimize)
        self.names = 0
        for a in self.arcs:
            self.x[a] = self._shared(a, lambda: self._var("x", "Binary"))
        self.cost_expression = pulp.lpSum(problem.arc_units(a) * v for a, v in self.x.items())
        self.model += self.cost_expression
        self.cutoff: str | None = None

    def _var(self, prefix: str, cat: str) -> Any:
        self.names += 1
        return new_variable(self.model, f"{prefix}{self.names}", 0, 1, cat)

    def _row(self, row: Any) -> None:
        self.names += 1
        self.model.addConstraint(row, f"c{self.names}")

    def _at_least(self, handles: list[Handle], d: int) -> Handle:
        if d <= 0:
            return True
        if d > len(handles):
            return False
        m = self._var("m", "Binary")
        self._row(d * m <= self.pulp.lpSum(handles))
        return m

    def _any(self, handles: list[Handle]) -> Handle:
        rho = self._var("rho", "Continuous")
        self._row(rho <= self.pulp.lpSum(handles))
        return rho

    def _all(self, handles: list[Handle]) -> Handle:
        full = self._var("full", "Continuous")
        for h in handles:
            self._row(full <= h)
        return full

    def _require(self, handles: list[Handle]) -> None:
        self._row(self.pulp.lpSum(handles) >= 1)

    def set_cutoff(self, upper: int) -> None:
        if self.cutoff is None:
            self.cutoff = "cutoff"
            self.model.addConstraint(self.cost_expression <= upper - 1, self.cutoff)
        else:
            self.model.get_constraint_by_name(self.cutoff).changeRHS(upper - 1)

    def solve(self, deadline: Deadline) -> MasterAnswer:
        answer = solve_milp(self.model, self.backend, deadline, integral=True)  # whole units
        if answer.state == "infeasible":
            return MasterAnswer("infeasible", 0)
        bound = answer.bound
        if answer.state == "optimal":
            arcs = [a for a, v in self.x.items() if v.value() is not None and v.value() > 0.5]
            value = self.problem.total_units(arcs)
            proved = value if bound is None else min(value, _units_above(bound))
            return MasterAnswer("optimal", proved, arcs)
        return MasterAnswer("limit", 0 if bound is None else _units_above(bound))


def _units_above(bound: float) -> int:
    """A solver's bound on an integer objective, as the whole number it proves (tolerance 1e-6)."""
    if not math.isfinite(bound):
        return 0
    return max(0, math.ceil(bound - 1e-6))


def make_master(problem: Problem, arcs: Sequence[Arc], name: str = "auto") -> Master:
    """The master ``name`` (``auto``: SAT for integer costs of moderate size, else HiGHS)."""
    if name == "auto":
        small = problem.total_units(arcs) <= SAT_OBJECTIVE_MAX and max(map(problem.arc_units, arcs), default=0) <= SAT_UNIT_MAX
        name = "sat" if small else "highs"
    if name == "sat":
        return SatMaster(problem, arcs)
    if name in ("highs", "cbc"):
        return MilpMaster(problem, arcs, name)
    raise ValueError(f"unknown master {name!r}")


class MasterLoop:
    """The bookkeeping both counterexample-guided repairs share (:mod:`.pairs`, :mod:`.activation`).

    It holds the best repair known (``best``, of cost ``upper`` units), the
    master's proved lower bound (units), and the status, proof and proof kind
    the search ends with. :meth:`ask` solves the master once and says whether
    the search goes on; :meth:`verified` records a master choice that the
    oracle found to be a repair; :meth:`improve` records a repair found some
    other way. Every comparison is between whole numbers of units
    (:func:`~robustcheck.repair.problem.scale_costs`), never floats.
    """

    def __init__(self, master: Master, best: Sequence[Arc]) -> None:
        self.master = master
        self.problem = master.problem
        self.best = list(best)
        self.upper = self.problem.total_units(self.best)
        master.set_cutoff(self.upper)
        self.lower = 0
        self.status, self.kind = "unknown", "none"
        self.proof = "a limit stopped the search before the master proved a lower bound"
        self.iterations = 0
        self.seconds = 0.0
        self.recheck = "none"

    def _cost(self, units: int) -> str:
        return f"{self.problem.cost_of_units(units):g}"

    def ask(self, deadline: Deadline, cuts: int) -> list[Arc] | None:
        """The master's cheapest choice under the ``cuts`` cuts so far, or None when the search is over."""
        self.iterations += 1
        started = time.perf_counter()
        answer = self.master.solve(deadline)
        self.seconds += time.perf_counter() - started
        self.lower = max(self.lower, answer.lower)
        backend = self.master.backend
        if answer.state == "infeasible":
            self.lower, self.status, self.kind = self.upper, "optimal", "master infeasible below the best repair"
            self.proof = (f"with the {cuts} cuts found, the {backend} master has no solution cheaper than "
                          f"{self._cost(self.upper)}")
            return None
        if answer.state != "optimal":
            self.proof, self.kind = f"the {backend} master's bound when the limit stopped it", "master bound at the limit"
            return None
        if self.lower >= self.upper:
            self.status, self.kind = "optimal", "master optimum"
            self.proof = f"the {backend} master proved cost >= {self._cost(self.lower)}"
            return None
        return list(answer.arcs or [])

    def verified(self, arcs: Sequence[Arc], cuts: int) -> bool:
        """The master's choice ``arcs`` is a repair. True when it is proved optimal (its exact cost
        meets the master's bound: no solution of the master, hence no repair, is cheaper); otherwise
        it is kept as the best repair if cheaper, the cutoff moves below it and the search goes on."""
        units = self.problem.total_units(arcs)
        if units < self.upper:
            self.best, self.upper = list(arcs), units
            self.master.set_cutoff(units)
        if self.lower >= self.upper:
            self.status, self.kind = "optimal", "master optimum"
            self.proof = (f"the {self.master.backend} master proved that every repair satisfying the {cuts} cuts "
                          f"costs at least {self._cost(self.lower)}, and D + its choice was verified")
            return True
        return False

    def improve(self, arcs: Sequence[Arc]) -> bool:
        """Keep ``arcs`` (a repair) when cheaper than the best; True when that closes the gap (optimal)."""
        units = self.problem.total_units(arcs)
        if units >= self.upper:
            return False
        self.best, self.upper = list(arcs), units
        self.master.set_cutoff(units)
        if self.lower >= self.upper:
            self.status, self.kind = "optimal", "master optimum"
            self.proof = f"the {self.master.backend} master proved cost >= {self._cost(self.lower)}"
            return True
        return False

    def finish(self, deadline: Deadline | None = None) -> float:
        """Close the solver; the lower bound to report, as a cost (at most ``upper``; equal means optimal).

        An optimum that a MILP master (floating point) claimed is re-proved by
        the SAT master over the same cuts in exact integer arithmetic ("no
        choice of cost <= upper - 1 units meets them": UNSAT), when the SAT
        objective is small enough (:data:`SAT_OBJECTIVE_MAX` literals). If it
        cannot be re-proved, the repair is reported as an upper bound
        (status ``upper-bound``) whose lower bound is the MILP's, kept below it.
        """
        self.master.close()
        if self.status != "optimal" and self.lower >= self.upper:
            self.status = "optimal"
        if self.status == "optimal" and self.master.backend != "sat" and self.upper > 0:
            self._recheck(deadline or Deadline(None))
        return self.problem.cost_of_units(min(self.lower, self.upper))

    def _recheck(self, deadline: Deadline) -> None:
        backend = self.master.backend
        sat = SatMaster(self.problem, self.master.arcs)
        try:
            sat.replay(self.master.log)
            answer = sat.refute(self.upper - 1, deadline)
        finally:
            sat.close()
        if answer:
            self.recheck = "re-proved by the SAT master"
            self.proof += (f"; re-proved in exact integer arithmetic: the SAT master over the same cuts has no "
                           f"choice cheaper than {self._cost(self.upper)}")
            return
        self.recheck = {None: "not re-proved (a limit stopped the SAT solver)",
                        False: "refuted by the SAT master"}[answer]
        self.status = "upper-bound"
        self.lower = min(self.lower, self.upper - 1) if answer is None else 0
        self.kind = f"{backend} master bound (floating point, not re-proved exactly)"
        self.proof = (f"the {backend} master's floating-point bound, {self._cost(self.lower)}; its claim that the "
                      f"repair of cost {self._cost(self.upper)} is optimal was {self.recheck}")
