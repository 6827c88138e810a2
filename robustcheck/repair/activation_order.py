"""The exact activation repair by the order formulation, a MILP (HiGHS), optionally with new leaders.

Small graphs; exact; also new leaders.
The order formulation as a MILP (HiGHS): positions p_i, "j before i"
b_ji, arcs x_ji <= b_ji from followers, each follower's t counted
in-arcs (or leader-fed), and optionally new leaders y_i at a cost (the
leader/arc mix). Any solution sorted by p is an order certificate of
D + A; a repair's peel order gives a solution of no greater cost.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import replace
from typing import Any

from ..engines.base import Deadline
from ..engines.solvers import milp_backend, new_variable, solve_milp
from ..properties import LeaderProperty
from .activation_fixes import _drop_free, _fed_at
from .outcome import Outcome
from .problem import Arc, Problem, scale_costs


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
    milp = _OrderMILP(problem, prop, leader_cost)
    if upper_arcs is not None:
        milp.row(milp.cost() <= milp.in_units(upper_arcs, []))
    started = time.perf_counter()
    solver = milp_backend(backend)
    answer = solve_milp(milp.model, solver, deadline, integral=True)
    seconds = time.perf_counter() - started
    stats = {"variables": len(milp.model.variables()), "constraints": milp.model.numConstraints(),
             "solver seconds": round(seconds, 3)}
    method = "exact: order MILP" + (" with new leaders" if milp.y else "") + f" ({solver})"
    if answer.state == "infeasible":
        return Outcome(status="impossible", arcs=None, lower=0.0, proof="the order MILP is infeasible",
                       proof_kind="solver proof of infeasibility", method=method, master=solver,
                       reason="the solver proved that no order, arcs and new leaders meet the requirements",
                       stats=stats)
    if not answer.has_point:
        lower = milp.as_cost(_proved_units(answer.bound))
        return Outcome(status="unknown", arcs=None if upper_arcs is None else list(upper_arcs), lower=lower,
                       proof="the solver's dual bound when the limit stopped it", proof_kind="MILP dual bound",
                       method=method, master=solver, stats=stats)
    return _solved(problem, prop, milp, answer, upper_arcs, solver, method, stats)


class _OrderMILP:
    """The order MILP of one repair (:func:`exact_order`), its variables and rows created in a fixed order."""

    def __init__(self, problem: Problem, prop: LeaderProperty, leader_cost: Mapping[int, float] | None) -> None:
        import pulp  # heavy: PuLP loads only when an order MILP is built, so `import robustcheck.repair` stays light

        self.sum = pulp.lpSum
        self.problem, self.L = problem, prop.leaders
        self.t, self.f = prop.threshold, _fed_at(prop)
        self.followers = [i for i in range(problem.n) if i not in self.L]
        fset = set(self.followers)
        self.M = len(self.followers) + 1
        self.model = pulp.LpProblem("repair_order", pulp.LpMinimize)
        self.counter = 0
        self.x = {a: self.var("x") for a in problem.arcs if a[1] in fset}
        self.lc = dict(leader_cost or {})
        self.y = {i: self.var("y") for i in self.followers if i in self.lc}
        # The objective is in whole units, the arcs' and the new leaders' costs scaled together exactly
        # (problem.scale_costs), so no solver tolerance exceeds the difference between two repairs.
        self.unit, self.units = scale_costs([problem.arc_cost(a) for a in self.x] + list(self.lc.values()) + [1.0])
        self.model += self.cost()
        if self.y:
            self.row(self.sum(self.y.values()) >= min(problem.n, self.t if self.f is None else self.f) - len(self.L))
        self.p = {i: self.var("p", "Continuous", self.M) for i in self.followers}
        self.b: dict[Arc, Any] = {}
        for i in self.followers:
            self._require(i)

    # -- building blocks
    def var(self, prefix: str, cat: str = "Binary", high: float = 1) -> Any:
        self.counter += 1
        return new_variable(self.model, f"{prefix}{self.counter}", 0, high, cat)

    def row(self, expr: Any) -> None:
        self.counter += 1
        self.model.addConstraint(expr, f"r{self.counter}")

    def weight(self, a: Arc) -> int:
        return self.units[self.problem.arc_cost(a)]

    def in_units(self, arcs: list[Arc], new: list[int]) -> int:
        return sum(self.weight(a) for a in arcs) + sum(self.units[self.lc[i]] for i in new)

    def as_cost(self, whole: int) -> float:
        return float(whole * self.unit)

    def cost(self) -> Any:
        """The objective: the added arcs' and the new leaders' costs, in whole units."""
        return (self.sum(self.weight(a) * v for a, v in self.x.items())
                + self.sum(self.units[self.lc[i]] * v for i, v in self.y.items()))

    def before(self, j: int, i: int) -> Any:
        """b_ji, "j before i", created with its rows on first use."""
        b = self.b
        if (j, i) not in b:
            b[(j, i)] = self.var("b")
            self.row(self.p[j] + 1 <= self.p[i] + self.M * (1 - b[(j, i)]))
            if (i, j) in b:
                self.row(b[(j, i)] + b[(i, j)] <= 1)
        return b[(j, i)]

    # -- the rows of one follower
    def _require(self, i: int) -> None:
        """Follower i has t counted in-arcs, unless it is leader-fed (z_i) or becomes a leader (y_i)."""
        counted, const = self._counted(i)
        exempt: list[Any] = [self.y[i]] if i in self.y else []
        if self.f is not None:
            fed, z = self._fed(i)
            if fed:
                return  # leader-fed already
            if z is not None:
                exempt.append(z)
        total = const + self.sum(counted)
        t = self.t
        self.row(total >= t * (1 - self.sum(exempt)) if exempt else total >= t)

    def _counted(self, i: int) -> tuple[list[Any], int]:
        """The terms counting i's in-arcs from placed nodes, and the number of its leader in-neighbours."""
        x, L = self.x, self.L
        counted: list[Any] = []
        const = 0
        for j in self.problem.base[i]:
            if j in L:
                const += 1
            else:
                counted.append(self.before(j, i))
        for _, j in self.problem.cand_in[i]:
            if (j, i) not in x:
                continue
            if j not in L:
                self.row(x[(j, i)] <= self.before(j, i))
            counted.append(x[(j, i)])
        return counted, const

    def _fed(self, i: int) -> tuple[bool, Any]:
        """TLF: whether i is leader-fed already, else z_i (i leader-fed, by new arcs or new leaders) or None."""
        x, y, base, cand_in, L, f = self.x, self.y, self.problem.base, self.problem.cand_in, self.L, self.f
        assert f is not None
        fed_terms = [x[(j, i)] for _, j in cand_in[i] if j in L and (j, i) in x]
        fed_const = len(base[i] & L)
        for j in base[i]:
            if j in y:
                u = self.var("u")
                self.row(u <= y[j])
                fed_terms.append(u)
        for _, j in cand_in[i]:
            if j in y and (j, i) in x:
                w = self.var("w")
                self.row(w <= y[j])
                self.row(w <= x[(j, i)])
                fed_terms.append(w)
        if fed_const >= f:
            return True, None
        if fed_terms and fed_const + len(fed_terms) >= f:
            z = self.var("z")
            self.row(f * z <= fed_const + self.sum(fed_terms))
            return False, z
        return False, None


def _proved_units(bound: float | None) -> int:
    """The solver's bound on the objective, as the whole number of units it proves."""
    if bound is None or not math.isfinite(bound):
        return 0
    return max(0, math.ceil(bound - 1e-6))


def _solved(problem: Problem, prop: LeaderProperty, milp: _OrderMILP, answer: Any, upper_arcs: list[Arc] | None,
            solver: str, method: str, stats: dict[str, Any]) -> Outcome:
    """The outcome of a solve that found a point: optimal when the choice meets the proved bound."""
    arcs = sorted(a for a, v in milp.x.items() if (v.value() or 0) > 0.5)
    added = sorted(i for i, v in milp.y.items() if (v.value() or 0) > 0.5)
    whole = milp.in_units(arcs, added)
    bound = answer.objective if answer.state == "optimal" and answer.bound is None else answer.bound
    lower_units = whole if bound is None else min(whole, _proved_units(bound))
    optimal = answer.state == "optimal" and lower_units >= whole  # exact: the choice meets the bound
    if upper_arcs is not None and milp.in_units(upper_arcs, []) < whole:  # keep the better repair
        arcs, added, whole = sorted(upper_arcs), [], milp.in_units(upper_arcs, [])
    value, lower = milp.as_cost(whole), milp.as_cost(lower_units)
    arcs = _drop_free(problem, replace(prop, leaders=milp.L | frozenset(added)), arcs)
    return Outcome(status="optimal" if optimal else "unknown", arcs=arcs, lower=min(lower, value),
                   proof=(f"the solver ({solver}) proved the order MILP's optimum {value:g}" if optimal
                          else "the solver's dual bound when the limit stopped it"),
                   proof_kind="MILP optimum" if optimal else "MILP dual bound", method=method,
                   master=solver, leaders_added=added if milp.y else None, stats=stats)
