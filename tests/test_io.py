"""Graph input and output: every format, direction, labels, leaders, cleaning, round-trips.

The conventions tested here are those of docs/definitions.md, *Graphs*
(u v is u -> v, self-loops dropped with a warning, parallel edges collapse,
labels kept as in the file) and the format notes in ``robustcheck/io/__init__.py``.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from conftest import random_cases, random_digraph

from robustcheck.errors import GraphInputError, InvalidParameter
from robustcheck.graph import Digraph
from robustcheck.io import detect_format, load_graph, write_graph

DATA = Path(__file__).parent / "data"

#: The arcs of tests/data/sample.* (node 6 is isolated).
SAMPLE_ARCS = {(1, 2), (2, 3), (3, 1), (3, 4), (4, 5), (5, 4)}


def label_arcs(D: Digraph) -> set[tuple]:
    """The arc set by label: (u, v) means u -> v."""
    return {(D.labels[j], D.labels[i]) for j, i in D.arcs()}


@pytest.mark.parametrize("name", ["sample.edgelist", "sample.adjlist", "sample.json", "sample_links.json",
                                  "sample.graphml", "sample.gml"])
def test_every_format_reads_the_same_digraph(name):
    loaded = load_graph(DATA / name)
    D = loaded.digraph
    assert D.labels == (1, 2, 3, 4, 5, 6)  # file order, integer labels
    assert label_arcs(D) == SAMPLE_ARCS
    assert D.directed
    assert loaded.warnings == ()
    assert loaded.leaders is None


@pytest.mark.parametrize("name, fmt", [("a.json", "json"), ("a.graphml", "graphml"), ("a.XML", "graphml"),
                                       ("a.gml", "gml"), ("a.edgelist", "edgelist"), ("a.edges", "edgelist"),
                                       ("a.txt", "edgelist"), ("a.adjlist", "adjlist"), ("a.adj", "adjlist")])
def test_format_from_extension(name, fmt):
    assert detect_format(name) == fmt


def test_unknown_extension_and_unknown_format_name_the_file():
    with pytest.raises(GraphInputError, match=r"graph\.unknownext.*--format"):
        load_graph(DATA / "graph.unknownext")
    with pytest.raises(GraphInputError, match="unknown format 'pajek'"):
        load_graph(DATA / "sample.edgelist", "pajek")


def test_explicit_format_overrides_extension():
    D = load_graph(DATA / "graph.unknownext", "edgelist").digraph
    assert label_arcs(D) == {(1, 2), (2, 1)}


def test_edge_list_is_directed_unless_undirected(tmp_path):
    path = tmp_path / "path.edgelist"
    path.write_text("a b\nb c\n")
    D = load_graph(path).digraph
    assert label_arcs(D) == {("a", "b"), ("b", "c")}  # u v is u -> v (docs/definitions.md)
    assert (D.directed, D.edge_count) == (True, 2)
    U = load_graph(path, undirected=True).digraph
    assert label_arcs(U) == {("a", "b"), ("b", "a"), ("b", "c"), ("c", "b")}
    assert (U.directed, U.edge_count, U.arc_count) == (False, 2, 4)


def test_adjacency_list_undirected(tmp_path):
    path = tmp_path / "star.adjlist"
    path.write_text("0 1 2 3\n")
    U = load_graph(path, undirected=True).digraph
    assert label_arcs(U) == {(0, k) for k in (1, 2, 3)} | {(k, 0) for k in (1, 2, 3)}


def test_edge_list_comments_and_isolated_nodes(tmp_path):
    path = tmp_path / "g.edgelist"
    path.write_text("# header\n\n1 2   # trailing comment\n  7\n2 1\n")
    D = load_graph(path).digraph
    assert D.labels == (1, 2, 7)
    assert D.in_degrees[D.index[7]] == 0 and not D.out_neighbors[D.index[7]]


@pytest.mark.parametrize("name", ["undirected.gml", "undirected.graphml"])
def test_self_describing_undirected_files(name):
    D = load_graph(DATA / name).digraph
    assert not D.directed
    assert label_arcs(D) == {("a", "b"), ("b", "a"), ("b", "c"), ("c", "b")}
    # --undirected agrees with what the file says, so it is accepted.
    assert label_arcs(load_graph(DATA / name, undirected=True).digraph) == label_arcs(D)


@pytest.mark.parametrize("name", ["sample.json", "sample.graphml", "sample.gml"])
def test_undirected_flag_on_a_directed_file_is_an_error(name):
    with pytest.raises(GraphInputError, match="declares a directed graph"):
        load_graph(DATA / name, undirected=True)


def test_graphml_edge_may_override_edgedefault():
    # a -> b is directed by edgedefault; b - c says directed="false": both arcs.
    D = load_graph(DATA / "mixed.graphml").digraph
    assert D.directed
    assert label_arcs(D) == {("a", "b"), ("b", "c"), ("c", "b")}


def test_graphml_without_edgedefault_reads_like_an_edge_list(tmp_path):
    path = tmp_path / "g.graphml"
    path.write_text('<graphml xmlns="http://graphml.graphdrawing.org/xmlns"><graph>'
                    '<node id="p"/><node id="q"/><edge source="p" target="q"/></graph></graphml>')
    loaded = load_graph(path)
    assert label_arcs(loaded.digraph) == {("p", "q")} and loaded.digraph.directed
    assert len(loaded.warnings) == 1 and "edgedefault" in loaded.warnings[0] and str(path) in loaded.warnings[0]
    assert not load_graph(path, undirected=True).digraph.directed


def test_graphml_explicitly_directed_edge_refuses_undirected(tmp_path):
    path = tmp_path / "g.graphml"
    path.write_text('<graphml xmlns="http://graphml.graphdrawing.org/xmlns"><graph>'
                    '<node id="p"/><node id="q"/><edge source="p" target="q" directed="true"/></graph></graphml>')
    with pytest.raises(GraphInputError, match="declares a directed graph"):
        load_graph(path, undirected=True)


@pytest.mark.parametrize("line", ["1 [2]", '"1" 2', "1{ 2 3", "1 2, 3", "1 2 3,"])
def test_quoting_and_broken_data_columns_are_bad_tokens(tmp_path, line):
    path = tmp_path / "g.edgelist"
    path.write_text(f"0 1\n{line}\n")
    with pytest.raises(GraphInputError, match="line 2: bad token"):
        load_graph(path)


def test_apostrophe_is_part_of_a_label(tmp_path):
    path = tmp_path / "g.edgelist"
    path.write_text("o'hara smith\n")
    assert load_graph(path).digraph.labels == ("o'hara", "smith")


def test_json_without_directed_reads_like_an_edge_list():
    loaded = load_graph(DATA / "no_direction.json")
    assert label_arcs(loaded.digraph) == {("a", "b")} and loaded.digraph.directed
    assert len(loaded.warnings) == 1 and "'directed'" in loaded.warnings[0]
    undirected = load_graph(DATA / "no_direction.json", undirected=True).digraph
    assert label_arcs(undirected) == {("a", "b"), ("b", "a")} and not undirected.directed


def test_gml_without_directed_is_undirected(tmp_path):
    # The GML specification's default is "directed 0".
    path = tmp_path / "g.gml"
    path.write_text('graph [ node [ id 0 label "a" ] node [ id 1 label "b" ] edge [ source 0 target 1 ] ]')
    D = load_graph(path).digraph
    assert not D.directed and label_arcs(D) == {("a", "b"), ("b", "a")}


def test_gml_uses_labels_when_every_node_has_a_distinct_one():
    assert load_graph(DATA / "leaders.gml").digraph.labels == ("x", "y", "z")
    # GML labels are text; "1".."6" are all integers, so they become ints.
    assert load_graph(DATA / "sample.gml").digraph.labels == (1, 2, 3, 4, 5, 6)


def test_gml_falls_back_to_ids():
    D = load_graph(DATA / "ids_only.gml").digraph
    assert D.labels == (10, 20, 30)
    assert label_arcs(D) == {(10, 20), (20, 30)}


def test_gml_repeated_labels_fall_back_to_ids_with_a_warning(tmp_path):
    path = tmp_path / "g.gml"
    path.write_text('graph [ directed 1 node [ id 0 label "a" ] node [ id 1 label "a" ] '
                    'edge [ source 0 target 1 ] ]')
    loaded = load_graph(path)
    assert loaded.digraph.labels == (0, 1)
    assert len(loaded.warnings) == 1 and "GML id" in loaded.warnings[0]


def test_parallel_edges_collapse():
    # docs/definitions.md: parallel edges collapse into one (networkx alone rejects them in GML).
    D = load_graph(DATA / "parallel.gml").digraph
    assert label_arcs(D) == {("a", "b"), ("b", "a")}
    assert D.arc_count == 2


def test_parallel_edges_collapse_in_text_formats(tmp_path):
    path = tmp_path / "g.edgelist"
    path.write_text("1 2\n1 2\n1 2\n")
    assert load_graph(path).digraph.arc_count == 1


def test_self_loops_are_dropped_with_one_warning_naming_the_file():
    loaded = load_graph(DATA / "self_loops.edgelist")
    assert label_arcs(loaded.digraph) == {(1, 2), (2, 1)}
    assert len(loaded.warnings) == 1
    assert str(DATA / "self_loops.edgelist") in loaded.warnings[0] and "2 self-loop" in loaded.warnings[0]


def test_undirected_self_loop_counts_once(tmp_path):
    path = tmp_path / "g.graphml"
    path.write_text('<graphml xmlns="http://graphml.graphdrawing.org/xmlns"><graph edgedefault="undirected">'
                    '<node id="a"/><node id="b"/><edge source="a" target="a"/><edge source="a" target="b"/>'
                    '</graph></graphml>')
    loaded = load_graph(path)
    assert label_arcs(loaded.digraph) == {("a", "b"), ("b", "a")}
    assert "1 self-loop" in loaded.warnings[0]


@pytest.mark.parametrize("text, labels", [
    ("1 2\n2 3\n", (1, 2, 3)),
    ("-1 0\n", (-1, 0)),
    ("1 a\n", ("1", "a")),  # one non-integer keeps every label as text
    ("01 1\n", ("01", "1")),  # "01" is not canonical, so the file is not integer-labelled
    ("x y\n", ("x", "y")),
])
def test_integer_labels_are_all_or_nothing(tmp_path, text, labels):
    path = tmp_path / "g.edgelist"
    path.write_text(text)
    assert load_graph(path).digraph.labels == labels


def test_json_ids_keep_their_type(tmp_path):
    path = tmp_path / "g.json"
    path.write_text('{"directed": true, "nodes": [{"id": "1"}, {"id": 2}], "edges": [{"source": "1", "target": 2}]}')
    D = load_graph(path).digraph
    assert D.labels == ("1", 2)


def test_byte_order_mark_is_not_part_of_a_label(tmp_path):
    path = tmp_path / "g.edgelist"
    path.write_bytes("\ufeff1 2\n".encode("utf-8"))
    assert load_graph(path).digraph.labels == (1, 2)


@pytest.mark.parametrize("name", ["leaders.graphml", "leaders.json", "leaders.gml"])
def test_leaders_from_the_boolean_node_attribute(name):
    loaded = load_graph(DATA / name)
    assert loaded.leaders == ("x", "z")
    assert label_arcs(loaded.digraph) == {("x", "y"), ("z", "y"), ("y", "x")}


def test_leader_attribute_must_be_boolean():
    with pytest.raises(GraphInputError, match="leader = 'maybe'"):
        load_graph(DATA / "bad_leader.graphml")


def test_graph_attributes_are_kept():
    assert load_graph(DATA / "sample.graphml").attributes["name"] == "sample"
    assert load_graph(DATA / "sample.json").attributes["name"] == "sample"
    assert load_graph(DATA / "sample.gml").attributes["name"] == "sample"


def test_paper_instance_reads_with_its_numbering():
    # docs/definitions.md: instance files that reproduce the paper keep the 1..n numbering.
    loaded = load_graph(Path(__file__).parent.parent / "instances" / "paper" / "fig2_n30_k15.graphml")
    assert loaded.digraph.labels == tuple(range(1, 31))
    assert loaded.leaders == tuple(range(22, 29))


# -- bad input ----------------------------------------------------------------

@pytest.mark.parametrize("name, problem", [
    ("nope.json", "no such file"),
    ("bad.json", "malformed JSON at line"),
    ("bad.graphml", "malformed XML"),
    ("bad.gml", "malformed GML"),
    ("three_tokens.edgelist", "line 2: expected 'u v'"),
    ("bad_token.edgelist", "line 2: bad token '2,3'"),
    ("missing_node.json", "missing node"),
    ("missing_node.graphml", "missing node"),
    ("missing_node.gml", "missing node"),
    ("no_nodes.json", "empty"),
    ("comments_only.edgelist", "empty"),
    ("graph.unknownext", "cannot tell the format"),
])
def test_bad_files_raise_one_line_errors_naming_the_file(name, problem):
    path = DATA / name
    with pytest.raises(GraphInputError) as caught:
        load_graph(path)
    message = str(caught.value)
    assert message.startswith(f"{path}: ")
    assert problem in message
    assert "\n" not in message


def test_a_directory_is_not_a_graph_file():
    with pytest.raises(GraphInputError, match="is a directory"):
        load_graph(DATA)


@pytest.mark.parametrize("text, problem", [
    ('[1, 2]', "not a node-link JSON graph"),
    ('{"directed": true, "nodes": [{"id": 1}], "edges": [], "links": []}', "both 'edges' and 'links'"),
    ('{"directed": true, "nodes": [{"name": 1}]}', "has no 'id'"),
    ('{"directed": true, "nodes": [{"id": [1]}]}', "not a string or number"),
    ('{"directed": true, "nodes": [{"id": 1}, {"id": 1}]}', "declared twice"),
    ('{"directed": true, "nodes": [{"id": 1}], "edges": [{"source": [1], "target": 1}]}', "missing node"),
    ('{"directed": true, "nodes": [{"id": 1}], "edges": [{"source": 1}]}', "needs 'source' and 'target'"),
    ('{"directed": "yes", "nodes": [{"id": 1}]}', "'directed' must be true or false"),
])
def test_malformed_node_link_json(tmp_path, text, problem):
    path = tmp_path / "g.json"
    path.write_text(text)
    with pytest.raises(GraphInputError, match=problem):
        load_graph(path)


@pytest.mark.parametrize("body, problem", [
    ('<graph edgedefault="directed"><node/></graph>', "has no id"),
    ('<graph edgedefault="directed"><node id="a"/><node id="a"/></graph>', "declared twice"),
    ('<graph edgedefault="sideways"><node id="a"/></graph>', "edgedefault must be"),
    ('<graph edgedefault="directed"><node id="a"><data key="zz">1</data></node></graph>', "undeclared key"),
    ('<graph edgedefault="directed"><node id="a"/><hyperedge/></graph>', "hyperedges"),
    ('<graph edgedefault="directed"/><graph edgedefault="directed"/>', "exactly one <graph>"),
])
def test_malformed_graphml(tmp_path, body, problem):
    path = tmp_path / "g.graphml"
    path.write_text(f'<graphml xmlns="http://graphml.graphdrawing.org/xmlns">{body}</graphml>')
    with pytest.raises(GraphInputError, match=problem):
        load_graph(path)


def test_xml_that_is_not_graphml(tmp_path):
    path = tmp_path / "g.xml"
    path.write_text("<svg></svg>")
    with pytest.raises(GraphInputError, match="not GraphML"):
        load_graph(path)


def test_binary_file_is_not_text(tmp_path):
    path = tmp_path / "g.edgelist"
    path.write_bytes(b"\xff\xfe\x00\x01")
    with pytest.raises(GraphInputError, match="not UTF-8"):
        load_graph(path)


# -- writing and round-trips -----------------------------------------------------

def round_trip_cases():
    yield "paper-numbered", Digraph.from_edges(range(1, 6), [(1, 2), (2, 3), (3, 1), (4, 5)]), [2, 4]
    yield "string labels", Digraph.from_edges(["a", "b", "c"], [("a", "b"), ("c", "b")]), []
    yield "undirected", Digraph.from_edges(["p", "q", "r"], [("p", "q"), ("q", "r")], directed=False), ["q"]
    yield "no leaders", Digraph.from_edges([0, 1], [(0, 1)]), None
    for n, p, seed in random_cases(6, 9, seed=41):
        yield f"random n={n} p={p}", random_digraph(n, p, seed), list(range(0, n, 3))


ROUND_TRIPS = list(round_trip_cases())


@pytest.mark.parametrize("suffix", [".graphml", ".json"])
@pytest.mark.parametrize("name, D, leaders", ROUND_TRIPS, ids=[case[0] for case in ROUND_TRIPS])
def test_write_then_read_is_identical(tmp_path, suffix, name, D, leaders):
    attributes = {"name": name, "n": D.n, "density": 0.5, "shipped": True}
    path = tmp_path / f"g{suffix}"
    write_graph(D, path, attributes=attributes, leaders=leaders)
    loaded = load_graph(path)
    E = loaded.digraph
    assert E.labels == D.labels
    assert E.in_neighbors == D.in_neighbors
    assert E.directed == D.directed
    assert loaded.leaders == (None if leaders is None else tuple(v for v in D.labels if v in leaders))
    assert dict(loaded.attributes) == attributes
    assert loaded.warnings == ()


def test_write_never_overwrites_without_permission(tmp_path):
    D = Digraph.from_edges([1, 2], [(1, 2)])
    path = tmp_path / "g.json"
    path.write_text("precious")
    with pytest.raises(GraphInputError, match="already exists"):
        write_graph(D, path)
    assert path.read_text() == "precious"
    write_graph(D, path, overwrite=True)
    assert label_arcs(load_graph(path).digraph) == {(1, 2)}


def test_write_leaves_no_partial_file_and_no_temporary(tmp_path, monkeypatch):
    """A failure while writing keeps the old file whole (or leaves none) and removes the temporary."""
    D = Digraph.from_edges([1, 2], [(1, 2)])
    path = tmp_path / "g.json"
    path.write_text("precious")

    def broken_fdopen(descriptor, *args, **kwargs):
        os.close(descriptor)
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "fdopen", broken_fdopen)
    with pytest.raises(GraphInputError, match=r"g\.json: cannot be written: No space left on device"):
        write_graph(D, path, overwrite=True)
    with pytest.raises(GraphInputError, match="cannot be written"):
        write_graph(D, tmp_path / "new.json")
    monkeypatch.undo()
    assert path.read_text() == "precious"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["g.json"]
    write_graph(D, tmp_path / "new.json")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["g.json", "new.json"]


def test_write_keeps_the_mode_of_a_replaced_file(tmp_path):
    D = Digraph.from_edges([1, 2], [(1, 2)])
    path = tmp_path / "g.graphml"
    path.write_text("old")
    path.chmod(0o640)
    write_graph(D, path, overwrite=True)
    assert path.stat().st_mode & 0o777 == 0o640
    assert label_arcs(load_graph(path).digraph) == {(1, 2)}


def test_write_refuses_to_replace_a_read_only_file(tmp_path, monkeypatch):
    """Writing in place failed on a file we may not write; replacing it must fail the same way.
    (Simulated with os.access, since the tests may run as root.)"""
    D = Digraph.from_edges([1, 2], [(1, 2)])
    path = tmp_path / "g.json"
    path.write_text("precious")
    monkeypatch.setattr(os, "access", lambda p, mode: not (mode & os.W_OK and os.fspath(p) == str(path)))
    with pytest.raises(GraphInputError, match="g\\.json: cannot be written: Permission denied"):
        write_graph(D, path, overwrite=True)
    assert path.read_text() == "precious"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["g.json"]


@pytest.mark.parametrize("overwrite", [False, True])
@pytest.mark.parametrize("dangling", [False, True], ids=["to-a-file", "dangling"])
def test_write_never_follows_or_replaces_a_symlink(tmp_path, overwrite, dangling):
    D = Digraph.from_edges([1, 2], [(1, 2)])
    target = tmp_path / "target.json"
    if not dangling:
        target.write_text("precious")
    link = tmp_path / "link.json"
    link.symlink_to(target)
    with pytest.raises(GraphInputError, match=r"link\.json: is a symbolic link"):
        write_graph(D, link, overwrite=overwrite)
    assert link.is_symlink()
    assert target.exists() is not dangling and (dangling or target.read_text() == "precious")
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(["link.json"] + ([] if dangling else ["target.json"]))


def test_write_into_a_missing_directory_names_the_file(tmp_path):
    D = Digraph.from_edges([1, 2], [(1, 2)])
    with pytest.raises(GraphInputError, match=r"nowhere.*g\.json: cannot be written: No such file"):
        write_graph(D, tmp_path / "nowhere" / "g.json")


def test_write_refuses_unsupported_formats_and_values(tmp_path):
    D = Digraph.from_edges([1, 2], [(1, 2)])
    with pytest.raises(GraphInputError, match="writing gml is not supported"):
        write_graph(D, tmp_path / "g.gml")
    with pytest.raises(GraphInputError, match="cannot write as GraphML"):
        write_graph(D, tmp_path / "g.graphml", attributes={"tags": [1, 2]})
    assert not (tmp_path / "g.graphml").exists()  # nothing half-written
    with pytest.raises(InvalidParameter, match="not nodes"):
        write_graph(D, tmp_path / "h.json", leaders=[3])
