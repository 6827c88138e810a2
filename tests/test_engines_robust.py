"""The SAT and ILP engines agree with the exhaustive engine on r(D), s*(r) and decisions.

Every engine answer goes through :mod:`robustcheck.api`, which re-checks the
certificate with the trusted definitions; the tests re-check it once more
themselves, by label, so an answer can only pass if its witness is real.
Seeded random digraphs with n <= 10 cover densities from sparse (p = 0.1) to
complete (p = 1.0); see ``random_cases`` in conftest.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from conftest import ROOT, random_cases, random_digraph, recheck_pair, sweep, top
from conftest import batch_graphs as graphs

from robustcheck import definitions as defs
from robustcheck.api import optimize, verify
from robustcheck.engines import Deadline, get_engine
from robustcheck.graph import Digraph
from robustcheck.io import write_graph
from robustcheck.result import Verdict

SAT_AND_ILP = ("sat", "ilp:cbc", "ilp:highs", "ilp")

#: 300 seeded graphs in batches of 25, so each parametrized test stays short; batch 0 is the inner
#: loop's share (conftest.sweep), the others are marked slow.
CASES = list(random_cases(300, 10, seed=3))
BATCHES = 12
BATCH = [CASES[b::BATCHES] for b in range(BATCHES)]
#: CBC solves the same model as HiGHS (engines/ilp/pairs.py) through another backend and another
#: status reader, at 50-100 ms a solve in a subprocess: it gets 75 of the 300 graphs, the model itself
#: is checked on all 300 through HiGHS.
CBC_BATCHES = 3


def check_r(D: Digraph, engine: str) -> None:
    expected = optimize(D, "r", engine="exhaustive")
    got = optimize(D, "r", engine=engine)
    assert (got.lower, got.upper) == (expected.lower, expected.upper), (D.n, D.arcs())
    if got.upper < top(D):
        assert recheck_pair(D, got.witness, got.upper + 1)


def check_s(D: Digraph, engine: str, r: int) -> None:
    expected = optimize(D, "s", engine="exhaustive", r=r)
    got = optimize(D, "s", engine=engine, r=r)
    assert (got.lower, got.upper) == (expected.lower, expected.upper), (r, D.n, D.arcs())
    if got.upper < D.n:
        assert recheck_pair(D, got.witness, r, got.upper + 1)


# -- r(D) on all 300 graphs, for every engine ------------------------------------------

@pytest.mark.parametrize("engine, batch", sweep(range(BATCHES), before=("sat",)) + sweep(range(BATCHES), before=("ilp:highs",))
                         + sweep(range(CBC_BATCHES), fast=0, before=("ilp:cbc",)))
def test_r_matches_exhaustive(engine, batch):
    for D in graphs(BATCH[batch]):
        check_r(D, engine)


# -- s*(r) at every r from 1 to ⌈n/2⌉ + 1 -------------------------------------------------
# SAT on all 300 graphs; the ILP engines pay 50-100 ms per PuLP solve, so they
# get a seeded 50-graph (HiGHS) and 13-graph (CBC) share of the same cases.

S_PLAN = ([pytest.param("sat", 0, 1)] + [pytest.param("sat", batch, 1, marks=pytest.mark.slow) for batch in range(1, BATCHES)]
          + [pytest.param("ilp:highs", batch, 1, marks=pytest.mark.slow) for batch in (0, 1)]
          + [pytest.param("ilp:cbc", 0, 2, marks=pytest.mark.slow)])


@pytest.mark.parametrize("engine, batch, stride", S_PLAN)
def test_s_star_matches_exhaustive_at_every_r(engine, batch, stride):
    for D in graphs(BATCH[batch])[::stride]:
        for r in range(1, min(D.n, top(D) + 1) + 1):
            check_s(D, engine, r)


# -- decisions ---------------------------------------------------------------------------

def check_decisions(D: Digraph, engine: str, levels) -> None:
    for r, s in levels:
        prop, params = ("r-robust", {"r": r}) if s is None else ("rs-robust", {"r": r, "s": s})
        expected = verify(D, prop, engine="exhaustive", **params).verdict
        got = verify(D, prop, engine=engine, **params)
        assert got.verdict is expected, (prop, params, D.n, D.arcs())
        if got.verdict is Verdict.FAILS:
            assert recheck_pair(D, got.certificate, r, s)


@pytest.mark.parametrize("batch", sweep(range(BATCHES)))
def test_sat_decisions_at_every_level(batch):
    """r-robust at every r; (r,s)-robust at every r and, by monotonicity in s,
    at the boundary s*(r), s*(r)+1 (every s on the first batch)."""
    for D in graphs(BATCH[batch]):
        levels = [(r, None) for r in range(min(D.n, top(D) + 1) + 1)]
        for r in range(1, min(D.n, top(D) + 1) + 1):
            s_star = optimize(D, "s", engine="exhaustive", r=r).lower
            every_s = range(1, D.n + 1) if batch == 0 else (s_star - 1, s_star, s_star + 1)
            levels += [(r, s) for s in every_s if 1 <= s <= D.n]
        check_decisions(D, "sat", levels)


@pytest.mark.parametrize("engine", sweep(("ilp:highs", "ilp", "ilp:cbc"), fast=2))
def test_ilp_decisions_around_the_optimum(engine):
    """Each ILP decision at r(D), r(D)+1 and at s*(r), s*(r)+1 (where they exist) on 10 graphs."""
    for D in graphs(CASES[1::30]):
        r = optimize(D, "r", engine="exhaustive").lower
        levels = [(v, None) for v in (r, r + 1) if 1 <= v <= D.n]
        if r >= 1:
            s = optimize(D, "s", engine="exhaustive", r=r).lower
            levels += [(r, v) for v in (s, s + 1) if 1 <= v <= D.n]
        check_decisions(D, engine, levels)


def test_ilp_alias_picks_highs_when_installed():
    pytest.importorskip("highspy")
    D = random_digraph(8, 0.5, 11)
    assert optimize(D, "r", engine="ilp").upper == optimize(D, "r", engine="exhaustive").upper
    prop = _prop(D, 2)
    assert get_engine("ilp").deciders[type(prop)](D, prop, Deadline(None)).stats["backend"] == "highs"


def _prop(D, r):
    from robustcheck.properties import make_property

    return make_property(D, "r-robust", r=r)


# -- the WLOG constraints of the SAT formula ----------------------------------------------

@pytest.mark.parametrize("maximal", (False, True))
@pytest.mark.parametrize("batch", sweep(range(BATCHES)))
def test_symmetry_breaking_and_maximality_keep_every_answer(batch, maximal):
    """With symmetry breaking (always on) and with or without maximality, the
    formula has a model at level t exactly when a counterexample to
    (t+1)-robustness exists, and every model decodes to one."""
    from robustcheck.engines.sat.pairs import PairFormula

    for D in graphs(BATCH[batch]):
        if D.n < 2:
            continue
        r_true = optimize(D, "r", engine="exhaustive").lower
        formula = PairFormula(D, top(D), maximal=maximal)
        try:
            for t in range(top(D) + 1):
                status, pair = formula.solve([formula.level(t)], Deadline(None))
                assert (status == "violation") == (t + 1 > r_true), (t, D.arcs())
                if pair:
                    assert defs.is_robust_counterexample(D, t + 1, *pair)
                    assert min(pair[0] | pair[1]) in pair[0]  # the symmetry break holds in the model
        finally:
            formula.close()


@pytest.mark.parametrize("batch", sweep(range(BATCHES)))
def test_implied_size_bounds_keep_every_rs_level(batch):
    """With the implied cardinality bounds (RSFormula's implied_size), the (r,s) formula has a model
    with |X_S1^r| + |X_S2^r| <= m exactly when m >= s*(r) (exhaustive engine), at every r up to
    the largest in-degree + 1 and every m < n, and every model decodes to a counterexample."""
    from robustcheck.engines.sat.pairs import RSFormula

    grew = 0
    for D in graphs(BATCH[batch]):
        if D.n < 2:
            continue
        for r in range(1, max(len(v) for v in D.in_neighbors) + 2):
            star = optimize(D, "s", engine="exhaustive", r=r).lower
            formula, plain = RSFormula(D, r, implied_size=True), RSFormula(D, r, implied_size=False)
            try:
                grew += formula.solver.nof_clauses() > plain.solver.nof_clauses()
                for m in range(D.n):
                    status, pair = formula.solve(formula.at_most(m), Deadline(None))
                    assert (status == "violation") == (m >= star), (r, m, star, D.arcs())
                    if pair:
                        assert defs.is_rs_counterexample(D, r, m + 1, *pair)
            finally:
                formula.close()
                plain.close()
    assert grew  # the bounds were added somewhere, so the batch tested them


@pytest.mark.parametrize("undirected", (False, True))
def test_circulant_rotation_break_keeps_every_answer(undirected):
    """The SAT formula fixes node 0 in S1 on circulants (valid by rotation symmetry);
    r(D) and s*(r) still match the exhaustive engine on every C_n(1..k), n <= 11."""
    from robustcheck.families import circulant

    for n in range(2, 12):
        for k in range(1, (n - 1) // 2 + 1 if undirected else n):
            D = circulant(n, k, undirected=undirected)
            check_r(D, "sat")
            for r in range(1, min(n, top(D) + 1) + 1):
                check_s(D, "sat", r)


# -- time limits ----------------------------------------------------------------------------

@pytest.mark.parametrize("engine", ("sat", "ilp:cbc", "ilp:highs"))
def test_tiny_time_limit_gives_unknown_or_the_truth(engine):
    """A limit may stop the engine anywhere; what it reports must still be proved."""
    for n, p, seed in [(14, 0.5, 1), (18, 0.6, 2), (20, 0.4, 3)]:
        D = random_digraph(n, p, seed)
        truth = optimize(D, "r", engine="exhaustive").lower
        for limit in (0.0, 0.01):
            got = optimize(D, "r", engine=engine, deadline=Deadline(limit))
            assert got.lower <= truth <= got.upper
            r = min(truth + 1, n)
            result = verify(D, "r-robust", r=r, engine=engine, time_limit=limit)
            assert result.verdict in (Verdict.UNKNOWN, verify(D, "r-robust", r=r, engine="exhaustive").verdict)
            s_truth = optimize(D, "s", engine="exhaustive", r=max(truth, 1)).lower
            got = optimize(D, "s", engine=engine, r=max(truth, 1), deadline=Deadline(limit))
            assert got.lower <= s_truth <= got.upper


# -- ILP details -------------------------------------------------------------------------------

def test_laplacian_rows_count_outside_in_neighbours_for_members_only():
    """(L b)_i = |V_i \\ S| for i in S and -|V_i ∩ S| <= 0 otherwise (Usevitch & Panagou 2020,
    the identity behind their r(D) program), on seeded graphs and sets."""
    import random

    import pulp

    from robustcheck.engines.ilp.pairs import _indicators, _laplacian_row

    rng = random.Random(5)
    for n, p, seed in list(random_cases(40, 10, seed=8)):
        D = random_digraph(n, p, seed)
        b = _indicators(pulp.LpProblem("rows"), D, "b")
        S = {i for i in range(n) if rng.random() < 0.5}
        for i in range(n):
            b[1][i].varValue = 1 if i in S else 0
        for i in range(n):
            value = _laplacian_row(D, b[1], i).value()
            expected = len(D.in_neighbors[i] - S) if i in S else -len(D.in_neighbors[i] & S)
            assert value == expected


def test_a_huge_solver_bound_is_no_bound(tmp_path):
    """CBC prints 'Lower bound: 1.79769e+308' when a time limit stops it before the root LP; that is
    no bound at all, and reading it as one once made ilp:cbc claim r(D) = ceil(n/2) after 0.01 s."""
    from robustcheck.engines.solvers import MilpAnswer, _cbc_lower_bound

    log = tmp_path / "cbc.log"
    log.write_text("Result - Stopped on time limit\n\nLower bound:                    1.79769e+308\n")
    assert _cbc_lower_bound(str(log)) is None
    log.write_text("Lower bound:                    3.2\n")
    assert _cbc_lower_bound(str(log)) == 3.2
    assert MilpAnswer("unknown", 1.79769e308).lower_bound(10) == 0
    assert MilpAnswer("feasible", 3.2).lower_bound(10) == 4
    assert MilpAnswer("feasible", 3.0000001).lower_bound(10) == 3


class _StoppedSolve:
    """A PuLP problem whose solver stopped on a limit: status Optimal, solution only feasible."""

    def __init__(self, status, sol_status):
        self.status, self.sol_status = status, sol_status

    def solve(self, solver):
        return self.status


@pytest.mark.parametrize("backend", ("highs", "cbc"))
def test_pulp_optimal_status_with_feasible_solution_is_not_a_proof(backend):
    import pulp

    from robustcheck.engines.solvers import solve_milp

    answer = solve_milp(_StoppedSolve(pulp.LpStatusOptimal, pulp.LpSolutionIntegerFeasible), backend,
                        Deadline(5))
    assert answer.state == "feasible"
    answer = solve_milp(_StoppedSolve(pulp.LpStatusNotSolved, pulp.LpSolutionNoSolutionFound), backend,
                        Deadline(5))
    assert answer.state == "unknown"


@pytest.mark.parametrize("command", ("verify", "measure"))
def test_highs_json_output_is_one_object(tmp_path, command):
    """HiGHS prints from C code; run the CLI in a subprocess so such output would be caught."""
    pytest.importorskip("highspy")
    path = tmp_path / "g.graphml"
    write_graph(random_digraph(9, 0.6, 4), path)
    extra = ["--property", "r-robust", "-r", "2"] if command == "verify" else []
    done = subprocess.run([sys.executable, "-m", "robustcheck", command, str(path), *extra,
                           "--engine", "ilp:highs", "--json"], cwd=ROOT, capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    json.loads(done.stdout)  # exactly one JSON object, nothing else on stdout


@pytest.mark.parametrize("solver_name", sweep(("cadical195", "glucose4")))
def test_solver_limits_interrupt_or_budget_never_guess(solver_name):
    """CaDiCaL runs in conflict budgets, Glucose is interrupted by a timer; under a
    tiny limit either gives up (None) or returns the true answer."""
    from robustcheck.engines.sat.pairs import PairFormula
    from robustcheck.families import circulant

    D = circulant(24, 12)
    r_true = optimize(D, "r", engine="exhaustive").lower
    for t in (r_true - 1, r_true):
        for limit in (0.0, 0.005, None):
            formula = PairFormula(D, top(D), solver_name=solver_name)
            try:
                status, pair = formula.solve([formula.level(t)], Deadline(limit))
            finally:
                formula.close()
            truth = "violation" if t + 1 > r_true else "none"
            allowed = {truth} if limit is None else {truth, "limit"}
            assert status in allowed
            if limit == 0.0:
                assert status == "limit"  # no time at all: the solver must not run
            if pair:
                assert defs.is_robust_counterexample(D, t + 1, *pair)
