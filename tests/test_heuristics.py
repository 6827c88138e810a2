"""Heuristic pair searches (robustcheck/engines/heuristics.py), and the pair values and certificate
shrinking they use (robustcheck/pairs.py).

Every pair a heuristic returns is checked against the definitions
(robustcheck/definitions.py); values are compared with a brute force over all
pairs (docs/definitions.md, *Reachability and robustness*).
"""

from __future__ import annotations

import pytest
from conftest import random_cases, random_digraph, sweep

from robustcheck import definitions as defs
from robustcheck import pairs as P
from robustcheck.api import decide, optimize
from robustcheck.engines import heuristics as H
from robustcheck.graph import Digraph
from robustcheck.properties import RRobust, RSRobust, all_pairs


def reach(D: Digraph, S) -> int:
    return max(defs.outside_in_degree(D, i, S) for i in S)


def test_pair_values_follow_the_definitions():
    """r_value, rs_value and f_value against a direct reading of the definitions, on every pair of small graphs."""
    for n, p, seed in random_cases(12, 5, seed=3, n_min=2):
        D = random_digraph(n, p, seed)
        for w in all_pairs(n):
            S1, S2 = w["S1"], w["S2"]
            v = P.r_value(D, S1, S2)
            assert v == max(reach(D, S1), reach(D, S2))
            assert defs.is_robust_counterexample(D, v + 1, S1, S2) and not defs.is_robust_counterexample(D, v, S1, S2)
            for r in range(n + 2):
                x = P.rs_value(D, r, S1, S2)
                if x is None:
                    assert not any(defs.is_rs_counterexample(D, r, s, S1, S2) for s in range(1, n + 2))
                else:
                    # refutes (r, x+1) and not (r, x): x is this pair's own bound on s*(r)
                    assert defs.is_rs_counterexample(D, r, x + 1, S1, S2)
                    assert x == 0 or not defs.is_rs_counterexample(D, r, x, S1, S2)
            f = P.f_value(D, S1, S2)
            refuted = [F for F in range(n) if defs.is_rs_counterexample(D, F + 1, F + 1, S1, S2)]
            assert f == (refuted[0] if refuted else None)
            # docs/definitions.md, *Anytime measurement*, 2: refuting (F+1, F+1) is upward closed.
            assert refuted == list(range(refuted[0], n)) if refuted else True


def test_robust_core_refutes_r_plus_s_minus_one():
    """docs/definitions.md, *(r,s) versus r*, 2: from a counterexample to (r, s), S_k ∖ X^r refutes (r+s-1)."""
    checked = 0
    for n, p, seed in random_cases(10, 5, seed=8, n_min=2):
        D = random_digraph(n, p, seed)
        for w in all_pairs(n):
            for r in range(1, n + 1):
                for s in range(1, n + 1):
                    if defs.is_rs_counterexample(D, r, s, w["S1"], w["S2"]):
                        core = P.robust_core(D, r, w["S1"], w["S2"])
                        assert core is not None
                        assert core[0].issubset(w["S1"]) and core[1].issubset(w["S2"])
                        assert defs.is_robust_counterexample(D, r + s - 1, *core)
                        checked += 1
    assert checked > 100


def test_min_reach_subset_is_exact():
    """The max-greedy peel gives min over nonempty C ⊆ A of reach(C) (docs/definitions.md,
    *Exact optimisation by greedy peeling*), checked against every subset."""
    from itertools import combinations

    for n, p, seed in random_cases(15, 8, seed=4, n_min=1):
        D = random_digraph(n, p, seed)
        A = [i for i in range(n) if (i * 7 + seed) % 3]
        found = H.min_reach_subset(D, A)
        if not A:
            assert found is None
            continue
        g, C = found
        assert C and C.issubset(A) and reach(D, C) == g
        assert g == min(reach(D, frozenset(c)) for k in range(1, len(A) + 1) for c in combinations(A, k))


@pytest.mark.parametrize("case", sweep(list(random_cases(14, 9, seed=21, n_min=2)), fast=4))
def test_r_pairs_are_pairs_and_never_below_r(case):
    """Every heuristic pair is a pair; its value is an upper bound on r(D), so never below it."""
    n, p, seed = case
    D = random_digraph(n, p, seed)
    r = optimize(D, "r", engine="exhaustive").value
    pairs = H.r_pairs(D, seed=seed)
    assert pairs
    values = [P.r_value(D, *pair) for pair in pairs]
    assert all(v is not None and v >= r for v in values)
    for S1, S2 in pairs:
        assert defs.is_robust_counterexample(D, P.r_value(D, S1, S2) + 1, S1, S2)
    assert H.r_pairs(D, seed=seed) == pairs  # deterministic for a seed


@pytest.mark.slow
def test_r_pairs_find_the_value_of_small_graphs():
    """On most small graphs the tabu search already finds r(D) (a quality check, with slack)."""
    hits = total = 0
    for n, p, seed in random_cases(20, 12, seed=2, n_min=6):
        D = random_digraph(n, p, seed)
        r = optimize(D, "r", engine="exhaustive").value
        best = min(P.r_value(D, *pair) for pair in H.r_pairs(D))
        hits += best == r
        total += 1
    assert hits >= 0.8 * total


def test_rs_pairs_are_in_p_r_and_never_below_s_star():
    for n, p, seed in random_cases(12, 9, seed=6, n_min=3):
        D = random_digraph(n, p, seed)
        r = optimize(D, "r", engine="exhaustive").value
        if r == 0:
            continue
        s = optimize(D, "s", engine="exhaustive", r=r).value
        starts = H.r_pairs(D)
        for S1, S2 in H.rs_pairs(D, r, starts):
            x = P.rs_value(D, r, S1, S2)
            assert x is not None and x >= s
            assert defs.is_rs_counterexample(D, r, x + 1, S1, S2)


@pytest.mark.parametrize("case", sweep(list(random_cases(16, 9, seed=13, n_min=2)), fast=4))
def test_shrunk_pairs_recheck_and_are_no_larger(case):
    """shrink_pair keeps a counterexample at the same level, inside the original sets, never larger."""
    n, p, seed = case
    D = random_digraph(n, p, seed)
    everyone = frozenset(range(n))
    for w in list(all_pairs(n))[:: max(1, 3**n // 300)]:
        for prop in (RRobust(r=P.r_value(D, w["S1"], w["S2"]) + 1),
                     *(RSRobust(r=r, s=s) for r in (1, 2, 3) for s in (1, 2, 4))):
            if not prop.is_counterexample(D, w):
                assert P.shrink_pair(D, prop, w["S1"], w["S2"]) == (w["S1"], w["S2"])
                continue
            S1, S2 = P.shrink_pair(D, prop, w["S1"], w["S2"])
            assert prop.is_counterexample(D, {"S1": S1, "S2": S2})
            assert S1.issubset(w["S1"]) and S2.issubset(w["S2"]) and (S1 | S2).issubset(everyone)
            assert len(S1) + len(S2) <= len(w["S1"]) + len(w["S2"])


def test_shrinking_finds_the_small_closed_group():
    """The issue's example: a 2-robustness counterexample {v} against everything else shrinks to a small
    closed group. K_4 on 0..3 with no arc into it, K_10 on 4..13 fed by all of 0..3, and node 14 fed by 4 only."""
    arcs = [(a, b) for a in range(4) for b in range(4) if a != b]
    arcs += [(a, b) for a in range(4, 14) for b in range(4, 14) if a != b]
    arcs += [(a, b) for a in range(4) for b in range(4, 14)]
    arcs += [(4, 14)]
    D = Digraph.from_edges(range(15), arcs)
    S1, S2 = frozenset({14}), frozenset(range(14))
    prop = RRobust(r=2)
    assert prop.is_counterexample(D, {"S1": S1, "S2": S2})
    T1, T2 = P.shrink_pair(D, prop, S1, S2)
    assert T1 == S1 and T2.issubset(range(4)) and len(T2) == 3  # the least: 3 nodes of the K_4
    assert prop.is_counterexample(D, {"S1": T1, "S2": T2})


def test_api_certificates_are_shrunk_and_verdicts_unchanged():
    """decide and optimize return shrunk pairs (never larger, re-checked); shrink=False keeps the engine's pair;
    the verdict is the same either way."""
    smaller = 0
    for n, p, seed in random_cases(16, 10, seed=17, n_min=3):
        D = random_digraph(n, p, seed)
        for r in (1, 2, 3):
            for prop in (RRobust(r=r), RSRobust(r=r, s=2)):
                shrunk = decide(D, prop, engine="exhaustive")
                raw = decide(D, prop, engine="exhaustive", shrink=False)
                assert shrunk.verdict == raw.verdict
                if shrunk.fails:
                    w = {k: D.indices(v) for k, v in shrunk.certificate.items()}
                    assert prop.is_counterexample(D, w)
                    size = sum(len(v) for v in shrunk.certificate.values())
                    raw_size = sum(len(v) for v in raw.certificate.values())
                    assert size <= raw_size
                    smaller += size < raw_size
        bound = optimize(D, "r", engine="sat")
        if bound.witness is not None:
            w = {k: D.indices(v) for k, v in bound.witness.items()}
            assert RRobust(r=bound.upper + 1).is_counterexample(D, w)
    assert smaller > 0  # shrinking does something on these graphs


# -- rs_witness: one counterexample to (r, s)-robustness by a min-conflicts search -----------------

def _rs_energy(D: Digraph, colour, r: int, bound: int) -> int:
    """rs_witness's energy of a colouring, straight from the definitions (module docstring of
    robustcheck/engines/heuristics.py): the members' excesses of outside in-neighbours over r - 1, less
    the ``bound`` largest, plus a set's least excess when every member of it is in X (4n when empty)."""
    excesses, penalty = [], 0
    for k in (1, 2):
        S = frozenset(i for i in range(D.n) if colour[i] == k)
        if not S:
            penalty += 4 * D.n
            continue
        mine = [max(0, defs.outside_in_degree(D, i, S) - (r - 1)) for i in S]
        excesses += mine
        penalty += min(mine)  # 0 unless every member of S is in X^r
    excesses.sort(reverse=True)
    return sum(excesses[bound:]) + penalty


def test_rs_witness_scores_every_move_as_the_definitions_do():
    """Every entry of the move table equals the energy recomputed from the definitions, and energy 0 is
    exactly a pair in P_r of value <= bound."""
    import numpy as np

    rng = np.random.default_rng(5)
    zeros = 0
    for n, p, seed in random_cases(40, 8, seed=17, n_min=2):
        D = random_digraph(n, p, seed)
        a = P.arrays(D)
        MT, deg = np.ascontiguousarray(a.M.T), a.deg.astype(np.int32)
        moved = np.arange(3)[None, :] == np.array([1, 2])[:, None]
        eye = np.eye(n, dtype=bool)
        for _ in range(3):
            colour = rng.integers(0, 3, size=n)
            r, bound = int(rng.integers(1, n + 1)), int(rng.integers(0, n + 1))
            table = H._rs_move_energies(MT, deg, colour, r, bound, moved, eye)
            for j in range(n):
                for t in range(3):
                    after = colour.copy()
                    after[j] = t
                    want = _rs_energy(D, after, r, bound)
                    assert table[j, t] == want, (D.arcs(), after.tolist(), r, bound)
                    S1, S2 = (frozenset(np.flatnonzero(after == k).tolist()) for k in (1, 2))
                    value = P.rs_value(D, r, S1, S2) if S1 and S2 else None
                    assert (want == 0) == (value is not None and value <= bound)
                    zeros += want == 0
    assert zeros > 50  # the energy-0 side of the equivalence was exercised


def test_rs_witness_finds_a_counterexample_wherever_brute_force_has_one():
    """On small seeded graphs, for every r and bound: a pair in P_r of value <= bound exists (by a brute
    force over all pairs) iff rs_witness returns one, and each pair it returns refutes (r, bound + 1)
    by the definitions. Where none exists it stops at its move cap with nothing."""
    from robustcheck.engines.base import Deadline

    asked = found = 0
    for n, p, seed in random_cases(24, 8, seed=29, n_min=2):
        D = random_digraph(n, p, seed)
        counts = [P.PairCounts.of(D, w["S1"], w["S2"]) for w in all_pairs(n)]
        for r in range(1, n + 1):
            values = [c.rs_value(r) for c in counts if c is not None]
            least = min((v for v in values if v is not None), default=None)
            for bound in {0, 1, 2, (least or 0), (least or 0) - 1}:
                if bound < 0:
                    continue
                exists = least is not None and bound >= least
                pair, stats = H.rs_witness(D, r, bound, Deadline(None), seed=seed, moves=2000 if exists else 100)
                asked += 1
                if not exists:
                    assert pair is None and stats["moves"] == 100
                else:
                    assert pair is not None, (D.arcs(), r, bound)
                    assert defs.is_rs_counterexample(D, r, bound + 1, *pair)
                    found += 1
    assert found > 100 and asked - found > 50


def test_rs_witness_leaves_graphs_above_its_size_limit_alone(monkeypatch):
    """Above RS_MAX_NODES (each move scores 6 n^2 counts at once) the search returns nothing at once,
    and the portfolio does not race it there."""
    from robustcheck.engines import portfolio
    from robustcheck.engines.base import Deadline

    D = random_digraph(8, 0.5, 3)
    pair, _ = H.rs_witness(D, 1, D.n, Deadline(None), moves=100)
    assert pair is not None and defs.is_rs_counterexample(D, 1, D.n + 1, *pair)  # value <= n: any pair in P_1
    monkeypatch.setattr(H, "RS_MAX_NODES", 7)
    assert H.rs_witness(D, 1, D.n, Deadline(None), moves=100) == (None, {"restarts": 0, "moves": 0})
    assert not portfolio.searches_rs(D)
