"""The SAT master's per-node counts (robustcheck.repair.master.SatMaster.node_count) and the repairs that
use them, against enumeration and against the brute force of tests/test_repair.py.

The counts are exact unary sums of the arcs into a node; the cuts' member literals are linked to them
and, in a directed problem, the cost bound is taken over them. A count that were wrong in either
direction would either cut off a cheaper repair (an "optimal" above the brute-force minimum) or let the
bound pass a choice that costs more than the bound (a lower bound above the minimum): both are checked
on many seeded small graphs with unit costs, costs that are the same for every arc into a node (the
counts' literals repeated per unit) and costs that differ between arcs into a node (the arcs' own
literals), for r-robust and rs-robust, directed and undirected.
"""

from __future__ import annotations

import itertools
import random

import pytest
from conftest import random_digraph, sweep
from test_repair import MAX_CANDIDATES, brute_edge_minimum, brute_minimum, reverify

from robustcheck.api import optimize
from robustcheck.repair import repair
from robustcheck.repair.master import SatMaster
from robustcheck.repair.problem import Problem


def test_node_counts_are_exact_against_enumeration():
    """For every choice of the arcs into a node, count literal t is true exactly when at least t are
    chosen: both values of every count literal are tried under every choice of the arcs."""
    D = random_digraph(6, 0.0, 1)  # no arcs: every other node is a candidate source of every node
    problem = Problem(D, None, {}, undirected=False)
    master = SatMaster(problem, problem.arcs)
    try:
        for i in (0, 3):
            arcs = [master.x[(j, i)] for j in master.sources[i]]
            counts = master.node_count(i)
            assert len(counts) == len(arcs) == 5
            for bits in itertools.product((0, 1), repeat=len(arcs)):
                chosen = [v if b else -v for v, b in zip(arcs, bits)]
                for t, literal in enumerate(counts, start=1):
                    expected = sum(bits) >= t
                    assert master.solver.solve(assumptions=chosen + [literal]) == expected, (i, bits, t)
                    assert master.solver.solve(assumptions=chosen + [-literal]) == (not expected), (i, bits, t)
    finally:
        master.close()


def test_the_cost_bound_over_counts_is_exact():
    """In a directed problem with per-node costs the bound "cost <= k" is over the counts' literals, each
    repeated once per unit: a choice passes it exactly when its cost is at most k."""
    D = random_digraph(4, 0.3, 7)
    missing = [(j, i) for i in range(4) for j in range(4) if j != i and j not in D.in_neighbors[i]]
    per_node = {0: 1, 1: 3, 2: 2, 3: 1}
    problem = Problem(D, missing, {a: float(per_node[a[1]]) for a in missing}, undirected=False)
    total = problem.total_units(missing)
    for k in (0, 1, 2, 4, total - 1, total):
        master = SatMaster(problem, problem.arcs)
        try:
            bound = master._at_most(k)
            for bits in itertools.product((0, 1), repeat=len(missing)):
                chosen = [a for a, b in zip(missing, bits) if b]
                assumptions = bound + [master.x[a] if b else -master.x[a] for a, b in zip(missing, bits)]
                assert master.solver.solve(assumptions=assumptions) == (problem.total_units(chosen) <= k), (k, bits)
        finally:
            master.close()


def _case(index: int):
    """A seeded small digraph, its target, and candidate costs of one of three kinds."""
    rng = random.Random(f"repair-master/{index}")
    n = rng.choice([4, 5, 6, 7])
    D = random_digraph(n, rng.choice([0.2, 0.35, 0.5]), rng.randrange(10**9))
    missing = [(j, i) for i in range(n) for j in range(n) if j != i and j not in D.in_neighbors[i]]
    cands = missing if len(missing) <= MAX_CANDIDATES else rng.sample(missing, MAX_CANDIDATES)
    kind = ("unit", "per-node", "mixed")[index % 3]
    if kind == "unit":
        costs = dict.fromkeys(cands, 1)
    elif kind == "per-node":
        node_cost = {i: rng.randint(1, 4) for i in range(n)}
        costs = {a: node_cost[a[1]] for a in cands}
    else:
        costs = {a: rng.randint(1, 4) for a in cands}
    r0 = optimize(D, "r").value
    r = max(1, min(rng.choice([r0 + 1, r0 + 2]), (n + 1) // 2))
    params = {"r": r} if index % 2 == 0 else {"r": r, "s": rng.randint(1, n)}
    return D, ("r-robust" if index % 2 == 0 else "rs-robust"), params, cands, costs


CASES = 72


@pytest.mark.parametrize("batch", sweep([range(k, CASES, 4) for k in range(4)], fast=1))
def test_sat_master_repairs_match_brute_force(batch):
    """The SAT master's repair costs exactly the brute-force minimum (or both find none), its lower bound
    is at most the minimum, and D + its arcs has the property (the naive engine)."""
    for index in batch:
        D, name, params, cands, costs = _case(index)
        best = brute_minimum(D.n, list(D.in_masks), cands, [costs[a] for a in cands], name, **params)
        fix = repair(D, name, candidates={(j, i): c for (j, i), c in costs.items()}, master="sat", **params)
        where = (index, name, params, costs)
        if best is None:
            assert fix.status == "impossible", where
            continue
        assert fix.status == "optimal", (where, fix.status, best)
        assert fix.cost == pytest.approx(best), (where, fix.cost, best)
        assert fix.lower <= best + 1e-9, where
        assert reverify(D, name, params, fix), where


@pytest.mark.parametrize("batch", sweep([range(k, 24, 2) for k in range(2)], fast=1))
def test_undirected_sat_master_repairs_match_brute_force(batch):
    """Undirected repairs (one variable per edge, the arcs' own literals in the cost bound, the counts
    linked to the cuts): the fewest edges equal the brute force over symmetric subsets."""
    from robustcheck.families import random_digraph as family_digraph

    for index in batch:
        rng = random.Random(f"repair-master-undirected/{index}")
        n = rng.choice([4, 5, 6])
        G = family_digraph(n, rng.choice([0.2, 0.4]), rng.randrange(10**9), undirected=True, first=0)
        missing = [(j, i) for i in range(n) for j in range(n) if j != i and j not in G.in_neighbors[i]]
        if len(missing) > MAX_CANDIDATES:
            edges = sorted({(min(a), max(a)) for a in missing})
            keep = rng.sample(edges, MAX_CANDIDATES // 2)
            missing = [a for e in keep for a in (e, (e[1], e[0]))]
        r0 = optimize(G, "r").value
        r = max(1, min(r0 + 1, (n + 1) // 2))
        best = brute_edge_minimum(n, list(G.in_masks), missing, "r-robust", r=r)
        edges = sorted({(min(a), max(a)) for a in missing})
        fix = repair(G, "r-robust", r=r, candidates=edges, master="sat", undirected=True)
        if best is None:
            assert fix.status == "impossible", index
            continue
        assert fix.status == "optimal" and fix.cost == pytest.approx(best), (index, fix.status, fix.cost, best)
        assert fix.lower <= best + 1e-9, index

