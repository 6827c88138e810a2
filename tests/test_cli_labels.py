"""The command line's node lists (``--leaders``, ``--set``): labels, integer ranges, errors.

``robustcheck.cli.labels.parse_node_list`` resolves ``a,b,22..28`` against the
labels a graph file gave its nodes.
"""

from __future__ import annotations

import pytest

from robustcheck.cli.labels import parse_node_list
from robustcheck.errors import InvalidParameter
from robustcheck.graph import Digraph


def numbered(labels) -> Digraph:
    labels = list(labels)
    return Digraph.from_edges(labels, list(zip(labels, labels[1:])))


@pytest.mark.parametrize("labels", [range(1, 31), [str(i) for i in range(1, 31)]],
                         ids=["int-labels", "string-labels"])
def test_integer_ranges_select_file_labels(labels):
    D = numbered(labels)
    chosen = parse_node_list(D, "22..28")
    assert chosen == [label for label in D.labels if str(label) in {str(i) for i in range(22, 29)}]
    assert all(type(label) is type(D.labels[0]) for label in chosen)  # the file's labels, not new ones
    assert parse_node_list(D, "30, 1,22..23") == [D.labels[0], D.labels[21], D.labels[22], D.labels[29]]


def test_label_list_resolves_strings_and_keeps_node_order():
    D = numbered(["c", "a", "b"])
    assert parse_node_list(D, "b,c") == ["c", "b"]
    assert parse_node_list(D, "") == []


def test_a_label_containing_dots_is_a_label_not_a_range():
    D = numbered(["x..y", "z"])
    assert parse_node_list(D, "x..y") == ["x..y"]


@pytest.mark.parametrize("text, problem", [
    ("1,99", "'99', which is not a node"),
    ("20..31", "'31', which is not a node"),
    ("5..3", "empty"),
    ("a..3", "not an integer range"),
    ("22..", "not an integer range"),
    ("1,,2", "empty item"),
])
def test_bad_label_lists(text, problem):
    with pytest.raises(InvalidParameter, match=problem):
        parse_node_list(numbered(range(1, 31)), text)


def test_ambiguous_label_is_refused():
    D = numbered([1, "1", 2])
    with pytest.raises(InvalidParameter, match="more than one node label"):
        parse_node_list(D, "1")
    assert parse_node_list(D, "2") == [2]


# -- quoting, label files, range checks, the empty set (issue 13, item 1) ---------------------

def hypercube() -> Digraph:
    """networkx's hypercube: tuple nodes, whose labels (as GraphML writes them) contain commas."""
    import networkx as nx

    G = nx.relabel_nodes(nx.hypercube_graph(3), str)
    return Digraph.from_networkx(G)


def test_quoted_labels_may_contain_commas_and_are_never_ranges():
    D = hypercube()
    assert parse_node_list(D, '"(0, 0, 0)","(1, 1, 1)"') == ["(0, 0, 0)", "(1, 1, 1)"]
    assert parse_node_list(D, ' "(1, 1, 1)" ,  "(0, 0, 0)" ') == ["(0, 0, 0)", "(1, 1, 1)"]  # node order
    dotted = numbered(["1..3", "1", "2", "3", 'say "hi"'])
    assert parse_node_list(dotted, '"1..3"') == ["1..3"]
    assert parse_node_list(dotted, '"say ""hi"""') == ['say "hi"']
    mixed = numbered(range(1, 6))
    assert parse_node_list(mixed, '"2",4..5') == [2, 4, 5]


@pytest.mark.parametrize("text, problem", [
    ('"(0, 0, 0)', "unterminated quote"),
    ('"(0, 0, 0)"x', "unexpected text after the quoted label"),
    ('x"y', "a quote inside the item"),
    ('(0, "0")', "unexpected text after the quoted label '0'"),
    ('"(0, 0, 0)",', "empty item"),
])
def test_bad_quoting(text, problem):
    with pytest.raises(InvalidParameter, match=problem):
        parse_node_list(hypercube(), text)


def test_an_unquoted_label_with_commas_points_at_the_quoting_syntax():
    with pytest.raises(InvalidParameter, match=r"'\(0', which is not a node.*must be quoted.*--leaders-file"):
        parse_node_list(hypercube(), "(0, 0, 0),(1, 1, 1)")


def test_a_huge_range_is_refused_before_it_is_expanded():
    """0..20000000 on a 7-node graph took 1.46 GB before; 0..1000000000 raised MemoryError.

    The range is checked member by member, so at most n + 1 members are ever looked at."""
    import tracemalloc

    D = numbered(range(7))
    tracemalloc.start()
    try:
        for text in ("0..20000000", "0..1000000000", "3..10000000000000000000000"):
            with pytest.raises(InvalidParameter, match="'7', which is not a node"):
                parse_node_list(D, text)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 1_000_000  # bytes: nothing of the range's size was built
    assert parse_node_list(D, "2..6") == [2, 3, 4, 5, 6]


def test_empty_leader_set_is_a_legal_question(cli, tmp_path):
    """docs/definitions.md, *Edge cases*: with L = ∅ strong r-robustness (r >= 1) fails with C = V."""
    path = tmp_path / "k4.edgelist"
    path.write_text("".join(f"{u} {v}\n" for u in range(4) for v in range(4) if u != v))
    res = cli("verify", path, "--property", "strong", "-r", "1", "--leaders", "", "--json")
    assert res.code == 1
    assert res.json()["certificate"] == {"C": [0, 1, 2, 3]} and res.json()["params"]["leaders"] == []
    empty = tmp_path / "none.txt"
    empty.write_text("\n  \n")
    res = cli("verify", path, "--property", "strong", "-r", "1", "--leaders-file", empty, "--json")
    assert res.code == 1 and res.json()["certificate"] == {"C": [0, 1, 2, 3]}


def test_leaders_file_takes_one_literal_label_per_line(cli, tmp_path):
    import networkx as nx

    graph = tmp_path / "hypercube4.graphml"
    nx.write_graphml(nx.hypercube_graph(4), graph)
    listing = tmp_path / "leaders.txt"
    listing.write_text("(0, 0, 0, 0)\n\n  (1, 1, 1, 1)  \n")
    by_file = cli("verify", graph, "--property", "strong", "-r", "3", "--leaders-file", listing, "--json")
    quoted = cli("verify", graph, "--property", "strong", "-r", "3", "--leaders", '"(0, 0, 0, 0)","(1, 1, 1, 1)"',
                 "--json")
    assert by_file.code == quoted.code == 1  # strong 3-robustness needs more than two leaders here
    assert by_file.json()["params"]["leaders"] == quoted.json()["params"]["leaders"] == ["(0, 0, 0, 0)",
                                                                                          "(1, 1, 1, 1)"]
    listing.write_text("(0, 0, 0, 0)\n(9, 9, 9, 9)\n")
    res = cli("verify", graph, "--property", "strong", "-r", "3", "--leaders-file", listing)
    assert res.code == 2 and res.out == ""
    assert "leaders.txt, line 2, names '(9, 9, 9, 9)', which is not a node" in res.err
    assert len(res.err.strip().splitlines()) == 1
    both = cli("verify", graph, "--property", "strong", "-r", "3", "--leaders-file", listing, "--leaders", "")
    assert both.code == 2 and "not allowed with" in both.err
