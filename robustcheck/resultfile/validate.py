"""Loading a saved result: JSON with robustcheck's limits, the declared schema (:mod:`.schema`), then the checks
across fields, the only checks written by hand.

A file names its record with ``kind`` (``result``, ``measurement``,
``repair``; ``design`` is a leader design, which no command reads back).
Files written before robustcheck recorded ``kind`` have none, except a
repair's: they are recognised by their shape, as earlier versions did (a
``property`` key: ``verify --json``; an ``r`` bound object and no
``property``: ``measure --json``), and load unchanged.
"""

from __future__ import annotations

import os
import re
import sys
from collections.abc import Callable, Mapping
from typing import Any

from ..errors import GraphInputError
from .schema import (
    _SHA256,
    DESIGN,
    GRAPH,
    MEASUREMENT,
    RECORDS,
    REPAIR,
    RESULT,
    _Checker,
    _label_key,
    _shown,
    measured,
)


def _check_params(c: _Checker, name: str, params: Any, n: int) -> None:
    """The parameters of property ``name``, as its type names them (:data:`robustcheck.properties.PARAMS`)."""
    from ..properties import PARAMS, PROPERTIES

    params = c.obj(params, "params")
    wanted = [PARAMS[key].key for key in PROPERTIES[name].parameters]
    for key in wanted:
        if key not in params:
            raise c.fail("params", f"of {name} must give {key}")
    extra = sorted(set(params) - set(wanted))
    if extra:
        raise c.fail("params", f"of {name} has no parameter {', '.join(map(_shown, extra))}")
    for p in PARAMS.values():
        if p.key not in params:
            continue
        if p.kind == "int":
            # Any level beyond 2n+3 is meaningless (docs/definitions.md, *Facts*); refuse it before any work.
            c.integer(params[p.key], f"params.{p.key}", 0, 2 * n + 3)
        else:
            c.labels(params[p.key], f"params.{p.key}", limit=n)


def _check_certificate(c: _Checker, name: str, verdict: str, certificate: Any, n: int) -> None:
    """The certificate's shape, as the property's type gives it per verdict (:meth:`Property.certificate_keys`)."""
    from ..properties import PROPERTIES

    if certificate is None:
        return  # whether a verdict needs one is the business of assess()
    keys = PROPERTIES[name].certificate_keys(verdict)
    article = "an" if name[:1] in "aeiour" else "a"
    if keys is None:
        raise c.fail("certificate", f"of {article} {name} '{verdict}' must be null, got {_shown(certificate)}")
    if isinstance(keys, str):  # one node label
        c.label(certificate, "certificate")
        return
    certificate = c.obj(certificate, "certificate")
    if sorted(certificate) != sorted(keys):
        raise c.fail("certificate", f"of {article} {name} '{verdict}' must have exactly the keys {', '.join(keys)}, "
                                    f"got {_shown(sorted(certificate))}")
    for key in keys:
        c.labels(certificate[key], f"certificate.{key}", limit=n)



def _check_bound(c: _Checker, key: str, bound: Any) -> None:
    """How the fields of a measured value agree (its declared fields, :data:`~.schema.BOUND`, are checked)."""
    lower, upper = bound["lower"], bound["upper"]
    if lower > upper:
        raise c.fail(key, f"has lower = {lower} above upper = {upper}")
    exact = bound.get("exact", lower == upper)
    c.boolean(exact, f"{key}.exact")
    if exact != (lower == upper):
        raise c.fail(f"{key}.exact", f"is {str(exact).lower()} but lower = {lower} and upper = {upper}")
    value = bound.get("value", lower if exact else None)
    if value != (lower if exact else None) or isinstance(value, bool):
        raise c.fail(f"{key}.value", f"must be {lower if exact else 'null'} (from lower and upper), got {_shown(value)}")
    if bound.get("witness") is not None and bound.get("witness_params") is None:
        raise c.fail(key, "has a witness but no witness_params")
    if bound.get("certification") is not None:
        _check_bound_certification(c, key, bound["certification"], lower)


def _check_bound_certification(c: _Checker, key: str, record: Any, lower: int) -> None:
    if key not in ("r", "s"):
        raise c.fail(f"{key}.certification", "is recorded only for the lower bounds of r and s")
    record = c.obj(record, f"{key}.certification")
    from ..properties import QUANTITIES

    check_certification(c.at(key), record, QUANTITIES[key].property.name, None, 0)
    params = c.obj(record.get("params"), f"{key}.certification.params")
    wanted = ("r",) if key == "r" else ("r", "s")
    if sorted(params) != sorted(wanted):
        raise c.fail(f"{key}.certification.params", f"must give {' and '.join(wanted)}, got {_shown(params)}")
    for name in wanted:
        c.integer(params[name], f"{key}.certification.params.{name}", 0)
    if record.get("certified") and params[wanted[-1]] != lower:
        raise c.fail(f"{key}.certification.params.{wanted[-1]}", f"must be the lower bound {lower}, "
                     f"got {_shown(params[wanted[-1]])}")


#: Costs are floats (the nearest to exact sums of whole units, robustcheck.repair.problem.scale_costs) and a
#: file's sum of them is in another order; compared with this relative slack.
_COST_SLACK = 1e-5


def _close(a: float, b: float) -> bool:
    return abs(a - b) <= _COST_SLACK * max(1.0, abs(a), abs(b))


def is_repair(data: Mapping[str, Any]) -> bool:
    """True for the JSON object of ``robustcheck repair --json`` (``kind`` is ``repair``)."""
    return isinstance(data, Mapping) and data.get("kind") == "repair"


def _label_set(labels: Any) -> frozenset[tuple[str, Any]]:
    return frozenset(_label_key(label) for label in labels or ())


def _check_sets(c: _Checker, value: Any, field: str, keys: tuple[str, ...], n: int) -> None:
    value = c.obj(value, field)
    if sorted(value) != sorted(keys):
        raise c.fail(field, f"must have exactly the sets {', '.join(keys)}, got {_shown(sorted(value))}")
    for key in keys:
        c.labels(value[key], f"{field}.{key}", limit=n)


def _check_repair(c: _Checker, data: Mapping[str, Any], n: int) -> None:
    """``repair --json`` (robustcheck/repair/result.py, ``Repair.to_dict``): the declared fields (:data:`REPAIR`),
    then how they agree."""
    REPAIR.check(c, data, n)
    name, params = data["property"], data["params"]
    _check_params(c, name, params, n)
    leader_kind = "leaders" in params
    arcs = data["arcs"]
    if "size" in data:
        size, wanted = data["size"], None if arcs is None else len(arcs)
        if size != wanted or (wanted is not None and (isinstance(size, bool) or not isinstance(size, int))):
            raise c.fail("size", f"must be the number of arcs ({'null' if wanted is None else wanted}), "
                                 f"got {_shown(size)}")
    if data.get("leaders_added") is not None and not leader_kind:
        raise c.fail("leaders_added", f"must be null for {name} (only strong and tlf take new leaders)")
    _check_repair_sets(c, data, ("C",) if leader_kind else ("S1", "S2"), n)
    candidates = data["candidates"]
    if candidates.get("arcs") is not None and candidates.get("count") not in (None, len(candidates["arcs"])):
        raise c.fail("candidates.count", f"is {candidates['count']} but candidates.arcs lists "
                                         f"{len(candidates['arcs'])} arcs")
    if candidates.get("leader costs") is not None and not leader_kind:
        raise c.fail("candidates.leader costs", f"must be absent for {name} (only strong and tlf take new leaders)")
    before = _check_repair_verdict(c, data, "before", n)
    after = _check_repair_verdict(c, data, "after", n)
    _check_repair_status(c, data, before, after)


def _check_repair_sets(c: _Checker, data: Mapping[str, Any], keys: tuple[str, ...], n: int) -> None:
    """The cuts of the lower-bound proof and the surviving counterexample: each has exactly the property's sets."""
    cuts = data["proof"].get("cuts")
    if cuts is not None:
        if not isinstance(cuts, list):
            raise c.fail("proof.cuts", f"must be a list of counterexamples, got {_shown(cuts)}")
        for position, cut in enumerate(cuts):
            _check_sets(c, cut, f"proof.cuts[{position}]", keys, n)
    if data.get("counterexample") is not None:
        _check_sets(c, data["counterexample"], "counterexample", keys, n)


def _check_repair_verdict(c: _Checker, data: Mapping[str, Any], key: str, n: int) -> str | None:
    """A repair's verdict on the original (``before``) or the repaired graph (``after``), at the repair's level."""
    result, name, params = data[key], data["property"], data["params"]
    if result is None:
        if key == "before":
            raise c.fail("before", "must be the verdict on the original graph (a verify --json object), got null")
        return None
    result = c.obj(result, key)

    def missing(k: str) -> GraphInputError:
        return c.fail(key, f"is not a verify result (missing {k})")

    if _check_verdict(c.at(key), result, n, missing) != name:
        raise c.fail(f"{key}.property", f"must be the repair's property {name}, got {_shown(result['property'])}")
    for level in ("r", "s", "F"):
        if result["params"].get(level) != params.get(level):
            raise c.fail(f"{key}.params.{level}", f"must be the repair's {level} = {params.get(level)}, got "
                                                  f"{_shown(result['params'].get(level))}")
    if "leaders" in params:
        # before: the repair's leaders; after: those and the new ones (robustcheck/repair/core.py)
        wanted_leaders = _label_set(params["leaders"]) | (
            _label_set(data.get("leaders_added")) if key == "after" else frozenset())
        if _label_set(result["params"].get("leaders")) != wanted_leaders:
            raise c.fail(f"{key}.params.leaders", "must be the repair's leaders"
                         + (" and the new ones (leaders_added)" if key == "after" else "")
                         + f", got {_shown(result['params'].get('leaders'))}")
    if result.get("graph") is not None and result["graph"]["nodes"] != n:
        raise c.fail(f"{key}.graph.nodes", f"must be the graph's {n} nodes, got {_shown(result['graph']['nodes'])}")
    return str(result["verdict"])


def _check_repair_status(c: _Checker, data: Mapping[str, Any], before: str | None, after: str | None) -> None:
    """What each status carries (robustcheck/repair/core.py), and that the costs add up."""
    status, arcs = data["status"], data["arcs"]

    def disagree(field: str, problem: str) -> GraphInputError:
        return c.fail(field, f"{problem} (status {status})")

    if after is not None and after != "holds":
        raise c.fail("after.verdict", f"must be 'holds' (a repair is re-verified), got {_shown(after)}")
    if status == "impossible":
        _nothing_but(disagree, data, ("arcs", "cost", "upper", "after"), "an impossible target has no repair")
        if before != "fails":
            raise disagree("before.verdict", f"must be 'fails': a graph that {before} is not impossible to repair")
        return
    if data.get("counterexample") is not None:
        raise disagree("counterexample", "must be null: only an impossible target has a surviving counterexample")
    if before == "unknown" and (status != "unknown" or arcs is not None):
        raise disagree("before.verdict", "is 'unknown', so no repair can be stated")
    if status in ("optimal", "upper-bound") and arcs is None:
        raise disagree("arcs", "must list the arcs of the repair")
    if arcs is None:
        _nothing_but(disagree, data, ("cost", "upper", "after", "leaders_added"), "no repair is known (arcs is null)",
                     when=True)
        return
    if after is None:
        raise disagree("after", "must be the verdict on the repaired graph")
    _check_costs(c, data, before, disagree)


def _nothing_but(disagree: Callable[[str, str], GraphInputError], data: Mapping[str, Any], keys: tuple[str, ...],
                 why: str, when: bool = False) -> None:
    """Each of ``keys`` is null (``why`` says why)."""
    for key in keys:
        if data.get(key) is not None:
            raise disagree(key, f"must be null when {why}" if when else f"must be null: {why}")


def _check_costs(c: _Checker, data: Mapping[str, Any], before: str | None,
                 disagree: Callable[[str, str], GraphInputError]) -> None:
    """A known repair's cost: its upper bound, the sum of its arcs and new leaders, at least the lower bound."""
    status, arcs, added = data["status"], data["arcs"], data.get("leaders_added")
    cost, lower, upper = data["cost"], data["lower"], data["upper"]
    if cost is None or upper is None or not _close(cost, upper):
        raise disagree("upper", f"must be the repair's cost {_shown(cost)}, got {_shown(upper)}")
    total = sum(float(arc["cost"]) for arc in arcs) + _leader_spending(c, data)
    if not _close(total, cost):
        raise c.fail("cost", f"is {_shown(cost)}, but the arcs{' and new leaders' if added else ''} cost {total:g}")
    if lower > cost and not _close(lower, cost):
        raise disagree("lower", f"is {_shown(lower)}, above the cost {_shown(cost)} of the repair")
    if status == "optimal" and not _close(lower, cost):
        raise disagree("lower", f"must be the cost {_shown(cost)} of an optimal repair, got {_shown(lower)}")
    if before == "holds" and (arcs or added or not _close(cost, 0.0)):
        raise disagree("arcs", "must be empty: the original graph already holds, so no arc is needed")


def _leader_spending(c: _Checker, data: Mapping[str, Any]) -> float:
    """What the new leaders cost, each priced by the candidates."""
    added = data.get("leaders_added")
    leader_costs = data["candidates"].get("leader costs") or {}
    if added and not leader_costs:
        raise c.fail("leaders_added", "lists new leaders, but candidates.leader costs gives none their cost")
    by_text = {str(label): value for label, value in leader_costs.items()}
    spent = 0.0
    for label in added or ():
        if str(label) not in by_text:
            raise c.fail("leaders_added", f"names {_shown(label)}, which candidates.leader costs does not price")
        spent += float(by_text[str(label)])
    return spent


def _shaped_kind(data: Mapping[str, Any]) -> str:
    """The kind of a file saved without ``kind`` (before robustcheck recorded it), from its shape."""
    if "property" in data:
        return "result"
    return "measurement" if isinstance(data.get("r"), Mapping) and "lower" in data["r"] else ""


def record_kind(data: Any) -> str | None:
    """The kind of a saved record: its ``kind`` field, or for an older file the one its shape shows; None if neither."""
    if not isinstance(data, Mapping):
        return None
    kind = data.get("kind")
    if kind is not None:
        return kind if isinstance(kind, str) else None
    return _shaped_kind(data) or None


def is_measurement(data: Mapping[str, Any]) -> bool:
    """True for the JSON object of ``measure --json`` (``kind`` is ``measurement``; without ``kind``, no
    ``property`` key and bounds as objects)."""
    return record_kind(data) == "measurement"


def validate_result(data: Any, source: str = "the result") -> dict[str, Any]:
    """Check ``data`` against the schema of a saved result and return it; the one place that does.

    The record is the one its ``kind`` names; a file without ``kind``
    (saved by an earlier robustcheck) is recognised by its shape.

    Raises
    ------
    GraphInputError
        One line naming ``source``, the field and what is wrong with it.
    """
    c = _Checker(source)
    if not isinstance(data, dict):
        raise GraphInputError(source, "is not a robustcheck result (expected a JSON object)")
    kind = data.get("kind")
    if kind is None:
        if "error" in data and "graph" not in data:
            raise GraphInputError(source, f"records an error, not a result: {_shown(data['error'])}")
        if "property" not in data and "r" not in data:
            raise GraphInputError(source, "is not a robustcheck result (neither 'property' of verify --json nor 'r' "
                                          "of measure --json)")
        kind = "result" if "property" in data else "measurement"
    elif kind == "design":
        raise c.fail("kind", "is 'design': a leader design (leaders --json) is not a result report, replay and "
                             "check-proof read")
    elif not isinstance(kind, str) or kind not in RECORDS:
        raise c.fail("kind", f"must be one of {', '.join(k for k in RECORDS if k != 'design')} or absent, got "
                             f"{_shown(kind)}")
    if not isinstance(data.get("graph"), dict) or "nodes" not in data["graph"]:
        raise GraphInputError(source, "is not a robustcheck result (no 'graph' object with 'nodes')")
    n = GRAPH.check(c, data["graph"], 0, field="graph")["nodes"]
    c.text(data.get("command"), "command", optional=True)
    if kind == "measurement":
        _check_measurement(c, data, n)
    elif kind == "repair":
        _check_repair(c, data, n)
    else:
        _check_verdict(c, data, n, lambda key: GraphInputError(source, f"is not a robustcheck result (missing {key})"))
    return data


def _check_measurement(c: _Checker, data: Mapping[str, Any], n: int) -> None:
    """``measure --json``: the declared fields (:data:`MEASUREMENT`), each bound's agreement, and the leaders."""
    if data.get("kind") is None and not isinstance(data.get("r"), dict):  # a file of before kind: told by its r
        raise c.fail("r", f"must be the bound object of measure --json, got {_shown(data.get('r'))}")
    MEASUREMENT.check(c, data, n)
    if not any(key in data for key in measured()):
        raise c.fail("kind", "is 'measurement', but the record has no measured value")
    for key in measured():
        if key in data:
            _check_bound(c, key, data[key])
    from ..properties import QUANTITIES

    led = [key for key, q in QUANTITIES.items() if key in data and "leaders" in q.fixed]
    if led and data.get("leaders") is None:
        raise c.fail("leaders", f"must be given with {' and '.join(led)}")


def validate_design(data: Any, source: str = "the design") -> dict[str, Any]:
    """Check the JSON object of ``leaders --json`` against its declaration (:data:`~.schema.DESIGN`) and return it.

    Raises
    ------
    GraphInputError
        One line naming ``source`` and the field.
    """
    c = _Checker(source)
    if not isinstance(data, dict) or not isinstance(data.get("graph"), dict):
        raise GraphInputError(source, "is not a leader design (no 'graph' object)")
    n = GRAPH.check(c, data["graph"], 0, field="graph")["nodes"]
    DESIGN.check(c, data, n)
    return data


def _check_verdict(c: _Checker, data: Mapping[str, Any], n: int, missing: Callable[[str], GraphInputError]) -> str:
    """The fields of a ``verify --json`` object (at the top level, or a repair's before and after); its property."""
    RESULT.check(c, data, n, missing)
    name = data["property"]
    _check_params(c, name, data["params"], n)
    _check_certificate(c, name, data["verdict"], data.get("certificate"), n)
    if data.get("certification") is not None:
        check_certification(c, data["certification"], name, data["verdict"], n)
    return str(name)


#: The one encoding a DRAT certification record may name (robustcheck.certify.encode.ENCODING).
_ENCODINGS = ("robustcheck-certify-1",)
_FILE_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]{0,200}\Z")


def _certified_by(name: str) -> str | None:
    from ..properties import PROPERTIES

    kind = PROPERTIES.get(name)
    return None if kind is None else kind.certified_by


def _certified_names(kind: str) -> list[str]:
    from ..properties import property_names

    return property_names(lambda t: t.certified_by == kind)


def check_certification(c: _Checker, record: Any, name: str | None, verdict: str | None, n: int) -> None:
    """The ``certification`` object of a result or a bound (robustcheck.certify.core): every field strictly."""
    record = c.obj(record, "certification")
    c = c.at("certification")
    c.boolean(record.get("certified"), "certified")
    kind = record.get("kind")
    if kind not in ("drat", "order"):
        raise c.fail("kind", f"must be 'drat' or 'order', got {_shown(kind)}")
    if name is not None and kind != _certified_by(name):
        raise c.fail("kind", f"{kind!r} certifies only {' and '.join(_certified_names(kind))}, not {name}")
    if record["certified"] and verdict is not None and verdict != "holds":
        raise c.fail("certified", f"can be true only for a holds verdict, not {verdict}")
    if not record["certified"]:
        c.text(record.get("reason"), "reason")
    c.text(record.get("note"), "note", optional=True)
    if kind == "order":
        c.text(record.get("checker"), "checker")
        if record["certified"]:
            c.labels(record.get("order"), "order", limit=n)
        return
    if record.get("encoding") not in _ENCODINGS:
        raise c.fail("encoding", f"must be one of {', '.join(_ENCODINGS)}, got {_shown(record.get('encoding'))}")
    parts = ("cnf", "proof") if record["certified"] else tuple(p for p in ("cnf", "proof") if p in record)
    for part in parts:
        entry = c.obj(record.get(part), part)
        sub = c.at(part)
        if entry.get("file") is not None:
            sub.text(entry["file"], "file")
            if not _FILE_NAME.match(entry["file"]):
                raise sub.fail("file", f"must be a plain file name (no folder), got {_shown(entry['file'])}")
        sha = entry.get("sha256")
        if not isinstance(sha, str) or not _SHA256.match(sha):
            raise sub.fail("sha256", f"must be 64 lowercase hexadecimal digits, got {_shown(sha)}")
        sub.integer(entry.get("bytes"), "bytes", low=0)
        for key in ("variables", "clauses") if part == "cnf" else ("lines",):
            sub.integer(entry.get(key), key, low=0)
        if part == "proof" and entry.get("format") != "DRAT":
            raise sub.fail("format", f"must be 'DRAT', got {_shown(entry.get('format'))}")
    c.text(record.get("solver"), "solver", optional=True)
    checks = record.get("checks", [])
    if not isinstance(checks, list):
        raise c.fail("checks", f"must be a list, got {_shown(checks)}")
    for k, entry in enumerate(checks):
        entry = c.obj(entry, f"checks[{k}]")
        sub = c.at(f"checks[{k}]")
        sub.text(entry.get("checker"), "checker")
        if entry.get("verdict") not in ("VERIFIED", "REJECTED"):
            raise sub.fail("verdict", f"must be VERIFIED or REJECTED, got {_shown(entry.get('verdict'))}")
        sub.number(entry.get("seconds"), "seconds", low=0)
        sub.text(entry.get("reason"), "reason", optional=True)
    if record["certified"] and (not checks or any(e["verdict"] != "VERIFIED" for e in checks)):
        raise c.fail("checks", "must hold at least one check, all VERIFIED, when certified is true")
    seconds = record.get("seconds")
    if seconds is not None:
        for key, value in c.obj(seconds, "seconds").items():
            c.at("seconds").number(value, str(key), low=0)


def check_result(data: Any, source: str = "the result") -> None:
    """Raise GraphInputError unless ``data`` is a valid saved result (see :func:`validate_result`)."""
    validate_result(data, source)


def parse_result(text: str, source: str) -> dict[str, Any]:
    """The validated result in ``text`` (JSON with robustcheck's limits; see :func:`validate_result`)."""
    from ..io._common import parse_json

    return validate_result(parse_json(source, text), source)


def load_result(path: str | os.PathLike) -> dict[str, Any]:
    """Read and validate the JSON object of ``verify --json``, ``measure --json`` or ``repair --json``; ``-`` reads stdin.

    Raises
    ------
    GraphInputError
        When the file is missing or unreadable, is not JSON, or does not
        fit the schema (:func:`validate_result`).
    """
    from ..io import read_text_file

    path = os.fspath(path)
    if path == "-":
        try:
            text = sys.stdin.read()
        except UnicodeDecodeError as error:
            raise GraphInputError("<stdin>", f"not UTF-8 text (byte {error.start})") from None
        return parse_result(text, "<stdin>")
    return parse_result(read_text_file(path, "result"), path)
