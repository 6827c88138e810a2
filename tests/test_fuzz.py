"""Fuzzing the readers (issue 12, item 12): every file gives a graph or one GraphInputError line, nothing else.

Each graph reader is fed valid files of small random digraphs, then the same files mutated: truncated,
with bytes flipped, with deep nesting, huge numbers or odd Unicode spliced in, or replaced by random text.
The one property asserted: :func:`robustcheck.io.load_graph` returns a graph whose labels are valid JSON
(no NaN, no infinity: docs/definitions.md, *Graphs*, labels are kept and every output names them), or raises
:class:`~robustcheck.errors.GraphInputError` with a one-line message; any other exception is a bug. The
saved-result readers (:mod:`robustcheck.resultfile`, with the report's templates and the replay behind them)
get the same treatment with mutated results: a report or a replay, or a one-line GraphInputError or
InvalidParameter.

The example count comes from a hypothesis profile: ``ci`` (the default, well under a minute on 2 cores) or
``thorough`` (``HYPOTHESIS_PROFILE=thorough python -m pytest -n 0 tests/test_fuzz.py``).
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

import pytest

hypothesis = pytest.importorskip("hypothesis")

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robustcheck.errors import GraphInputError, InvalidParameter
from robustcheck.graph import Digraph
from robustcheck.io import load_graph, write_graph

settings.register_profile("ci", max_examples=40, deadline=None, database=None, derandomize=True,
                          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
settings.register_profile("thorough", max_examples=3000, deadline=None, database=None,
                          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

FORMATS = {"edgelist": ".edgelist", "adjlist": ".adjlist", "json": ".json", "graphml": ".graphml", "gml": ".gml"}

#: Spliced into files: what hostile or broken inputs hold.
ODD = [
    "9" * 5001, "-" + "1" * 4400, "1e999", "NaN", "Infinity", "-INF", "INF", "NAN", "1.5", "0x1f", "1_000",
    "[" * 3000, "]" * 50, "{" * 3000, '{"a":' * 2000, "<a>" * 3000, "a [ " * 600, " ]" * 600, "<!ENTITY x 'y'>",
    "<!DOCTYPE g [<!ENTITY a 'aaaa'><!ENTITY b '&a;&a;&a;&a;'>]>", "&b;", "\x00", "\x1b[2J", "\u202e", "\ufeff",
    "\u2028", "\r", "\r\n", "\t", "\x0b", "\x85", '"', "'", "\\", "#", ",", "{'weight': 1}", "directed \"0\"",
    "directed 1", "multigraph 1", "edgedefault=\"undirected\"", '"directed": "yes"', '"leader": "maybe"',
    '"id": [1]', '"id": {"a": 1}', '"id": true', '"source": 99', "é日本😀", "\U0010ffff",
]

def _work() -> Path:
    """Where the fuzzed files go: this test's own temporary root (conftest's autouse ``own_temp_root``
    points ``tempfile.gettempdir()`` there), removed with the test's tmp_path."""
    return Path(tempfile.gettempdir())


def _text_of(fmt: str, D: Digraph, leaders: list | None) -> bytes:
    """A valid file of ``D`` in ``fmt``."""
    arcs = [(D.labels[j], D.labels[i]) for j, i in D.arcs()]
    if fmt == "edgelist":
        return ("".join(f"{u} {v}\n" for u, v in arcs) + "".join(f"{v}\n" for v in D.labels)).encode()
    if fmt == "adjlist":
        return "".join(" ".join(str(x) for x in [D.labels[i], *(D.labels[k] for k in sorted(D.out_neighbors[i]))])
                       + "\n" for i in range(D.n)).encode()
    if fmt == "gml":
        nodes = "".join(f"  node [ id {i} label \"{D.labels[i]}\" ]\n" for i in range(D.n))
        edges = "".join(f"  edge [ source {j} target {i} ]\n" for j, i in D.arcs())
        return f"graph [\n  directed 1\n{nodes}{edges}]\n".encode()
    path = _work() / f"seed{FORMATS[fmt]}"
    if path.exists():
        path.unlink()
    write_graph(D, path, leaders=leaders, attributes={"name": "fuzz"})
    return path.read_bytes()


labels = st.one_of(
    st.lists(st.integers(-50, 10**6), min_size=1, max_size=7, unique=True),
    st.lists(st.text(alphabet="abcxyz012_-.", min_size=1, max_size=4), min_size=1, max_size=7, unique=True),
)


@st.composite
def graphs(draw) -> tuple[Digraph, list | None]:
    names = draw(labels)
    pairs = [(u, v) for u in names for v in names if u != v]
    arcs = draw(st.lists(st.sampled_from(pairs), max_size=12)) if pairs else []
    D = Digraph.from_edges(names, arcs, directed=draw(st.booleans()))
    leaders = draw(st.one_of(st.none(), st.lists(st.sampled_from(names), unique=True)))
    return D, leaders


@st.composite
def mutated(draw, payload: bytes) -> bytes:
    """``payload`` or a mutation of it (the kinds of the module docstring)."""
    kind = draw(st.sampled_from(["as is", "truncate", "flip", "splice", "splice", "random", "random bytes"]))
    if kind == "as is":
        return payload
    if kind == "truncate":
        return payload[: draw(st.integers(0, len(payload)))]
    if kind == "flip":
        data = bytearray(payload)
        for _ in range(draw(st.integers(1, 4))):
            if data:
                data[draw(st.integers(0, len(data) - 1))] = draw(st.integers(0, 255))
        return bytes(data)
    if kind == "splice":
        at = draw(st.integers(0, len(payload)))
        chunk = draw(st.one_of(st.sampled_from(ODD), st.text(max_size=20)))
        cut = draw(st.integers(0, 8))
        return payload[:at] + chunk.encode("utf-8", "surrogatepass") + payload[at + cut:]
    if kind == "random":
        return draw(st.text(max_size=200)).encode("utf-8", "surrogatepass")
    return draw(st.binary(max_size=200))


def _one_line(error: Exception) -> None:
    message = str(error)
    assert message and "\n" not in message and "\r" not in message, repr(message)


@pytest.mark.parametrize("fmt", sorted(FORMATS))
@given(data=st.data())
def test_every_file_gives_a_graph_or_one_graph_input_error_line(fmt, data):
    D, leaders = data.draw(graphs())
    payload = data.draw(mutated(_text_of(fmt, D, leaders)))
    path = _work() / f"case{FORMATS[fmt]}"
    path.write_bytes(payload)
    for undirected in (False, True):
        try:
            loaded = load_graph(path, fmt, undirected=undirected)
        except GraphInputError as error:
            _one_line(error)
            continue
        E = loaded.digraph
        assert E.n >= 1 and len(E.digest) == 64
        json.dumps([E.labels, E.summary(), loaded.leaders], allow_nan=False)  # valid JSON: no NaN, no infinity
        for message in loaded.warnings:
            assert "\n" not in message


@given(D_leaders=graphs())
def test_the_valid_seeds_read_back_as_the_same_graph(D_leaders):
    """The unmutated seeds are read back exactly (so the mutations start from real files)."""
    D, leaders = D_leaders
    for fmt in ("json", "graphml"):
        path = _work() / f"back{FORMATS[fmt]}"
        path.write_bytes(_text_of(fmt, D, leaders))
        E = load_graph(path, fmt).digraph
        assert E.directed == D.directed and sorted(map(str, E.labels)) == sorted(map(str, D.labels))
        assert E.edge_count == D.edge_count


# -- saved results --------------------------------------------------------------------------------------

json_values = st.recursive(
    st.one_of(st.none(), st.booleans(), st.integers(-3, 12), st.integers(), st.floats(allow_nan=False),
              st.text(max_size=6), st.sampled_from(["S1", "S2", "C", "order", "holds", "fails", "r", "1", ""])),
    lambda inner: st.one_of(st.lists(inner, max_size=4), st.dictionaries(st.text(max_size=4), inner, max_size=4)),
    max_leaves=12,
)


def _seed_graph() -> Digraph:
    from robustcheck.families import circulant

    return circulant(6, 2)


def _seed_results() -> dict[str, dict]:
    """Saved results of every kind on the seed graph, which each test writes as g.json beside them."""
    from robustcheck.api import measure, verify

    D = _seed_graph()
    out = {}
    for name, result in {"fails": verify(D, "r-robust", r=2), "holds": verify(D, "r-robust", r=1),
                         "strong": verify(D, "strong", r=2, leaders=[1, 2], engine="peel"),
                         "reach": verify(D, "r-reachable", r=2, S=[1, 2]),
                         "measure": measure(D, leaders=[1, 2])}.items():
        data = result.to_dict()
        data["graph"].update(file="g.json", format="json", undirected=False)
        out[name] = data
    return out


SEEDS = _seed_results()


def _paths(value, prefix=()):
    yield prefix
    if isinstance(value, dict):
        for key, item in value.items():
            yield from _paths(item, (*prefix, key))
    elif isinstance(value, list):
        for index, item in enumerate(value):
            yield from _paths(item, (*prefix, index))


@st.composite
def tampered(draw) -> dict:
    data = json.loads(json.dumps(SEEDS[draw(st.sampled_from(sorted(SEEDS)))]))
    for _ in range(draw(st.integers(1, 3))):
        paths = [p for p in _paths(data) if p]
        where = draw(st.sampled_from(paths))
        parent = data
        for key in where[:-1]:
            parent = parent[key]
        if draw(st.booleans()) and isinstance(parent, dict):
            del parent[where[-1]]
        else:
            parent[where[-1]] = draw(json_values)
    return data


@pytest.fixture(scope="module")
def quick_figures():
    """Figures drawn as nothing, so that a report renders in milliseconds (its figures are tested elsewhere)."""
    import robustcheck.report.figures as figures

    saved = figures.render, figures.graph_figure, figures.trajectory_figure
    figures.render = lambda figure: {"png": b"", "svg": b""}
    figures.graph_figure = lambda *args, **kwargs: (None, "caption")
    figures.trajectory_figure = lambda *args, **kwargs: (None, "caption")
    yield
    figures.render, figures.graph_figure, figures.trajectory_figure = saved


@given(data=tampered())
@settings(suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
def test_a_tampered_result_gives_a_report_or_one_error_line(quick_figures, data):
    from robustcheck.report import render_report
    from robustcheck.result import Result
    from robustcheck.resultfile import assess, is_measurement, load_result_graph, parse_result
    from robustcheck.simulate.replay import replay

    if not (_work() / "g.json").exists():
        write_graph(_seed_graph(), _work() / "g.json")
    path = _work() / "result.json"
    path.write_text(json.dumps(data))
    try:
        saved = parse_result(path.read_text(), str(path))
        D = load_result_graph(saved, path)
        assessment = assess(saved, D)
        files = render_report(saved, D, assessment=assessment, proved=False)
        assert b"\x1b" not in files["report.md"]
        if not is_measurement(saved) and saved["verdict"] == "fails" and saved["property"] != "r-reachable":
            replay(D, Result.from_dict(saved), steps=3)
    except (GraphInputError, InvalidParameter) as error:
        _one_line(error)
