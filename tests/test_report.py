"""Reports: the node-by-node explanation, the files, determinism and the directory rule.

The explanation is checked for meaning: on seeded random digraphs every count
in a table is recomputed here from the arcs (not through the report code) and
compared with the threshold of the definition (docs/definitions.md: S is
r-reachable iff some i in S has |V_i \\ S| >= r; X_S^r; the two TLF
conditions; the order certificates of robustcheck.definitions).
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys

import pytest
from conftest import ROOT, random_cases, random_digraph

from robustcheck import definitions as defs
from robustcheck.api import verify
from robustcheck.errors import InvalidParameter
from robustcheck.families import circulant
from robustcheck.graph import Digraph
from robustcheck.io import write_graph
from robustcheck.report import MANIFEST, explain, render_report, write_report
from robustcheck.report.explain import resolve_labels
from robustcheck.report.figures import MATRIX_THRESHOLD, graph_figure, node_order

EXAMPLE = ROOT / "instances" / "paper" / "example_n10_k7.graphml"


def outside(D: Digraph, label, members_labels) -> set:
    """Labels of the in-neighbours of ``label`` outside the set, straight from the arc list."""
    members = set(members_labels)
    return {D.labels[j] for j, i in D.arcs() if D.labels[i] == label and D.labels[j] not in members}


def failing(D: Digraph, property_name: str, **params):
    """The first failing level of ``property_name`` on D (r, or F), by the naive engine."""
    key = "F" if property_name == "tlf" else "r"
    for level in range(1, D.n + 1):
        result = verify(D, property_name, engine="naive", **{key: level}, **params)
        if result.verdict.value == "fails":
            return result.to_dict()
    return None


def greedy_order(D: Digraph, property_name: str, parameter: int, leaders: frozenset[int]):
    """An order certificate built here by the greedy rule, or None when the greedy rule gets stuck."""
    placed, order, rest = set(leaders), [], set(range(D.n)) - set(leaders)
    while rest:
        def supported(i):
            if property_name == "strong":
                return len(D.in_neighbors[i] & placed) >= parameter
            return len(D.in_neighbors[i] & leaders) >= parameter + 1 or len(D.in_neighbors[i] & placed) >= 2 * parameter + 1
        chosen = next((i for i in sorted(rest) if supported(i)), None)
        if chosen is None:
            return None
        order.append(chosen)
        placed.add(chosen)
        rest.remove(chosen)
    return order


CASES = list(random_cases(14, 8, seed=606, n_min=3))


@pytest.mark.parametrize("n,p,seed", CASES)
def test_robust_counterexample_rows_recount(n, p, seed):
    """Each node row of S1 and S2 lists exactly its in-neighbours outside its set, all fewer than r."""
    D = random_digraph(n, p, seed)
    result = failing(D, "r-robust")
    assert result is not None  # no digraph with n >= 2 is (ceil(n/2)+1)-robust
    r = result["params"]["r"]
    explanation = explain(result, D)
    assert [block.name for block in explanation.sets] == ["S1", "S2"]
    for block in explanation.sets:
        assert list(block.members) == result["certificate"][block.name]
        assert [row.label for row in block.rows] == list(block.members)
        for row in block.rows:
            assert set(row.neighbours) == outside(D, row.label, block.members)
            assert row.count == len(row.neighbours) < r and row.threshold == r and not row.meets


@pytest.mark.parametrize("n,p,seed", CASES[:8])
def test_rs_counterexample_conditions(n, p, seed):
    """For (r,s): X_S^r membership per node, and the conclusion states (a), (b), (c) with the right numbers."""
    D = random_digraph(n, p, seed)
    r_fail = failing(D, "r-robust")["params"]["r"]
    # one level below r(D)+1 when D is not (r, n)-robust there, else at r(D)+1 (not r-robust, so not (r, n)-robust)
    r, result = next((level, found) for level in (max(1, r_fail - 1), r_fail)
                     if (found := verify(D, "rs-robust", r=level, s=n, engine="naive").to_dict())["verdict"] == "fails")
    explanation = explain(result, D)
    sizes = []
    for block in explanation.sets:
        members = set(block.members)
        X = {label for label in members if len(outside(D, label, members)) >= r}
        assert {row.label for row in block.rows if row.meets} == X
        assert len(X) < len(members)  # (a) / (b) fail
        sizes.append((len(X), len(members)))
    assert sizes[0][0] + sizes[1][0] < n  # (c) fails
    text = "\n".join(explanation.conclusion)
    assert f"(a) fails: |X_S1^{r}| = {sizes[0][0]} ≠ |S1| = {sizes[0][1]}" in text
    assert f"(c) fails: |X_S1^{r}| + |X_S2^{r}| = {sizes[0][0] + sizes[1][0]} < s = {n}" in text


@pytest.mark.parametrize("n,p,seed", CASES[:10])
@pytest.mark.parametrize("property_name", ["strong", "tlf"])
def test_follower_set_rows(n, p, seed, property_name):
    """strong: outside count < r per node of C; tlf: leader count < F+1 and outside count < 2F+1."""
    D = random_digraph(n, p, seed)
    leaders = list(D.labels[: max(1, n // 3)])
    result = failing(D, property_name, leaders=leaders)
    if result is None:
        pytest.skip("holds at every level")
    explanation = explain(result, D)
    (block,) = explanation.sets
    assert list(block.members) == result["certificate"]["C"] and not set(block.members) & set(leaders)
    level = result["params"]["F" if property_name == "tlf" else "r"]
    for row in block.rows:
        assert set(row.neighbours) == outside(D, row.label, block.members)
        if property_name == "strong":
            assert row.count < level == row.threshold
        else:
            fed = {D.labels[j] for j, i in D.arcs() if D.labels[i] == row.label and D.labels[j] in leaders}
            assert set(row.leader_neighbours) == fed and row.leader_count == len(fed) < level + 1
            assert row.count < 2 * level + 1 == row.threshold


@pytest.mark.parametrize("n,p,seed", [case for case in CASES if case[1] >= 0.55][:6])
@pytest.mark.parametrize("property_name", ["strong", "tlf"])
def test_order_certificate_rows(n, p, seed, property_name):
    """An order certificate: each node's supporting in-neighbours are leaders or earlier nodes, enough of them."""
    D = random_digraph(n, p, seed)
    L = frozenset(range(max(1, n // 2)))
    parameter = 1 if property_name == "strong" else 0
    order = greedy_order(D, property_name, parameter, L)
    if order is None:
        pytest.skip("the greedy rule finds no order on this graph")
    key = "r" if property_name == "strong" else "F"
    result = {"property": property_name, "params": {key: parameter, "leaders": D.label_list(L)}, "verdict": "holds",
              "certificate": {"order": [D.labels[i] for i in order]}, "engine": "hand", "seconds": 0.0,
              "graph": D.summary()}
    explanation = explain(result, D)
    assert explanation.kind == "order"
    (block,) = explanation.sets
    earlier = set(D.label_list(L))
    for row, i in zip(block.rows, order):
        assert row.label == D.labels[i]
        assert set(row.neighbours) == {D.labels[j] for j in D.in_neighbors[i]} & earlier
        assert row.meets
        earlier.add(row.label)


def test_wrong_certificate_is_refused():
    """A report never explains a 'counterexample' that is not one (e.g. the graph changed)."""
    D = circulant(10, 7)
    result = verify(D, "r-robust", r=5).to_dict()
    assert result["verdict"] == "fails"
    bad = dict(result, params={"r": 3})  # the same sets do not refute 3-robustness
    assert defs.is_robust_counterexample(D, 3, D.indices(result["certificate"]["S1"]),
                                         D.indices(result["certificate"]["S2"])) is False
    with pytest.raises(InvalidParameter, match="does not check"):
        explain(bad, D)
    with pytest.raises(InvalidParameter, match="which is not a node of the graph"):
        explain(dict(result, certificate={"S1": [99], "S2": [1]}), D)


def test_labels_read_back_from_json_as_strings():
    """JSON object keys turn integer labels into strings; they still resolve to the graph's labels."""
    D = circulant(6, 2)
    assert resolve_labels(D, ["3", 4], "x") == [3, 4]
    named = Digraph.from_edges(["a", "1"], [("a", "1")])
    assert resolve_labels(named, ["1", "a"], "x") == ["1", "a"]


# -- the files -----------------------------------------------------------------

def replay_dict(D: Digraph, adversaries, leaders) -> dict:
    """A replay object in the simulator's contract, built by hand."""
    steps = list(range(0, 21, 2))
    values, x = [], [float(k) for k in range(D.n)]
    for _ in steps:
        values.append(list(x))
        x = [10.0 if D.labels[k] in leaders else (40.0 if D.labels[k] in adversaries else 0.5 * v + 5.0)
             for k, v in enumerate(x)]
    roles = {str(label): "leader" if label in leaders else "adversary" if label in adversaries else "normal"
             for label in D.labels}
    return {"attack": "F-local constant", "F": 1, "adversaries": list(adversaries), "behavior": "constant",
            "leaders": list(leaders), "reference": [[0, 10.0]], "steps": 20,
            "measured": {"final_spread": 0.125, "max_error": 0.25, "converged_step": 14, "in_hull": True},
            "failure_shown": True, "failure": "agent 3 is pulled away from the reference",
            "trajectory": {"steps": steps, "agents": list(D.labels), "values": values, "roles": roles}}


@pytest.fixture
def example_result(tmp_path):
    """A failing r-robust result on the paper's n = 10, k = 7 example, as verify --json writes it."""
    from robustcheck.io import load_graph

    D = load_graph(EXAMPLE).digraph
    data = verify(D, "r-robust", r=5).to_dict()
    data["graph"].update(file=str(EXAMPLE), format="graphml")
    data["command"] = f"robustcheck verify {EXAMPLE} --property r-robust -r 5"
    return D, data


def test_report_files_and_facts(example_result, tmp_path):
    """HTML is self-contained; the Markdown names the same nodes and links figures that exist beside it."""
    D, data = example_result
    files = write_report(data, tmp_path / "out", D)
    names = set(os.listdir(tmp_path / "out"))
    assert {"report.html", "report.md", "result.json", "graph.png", "graph.svg", MANIFEST} <= names
    assert json.loads((tmp_path / "out" / "result.json").read_text()) == data
    html = files.html.read_text(encoding="utf-8")
    assert re.findall(r'(?:src|href)="(?!data:|#)([^"]+)"', html) == [] and "http://" not in html.replace(
        "http://www.w3.org", "")
    assert data["command"] in html and "FAILS" in html
    markdown = files.markdown.read_text(encoding="utf-8")
    for link in re.findall(r"\]\(([^)]+)\)", markdown):
        assert (tmp_path / "out" / link).is_file(), link
    for name in ("S1", "S2"):
        members = data["certificate"][name]
        assert f"### {name} = {{{', '.join(map(str, members))}}}" in markdown
        for label in members:
            row = next(line for line in markdown.splitlines() if line.startswith(f"| {label} | "))
            count = len(outside(D, label, members))
            assert f"| {count} < 5 |" in row


def test_replay_section(example_result, tmp_path):
    """The replay section shows the attack, the adversaries, the measured values and a trajectory figure."""
    D, data = example_result
    data["replay"] = replay_dict(D, adversaries=[3, 8], leaders=[1])
    files = render_report(data, D)
    assert "trajectory.png" in files and files["trajectory.png"].startswith(b"\x89PNG")
    markdown = files["report.md"].decode()
    assert "| attack | F-local constant |" in markdown and "| misbehaving agents | {3, 8} |" in markdown
    assert "agent 3 is pulled away from the reference" in markdown and "| converged at step | 14 |" in markdown
    assert "![trajectories of the replay](trajectory.png)" in markdown
    # the graph figure rings the replay's misbehaving agents: its legend says so, and so does its caption
    assert b"misbehaving in the replay (red ring)" in files["graph.svg"]
    assert "red rings mark the agents that misbehaved in the replay" in files["report.html"].decode()
    without = render_report({k: v for k, v in data.items() if k != "replay"}, D)
    assert b"misbehaving in the replay" not in without["graph.svg"]
    assert "misbehaved in the replay" not in without["report.html"].decode()


@pytest.mark.parametrize("how", ["missing", "null", "no steps"])
def test_replay_without_a_trajectory_has_no_figure(example_result, how):
    """issue 18, item 15: the templates run with StrictUndefined, so every key they read is in the
    context; a saved replay whose trajectory is absent, null or empty is reported without its figure
    (it was a jinja2 UndefinedError at report.html.j2)."""
    D, data = example_result
    data["replay"] = replay_dict(D, adversaries=[3, 8], leaders=[1])
    if how == "missing":
        del data["replay"]["trajectory"]
    elif how == "null":
        data["replay"]["trajectory"] = None
    else:
        data["replay"]["trajectory"] = {"steps": [], "agents": [], "values": []}
    files = render_report(data, D, proved=False)
    assert "trajectory.png" not in files
    markdown = files["report.md"].decode()
    assert "## The replay (W-MSR simulation)" in markdown and "trajectory.png" not in markdown
    assert "| attack | F-local constant |" in markdown


def test_two_renders_are_byte_identical(example_result):
    """Determinism: the same result renders to the same bytes, figures included."""
    D, data = example_result
    data["replay"] = replay_dict(D, adversaries=[2], leaders=[1])
    assert render_report(data, D) == render_report(data, D)


def test_render_is_identical_across_processes(tmp_path):
    """Different hash seeds (set order of string labels) and a fresh matplotlib give the same bytes."""
    D = Digraph.from_edges(list("abcdefg"), [(u, v) for u in "abcdefg" for v in "abcdefg" if u < v or u == "g"])
    path = tmp_path / "g.graphml"
    write_graph(D, path)
    data = verify(D, "r-robust", r=2, engine="naive").to_dict()
    data["graph"].update(file=str(path), format="graphml")
    (tmp_path / "r.json").write_text(json.dumps(data))
    digests = []
    for seed, out in (("1", "a"), ("2", "b")):
        env = dict(os.environ, PYTHONHASHSEED=seed, PYTHONPATH=str(ROOT))
        subprocess.run([sys.executable, "-m", "robustcheck", "report", str(tmp_path / "r.json"), "--out",
                        str(tmp_path / out)], check=True, env=env, capture_output=True, cwd=tmp_path)
        digests.append({name: (tmp_path / out / name).read_bytes() for name in os.listdir(tmp_path / out)})
    assert digests[0] == digests[1]


def test_directory_rule(example_result, tmp_path):
    """Nothing the user had is lost: foreign files stop the report unless --force, and survive it."""
    D, data = example_result
    out = tmp_path / "out"
    write_report(data, out, D)
    write_report(data, out, D)  # our own, unchanged files: rewriting is fine
    (out / "notes.txt").write_text("mine")
    with pytest.raises(InvalidParameter, match="notes.txt"):
        write_report(data, out, D)
    write_report(data, out, D, force=True)
    assert (out / "notes.txt").read_text() == "mine"
    (out / "notes.txt").unlink()
    (out / "report.md").write_text("edited by hand")
    with pytest.raises(InvalidParameter, match="report.md"):
        write_report(data, out, D)
    target = tmp_path / "a-file"
    target.write_text("x")
    with pytest.raises(InvalidParameter, match="not a directory"):
        write_report(data, target, D)


def test_stale_figure_of_an_earlier_report_is_removed(example_result, tmp_path):
    """A report without a replay does not leave the old trajectory figure behind (it was ours and unchanged)."""
    D, data = example_result
    out = tmp_path / "out"
    write_report(dict(data, replay=replay_dict(D, [2], [1])), out, D)
    assert (out / "trajectory.png").exists()
    write_report(data, out, D)
    assert not (out / "trajectory.png").exists()


# -- figures ---------------------------------------------------------------

def test_layout_and_matrix_choice():
    """Circulants get the circular layout; above the threshold the adjacency matrix is shown."""
    _, caption = graph_figure(circulant(12, 3), {"S1": [1], "S2": [2]})
    assert caption.startswith("circular layout: the circulant C_12(1..3)")
    _, caption = graph_figure(random_digraph(12, 0.3, 5), {})
    assert caption.startswith("spring layout")
    big = circulant(MATRIX_THRESHOLD + 5, 2, undirected=True)
    _, caption = graph_figure(big, {"S1": [4, 9], "S2": [1]}, adversaries=[7])
    assert caption.startswith("adjacency matrix") and "misbehaving" in caption
    _, caption = graph_figure(circulant(12, 3), {"C": [2, 3], "leaders": [1]}, adversaries=[5])
    assert "leaders are squares" in caption and "misbehaved in the replay" in caption


def test_matrix_order_puts_sets_in_blocks():
    """The matrix order lists S1, then S2, then the leaders, then the rest, each contiguous."""
    D = random_digraph(9, 0.3, 1)
    order = node_order(D, {"S1": [7, 2], "S2": [5], "leaders": [0, 5]})
    assert order[:3] == [7, 2, 5] and order[3] == 0 and sorted(order) == list(range(9))


# -- command line --------------------------------------------------------------

def test_cli_verify_report_and_report_command(cli, tmp_path):
    """verify --report writes the report; report RESULT.json --out rebuilds the same files from the JSON."""
    out = tmp_path / "via-verify"
    res = cli("verify", EXAMPLE, "--property", "r-robust", "-r", "5", "--json", "--report", out)
    assert res.code == 1 and json.loads(res.out)["verdict"] == "fails"  # still exactly one JSON object
    assert "report written to" in res.err
    saved = tmp_path / "result.json"
    saved.write_text(res.out)
    # The graph is not beside the result, so it is given (a result can only name a file in its own folder).
    res2 = cli("report", saved, "--graph", EXAMPLE, "--out", tmp_path / "via-report")
    assert res2.code == 0, res2.err
    for name in ("report.html", "report.md", "graph.png", "graph.svg"):
        assert (out / name).read_bytes() == (tmp_path / "via-report" / name).read_bytes(), name


def test_cli_measure_report(cli, tmp_path):
    """measure --report: the table has each quantity and the witness for each bound."""
    graph = tmp_path / "c10.graphml"
    write_graph(circulant(10, 7), graph)  # the paper's example graph, without its leader marks
    res = cli("measure", graph, "--report", tmp_path / "m")
    assert res.code == 0, res.err
    markdown = (tmp_path / "m" / "report.md").read_text()
    measured = json.loads((tmp_path / "m" / "result.json").read_text())
    for quantity in ("r", "s", "F_total", "F_local"):
        row = next(line for line in markdown.splitlines() if line.startswith(f"| {quantity} | "))
        assert f"| {measured[quantity]['value']} |" in row
        if measured[quantity]["witness"]:
            assert "S1 = {" + ", ".join(map(str, measured[quantity]["witness"]["S1"])) + "}" in row
    assert "## Why r is not higher" in markdown


def test_cli_report_errors(cli, tmp_path):
    """Bad input: one line naming the file and the problem, exit 2."""
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    res = cli("report", bad, "--out", tmp_path / "o")
    assert res.code == 2 and str(bad) in res.err and "malformed JSON" in res.err
    assert len(res.err.strip().splitlines()) == 1
    other = tmp_path / "other.json"
    other.write_text(json.dumps({"hello": 1}))
    res = cli("report", other, "--out", tmp_path / "o")
    assert res.code == 2 and "not a robustcheck result" in res.err
    busy = tmp_path / "busy"
    busy.mkdir()
    (busy / "keep.txt").write_text("x")
    res = cli("verify", EXAMPLE, "--property", "r-robust", "-r", "5", "--report", busy)
    assert res.code == 2 and "--force" in res.err and res.out == ""


@pytest.mark.parametrize("kwargs,verdict,phrase", [
    (dict(property="r-robust", r=3), "holds", "The graph is 3-robust: an exhaustive search"),
    (dict(property="r-reachable", r=3, S=[1, 2]), "holds", "node 1 has at least 3 in-neighbours outside S"),
    (dict(property="r-reachable", r=6, S=[1, 2, 3, 4, 5, 6]), "fails", "The set S is not 6-reachable"),
])
def test_other_verdicts_render(kwargs, verdict, phrase):
    """holds without a certificate, and r-reachable both ways: the verdict and its reason are stated."""
    from robustcheck.io import load_graph

    D = load_graph(EXAMPLE).digraph
    data = verify(D, **kwargs).to_dict()
    assert data["verdict"] == verdict
    files = render_report(data, D, proved=True)  # computed here, so its 'holds' is a proof
    markdown = files["report.md"].decode()
    assert f"**Verdict: {verdict.upper()}.**" in markdown and phrase in markdown
    if kwargs["property"] == "r-reachable":
        for label in kwargs["S"]:
            count = len(outside(D, label, kwargs["S"]))
            assert f"| {label} | " in markdown and f" {count} {'≥' if count >= kwargs['r'] else '<'} {kwargs['r']} |" in markdown


def test_unknown_claims_nothing():
    """An unknown verdict (a limit hit) is reported as such, with no certificate section."""
    D = circulant(10, 7)
    data = verify(D, "r-robust", r=3).to_dict()
    data.update(verdict="unknown", certificate=None)
    markdown = render_report(data, D)["report.md"].decode()
    assert "**Verdict: UNKNOWN.**" in markdown and "nothing is claimed" in markdown and "### S1" not in markdown


def test_cli_report_from_stdin_and_with_graph(cli, tmp_path, monkeypatch):
    """'report -' reads the JSON from stdin; --graph gives the graph of a result computed in memory."""
    import io

    D = circulant(8, 3)
    data = verify(D, "r-robust", r=3).to_dict()  # in memory: the result names no file
    monkeypatch.setattr(sys, "stdin", io.StringIO(json.dumps(data)))
    res = cli("report", "-", "--out", tmp_path / "o")
    assert res.code == 2 and "--graph" in res.err
    graph = tmp_path / "c8.graphml"
    write_graph(D, graph)
    monkeypatch.setattr(sys, "stdin", io.StringIO(json.dumps(data)))
    res = cli("report", "-", "--out", tmp_path / "o", "--graph", graph)
    assert res.code == 0, res.err
    assert "S1 = {" + ", ".join(map(str, data["certificate"]["S1"])) + "}" in (tmp_path / "o" / "report.md").read_text()


def test_changed_graph_file_is_detected(cli, tmp_path):
    """A result whose graph file changed since (another size) is refused, naming the file."""
    graph = tmp_path / "g.graphml"
    write_graph(circulant(8, 3), graph)
    res = cli("verify", graph, "--property", "r-robust", "-r", "3", "--json")
    saved = tmp_path / "r.json"
    saved.write_text(res.out)
    write_graph(circulant(9, 3), graph, overwrite=True)
    res = cli("report", saved, "--out", tmp_path / "o")
    assert res.code == 2 and str(graph) in res.err and "changed" in res.err


def test_command_line_without_report_does_not_load_matplotlib_or_jinja():
    """matplotlib and Jinja2 are imported lazily: a plain verify never pays for them."""
    code = ("import sys\nfrom robustcheck.cli import main\n"
            f"main(['verify', {str(EXAMPLE)!r}, '--property', 'r-robust', '-r', '5'])\n"
            "print('matplotlib' in sys.modules, 'jinja2' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT,
                         env=dict(os.environ, PYTHONPATH=str(ROOT))).stdout
    assert out.strip().splitlines()[-1] == "False False"


def test_undirected_edge_list_round_trips_through_report_and_replay(cli, tmp_path):
    """`verify --undirected --json`, then `report` and `replay` on that result, reload the graph as undirected.

    Once, the result did not record --undirected, so both commands silently reloaded the edge list as a
    directed path, and the report's tables counted the wrong outside in-neighbours.
    """
    graph = tmp_path / "path.edgelist"
    graph.write_text("1 2\n2 3\n3 4\n4 5\n5 6\n")  # the undirected path 1 - 2 - ... - 6
    res = cli("verify", graph, "--undirected", "--property", "r-robust", "-r", "2", "--json")
    assert res.code == 1
    data = res.json()
    assert data["graph"]["undirected"] is True and data["graph"]["directed"] is False
    saved = tmp_path / "result.json"
    saved.write_text(res.out)
    out = tmp_path / "report"
    assert cli("report", saved, "--out", out).code == 0
    written = json.loads((out / "result.json").read_text())
    assert written["graph"]["undirected"] is True
    markdown = (out / "report.md").read_text()
    D = Digraph.from_edges(range(1, 7), [(i, i + 1) for i in range(1, 6)], directed=False)
    for key in ("S1", "S2"):
        S = D.resolve(data["certificate"][key], key)
        for i in S:  # every node's outside count, as the undirected graph has it, is what the report says
            outside = sorted(D.labels[j] for j in D.in_neighbors[i] - S)
            assert f"| {D.labels[i]} | {{{', '.join(map(str, outside))}}} | {len(outside)} < 2 |" in markdown
    replayed = cli("replay", saved, "--json")
    assert replayed.code == 0, replayed.err
    assert replayed.json()["replay"]["failure_shown"] is True


def test_neighbour_cells_are_sets(tmp_path):
    """The in-neighbours column writes a set as a set: {0} for the node 0, {} for none (issue 21, item 3).

    On the undirected path 0 - 1 - 2 - 3 with S1 = {0, 1} and S2 = {2, 3}
    (docs/definitions.md, *r-reachable*), node 1 has the one in-neighbour 2
    outside S1 and node 0 has none; a bare "0" or "2" would read as a count.
    """
    import networkx as nx

    path = tmp_path / "path.edgelist"
    nx.write_edgelist(nx.path_graph(4), path, data=False)
    from robustcheck.io import load_graph

    D = load_graph(path, undirected=True).digraph
    data = verify(D, "r-robust", r=2).to_dict()
    data["certificate"] = {"S1": [0, 1], "S2": [2, 3]}
    files = render_report(data, D)
    html = files["report.html"].decode()
    cells = re.findall(r"<tr[^>]*>\s*<td>(\d)</td>\s*<td>([^<]*)</td>", html)
    assert ("1", "{2}") in cells and ("0", "{}") in cells and ("2", "{1}") in cells, cells
    markdown = files["report.md"].decode()
    assert "| 0 | \\{\\} | 0 < 2 |" in markdown or "| 0 | {} | 0 < 2 |" in markdown
def test_long_labels_and_titles_are_shortened_in_figures():
    """Issue 18, item 12: every text drawn goes through figures._plain, which shortens it; a 1 MB label
    is drawn as a few characters (matplotlib laid out all of them, for minutes)."""
    from matplotlib.text import Text

    from robustcheck.graph import Digraph
    from robustcheck.report.figures import LABEL_CHARS, TITLE_CHARS

    huge = "x" * 1_000_000
    D = Digraph.from_edges([huge, "b", "c"], [(huge, "b"), ("b", "c"), ("c", huge)])
    figure, _ = graph_figure(D, {"S1": [huge], "S2": ["b"]}, title="t" * 1_000_000)
    drawn = [t.get_text() for t in figure.findobj(Text)]
    assert max(len(text) for text in drawn) <= TITLE_CHARS
    assert any(text.startswith("xxx") and text.endswith("…") and len(text) <= LABEL_CHARS for text in drawn)
    assert any(text.startswith("ttt") and text.endswith("…") for text in drawn)
