"""What the text outputs say (issue 13, item 7): counts, orders, and the (r,s) condition (c).

Sets are printed in the file's node order (docs/definitions.md, *Files*),
whatever order a certificate lists them in; an (r,s) failure shows
|X_S1^r| + |X_S2^r| against s (docs/definitions.md, *(r,s)-robustness*).
"""

from __future__ import annotations

import dataclasses
import re

import networkx as nx
from conftest import INSTANCES

from robustcheck.api import verify
from robustcheck.cli.text import format_result, graph_line
from robustcheck.io import load_graph

EXAMPLE = INSTANCES / "paper" / "example_n10_k7.graphml"


def test_counts_agree_in_number():
    assert graph_line({"file": "g", "nodes": 1, "edges": 0, "directed": False}) == "graph: g (1 node, 0 edges, undirected)"
    assert graph_line({"file": "g", "nodes": 2, "edges": 1, "directed": True}) == "graph: g (2 nodes, 1 edge, directed)"


def test_rs_failure_shows_condition_c():
    """(4,9)-robustness of the paper's example fails; each member says whether it is in X_S^r,
    and |X_S1^r| + |X_S2^r| is compared with s, recomputed here from the definition."""
    D = load_graph(EXAMPLE).digraph
    result = verify(D, "rs-robust", r=4, s=9)
    text = format_result(result, D)
    counts = []
    for key in ("S1", "S2"):
        S = D.resolve(result.certificate[key], key)
        counts.append(sum(1 for i in S if len(D.in_neighbors[i] - S) >= 4))
    assert f"|X_S1^r| + |X_S2^r| = {counts[0]} + {counts[1]} = {sum(counts)} < s = 9" in text
    assert text.count("(in X_S1^r)") == counts[0] and text.count("(in X_S2^r)") == counts[1]


def test_sets_are_printed_in_node_order_whatever_the_certificate_order():
    G = nx.petersen_graph()
    D = load_graph_from_edges(G)
    result = verify(D, "r-robust", r=2)
    shuffled = {key: list(reversed(value)) for key, value in result.certificate.items()}
    text = format_result(dataclasses.replace(result, certificate=shuffled), D)
    for key in ("S1", "S2"):
        printed = re.search(rf"  {key} = \{{([^}}]*)\}}", text).group(1).split(", ")
        assert [int(x) for x in printed] == sorted((int(x) for x in printed), key=D.labels.index)


def load_graph_from_edges(G):
    from robustcheck.graph import Digraph

    order = [0, 5, 1, 6, 2, 7, 3, 8, 4, 9]  # a node order that is not sorted
    return Digraph.from_edges(order, list(G.edges), directed=False)


def test_simulation_without_leaders_says_what_it_measured(cli, tmp_path):
    path = tmp_path / "k4.graphml"
    nx.write_graphml(nx.complete_graph(4), path)
    res = cli("simulate", path, "-F", "0", "--steps", "50")
    assert res.code == 0
    assert "none" not in res.out.replace("(none)", "") and "never" not in res.out
    assert "no leaders, so no x_r" in res.out and "within 0.001 of consensus from step" in res.out
    line = tmp_path / "p6.graphml"
    nx.write_graphml(nx.path_graph(6), line)
    slow = cli("simulate", line, "-F", "0", "--steps", "1", "--tol", "1e-12")
    assert "not within 1e-12 of consensus at the final step" in slow.out


def test_replay_without_leaders_says_no_x_r(cli):
    res = cli("verify", EXAMPLE, "--property", "r-robust", "-r", "5", "--replay", "--steps", "20")
    assert res.code == 1
    replay_line = next(line for line in res.out.splitlines() if line.startswith("  20 steps"))
    assert "no leaders (no x_r)" in replay_line and "none" not in replay_line and "never" not in replay_line
