"""The pb engine (Exact) agrees with the exhaustive engine, with every WLOG option.

r(D), s*(r) and the decisions on seeded random digraphs (n <= 10, sparse to
complete), and on circulants in their own and in shuffled node orders, where
the rotation and reflection constraints apply (docs/definitions.md,
*Symmetry constraints*). Every answer goes through :mod:`robustcheck.api`,
which re-checks the certificate; the tests re-check it again by label.
Skipped when the optional ``exact`` package is not installed.
"""

from __future__ import annotations

import itertools
import signal
import subprocess
import sys

import pytest
from conftest import ROOT, random_cases, random_digraph, shuffled, top
from conftest import batch_graphs as graphs
from conftest import recheck_pair as recheck

pytest.importorskip("exact")

from robustcheck import definitions as defs
from robustcheck.api import optimize, verify
from robustcheck.engines import Deadline, pb, pb_model
from robustcheck.families import circulant, random_k_in
from robustcheck.result import Verdict

CASES = list(random_cases(240, 10, seed=21))
BATCHES = 4
BATCH = [CASES[b::BATCHES] for b in range(BATCHES)]


# -- through the front end, default options --------------------------------------------------------

@pytest.mark.parametrize("batch", range(BATCHES))
def test_r_and_s_star_match_exhaustive(batch):
    for D in graphs(BATCH[batch]):
        want = optimize(D, "r", engine="exhaustive")
        got = optimize(D, "r", engine="pb")
        assert (got.lower, got.upper) == (want.lower, want.upper), (D.n, D.arcs())
        if got.upper < top(D):
            assert recheck(D, got.witness, got.upper + 1)
        for r in range(1, min(D.n, top(D) + 1) + 1):
            want = optimize(D, "s", engine="exhaustive", r=r)
            got = optimize(D, "s", engine="pb", r=r)
            assert (got.lower, got.upper) == (want.lower, want.upper), (r, D.n, D.arcs())
            if got.upper < D.n:
                assert recheck(D, got.witness, r, got.upper + 1)


@pytest.mark.parametrize("batch", range(BATCHES))
def test_decisions_match_exhaustive(batch):
    """r-robust at every r, (r,s)-robust at every r and at s*(r), s*(r) + 1 (every s on batch 0)."""
    for D in graphs(BATCH[batch])[::2]:
        levels = [(r, None) for r in range(min(D.n, top(D) + 1) + 1)]
        for r in range(1, min(D.n, top(D) + 1) + 1):
            s_star = optimize(D, "s", engine="exhaustive", r=r).lower
            every = range(1, D.n + 1) if batch == 0 else (s_star, s_star + 1)
            levels += [(r, s) for s in every if 1 <= s <= D.n]
        for r, s in levels:
            prop, params = ("r-robust", {"r": r}) if s is None else ("rs-robust", {"r": r, "s": s})
            want = verify(D, prop, engine="exhaustive", **params).verdict
            got = verify(D, prop, engine="pb", **params)
            assert got.verdict is want, (prop, params, D.n, D.arcs())
            if got.verdict is Verdict.FAILS:
                assert recheck(D, got.certificate, r, s)


# -- every WLOG option, on the models directly ------------------------------------------------------

SMALL = [random_digraph(n, p, seed) for n, p, seed in [(6, .5, 1), (8, .4, 2), (9, .6, 3), (10, .5, 4), (9, .3, 5)]]
SMALL += [random_k_in(9, 3, 6, first=0)]
CIRCULANTS = [circulant(9, 3), circulant(10, 4), circulant(11, 3, undirected=True), circulant(12, 2, undirected=True),
              circulant(8, 5), circulant(7, 6)]
CIRCULANTS += [shuffled(circulant(10, 3), 1), shuffled(circulant(11, 2, undirected=True), 2),
               shuffled(circulant(9, 4, undirected=True), 3)]
WLOG_GRAPHS = SMALL + CIRCULANTS

OPTIONS = [pb.Options(sym=sym, rotation=rotation, reflection=reflection, maximality=maximality, order=order)
           for sym, rotation, reflection, maximality, order in itertools.product(
               ("first", "size", None), (True, False), (True, False), (True, False), ("deg-desc", "natural"))
           if rotation or not reflection]
OPTIONS += [pb.Options(lex="all"), pb.Options(lex="none"), pb.Options(lex="all", reflection=False, sym=None),
            pb.Options(lex="all", maximality=True),
            pb.Options(order="deg-asc"), pb.Options(solver_options=()), pb.Options(cubes=True),
            pb.Options(cubes=True, maximality=True), pb.Options(implied_size=True),
            pb.Options(implied_size=True, sym="size", maximality=True, order="natural")]


def _expected_r(D):
    return optimize(D, "r", engine="exhaustive").lower


#: Every option runs in the whole suite; the inner loop takes every seventh, which still has each
#: symmetry break, with and without rotation, maximality and each node order.
@pytest.mark.parametrize("option", [pytest.param(i, marks=() if i % 7 == 0 else pytest.mark.slow, id=str(OPTIONS[i])[8:-1])
                                    for i in range(len(OPTIONS))])
def test_every_wlog_option_keeps_r_and_s(option):
    opts = OPTIONS[option]
    for D in WLOG_GRAPHS:
        want = _expected_r(D)
        got = pb.robustness(D, Deadline(None), opts=opts)
        assert (got.lower, got.upper) == (want, want), (opts, D.arcs())
        assert defs.is_robust_counterexample(D, want + 1, got.witness["S1"], got.witness["S2"])
        for r in range(1, min(D.n, top(D) + 1) + 1):
            found = optimize(D, "s", engine="exhaustive", r=r)
            got = pb.s_star(D, Deadline(None), r, opts=opts)
            assert got.lower == got.upper == found.lower, (r, opts, D.arcs())
            if got.witness:
                assert defs.is_rs_counterexample(D, r, got.upper + 1, got.witness["S1"], got.witness["S2"])


def test_models_use_the_wlog_they_say():
    """The rotation break is used on circulants in any node order, reflection only on undirected ones; the
    lex-leader constraints (robustcheck/engines/symmetry.py) by default on the (r,s) models only, and never
    with the |S1| <= |S2| break."""
    assert pb.PairModel(circulant(10, 3), 1).wlog == ["first", "rotation"]
    assert pb.RSModel(circulant(10, 3), 2).wlog == ["first", "rotation", "lex-leader"]
    all_lex = pb.Options(lex="all")
    assert pb.PairModel(shuffled(circulant(11, 2, undirected=True), 2), 1, all_lex).wlog == [
        "first", "rotation", "reflection", "lex-leader"]
    assert pb.RSModel(circulant(10, 3), 2, pb.Options(lex="none")).wlog == ["first", "rotation"]
    assert pb.PairModel(circulant(10, 3), 1, pb.Options(sym="size", lex="all")).wlog == ["size", "rotation"]
    with pytest.raises(ValueError, match="lex-leader"):
        pb.Options(lex="yes")
    assert pb.PairModel(random_digraph(9, 0.5, 1), 1).wlog == ["first"]
    assert pb.PairModel(circulant(10, 3), 1, pb.Options(rotation=False, sym="size")).wlog == ["size"]
    model = pb.PairModel(random_digraph(12, 0.4, 2), 2)
    degrees = [len(model.D.in_neighbors[k]) for k in range(12)]
    assert degrees == sorted(degrees, reverse=True)  # relabelled by decreasing in-degree


def test_lower_bound_from_the_caller_is_used_not_reproved():
    """s_star(lower=1) stops at the first pair of value 1 (s*(r) >= 1 when D is r-robust)."""
    for D in SMALL:
        r = _expected_r(D)
        if r == 0:
            continue
        want = optimize(D, "s", engine="exhaustive", r=r).lower
        got = pb.s_star(D, Deadline(None), r, lower=1)
        assert got.lower == got.upper == want


# -- limits -----------------------------------------------------------------------------------------

def test_tiny_time_limits_give_unknown_or_the_truth():
    for n, p, seed in [(14, 0.5, 1), (18, 0.6, 2), (20, 0.4, 3)]:
        D = random_digraph(n, p, seed)
        truth = optimize(D, "r", engine="exhaustive").lower
        for limit in (0.0, 0.01):
            got = optimize(D, "r", engine="pb", deadline=Deadline(limit))
            assert got.lower <= truth <= got.upper
            result = verify(D, "r-robust", r=truth + 1, engine="pb", time_limit=limit)
            assert result.verdict in (Verdict.UNKNOWN, Verdict.FAILS)
            s_truth = optimize(D, "s", engine="exhaustive", r=max(truth, 1)).lower
            got = optimize(D, "s", engine="pb", r=max(truth, 1), deadline=Deadline(limit))
            assert got.lower <= s_truth <= got.upper
    assert verify(random_digraph(20, 0.5, 3), "r-robust", r=3, engine="pb", time_limit=0).verdict is Verdict.UNKNOWN


def test_solve_pb_gives_up_without_time_and_answers_without_limit():
    from robustcheck.engines.solvers import pb_solver, solve_pb

    solver = pb_solver()
    solver.addVariable("a")
    solver.addConstraint([(1, "a")], True, 1, False, 0)
    assert solve_pb(solver, Deadline(0.0)) is None
    assert solve_pb(solver, Deadline(None)) is True
    assert solve_pb(solver, Deadline(None), [("a", 0)]) is False  # none under the assumption
    assert solve_pb(solver, Deadline(None)) is True  # the assumption is gone: still usable


def test_exact_leaves_pythons_signal_handlers_in_place():
    """Exact's constructor installs C handlers for SIGINT and SIGTERM; pb_solver puts Python's back,
    so Ctrl-C still raises KeyboardInterrupt and SIGTERM still ends the process (checked in a fresh
    interpreter, whose handlers are Python's defaults)."""
    script = (
        "import signal, sys\n"
        "from robustcheck.engines.solvers import pb_solver\n"
        "before = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}\n"
        "pb_solver()\n"
        "assert {s: signal.getsignal(s) for s in before} == before\n"
        "try:\n"
        "    signal.raise_signal(signal.SIGINT)\n"
        "except KeyboardInterrupt:\n"
        "    print('KeyboardInterrupt', flush=True)\n"
        "signal.raise_signal(signal.SIGTERM)\n"
        "print('survived SIGTERM', flush=True)\n"
    )
    done = subprocess.run([sys.executable, "-c", script], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert done.stdout.split() == ["KeyboardInterrupt"], done.stdout + done.stderr
    assert done.returncode == -signal.SIGTERM


def test_the_linear_first_symmetry_break_gives_the_same_answers(monkeypatch):
    """Issue 18, item 11: above FIRST_DIRECT_MAX_NODES the 'first' symmetry break goes through prefix
    variables (linear in n, not n^2/2 terms); forced on small graphs, every verdict and value agrees with
    the exhaustive engine and every counterexample re-checks."""
    from robustcheck.api import optimize, verify
    from robustcheck.engines import pb

    monkeypatch.setattr(pb_model, "FIRST_DIRECT_MAX_NODES", 0)
    for n, p, seed in random_cases(30, 9, seed=23, n_min=2):
        D = random_digraph(n, p, seed)
        want = optimize(D, "r", engine="exhaustive")
        got = optimize(D, "r", engine="pb")
        assert (got.lower, got.upper) == (want.lower, want.upper)
        if got.witness:
            assert recheck(D, got.witness, got.upper + 1)
        for r in (max(1, want.lower), want.lower + 1):
            for s in (1, 2):
                assert verify(D, "rs-robust", r=r, s=s, engine="pb").verdict is \
                    verify(D, "rs-robust", r=r, s=s, engine="exhaustive").verdict
    terms = {"n": 0}
    for name in ("at_least", "at_most"):
        real = getattr(pb_model._Model, name)
        monkeypatch.setattr(pb_model._Model, name, lambda self, t, b, real=real: (terms.__setitem__("n", terms["n"] + len(t)),
                                                                              real(self, t, b))[1])
    D = random_digraph(300, 0.02, 1)
    model = pb.PairModel(D, 1)
    linear_terms = terms["n"]
    assert "first" in model.wlog and linear_terms <= 12 * D.n + 4 * D.arc_count  # linear in the graph's size
    monkeypatch.setattr(pb_model, "FIRST_DIRECT_MAX_NODES", 10**6)
    terms["n"] = 0
    pb.PairModel(D, 1)
    assert terms["n"] > D.n * (D.n - 1) // 2 > linear_terms  # the direct break alone has n(n-1)/2 terms


def test_a_large_sparse_graph_builds_a_linear_model():
    """10^4 nodes of an undirected cycle at r = 2: the pb model has O(n) constraints and answers."""
    from robustcheck.api import verify
    from robustcheck.graph import Digraph

    n = 10_000
    cycle = Digraph.from_index_arcs(range(n), list(range(n)) + [(i + 1) % n for i in range(n)],
                                    [(i + 1) % n for i in range(n)] + list(range(n)))
    result = verify(cycle, "r-robust", r=2, engine="pb", time_limit=60)
    assert result.verdict.name == "FAILS" and result.stats["constraints"] < 10 * n
