"""Questions with a linear-time answer never reach a solver (issue 18, item 11).

:mod:`robustcheck.engines.linear` answers 1-robustness (a rooted
out-branching, docs/definitions.md, *One-robustness and out-branchings*),
r > ⌈n/2⌉ (*Extremal values*, 1) and an in-degree below r (*Degree bounds*);
its answers agree with brute force (the definitions) on many small graphs,
its counterexamples pass the trusted checkers, and through the portfolio a
graph of 10^5 isolated nodes is decided with every solver disabled.
"""

from __future__ import annotations

import pytest
from conftest import random_cases, random_digraph

from robustcheck import definitions as defs
from robustcheck.api import verify
from robustcheck.engines import linear, portfolio
from robustcheck.graph import Digraph
from robustcheck.result import Verdict


@pytest.mark.parametrize("n, p, seed", list(random_cases(80, 9, seed=7, n_min=2)))
def test_answers_agree_with_brute_force(n, p, seed):
    D = random_digraph(n, p, seed)
    for r in range(1, (n + 1) // 2 + 2):
        for s in (1, 2, n):
            answer = linear.decide_pairs(D, r, s)
            if answer is None:
                continue
            truth = verify(D, "rs-robust", r=r, s=s, engine="exhaustive").verdict
            if answer.status == "none":
                assert truth is Verdict.HOLDS, (r, s)
            else:
                assert truth is Verdict.FAILS, (r, s)
                S1, S2 = answer.witness["S1"], answer.witness["S2"]
                assert defs.is_rs_counterexample(D, r, s, S1, S2)


def test_one_robustness_is_always_answered_and_the_cases_show_both_verdicts():
    verdicts = set()
    for n, p, seed in random_cases(60, 9, seed=3, n_min=2):
        D = random_digraph(n, p, seed)
        answer = linear.decide_pairs(D, 1)
        assert answer is not None
        verdicts.add(answer.status)
    assert verdicts == {"none", "violation"}
    # the path 1 -> 2 is 1-robust though node 1 has in-degree 0 (docs/definitions.md, *In-degree zero*)
    assert linear.decide_pairs(Digraph.from_edges([1, 2], [(1, 2)]), 1).status == "none"
    # 1 -> 2 beside the 2-cycle 3 <-> 4: one node of in-degree 0, still not 1-robust
    D = Digraph.from_edges([1, 2, 3, 4], [(1, 2), (3, 4), (4, 3)])
    answer = linear.decide_pairs(D, 1)
    assert answer.status == "violation" and defs.is_robust_counterexample(D, 1, answer.witness["S1"],
                                                                          answer.witness["S2"])


def test_a_huge_graph_is_decided_without_any_solver(monkeypatch):
    """10^5 isolated nodes: the portfolio answers r = 1, 2 and n before building any model."""
    def no_solver(*args, **kwargs):
        raise AssertionError("a solver was reached")

    from robustcheck.engines import pb
    from robustcheck.engines.sat import pairs as sat_pairs

    monkeypatch.setattr(pb, "PairModel", no_solver)
    monkeypatch.setattr(sat_pairs, "RSFormula", no_solver)
    monkeypatch.setattr(sat_pairs, "decide_r_robust", no_solver)
    monkeypatch.setattr(portfolio, "race", no_solver)
    D = Digraph.from_index_arcs(range(100_000), [], [])
    for r in (1, 2, D.n):
        result = verify(D, "r-robust", r=r, time_limit=60)
        assert result.verdict is Verdict.FAILS and result.engine == "portfolio(linear)"
    cycle = Digraph.from_index_arcs(range(50_000), list(range(50_000)), [(i + 1) % 50_000 for i in range(50_000)])
    assert verify(cycle, "r-robust", r=1, time_limit=60).verdict is Verdict.HOLDS
