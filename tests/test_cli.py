"""The command line: exit codes, the --json object, stdout/stderr discipline, bad input.

Issue 2's contract: exit 0 holds, 1 fails, 3 unknown (a limit), 2 usage or
input error; bad input is one line on stderr naming the file and the problem,
with no traceback and nothing on stdout except, under ``--json``, one JSON
error object. Results use the file's labels (docs/definitions.md, *Graphs*).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from robustcheck import definitions as defs
from robustcheck.engines import Deadline
from robustcheck.io import load_graph

ROOT = Path(__file__).resolve().parent.parent
DATA = Path(__file__).parent / "data"

RESULT_KEYS = {"property", "params", "verdict", "certificate", "engine", "seconds", "graph"}


def write_edges(path: Path, edges, nodes=()) -> Path:
    path.write_text("".join(f"{u} {v}\n" for u, v in edges) + "".join(f"{v}\n" for v in nodes))
    return path


def circulant_edges(n: int, k: int, first: int = 0):
    """C_n(1..k): i -> i+a mod n for a = 1..k (docs/definitions.md, *Paper theorems*), labels first..first+n-1."""
    return [(first + i, first + (i + a) % n) for i in range(n) for a in range(1, k + 1)]


@pytest.fixture(scope="module")
def generated(tmp_path_factory) -> Path:
    """Graph files too big or too specific to ship in tests/data."""
    folder = tmp_path_factory.mktemp("graphs")
    write_edges(folder / "k25.edgelist", [(u, v) for u in range(25) for v in range(25) if u != v])
    write_edges(folder / "c20.edgelist", circulant_edges(20, 7))
    write_edges(folder / "c11_int.edgelist", circulant_edges(11, 4, first=20))
    nodes = [{"id": str(v)} for v in range(20, 31)]
    links = [{"source": str(u), "target": str(v)} for u, v in circulant_edges(11, 4, first=20)]
    (folder / "c11_str.json").write_text(json.dumps({"directed": True, "nodes": nodes, "links": links}))
    write_edges(folder / "one.edgelist", [], nodes=["solo"])
    return folder


def graph_path(name: str, generated: Path) -> str:
    return str(generated / name[4:]) if name.startswith("gen:") else str(DATA / name)


def assert_clean_error(res, path: str | None, problem: str) -> None:
    """Exit 2, one stderr line naming the file and the problem, nothing on stdout."""
    assert res.code == 2, (res.code, res.out, res.err)
    lines = res.err.strip().splitlines()
    assert len(lines) == 1, res.err
    assert "Traceback" not in res.err
    if path is not None:
        assert path in lines[0]
    assert problem in lines[0], lines[0]
    assert res.out == ""


R1 = ("--property", "r-robust", "-r", "1")

#: (test id, graph, extra arguments, text the one-line error must contain, whether it names the file)
BAD_INPUT = [
    ("missing file", "nope.json", R1, "no such file", True),
    ("directory", ".", R1, "is a directory", True),
    ("bad JSON", "bad.json", R1, "malformed JSON", True),
    ("bad XML", "bad.graphml", R1, "malformed XML", True),
    ("bad GML", "bad.gml", R1, "malformed GML", True),
    ("3 tokens", "three_tokens.edgelist", R1, "got 3 tokens", True),
    ("bad token", "bad_token.edgelist", R1, "bad token '2,3'", True),
    ("missing node JSON", "missing_node.json", R1, "missing node", True),
    ("missing node GraphML", "missing_node.graphml", R1, "missing node", True),
    ("missing node GML", "missing_node.gml", R1, "missing node", True),
    ("unknown extension", "graph.unknownext", R1, "cannot tell the format", True),
    ("wrong --format", "sample.edgelist", R1 + ("--format", "json"), "malformed JSON", True),
    ("unknown --format", "sample.json", R1 + ("--format", "pajek"), "invalid choice: 'pajek'", False),
    ("empty graph", "no_nodes.json", R1, "empty", True),
    ("only comments", "comments_only.edgelist", R1, "empty", True),
    ("non-boolean leader", "bad_leader.graphml", R1, "not a boolean", True),
    ("directed file --undirected", "sample.json", R1 + ("--undirected",), "declares a directed graph", True),
    ("leader not a node", "sample.json", ("--property", "strong", "-r", "1", "--leaders", "1,9"),
     "'9', which is not a node", True),
    ("range member not a node", "sample.json", ("--property", "strong", "-r", "1", "--leaders", "4..8"),
     "'7', which is not a node", True),
    ("malformed range", "sample.json", ("--property", "strong", "-r", "1", "--leaders", "2..x"),
     "not an integer range", True),
    ("reversed range", "sample.json", ("--property", "strong", "-r", "1", "--leaders", "5..2"),
     "is empty", True),
    ("--set not a node", "sample.json", ("--property", "r-reachable", "-r", "1", "--set", "1,zz"),
     "'zz', which is not a node", True),
    ("negative r", "sample.json", ("--property", "r-robust", "-r", "-1"), "r = -1 is out of range", True),
    ("r > n", "sample.json", ("--property", "r-robust", "-r", "7"), "r = 7 is out of range", True),
    ("s = 0", "sample.json", ("--property", "rs-robust", "-r", "1", "-s", "0"), "s = 0 is out of range", True),
    ("s > n", "sample.json", ("--property", "rs-robust", "-r", "1", "-s", "7"), "s = 7 is out of range", True),
    ("F > n", "leaders.json", ("--property", "tlf", "-F", "4"), "F = 4 is out of range", True),
    ("negative F", "leaders.json", ("--property", "tlf", "-F", "-2"), "F = -2 is out of range", True),
    ("non-integer r", "sample.json", ("--property", "r-robust", "-r", "2.5"), "invalid int value: '2.5'", False),
    ("missing r", "sample.json", ("--property", "r-robust"), "needs -r", True),
    ("superfluous s", "sample.json", ("--property", "r-robust", "-r", "1", "-s", "2"), "does not take -s", True),
    ("unknown property", "sample.json", ("--property", "pretty",), "invalid choice: 'pretty'", False),
    ("unknown engine", "sample.json", R1 + ("--engine", "magic"), "invalid choice: 'magic'", False),
    ("engine lacks the property", "sample.json", ("--property", "r-reachable", "-r", "1", "--set", "1",
                                                  "--engine", "naive"),
     "does not support property r-reachable", True),
    ("strong without leaders", "sample.json", ("--property", "strong", "-r", "1"), "needs leaders", True),
    ("tlf without leaders", "sample.json", ("--property", "tlf", "-F", "0"), "needs leaders", True),
    ("bad time limit", "sample.json", R1 + ("--time-limit", "-3"), "time limit must be positive", False),
    ("exhaustive above its limit", "gen:k25.edgelist", ("--property", "r-robust", "-r", "2", "--engine", "exhaustive"),
     "use --engine sat", True),
]


@pytest.mark.parametrize("as_json", [False, True], ids=["text", "json"])
@pytest.mark.parametrize("name, graph, extra, problem, names_file", BAD_INPUT, ids=[c[0] for c in BAD_INPUT])
def test_bad_input_is_one_clean_line_and_exit_2(cli, generated, as_json, name, graph, extra, problem, names_file):
    path = graph_path(graph, generated)
    res = cli("verify", path, *extra, *(["--json"] if as_json else []))
    if as_json:
        error = res.json()  # stdout is exactly one JSON object ...
        assert set(error) == {"error", "exit"} and error["exit"] == 2
        assert problem in error["error"]
        res.out = ""  # ... and nothing else
    assert_clean_error(res, path if names_file else None, problem)


def test_exhaustive_limit_message_is_the_same_under_auto(cli, generated, monkeypatch):
    # With the SAT engine (python-sat is a dependency) auto picks the portfolio and decides;
    # with no SAT or pb engine available auto falls back to exhaustive, which must
    # still refuse clearly.
    res = cli("verify", generated / "k25.edgelist", "--property", "r-robust", "-r", "2")
    assert res.code == 0 and "HOLDS" in res.out  # K_25 is 13-robust
    from robustcheck.engines import ENGINE_NAMES, EngineUnavailable, get_engine

    for name in ("sat", "pb", "portfolio"):  # the portfolio races pb and sat; with neither, only exhaustive is left
        assert name in ENGINE_NAMES
        try:
            engine = get_engine(name)
        except EngineUnavailable:  # pb without the extra: unavailable already
            continue
        monkeypatch.setattr(engine, "unavailable_reason", lambda: "python-sat is not installed")
    res = cli("verify", generated / "k25.edgelist", "--property", "r-robust", "-r", "2")
    assert_clean_error(res, str(generated / "k25.edgelist"), "use --engine sat")


def test_engine_names_are_the_registered_engines_and_auto():
    """``--engine`` offers ENGINE_NAMES without loading the engines: it must name exactly the engines
    the modules of ENGINE_MODULES define, and ``auto``."""
    from robustcheck import engines

    engines._load()
    assert set(engines.ENGINE_NAMES) == set(engines._REGISTRY) | {"auto"}
    assert len(engines.ENGINE_NAMES) == len(set(engines.ENGINE_NAMES))


def test_exhaustive_engine_and_strong(cli):
    # The example from issue 2. The exhaustive engine now decides leader
    # properties too, so the answer must be a real verdict: only y is a
    # follower and it hears both leaders x and z, so {y} is 1-reachable.
    res = cli("verify", DATA / "leaders.json", "--property", "strong", "-r", "1", "--engine", "exhaustive", "--json")
    assert res.code == 0, res.err
    assert res.json()["verdict"] == "holds" and res.json()["engine"] == "exhaustive"


@pytest.mark.parametrize("extra", [("--leaders", "1,99"), ("--engine", "magic")], ids=["leaders", "engine"])
def test_measure_errors_are_clean(cli, extra):
    res = cli("measure", DATA / "sample.json", *extra)
    assert res.code == 2 and "Traceback" not in res.err and res.out == ""
    assert len(res.err.strip().splitlines()) == 1


def test_measure_bad_file(cli):
    assert_clean_error(cli("measure", DATA / "missing_node.gml"), str(DATA / "missing_node.gml"), "missing node")


# -- exit codes and the --json object --------------------------------------------

def check_result_object(obj: dict, prop: str) -> None:
    assert set(obj) >= RESULT_KEYS
    assert obj["property"] == prop
    assert obj["verdict"] in ("holds", "fails", "unknown")
    assert isinstance(obj["seconds"], float) and obj["seconds"] >= 0
    assert {"nodes", "edges", "directed"} <= set(obj["graph"])
    assert isinstance(obj["graph"]["directed"], bool)


def test_exit_0_holds(cli):
    res = cli("verify", DATA / "strings.edgelist", "--property", "r-robust", "-r", "1", "--json")
    assert res.code == 0
    obj = res.json()
    check_result_object(obj, "r-robust")
    assert obj["verdict"] == "holds" and obj["params"] == {"r": 1} and obj["engine"] == "exhaustive"
    assert obj["graph"]["nodes"] == 3 and obj["graph"]["edges"] == 3 and obj["graph"]["directed"] is True
    assert res.err == ""


def test_exit_1_fails_with_a_certificate_in_file_labels(cli):
    path = DATA / "sample.json"
    res = cli("verify", path, "--property", "r-robust", "-r", "1", "--json")
    assert res.code == 1
    obj = res.json()
    check_result_object(obj, "r-robust")
    assert obj["verdict"] == "fails" and set(obj["certificate"]) == {"S1", "S2"}
    D = load_graph(path).digraph
    S1, S2 = (D.indices(obj["certificate"][key]) for key in ("S1", "S2"))  # KeyError if not file labels
    assert defs.is_robust_counterexample(D, 1, S1, S2)


def test_rs_robust_failure_is_rechecked(cli):
    # The 3-cycle alice -> bob -> carol -> alice: each node has one in-neighbour,
    # so no set is 2-reachable and every pair refutes (2, 1)-robustness.
    path = DATA / "strings.edgelist"
    res = cli("verify", path, "--property", "rs-robust", "-r", "2", "-s", "1", "--json")
    obj = res.json()
    check_result_object(obj, "rs-robust")
    assert obj["params"] == {"r": 2, "s": 1}
    assert res.code == 1 and obj["verdict"] == "fails"
    D = load_graph(path).digraph
    assert all(isinstance(v, str) for key in ("S1", "S2") for v in obj["certificate"][key])
    assert defs.is_rs_counterexample(D, 2, 1, *(D.indices(obj["certificate"][k]) for k in ("S1", "S2")))


def test_r_reachable_certificate_is_the_reaching_node(cli):
    # In sample, node 4 has in-neighbours {3, 5}; outside {4, 5} that is {3}.
    res = cli("verify", DATA / "sample.edgelist", "--property", "r-reachable", "-r", "1", "--set", "4,5", "--json")
    assert res.code == 0 and res.json()["certificate"] == 4 and res.json()["params"] == {"r": 1, "set": [4, 5]}
    # The cycle 1 -> 2 -> 3 -> 1 receives nothing from outside.
    res = cli("verify", DATA / "sample.edgelist", "--property", "r-reachable", "-r", "1", "--set", "1..3", "--json")
    assert res.code == 1 and res.json()["verdict"] == "fails" and res.json()["certificate"] is None


class ExpiredDeadline(Deadline):
    """A deadline that has already run out, so any engine that polls must stop."""

    def expired(self) -> bool:
        return True

    def remaining(self) -> float:
        return 0.0


def test_exit_3_unknown_when_the_limit_is_reached(cli, monkeypatch):
    monkeypatch.setattr("robustcheck.api.core.Deadline", ExpiredDeadline)
    res = cli("verify", DATA / "sample.json", "--property", "r-robust", "-r", "1", "--engine", "exhaustive", "--json")
    assert res.code == 3
    obj = res.json()
    check_result_object(obj, "r-robust")
    assert obj["verdict"] == "unknown" and obj["certificate"] is None


def test_exit_3_text_claims_nothing(cli, monkeypatch):
    monkeypatch.setattr("robustcheck.api.core.Deadline", ExpiredDeadline)
    res = cli("verify", DATA / "sample.json", "--property", "r-robust", "-r", "1", "--engine", "exhaustive")
    assert res.code == 3 and "UNKNOWN" in res.out and "counterexample" not in res.out


def test_tiny_time_limit_never_gives_a_wrong_verdict(cli, generated):
    """A real time limit on a 20-node circulant: unknown, or the verdict without a limit."""
    path = generated / "c20.edgelist"
    args = ("verify", path, "--property", "r-robust", "-r", "4", "--engine", "exhaustive", "--json")
    limited = cli(*args, "--time-limit", "1e-6")
    full = cli(*args)
    assert full.code in (0, 1)
    assert limited.code in (3, full.code)
    assert limited.json()["verdict"] in ("unknown", full.json()["verdict"])


def test_warnings_go_to_stderr_and_json_stays_clean(cli):
    path = DATA / "self_loops.edgelist"
    res = cli("verify", path, "--property", "r-robust", "-r", "1", "--leaders", "1", "--json")
    obj = res.json()
    check_result_object(obj, "r-robust")
    warnings = res.err.strip().splitlines()
    # Exactly one self-loop warning naming the file, and the ignored --leaders.
    assert sum("self-loop" in line for line in warnings) == 1
    assert any(str(path) in line and "self-loop" in line for line in warnings)
    assert any("--leaders is ignored" in line for line in warnings)
    assert obj["graph"]["edges"] == 2  # the loops are gone


@pytest.mark.parametrize("graph, leaders", [("gen:c11_int.edgelist", list(range(22, 29))),
                                            ("gen:c11_str.json", [str(v) for v in range(22, 29)])],
                         ids=["int-labels", "string-labels"])
def test_leader_ranges_use_the_file_labels(cli, generated, graph, leaders):
    path = graph_path(graph, generated)
    res = cli("verify", path, "--property", "strong", "-r", "2", "--leaders", "22..28", "--engine", "naive", "--json")
    obj = res.json()
    check_result_object(obj, "strong")
    assert obj["params"]["leaders"] == leaders  # same values and types as in the file
    assert res.code == {"holds": 0, "fails": 1}[obj["verdict"]]
    if obj["verdict"] == "fails":
        D = load_graph(path).digraph
        assert defs.is_strong_counterexample(D, 2, D.indices(leaders), D.indices(obj["certificate"]["C"]))


def test_leaders_from_the_file_attribute(cli):
    res = cli("verify", DATA / "leaders.graphml", "--property", "strong", "-r", "1", "--engine", "naive", "--json")
    assert res.json()["params"]["leaders"] == ["x", "z"]
    # Only y is a follower; it hears x and z, so {y} is 1- and 2-reachable.
    assert res.code == 0


def test_text_output_uses_file_labels(cli):
    res = cli("verify", DATA / "strings.edgelist", "--property", "r-robust", "-r", "2")
    assert res.code == 1
    assert "counterexample" in res.out and any(name in res.out for name in ("alice", "bob", "carol"))
    # nothing on stderr but the hint on direction (an edge list read as directed)
    assert res.err == "robustcheck: hint: u v means u → v; pass --undirected if each line is an undirected edge\n"


def test_measure_json_is_one_object(cli):
    res = cli("measure", DATA / "sample.json", "--json")
    assert res.code == 0
    obj = res.json()
    for key in ("r", "s", "F_total", "F_local"):
        assert {"value", "exact", "lower", "upper", "witness"} <= set(obj[key])
    # sample has two source components, {1, 2, 3} and {6}, so it is not 1-robust
    # (docs/definitions.md, *One-robustness and out-branchings*).
    assert obj["r"]["value"] == 0 and obj["nodes"] == 6 and obj["edges"] == 6


def test_single_node_graph(cli, generated):
    # docs/definitions.md, *Edge cases*: with n = 1 no pair exists, so the pair properties hold
    # vacuously, and r(D) = 1 by the cap.
    res = cli("measure", generated / "one.edgelist", "--json")
    assert res.code == 0 and res.json()["r"]["value"] == 1
    res = cli("verify", generated / "one.edgelist", "--property", "rs-robust", "-r", "1", "-s", "1")
    assert res.code == 0


def test_help_exits_0(cli):
    res = cli("verify", "--help")
    assert res.code == 0 and "--property" in res.out


# -- a real process: no traceback, real exit codes -------------------------------

def run_process(*argv: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    return subprocess.run([sys.executable, "-m", "robustcheck", *argv], capture_output=True, text=True,
                          cwd=ROOT, env=env, timeout=120)


@pytest.mark.parametrize("graph, extra, problem", [
    ("missing_node.graphml", R1, "missing node"),
    ("bad_token.edgelist", R1 + ("--json",), "bad token"),
    ("sample.json", ("--property", "strong", "-r", "1", "--leaders", "1..9"), "not a node"),
], ids=["missing node", "bad token", "wrong leader"])
def test_subprocess_bad_input(graph, extra, problem):
    path = str(Path("tests") / "data" / graph)
    proc = run_process("verify", path, *extra)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and path in lines[0] and problem in lines[0]
    if "--json" in extra:
        assert problem in json.loads(proc.stdout)["error"]
    else:
        assert proc.stdout == ""


def test_subprocess_fails_with_exit_1_and_one_json_object():
    proc = run_process("verify", "tests/data/sample.graphml", "--property", "r-robust", "-r", "1", "--json")
    assert proc.returncode == 1 and proc.stderr == ""
    obj = json.loads(proc.stdout)
    check_result_object(obj, "r-robust")
    assert obj["verdict"] == "fails"


def test_an_ignored_leaders_file_is_named_too(cli, tmp_path):
    """--leaders-file, like --leaders, means nothing to r-robust: the user is told, on stderr."""
    leaders = tmp_path / "leaders.txt"
    leaders.write_text("1\n")
    res = cli("verify", DATA / "sample.json", "--property", "r-robust", "-r", "1", "--leaders-file", leaders, "--json")
    assert res.code in (0, 1)
    res.json()
    assert "--leaders-file is ignored for property r-robust" in res.err
