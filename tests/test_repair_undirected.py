"""Undirected repair adds edges (issue 21, item 4; docs/definitions.md, *Repair*).

For an undirected graph a repair chooses unordered pairs {u, v}; each adds
both arcs u -> v and v -> u and costs its cost once. The minimum is checked
against brute force over sets of missing edges, and the result applies back
to an ``nx.Graph``.
"""

from __future__ import annotations

import itertools
import random

import networkx as nx
import pytest

import robustcheck as rc
from robustcheck.errors import GraphInputError, InvalidParameter


def holds(G: nx.Graph, prop: str, **params) -> bool:
    return rc.verify(G, prop, engine="exhaustive", **params).holds


def brute_minimum(G: nx.Graph, prop: str, costs: dict[tuple[int, int], float], **params) -> float | None:
    """The cheapest set of missing edges (costs per edge) whose addition gives G the property."""
    missing = sorted(costs)
    best = None
    for k in range(len(missing) + 1):
        for chosen in itertools.combinations(missing, k):
            total = sum(costs[e] for e in chosen)
            if best is not None and total >= best:
                continue
            H = G.copy()
            H.add_edges_from(chosen)
            if holds(H, prop, **params):
                best = total
        if best is not None and all(c >= 1 for c in costs.values()) and best <= k:
            break  # no larger set of edges (each costing at least 1) can be cheaper
    return best


def cases():
    rng = random.Random(2112)
    for index in range(6):
        n = 5
        G = nx.gnp_random_graph(n, rng.choice([0.3, 0.5]), seed=rng.randrange(10**6))
        missing = [(u, v) for u, v in itertools.combinations(range(n), 2) if not G.has_edge(u, v)]
        mode = ("unit", "integer", "fraction")[index % 3]
        costs = {e: 1.0 if mode == "unit" else float(rng.randint(1, 4)) if mode == "integer"
                 else rng.choice([1.0, 1.5, 2.25]) for e in missing}
        prop, params = ("r-robust", {"r": 2}) if index < 4 else ("rs-robust", {"r": 2, "s": 2})
        yield G, prop, params, costs, mode


@pytest.mark.parametrize("case", list(cases()), ids=lambda case: f"{case[1]}-{case[4]}")
def test_undirected_repair_is_the_cheapest_set_of_edges(case):
    G, prop, params, costs, mode = case
    candidates = None if mode == "unit" else dict(costs)
    rep = rc.repair(G, prop, candidates=candidates, **params)
    expected = brute_minimum(G, prop, costs, **params)
    if expected is None:
        assert rep.status == "impossible"
        return
    assert rep.status == "optimal" and rep.undirected
    assert rep.cost == pytest.approx(expected)
    pairs = {frozenset(e) for e in rep.arc_list()}
    assert len(pairs) == len(rep.arc_list())  # one entry per edge, never both orientations
    assert sum(costs[tuple(sorted(e))] for e in pairs) == pytest.approx(expected)  # each edge costs once
    H = rep.apply(G)
    assert type(H) is nx.Graph and set(H.edges) >= set(G.edges)
    assert H.number_of_edges() == G.number_of_edges() + len(pairs)
    assert holds(H, prop, **params)


def test_karate_repair_adds_edges_and_applies_to_a_graph():
    G = nx.karate_club_graph()
    rep = rc.repair(G, "r-robust", r=2)
    assert rep.status == "optimal" and rep.cost == 2 and rep.undirected
    assert rep.to_dict()["undirected"] is True and rep.candidates["given"] == "every edge not in the graph"
    H = rep.apply(G)
    assert isinstance(H, nx.Graph) and not H.is_directed() and H.number_of_edges() == 80
    assert rc.verify(H, "r-robust", r=2).holds
    D = rc.Digraph.from_networkx(G)
    repaired = rep.apply(D)
    assert not repaired.directed and repaired.edge_count == 80
    both = rep.apply(nx.DiGraph(G))  # a DiGraph gets both arcs of each edge
    assert all(both.has_edge(v, u) for u, v in rep.arc_list())


@pytest.mark.slow
def test_petersen_repair_applies_back_to_a_graph():
    P = nx.petersen_graph()
    rep = rc.repair(P, "r-robust", r=3)
    assert rep.status == "optimal"
    H = rep.apply(P)
    assert type(H) is nx.Graph and rc.verify(H, "r-robust", r=3).holds


def test_directed_graphs_still_get_arcs():
    rep = rc.repair(nx.cycle_graph(4, nx.DiGraph), "r-robust", r=2)
    assert rep.status == "optimal" and rep.cost == 4 and not rep.undirected
    assert isinstance(rep.apply(nx.cycle_graph(4, nx.DiGraph)), nx.DiGraph)
    # an undirected graph may still be repaired with arcs when asked
    arcs = rc.repair(nx.karate_club_graph(), "r-robust", r=2, undirected=False)
    assert not arcs.undirected and isinstance(arcs.apply(nx.karate_club_graph()), nx.DiGraph)


def test_refusals():
    with pytest.raises(InvalidParameter, match="needs an undirected graph"):
        rc.repair(nx.path_graph(4, nx.DiGraph), "r-robust", r=2, undirected=True)
    with pytest.raises(InvalidParameter, match="supports r-robust and rs-robust"):
        rc.repair(nx.path_graph(4), "strong", r=1, leaders=[0], undirected=True)
    with pytest.raises(InvalidParameter, match="listed twice with different costs"):
        rc.repair(nx.path_graph(4), "r-robust", r=2, candidates=[(0, 2, 1), (2, 0, 3)])


def test_cli_prints_edges_and_reads_a_dict_cost_column(cli, tmp_path):
    """repair --cost on a candidates edge list that nx.write_edgelist wrote ('u v {'price': 2}')."""
    graph = tmp_path / "path.edgelist"
    nx.write_edgelist(nx.path_graph(5), graph, data=False)
    options = nx.Graph()
    options.add_edge(0, 2, price=5)
    options.add_edge(0, 4, price=1)
    options.add_edge(1, 3, price=1)
    options.add_edge(2, 4, price=1)
    options.add_edge(0, 3, price=1)
    options.add_edge(1, 4, price=1)
    candidates = tmp_path / "options.edgelist"
    nx.write_edgelist(options, candidates)
    res = cli("repair", graph, "--undirected", "--property", "r-robust", "-r", "2", "--candidates", candidates,
              "--cost", "price")
    assert res.code == 0, res.err
    assert "goal: cheapest edges" in res.out and "edges added" in res.out
    added = [line.strip() for line in res.out.splitlines() if " -- " in line]
    assert added and all("->" not in line for line in added)
    data = cli("repair", graph, "--undirected", "--property", "r-robust", "-r", "2", "--candidates", candidates,
               "--cost", "price", "--json").json()
    G = nx.path_graph(5)
    G.add_edges_from((a["source"], a["target"]) for a in data["arcs"])
    assert rc.verify(G, "r-robust", r=2).holds
    assert data["cost"] == sum(options.edges[a["source"], a["target"]]["price"] for a in data["arcs"])
    missing = tmp_path / "bad.edgelist"
    missing.write_text("0 2 {'weight': 1}\n")
    bad = cli("repair", graph, "--undirected", "--property", "r-robust", "-r", "2", "--candidates", missing,
              "--cost", "price")
    assert bad.code == 2 and "has no 'price'" in bad.err and len(bad.err.strip().splitlines()) == 1


@pytest.mark.slow
def test_a_saved_undirected_repair_reports_on_the_graph_with_both_arcs(cli, tmp_path):
    from robustcheck.io import load_graph
    from robustcheck.resultfile import check_result, load_result, repaired_graph

    graph = tmp_path / "karate.edgelist"
    nx.write_edgelist(nx.karate_club_graph(), graph, data=False)
    res = cli("repair", graph, "--undirected", "--property", "r-robust", "-r", "2", "--json")
    assert res.code == 0, res.err
    saved = tmp_path / "repair.json"
    saved.write_text(res.out)
    data = load_result(saved)
    D = load_graph(graph, undirected=True).digraph
    repaired = repaired_graph(data, D)
    assert not repaired.directed and repaired.edge_count == D.edge_count + 2
    assert rc.verify(repaired, "r-robust", r=2).holds
    assert cli("report", saved, "--out", tmp_path / "out", "--reprove").code == 0
    with pytest.raises(GraphInputError, match="undirected"):
        check_result(dict(data, undirected="yes"))
