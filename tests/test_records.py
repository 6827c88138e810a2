"""The declared saved records (robustcheck/records.py): one declaration gives the writer, the
loader's type checks and from_dict, and files saved without ``kind`` still load."""

from __future__ import annotations

import copy
import json
from typing import Any

import networkx as nx
import pytest

import robustcheck as rc
from robustcheck import records as schema
from robustcheck import resultfile
from robustcheck.errors import GraphInputError
from robustcheck.records import Field, Record


def _graph() -> nx.DiGraph:
    """A directed 6-cycle with chords: 1-robust, not 2-robust (a small answer for every command)."""
    G = nx.DiGraph()
    G.add_edges_from((i, (i + 1) % 6) for i in range(6))
    G.add_edges_from([(0, 3), (3, 0)])
    return G


def _json(data: dict[str, Any]) -> dict[str, Any]:
    return json.loads(json.dumps(data))


@pytest.fixture(scope="module")
def saved() -> dict[str, dict[str, Any]]:
    """One saved record of each kind the loader reads, as it comes back from a file."""
    G = _graph()
    fails = rc.verify(G, "r-robust", r=2)
    holds = rc.verify(G, "r-robust", r=1)
    assert fails.fails and holds.holds
    fixed = rc.repair(G, "r-robust", r=2)
    assert fixed.status == "optimal"
    from robustcheck.simulate.replay import replay

    replayed = replay(rc.graph.as_digraph(G), fails, steps=20)
    return {"fails": _json(fails.to_dict()), "holds": _json(holds.to_dict()),
            "measurement": _json(rc.measure(G).to_dict()), "repair": _json(fixed.to_dict()),
            "replayed": _json(fails.to_dict() | {"replay": replayed.to_dict()})}


def test_each_record_is_written_with_its_kind_first(saved):
    assert [saved[name]["kind"] for name in ("fails", "holds", "measurement", "repair", "replayed")] == \
        ["result", "result", "measurement", "repair", "result"]
    assert all(next(iter(data)) == "kind" for data in saved.values())


def test_a_result_is_written_as_the_repair_module_writes_its_verdicts():
    """robustcheck/repair/core.py keeps its own copy-free writer of verify --json: the declaration must give
    the same keys in the same order, with the same values (only ``kind`` added)."""
    from robustcheck.repair.core import _result_dict

    result = rc.verify(_graph(), "r-robust", r=2)
    assert result.to_dict() == {"kind": "result", **_result_dict(result)}
    assert list(result.to_dict())[1:] == list(_result_dict(result))


@pytest.mark.parametrize("name", ["fails", "holds", "measurement", "repair", "replayed"])
def test_every_record_round_trips_through_the_writer_and_the_loader(saved, name):
    data = saved[name]
    text = json.dumps(data)
    loaded = resultfile.parse_result(text, "saved.json")
    assert loaded == data and list(loaded) == list(data)
    assert resultfile.record_kind(loaded) == data["kind"]
    assert resultfile.is_measurement(loaded) == (name == "measurement")
    assert resultfile.is_repair(loaded) == (name == "repair")


@pytest.mark.parametrize("name", ["fails", "holds"])
def test_a_result_reads_back_into_the_same_result(saved, name):
    data = saved[name]
    again = rc.Result.from_dict(data)
    assert again.to_dict() == data
    assert again.verdict.value == data["verdict"] and again.certificate == data["certificate"]


def test_a_leader_design_round_trips_through_its_declaration():
    G = _graph()
    design = rc.minimum_leaders(G, "strong", r=2)
    data = _json(design.to_dict())
    assert data["kind"] == "design" and data["size"] == len(design.leaders)
    assert resultfile.validate_design(copy.deepcopy(data), "design.json") == data
    with pytest.raises(GraphInputError, match="design.json: kind is 'design'"):
        resultfile.validate_result(data, "design.json")


def test_a_replay_is_written_in_the_order_of_its_declaration(saved):
    written = [f.key for f in schema.REPLAY.fields if f.written]
    assert list(saved["replayed"]["replay"]) == written
    assert saved["replayed"]["replay"]["kind"] == "r-robust"  # the attack's kind: a nested record has no record kind


def test_the_bounds_of_a_measurement_are_written_by_their_own_declaration():
    measurement = rc.measure(_graph())
    data = measurement.to_dict()
    for name, bound in measurement.values.items():
        assert data[name] == bound.to_dict() == schema.BOUND.write(bound)
        assert data[name]["value"] == bound.value and data[name]["exact"] == bound.exact


# -- a wrong type in each declared field ---------------------------------------------

#: A value each type refuses.
_WRONG = {"integer": "wrong", "number": "wrong", "text": 17, "boolean": "wrong", "label": ["wrong"],
          "labels": "wrong", "object": "wrong", "sets": "wrong", "record": "wrong", "map": "wrong"}


def _typed_fields(record: Record, data: dict[str, Any], path: tuple[str, ...] = ()):
    """(path of keys, field) for every typed field of ``record``, and of the nested records ``data`` has."""
    for f in record.fields:
        if f.spread:
            assert f.record is not None
            for key in (f.spread() if callable(f.spread) else f.spread):
                if isinstance(data.get(key), dict):
                    yield from _typed_fields(f.record, data[key], (*path, key))
            continue
        if f.type in _WRONG:
            yield (*path, f.key), f
        if f.type == "record" and isinstance(data.get(f.key), dict):
            assert f.record is not None
            yield from _typed_fields(f.record, data[f.key], (*path, f.key))
    if record is schema.REPAIR:
        for key in ("before", "after"):  # checked as verify results with the repair's parameters
            if isinstance(data.get(key), dict):
                yield from _typed_fields(schema.RESULT, data[key], (*path, key))


def _cases(saved: dict[str, dict[str, Any]]):
    declared = {"fails": schema.RESULT, "holds": schema.RESULT, "measurement": schema.MEASUREMENT,
                "repair": schema.REPAIR, "replayed": schema.RESULT}
    for name, record in declared.items():
        for path, f in _typed_fields(record, saved[name]):
            yield name, path, f


def _with_wrong_type(data: dict, path: tuple, f) -> dict:
    """A copy of ``data`` whose field at ``path`` holds a value of the wrong type for its declaration ``f``."""
    bad = copy.deepcopy(data)
    target = bad
    for key in path[:-1]:
        target = target[key]
    target[path[-1]] = _WRONG[f.type]
    return bad


def test_the_loader_refuses_a_wrong_type_in_each_declared_field_naming_it(saved):
    checked = set()
    for name, path, f in _cases(saved):
        data = _with_wrong_type(saved[name], path, f)
        with pytest.raises(GraphInputError) as error:
            resultfile.validate_result(data, "bad.json")
        message = str(error.value)
        assert "\n" not in message, message
        assert message.startswith("bad.json: "), message
        assert ".".join(path) in message, (path, message)
        checked.add((name, ".".join(path)))
    # every record's typed fields were tried, nested ones included
    assert {("fails", "seconds"), ("fails", "graph.nodes"), ("measurement", "r.lower"),
            ("measurement", "leaders"), ("repair", "candidates.count"), ("repair", "before.engine"),
            ("repair", "proof.cut count"), ("replayed", "replay.F"), ("replayed", "replay.measured.in_hull"),
            ("replayed", "replay.adversary_model.f_total")} <= checked


def test_the_design_loader_refuses_a_wrong_type_in_each_declared_field():
    data = _json(rc.minimum_leaders(_graph(), "strong", r=2).to_dict())
    fields = list(_typed_fields(schema.DESIGN, data))
    assert len(fields) >= 10
    for path, f in fields:
        bad = _with_wrong_type(data, path, f)
        with pytest.raises(GraphInputError) as error:
            resultfile.validate_design(bad, "design.json")
        assert "\n" not in str(error.value) and ".".join(path) in str(error.value)


def test_a_declaration_checks_only_what_it_declares():
    """The generic check: a required key, a value the field refuses, a bound that follows n; other keys pass."""
    record = Record("a test record", (Field("a", "integer", need="required", high=lambda n: n),
                                      Field("b", "labels", limit=True), Field("c", "text", null=False)))
    c = schema._Checker("t.json")
    assert record.check(c, {"a": 3, "b": [1, 2], "extra": object()}, 3)
    with pytest.raises(GraphInputError, match="t.json: is not a test record \\(missing a\\)"):
        record.check(c, {"b": []}, 3)
    with pytest.raises(GraphInputError, match="t.json: a must be at most 3, got 4"):
        record.check(c, {"a": 4}, 3)
    with pytest.raises(GraphInputError, match="b lists 4 nodes, more than the graph's 3"):
        record.check(c, {"a": 1, "b": [1, 2, 3, 4]}, 3)
    with pytest.raises(GraphInputError, match="c must be a string, got None"):
        record.check(c, {"a": 1, "c": None}, 3)


# -- files saved without kind ------------------------------------------------------------

@pytest.mark.parametrize("name", ["fails", "holds", "measurement"])
def test_a_file_without_kind_still_loads_recognised_by_its_shape(saved, name, tmp_path):
    data = {k: v for k, v in saved[name].items() if k != "kind"}
    path = tmp_path / "old.json"
    path.write_text(json.dumps(data))
    loaded = resultfile.load_result(path)
    assert loaded == data and "kind" not in loaded
    assert resultfile.record_kind(loaded) == saved[name]["kind"]
    assert resultfile.is_measurement(loaded) == (name == "measurement")
    D = rc.graph.as_digraph(_graph())
    with_kind = resultfile.assess(saved[name], D)
    assert resultfile.assess(loaded, D) == with_kind and with_kind.claims


def test_a_kind_that_is_not_a_result_is_refused_in_one_line(saved):
    for kind in ("bogus", 3, ["result"]):
        data = dict(saved["holds"], kind=kind)
        with pytest.raises(GraphInputError) as error:
            resultfile.validate_result(data, "bad.json")
        assert str(error.value).startswith("bad.json: kind must be one of result, measurement, repair")
    data = dict(saved["measurement"], kind="result")  # the kind decides, not the shape
    with pytest.raises(GraphInputError, match="is not a robustcheck result \\(missing property\\)"):
        resultfile.validate_result(data, "bad.json")


def test_the_repair_report_uses_the_one_schema(saved):
    from robustcheck.report import repair as report_repair

    assert report_repair.is_repair is resultfile.is_repair
    assert not hasattr(report_repair, "check_repair")
    bad = copy.deepcopy(saved["repair"])
    bad["cost"] = "wrong"
    D = rc.graph.as_digraph(_graph())
    with pytest.raises(GraphInputError, match="cost must be a number"):
        report_repair.repair_context(bad, D, {})
