"""Repair (``robustcheck repair``) against brute force over every subset of the candidate arcs.

The brute force below shares no code with robustcheck.repair: for every
subset A of the candidate list (at most 12 arcs, so 4,096 subsets) it builds
the in-neighbour bitmasks of D + A and checks the definitions of
docs/definitions.md directly (*r-robustness*, *(r,s)-robustness*, *Strong
r-robustness*, *TLF robustness*) over every pair (S1, S2) or every set C, so
the cheapest valid subset is the true optimum. Every repair returned is
re-verified here with the naive engine on D + A (3^n pairs or every C), and
every lower bound is compared with the optimum. Monotonicity
(docs/definitions.md, *Monotonicity* 5) is what makes "impossible" mean
"D + all candidates fails", which the brute force confirms as "no subset is
valid".
"""

from __future__ import annotations

import itertools
import json
import random
from functools import cache
from pathlib import Path

import numpy as np
import pytest
from conftest import INSTANCES, random_digraph

from robustcheck import definitions as defs
from robustcheck.api import optimize, verify
from robustcheck.errors import GraphInputError, InvalidParameter
from robustcheck.families import circulant
from robustcheck.graph import Digraph
from robustcheck.repair import read_candidates, repair

MAX_CANDIDATES = 12
PER_CELL = 14  # graphs per (property, candidate mode)
MODES = ("unit", "costs", "restricted")


# -- brute force ---------------------------------------------------------------------------------

def _popcount(a: np.ndarray) -> np.ndarray:
    return np.bitwise_count(a)


def valid_subsets(n, base_masks, cands, name, r=None, s=None, F=None, leaders=()):
    """Boolean array over the 2^len(cands) subsets: does D + A have the property (the definitions)?"""
    c = len(cands)
    subs = np.arange(1 << c, dtype=np.uint32)
    inm = np.tile(np.array(base_masks, dtype=np.uint32), (1 << c, 1))
    for bit, (j, i) in enumerate(cands):
        on = ((subs >> np.uint32(bit)) & np.uint32(1)).astype(bool)
        inm[on, i] |= np.uint32(1 << j)
    full = (1 << n) - 1
    ok = np.ones(1 << c, dtype=bool)
    if name in ("r-robust", "rs-robust"):
        X = np.zeros((1 << c, 1 << n), dtype=np.int16)  # |X_S^r| for every subset and every S
        size = np.zeros(1 << n, dtype=np.int16)
        for S in range(1, 1 << n):
            members = [i for i in range(n) if S >> i & 1]
            size[S] = len(members)
            for i in members:
                X[:, S] += (_popcount(inm[:, i] & np.uint32(full ^ S)) >= r).astype(np.int16)
        for colours in itertools.product((0, 1, 2), repeat=n):
            S1 = sum(1 << i for i, k in enumerate(colours) if k == 1)
            S2 = sum(1 << i for i, k in enumerate(colours) if k == 2)
            if not S1 or not S2 or S1 > S2:  # the conditions are symmetric in S1, S2
                continue
            if name == "r-robust":
                ok &= ~((X[:, S1] == 0) & (X[:, S2] == 0))
            else:
                ok &= ~((X[:, S1] < size[S1]) & (X[:, S2] < size[S2]) & (X[:, S1] + X[:, S2] < s))
        return ok
    L = sum(1 << j for j in leaders)
    followers = [i for i in range(n) if not L >> i & 1]
    t = r if name == "strong" else 2 * F + 1
    for k in range(1, len(followers) + 1):
        for C in itertools.combinations(followers, k):
            Cm = sum(1 << i for i in C)
            counterexample = np.ones(1 << c, dtype=bool)
            for i in C:
                reach = _popcount(inm[:, i] & np.uint32(full ^ Cm)) >= t
                if name == "tlf":
                    reach |= _popcount(inm[:, i] & np.uint32(L)) >= F + 1
                counterexample &= ~reach
            ok &= ~counterexample
    return ok


def brute_edge_minimum(n, base_masks, cands, name, **params):
    """The fewest edges {u, v} (each adding both arcs) whose addition gives the property: brute force over the
    subsets of ``cands`` (closed under reversal) that hold each arc with its reverse, each edge counted once."""
    ok = valid_subsets(n, base_masks, cands, name, **params)
    subs = np.arange(1 << len(cands), dtype=np.uint32)
    position = {a: bit for bit, a in enumerate(cands)}
    closed = np.ones(subs.size, dtype=bool)
    edges = np.zeros(subs.size)
    for (j, i), bit in position.items():
        mine = (subs >> np.uint32(bit)) & np.uint32(1)
        closed &= mine == ((subs >> np.uint32(position[(i, j)])) & np.uint32(1))
        if j < i:
            edges += mine
    ok &= closed
    return float(np.min(np.where(ok, edges, np.inf))) if ok.any() else None


def brute_minimum(n, base_masks, cands, costs, name, **params):
    """The cheapest valid subset's cost (None when no subset is valid)."""
    ok = valid_subsets(n, base_masks, cands, name, **params)
    if not ok.any():
        return None
    subs = np.arange(1 << len(cands), dtype=np.uint32)
    total = np.zeros(1 << len(cands))
    for bit, w in enumerate(costs):
        total += ((subs >> np.uint32(bit)) & np.uint32(1)) * w
    return float(np.min(np.where(ok, total, np.inf)))


def brute_mix(n, base_masks, cands, costs, name, leader_cost, level, leaders):
    """min over new leader sets Y and arc sets A of |Y| * leader_cost + cost(A)."""
    followers = [i for i in range(n) if i not in leaders]
    best = None
    for k in range(len(followers) + 1):
        for Y in itertools.combinations(followers, k):
            L2 = tuple(sorted(set(leaders) | set(Y)))
            kw = {"r": level} if name == "strong" else {"F": level}
            value = k * leader_cost if len(L2) == n else None
            if value is None:
                m = brute_minimum(n, base_masks, cands, costs, name, leaders=L2, **kw)
                value = None if m is None else k * leader_cost + m
            if value is not None:
                best = value if best is None else min(best, value)
    return best


# -- the cases --------------------------------------------------------------------------------------

@cache
def case(prop: str, mode: str, index: int):
    """(D, property name, parameters, candidate argument, candidate list, costs) seeded by the index."""
    rng = random.Random(f"{prop}/{mode}/{index}")
    n = rng.choice([3, 4, 5, 6, 7] if prop != "mix" else [3, 4, 5, 6])
    D = random_digraph(n, rng.choice([0.2, 0.4, 0.6]), rng.randrange(10**9))
    missing = [(j, i) for i in range(n) for j in range(n) if j != i and j not in D.in_neighbors[i]]
    if mode == "restricted":
        cands = rng.sample(missing, min(len(missing), rng.randint(3, 8)))
    elif len(missing) <= MAX_CANDIDATES:
        cands = missing
    else:
        cands = rng.sample(missing, MAX_CANDIDATES)
    if mode == "costs":
        costs = {a: rng.randint(1, 5) for a in cands}
    elif mode == "fractional":
        costs = {a: rng.choice([0.5, 1.25, 2.0, 3.75]) for a in cands}
    else:
        costs = dict.fromkeys(cands, 1)
    argument = None if len(cands) == len(missing) and mode == "unit" else dict(costs)
    if prop in ("r-robust", "rs-robust"):
        r0 = optimize(D, "r").value
        r = max(1, min(rng.choice([r0 + 1, r0 + 1, r0 + 2]), (n + 1) // 2 + (rng.random() < 0.1)))
        params = {"r": r} if prop == "r-robust" else {"r": r, "s": rng.randint(1, n)}
        name = prop
    else:
        name = prop if prop != "mix" else rng.choice(["strong", "tlf"])
        level = rng.choice([1, 2, 3]) if name == "strong" else rng.choice([0, 1])
        need = level if name == "strong" else level + 1
        if prop == "mix":
            leaders = sorted(rng.sample(range(n), rng.randint(0, 2)))
        else:
            low = min(need, n - 1) if rng.random() < 0.85 else 1
            leaders = sorted(rng.sample(range(n), min(n, rng.randint(max(1, low), max(1, low, n - 2)))))
        params = {("r" if name == "strong" else "F"): level, "leaders": leaders}
    return D, name, params, argument, cands, costs


@cache
def optimum(prop: str, mode: str, index: int):
    D, name, params, _, cands, costs = case(prop, mode, index)
    weights = [costs[a] for a in cands]
    if prop == "mix":
        level = params.get("r", params.get("F"))
        return brute_mix(D.n, list(D.in_masks), cands, weights, name, 2.0, level, tuple(params["leaders"]))
    kw = {k: (tuple(v) if k == "leaders" else v) for k, v in params.items()}
    return brute_minimum(D.n, list(D.in_masks), cands, weights, name, **kw)


def repaired(D: Digraph, fix) -> Digraph:
    return fix.apply(D)


def reverify(D: Digraph, name: str, params: dict, fix) -> bool:
    """D + the repair's arcs has the property: the naive engine, straight from the definitions."""
    G = repaired(D, fix)
    kw = dict(params)
    if "leaders" in kw:
        kw["leaders"] = sorted(set(kw["leaders"]) | set(fix.leaders_added or ()))
    return verify(G, name, engine="naive", **kw).holds


def _runs(prop: str, mode: str) -> list[dict]:
    if prop in ("r-robust", "rs-robust"):
        return [{"master": "sat"}, {"master": "highs"}] if mode != "fractional" else [{"master": "auto"}]
    if prop == "mix":
        return [{"leader_cost": 2.0}]
    if mode == "fractional":
        return [{"method": "exact"}, {"method": "order"}]
    return [{"method": "exact"}, {"method": "exact", "master": "highs"}, {"method": "order"}]


CELLS = [(prop, mode) for prop in ("r-robust", "rs-robust", "strong", "tlf") for mode in MODES + ("fractional",)
         if mode != "fractional" or prop in ("r-robust", "strong")] + [("mix", mode) for mode in MODES]


@pytest.mark.parametrize("prop,mode", CELLS)
def test_exact_repair_matches_brute_force(prop, mode):
    """The exact repair costs exactly the brute-force minimum (or both say impossible), its lower bound
    is at most the minimum, and D + its arcs has the property."""
    agreed = impossible = 0
    for index in range(PER_CELL):
        D, name, params, argument, _, _ = case(prop, mode, index)
        best = optimum(prop, mode, index)
        for extra in _runs(prop, mode):
            fix = repair(D, name, candidates=argument, **params, **extra)
            where = (prop, mode, index, extra, params)
            if best is None:
                assert fix.status == "impossible", where
                assert fix.reason and fix.counterexample is not None, where
                impossible += 1
                continue
            assert fix.status == "optimal", (where, fix.status, best)
            assert fix.cost == pytest.approx(best), (where, fix.cost, best)
            assert fix.lower <= best + 1e-6 and fix.upper == pytest.approx(fix.cost), where
            assert fix.after is not None and fix.after["verdict"] == "holds", where
            assert reverify(D, name, params, fix), where
            agreed += 1
    assert agreed + impossible >= PER_CELL


@pytest.mark.parametrize("prop,mode", [(p, m) for p in ("strong", "tlf") for m in MODES])
def test_greedy_is_valid_and_never_beats_the_optimum(prop, mode):
    """The greedy repair is an upper bound: valid, never cheaper than the minimum; its bound never above it."""
    for index in range(PER_CELL):
        D, name, params, argument, _, _ = case(prop, mode, index)
        best = optimum(prop, mode, index)
        fix = repair(D, name, candidates=argument, method="greedy", **params)
        if best is None:
            assert fix.status == "impossible"
            continue
        assert fix.status in ("optimal", "upper-bound")
        assert reverify(D, name, params, fix)
        assert fix.cost >= best - 1e-9 and fix.lower <= best + 1e-9
        assert fix.exact is (fix.cost == 0)  # a greedy answer, unless nothing was needed
        if fix.status == "optimal":  # only when its packing bound meets its cost
            assert fix.lower == pytest.approx(fix.cost) == pytest.approx(best)


# -- impossible targets ---------------------------------------------------------------------------

def test_r_above_half_n_is_impossible_with_the_bisection():
    """docs/definitions.md, *Extremal values*: no digraph on n >= 2 nodes is (ceil(n/2)+1)-robust."""
    D = random_digraph(6, 0.5, 3)
    fix = repair(D, "r-robust", r=4)
    assert fix.status == "impossible" and "ceil(n/2)" in fix.reason
    S1, S2 = (D.indices(fix.counterexample[k]) for k in ("S1", "S2"))
    complete = Digraph.from_edges(range(6), [(u, v) for u in range(6) for v in range(6) if u != v])
    assert defs.is_robust_counterexample(complete, 4, S1, S2)
    assert repair(D, "rs-robust", r=4, s=2).status == "impossible"


@pytest.mark.parametrize("name,params", [("strong", {"r": 3, "leaders": [0, 1]}), ("tlf", {"F": 1, "leaders": [0]})])
def test_too_few_leaders_is_impossible(name, params):
    """docs/definitions.md, *Edge cases*: strong r needs |L| >= r, TLF with F needs |L| >= F+1."""
    D = random_digraph(7, 0.6, 5)
    fix = repair(D, name, **params)
    assert fix.status == "impossible" and "|L|" in fix.reason
    C = D.indices(fix.counterexample["C"])
    assert frozenset(range(7)) - D.indices(params["leaders"]) == C
    # with the new leaders allowed it is solvable (the mix)
    assert repair(D, name, **params, leader_cost=1.0).status == "optimal"


def test_candidates_that_cannot_suffice_give_the_surviving_counterexample():
    """Monotonicity: D + all candidates fails, so every subset fails; its counterexample is the proof."""
    D = Digraph.from_edges(range(4), [(0, 1), (1, 2), (2, 3), (3, 0)])
    fix = repair(D, "r-robust", r=2, candidates=[(0, 2), (1, 3)])
    assert fix.status == "impossible" and "every candidate" in fix.reason
    S1, S2 = (D.indices(fix.counterexample[k]) for k in ("S1", "S2"))
    everything = Digraph.from_edges(range(4), [(0, 1), (1, 2), (2, 3), (3, 0), (0, 2), (1, 3)])
    assert defs.is_robust_counterexample(everything, 2, S1, S2)
    assert fix.arcs is None and fix.after is None


def test_already_robust_needs_nothing():
    D = circulant(8, 3, undirected=True)
    fix = repair(D, "r-robust", r=2)
    assert fix.status == "optimal" and fix.cost == 0 and fix.arcs == [] and fix.before["verdict"] == "holds"


# -- candidates and costs -----------------------------------------------------------------------------

def test_costs_pick_the_cheapest_arcs_not_the_fewest():
    """Two 2-cycles need one arc between them for 1-robustness; with costs the goal is the least total
    cost (one cheap arc), and without them the fewest arcs."""
    D = Digraph.from_edges(range(4), [(0, 1), (1, 0), (2, 3), (3, 2)])
    candidates = {(0, 2): 10, (1, 2): 10, (0, 3): 3, (3, 1): 3, (2, 0): 10}
    fix = repair(D, "r-robust", r=1, candidates=candidates)
    assert fix.status == "optimal" and fix.cost == 3 and fix.arc_list() in ([(0, 3)], [(3, 1)])
    unit = repair(D, "r-robust", r=1, candidates=list(candidates))
    assert unit.cost == 1


def test_candidates_file_formats(tmp_path):
    D = Digraph.from_edges(["a", "b", "c"], [("a", "b")])
    (tmp_path / "c.txt").write_text("# links\nb a 2.5\nc a 1\na b 7\n")
    read = read_candidates(tmp_path / "c.txt", D, "cost")
    assert dict(read.costs) == {("b", "a"): 2.5, ("c", "a"): 1.0} and read.already_present == 1
    assert dict(read_candidates(tmp_path / "c.txt", D).costs) == {("b", "a"): 1.0, ("c", "a"): 1.0}
    (tmp_path / "c.csv").write_text("source,target,price\nb,c,4\nc,b,0\n")
    assert dict(read_candidates(tmp_path / "c.csv", D, "price").costs) == {("b", "c"): 4.0, ("c", "b"): 0.0}
    (tmp_path / "c.json").write_text(json.dumps({"links": [{"source": "b", "target": "c", "w": 2}, ["c", "a", 1]]}))
    assert dict(read_candidates(tmp_path / "c.json", D, "w").costs) == {("b", "c"): 2.0, ("c", "a"): 1.0}
    # integer labels match the text of an edge list
    E = Digraph.from_edges([1, 2], [])
    (tmp_path / "i.txt").write_text("1 2\n")
    assert dict(read_candidates(tmp_path / "i.txt", E).costs) == {(1, 2): 1.0}


@pytest.mark.parametrize("form", ["edgelist", "weighted", "csv", "json"])
def test_candidate_costs_round_trip(tmp_path, form):
    """Costs written as networkx (or pandas) writes edge attributes come back arc by arc: an edge list
    with a dict data column (read by the graph reader's line reader) or a bare third column, a CSV cost
    column, node-link JSON links."""
    import networkx as nx

    D = Digraph.from_edges(list("abcdef"), [("a", "b"), ("b", "c")])
    rng = random.Random(5)
    C = nx.DiGraph()
    for u, v in [("b", "a"), ("c", "a"), ("d", "e"), ("f", "a"), ("e", "d"), ("a", "f")]:
        C.add_edge(u, v, cost=rng.choice([0, 1, 2.5, 7, 0.125]), weight=99)
    path = tmp_path / ("links.csv" if form == "csv" else "links.json" if form == "json" else "links.txt")
    if form == "edgelist":
        nx.write_edgelist(C, path)
    elif form == "weighted":
        path.write_text("".join(f"{u} {v} {d['cost']!r}\n" for u, v, d in C.edges(data=True)))  # u v cost
    elif form == "csv":
        path.write_text("source,target,cost\n" + "".join(f"{u},{v},{d['cost']}\n" for u, v, d in C.edges(data=True)))
    else:
        path.write_text(json.dumps(nx.node_link_data(C, edges="links")))
    read = read_candidates(path, D, "cost")
    assert dict(read.costs) == {(u, v): float(d["cost"]) for u, v, d in C.edges(data=True)}
    assert read.weighted


@pytest.mark.parametrize("name,text,cost,problem", [
    ("bad.txt", "a b c d\n", None, "expected 'u v'"),
    ("unknown.txt", "a z\n", None, "'z', which is not a node"),
    ("loop.txt", "a a\n", None, "self-loop"),
    ("nocost.txt", "b a\n", "cost", "has none"),
    ("negative.txt", "b a -1\n", "cost", "finite and >= 0"),
    ("twice.txt", "b a 1\nb a 2\n", "cost", "listed twice"),
    ("bad.json", "{", None, "malformed JSON"),
    ("header.csv", "x,y\na,b\n", None, "no source and target"),
    ("column.csv", "source,target\nb,a\n", "w", "no cost column 'w'"),
])
def test_bad_candidates_files(tmp_path, name, text, cost, problem):
    D = Digraph.from_edges(["a", "b", "c"], [("a", "b")])
    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(GraphInputError) as error:
        read_candidates(path, D, cost)
    message = str(error.value)
    assert str(path) in message and problem in message and "\n" not in message


def test_api_validation():
    D = random_digraph(5, 0.5, 1)
    with pytest.raises(InvalidParameter, match="r-reachable"):
        repair(D, "r-reachable", r=1)
    with pytest.raises(InvalidParameter, match="exact"):
        repair(D, "r-robust", r=2, method="greedy")
    with pytest.raises(InvalidParameter, match="not a node"):
        repair(D, "r-robust", r=2, candidates=[(0, 99)])
    with pytest.raises(InvalidParameter, match="apply to strong and tlf"):
        repair(D, "r-robust", r=2, leader_cost=1.0)
    fix = repair(D, "r-robust", r=2)
    with pytest.raises(TypeError):
        bool(fix)
    assert set(fix.to_dict()) >= {"property", "params", "status", "arcs", "cost", "lower", "upper", "proof",
                                  "before", "after", "method", "master", "engine", "seconds", "graph"}
    assert "<table>" in fix._repr_html_()


# -- time limits ------------------------------------------------------------------------------------

def test_time_limit_gives_unknown_with_valid_bounds():
    """C_16(±1..±3) to 4-robust needs 10 arcs (proved optimal by benchmarks/bench_repair.py in about 45 s,
    reports/repair.md); a short limit stops the search: status unknown, a verified repair, and a lower
    bound <= 10 <= its cost."""
    D = circulant(16, 3, undirected=True)
    fix = repair(D, "r-robust", r=4, time_limit=0.5, undirected=False)  # arcs, as the benchmark counts them
    assert fix.status == "unknown"
    assert fix.after is not None and fix.after["verdict"] == "holds"
    assert fix.lower <= 10 <= fix.cost == fix.upper
    assert verify(fix.apply(D), "r-robust", r=4, engine="exhaustive").holds


@pytest.mark.parametrize("n", [4, 5, 6, 7])
def test_symmetry_breaking_on_circulants_matches_brute_force(n):
    """Circulants with every arc allowed use orbit cuts and lex-leader constraints (robustcheck.repair.pairs,
    *Symmetry*); the optimum must not change: brute force over every subset of the missing arcs."""
    checked = 0
    for k in range(1, n):
        for undirected in (False, True):
            if undirected and 2 * k >= n:
                continue
            D = circulant(n, k, undirected=undirected)
            missing = [(j, i) for i in range(n) for j in range(n) if j != i and j not in D.in_neighbors[i]]
            if not missing or len(missing) > MAX_CANDIDATES:
                continue
            for r in range(1, (n + 1) // 2 + 1):
                for name, params in (("r-robust", {"r": r}), ("rs-robust", {"r": r, "s": 2})):
                    best = brute_minimum(n, list(D.in_masks), missing, [1] * len(missing), name, **params)
                    fix = repair(D, name, **params, undirected=False)
                    if best is None:
                        assert fix.status == "impossible"
                    else:
                        assert fix.status == "optimal" and fix.cost == best, (n, k, undirected, name, params)
                    checked += 1
                    if undirected:  # the edge repair (docs/definitions.md, *Repair*), with the same symmetries
                        edges = brute_edge_minimum(n, list(D.in_masks), missing, name, **params)
                        fix = repair(D, name, **params)
                        assert fix.undirected
                        if edges is None:
                            assert fix.status == "impossible"
                        else:
                            assert fix.status == "optimal" and fix.cost == edges, (n, k, name, params)
    assert checked


# -- large graphs: the greedy ---------------------------------------------------------------------------

def test_greedy_on_a_larger_graph_is_verified():
    from robustcheck.families import random_k_in

    D = random_k_in(3000, 4, 11, first=0)
    rng = random.Random(2)
    leaders = rng.sample(range(3000), 150)
    for name, params in (("strong", {"r": 4}), ("tlf", {"F": 2})):
        fix = repair(D, name, leaders=leaders, **params)
        assert fix.status in ("optimal", "upper-bound") and fix.method.startswith("greedy")
        assert fix.after["verdict"] == "holds" and fix.cost == len(fix.arcs) > 0
        assert 1 <= fix.lower <= fix.cost


# -- command line ---------------------------------------------------------------------------------------

PAPER = str(INSTANCES / "paper" / "example_n10_k7.graphml")


def test_cli_optimal_json_is_one_object(cli):
    res = cli("repair", PAPER, "--property", "r-robust", "-r", "5", "--json")
    assert res.code == 0, res.err
    data = res.json()
    assert data["status"] == "optimal" and data["size"] == len(data["arcs"]) == data["cost"]
    assert data["before"]["verdict"] == "fails" and data["after"]["verdict"] == "holds"
    assert data["graph"]["file"] == PAPER and data["command"].startswith("robustcheck repair")
    assert data["proof"]["cuts"] and data["lower"] == data["upper"] == data["cost"]


def test_cli_impossible_exit_1(cli):
    res = cli("repair", PAPER, "--property", "strong", "-r", "5", "--leaders", "1,4,5")
    assert res.code == 1 and "IMPOSSIBLE" in res.out and "|L| = 3 < r = 5" in res.out


def test_cli_leader_mix(cli):
    res = cli("repair", PAPER, "--property", "strong", "-r", "5", "--leaders", "1,4,5", "--leader-cost", "3",
              "--json")
    data = res.json()
    assert res.code == 0 and data["status"] == "optimal" and len(data["leaders_added"]) == 2 and data["cost"] == 6


def test_cli_time_limit_and_greedy_exit_3(cli, tmp_path):
    edges = tmp_path / "c16.edgelist"  # C_16(±1..±3): 10 arcs to 4-robust, proved in about 45 s
    edges.write_text("".join(f"{u} {v}\n" for u, v in
                             ((i, (i + a) % 16) for i in range(16) for a in (1, 2, 3, 13, 14, 15))))
    res = cli("repair", edges, "--property", "r-robust", "-r", "4", "--time-limit", "0.3", "--json")
    assert res.code == 3 and res.json()["status"] == "unknown"
    D = random_digraph(30, 0.12, 4)
    path = tmp_path / "g.edgelist"
    path.write_text("".join(f"{D.labels[j]} {D.labels[i]}\n" for j, i in D.arcs()))
    res = cli("repair", path, "--property", "strong", "-r", "3", "--leaders", "0,1,2", "--method", "greedy")
    assert res.code in (0, 3) and ("UPPER BOUND ONLY" in res.out or "OPTIMAL" in res.out)


def test_cli_candidates_and_costs(cli, tmp_path):
    graph = tmp_path / "g.edgelist"
    graph.write_text("0 1\n1 0\n2 3\n3 2\n")
    cands = tmp_path / "links.csv"
    cands.write_text("source,target,km\n0,2,10\n1,2,10\n0,3,3\n3,1,3\n")
    res = cli("repair", graph, "--property", "r-robust", "-r", "1", "--candidates", cands, "--cost", "km", "--json")
    data = res.json()
    assert res.code == 0 and data["cost"] == 3 and data["candidates"]["file"] == str(cands)
    assert data["arcs"][0]["cost"] == 3


def test_cli_input_errors(cli, tmp_path):
    bad = tmp_path / "links.txt"
    bad.write_text("1 2 3 4\n")
    res = cli("repair", PAPER, "--property", "r-robust", "-r", "5", "--candidates", bad)
    assert res.code == 2 and res.out == "" and len(res.err.strip().splitlines()) == 1 and str(bad) in res.err
    res = cli("repair", PAPER, "--property", "r-robust", "-r", "5", "--candidates", bad, "--json")
    assert res.code == 2 and "error" in res.json()
    res = cli("repair", PAPER, "--property", "r-robust", "-r", "5", "--cost", "w")
    assert res.code == 2 and "--cost needs --candidates" in res.err
    plain = tmp_path / "plain.edgelist"
    plain.write_text("1 2\n2 3\n3 1\n")
    res = cli("repair", plain, "--property", "strong", "-r", "2")
    assert res.code == 2 and "needs leaders" in res.err and str(plain) in res.err
    res = cli("repair", PAPER, "--property", "r-robust")
    assert res.code == 2 and "-r" in res.err


def test_cli_report_lists_the_new_arcs(cli, tmp_path):
    out = tmp_path / "report"
    res = cli("repair", PAPER, "--property", "r-robust", "-r", "5", "--replay", "--report", out, "--json")
    assert res.code == 0, res.err
    data = res.json()
    assert data["replay"]["before"]["failure_shown"] and data["replay"]["after"]["attack_defeated"]
    for name in ("report.html", "report.md", "result.json", "graph.png", "graph.svg", "trajectory.png",
                 "trajectory-before.png"):
        assert (out / name).is_file(), name
    md = (out / "report.md").read_text()
    page = (out / "report.html").read_text()
    for number, arc in enumerate(data["arcs"], start=1):
        assert f"| {number} | {arc['source']} | {arc['target']} |" in md
        assert f'data-source="{arc["source"]}" data-target="{arc["target"]}"' in page
    assert "The attack is defeated" in md and json.loads((out / "result.json").read_text())["kind"] == "repair"


def test_report_of_an_impossible_target(tmp_path, cli):
    out = tmp_path / "r"
    res = cli("repair", PAPER, "--property", "tlf", "-F", "2", "--leaders", "1,4", "--report", out)
    assert res.code == 1
    md = (out / "report.md").read_text()
    assert "Why no repair exists" in md and r"\|L\| = 2 < F + 1 = 3" in md  # | escaped for Markdown tables


def test_report_escapes_labels(tmp_path):
    from robustcheck.report import write_report

    D = Digraph.from_edges(["<b>", "x&y", "c"], [("<b>", "x&y")])
    fix = repair(D, "r-robust", r=1)
    data = fix.to_dict()
    write_report(data, tmp_path / "r", D)
    page = (tmp_path / "r" / "report.html").read_text()
    assert "&lt;b&gt;" in page and "<b>" not in page and "x&amp;y" in page


def test_instances_paper_example_is_shipped():
    assert Path(PAPER).is_file()


def _saved_repair(cli, tmp_path, *args):
    """A repair result saved next to a copy of its graph, as a user would keep them."""
    import shutil

    graph = tmp_path / Path(PAPER).name
    shutil.copy(PAPER, graph)
    res = cli("repair", graph, *args, "--json")
    assert res.code in (0, 1), res.err
    saved = tmp_path / "repair.json"
    saved.write_text(res.out)
    return saved, res.json()


def test_report_of_a_saved_repair_rechecks_what_it_can_and_labels_the_rest(cli, tmp_path):
    """`report` on a saved repair: the counterexample before, the cuts and the repaired graph's verdict are
    re-checked against the graph; the optimality (the master solver's bound) is only claimed by the file."""
    saved, data = _saved_repair(cli, tmp_path, "--property", "r-robust", "-r", "5")
    assert data["status"] == "optimal" and data["arcs"]
    res = cli("report", saved, "--out", tmp_path / "out")
    assert res.code == 0, res.err
    md = (tmp_path / "out" / "report.md").read_text()
    assert "What this report re-checked" in md
    assert "before the repair, the graph is not 5-robust: **certificate re-checked here**" in md
    assert "cuts of the lower-bound proof" in md and "claimed by the file" in md
    assert "no repair costs less than" in res.err  # the claimed bound is named on stderr


@pytest.mark.parametrize("edit, problem", [
    (lambda d: d.update(size=d["size"] - 1) or d["arcs"].pop(), "arcs cost"),  # an arc removed, the cost kept
    (lambda d: d["proof"]["cuts"][0].update(S1=d["proof"]["cuts"][0]["S1"] + d["proof"]["cuts"][0]["S2"]),
     "cut 1 of the lower-bound proof does not check"),                  # a cut that is no counterexample
    (lambda d: d["before"]["certificate"].update(S2=d["before"]["certificate"]["S1"]), "does not check"),
])
def test_an_edited_saved_repair_is_refused(cli, tmp_path, edit, problem):
    saved, data = _saved_repair(cli, tmp_path, "--property", "r-robust", "-r", "5")
    edit(data)
    saved.write_text(json.dumps(data))
    res = cli("report", saved, "--out", tmp_path / "out")
    assert res.code == 2 and problem in res.err and len(res.err.strip().splitlines()) == 1, res.err
    assert not (tmp_path / "out" / "report.html").exists()


def test_an_added_arc_already_in_the_graph_is_refused(cli, tmp_path):
    saved, data = _saved_repair(cli, tmp_path, "--property", "r-robust", "-r", "5")
    from robustcheck.io import load_graph

    G = load_graph(tmp_path / Path(PAPER).name).digraph
    i = next(i for i in range(G.n) if G.in_neighbors[i])
    j = next(iter(G.in_neighbors[i]))
    data["arcs"][0].update(source=G.labels[j], target=G.labels[i])
    saved.write_text(json.dumps(data))
    res = cli("report", saved, "--out", tmp_path / "out")
    assert res.code == 2 and "already an arc of the graph" in res.err, res.err


def test_report_reprove_decides_a_saved_repairs_verdicts_again(cli, tmp_path):
    saved, _ = _saved_repair(cli, tmp_path, "--property", "r-robust", "-r", "5")
    res = cli("report", saved, "--out", tmp_path / "out", "--reprove")
    assert res.code == 0, res.err
    md = (tmp_path / "out" / "report.md").read_text()
    assert "with the repair added, the graph is 5-robust: **re-proved here" in md


def test_saved_impossible_repair_rechecks_the_survivor_on_the_complete_graph(cli, tmp_path):
    saved, data = _saved_repair(cli, tmp_path, "--property", "r-robust", "-r", "9")
    assert data["status"] == "impossible" and data["counterexample"]
    res = cli("report", saved, "--out", tmp_path / "out")
    assert res.code == 0, res.err
    assert "survives every allowed arc (re-checked on the complete graph): **certificate re-checked here**" in (
        tmp_path / "out" / "report.md").read_text()


@pytest.mark.parametrize("name, params", [("r-robust", {"r": 3}), ("rs-robust", {"r": 2, "s": 3}),
                                          ("strong", {"r": 2, "leaders": [0, 1, 2]}),
                                          ("tlf", {"F": 1, "leaders": [0, 1, 2]}),
                                          ("r-robust", {"r": 9})])
def test_every_repair_result_passes_the_saved_result_schema(name, params):
    """What repair writes (optimal, upper-bound or impossible) is accepted by the one schema for saved results
    and every certificate in it re-checks (robustcheck/resultfile.py)."""
    from robustcheck import resultfile

    for seed in range(4):
        D = random_digraph(10, 0.35, 300 + seed)
        data = json.loads(json.dumps(repair(D, name, **params).to_dict()))
        resultfile.validate_result(data, "repair.json")
        assessment = resultfile.assess(data, D)
        assert assessment.of("before") is not None
        assert (assessment.of("after") is not None) == (data["after"] is not None)


# -- exact costs (issue 18, item 1) -------------------------------------------------------------------

TINY = [("2", "1", 5e-09), ("3", "1", 5e-09), ("4", "3", 3e-09), ("5", "3", 3e-09), ("5", "4", 1e-09),
        ("6", "4", 1e-09)]


def _paper_brute(scale: float) -> float:
    D = Digraph.from_networkx(__import__("networkx").read_graphml(PAPER))
    cands = [(D.index[u], D.index[v]) for u, v, _ in TINY]
    return brute_minimum(D.n, list(D.in_masks), cands, [c * scale for *_, c in TINY], "r-robust", r=5)


@pytest.mark.parametrize("master", ["auto", "highs", "sat"])
@pytest.mark.parametrize("scale", [1.0, 1e9, 1e12])
def test_tiny_and_huge_costs_give_the_brute_force_optimum(cli, tmp_path, master, scale):
    """Costs of about 1e-9 are not lost in a solver's tolerance (HiGHS's mip_abs_gap is 1e-6): the
    5-robust repair of the paper's example with these candidates is 5 -> 4 and 6 -> 4 (2e-09), the
    brute-force minimum, not four arcs at 1.2e-08; the same costs times 1e9 and 1e12 (whole numbers,
    scaled exactly to 5, 3, 1) give the same arcs, optimal, with no time limit and no 'limit reached'."""
    path = tmp_path / "links.txt"
    path.write_text("".join(f"{u} {v} {round(c * scale) if scale > 1 else c!r}\n" for u, v, c in TINY))
    res = cli("repair", PAPER, "--property", "r-robust", "-r", "5", "--candidates", path, "--cost", "km",
              "--master", master, "--json")
    assert res.code == 0, res.err
    data = res.json()
    best = _paper_brute(scale)
    assert data["status"] == "optimal" and data["cost"] == pytest.approx(best, rel=1e-12)
    assert sorted((str(a["source"]), str(a["target"])) for a in data["arcs"]) == [("5", "4"), ("6", "4")]
    assert data["lower"] == data["upper"] == data["cost"]
    if master == "highs":
        assert "re-proved in exact integer arithmetic" in data["proof"]["lower bound"]


def test_costs_are_scaled_exactly_to_small_integers():
    """docs/definitions.md, *Repair costs*: costs become integers after one exact rational scaling, divided by
    their common factor; a ratio needing more than 12 significant digits is refused, not rounded."""
    from fractions import Fraction

    from robustcheck.repair.problem import scale_costs

    unit, units = scale_costs([5e-09, 3e-09, 1e-09, 0.0])
    assert unit == Fraction(1, 10**9) and units == {5e-09: 5, 3e-09: 3, 1e-09: 1, 0.0: 0}
    unit, units = scale_costs([5000.0, 3000.0, 1000.0])
    assert unit == 1000 and units == {5000.0: 5, 3000.0: 3, 1000.0: 1}
    assert scale_costs([0.1, 0.2, 0.3]) == (Fraction(1, 10), {0.1: 1, 0.2: 2, 0.3: 3})
    with pytest.raises(InvalidParameter, match="cannot be scaled exactly"):
        scale_costs([5000.0, 1000.0000000000001])
    D = Digraph.from_edges(range(4), [(0, 1), (1, 0), (2, 3), (3, 2)])
    with pytest.raises(InvalidParameter, match="cannot be scaled exactly"):
        repair(D, "r-robust", r=1, candidates={(0, 2): 1e-300, (1, 2): 1e14})


@pytest.mark.parametrize("index", range(12))
def test_weighted_milp_master_matches_brute_force_on_tiny_costs(index):
    """The HiGHS master on costs spread over 1e-12 .. 1 (seeded): its optimum equals the brute-force
    minimum over every candidate subset, or it is reported as an upper bound, never optimal above it."""
    rng = random.Random(f"tiny-costs/{index}")
    n = rng.choice([4, 5, 6])
    D = random_digraph(n, 0.4, index)
    missing = [(j, i) for i in range(n) for j in range(n) if j != i and j not in D.in_neighbors[i]]
    cands = rng.sample(missing, min(len(missing), 9))
    weights = [rng.choice([1e-12, 3e-12, 2e-9, 7e-9, 1e-6, 0.25, 1.0]) for _ in cands]
    best = brute_minimum(n, list(D.in_masks), cands, weights, "r-robust", r=2)
    fix = repair(D, "r-robust", r=2, master="highs",
                 candidates={(D.labels[j], D.labels[i]): w for (j, i), w in zip(cands, weights)})
    if best is None:
        assert fix.status == "impossible"
        return
    assert fix.status in ("optimal", "upper-bound")
    assert fix.lower <= best * (1 + 1e-12) and fix.cost >= best * (1 - 1e-12)
    if fix.status == "optimal":
        assert fix.cost == pytest.approx(best, rel=1e-12, abs=0)


# -- hostile costs (issue 18, item 14) -------------------------------------------------------------------

@pytest.mark.parametrize("name, text, problem", [
    ("digits.json", '[["a", "c", ' + "9" * 5001 + "]]", "more than 4300 digits"),
    ("deep.json", "[" * 100_000 + "]" * 100_000, "nested too deeply"),
    ("inf.json", '[["a", "c", 1e400]]', "too large for a floating-point number"),
    ("huge.json", '[["a", "c", 1e308], ["b", "c", 1e308]]', "larger than 1e+15"),
    ("long.json", '[["a", "c", ' + "9" * 400 + "]]", "larger than 1e+15"),
    ("text.json", '[["a", "c", "abc"]]', "not a number"),
    ("ratio.txt", "a c 1000.0000000000001\nb c 5000\n", "cannot be scaled exactly"),
    ("null.json", '[["a", "c", null]]', "not a number"),
    ("huge.csv", "source,target,w\na,c,1e400\n", "finite"),
])
def test_candidate_json_files_keep_the_readers_limits(tmp_path, cli, name, text, problem):
    """A candidates file goes through the graph readers' JSON limits (robustcheck.io.parse_json) and
    the one cost check (repair.problem.cost_value): one line naming the file, exit 2, no traceback."""
    D = Digraph.from_edges(["a", "b", "c"], [("a", "b")])
    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(GraphInputError) as error:
        read_candidates(path, D, "w")
    assert str(path) in str(error.value) and problem in str(error.value) and "\n" not in str(error.value)
    res = cli("repair", PAPER, "--property", "r-robust", "-r", "5", "--candidates", path, "--cost", "w")
    assert res.code == 2 and res.out == "" and len(res.err.strip().splitlines()) == 1, res.err
    assert "Traceback" not in res.err


@pytest.mark.parametrize("cost, problem", [(10**400, "larger than 1e"), ("abc", "not a number"),
                                           (None, "not a number"), (True, "not a number"),
                                           (float("nan"), "finite"), (-1, "finite"), (1e300, "larger")])
def test_api_costs_are_checked_once(cost, problem):
    """The API's candidates and leader costs share the check of the files (cost_value)."""
    D = Digraph.from_edges(range(4), [(0, 1), (1, 0), (2, 3), (3, 2)])
    with pytest.raises(InvalidParameter, match=problem):
        repair(D, "r-robust", r=1, candidates={(0, 2): cost})
    with pytest.raises(InvalidParameter, match=problem):
        repair(D, "r-robust", r=1, candidates=[(0, 2, cost)])
    if cost is not None:  # leader_cost=None means no new leaders
        with pytest.raises(InvalidParameter, match=problem):
            repair(D, "strong", r=1, leaders=[0], leader_cost=cost)


# -- saved repairs: the schema, the headline, Markdown (issue 18, items 3, 4, 15, 21) ---------------------

def test_a_saved_repair_headlines_claims_as_claims(cli, tmp_path):
    """One arc dropped and cost, lower and upper set to 1 still fits the schema, but nothing re-checks
    that the remaining arc repairs the graph or that it is cheapest: the headline says the file claims
    it (as a verify report does), never "no cheaper repair exists" as a fact; the title is the
    property's own description, not the file's free-text description."""
    saved, data = _saved_repair(cli, tmp_path, "--property", "r-robust", "-r", "5")
    assert data["status"] == "optimal" and len(data["arcs"]) == 2
    data["arcs"].pop()
    data.update(size=1, cost=1, lower=1, upper=1, description="# Forged <script>alert(1)</script>")
    saved.write_text(json.dumps(data))
    res = cli("report", saved, "--out", tmp_path / "out")
    assert res.code == 0, res.err
    md = (tmp_path / "out" / "report.md").read_text()
    html = (tmp_path / "out" / "report.html").read_text()
    status_line = next(line for line in md.splitlines() if line.startswith("**Status"))
    assert status_line.startswith("**Status: OPTIMAL (claimed by the file, not re-proved here).** As the result "
                                  "file says, the repair is optimal: that adding 1 arc(s) (cost 1) makes the graph")
    assert "no cheaper repair exists are claimed" in status_line
    assert 'class="verdict verdict-claimed" id="status">Status: OPTIMAL (claimed by the file' in html
    assert "Optimal: adding" not in md and "Optimal: adding" not in html
    assert md.startswith("# robustcheck repair: making the graph 5-robust\n")
    assert "<title>robustcheck repair: making the graph 5-robust</title>" in html
    assert "<script>alert" not in md and "<script>alert" not in html
    fresh = cli("repair", tmp_path / Path(PAPER).name, "--property", "r-robust", "-r", "5",
                "--report", tmp_path / "fresh")
    assert fresh.code == 0, fresh.err
    assert "Optimal: adding 2 arc(s) (cost 2) makes the graph 5-robust, and no cheaper repair exists." in (
        tmp_path / "fresh" / "report.md").read_text()


PAIR_ARGS = ("--property", "r-robust", "-r", "5")
MIX_ARGS = ("--property", "strong", "-r", "5", "--leaders", "1,4,5", "--leader-cost", "3")


@pytest.mark.parametrize("args, edit, problem", [
    (PAIR_ARGS, lambda d: d["arcs"].append(dict(d["arcs"][0])) or d.update(size=3, cost=3, upper=3, lower=3),
     "arcs[2] repeats the arc"),
    (PAIR_ARGS, lambda d: d["arcs"].append(dict(d["arcs"][0], source=str(d["arcs"][0]["source"])))
     or d.update(size=3, cost=3, upper=3, lower=3), "is listed twice"),  # "1" and 1 name one node
    (MIX_ARGS, lambda d: d["before"]["params"].update(leaders=d["before"]["params"]["leaders"][:-1]),
     "before.params.leaders must be the repair's leaders"),
    (MIX_ARGS, lambda d: d["after"]["params"].update(leaders=d["params"]["leaders"]),
     "after.params.leaders must be the repair's leaders and the new ones"),
    (PAIR_ARGS, lambda d: d.update(seconds=10**400), "seconds must be a number of magnitude at most"),
    (PAIR_ARGS, lambda d: d["graph"].update(nodes=10**400), "graph.nodes must be an integer of magnitude at most"),
    (PAIR_ARGS, lambda d: d["proof"].update({"cut count": -(10**400)}), "cut count must be an integer of magnitude"),
    (PAIR_ARGS, lambda d: d["arcs"][0].update(cost=-(10**400)), "cost must be a number of magnitude at most"),
])
def test_the_saved_repair_schema_refuses_duplicates_other_leaders_and_huge_numbers(cli, tmp_path, args, edit,
                                                                                   problem):
    """resultfile.validate_result, the one schema: an arc listed twice, a before or after verdict on
    other leaders than the repair's (after: the repair's and the new ones), and a 400-digit number are
    one-line errors (exit 2), not an OverflowError or a silently wrong report."""
    saved, data = _saved_repair(cli, tmp_path, *args)
    assert data["status"] == "optimal"
    edit(data)
    saved.write_text(json.dumps(data))
    res = cli("report", saved, "--out", tmp_path / "out")
    assert res.code == 2 and problem in res.err and len(res.err.strip().splitlines()) == 1, res.err
    assert "Traceback" not in res.err and not (tmp_path / "out").exists()


@pytest.mark.parametrize("how", ["missing", "null"])
def test_a_saved_replay_without_a_trajectory_is_reported_without_a_figure(cli, tmp_path, how):
    """The templates run with StrictUndefined behind the schema: every key they read is in the context,
    so a replay with no trajectory (absent or null) gives a report without the trajectory figure."""
    saved, data = _saved_repair(cli, tmp_path, "--property", "r-robust", "-r", "5", "--replay")
    for side in ("before", "after"):
        if how == "missing":
            data["replay"][side].pop("trajectory", None)
        else:
            data["replay"][side]["trajectory"] = None
    saved.write_text(json.dumps(data))
    res = cli("report", saved, "--out", tmp_path / "out")
    assert res.code == 0, res.err
    md = (tmp_path / "out" / "report.md").read_text()
    assert "## The attack, before and after the repair" in md and "trajectory" not in md.split("## The attack")[1]
    assert not (tmp_path / "out" / "trajectory-before.png").exists()


def test_repair_markdown_escapes_labels_file_names_and_forged_fields(cli, tmp_path):
    """repair.md.j2 shows every value through the md filter and the command through mdcode: labels
    cannot inject HTML into the cut list, a file name with a triple backtick cannot leave the command's
    fence, and forged proof/description/command fields add no HTML and no headings."""
    from robustcheck.report.render import render_report

    bad = "<script>x</script>"
    D = Digraph.from_edges([bad, "b", "c", "d"], [(bad, "b"), ("b", bad), ("c", "d"), ("d", "c")])
    fix = repair(D, "r-robust", r=1)
    data = json.loads(json.dumps(fix.to_dict()))
    data["command"] = "robustcheck repair 'x```\n# Heading <b>bold</b>' --property r-robust -r 1"
    data["proof"]["lower bound"] = "# Forged heading <img src=x onerror=alert(1)>"
    data["proof"]["kind"] = "\n## also forged"
    data["description"] = "<script>y</script>"
    md = render_report(data, D, proved=False)["report.md"].decode()
    fence = next(line for line in md.splitlines() if line.startswith("```"))
    assert len(fence) > 3 and set(fence) == {"`"}  # longer than the file name's backtick run
    before, body, after = md.split(fence)
    assert "x```" in body and "# Heading <b>bold</b>" in body and "\n" not in body.strip()  # verbatim, one line
    outside = before + after
    assert "<script>" not in outside and "<img" not in outside and "&lt;script>x&lt;/script>" in outside
    headings = [line for line in md.splitlines() if line.startswith("#")]
    assert not any("orged" in h or "Heading" in h or "<script" in h for h in headings), headings


@pytest.mark.parametrize("scale", ["tiny", "large"])
@pytest.mark.parametrize("method", ["exact", "order", "greedy"])
@pytest.mark.parametrize("index", range(6))
def test_leader_repairs_on_tiny_costs_never_claim_optimal_above_brute_force(method, index, scale):
    """Strong r-robustness with costs of about 1e-9, or whole numbers near 1000..5000 with no common
    factor (docs/definitions.md, *Leaders*): the exact search, the order MILP (objective in whole units,
    no relative gap) and the greedy (packing bound summed in units) each claim "optimal" only at the
    brute-force minimum, never a lower bound above it, and the exact methods prove it with no limit."""
    rng = random.Random(f"tiny-leaders/{index}")
    n = rng.choice([5, 6])
    D = random_digraph(n, 0.35, 50 + index)
    leaders = (0, 1)
    missing = [(j, i) for i in range(2, n) for j in range(n) if j != i and j not in D.in_neighbors[i]]
    cands = rng.sample(missing, min(len(missing), 10))
    choices = [1e-9, 2e-9, 3e-9, 5e-9] if scale == "tiny" else [999, 1001, 2999, 3001, 4999, 5001]
    weights = [rng.choice(choices) for _ in cands]
    best = brute_minimum(n, list(D.in_masks), cands, weights, "strong", r=2, leaders=leaders)
    fix = repair(D, "strong", r=2, leaders=[D.labels[k] for k in leaders], method=method,
                 candidates={(D.labels[j], D.labels[i]): w for (j, i), w in zip(cands, weights)})
    if best is None:
        assert fix.status == "impossible"
        return
    assert fix.lower <= best * (1 + 1e-12)
    assert fix.cost >= best * (1 - 1e-12)
    if fix.status == "optimal":
        assert fix.cost == pytest.approx(best, rel=1e-12, abs=0)
    if method != "greedy":
        assert fix.status == "optimal"


def test_weighted_at_most_is_exact_against_enumeration():
    """The binary-adder encoding of sum(w_i x_i) <= k (repair.master.weighted_at_most) holds for
    exactly the assignments whose weighted sum is at most k, for weights up to 10**12."""
    from pysat.solvers import Solver

    from robustcheck.repair.master import weighted_at_most

    rng = random.Random("weighted-at-most")
    for _ in range(120):
        n = rng.randint(1, 5)
        weights = [rng.choice([0, 1, 2, 3, 7, 8, 999, 2**40 + 3, rng.randint(0, 10**12)]) for _ in range(n)]
        k = rng.choice([-1, 0, 1, 3, 8, 1000, sum(weights), sum(weights) - 1, rng.randint(0, max(1, sum(weights)))])
        top = [n]

        def fresh(top=top):
            top[0] += 1
            return top[0]

        clauses: list[list[int]] = []
        weighted_at_most(clauses.append, fresh, [(i + 1, w) for i, w in enumerate(weights)], k)
        with Solver(name="cadical195", bootstrap_with=clauses) as solver:
            for bits in itertools.product((0, 1), repeat=n):
                assumptions = [i + 1 if b else -(i + 1) for i, b in enumerate(bits)]
                expected = sum(w for w, b in zip(weights, bits) if b) <= k
                assert solver.solve(assumptions=assumptions) == expected, (weights, k, bits)


def test_large_integer_costs_are_optimal_by_highs_with_the_exact_re_proof(cli, tmp_path):
    """Costs near 1000..5000 with no common factor: HiGHS's optimum is re-proved by the SAT solver over
    the same cuts with the binary-adder bound (no unary objective), and equals brute force."""
    costs = [4999, 5001, 3001, 2999, 1001, 999]
    path = tmp_path / "links.txt"
    path.write_text("".join(f"{u} {v} {c}\n" for (u, v, _), c in zip(TINY, costs)))
    res = cli("repair", PAPER, "--property", "r-robust", "-r", "5", "--candidates", path, "--cost", "km", "--json")
    assert res.code == 0, res.err
    data = res.json()
    D = Digraph.from_networkx(__import__("networkx").read_graphml(PAPER))
    best = brute_minimum(D.n, list(D.in_masks), [(D.index[u], D.index[v]) for u, v, _ in TINY], costs,
                         "r-robust", r=5)
    assert data["status"] == "optimal" and data["cost"] == best == 2000 and data["master"] == "highs"
    assert "re-proved in exact integer arithmetic" in data["proof"]["lower bound"]


def test_a_milp_optimum_the_exact_re_proof_refutes_is_only_an_upper_bound(monkeypatch):
    """A MILP master whose claim is wrong (here forced: 'infeasible below the best repair' at once, so
    every candidate would be 'optimal') is caught by the exact re-proof: status upper-bound, with a
    lower bound below the cost, never optimal (docs/definitions.md, *Verdicts*)."""
    from robustcheck.repair import master as master_module

    monkeypatch.setattr(master_module.MilpMaster, "solve",
                        lambda self, deadline: master_module.MasterAnswer("infeasible", 0))
    D = Digraph.from_edges(range(4), [(0, 1), (1, 0), (2, 3), (3, 2)])
    fix = repair(D, "r-robust", r=1, master="highs", candidates={(0, 2): 10, (1, 2): 10, (0, 3): 3, (3, 1): 3})
    assert fix.status == "upper-bound" and fix.cost == 26 and fix.lower < fix.cost
    assert "refuted by the SAT master" in fix.proof["lower bound"]


@pytest.mark.parametrize("index", range(4))
def test_new_leaders_and_tiny_arc_costs_are_scaled_together(index):
    """The leader mix (order MILP): arc costs of 1e-9 and a leader cost of 2.5e-9 are scaled to whole
    units together, and the optimum is the brute-force minimum over new leader sets and arc sets."""
    rng = random.Random(f"tiny-mix/{index}")
    n = rng.choice([4, 5])
    D = random_digraph(n, 0.3, 80 + index)
    leaders = (0,)
    missing = [(j, i) for i in range(1, n) for j in range(n) if j != i and j not in D.in_neighbors[i]]
    cands = rng.sample(missing, min(len(missing), 8))
    weights = [rng.choice([1e-9, 2e-9, 3e-9]) for _ in cands]
    best = brute_mix(n, list(D.in_masks), cands, weights, "strong", 2.5e-9, 2, leaders)
    fix = repair(D, "strong", r=2, leaders=[D.labels[0]], leader_cost=2.5e-9,
                 candidates={(D.labels[j], D.labels[i]): w for (j, i), w in zip(cands, weights)})
    assert best is not None and fix.status == "optimal"
    assert fix.cost == pytest.approx(best, rel=1e-9, abs=0) and fix.lower == fix.cost
def test_too_many_candidate_arcs_are_refused_before_any_work(monkeypatch):
    """Issue 18, item 11: with every missing arc a candidate, a repair that would list more than
    MAX_LISTED_ARCS of them is refused (one line) before it decides anything or lists any arc;
    naming the candidates lifts it."""
    from robustcheck.errors import EngineUnavailable
    from robustcheck.graph import Digraph
    from robustcheck.repair import core as repair_core
    from robustcheck.repair import problem as repair_problem

    star = Digraph.from_edges(range(8), [(0, i) for i in range(1, 8)] + [(i, 0) for i in range(1, 8)])
    monkeypatch.setattr(repair_problem, "MAX_LISTED_ARCS", 20)  # the star misses 42 arcs
    real_decide = repair_core.decide
    monkeypatch.setattr(repair_core, "decide", lambda *a, **k: pytest.fail("decided before refusing"))
    with pytest.raises(EngineUnavailable, match="42 arcs not in the graph") as caught:
        repair(star, "r-robust", r=2)
    assert "\n" not in str(caught.value)
    monkeypatch.setattr(repair_core, "decide", real_decide)
    fix = repair(star, "r-robust", r=2, candidates=[(i, i % 7 + 1) for i in range(1, 8)])
    assert fix.status == "optimal" and fix.cost == 7
