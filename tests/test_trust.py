"""Hostile files, tampered results and interrupted runs (issue 12): never a traceback, never a false proof,
nothing of the user's touched.

Each test plants what a careless or hostile party may hand robustcheck (an edited result, a result naming
another file, a label with terminal escapes, a huge number, a link in an output directory) and checks the
outcome through the command line: a one-line error with exit status 2, or a report that says plainly what
it did not prove. Verdicts follow docs/definitions.md: a ``holds`` is shown as proved only when a certificate
was re-checked here or an engine decided it here (*Verdicts*), and a measured value's witness is the
counterexample exactly one level above it (*Facts*: every quantity is monotone).
"""

from __future__ import annotations

import io
import json
import os
import shutil
import subprocess
import sys

import pytest
from conftest import INSTANCES, ROOT

from robustcheck.errors import OutputError
from robustcheck.families import circulant, path
from robustcheck.graph import Digraph
from robustcheck.io import load_graph, write_graph

EXAMPLE = INSTANCES / "paper" / "example_n10_k7.graphml"  # the paper's C_10(1..7): r(D) = 4


def one_line_error(res) -> None:
    """Exit 2, one line on stderr naming the problem, nothing that looks like a traceback."""
    assert res.code == 2, (res.code, res.out, res.err)
    assert "Traceback" not in res.err and len(res.err.strip().splitlines()) == 1, res.err


@pytest.fixture
def saved(cli, tmp_path):
    """Results of verify --json and measure --json on the example, saved beside a copy of the graph."""
    graph = tmp_path / "example.graphml"
    shutil.copy(EXAMPLE, graph)
    out = {}
    for name, argv in {"fails": ("verify", graph, "--property", "r-robust", "-r", "5", "--json"),
                       "holds": ("verify", graph, "--property", "r-robust", "-r", "3", "--json"),
                       "measure": ("measure", graph, "--json")}.items():
        res = cli(*argv)
        assert res.code in (0, 1), res.err
        out[name] = res.json()
    return graph, out


def save(tmp_path, name: str, data) -> str:
    path = tmp_path / name
    path.write_text(data if isinstance(data, str) else json.dumps(data))
    return str(path)


# -- 1. reports never claim what was not proved --------------------------------------------

def test_results_record_the_graphs_content_hash(saved):
    graph, results = saved
    digest = load_graph(graph).digraph.digest
    assert results["fails"]["graph"]["sha256"] == results["measure"]["graph"]["sha256"] == digest


def test_digest_is_of_the_graph_not_of_the_file(tmp_path):
    """The same labelled digraph in GraphML, JSON and an edge list in another order has one hash; an arc,
    a label's type or the direction changes it."""
    D = circulant(7, 2)
    write_graph(D, tmp_path / "g.graphml")
    write_graph(D, tmp_path / "g.json")
    arcs = sorted(((D.labels[j], D.labels[i]) for j, i in D.arcs()), reverse=True)
    (tmp_path / "g.edgelist").write_text("".join(f"{u} {v}\n" for u, v in arcs))
    digests = {load_graph(tmp_path / name).digraph.digest for name in ("g.graphml", "g.json", "g.edgelist")}
    assert digests == {D.digest}
    first, second = arcs[0], arcs[1]
    assert Digraph.from_edges(D.labels, arcs[1:]).digest != D.digest
    assert Digraph.from_edges([str(x) for x in D.labels], [(str(u), str(v)) for u, v in arcs]).digest != D.digest
    sym = Digraph.from_edges("ab", [("a", "b"), ("b", "a")])
    assert sym.digest != Digraph.from_edges("ab", [("a", "b")], directed=False).digest
    assert first != second


def test_an_edited_holds_is_claimed_by_the_file_not_shown_as_proved(cli, saved, tmp_path):
    """'fails' edited to 'holds' (certificate dropped): the report says the file claims it, exit 0, and never
    states the exhaustive search's conclusion as its own."""
    _graph, results = saved
    edited = dict(results["fails"], verdict="holds", certificate=None)
    path = save(tmp_path, "edited.json", edited)
    res = cli("report", path, "--out", tmp_path / "out")
    assert res.code == 0, res.err
    markdown = (tmp_path / "out" / "report.md").read_text()
    html = (tmp_path / "out" / "report.html").read_text()
    assert "**Verdict: HOLDS (claimed by the file, not re-proved here).**" in markdown
    assert "claimed by the file, not re-proved here" in html and "verdict-claimed" in html
    for text in (markdown, html):
        assert "exhaustive search of every candidate found no counterexample" not in text
    assert "claimed by the file, not re-proved here: the graph is 5-robust" in res.err


def test_reprove_refutes_an_edited_holds_and_confirms_a_true_one(cli, saved, tmp_path):
    _graph, results = saved
    edited = save(tmp_path, "edited.json", dict(results["fails"], verdict="holds", certificate=None))
    res = cli("report", edited, "--out", tmp_path / "bad", "--reprove", "--time-limit", "30")
    one_line_error(res)
    assert "proved the opposite" in res.err and "5-robust" in res.err
    assert not (tmp_path / "bad").exists()
    true = save(tmp_path, "true.json", results["holds"])
    res = cli("report", true, "--out", tmp_path / "good", "--reprove")
    assert res.code == 0 and "claimed" not in res.err, res.err
    markdown = (tmp_path / "good" / "report.md").read_text()
    assert "re-proved here" in markdown and "claimed by the file" not in markdown


def test_an_edited_measured_value_is_refused_or_claimed(cli, saved, tmp_path):
    """r edited from 4 to 5. With the other values as they were, the file contradicts itself (s's witness is
    at r = 4) and is refused; edited consistently (only r, witness moved to level 6, which a counterexample to
    5-robustness also refutes), the value is shown as claimed, and --reprove refutes it."""
    _graph, results = saved
    measured = results["measure"]
    assert measured["r"]["value"] == 4
    bumped = json.loads(json.dumps(measured))
    bumped["r"].update(value=5, lower=5, upper=5)
    one_line_error(cli("report", save(tmp_path, "bumped.json", bumped), "--out", tmp_path / "o1"))
    alone = {key: value for key, value in bumped.items() if key not in ("s", "F_total", "F_local")}
    alone["r"]["witness_params"] = {"r": 6}
    path = save(tmp_path, "alone.json", alone)
    res = cli("report", path, "--out", tmp_path / "o2")
    assert res.code == 0, res.err
    markdown = (tmp_path / "o2" / "report.md").read_text()
    row = next(line for line in markdown.splitlines() if line.startswith("| r | "))
    assert "| 5 (claimed) |" in row and "claimed by the file, not re-proved here" in row
    assert "true of every graph" in row  # r ≤ ⌈10/2⌉ = 5 on every graph with 10 nodes
    assert "Each value is proved" not in markdown
    assert "r's lower bound is claimed by the file" in res.err
    res = cli("report", path, "--out", tmp_path / "o3", "--reprove")
    one_line_error(res)
    assert "r ≥ 5" in res.err and "proved the opposite" in res.err


def test_a_true_measurement_reports_its_witnesses_checked_and_its_lower_bounds_claimed(cli, saved, tmp_path):
    _graph, results = saved
    path = save(tmp_path, "m.json", results["measure"])
    assert cli("report", path, "--out", tmp_path / "o").code == 0
    markdown = (tmp_path / "o" / "report.md").read_text()
    row = next(line for line in markdown.splitlines() if line.startswith("| r | "))
    assert "| 4 (claimed) |" in row and "certificate re-checked here" in row
    res = cli("report", path, "--out", tmp_path / "p", "--reprove")
    assert res.code == 0, res.err
    markdown = (tmp_path / "p" / "report.md").read_text()
    assert "claimed" not in markdown and "Each value is proved" in markdown


def test_a_report_of_another_graph_is_refused(cli, saved, tmp_path):
    """--graph naming a 10-node path: refused by hash (the old check compared the node counts only)."""
    _graph, results = saved
    other = tmp_path / "path10.edgelist"
    other.write_text("".join(f"{i} {i + 1}\n" for i in range(1, 10)))
    path = save(tmp_path, "holds.json", results["holds"])
    res = cli("report", path, "--graph", other, "--out", tmp_path / "o")
    one_line_error(res)
    assert "is not the graph the result was computed on" in res.err
    res = cli("replay", save(tmp_path, "fails.json", results["fails"]), "--graph", other)
    one_line_error(res)
    assert "is not the graph" in res.err


def test_the_report_states_the_counts_of_the_graph_it_read(cli, saved, tmp_path):
    _graph, results = saved
    forged = json.loads(json.dumps(results["fails"]))
    forged["graph"].update(nodes=10, edges=9)  # the file's counts are not shown, the graph's are
    assert cli("report", save(tmp_path, "f.json", forged), "--out", tmp_path / "o").code == 0
    markdown = (tmp_path / "o" / "report.md").read_text()
    assert "| edges m | 70 |" in markdown and "| edges m | 9 |" not in markdown


# -- 2. replay re-checks certificates ---------------------------------------------------------------

@pytest.mark.parametrize("tamper", ["not a counterexample", "overlapping sets", "no certificate", "relabelled r"])
def test_replay_refuses_a_tampered_certificate(cli, saved, tmp_path, tamper):
    _graph, results = saved
    data = json.loads(json.dumps(results["fails"]))
    S1 = data["certificate"]["S1"]
    if tamper == "not a counterexample":
        data["certificate"] = {"S1": [1], "S2": [2]}
    elif tamper == "overlapping sets":
        data["certificate"] = {"S1": S1, "S2": S1}
    elif tamper == "no certificate":
        data["certificate"] = None
    else:
        data["params"] = {"r": 3}  # an r = 5 counterexample is no counterexample to 3-robustness
    res = cli("replay", save(tmp_path, "t.json", data), "--steps", "20")
    one_line_error(res)
    assert "does not check" in res.err or "no counterexample" in res.err
    res = cli("report", save(tmp_path, "t.json", data), "--out", tmp_path / "o")
    one_line_error(res)


# -- 3. one schema, one-line errors -------------------------------------------------------------------

def _edit(data, tamper):
    data = json.loads(json.dumps(data))
    if tamper == "no params.r":
        data["params"] = {}
    elif tamper == "certificate S1 = 1":
        data["certificate"] = {"S1": 1, "S2": [2]}
    elif tamper == "params [5]":
        data["params"] = [5]
    elif tamper == "property bogus":
        data["property"] = "bogus"
    elif tamper == "seconds fast":
        data["seconds"] = "fast"
    elif tamper == "stats [1, 2]":
        data["stats"] = [1, 2]
    elif tamper == "replay junk":
        data["replay"] = "junk"
    elif tamper == "string certificate":
        data["certificate"] = "S1"
    elif tamper == "r = 10**30":
        data["params"] = {"r": 10**30}
    elif tamper == "graph.nodes text":
        data["graph"]["nodes"] = "ten"
    return data


@pytest.mark.parametrize("tamper", ["no params.r", "certificate S1 = 1", "params [5]", "property bogus",
                                    "seconds fast", "stats [1, 2]", "replay junk", "graph.nodes text"])
def test_report_refuses_a_tampered_field_in_one_line(cli, saved, tmp_path, tamper):
    _graph, results = saved
    one_line_error(cli("report", save(tmp_path, "t.json", _edit(results["fails"], tamper)), "--out", tmp_path / "o"))


def test_report_refuses_a_measure_bound_without_upper(cli, saved, tmp_path):
    _graph, results = saved
    data = json.loads(json.dumps(results["measure"]))
    del data["r"]["upper"]
    res = cli("report", save(tmp_path, "t.json", data), "--out", tmp_path / "o")
    one_line_error(res)
    assert "r.upper" in res.err


@pytest.mark.parametrize("tamper", ["no params.r", "string certificate", "r = 10**30"])
def test_replay_refuses_a_tampered_field_in_one_line(cli, saved, tmp_path, tamper):
    _graph, results = saved
    res = cli("replay", save(tmp_path, "t.json", _edit(results["fails"], tamper)))
    one_line_error(res)


# -- 4. a result names only files beside it --------------------------------------------------------

def test_a_result_cannot_make_report_read_a_file_outside_its_folder(cli, saved, tmp_path):
    _graph, results = saved
    secret = tmp_path / "secret"
    secret.mkdir()
    (secret / "token.edgelist").write_text("TOPSECRET-hostname\n")
    box = tmp_path / "box"
    box.mkdir()
    for name in ("/etc/hostname", "/etc/passwd", str(secret / "token.edgelist"), "../secret/token.edgelist"):
        data = json.loads(json.dumps(results["holds"]))
        data["graph"].update(file=name, format="edgelist", nodes=1, edges=0)
        res = cli("report", save(box, "r.json", data), "--out", tmp_path / "o")
        one_line_error(res)
        assert "not inside the result file's folder" in res.err and "--graph" in res.err
        assert not (tmp_path / "o").exists()
    (box / "link.edgelist").symlink_to(secret / "token.edgelist")  # a link out of the folder counts as outside
    data["graph"].update(file="link.edgelist")
    one_line_error(cli("replay", save(box, "r.json", data)))


def test_a_graph_beside_the_result_is_read_but_never_quoted(cli, saved, tmp_path, monkeypatch):
    _graph, results = saved
    data = json.loads(json.dumps(results["holds"]))
    (tmp_path / "notes.edgelist").write_text("TOPSECRET password line\n")
    data["graph"].update(file="notes.edgelist", format="edgelist")
    res = cli("report", save(tmp_path, "r.json", data), "--out", tmp_path / "o")
    one_line_error(res)
    assert "TOPSECRET" not in res.err and "password" not in res.err and "check it with robustcheck verify" in res.err
    data["graph"].update(file="example.graphml", format="graphml")  # relative to the result's own folder
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)  # run from another folder: the name is relative to the result's folder
    assert cli("report", save(tmp_path, "r.json", data), "--out", tmp_path / "ok").code == 0


def test_a_result_from_stdin_names_files_in_the_current_folder(cli, saved, tmp_path, monkeypatch):
    _graph, results = saved
    monkeypatch.chdir(tmp_path)
    data = json.loads(json.dumps(results["holds"]))
    data["graph"]["file"] = "example.graphml"
    monkeypatch.setattr(sys, "stdin", io.StringIO(json.dumps(data)))
    assert cli("report", "-", "--out", tmp_path / "o").code == 0
    outside = tmp_path.parent / f"{tmp_path.name}-outside.edgelist"
    outside.write_text("TOPSECRET\n")  # one node, no edge: the counts a forged result would state
    data["graph"].update(file=str(outside), format="edgelist", nodes=1, edges=0)
    monkeypatch.setattr(sys, "stdin", io.StringIO(json.dumps(data)))
    res = cli("report", "-", "--out", tmp_path / "p")
    one_line_error(res)
    assert "not inside the result file's folder" in res.err and not (tmp_path / "p").exists()


def test_a_result_without_a_hash_needs_the_graph_given(cli, saved, tmp_path):
    """Results of robustcheck before 0.3 carry no graph.sha256: the named file cannot be confirmed."""
    graph, results = saved
    data = json.loads(json.dumps(results["fails"]))
    del data["graph"]["sha256"]
    path = save(tmp_path, "old.json", data)
    res = cli("report", path, "--out", tmp_path / "o")
    one_line_error(res)
    assert "records no graph hash" in res.err
    res = cli("report", path, "--graph", graph, "--out", tmp_path / "o")
    assert res.code == 0 and "only the node and edge counts were compared" in res.err


# -- 5. writing never touches what is not the report's ------------------------------------------------

def _plant(out, victim) -> None:
    """A link at the manifest's name and links at every temporary name a write may try."""
    out.mkdir()
    for name in ("report.html", "report.md", "result.json", "graph.png", "graph.svg", "fig1.png",
                 "measurements.md"):
        for attempt in range(3):
            (out / f".{name}.{os.getpid()}.{attempt}.partial").symlink_to(victim)
        (out / f".{name}.partial").symlink_to(victim)


@pytest.mark.parametrize("command", ["verify --report", "report", "paper --out"])
def test_no_command_writes_through_a_link_in_its_output_directory(cli, saved, tmp_path, command):
    graph, results = saved
    victim = tmp_path / "victim.txt"
    victim.write_text("precious")
    out = tmp_path / "out"
    _plant(out, victim)
    manifest = "MANIFEST.json" if command == "paper --out" else ".robustcheck-report.json"
    (out / manifest).symlink_to(victim)
    argv = {"verify --report": ("verify", graph, "--property", "r-robust", "-r", "5", "--report", out),
            "report": ("report", save(tmp_path, "r.json", results["fails"]), "--out", out),
            "paper --out": ("paper", "--out", out)}[command]
    res = cli(*argv)
    assert res.code == 2 and manifest in res.err  # a link at the manifest's name is not ours: refused
    res = cli(*argv, "--force")
    assert res.code in (0, 1), res.err
    assert victim.read_text() == "precious"
    assert not (out / manifest).is_symlink()


@pytest.mark.parametrize("command", ["verify --report", "report"])
def test_a_forged_manifest_cannot_get_a_file_deleted(cli, saved, tmp_path, command):
    from robustcheck.files import sha256

    graph, results = saved
    out = tmp_path / "out"
    out.mkdir()
    (out / "thesis.tex").write_text("chapter 1")
    (out / ".robustcheck-report.json").write_text(json.dumps(
        {"kind": "robustcheck report", "files": {"thesis.tex": sha256(b"chapter 1")}}))
    argv = {"verify --report": ("verify", graph, "--property", "r-robust", "-r", "5", "--report", out),
            "report": ("report", save(tmp_path, "r.json", results["fails"]), "--out", out)}[command]
    assert cli(*argv).code == 2
    assert cli(*argv, "--force").code in (0, 1)
    assert (out / "thesis.tex").read_text() == "chapter 1"


def test_the_paper_directory_ignores_a_forged_manifest(tmp_path):
    from robustcheck.files import sha256
    from robustcheck.simulate.paper import MANIFEST, output_directory

    out = tmp_path / "p"
    out.mkdir()
    (out / "thesis.tex").write_text("chapter 1")
    (out / MANIFEST).write_text(json.dumps({"kind": "robustcheck paper outputs",
                                            "files": {"thesis.tex": sha256(b"chapter 1")}}))
    output_directory(out).write({"measurements.md": b"x"}, force=True)
    assert (out / "thesis.tex").read_text() == "chapter 1"


def test_generate_and_sweep_never_write_through_a_link(cli, tmp_path):
    victim = tmp_path / "victim.txt"
    victim.write_text("precious")
    link = tmp_path / "g.graphml"
    link.symlink_to(victim)
    for attempt in range(3):
        (tmp_path / f".g.graphml.{os.getpid()}.{attempt}.partial").symlink_to(victim)
    res = cli("generate", "path", "-n", "4", "-o", link, "--force")
    one_line_error(res)
    assert "symbolic link" in res.err and victim.read_text() == "precious"
    report = tmp_path / "t3.md"
    report.symlink_to(victim)
    for attempt in range(3):
        (tmp_path / f".t3.md.{os.getpid()}.{attempt}.partial").symlink_to(victim)
    res = cli("sweep", "theorem3", "--n", "3..4", "--F", "0", "--report", report, "--workers", "1")
    assert res.code == 2 and "already exists" in res.err
    res = cli("sweep", "theorem3", "--n", "3..4", "--F", "0", "--report", report, "--workers", "1", "--force")
    assert res.code == 0, res.err
    assert victim.read_text() == "precious" and not report.is_symlink() and "Theorem 3" in report.read_text()


def test_write_graph_writes_through_the_one_file_writer(tmp_path, monkeypatch):
    """generate's writer uses robustcheck.files.write_file (one mechanism), refusing links there."""
    import robustcheck.files

    calls = []
    real = robustcheck.files.write_file

    def spy(path, payload, **kwargs):
        calls.append(kwargs)
        return real(path, payload, **kwargs)

    monkeypatch.setattr(robustcheck.files, "write_file", spy)
    write_graph(path(3), tmp_path / "p.json")
    assert calls == [{"force": False, "links": False}]


# -- 6. an output that fails after the answer does not lose the answer ----------------------------------

def test_report_directories_that_take_no_file_are_refused_before_the_search(cli):
    for place in ("/proc/self/robustcheck-report", "/sys/kernel/robustcheck-report"):
        if not os.path.isdir(os.path.dirname(place)):
            continue
        res = cli("verify", EXAMPLE, "--property", "r-robust", "-r", "5", "--report", place, "--json")
        assert res.code == 2 and res.json()["exit"] == 2 and "Traceback" not in res.err


@pytest.mark.parametrize("json_output", [False, True])
def test_a_report_that_fails_after_the_verdict_still_prints_the_verdict(cli, tmp_path, monkeypatch, json_output):
    """The directory passed the check, then writing failed (disk full): the verdict is printed, the error
    follows on stderr, and the exit status is 2."""
    import robustcheck.files

    def full(self, files, *, force=False):
        raise OutputError(f"{self.path}: cannot be written: No space left on device")

    monkeypatch.setattr(robustcheck.files.OutputDirectory, "write", full)
    argv = ["verify", EXAMPLE, "--property", "r-robust", "-r", "5", "--report", tmp_path / "r"]
    res = cli(*argv, *(["--json"] if json_output else []))
    assert res.code == 2
    assert res.err.strip().splitlines()[-1].endswith("No space left on device")
    if json_output:
        assert res.json()["verdict"] == "fails"
    else:
        assert "verdict: FAILS" in res.out
    res = cli("measure", EXAMPLE, "--report", tmp_path / "m")
    assert res.code == 2 and "r        = 4" in res.out


# -- 7. nothing from a file is read as markup or as terminal control ---------------------------------

ESCAPES = "\u001b[2J\u001b]0;pwned\u0007X"
IMG = "<img src=x onerror=alert(1)>"


@pytest.fixture
def hostile_graph(tmp_path):
    path = tmp_path / "hostile.json"
    # No arcs: the counterexample to 1-robustness is S1 = {IMG}, S2 = {ESCAPES}, so both labels are shown.
    path.write_text(json.dumps({"directed": True, "nodes": [{"id": IMG}, {"id": ESCAPES}], "edges": []}))
    return path


def test_markdown_escapes_labels_and_fences_the_command(cli, hostile_graph, tmp_path):
    res = cli("verify", hostile_graph, "--property", "r-robust", "-r", "1", "--json")
    data = res.json()
    data["command"] = "robustcheck x ```\n# injected heading\n```"
    res = cli("report", save(tmp_path, "r.json", data), "--out", tmp_path / "o")
    assert res.code == 0, res.err
    markdown = (tmp_path / "o" / "report.md").read_text()
    assert "<img" not in markdown and "&lt;img src=x onerror=alert(1)>" in markdown
    assert "\u001b" not in markdown and "\\\\x1b\\[2J" in markdown  # shown as \x1b[2J
    assert not any(line.startswith("# injected") for line in markdown.splitlines())
    assert "````\nrobustcheck x ```\\x0a# injected heading\\x0a```\n````" in markdown
    html = (tmp_path / "o" / "report.html").read_text()
    assert "<img src=x" not in html and "\u001b" not in html
    assert b"\x1b" not in (tmp_path / "o" / "graph.svg").read_bytes()


def test_text_output_shows_control_characters_visibly(cli, hostile_graph, tmp_path):
    res = cli("verify", hostile_graph, "--property", "r-robust", "-r", "1")
    assert res.code == 1
    assert "\u001b" not in res.out and "\u0007" not in res.out and "\\x1b[2J\\x1b]0;pwned\\x07X" in res.out
    res = cli("verify", hostile_graph, "--property", "r-reachable", "-r", "1", "--set", "zz\u001b[2J")
    assert res.code == 2 and "\u001b" not in res.err
    res = cli("leaders", hostile_graph, "--property", "strong", "-r", "1")
    assert "\u001b" not in res.out and "\\x1b" in res.out
    looped = tmp_path / "loop\u001b[2J.edgelist"
    looped.write_text("1 1\n1 2\n")
    res = cli("verify", looped, "--property", "r-robust", "-r", "1")
    assert "dropped 1 self-loop" in res.err and "\u001b" not in res.err + res.out
    catalogue = tmp_path / "cat"
    catalogue.mkdir()
    write_graph(Digraph.from_edges(["a", ESCAPES], [("a", ESCAPES)]), catalogue / "h.json", attributes={
        "name": "h", "expectations": json.dumps([{"id": "x", "property": "r-robust", "r": 2, "expect": "holds",
                                                  "source": "deliberately wrong: " + ESCAPES}])})
    res = cli("regress", catalogue, "--workers", "1")
    assert res.code == 1 and "MISMATCH" in res.out and "\u001b" not in res.out


def test_replay_text_escapes_labels(cli, tmp_path):
    """The replay's text names its adversaries: an rs-robust counterexample whose X_S1 ∪ X_S2 is a node
    labelled with an escape sequence (seeded G(6, 0.5), not (1, 2)-robust, one adversary)."""
    from robustcheck.families import random_digraph

    base = random_digraph(6, 0.5, 0)
    D = Digraph.from_edges([f"n{label}\u001b[31m" for label in base.labels],
                           [(f"n{base.labels[j]}\u001b[31m", f"n{base.labels[i]}\u001b[31m") for j, i in base.arcs()])
    path = tmp_path / "g.json"
    write_graph(D, path)
    res = cli("verify", path, "--property", "rs-robust", "-r", "1", "-s", "2", "--engine", "naive", "--json")
    data = res.json()
    assert data["verdict"] == "fails"
    res = cli("replay", save(tmp_path, "r.json", data), "--steps", "5")
    assert res.code in (0, 1), res.err
    adversaries = next(line for line in res.out.splitlines() if "adversaries:" in line)
    assert "\\x1b[31m" in adversaries and "\u001b" not in res.out


# -- 8. huge numbers and deep nesting -------------------------------------------------------------------

HUGE = "1" * 5001


@pytest.mark.parametrize("name,text", [
    ("huge.edgelist", f"{HUGE} 2\n"),
    ("huge.adjlist", f"{HUGE} 2\n"),
    ("huge.json", '{"directed": true, "nodes": [{"id": ' + HUGE + '}], "edges": []}'),
    ("huge.graphml", f'<graphml><graph edgedefault="directed"><node id="{HUGE}"/></graph></graphml>'),
    ("huge.gml", f"graph [ directed 1 node [ id {HUGE} ] ]"),
    ("deep.gml", "graph [ " + "a [ " * 500 + " ]" * 500 + " node [ id 1 ] ]"),
    ("deep.json", "[" * 100_000 + "]" * 100_000),
])
def test_huge_numbers_and_deep_nesting_are_one_line_errors(cli, tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    res = cli("verify", path, "--property", "r-robust", "-r", "1")
    one_line_error(res)
    assert str(path) in res.err


def test_deeply_nested_results_are_one_line_errors(cli, tmp_path):
    path = save(tmp_path, "deep.json", '{"a":' * 100_000 + "1" + "}" * 100_000)
    one_line_error(cli("report", path, "--out", tmp_path / "o"))
    one_line_error(cli("replay", path))


def test_regress_records_a_file_with_a_huge_number_and_goes_on(cli, tmp_path):
    (tmp_path / "huge.graphml").write_text(
        f'<graphml><graph edgedefault="directed"><node id="{HUGE}"/></graph></graphml>')
    write_graph(circulant(6, 2), tmp_path / "ok.json", attributes={"name": "ok", "expectations": json.dumps(
        [{"id": "r", "property": "r-robust", "r": 1, "expect": "holds", "source": "C_6(1,2) is strongly connected"}])})
    res = cli("regress", tmp_path, "--workers", "1", "--json")
    data = res.json()
    assert data["counts"]["error"] == 1 and data["counts"]["pass"] == 1 and "Traceback" not in res.err


# -- 9. Ctrl-C during a SAT solve ----------------------------------------------------------------------

def test_ctrl_c_in_the_sat_solver_is_interrupted_exit_130(cli, monkeypatch):
    """python-sat's solvers report SIGINT as pysolvers.error("Caught keyboard interrupt"); the command
    says 'interrupted', exits 130, and with --json prints an error object; measure, an anytime command,
    prints the bounds it proved by then, marked as interrupted (issue 18, item 8)."""
    import pysolvers

    import robustcheck.engines.solvers as solvers

    def interrupted(*args, **kwargs):
        raise pysolvers.error("Caught keyboard interrupt")

    monkeypatch.setattr(solvers, "_solve_sat", interrupted)
    res = cli("verify", EXAMPLE, "--property", "r-robust", "-r", "3", "--engine", "sat", "--json")
    assert res.code == 130 and res.json() == {"error": "interrupted", "exit": 130}
    res = cli("measure", EXAMPLE, "--engine", "sat")
    assert res.code == 130 and "interrupted" in res.err and "interrupted" in res.out and "r " in res.out


def test_a_real_sigint_stops_cadical(tmp_path):
    """In a child process: SIGINT during a long CaDiCaL solve (pigeonhole 13 into 12) is a KeyboardInterrupt."""
    import signal
    import time

    script = (
        "import sys\n"
        "from robustcheck.engines.base import Deadline\n"
        "from robustcheck.engines.solvers import sat_solver, solve_sat\n"
        "holes, pigeons = 12, 13\n"
        "var = lambda p, h: p * holes + h + 1\n"
        "clauses = [[var(p, h) for h in range(holes)] for p in range(pigeons)]\n"
        "clauses += [[-var(p, h), -var(q, h)] for h in range(holes) for p in range(pigeons) for q in range(p)]\n"
        "solver = sat_solver(clauses=clauses)\n"
        "print('solving', flush=True)\n"
        "try:\n"
        "    print(solve_sat(solver, [], Deadline(None)))\n"
        "except KeyboardInterrupt:\n"
        "    print('KeyboardInterrupt')\n"
    )
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True, cwd=ROOT, env=dict(os.environ, PYTHONPATH=str(ROOT)))
    try:
        assert child.stdout is not None and child.stdout.readline().strip() == "solving"
        time.sleep(1.0)  # into the solve, where CaDiCaL's own SIGINT handler is installed
        child.send_signal(signal.SIGINT)
        out, err = child.communicate(timeout=60)
    finally:
        child.kill()
    assert out.strip() == "KeyboardInterrupt", err


# -- 10. unbounded ranges and counts -----------------------------------------------------------------

def test_huge_ranges_and_step_counts_are_refused_before_expansion(cli, saved, tmp_path):
    graph, results = saved
    res = cli("sweep", "theorem3", "--n", "3", "--F", "0..1000000000", "--report", "-")
    one_line_error(res)
    assert "between 0 and 100,000" in res.err
    one_line_error(cli("sweep", "theorem3", "--n", "3..9" + "9" * 5000, "--report", "-"))
    res = cli("replay", save(tmp_path, "r.json", results["fails"]), "--steps", "1000000000")
    one_line_error(res)
    assert "too many" in res.err
    res = cli("verify", graph, "--property", "r-robust", "-r", "5", "--replay", "--steps", "1000000000")
    one_line_error(res)


# -- 11. parsing consistency -------------------------------------------------------------------------

@pytest.mark.parametrize("value,ok", [("1", True), ("0", True), ('"0"', False), ("2", False), ("1.0", False)])
def test_gml_directed_must_be_0_or_1(cli, tmp_path, value, ok):
    path = tmp_path / "g.gml"
    path.write_text(f"graph [ directed {value} node [ id 1 ] node [ id 2 ] edge [ source 1 target 2 ] ]\n")
    res = cli("verify", path, "--property", "r-robust", "-r", "1", "--json")
    if ok:
        assert res.code in (0, 1) and res.json()["graph"]["directed"] is (value == "1")
    else:
        one_line_error(res)
        assert "'directed' must be 0 or 1" in res.err


@pytest.mark.parametrize("token", ["NaN", "Infinity", "-Infinity", "1e999"])
def test_json_refuses_nan_and_infinite_ids(cli, tmp_path, token):
    path = tmp_path / "g.json"
    path.write_text('{"directed": true, "nodes": [{"id": ' + token + '}, {"id": 1}], "edges": []}')
    res = cli("verify", path, "--property", "r-robust", "-r", "1", "--json")
    one_line_error(res)
    json.loads(res.out, parse_constant=lambda name: pytest.fail(f"bare {name} in --json"))


def test_gml_refuses_nan_ids(cli, tmp_path):
    path = tmp_path / "g.gml"
    path.write_text("graph [ node [ id -INF ] node [ id 1 ] ]\n")  # networkx reads -INF as a float
    one_line_error(cli("verify", path, "--property", "r-robust", "-r", "1"))


def test_unterminated_string_message_reads_once(cli, tmp_path):
    path = save(tmp_path, "u.json", '{"a": "abc')
    for argv in (("report", path, "--out", tmp_path / "o"), ("verify", path, "--property", "r-robust", "-r", "1")):
        res = cli(*argv)
        one_line_error(res)
        assert "at at" not in res.err and "Unterminated string starting here" in res.err


# -- the schema accepts everything robustcheck itself writes --------------------------------------

@pytest.mark.parametrize("engine", ["exhaustive", "naive", "sat", "ilp", "peel"])
def test_every_result_robustcheck_writes_passes_the_schema_and_its_checks(engine):
    """A schema that refused robustcheck's own output would be a defect: every property, both verdicts,
    every engine that decides it, and a measurement with leaders, validate and assess without error."""
    from robustcheck.api import measure, verify
    from robustcheck.engines import EngineUnavailable
    from robustcheck.resultfile import CHECKED, CLAIMED, assess, validate_result

    D = circulant(8, 3)
    cases = [("r-robust", dict(r=2)), ("r-robust", dict(r=4)), ("rs-robust", dict(r=2, s=3)),
             ("rs-robust", dict(r=3, s=8)), ("strong", dict(r=2, leaders=[1, 2, 3])),
             ("strong", dict(r=3, leaders=[1])), ("tlf", dict(F=1, leaders=[1, 2, 3])),
             ("tlf", dict(F=2, leaders=[1])), ("r-reachable", dict(r=2, S=[1, 2])),
             ("r-reachable", dict(r=5, S=[1, 2, 3, 4]))]
    checked = 0
    for name, params in cases:
        try:
            data = verify(D, name, engine=engine, **params).to_dict()
        except EngineUnavailable:
            continue
        validate_result(json.loads(json.dumps(data)))
        (claim,) = assess(data, D).claims
        assert claim.status == (CLAIMED if data["verdict"] == "holds" and data["certificate"] is None else CHECKED)
        checked += 1
    assert checked >= 2
    try:
        data = measure(D, engine=engine, leaders=[1, 2]).to_dict()
    except EngineUnavailable:
        return
    validate_result(json.loads(json.dumps(data)))
    assert {claim.subject for claim in assess(data, D).claims} == {"r", "s", "F_total", "F_local", "strong_r",
                                                                     "tlf_F"}
