"""The exhaustive engine agrees with a naive brute force over all 3^n pairs.

The brute force here quantifies over every ordered pair of nonempty disjoint
sets and evaluates the definitions (robustcheck.definitions) directly; the
engine uses a numpy subset-minimum transform over bitmasks. They share no
search code.
"""

from __future__ import annotations

import pytest
from conftest import INSTANCES, random_cases, random_digraph, sweep

from robustcheck import definitions as defs
from robustcheck.api import optimize, verify
from robustcheck.engines.base import Deadline
from robustcheck.properties import all_pairs as _pairs


def pairs(n: int):
    """Every ordered pair (S1, S2) of nonempty disjoint subsets of range(n)."""
    return ((w["S1"], w["S2"]) for w in _pairs(n))
from robustcheck.errors import EngineUnavailable
from robustcheck.graph import Digraph
from robustcheck.result import Verdict


def brute_force_profile(D: Digraph) -> tuple[int, dict[int, int]]:
    """(r(D), {r: s*(r)}) for r = 0 .. ⌈n/2⌉+1, straight from the definitions.

    r(D): the largest r in 0..⌈n/2⌉ with no pair that is a counterexample.
    s*(r): the largest s in 1..n with no (r,s) counterexample, 0 when D is not
    r-robust. A pair with neither set fully r-reachable refutes (r,s) exactly
    for s > |X_S1^r| + |X_S2^r|, so s*(r) is the minimum of that sum (capped at n).
    """
    n = D.n
    top = (n + 1) // 2 + 1
    all_pairs = list(pairs(n))
    s_star = {}
    for r in range(top + 1):
        best = n
        for S1, S2 in all_pairs:
            X1, X2 = defs.reachable_members(D, S1, r), defs.reachable_members(D, S2, r)
            if len(X1) < len(S1) and len(X2) < len(S2):
                best = min(best, len(X1) + len(X2))
        s_star[r] = best
    robust = [r for r in range(min(top, (n + 1) // 2) + 1)
              if not any(defs.is_robust_counterexample(D, r, S1, S2) for S1, S2 in all_pairs)]
    r_D = 1 if n == 1 else max(robust)
    return r_D, s_star


CASES = list(random_cases(320, n_max=8, seed=20261213))


@pytest.mark.parametrize("batch", sweep(range(8)))
def test_exhaustive_matches_brute_force(batch):
    """r(D) and s*(r) at every r agree on 320 seeded digraphs, n <= 8, sparse to complete."""
    for n, p, seed in CASES[batch::8]:
        D = random_digraph(n, p, seed)
        r_D, s_star = brute_force_profile(D)
        r_bound = optimize(D, "r", engine="exhaustive")
        assert r_bound.exact and r_bound.value == r_D, (n, p, seed)
        for r, expected in s_star.items():
            if r > n:
                continue
            s_bound = optimize(D, "s", engine="exhaustive", r=r)
            assert s_bound.exact and s_bound.value == expected, (n, p, seed, r)


@pytest.mark.parametrize("batch", sweep(range(4)))
def test_decisions_match_naive_engine(batch):
    """verify() with exhaustive and naive engines gives the same verdict at every (r, s)."""
    for n, p, seed in CASES[batch::32]:
        D = random_digraph(n, p, seed)
        for r in range(min(n, (n + 1) // 2 + 1) + 1):
            a = verify(D, "r-robust", r=r, engine="exhaustive")
            b = verify(D, "r-robust", r=r, engine="naive")
            assert a.verdict == b.verdict, (n, p, seed, r)
            for s in range(1, n + 1):
                a = verify(D, "rs-robust", r=r, s=s, engine="exhaustive")
                b = verify(D, "rs-robust", r=r, s=s, engine="naive")
                assert a.verdict == b.verdict, (n, p, seed, r, s)


@pytest.mark.parametrize("n, p, seed", CASES[:40])
def test_counterexamples_recheck(n, p, seed):
    """Every counterexample the engine reports is one, by the definitions."""
    D = random_digraph(n, p, seed)
    for r in range(1, (n + 1) // 2 + 2):
        if r > n:
            break
        res = verify(D, "r-robust", r=r, engine="exhaustive")
        if res.verdict is Verdict.FAILS:
            S1, S2 = D.indices(res.certificate["S1"]), D.indices(res.certificate["S2"])
            assert defs.is_robust_counterexample(D, r, S1, S2)
        bound = optimize(D, "s", engine="exhaustive", r=r)
        if bound.witness is not None:
            S1, S2 = D.indices(bound.witness["S1"]), D.indices(bound.witness["S2"])
            assert defs.is_rs_counterexample(D, r, bound.upper + 1, S1, S2)


def test_r_witness_is_one_level_up():
    """The witness of r(D) refutes (r(D)+1)-robustness (docs/definitions.md, robustness r(D))."""
    D = random_digraph(8, 0.6, 7)
    bound = optimize(D, "r", engine="exhaustive")
    assert bound.witness_params == {"r": bound.value + 1}
    S1, S2 = D.indices(bound.witness["S1"]), D.indices(bound.witness["S2"])
    assert defs.is_robust_counterexample(D, bound.value + 1, S1, S2)
    assert not defs.is_robust_counterexample(D, bound.value, S1, S2)


def test_single_node_is_vacuous():
    """n = 1: no pair exists, every property holds, r(D) = 1 (docs/definitions.md)."""
    D = Digraph.from_edges([0], [])
    assert optimize(D, "r", engine="exhaustive").value == 1
    assert verify(D, "r-robust", r=1, engine="exhaustive").verdict is Verdict.HOLDS
    assert verify(D, "rs-robust", r=1, s=1, engine="exhaustive").verdict is Verdict.HOLDS


def test_refuses_above_limit():
    """Above its size limit the engine refuses with a pointer to SAT instead of running for hours."""
    from robustcheck.engines.exhaustive import MAX_NODES

    D = random_digraph(MAX_NODES + 1, 0.5, 1)
    with pytest.raises(EngineUnavailable, match="sat"):
        verify(D, "r-robust", r=2, engine="exhaustive")


def test_expired_deadline_gives_unknown(monkeypatch):
    """A limit gives unknown, never a guess."""
    from robustcheck import api
    from robustcheck.api import core

    class Expired(Deadline):
        def expired(self) -> bool:
            return True

    monkeypatch.setattr(core, "Deadline", Expired)
    D = random_digraph(10, 0.5, 3)
    res = api.verify(D, "r-robust", r=2, engine="exhaustive", time_limit=1)
    assert res.verdict is Verdict.UNKNOWN and res.certificate is None


def test_result_has_no_truth_value():
    """A Result cannot be mistaken for a verdict (STYLE.md)."""
    D = random_digraph(4, 1.0, 0)
    res = verify(D, "r-robust", r=1)
    with pytest.raises(TypeError):
        bool(res)


def test_pairs_enumerates_every_disjoint_pair():
    """The brute force itself visits 3^n - 2^(n+1) + 1 pairs, each once."""
    for n in range(1, 6):
        listed = list(pairs(n))
        assert len(listed) == len(set(listed)) == 3**n - 2 ** (n + 1) + 1
        assert all(S1 and S2 and not S1 & S2 for S1, S2 in listed)


def test_measure_exit_status_reports_bounds_only(cli, monkeypatch):
    """measure exits 3 (like verify's unknown) when a limit leaves bounds only."""
    from robustcheck.api import measurement

    class Expired(Deadline):
        def expired(self) -> bool:
            return True

    monkeypatch.setattr(measurement, "Deadline", Expired)
    res = cli("measure", INSTANCES / "paper" / "fig1_n20_k15.graphml", "--time-limit", "5", "--json")
    assert res.code == 3
    data = res.json()
    assert data["r"]["exact"] is False and data["r"]["lower"] <= 8 <= data["r"]["upper"]
