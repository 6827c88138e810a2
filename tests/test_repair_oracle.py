"""The warm oracle of the r-robust repair (robustcheck.repair.oracle) against brute force.

One :class:`WarmPairOracle` per graph is asked about a seeded sequence of arc
sets A (growing, shrinking, repeated, as the cut loop asks), always on the
same solver. The brute force shares no code with the oracle: it lists every
pair of nonempty disjoint node sets as bitmasks and checks the definition of
r-robustness (docs/definitions.md) on the in-neighbour masks of D + A. The
oracle must say "holds" exactly when no pair is a counterexample, and every
pair it returns must be one (checked again with robustcheck.definitions).
"""

from __future__ import annotations

import itertools
import random
from functools import cache

import pytest
from conftest import random_digraph

from robustcheck import definitions as defs
from robustcheck.api import optimize
from robustcheck.engines.base import Deadline
from robustcheck.errors import InternalError
from robustcheck.properties import make_property
from robustcheck.repair.oracle import WarmPairOracle
from robustcheck.repair.problem import Problem, with_arcs


@cache
def _pairs(n: int) -> list[tuple[int, int]]:
    """Every (S1, S2) of nonempty disjoint subsets of range(n), as bitmasks."""
    out = []
    for labels in itertools.product((0, 1, 2), repeat=n):
        S1 = sum(1 << i for i, k in enumerate(labels) if k == 1)
        S2 = sum(1 << i for i, k in enumerate(labels) if k == 2)
        if S1 and S2:
            out.append((S1, S2))
    return out


def _brute_fails(n: int, masks: list[int], r: int) -> bool:
    """Some pair in which no member of either set has r in-neighbours outside its own set."""
    def stuck(S: int) -> bool:
        return all((masks[i] & ~S).bit_count() < r for i in range(n) if S >> i & 1)
    return any(stuck(S1) and stuck(S2) for S1, S2 in _pairs(n))


def _masks(D, arcs) -> list[int]:
    masks = list(D.in_masks)
    for j, i in arcs:
        masks[i] |= 1 << j
    return masks


GRAPHS = [(4, 0.3, 1), (5, 0.2, 2), (5, 0.5, 3), (6, 0.3, 4), (6, 0.6, 5), (7, 0.4, 6), (7, 0.25, 7), (7, 0.7, 8)]


@pytest.mark.parametrize("n, p, seed", GRAPHS)
@pytest.mark.parametrize("up", [1, 2])
@pytest.mark.parametrize("restricted", [False, True])
def test_warm_oracle_matches_brute_force_over_a_sequence_of_arc_sets(n, p, seed, up, restricted):
    """r = r(D) + up (at most ceil(n/2)), so D itself fails; the first question is D, then 40 more (the
    first of them D + every candidate)."""
    D = random_digraph(n, p, seed)
    r = min(optimize(D, "r").value + up, (n + 1) // 2)
    if r <= optimize(D, "r").value:
        pytest.skip("r(D) is already ceil(n/2)")
    rng = random.Random(seed * 31 + r)
    missing = [(j, i) for i in range(n) for j in range(n) if j != i and j not in D.in_neighbors[i]]
    candidates = sorted(rng.sample(missing, len(missing) * 2 // 3)) if restricted else None
    problem = Problem(D, candidates)
    prop = make_property(D, "r-robust", r=r)
    oracle = WarmPairOracle(problem, prop)
    arcs = problem.arcs
    chosen: set = set()
    seen = {"holds": 0, "fails": 0}
    try:
        assert isinstance(oracle([], Deadline(None)), tuple)  # D fails
        for step in range(40):
            move = rng.random()
            if step == 0:
                chosen = set(arcs)
            elif move < 0.45 and len(chosen) < len(arcs):
                chosen.add(rng.choice([a for a in arcs if a not in chosen]))
            elif move < 0.8 and chosen:
                chosen.discard(rng.choice(sorted(chosen)))
            elif step % 7 == 0:
                chosen = set(arcs)  # everything, then shrink again
            answer = oracle(sorted(chosen), Deadline(None))
            fails = _brute_fails(n, _masks(D, chosen), r)
            assert (answer is not None) == fails, (sorted(chosen), answer)
            if answer is not None:
                assert isinstance(answer, tuple)
                S1, S2 = answer
                assert defs.is_robust_counterexample(with_arcs(D, chosen), r, S1, S2)
            seen["fails" if fails else "holds"] += 1
    finally:
        oracle.close()
    assert oracle.calls == 41
    if not restricted:  # D + every missing arc is complete, which is ceil(n/2)-robust
        assert seen["holds"] > 0


def test_warm_oracle_refuses_arcs_that_are_no_candidates():
    D = random_digraph(5, 0.3, 11)
    missing = [(j, i) for i in range(5) for j in range(5) if j != i and j not in D.in_neighbors[i]]
    problem = Problem(D, missing[:3])
    oracle = WarmPairOracle(problem, make_property(D, "r-robust", r=2))
    try:
        with pytest.raises(InternalError, match="no candidates"):
            oracle([missing[4]], Deadline(None))
    finally:
        oracle.close()


def test_warm_oracle_decides_r_robustness_only():
    D = random_digraph(5, 0.3, 12)
    with pytest.raises(ValueError, match="r-robustness only"):
        WarmPairOracle(Problem(D), make_property(D, "rs-robust", r=2, s=2))


def test_repair_uses_the_warm_oracle_up_to_its_arc_limit_and_the_fresh_one_above(monkeypatch):
    """The same optimum either way; above WARM_MAX_ARCS candidates the fresh engine answers (no formula
    over every candidate is written)."""
    from robustcheck.repair import pairs as repair_pairs
    from robustcheck.repair import repair

    D = random_digraph(7, 0.3, 13)
    r = optimize(D, "r").value + 1
    warm = repair(D, "r-robust", r=r, undirected=False)
    monkeypatch.setattr(repair_pairs, "WARM_MAX_ARCS", 5)
    fresh = repair(D, "r-robust", r=r, undirected=False)
    assert warm.stats["oracle engine"].startswith("sat (warm")
    assert fresh.stats["oracle engine"] == "sat"
    assert warm.status == fresh.status == "optimal"
    assert warm.cost == fresh.cost
    masks = [0] * 7
    for arc in warm.arcs:
        masks[arc["target"]] |= 1 << arc["source"]
    base = list(D.in_masks)
    assert not _brute_fails(7, [b | m for b, m in zip(base, masks)], r)
