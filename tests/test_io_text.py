"""Text formats as newcomers meet them (issue 13): delimiters, CSV edge lists, and the loader's warnings.

Conventions (docs/definitions.md, *Files*): an edge-list line ``u v`` is the
arc u -> v unless the file is read as undirected; parallel edges collapse
(now with a warning saying how many); labels are kept as in the file.
"""

from __future__ import annotations

import json
import random

import networkx as nx
import numpy as np
import pytest

from robustcheck.errors import GraphInputError
from robustcheck.graph import Digraph
from robustcheck.io import load_graph
from robustcheck.io.reader import DIRECTION_HINT

HINT_LINE = f"robustcheck: hint: {DIRECTION_HINT}\n"


def arcs(D: Digraph) -> set:
    return {(D.labels[j], D.labels[i]) for j, i in D.arcs()}


def nx_arcs(G) -> set:
    G = G.to_directed() if not G.is_directed() else G
    return set(G.edges())


# -- item 2: labels with spaces, --delimiter, CSV --------------------------------------------

def test_davis_adjacency_list_with_spaced_labels_is_misread_by_default_and_warned_about(tmp_path):
    """nx.write_adjlist separates labels with single spaces, so 'Evelyn Jefferson' is two labels:
    48 nodes and 107 edges instead of 32 and 89. The reader cannot know, but it warns."""
    G = nx.davis_southern_women_graph()
    path = tmp_path / "davis.adjlist"
    nx.write_adjlist(G, path)
    loaded = load_graph(path, undirected=True)
    assert (loaded.digraph.n, loaded.digraph.edge_count) == (48, 107)
    [warning] = [w for w in loaded.warnings if "never start a line" in w]
    assert "'Jefferson' on line 4" in warning and "--delimiter" in warning


def test_davis_with_a_delimiter_is_read_exactly(tmp_path):
    G = nx.davis_southern_women_graph()
    for fmt, write in (("adjlist", nx.write_adjlist), ("edgelist", nx.write_edgelist)):
        path = tmp_path / f"davis.{fmt}"
        if fmt == "edgelist":
            write(G, path, delimiter=";", data=False)
        else:
            write(G, path, delimiter=";")
        loaded = load_graph(path, undirected=True, delimiter=";")
        D = loaded.digraph
        assert (D.n, D.edge_count) == (32, 89)
        assert set(D.labels) == set(G.nodes) and arcs(D) == nx_arcs(G)
        assert loaded.warnings == ()


def test_delimited_tokens_are_stripped_and_may_hold_commas(tmp_path):
    path = tmp_path / "tuples.edgelist"
    path.write_text("(0, 0) ; (0, 1)\n(0, 1);(1, 1)   # comment\n(1, 1)\n\n")
    D = load_graph(path, delimiter=";").digraph
    assert D.labels == ("(0, 0)", "(0, 1)", "(1, 1)")
    assert arcs(D) == {("(0, 0)", "(0, 1)"), ("(0, 1)", "(1, 1)")}
    path.write_text("a;;b\n")
    with pytest.raises(GraphInputError, match="line 1: an empty label"):
        load_graph(path, delimiter=";")
    path.write_text("a;b;c\n")
    with pytest.raises(GraphInputError, match="line 1: expected 'u;v'"):
        load_graph(path, delimiter=";")
    path.write_text("1 2\n")
    assert arcs(load_graph(path, delimiter=" ").digraph) == {(1, 2)}  # a space means the default


def test_three_tokens_in_an_edge_list_point_at_the_delimiter(tmp_path):
    path = tmp_path / "davis.edgelist"
    nx.write_edgelist(nx.davis_southern_women_graph(), path, data=False)
    with pytest.raises(GraphInputError, match="got 3 tokens.*pass --delimiter"):
        load_graph(path)


def test_delimiter_is_refused_for_self_describing_formats(tmp_path):
    path = tmp_path / "g.graphml"
    nx.write_graphml(nx.path_graph(3), path)
    with pytest.raises(GraphInputError, match="--delimiter applies to edge lists"):
        load_graph(path, delimiter=";")


def test_csv_edge_list_as_pandas_writes_it(tmp_path):
    """Les Misérables as `df.to_csv()` writes it: an unnamed index column, source, target, weight."""
    G = nx.les_miserables_graph()
    rows = [f"{k},{u},{v},{d['weight']}" for k, (u, v, d) in enumerate(G.edges(data=True))]
    path = tmp_path / "lesmis.csv"
    path.write_text(",source,target,weight\n" + "\n".join(rows) + "\n")
    D = load_graph(path, undirected=True).digraph
    assert (D.n, D.edge_count) == (77, 254) and arcs(D) == nx_arcs(G)


def test_csv_quoting_crlf_isolated_nodes_and_case(tmp_path):
    path = tmp_path / "g.csv"
    path.write_bytes(b'Target,Source,note\r\n"(0, 1)","(0, 0)","x, y"\r\nb,a,\r\n,c,\r\n\r\n')
    D = load_graph(path).digraph
    assert D.labels == ("(0, 0)", "(0, 1)", "a", "b", "c")
    assert arcs(D) == {("(0, 0)", "(0, 1)"), ("a", "b")}  # source -> target, whatever the column order
    assert D.in_degrees[D.index["c"]] == 0  # the empty target declared c


@pytest.mark.parametrize("text, problem", [
    ("from,to\n1,2\n", "has no 'source' and no 'target' column"),
    ("1,2\n3,4\n", "header naming the columns source and target"),
    ("source,target\n1,2,3\n", "line 2: 3 fields, but the header has 2"),
    ("source,target,source\n1,2,3\n", "names the column 'source' twice"),
    ("source,target\n,2\n", "line 2: the source field is empty"),
    ('source,target\n"1,2\n', "not valid CSV"),
])
def test_bad_csv_files_name_the_problem(tmp_path, text, problem):
    path = tmp_path / "g.csv"
    path.write_text(text)
    with pytest.raises(GraphInputError, match=problem):
        load_graph(path)


def test_csv_fast_path_agrees_with_the_general_reader(tmp_path):
    """Integer CSV files with the header source,target take the numpy path; it must give the
    same digraph as the row-by-row reader on every seeded file (duplicates, loops, negative
    labels, CRLF, missing final newline)."""
    from robustcheck.io import csvfile

    rng = random.Random(13)
    fast_used = 0
    for case in range(200):
        rows = [f"{rng.randrange(-5, 12)},{rng.randrange(-5, 12)}" for _ in range(rng.randint(1, 20))]
        newline = rng.choice(["\n", "\r\n"])
        text = "source,target" + newline + newline.join(rows) + (newline if rng.random() < 0.7 else "")
        if rng.random() < 0.15:
            text = text.replace(",", ", ", 1)  # a space in the header: still source,target
        undirected = rng.random() < 0.3
        fast = csvfile._fast(text, ",", undirected)
        general = csvfile.read_csv(str(tmp_path / f"{case}.csv"), text.replace("source", "Source", 1), undirected)
        assert general.index_arcs is not None
        if fast is None:
            continue
        fast_used += 1
        for parsed in (fast, general):
            assert parsed.directed is not undirected
        one = Digraph.from_index_arcs(fast.labels, *fast.index_arcs, directed=not undirected)
        two = Digraph.from_index_arcs(general.labels, *general.index_arcs, directed=not undirected)
        assert one.labels == two.labels and one.in_neighbors == two.in_neighbors, case
    assert fast_used > 150


def test_csv_and_delimiter_through_the_command_line(cli, tmp_path):
    path = tmp_path / "g.csv"
    path.write_text("source\ttarget\nAnn Lee\tBo Li\n")
    res = cli("verify", path, "--delimiter", "tab", "--property", "r-robust", "-r", "1", "--json")
    assert res.code == 0, res.err
    data = res.json()
    assert data["graph"]["format"] == "csv" and data["graph"]["delimiter"] == "\t"
    assert data["graph"]["nodes"] == 2
    bad = cli("verify", path, "--delimiter", "ab", "--property", "r-robust", "-r", "1")
    assert bad.code == 2 and "a delimiter is one character" in bad.err


# -- item 4: duplicates are merged with a warning ---------------------------------------------

def test_duplicate_arcs_are_merged_with_a_warning(tmp_path):
    rng = random.Random(1)
    distinct = [(i, (7 * i + 3) % 50) for i in range(50)]
    lines = distinct + rng.sample(distinct, 30)
    path = tmp_path / "dups.edgelist"
    path.write_text("".join(f"{u} {v}\n" for u, v in lines))
    loaded = load_graph(path)
    assert loaded.digraph.arc_count == 50
    assert loaded.warnings == (f"{path}: merged 30 duplicate arc(s): 80 arcs in the file are 50 distinct arcs "
                               "(a digraph has no parallel arcs)",)


def test_an_edge_and_its_reverse_are_one_undirected_edge(tmp_path):
    path = tmp_path / "both.edgelist"
    path.write_text("a b\nb a\nb c\nc c\n")
    assert load_graph(path).warnings == (f"{path}: dropped 1 self-loop(s); they carry no information for W-MSR",)
    assert load_graph(path, undirected=True).warnings[1] == (
        f"{path}: merged 1 duplicate edge(s): 3 edges in the file are 2 distinct edges (a digraph has no parallel "
        "arcs)")


def test_parallel_edges_of_a_multigraph_file_are_counted(tmp_path):
    G = nx.MultiDiGraph([(0, 1), (0, 1), (1, 2)])
    path = tmp_path / "multi.json"
    path.write_text(json.dumps(nx.node_link_data(G, edges="edges")))
    [warning] = load_graph(path).warnings
    assert "merged 1 duplicate arc(s): 3 arcs in the file are 2 distinct arcs" in warning


# -- item 3: the direction hint ---------------------------------------------------------------

@pytest.fixture
def petersen(tmp_path):
    path = tmp_path / "petersen.edgelist"
    nx.write_edgelist(nx.petersen_graph(), path, data=False)
    return path


def test_an_undirected_file_read_as_directed_is_a_different_graph(petersen):
    """Why the hint exists: Petersen read as directed has s*(1) = 1; as written (undirected), 10."""
    from robustcheck.api import optimize

    assert optimize(load_graph(petersen).digraph, "s", r=1).value == 1
    assert optimize(load_graph(petersen, undirected=True).digraph, "s", r=1).value == 10


def test_direction_hint_in_text_mode_only(cli, petersen, tmp_path):
    R1 = ("--property", "r-robust", "-r", "1")
    assert cli("verify", petersen, *R1).err == HINT_LINE
    assert cli("verify", petersen, *R1, "--json").err == ""
    assert cli("verify", petersen, *R1, "--quiet").err == ""
    assert cli("verify", petersen, *R1, "--undirected").err == ""
    both_ways = tmp_path / "both.edgelist"
    both_ways.write_text("1 2\n2 1\n2 3\n")  # written with directions in mind
    assert cli("verify", both_ways, *R1).err == ""
    graphml = tmp_path / "p.graphml"
    nx.write_graphml(nx.petersen_graph(), graphml)
    assert cli("verify", graphml, *R1).err == ""  # a GraphML file says its direction


def test_direction_hint_on_a_large_file_is_vectorised(tmp_path):
    """The check runs on the numpy arrays: a one-way file of 200,000 arcs gets the hint."""
    from robustcheck.io.reader import direction_hint

    n = 20_000
    path = tmp_path / "big.edgelist"
    rng = np.random.default_rng(0)
    source = rng.integers(0, n, 200_000)
    step = rng.integers(1, n // 2, 200_000)  # j -> j + step mod n with step < n/2: never both ways
    np.savetxt(path, np.column_stack((source, (source + step) % n)), fmt="%d")
    assert direction_hint(load_graph(path)) == DIRECTION_HINT
