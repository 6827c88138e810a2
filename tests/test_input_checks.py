"""Hostile input to the Python API and the command line (issue 18, round 3).

Every bad value is a RobustcheckError with a one-line message that names the
parameter (as the API spells it, or as the command line does), never a bare
AssertionError, TypeError or ValueError from deep inside; parallel edges and
the empty graph get the same answer from a file and from networkx
(docs/definitions.md, *Graphs*).
"""

from __future__ import annotations

import networkx as nx
import pytest

import robustcheck as rc
from robustcheck.errors import InvalidParameter, RobustcheckError
from robustcheck.graph import EMPTY_GRAPH, Digraph, as_digraph
from robustcheck.simulate import simulate
from robustcheck.simulate.wmsr import MAX_VALUES


def one_line_error(res) -> None:
    assert res.code == 2, (res.code, res.out, res.err)
    assert "Traceback" not in res.err and len(res.err.strip().splitlines()) == 1, res.err


ARCS = [(0, 1), (1, 0), (1, 2), (2, 1), (2, 0), (0, 2), (3, 0), (0, 3), (3, 1)]


# -- parallel edges: networkx multigraphs and files that repeat a line --------------------------------

def test_multigraph_arcs_collapse_as_in_a_file(cli, tmp_path):
    """docs/definitions.md, *Graphs*: parallel arcs are one arc, from networkx as from a file."""
    doubled = ARCS + ARCS[:4]
    M = nx.MultiDiGraph(doubled)
    assert M.number_of_edges() == len(ARCS) + 4
    D = as_digraph(M)
    assert D.in_neighbors == as_digraph(nx.DiGraph(ARCS)).in_neighbors
    assert D.summary()["edges"] == len(ARCS)
    U = as_digraph(nx.MultiGraph([(0, 1), (0, 1), (1, 2)]))
    assert not U.directed and D.summary()["edges"] == len(ARCS) and U.arc_count == 4

    path = tmp_path / "doubled.edgelist"
    path.write_text("".join(f"{u} {v}\n" for u, v in doubled))
    from_file = cli("measure", str(path), "--json").json()
    from_api = rc.measure(M)
    for name in ("r", "s", "F_total", "F_local"):
        assert from_file[name]["value"] == from_api.values[name].value, name
    assert from_file["graph"]["edges"] == from_api.graph["edges"] == len(ARCS)
    assert rc.r_robustness(M).value == rc.r_robustness(nx.DiGraph(ARCS)).value


# -- the empty graph ------------------------------------------------------------------------------------

@pytest.mark.parametrize("call", [
    lambda G: rc.measure(G), lambda G: rc.r_robustness(G), lambda G: rc.is_r_robust(G, 1),
    lambda G: rc.rs_robustness(G, 1), lambda G: rc.verify(G, "r-robust", r=0),
])
@pytest.mark.parametrize("empty", [nx.DiGraph, nx.Graph, nx.MultiDiGraph, lambda: Digraph.from_edges([], [])])
def test_the_empty_graph_is_refused_with_the_file_message(call, empty):
    """docs/definitions.md, *Graphs*: n >= 1; the API says what a file with no nodes gets."""
    with pytest.raises(InvalidParameter) as caught:
        call(empty())
    assert str(caught.value) == EMPTY_GRAPH


def test_an_empty_file_gets_the_same_message(cli, tmp_path):
    path = tmp_path / "empty.edgelist"
    path.write_text("# nothing here\n")
    res = cli("verify", str(path), "--property", "r-robust", "-r", "1")
    one_line_error(res)
    assert EMPTY_GRAPH in res.err


# -- parameters of the API -------------------------------------------------------------------------------

K4 = nx.complete_graph(4)


@pytest.mark.parametrize("call, words", [
    (lambda: rc.is_strongly_robust(K4, 1, leaders=5), "leaders must be a collection of node labels, not the int 5"),
    (lambda: rc.strong_robustness(K4, leaders=5), "leaders must be a collection"),
    (lambda: rc.measure(K4, leaders=5), "must be a collection"),
    (lambda: rc.is_r_robust(K4, 10**5000), "r = <an integer of 16610 bits> is out of range"),
    (lambda: rc.rs_robustness(K4, 10**5000), "out of range"),
    (lambda: rc.is_rs_robust(K4, 1, 10**5000), "s = <an integer"),
    (lambda: rc.is_strongly_robust(K4, 1, leaders=[99]), "leaders names 99, which is not a node"),
    (lambda: rc.is_r_reachable(K4, [], 1), "S must name at least one node"),
    (lambda: rc.verify(K4, "r-robust"), "property r-robust needs r"),
    (lambda: rc.verify(K4, "r-robust", r=1, s=2), "does not take s"),
    (lambda: rc.measure(K4, only=["strong_r"]), "strong_r needs leaders"),
    (lambda: rc.measure(K4, only=["bogus"]), "unknown quantity 'bogus'"),
    (lambda: rc.verify(K4, "r-robust", r=1, workers=0), "workers must be"),
])
def test_api_errors_name_the_parameter_and_no_flag(call, words):
    with pytest.raises(RobustcheckError) as caught:
        call()
    message = str(caught.value)
    assert words in message and "\n" not in message
    assert "--" not in message and " -r" not in message, message  # an API caller typed no flag


def test_the_command_line_still_names_its_flags(cli):
    from pathlib import Path

    sample = str(Path(__file__).parent / "data" / "sample.json")
    res = cli("verify", sample, "--property", "r-robust")
    one_line_error(res)
    assert "needs -r" in res.err
    res = cli("verify", sample, "--property", "r-robust", "-r", "1", "-s", "2")
    one_line_error(res)
    assert "does not take -s" in res.err
    res = cli("verify", sample, "--property", "r-robust", "-r", "1", "--workers", "0")
    one_line_error(res)
    assert "--workers" in res.err
    res = cli("measure", sample, "--only", "tlf_F")
    one_line_error(res)
    assert "--leaders" in res.err


# -- node lists with huge numbers -----------------------------------------------------------------------

@pytest.mark.parametrize("text", ["1.." + "9" * 5000, "9" * 5000 + "..1", "9" * 5000 + "..9" + "9" * 5000,
                                  "1..-" + "9" * 5000, "9" * 5000])
def test_ranges_with_huge_ends_are_refused_in_one_line(cli, tmp_path, text):
    """cli/labels.py: an end with more digits than any label is no node; nothing converts 5000 digits."""
    path = tmp_path / "g.edgelist"
    path.write_text("".join(f"{u} {v}\n" for u, v in ARCS))
    res = cli("measure", str(path), "--leaders", text)
    one_line_error(res)
    assert "--leaders" in res.err and len(res.err) < 600


def test_a_range_with_a_huge_end_still_means_the_nodes_up_to_the_first_missing(tmp_path):
    from robustcheck.cli.labels import parse_node_list

    D = Digraph.from_edges(range(1, 6), [])
    with pytest.raises(InvalidParameter, match="names '6'"):
        parse_node_list(D, "1.." + "9" * 5000)
    with pytest.raises(InvalidParameter, match="names '4'"):
        parse_node_list(Digraph.from_edges([1, 2, 3, 5], []), "2.." + "9" * 5000)


# -- measure with leaders and almost no time ------------------------------------------------------------

def test_measure_with_leaders_reports_bounds_when_no_time_is_left():
    """A leader quantity whose turn never came reports the bounds true of every digraph, not an assertion."""
    from robustcheck.api.measurement import Budget

    class Spent(Budget):
        def expired(self) -> bool:  # the time ran out before the first turn
            return True

    m = rc.measure(nx.complete_graph(5, nx.DiGraph), leaders=[0, 1], budget=Spent(None))
    strong, tlf = m.values["strong_r"], m.values["tlf_F"]
    assert (strong.lower, strong.upper) == (0, 5) and (tlf.lower, tlf.upper) == (-1, 5)
    assert not strong.exact and strong.witness is None and strong.proofs
    everyone = rc.measure(nx.complete_graph(3, nx.DiGraph), leaders=[0, 1, 2], budget=Spent(None))
    assert everyone.values["strong_r"].value == 3  # L = V: n by convention (docs/definitions.md, *Edge cases*)


def test_measure_cli_with_leaders_and_a_tiny_time_limit(cli, tmp_path):
    path = tmp_path / "g.edgelist"
    path.write_text("".join(f"{u} {v}\n" for u, v in ARCS))
    res = cli("measure", str(path), "--leaders", "0,1", "--time-limit", "0.01", "--json")
    assert res.code in (0, 3), res.err
    data = res.json()
    for name in ("strong_r", "tlf_F"):
        assert data[name]["lower"] <= data[name]["upper"]


# -- simulate: seed, initial range, steps, tolerance -----------------------------------------------------

@pytest.mark.parametrize("args, words", [
    (("--seed", "-1"), "--seed must be a non-negative integer"),
    (("--init", "uniform:-1e308,1e308"), "HIGH - LOW must be a finite number"),
    (("--init", "uniform:-inf,1"), "must be finite"),
    (("--init", "uniform:nan,1"), "must be finite"),
    (("--steps", "1000000000"), "--steps 1000000000 is too many"),
    (("--tol", "nan"), "--tol must be a finite positive number"),
    (("--tol", "inf"), "--tol must be a finite positive number"),
    (("--tol", "0"), "--tol must be a finite positive number"),
])
def test_simulate_refuses_values_that_break_or_mislead(cli, tmp_path, args, words):
    path = tmp_path / "g.edgelist"
    path.write_text("".join(f"{u} {v}\n" for u, v in ARCS))
    res = cli("simulate", str(path), "-F", "0", *args)
    one_line_error(res)
    assert words in res.err and res.out == ""


@pytest.mark.parametrize("kwargs, words", [
    ({"seed": -1}, "seed must be a non-negative integer"),
    ({"seed": 1.5}, "seed must be"),
    ({"initial": (-1e308, 1e308)}, "HIGH - LOW"),
    ({"steps": MAX_VALUES}, "steps"),
    ({"steps": 2.5}, "steps must be an integer"),
    ({"tol": float("nan")}, "tol must be a finite positive number"),
])
def test_the_simulator_api_applies_the_same_checks(kwargs, words):
    """One mechanism (robustcheck.simulate.wmsr.check_*): the API names the parameters, the CLI the flags."""
    D = as_digraph(nx.complete_graph(4, nx.DiGraph))
    with pytest.raises(InvalidParameter, match=words) as caught:
        simulate(D, 0, **kwargs)
    assert "--" not in str(caught.value)


def test_replay_bound_is_the_simulators_bound():
    from robustcheck.simulate import replay as replay_module
    from robustcheck.simulate import wmsr

    assert replay_module.MAX_VALUES is wmsr.MAX_VALUES
    D = as_digraph(nx.complete_graph(4, nx.DiGraph))
    limit = MAX_VALUES // 4 - 1
    replay_module.check_steps(D, limit)
    with pytest.raises(InvalidParameter, match="too many"):
        replay_module.check_steps(D, limit + 1)
    with pytest.raises(InvalidParameter, match="too many"):
        simulate(D, 0, steps=limit + 1)


# -- item 2: no bound weaker than what the call proved ---------------------------------------------------

def _limit_stub(calls):
    """An s*(r) optimizer that always hits its limit (proves nothing), recording its keyword arguments."""
    from robustcheck.engines import Extremum

    def optimizer(D, deadline, **kwargs):
        calls.append(kwargs)
        return Extremum(0, D.n, None, {"stub": True})
    return optimizer


@pytest.mark.parametrize("engine", ["portfolio", "exhaustive"])
def test_rs_robustness_under_a_limit_keeps_the_r_robustness_it_proved(monkeypatch, engine):
    """docs/definitions.md, *(r,s) versus r*, 3: s*(r) >= 1 iff D is r-robust; an optimizer that hits its
    limit (here a stub) no longer leaves lower = 0 where the same call proved r-robustness."""
    from robustcheck.engines import get_engine

    calls: list = []
    chosen = get_engine(engine)
    monkeypatch.setitem(chosen.optimizers, "s", _limit_stub(calls))
    K5 = nx.complete_graph(5, nx.DiGraph)  # r(K5) = 3
    bound = rc.rs_robustness(K5, 3, engine=engine, time_limit=30)
    assert calls and (bound.lower, bound.upper) == (1, 5) and bound.note
    # The optimizers that can use the proof get it (portfolio and pb skip the r-robustness question).
    assert calls[-1].get("lower") == (1 if "s" in chosen.takes_lower else None)


def test_rs_robustness_under_a_limit_answers_zero_when_not_r_robust(monkeypatch):
    from robustcheck.engines import get_engine

    calls: list = []
    monkeypatch.setitem(get_engine("portfolio").optimizers, "s", _limit_stub(calls))
    C6 = nx.cycle_graph(6, nx.DiGraph)  # 1-robust, not 2-robust
    bound = rc.rs_robustness(C6, 2, engine="portfolio", time_limit=30)
    assert (bound.lower, bound.upper) == (0, 0) and not calls  # decided before any descent
    assert bound.witness_params == {"r": 2, "s": 1} and set(bound.witness) == {"S1", "S2"}


def test_measure_passes_its_proof_of_r_to_the_s_optimizer(monkeypatch):
    """measure proved r(D) = R exactly, so s*(R) >= 1 whatever the optimizer managed."""
    from robustcheck.engines import get_engine

    calls: list = []
    exhaustive = get_engine("exhaustive")
    monkeypatch.setitem(exhaustive.optimizers, "s", _limit_stub(calls))
    monkeypatch.setattr(exhaustive, "takes_lower", {"s"})  # as pb and portfolio do
    m = rc.measure(nx.complete_graph(5, nx.DiGraph), time_limit=3, only=["s"])  # the stub spends all of it
    assert calls and calls[-1]["lower"] == 1 and calls[-1]["r"] == 3
    assert m.values["s"].lower >= 1


# -- item 20: every line of text output goes through printable ---------------------------------------------

HOSTILE = ["a\x1b[2J", "b\x07", "c\x00", "d\r", "e\nverdict: HOLDS", "f\x1b]0;t\x07"]


def _controls(text: str) -> list[str]:
    """Control characters other than the line feeds the CLI writes itself."""
    import unicodedata

    return [c for c in text if c != "\n" and unicodedata.category(c) in ("Cc", "Cf", "Zl", "Zp")]


@pytest.fixture
def hostile_cycle(tmp_path):
    """An undirected 6-cycle (1-robust, not 2-robust) whose labels are ESC, BEL, NUL, CR and LF sequences;
    the first two are leaders (the file's 'leader' attribute)."""
    import json

    nodes = [{"id": label, "leader": i < 2} for i, label in enumerate(HOSTILE)]
    edges = [{"source": HOSTILE[i], "target": HOSTILE[(i + 1) % 6]} for i in range(6)]
    path = tmp_path / "hostile.json"
    path.write_text(json.dumps({"directed": False, "nodes": nodes, "edges": edges}))
    return path


def test_no_text_command_prints_a_control_character_from_a_label(cli, hostile_cycle, tmp_path):
    graph = str(hostile_cycle)
    runs = {
        "verify": cli("verify", graph, "--property", "r-robust", "-r", "2"),
        "verify strong": cli("verify", graph, "--property", "strong", "-r", "1"),
        "measure": cli("measure", graph),
        "leaders": cli("leaders", graph, "--property", "strong", "-r", "2"),
        "repair": cli("repair", graph, "--property", "r-robust", "-r", "2"),
        "repair strong": cli("repair", graph, "--property", "strong", "-r", "2"),
        "simulate": cli("simulate", graph, "-F", "0", "--steps", "5", "--adversaries", HOSTILE[2]),
        "bad label": cli("verify", graph, "--property", "r-reachable", "-r", "1", "--set", "zz\x1b[2J\x00\r\n"),
    }
    saved = tmp_path / "r.json"
    saved.write_text(cli("verify", graph, "--property", "r-robust", "-r", "2", "--json").out)
    runs["replay"] = cli("replay", str(saved), "--steps", "5")
    for name, res in runs.items():
        assert res.code in (0, 1, 2, 3), (name, res.code, res.err)
        assert not _controls(res.out) and not _controls(res.err), (name, res.out, res.err)
        lines = res.out.splitlines() + res.err.splitlines()
        assert sum(line.startswith("verdict:") for line in lines) <= 1, (name, res.out)  # only the CLI's own
    assert "verdict: FAILS" in runs["verify"].out and "verdict: HOLDS" not in runs["verify"].out.replace(
        "\\x0averdict: HOLDS", "")
    # The labels are there, escaped: the fake verdict is inside the line of its label.
    assert "e\\x0averdict: HOLDS" in runs["verify"].out and "a\\x1b[2J" in runs["verify"].out
    assert "\\x1b" in runs["repair"].out and "\\x1b" in runs["measure"].out and "\\x07" in runs["leaders"].out


def test_the_one_text_writer_refuses_text_not_built_line_by_line(capsys):
    from robustcheck.cli._common import say, text_lines, write_text

    with pytest.raises(TypeError):
        write_text("verdict: HOLDS\n")  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        write_text(text_lines(["a"]) + "b\n")  # joined to a str: a plain str again
    write_text(text_lines(["x\x1by", "two\nlines"]))
    say("\x07bell", err=True)
    out, err = capsys.readouterr()
    assert out == "x\\x1by\ntwo\\x0alines\n" and err == "\\x07bell\n"


def test_no_cli_module_writes_to_the_terminal_but_through_the_one_writer():
    """Structural: outside cli/_common.py (the writer, emit_json) nothing in robustcheck/cli calls print()
    or writes to sys.stdout / sys.stderr, so no new line of text can bypass printable."""
    import ast
    from pathlib import Path

    import robustcheck.cli as package

    offenders = []
    for path in sorted(Path(package.__file__).parent.glob("*.py")):
        if path.name == "_common.py":
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if not isinstance(node, ast.Call):
                continue
            func = node.func
            if isinstance(func, ast.Name) and func.id == "print":
                offenders.append(f"{path.name}:{node.lineno} print()")
            elif (isinstance(func, ast.Attribute) and func.attr == "write" and isinstance(func.value, ast.Attribute)
                  and func.value.attr in ("stdout", "stderr")):
                offenders.append(f"{path.name}:{node.lineno} sys.{func.value.attr}.write")
    assert not offenders, offenders
