"""The ILP engines' pair programs: the published mixed-integer programs, solved with PuLP.

This is a faithful transcription of

    J. Usevitch and D. Panagou, "Determining r- and (r,s)-Robustness of
    Digraphs Using Mixed Integer Linear Programming", Automatica 111 (2020),
    108586.

b1, b2 in {0,1}^n are the indicator vectors of S1 and S2 and L = Din - A is
the in-degree Laplacian (A[i][j] = 1 when j -> i). For a 0/1 vector b of a set S,

    (L b)_i = d_i b_i - sum_{j in V_i} b_j
            = |V_i \\ S|     if i in S,
            = -|V_i ∩ S| <= 0  if i not in S.

So a row ``(L b)_i <= t`` with t >= 0 binds only members of S, and
``L b <= t·1`` says exactly "no member of S has more than t in-neighbours
outside S", i.e. S is not (t+1)-reachable. (t >= 0 holds at every feasible
point, because a nonempty S has a member with (L b)_i >= 0.)

* **r(D)** (the paper's program for r(D)):
  ``min t  s.t.  L b1 <= t·1,  L b2 <= t·1,  b1 + b2 <= 1,
  1 <= 1ᵀb1 <= n-1,  1 <= 1ᵀb2 <= n-1``, t integer. The optimum is
  ``min over pairs of max(reach(S1), reach(S2)) = r(D)``.
* **s*(r)** (the paper's (r,s) program with indicators y1, y2; r fixed, big-M = n-1):
  ``min 1ᵀy1 + 1ᵀy2  s.t.  L b_k <= (r-1)·1 + (n-1)·y_k,  y_k <= b_k,
  1ᵀy_k <= 1ᵀb_k - 1,  b1 + b2 <= 1,  1 <= 1ᵀb_k <= n-1`` (k = 1, 2).
  y_k is forced to 1 on members with at least r outside in-neighbours
  (the nodes of X_{S_k}^r), and ``1ᵀy_k <= 1ᵀb_k - 1`` says S_k is not fully
  r-reachable. M = n-1 is large enough since (L b)_i <= d_i <= n-1.
  ``y_k <= b_k`` keeps y_k the indicator of X_{S_k}^r; it cannot change the
  optimum, because the big-M rows force y only on members. The
  optimum is s*(r) (at most n-2); an infeasible program means every pair
  has a fully r-reachable set, so D is (r,n)-robust.
* Decisions use the same programs with the objective bounded:
  ``t <= r-1`` (a feasible point is a counterexample to r-robustness) and
  ``1ᵀy1 + 1ᵀy2 <= s-1`` (a counterexample to (r,s)-robustness).

Solver status
-------------
Solves go through :func:`robustcheck.engines.solvers.solve_milp`, which reads
PuLP's ``sol_status``: only a proved optimum counts as optimal and only a
proved infeasibility as "none"; anything else is a limit. Under a limit, an
optimizer returns proved bounds: the upper bound from the incumbent (whose
pair is decoded and re-checked by the front end) and the lower bound from
the solver's best bound, rounded up after a 1e-6 tolerance because the
objective is an integer. The solve keeps HiGHS's banner off stdout.
"""

from __future__ import annotations

from typing import Any

from ...graph import Digraph
from ...pairs import known, r_value, rs_value
from ...properties import RRobust, RSRobust
from ..base import Deadline, Extremum, Search
from ..solvers import MilpAnswer, new_variable, solve_milp

__all__ = ["r_program", "rs_program", "decide_r", "decide_rs", "optimize_r", "optimize_s"]


# -- the programs -----------------------------------------------------------------

def _indicators(prob: Any, D: Digraph, name: str) -> dict[int, list[Any]]:
    return {k: [new_variable(prob, f"{name}{k}_{i}", cat="Binary") for i in range(D.n)] for k in (1, 2)}


def _laplacian_row(D: Digraph, b: list[Any], i: int) -> Any:
    """(L b)_i = d_i b_i - sum_{j in V_i} b_j."""
    import pulp

    return len(D.in_neighbors[i]) * b[i] - pulp.lpSum(b[j] for j in D.in_neighbors[i])


def _pair_constraints(prob: Any, D: Digraph, b: dict[int, list[Any]]) -> None:
    import pulp

    n = D.n
    for i in range(n):
        prob += b[1][i] + b[2][i] <= 1, f"disjoint_{i}"
    for k in (1, 2):
        prob += pulp.lpSum(b[k]) >= 1, f"nonempty_{k}"
        prob += pulp.lpSum(b[k]) <= n - 1, f"proper_{k}"


def r_program(D: Digraph, t_max: int | None = None) -> tuple[Any, Any, dict[int, list[Any]]]:
    """The r(D) program; with ``t_max`` the decision form (t <= t_max). Returns (problem, t, b)."""
    import pulp

    prob = pulp.LpProblem("r_robustness", pulp.LpMinimize)
    t = new_variable(prob, "t", 0, t_max, cat="Integer")
    b = _indicators(prob, D, "b")
    prob += t
    for k in (1, 2):
        for i in range(D.n):
            prob += _laplacian_row(D, b[k], i) <= t, f"not_reachable_{k}_{i}"
    _pair_constraints(prob, D, b)
    return prob, t, b


def rs_program(D: Digraph, r: int, s_max: int | None = None) -> tuple[Any, dict[int, list[Any]]]:
    """The s*(r) program (r >= 1); with ``s_max`` the decision form. Returns (problem, b)."""
    import pulp

    n = D.n
    prob = pulp.LpProblem("rs_robustness", pulp.LpMinimize)
    b = _indicators(prob, D, "b")
    y = _indicators(prob, D, "y")
    total = pulp.lpSum(y[1]) + pulp.lpSum(y[2])
    prob += total
    big_m = n - 1
    for k in (1, 2):
        for i in range(n):
            prob += _laplacian_row(D, b[k], i) <= (r - 1) + big_m * y[k][i], f"reached_{k}_{i}"
            prob += y[k][i] <= b[k][i], f"member_{k}_{i}"
        prob += pulp.lpSum(y[k]) <= pulp.lpSum(b[k]) - 1, f"not_all_reached_{k}"
    if s_max is not None:
        prob += total <= s_max, "count_bound"
    _pair_constraints(prob, D, b)
    return prob, b


# -- engine functions (shared by ilp:cbc, ilp:highs and ilp) ------------------------

def _decode(D: Digraph, b: dict[int, list[Any]]) -> tuple[frozenset[int], frozenset[int]] | None:
    """The pair of the solver's point, or None when it is not a pair of nonempty disjoint sets.

    A solver stopped by a time limit may hand back a point that satisfies
    nothing; such a point proves nothing and is dropped here.
    """
    S1, S2 = (frozenset(i for i in range(D.n) if (b[k][i].value() or 0) > 0.5) for k in (1, 2))
    return (S1, S2) if S1 and S2 and not S1 & S2 else None


def _pair_search(D: Digraph, prop: RRobust | RSRobust, prob: Any, b: dict[int, list[Any]], backend: str,
                 deadline: Deadline) -> Search:
    """Solve a decision program: proved infeasible is "none", a point that is a counterexample a pair, else a limit."""
    answer = solve_milp(prob, backend, deadline)
    stats = {"backend": backend, "solver_state": answer.state}
    if answer.state == "infeasible":
        return Search("none", stats=stats)
    pair = _decode(D, b) if answer.has_point else None
    if pair is not None and prop.is_counterexample(D, {"S1": pair[0], "S2": pair[1]}):
        return Search("violation", {"S1": pair[0], "S2": pair[1]}, stats)
    return Search("limit", stats=stats)


def decide_r(backend: str, D: Digraph, prop: RRobust, deadline: Deadline) -> Search:
    if prop.r == 0 or D.n < 2:
        return Search("none", stats={"backend": backend})
    prob, _, b = r_program(D, t_max=prop.r - 1)
    return _pair_search(D, prop, prob, b, backend, deadline)


def decide_rs(backend: str, D: Digraph, prop: RSRobust, deadline: Deadline) -> Search:
    if prop.r == 0 or D.n < 2:
        return Search("none", stats={"backend": backend})  # X_S^0 = S: (a) always holds
    prob, b = rs_program(D, prop.r, s_max=prop.s - 1)
    return _pair_search(D, prop, prob, b, backend, deadline)


def optimize_r(backend: str, D: Digraph, deadline: Deadline) -> Extremum:
    n = D.n
    if n == 1:
        return Extremum(1, 1, None, {})
    top = (n + 1) // 2
    prob, _, b = r_program(D)
    answer: MilpAnswer = solve_milp(prob, backend, deadline)
    stats = {"backend": backend, "solver_state": answer.state}
    pair = _decode(D, b) if answer.has_point else None
    if pair is not None:
        S1, S2 = pair
        value = known(r_value(D, S1, S2))
        upper = min(value, top)
        witness = {"S1": S1, "S2": S2} if value == upper else None
        return Extremum(answer.lower_bound(upper), upper, witness, stats)
    # n >= 2 always has a pair, so "infeasible" would be a solver error: prove nothing.
    return Extremum(answer.lower_bound(top) if answer.state == "unknown" else 0, top, None, stats)


def optimize_s(backend: str, D: Digraph, deadline: Deadline, r: int) -> Extremum:
    n = D.n
    if r == 0 or n < 2:
        return Extremum(n, n, None, {"backend": backend})
    prob, b = rs_program(D, r)
    answer = solve_milp(prob, backend, deadline)
    stats = {"backend": backend, "solver_state": answer.state}
    if answer.state == "infeasible":
        return Extremum(n, n, None, stats)  # no pair without a fully r-reachable set
    pair = _decode(D, b) if answer.has_point else None
    if pair is not None and RSRobust(r=r, s=n).is_counterexample(D, {"S1": pair[0], "S2": pair[1]}):
        S1, S2 = pair
        upper = known(rs_value(D, r, S1, S2))
        return Extremum(answer.lower_bound(upper), upper, {"S1": S1, "S2": S2}, stats)
    return Extremum(answer.lower_bound(n), n, None, stats)
