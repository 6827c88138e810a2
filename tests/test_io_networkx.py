"""Edge lists as networkx writes them: data columns, header lines, % comments and .tsv (issue 21, items 1 and 2).

docs/definitions.md, *Files*: after the two ends of an edge a literal dict
(``nx.write_edgelist``'s default) gives the edge's attributes and a single
number (``nx.write_weighted_edgelist``) its weight; a first line whose two
labels are not integers while every other line's are is a header.
"""

from __future__ import annotations

import json

import networkx as nx
import pytest

from robustcheck.errors import GraphInputError
from robustcheck.io import load_graph
from robustcheck.io.edgelist import MAX_DATA, parse_fast


def arcs(D):
    return {(D.labels[j], D.labels[i]) for i, vs in enumerate(D.in_neighbors) for j in vs}


def edges_of(G):
    return {(u, v) for u, v in G.edges} | {(v, u) for u, v in G.edges}


# -- item 1: data columns ---------------------------------------------------

def test_write_edgelist_default_is_read_with_its_attributes(tmp_path):
    """nx.write_edgelist(G, path) writes '0 1 {'weight': 4}': the graph is karate, the weights are kept."""
    G = nx.karate_club_graph()
    path = tmp_path / "karate.edgelist"
    nx.write_edgelist(G, path)
    assert "{'weight': 4}" in path.read_text()
    loaded = load_graph(path, undirected=True)
    assert loaded.digraph.n == 34 and arcs(loaded.digraph) == edges_of(G)
    assert {(e.source, e.target): e.attributes for e in loaded.edge_data} == {
        (u, v): dict(d) for u, v, d in G.edges(data=True)}
    assert loaded.warnings == () and loaded.notes == ()


def test_empty_dicts_and_several_attributes(tmp_path):
    G = nx.path_graph(4)  # no attributes: networkx writes '0 1 {}'
    path = tmp_path / "path.edgelist"
    nx.write_edgelist(G, path)
    assert path.read_text().splitlines()[0] == "0 1 {}"
    assert arcs(load_graph(path, undirected=True).digraph) == edges_of(G)
    G.add_edge(0, 1, weight=0.5, color="red", cut=True)
    nx.write_edgelist(G, path)
    first = load_graph(path, undirected=True).edge_data[0]
    assert (first.source, first.target, dict(first.attributes)) == (0, 1, {"weight": 0.5, "color": "red", "cut": True})


def test_write_weighted_edgelist_third_column_is_the_weight(tmp_path):
    G = nx.les_miserables_graph()  # string labels, one word each
    path = tmp_path / "lesmis.edgelist"
    nx.write_weighted_edgelist(G, path)
    loaded = load_graph(path, undirected=True)
    assert set(loaded.digraph.labels) == set(G) and arcs(loaded.digraph) == edges_of(G)
    assert {(e.source, e.target): e.attributes["weight"] for e in loaded.edge_data} == {
        (u, v): d["weight"] for u, v, d in G.edges(data=True)}


def test_a_delimited_or_tab_separated_edge_list_with_dicts(tmp_path):
    """Labels with spaces (Davis) need a delimiter; the dict after it may hold that delimiter's neighbours."""
    G = nx.davis_southern_women_graph()
    for k, (u, v) in enumerate(G.edges):
        G.edges[u, v]["weight"] = k
    semicolons = tmp_path / "davis.edgelist"
    nx.write_edgelist(G, semicolons, delimiter=";")
    tabs = tmp_path / "davis.tsv"
    nx.write_edgelist(G, tabs, delimiter="\t")
    for loaded in (load_graph(semicolons, undirected=True, delimiter=";"), load_graph(tabs, undirected=True)):
        assert set(loaded.digraph.labels) == set(G) and arcs(loaded.digraph) == edges_of(G)
        assert sorted(e.attributes["weight"] for e in loaded.edge_data) == list(range(G.number_of_edges()))
    assert load_graph(tabs, undirected=True).format == "tsv"


@pytest.mark.parametrize("column, problem", [
    ("{'weight': [1, 2]}", "the attribute 'weight' is a list"),
    ("{1: 2}", "the key 1"),
    ("[1, 2]", "bad token"),
    ("{'weight': 1", "not a literal dict"),
    ("{'w': __import__('os').getcwd()}", "not a literal dict"),  # never evaluated
    ("{'weight': float('nan')}", "not a literal dict"),
    ("{'weight': 1e999}", "NaN and infinite"),
    ("{'weight': " + "9" * 400 + "}", "beyond any floating-point number"),
    ("{" * 300 + "}" * 300, "not a literal dict"),
    ("{'w': '" + "x" * MAX_DATA + "'}", f"more than the {MAX_DATA}"),
])
def test_bad_data_columns_are_one_line_errors(tmp_path, column, problem):
    path = tmp_path / "g.edgelist"
    path.write_text(f"0 1 {{}}\n1 2 {column}\n")
    with pytest.raises(GraphInputError) as caught:
        load_graph(path)
    message = str(caught.value)
    assert message.startswith(f"{path}: line 2") and problem in message and "\n" not in message


def test_a_third_column_that_is_no_number_is_still_an_error(tmp_path):
    path = tmp_path / "g.edgelist"
    path.write_text("0 1\n1 2 red\n")
    with pytest.raises(GraphInputError, match="line 2: expected 'u v'.*got 3 tokens"):
        load_graph(path)


def test_plain_integer_edge_lists_keep_the_fast_path(tmp_path):
    assert parse_fast("0 1\n1 2\n", False) is not None
    assert parse_fast("0 1 4\n1 2 5\n", False) is None  # a weight column: read by the general path
    path = tmp_path / "g.edgelist"
    path.write_text("0 1 4\n1 2 5\n")
    assert [dict(e.attributes) for e in load_graph(path).edge_data] == [{"weight": 4}, {"weight": 5}]


def test_simulate_reads_file_weights_from_an_edge_list(cli, tmp_path):
    """--weights file on nx.write_edgelist's output: the weights are checked (rows sum to at most 1)."""
    G = nx.complete_graph(4).to_directed()
    nx.set_edge_attributes(G, 0.2, "weight")  # own weight 1 - 3 * 0.2 = 0.4
    path = tmp_path / "k4.edgelist"
    nx.write_edgelist(G, path)
    ok = cli("simulate", path, "-F", "1", "--weights", "file", "--steps", "5", "--json")
    assert ok.code == 0, ok.err
    assert ok.json()["weights"].startswith("fixed") and "smallest 0.2" in ok.json()["weights"]
    nx.set_edge_attributes(G, 0.4, "weight")  # rows sum to 1.2: refused
    nx.write_weighted_edgelist(G, path)
    bad = cli("simulate", path, "-F", "1", "--weights", "file")
    assert bad.code == 2 and "leaving its own value" in bad.err


# -- item 2: headers, % comments --------------------------------------------

def test_a_header_line_is_skipped_with_a_note(tmp_path):
    path = tmp_path / "g.edgelist"
    path.write_text("u v\n0 1\n1 2\n2 0\n")
    loaded = load_graph(path, undirected=True)
    assert loaded.digraph.labels == (0, 1, 2) and loaded.warnings == ()
    assert len(loaded.notes) == 1 and "line 1 'u v' looks like a header" in loaded.notes[0]
    assert str(path) in loaded.notes[0]
    as_data = load_graph(path, undirected=True, header=False)
    assert as_data.digraph.labels == ("u", "v", "0", "1", "2") and as_data.notes == ()
    forced = load_graph(path, undirected=True, header=True)
    assert forced.digraph.labels == (0, 1, 2) and forced.notes == ()


def test_karate_with_a_source_target_header(tmp_path):
    """The issue's case: 34 nodes, not 36, and r(karate) = 1 (it has a node of degree 1)."""
    import robustcheck as rc

    G = nx.karate_club_graph()
    path = tmp_path / "karate.edgelist"
    with open(path, "w") as handle:
        handle.write("# karate\nsource target\n")
    with open(path, "ab") as handle:
        nx.write_edgelist(G, handle, data=False)
    loaded = load_graph(path, undirected=True)
    assert loaded.digraph.n == 34 and "line 2 'source target' looks like a header" in loaded.notes[0]
    assert rc.verify(loaded.digraph, "r-robust", r=1).holds
    assert load_graph(path, undirected=True, header=False).digraph.n == 36


def test_a_possible_header_of_a_file_of_words_is_read_but_named(tmp_path):
    path = tmp_path / "g.edgelist"
    path.write_text("from to\nann bob\nbob cy\n")
    loaded = load_graph(path)
    assert "from" in loaded.digraph.labels and "may be a header" in loaded.notes[0]
    assert load_graph(path, header=True).digraph.labels == ("ann", "bob", "cy")
    assert load_graph(path, header=False).notes == ()
    path.write_text("ann bob\nbob cy\n")  # an ordinary first edge: nothing to say
    assert load_graph(path).notes == ()


def test_a_pandas_tsv_with_a_named_weight_column(tmp_path):
    """A tab-separated edge list with the header df.to_csv(path, sep='\t', index=False) writes, of a
    word-labelled graph: 'source target weight' cannot be an edge (its third field is no number) and its
    labels appear nowhere else: a header."""
    G = nx.les_miserables_graph()
    path = tmp_path / "lesmis.tsv"
    with open(path, "wb") as handle:
        handle.write(b"source\ttarget\tweight\n")
        nx.write_weighted_edgelist(G, handle, delimiter="\t")
    loaded = load_graph(path, undirected=True)
    assert set(loaded.digraph.labels) == set(G) and arcs(loaded.digraph) == edges_of(G)
    assert "line 1 'source\\ttarget\\tweight' looks like a header" in loaded.notes[0]
    assert {(e.source, e.target): e.attributes["weight"] for e in loaded.edge_data} == {
        (u, v): d["weight"] for u, v, d in G.edges(data=True)}


def test_header_flags_apply_only_to_edge_lists(tmp_path):
    path = tmp_path / "g.adjlist"
    nx.write_adjlist(nx.path_graph(3), path)
    with pytest.raises(GraphInputError, match="--header and --no-header apply to edge lists"):
        load_graph(path, header=True)


def test_konect_percent_comments(tmp_path):
    """KONECT's out.* files start with '% sym unweighted' lines; both paths skip them."""
    G = nx.karate_club_graph()
    body = "".join(f"{u + 1} {v + 1}\n" for u, v in G.edges)
    text = f"% sym unweighted\n% {G.number_of_edges()} 34 34\n" + body
    assert parse_fast(text, True) is not None
    path = tmp_path / "out.karate.edges"
    path.write_text(text)
    assert arcs(load_graph(path, undirected=True).digraph) == {(u + 1, v + 1) for u, v in edges_of(G)}
    path.write_text(text.replace("1 2\n", "1 2\n  % an indented comment, with é\n"))
    assert arcs(load_graph(path, undirected=True).digraph) == {(u + 1, v + 1) for u, v in edges_of(G)}


def test_cli_header_note_on_stderr_silenced_by_quiet_and_json(cli, tmp_path):
    path = tmp_path / "g.edgelist"
    path.write_text("u v\n0 1\n1 2\n2 0\n")
    text = cli("verify", path, "--undirected", "--property", "r-robust", "-r", "1")
    assert text.code == 0 and "3 nodes" in text.out
    assert "warning:" in text.err and "looks like a header" in text.err and "looks like" not in text.out
    quiet = cli("verify", path, "--undirected", "--property", "r-robust", "-r", "1", "--quiet")
    assert quiet.code == 0 and "header" not in quiet.err
    as_json = cli("verify", path, "--undirected", "--property", "r-robust", "-r", "1", "--json")
    assert as_json.code == 0 and as_json.err == "" and as_json.json()["graph"]["nodes"] == 3
    forced = cli("verify", path, "--undirected", "--property", "r-robust", "-r", "1", "--no-header", "--json")
    assert forced.code == 1 and forced.json()["graph"]["nodes"] == 5 and forced.json()["graph"]["header"] is False
    saved = tmp_path / "result.json"
    saved.write_text(forced.out)
    replayed = cli("replay", saved, "--json")  # the recorded --no-header reads the same 5 nodes back
    assert replayed.code == 0, replayed.err
    assert json.loads(replayed.out)["replay"]["failure_shown"] is True
