"""Fixed W-MSR weights from the graph file (issue 13, item 9; robustcheck/simulate/weights.py).

docs/definitions.md, *W-MSR*, step 3: x_i[t+1] = Σ_{j ∈ R_i[t]} w_ij[t] y_ij[t]
with w_ij[t] >= α > 0 and Σ_j w_ij[t] = 1. File weights are given on J_i and
renormalised over R_i[t]: w_ij[t] = w_ij / Σ_{k ∈ R_i[t]} w_ik.
"""

from __future__ import annotations

import json
import random

import networkx as nx
import numpy as np
import pytest
from conftest import INSTANCES

from robustcheck.errors import GraphInputError, InvalidParameter
from robustcheck.simulate import Behavior, Reference, simulate, wmsr_step
from robustcheck.simulate.weights import read_weights, weights_from_arcs


def uniform_weights(D):
    """w_ij = 1/|J_i| on every arc and as every own weight."""
    weights = {}
    for i in range(D.n):
        share = 1.0 / (D.in_degrees[i] + 1)
        weights[(i, i)] = share
        for j in D.in_neighbors[i]:
            weights[(j, i)] = share
    return weights_from_arcs(D, weights, "uniform")


def test_uniform_file_weights_give_the_default_rule():
    """Proportional renormalisation of w_ij = 1/|J_i| is 1/|R_i[t]|, the default uniform rule: one
    update of 2,000 seeded rows (values from a few integers, so with many ties, padding, F = 0..3)
    agrees with the default to rounding. (Whole trajectories are not compared: W-MSR is
    discontinuous where two values tie, so rounding-level differences may grow.)"""
    rng = np.random.default_rng(11)
    rows, width = 2000, 9
    size = rng.integers(1, width + 1, size=rows)
    received = rng.integers(-3, 4, size=(rows, width)).astype(float)
    received[np.arange(width)[None, :] >= size[:, None]] = np.inf
    fixed = np.where(np.isinf(received), 0.0, 1.0 / size[:, None])
    for F in range(4):
        default = wmsr_step(received, size, F)
        weighted = wmsr_step(received, size, F, fixed=fixed)
        assert np.allclose(default, weighted, rtol=0, atol=1e-12)


def test_uniform_file_weights_run_like_the_default_on_a_circulant():
    """And a whole run, on the paper's example with leaders (no ties arise between normal agents)."""
    from robustcheck.io import load_graph

    D = load_graph(INSTANCES / "paper" / "example_n10_k7.graphml").digraph
    kwargs = dict(leaders=[0, 3, 4], adversaries=[7], behavior=Behavior("constant", {"value": 100.0}),
                  reference=Reference.constant(30), steps=60, seed=1)
    default = simulate(D, 2, **kwargs)
    fixed = simulate(D, 2, weights=uniform_weights(D), **kwargs)
    assert np.allclose(default.values, fixed.values, rtol=0, atol=1e-9)
    assert fixed.weights.startswith("fixed") and default.weights == "uniform"


def brute_force_update(values, own_index, received_from, weights, F):
    """One W-MSR update from the definition (docs/definitions.md, *W-MSR*), with file weights.

    ``received_from`` lists the nodes whose values the agent receives, own first then in node
    order; ties at a cut: the later node's large value and the earlier node's small value go first.
    """
    own = values[own_index]
    entries = [(values[j], position, j) for position, j in enumerate(received_from)]
    greater = sorted((e for e in entries if e[0] > own), key=lambda e: (e[0], e[1]))
    less = sorted((e for e in entries if e[0] < own), key=lambda e: (e[0], e[1]))
    removed = set()
    removed.update(e[2] for e in (greater if len(greater) <= F else greater[len(greater) - F:]))
    removed.update(e[2] for e in (less if len(less) <= F else less[:F]))
    kept = [j for j in received_from if j not in removed]
    total = sum(weights[j] for j in kept)
    return sum(weights[j] / total * values[j] for j in kept)


def test_one_weighted_step_matches_the_definition():
    """wmsr_step with fixed weights against a direct transcription, on 500 seeded rows with many
    ties (values drawn from a few integers) and unequal weights."""
    rng = np.random.default_rng(4)
    for _ in range(500):
        width = int(rng.integers(1, 9))
        F = int(rng.integers(0, 4))
        values = rng.integers(-2, 3, size=width).astype(float)
        raw = rng.uniform(0.05, 1.0, size=width)
        w = raw / raw.sum()
        padded = np.append(values, np.inf)[None, :]
        fixed = np.append(w, 0.0)[None, :]
        got = wmsr_step(padded, np.array([width]), F, fixed=fixed)[0]
        expected = brute_force_update(values, 0, list(range(width)), dict(enumerate(w)), F)
        assert got == pytest.approx(expected, abs=1e-12)


def test_renormalised_weights_keep_the_lower_bound_and_the_hull():
    """With weights >= α the kept, renormalised weights are >= α (the denominator is <= 1), so each
    update is a convex combination: the normal agents stay in the hull of Lemma 3 (paper)."""
    from robustcheck.families import circulant

    D = circulant(12, 5)
    rng = random.Random(3)
    weights = {}
    for i in range(D.n):
        raw = {j: rng.uniform(1, 3) for j in D.in_neighbors[i]}
        raw[i] = rng.uniform(1, 3)
        total = sum(raw.values())
        weights.update({(j, i): value / total for j, value in raw.items()})
    W = weights_from_arcs(D, weights, "random")
    assert W.alpha == pytest.approx(min(weights.values()))
    sim = simulate(D, 2, leaders=[0, 1, 2, 3, 4], adversaries=[7], reference=Reference.constant(30), steps=80,
                   weights=W)
    assert sim.measurements.in_hull


def write_weighted(tmp_path, fmt, G):
    path = tmp_path / f"g.{fmt}"
    if fmt == "graphml":
        nx.write_graphml(G, path)
    elif fmt == "gml":
        nx.write_gml(G, path)
    elif fmt == "json":
        path.write_text(json.dumps(nx.node_link_data(G, edges="edges")))
    else:
        rows = [f"{u},{v},{d['weight']!r}" for u, v, d in G.edges(data=True)]
        path.write_text("source,target,weight\n" + "\n".join(rows) + "\n")
    return path


@pytest.mark.parametrize("fmt", ["graphml", "gml", "json", "csv"])
def test_weights_are_read_from_every_format_that_has_them(tmp_path, fmt):
    """A directed 4-cycle with chords: w on j -> i is w_ij; the own weight is 1 minus the rest,
    or a self-loop's weight where there is one."""
    from robustcheck.io import load_graph

    G = nx.DiGraph()
    G.add_edge("a", "b", weight=0.25)
    G.add_edge("b", "c", weight=0.5)
    G.add_edge("c", "a", weight=0.125)
    G.add_edge("a", "c", weight=0.25)
    G.add_edge("c", "c", weight=0.25)  # c's own weight: 0.5 + 0.25 + 0.25 = 1
    path = write_weighted(tmp_path, fmt, G)
    loaded = load_graph(path)
    D = loaded.digraph
    W = read_weights(D, str(path), loaded.format)
    a, b, c = (D.index[x] for x in "abc")
    assert W.incoming[b] == {a: 0.25} and W.own[b] == 0.75
    assert W.incoming[c] == {b: 0.5, a: 0.25} and W.own[c] == 0.25
    assert W.incoming[a] == {c: 0.125} and W.own[a] == 0.875
    assert W.alpha == 0.125


@pytest.mark.parametrize("weights, problem", [
    ({("a", "b"): 0.5}, r"edge 2 \(b -> c\) has no 'weight'"),
    ({("a", "b"): -0.5, ("b", "c"): 0.5}, "has weight -0.5; W-MSR weights are positive"),
    ({("a", "b"): 1.0, ("b", "c"): 0.5}, "leaving its own value 0"),
    ({("a", "b"): 0.5, ("b", "c"): 0.5, ("b", "b"): 0.4}, "sum to 0.9 over its in-neighbours and itself"),
    ({("a", "b"): 0.5, ("b", "c"): float("nan")}, "has weight nan"),
])
def test_bad_weights_are_refused(tmp_path, weights, problem):
    G = nx.DiGraph()
    G.add_nodes_from("abc")
    for (u, v), w in weights.items():
        G.add_edge(u, v, weight=w)
    G.add_edge("b", "c")
    if ("b", "c") in weights:
        G.edges["b", "c"]["weight"] = weights[("b", "c")]
    path = tmp_path / "g.graphml"
    nx.write_graphml(G, path)
    from robustcheck.io import load_graph

    loaded = load_graph(path)
    with pytest.raises((InvalidParameter, GraphInputError), match=problem):
        read_weights(loaded.digraph, str(path), "graphml")


def test_weights_below_alpha_and_formats_without_weights(cli, tmp_path):
    G = nx.complete_graph(4).to_directed()
    nx.set_edge_attributes(G, 0.1, "weight")  # own weight 0.7
    path = tmp_path / "k4.graphml"
    nx.write_graphml(G, path)
    ok = cli("simulate", path, "-F", "1", "--weights", "file", "--steps", "10", "--json")
    assert ok.code == 0 and ok.json()["weights"].startswith("fixed")
    low = cli("simulate", path, "-F", "1", "--weights", "file", "--alpha", "0.2")
    assert low.code == 2 and "below --alpha 0.2" in low.err and len(low.err.strip().splitlines()) == 1
    edges = tmp_path / "k4.edgelist"
    nx.write_edgelist(G, edges, data=False)
    none = cli("simulate", edges, "-F", "1", "--weights", "file")
    assert none.code == 2 and "the edge list has no data column" in none.err
    adjacency = tmp_path / "k4.adjlist"
    nx.write_adjlist(G, adjacency)
    refused = cli("simulate", adjacency, "-F", "1", "--weights", "file")
    assert refused.code == 2 and "adjlist files carry no edge weights" in refused.err


def test_replay_takes_file_weights(cli, tmp_path):
    """A fails certificate replayed with file weights still shows the failure: the pinned sets
    filter every value from outside whatever the weights (docs/definitions.md, *W-MSR*)."""
    from robustcheck.families import circulant

    D = circulant(10, 7)
    G = nx.DiGraph()
    G.add_nodes_from(D.labels)
    rng = random.Random(2)
    for i in range(D.n):
        raw = {j: rng.uniform(1, 2) for j in D.in_neighbors[i]} | {i: rng.uniform(1, 2)}
        total = sum(raw.values())
        for j, value in raw.items():
            G.add_edge(D.labels[j], D.labels[i], weight=value / total)
    path = tmp_path / "c10.graphml"
    nx.write_graphml(G, path)
    res = cli("verify", path, "--property", "r-robust", "-r", "5", "--replay", "--weights", "file", "--steps", "50",
              "--json")
    assert res.code == 1, res.err
    replay = res.json()["replay"]
    assert replay["failure_shown"] and replay["weights"].startswith("fixed")
    result = tmp_path / "result.json"
    result.write_text(res.out)
    again = cli("replay", result, "--weights", "file", "--steps", "50", "--json")
    assert again.code == 0 and again.json()["replay"]["weights"] == replay["weights"]


def write_attributed(tmp_path, fmt, G):
    """G written as networkx (or pandas, for CSV) writes it, with every edge attribute."""
    path = tmp_path / f"g.{fmt}"
    if fmt == "edgelist":
        nx.write_edgelist(G, path)  # u v {'weight': ..., 'cost': ...}
        return path
    if fmt == "csv":
        rows = [f"{u},{v},{d['weight']!r},{d['cost']!r}" for u, v, d in G.edges(data=True)]
        path.write_text("source,target,weight,cost\n" + "\n".join(rows) + "\n")
        return path
    return write_weighted(tmp_path, fmt, G)


@pytest.mark.parametrize("fmt", ["graphml", "gml", "json", "csv", "edgelist"])
def test_edge_attributes_round_trip_through_the_reader(tmp_path, fmt):
    """The graph reader keeps every edge's weight and cost, by its two ends, in each format that has them."""
    from robustcheck.io import load_graph

    rng = random.Random(7)
    G = nx.gnp_random_graph(9, 0.4, seed=3, directed=True)
    for u, v in G.edges:
        G.edges[u, v]["weight"] = rng.choice([0.5, 0.25, 0.125, 1.5e-3])
        G.edges[u, v]["cost"] = rng.randrange(1, 20)
    path = write_attributed(tmp_path, fmt, G)
    loaded = load_graph(path)
    kept = {(e.source, e.target): (e.attributes["weight"], e.attributes["cost"]) for e in loaded.edge_data}
    assert kept == {(u, v): (d["weight"], d["cost"]) for u, v, d in G.edges(data=True)}
    assert not any(e.undirected for e in loaded.edge_data)


def test_a_graphml_edge_marked_undirected_weighs_both_arcs(tmp_path):
    path = tmp_path / "mixed.graphml"
    path.write_text('<graphml xmlns="http://graphml.graphdrawing.org/xmlns">'
                    '<key id="w" for="edge" attr.name="weight" attr.type="double"/>'
                    '<graph edgedefault="directed"><node id="a"/><node id="b"/><node id="c"/>'
                    '<edge source="a" target="b" directed="false"><data key="w">0.25</data></edge>'
                    '<edge source="b" target="c"><data key="w">0.5</data></edge></graph></graphml>')
    from robustcheck.io import load_graph

    loaded = load_graph(path)
    D = loaded.digraph
    W = read_weights(D, str(path), "graphml")
    a, b, c = (D.index[x] for x in "abc")
    assert W.incoming[a] == {b: 0.25} and W.incoming[b] == {a: 0.25} and W.incoming[c] == {b: 0.5}


LIMITS = {
    "json": lambda big: json.dumps({"directed": True, "nodes": [{"id": 0}, {"id": 1}],
                                    "edges": [{"source": 0, "target": 1, "weight": 0.5}]}).replace("0.5", big),
    "gml": lambda big: f"graph [ directed 1 node [ id 0 ] node [ id 1 ] edge [ source 0 target 1 weight {big} ] ]",
    "graphml": lambda big: ('<graphml xmlns="http://graphml.graphdrawing.org/xmlns">'
                            '<key id="w" for="edge" attr.name="weight" attr.type="long"/>'
                            '<graph edgedefault="directed"><node id="0"/><node id="1"/>'
                            f'<edge source="0" target="1"><data key="w">{big}</data></edge></graph></graphml>'),
    "edgelist": lambda big: "0 1 {'weight': " + big + "}\n",
}


@pytest.mark.parametrize("fmt", sorted(LIMITS))
def test_a_weights_file_over_the_input_limits_is_refused_as_the_graph_is(tmp_path, fmt):
    """A weight of 5000 digits (beyond the readers' MAX_DIGITS, and beyond an edge list's MAX_DATA): the
    weights are read by the graph reader, so the same one-line error comes back, naming the file."""
    from robustcheck.graph import Digraph
    from robustcheck.io import load_graph

    path = tmp_path / f"big.{fmt}"
    path.write_text(LIMITS[fmt]("7" * 5000))
    with pytest.raises(GraphInputError) as graph_error:
        load_graph(path)
    D = Digraph.from_edges([0, 1], [(0, 1)])
    with pytest.raises(GraphInputError) as weights_error:
        read_weights(D, str(path), fmt)
    assert str(weights_error.value) == str(graph_error.value)
    assert str(path) in str(weights_error.value) and len(str(weights_error.value).splitlines()) == 1


def test_weights_over_the_limits_at_the_command_line(cli, tmp_path):
    path = tmp_path / "big.json"
    path.write_text(LIMITS["json"]("7" * 5000))
    res = cli("simulate", path, "-F", "0", "--weights", "file")
    assert res.code == 2 and "digits" in res.err and len(res.err.strip().splitlines()) == 1
    assert "Traceback" not in res.err
