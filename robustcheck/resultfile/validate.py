"""Loading a saved result: JSON with robustcheck's limits, then the schema, then the checks across fields."""

from __future__ import annotations

import os
import re
import sys
from collections.abc import Callable, Mapping
from typing import Any

from ..errors import GraphInputError
from .schema import _MAX_TRAJECTORY, _SHA256, _VERDICTS, MEASURED, _Checker, _shown


def _check_graph(c: _Checker, value: Any) -> Mapping[str, Any]:
    from ..io import FORMATS

    graph = c.obj(value, "graph")
    c.integer(graph.get("nodes"), "graph.nodes", 1)
    if "edges" in graph:
        c.integer(graph["edges"], "graph.edges", 0)
    if "directed" in graph:
        c.boolean(graph["directed"], "graph.directed")
    if graph.get("sha256") is not None and not (isinstance(graph["sha256"], str) and _SHA256.match(graph["sha256"])):
        raise c.fail("graph.sha256", f"must be 64 hexadecimal digits, got {_shown(graph['sha256'])}")
    c.text(graph.get("file"), "graph.file", optional=True)
    if graph.get("format") is not None and (not isinstance(graph["format"], str) or graph["format"] not in FORMATS):
        raise c.fail("graph.format", f"must be one of {', '.join(FORMATS)}, got {_shown(graph['format'])}")
    if "undirected" in graph:
        c.boolean(graph["undirected"], "graph.undirected")
    if "header" in graph:
        c.boolean(graph["header"], "graph.header")
    return graph


def _check_params(c: _Checker, name: str, params: Any, n: int) -> None:
    from ..properties import PROPERTIES

    params = c.obj(params, "params")
    wanted = ["set" if key == "S" else key for key in PROPERTIES[name].parameters]
    for key in wanted:
        if key not in params:
            raise c.fail("params", f"of {name} must give {key}")
    extra = sorted(set(params) - set(wanted))
    if extra:
        raise c.fail("params", f"of {name} has no parameter {', '.join(map(_shown, extra))}")
    for key in ("r", "s", "F"):
        if key in params:
            # Any level beyond 2n+3 is meaningless (docs/definitions.md, *Facts*); refuse it before any work.
            c.integer(params[key], f"params.{key}", 0, 2 * n + 3)
    for key in ("set", "leaders"):
        if key in params:
            c.labels(params[key], f"params.{key}", limit=n)


def _check_certificate(c: _Checker, name: str, verdict: str, certificate: Any, n: int) -> None:
    from ..properties import PROPERTIES, LeaderProperty, PairProperty

    kind = PROPERTIES[name]
    if certificate is None:
        return  # whether a verdict needs one is the business of assess()
    if name == "r-reachable":
        if verdict != "holds":
            raise c.fail("certificate", f"of an r-reachable '{verdict}' must be null, got {_shown(certificate)}")
        c.label(certificate, "certificate")
        return
    certificate = c.obj(certificate, "certificate")
    if verdict == "fails":
        keys: tuple[str, ...] = ("S1", "S2") if issubclass(kind, PairProperty) else ("C",)
    elif verdict == "holds" and issubclass(kind, LeaderProperty):
        keys = ("order",)
    else:
        raise c.fail("certificate", f"of a {name} '{verdict}' must be null, got {_shown(certificate)}")
    if sorted(certificate) != sorted(keys):
        raise c.fail("certificate", f"of a {name} '{verdict}' must have exactly the keys {', '.join(keys)}, "
                                    f"got {_shown(sorted(certificate))}")
    for key in keys:
        c.labels(certificate[key], f"certificate.{key}", limit=n)


def _check_replay(c: _Checker, replay: Any, n: int, name: str = "replay") -> None:
    replay = c.obj(replay, name)
    for key in ("attack", "behavior", "failure", "kind", "note"):
        c.text(replay.get(key), f"{name}.{key}", optional=True)
    for key in ("F", "steps"):
        if replay.get(key) is not None:
            c.integer(replay[key], f"{name}.{key}", -1 if key == "F" else 0)
    for key in ("adversaries", "leaders"):
        if replay.get(key) is not None:
            c.labels(replay[key], f"{name}.{key}", limit=n)
    for key in ("failure_shown", "attack_exists"):
        if replay.get(key) is not None:
            c.boolean(replay[key], f"{name}.{key}")
    reference = replay.get("reference")
    if reference is not None:
        if not isinstance(reference, list):
            raise c.fail(f"{name}.reference", f"must be a list of [step, value] pairs, got {_shown(reference)}")
        for position, pair in enumerate(reference):
            if not (isinstance(pair, list) and len(pair) == 2):
                raise c.fail(f"{name}.reference[{position}]", f"must be a [step, value] pair, got {_shown(pair)}")
            c.integer(pair[0], f"{name}.reference[{position}][0]", 0)
            c.number(pair[1], f"{name}.reference[{position}][1]")
    if replay.get("measured") is not None:
        measured = c.obj(replay["measured"], f"{name}.measured")
        for key in ("final_spread", "max_error"):
            c.number(measured.get(key), f"{name}.measured.{key}", optional=True)
        if measured.get("converged_step") is not None:
            c.integer(measured["converged_step"], f"{name}.measured.converged_step", 0)
        if measured.get("in_hull") is not None:
            c.boolean(measured["in_hull"], f"{name}.measured.in_hull")
    if replay.get("adversary_model") is not None:
        model = c.obj(replay["adversary_model"], f"{name}.adversary_model")
        for key in ("f_total", "f_local"):
            if model.get(key) is not None:
                c.boolean(model[key], f"{name}.adversary_model.{key}")
    if replay.get("pinned") is not None:
        for pin, entry in c.obj(replay["pinned"], f"{name}.pinned").items():
            entry = c.obj(entry, f"{name}.pinned.{pin}")
            c.labels(entry.get("nodes", []), f"{name}.pinned.{pin}.nodes", limit=n)
            c.number(entry.get("value"), f"{name}.pinned.{pin}.value", optional=True)
    if replay.get("trajectory") is not None:
        trajectory = c.obj(replay["trajectory"], f"{name}.trajectory")
        steps = trajectory.get("steps", [])
        if not isinstance(steps, list) or len(steps) > _MAX_TRAJECTORY:
            raise c.fail(f"{name}.trajectory.steps", f"must be a list of at most {_MAX_TRAJECTORY} steps")
        for position, step in enumerate(steps):
            c.integer(step, f"{name}.trajectory.steps[{position}]", 0)
        agents = c.labels(trajectory.get("agents", []), f"{name}.trajectory.agents", limit=n)
        values = trajectory.get("values", [])
        if not isinstance(values, list) or len(values) != len(steps):
            raise c.fail(f"{name}.trajectory.values", "must be a list with one row per step")
        for position, row in enumerate(values):
            if not isinstance(row, list) or len(row) != len(agents):
                raise c.fail(f"{name}.trajectory.values[{position}]", "must be a list with one value per agent")
            for column, value in enumerate(row):
                c.number(value, f"{name}.trajectory.values[{position}][{column}]")
        if trajectory.get("roles") is not None:
            for key, role in c.obj(trajectory["roles"], f"{name}.trajectory.roles").items():
                c.text(role, f"{name}.trajectory.roles.{key}")


def _check_bound(c: _Checker, key: str, bound: Any) -> None:
    bound = c.obj(bound, key)
    lower = c.integer(bound.get("lower"), f"{key}.lower", -1)
    upper = c.integer(bound.get("upper"), f"{key}.upper", -1)
    if lower > upper:
        raise c.fail(key, f"has lower = {lower} above upper = {upper}")
    exact = bound.get("exact", lower == upper)
    c.boolean(exact, f"{key}.exact")
    if exact != (lower == upper):
        raise c.fail(f"{key}.exact", f"is {str(exact).lower()} but lower = {lower} and upper = {upper}")
    value = bound.get("value", lower if exact else None)
    if value != (lower if exact else None) or isinstance(value, bool):
        raise c.fail(f"{key}.value", f"must be {lower if exact else 'null'} (from lower and upper), got {_shown(value)}")
    witness = bound.get("witness")
    if witness is not None:
        for name, members in c.obj(witness, f"{key}.witness").items():
            c.labels(members, f"{key}.witness.{name}")
    if bound.get("witness_params") is not None:
        params = c.obj(bound["witness_params"], f"{key}.witness_params")
        for name, value in params.items():
            if name == "leaders":
                c.labels(value, f"{key}.witness_params.leaders")
            else:
                c.integer(value, f"{key}.witness_params.{name}", 0)
    elif witness is not None:
        raise c.fail(key, "has a witness but no witness_params")
    c.text(bound.get("engine"), f"{key}.engine", optional=True)
    c.number(bound.get("seconds"), f"{key}.seconds", optional=True, low=0)
    c.text(bound.get("note"), f"{key}.note", optional=True)
    if bound.get("certification") is not None:
        if key not in ("r", "s"):
            raise c.fail(f"{key}.certification", "is recorded only for the lower bounds of r and s")
        record = c.obj(bound["certification"], f"{key}.certification")
        check_certification(c.at(key), record, "r-robust" if key == "r" else "rs-robust", None, 0)
        params = c.obj(record.get("params"), f"{key}.certification.params")
        wanted = ("r",) if key == "r" else ("r", "s")
        if sorted(params) != sorted(wanted):
            raise c.fail(f"{key}.certification.params", f"must give {' and '.join(wanted)}, got {_shown(params)}")
        for name in wanted:
            c.integer(params[name], f"{key}.certification.params.{name}", 0)
        if record.get("certified") and params[wanted[-1]] != lower:
            raise c.fail(f"{key}.certification.params.{wanted[-1]}", f"must be the lower bound {lower}, "
                         f"got {_shown(params[wanted[-1]])}")


#: What ``repair`` can make true, and the statuses of its answer (those of robustcheck.repair.STATUSES).
REPAIRABLE = ("r-robust", "rs-robust", "strong", "tlf")
REPAIR_STATUSES = ("optimal", "upper-bound", "unknown", "impossible")
#: Costs are floats (the nearest to exact sums of whole units, robustcheck.repair.problem.scale_costs) and a
#: file's sum of them is in another order; compared with this relative slack.
_COST_SLACK = 1e-5


def _close(a: float, b: float) -> bool:
    return abs(a - b) <= _COST_SLACK * max(1.0, abs(a), abs(b))


def is_repair(data: Mapping[str, Any]) -> bool:
    """True for the JSON object of ``robustcheck repair --json`` (``kind`` is ``repair``)."""
    return isinstance(data, Mapping) and data.get("kind") == "repair"


def _check_arcs(c: _Checker, value: Any, field: str, n: int) -> list[Mapping[str, Any]]:
    if not isinstance(value, list):
        raise c.fail(field, f"must be a list of arcs, got {_shown(value)}")
    if len(value) > n * (n - 1):
        raise c.fail(field, f"lists {len(value)} arcs, more than the {n * (n - 1)} a graph on {n} nodes can have")
    seen: dict[tuple[Any, Any], int] = {}
    for position, arc in enumerate(value):
        arc = c.obj(arc, f"{field}[{position}]")
        for end in ("source", "target"):
            if end not in arc:
                raise c.fail(f"{field}[{position}]", f"must have a {end}")
            c.label(arc[end], f"{field}[{position}].{end}")
        c.number(arc.get("cost"), f"{field}[{position}].cost", low=0)
        key = (_label_key(arc["source"]), _label_key(arc["target"]))
        if key[0] == key[1]:
            raise c.fail(f"{field}[{position}]", f"is the self-loop {_shown(arc['source'])} -> itself")
        if key in seen:
            raise c.fail(f"{field}[{position}]", f"repeats the arc {_shown(arc['source'])} -> "
                                                 f"{_shown(arc['target'])} of {field}[{seen[key]}]")
        seen[key] = position
    return value


def _label_key(label: Any) -> tuple[str, Any]:
    """A label as a dictionary key that keeps the text "1" apart from the number 1 (two nodes)."""
    return ("text", label) if isinstance(label, str) else ("number", label)


def _label_set(labels: Any) -> frozenset[tuple[str, Any]]:
    return frozenset(_label_key(label) for label in labels or ())


def _check_sets(c: _Checker, value: Any, field: str, keys: tuple[str, ...], n: int) -> None:
    value = c.obj(value, field)
    if sorted(value) != sorted(keys):
        raise c.fail(field, f"must have exactly the sets {', '.join(keys)}, got {_shown(sorted(value))}")
    for key in keys:
        c.labels(value[key], f"{field}.{key}", limit=n)


def _check_repair(c: _Checker, data: Mapping[str, Any], n: int) -> None:
    """The fields of ``repair --json`` (robustcheck/repair/result.py, ``Repair.to_dict``) and how they agree."""
    name = data.get("property")
    if not isinstance(name, str) or name not in REPAIRABLE:
        raise c.fail("property", f"of a repair must be one of {', '.join(REPAIRABLE)}, got {_shown(name)}")
    for key in ("params", "status", "arcs", "cost", "lower", "upper", "proof", "before", "after", "candidates",
                "seconds"):
        if key not in data:
            raise GraphInputError(c.source, f"is not a repair result (missing {key})")
    status = data["status"]
    if not isinstance(status, str) or status not in REPAIR_STATUSES:
        raise c.fail("status", f"must be one of {', '.join(REPAIR_STATUSES)}, got {_shown(status)}")
    params = data["params"]
    _check_params(c, name, params, n)
    leader_kind = "leaders" in params
    for key in ("description", "method", "reason", "master", "engine"):
        c.text(data.get(key), key, optional=True)
    if data.get("exact") is not None:
        c.boolean(data["exact"], "exact")
    c.number(data["seconds"], "seconds", low=0)
    if data.get("stats") is not None:
        c.obj(data["stats"], "stats")
    arcs = None if data["arcs"] is None else _check_arcs(c, data["arcs"], "arcs", n)
    if "undirected" in data:
        c.boolean(data["undirected"], "undirected")
    if data.get("size") is not None or "size" in data:
        size = data.get("size")
        if (arcs is None and size is not None) or (arcs is not None and (
                isinstance(size, bool) or not isinstance(size, int) or size != len(arcs))):
            raise c.fail("size", f"must be the number of arcs ({'null' if arcs is None else len(arcs)}), "
                                 f"got {_shown(size)}")
    added = data.get("leaders_added")
    if added is not None:
        if not leader_kind:
            raise c.fail("leaders_added", f"must be null for {name} (only strong and tlf take new leaders)")
        c.labels(added, "leaders_added", limit=n)
    for key in ("cost", "upper"):
        c.number(data[key], key, optional=True, low=0)
    c.number(data["lower"], "lower", low=0)
    proof = c.obj(data["proof"], "proof")
    for key in ("lower bound", "kind", "upper bound", "note"):
        c.text(proof.get(key), f"proof.{key}", optional=True)
    if proof.get("cut count") is not None:
        c.integer(proof["cut count"], "proof.cut count", 0)
    keys: tuple[str, ...] = ("C",) if leader_kind else ("S1", "S2")
    cuts = proof.get("cuts")
    if cuts is not None:
        if not isinstance(cuts, list):
            raise c.fail("proof.cuts", f"must be a list of counterexamples, got {_shown(cuts)}")
        for position, cut in enumerate(cuts):
            _check_sets(c, cut, f"proof.cuts[{position}]", keys, n)
    if data.get("counterexample") is not None:
        _check_sets(c, data["counterexample"], "counterexample", keys, n)
    candidates = c.obj(data["candidates"], "candidates")
    c.text(candidates.get("given"), "candidates.given", optional=True)
    c.text(candidates.get("file"), "candidates.file", optional=True)
    if candidates.get("weighted") is not None:
        c.boolean(candidates["weighted"], "candidates.weighted")
    if candidates.get("count") is not None:
        c.integer(candidates["count"], "candidates.count", 0, n * (n - 1))
    if candidates.get("arcs") is not None:
        listed = _check_arcs(c, candidates["arcs"], "candidates.arcs", n)
        if candidates.get("count") is not None and candidates["count"] != len(listed):
            raise c.fail("candidates.count", f"is {candidates['count']} but candidates.arcs lists {len(listed)} arcs")
    if candidates.get("leader costs") is not None:
        if not leader_kind:
            raise c.fail("candidates.leader costs", f"must be absent for {name} (only strong and tlf take new leaders)")
        for label, value in c.obj(candidates["leader costs"], "candidates.leader costs").items():
            c.number(value, f"candidates.leader costs.{label}", low=0)
    # the verdicts on the original and on the repaired graph
    verdicts = {}
    for key in ("before", "after"):
        if data[key] is None:
            if key == "before":
                raise c.fail("before", "must be the verdict on the original graph (a verify --json object), got null")
            continue
        sub = c.at(key)
        result = c.obj(data[key], key)
        def missing(k: str, key: str = key) -> GraphInputError:
            return c.fail(key, f"is not a verify result (missing {k})")

        if _check_verdict(sub, result, n, missing) != name:
            raise c.fail(f"{key}.property", f"must be the repair's property {name}, got {_shown(result['property'])}")
        for level in ("r", "s", "F"):
            if result["params"].get(level) != params.get(level):
                raise c.fail(f"{key}.params.{level}", f"must be the repair's {level} = {params.get(level)}, got "
                                                      f"{_shown(result['params'].get(level))}")
        if leader_kind:
            # before: the repair's leaders; after: those and the new ones (robustcheck/repair/core.py)
            wanted_leaders = _label_set(params["leaders"]) | (
                _label_set(data.get("leaders_added")) if key == "after" else frozenset())
            if _label_set(result["params"].get("leaders")) != wanted_leaders:
                raise c.fail(f"{key}.params.leaders", "must be the repair's leaders"
                             + (" and the new ones (leaders_added)" if key == "after" else "")
                             + f", got {_shown(result['params'].get('leaders'))}")
        if result.get("graph") is not None:
            graph = _check_graph(sub, result["graph"])
            if graph["nodes"] != n:
                raise c.fail(f"{key}.graph.nodes", f"must be the graph's {n} nodes, got {_shown(graph['nodes'])}")
        verdicts[key] = result["verdict"]
    before, after = verdicts["before"], verdicts.get("after")
    if data.get("replay") is not None:
        replay = c.obj(data["replay"], "replay")
        _check_replay(c, replay.get("before"), n, "replay.before")
        _check_replay(c, replay.get("after"), n, "replay.after")
        for key in ("sets_held", "attack_defeated"):
            if replay["after"].get(key) is not None:
                c.boolean(replay["after"][key], f"replay.after.{key}")
        c.text(replay["after"].get("statement"), "replay.after.statement", optional=True)
    # how the fields agree (robustcheck/repair/core.py: what each status carries)
    cost, lower, upper = data["cost"], data["lower"], data["upper"]

    def disagree(field: str, problem: str) -> GraphInputError:
        return c.fail(field, f"{problem} (status {status})")

    if after is not None and after != "holds":
        raise c.fail("after.verdict", f"must be 'holds' (a repair is re-verified), got {_shown(after)}")
    if status == "impossible":
        for key, value in (("arcs", arcs), ("cost", cost), ("upper", upper), ("after", data["after"])):
            if value is not None:
                raise disagree(key, "must be null: an impossible target has no repair")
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
        for key, value in (("cost", cost), ("upper", upper), ("after", data["after"]), ("leaders_added", added)):
            if value is not None:
                raise disagree(key, "must be null when no repair is known (arcs is null)")
        return
    if after is None:
        raise disagree("after", "must be the verdict on the repaired graph")
    if cost is None or upper is None or not _close(cost, upper):
        raise disagree("upper", f"must be the repair's cost {_shown(cost)}, got {_shown(upper)}")
    leader_costs = candidates.get("leader costs") or {}
    if added and not leader_costs:
        raise c.fail("leaders_added", "lists new leaders, but candidates.leader costs gives none their cost")
    by_text = {str(label): value for label, value in leader_costs.items()}
    spent = 0.0
    for label in added or ():
        if str(label) not in by_text:
            raise c.fail("leaders_added", f"names {_shown(label)}, which candidates.leader costs does not price")
        spent += float(by_text[str(label)])
    total = sum(float(arc["cost"]) for arc in arcs) + spent
    if not _close(total, cost):
        raise c.fail("cost", f"is {_shown(cost)}, but the arcs{' and new leaders' if added else ''} cost {total:g}")
    if lower > cost and not _close(lower, cost):
        raise disagree("lower", f"is {_shown(lower)}, above the cost {_shown(cost)} of the repair")
    if status == "optimal" and not _close(lower, cost):
        raise disagree("lower", f"must be the cost {_shown(cost)} of an optimal repair, got {_shown(lower)}")
    if before == "holds" and (arcs or added or not _close(cost, 0.0)):
        raise disagree("arcs", "must be empty: the original graph already holds, so no arc is needed")


def is_measurement(data: Mapping[str, Any]) -> bool:
    """True for the JSON object of ``measure --json`` (no ``property`` key, bounds as objects)."""
    return "property" not in data and isinstance(data.get("r"), Mapping) and "lower" in data["r"]


def validate_result(data: Any, source: str = "the result") -> dict[str, Any]:
    """Check ``data`` against the schema of a saved result and return it; the one place that does.

    Raises
    ------
    GraphInputError
        One line naming ``source``, the field and what is wrong with it.
    """
    c = _Checker(source)
    if not isinstance(data, dict):
        raise GraphInputError(source, "is not a robustcheck result (expected a JSON object)")
    if "error" in data and "graph" not in data:
        raise GraphInputError(source, f"records an error, not a result: {_shown(data['error'])}")
    if "property" not in data and "r" not in data:
        raise GraphInputError(source, "is not a robustcheck result (neither 'property' of verify --json nor 'r' "
                                      "of measure --json)")
    if not isinstance(data.get("graph"), dict) or "nodes" not in data["graph"]:
        raise GraphInputError(source, "is not a robustcheck result (no 'graph' object with 'nodes')")
    n = _check_graph(c, data["graph"])["nodes"]
    c.text(data.get("command"), "command", optional=True)
    if "property" not in data:  # measure --json
        if not isinstance(data.get("r"), dict):
            raise c.fail("r", f"must be the bound object of measure --json, got {_shown(data.get('r'))}")
        if data.get("leaders") is not None:
            c.labels(data["leaders"], "leaders", limit=n)
        for key in MEASURED:
            if key in data:
                _check_bound(c, key, data[key])
        if ("strong_r" in data or "tlf_F" in data) and data.get("leaders") is None:
            raise c.fail("leaders", "must be given with strong_r and tlf_F")
        return data
    if data.get("kind") is not None:
        if data["kind"] != "repair":
            raise c.fail("kind", f"must be 'repair' (the output of repair --json) or absent, got {_shown(data['kind'])}")
        _check_repair(c, data, n)
        return data
    _check_verdict(c, data, n, lambda key: GraphInputError(source, f"is not a robustcheck result (missing {key})"))
    if data.get("replay") is not None:
        _check_replay(c, data["replay"], n)
    return data


def _check_verdict(c: _Checker, data: Mapping[str, Any], n: int, missing: Callable[[str], GraphInputError]) -> str:
    """The fields of a ``verify --json`` object (at the top level, or a repair's before and after); its property."""
    from ..properties import PROPERTIES

    name = data.get("property")
    if not isinstance(name, str) or name not in PROPERTIES:
        raise c.fail("property", f"must be one of {', '.join(PROPERTIES)}, got {_shown(name)}")
    for key in ("params", "verdict", "engine", "seconds"):
        if key not in data:
            raise missing(key)
    if not isinstance(data["verdict"], str) or data["verdict"] not in _VERDICTS:
        raise c.fail("verdict", f"must be one of {', '.join(_VERDICTS)}, got {_shown(data['verdict'])}")
    _check_params(c, name, data["params"], n)
    _check_certificate(c, name, data["verdict"], data.get("certificate"), n)
    c.text(data["engine"], "engine")
    c.number(data["seconds"], "seconds", low=0)
    if data.get("stats") is not None:
        c.obj(data["stats"], "stats")
    if data.get("certification") is not None:
        check_certification(c, data["certification"], name, data["verdict"], n)
    return name


#: The one encoding a DRAT certification record may name (robustcheck.certify.encode.ENCODING).
_ENCODINGS = ("robustcheck-certify-1",)
_FILE_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]{0,200}\Z")


def check_certification(c: _Checker, record: Any, name: str | None, verdict: str | None, n: int) -> None:
    """The ``certification`` object of a result or a bound (robustcheck.certify.core): every field strictly."""
    record = c.obj(record, "certification")
    c = c.at("certification")
    c.boolean(record.get("certified"), "certified")
    kind = record.get("kind")
    if kind not in ("drat", "order"):
        raise c.fail("kind", f"must be 'drat' or 'order', got {_shown(kind)}")
    if name is not None and kind == "drat" and name not in ("r-robust", "rs-robust"):
        raise c.fail("kind", f"'drat' certifies only r-robust and rs-robust, not {name}")
    if record["certified"] and verdict is not None and verdict != "holds":
        raise c.fail("certified", f"can be true only for a holds verdict, not {verdict}")
    if not record["certified"]:
        c.text(record.get("reason"), "reason")
    c.text(record.get("note"), "note", optional=True)
    if name is not None and kind == "order" and name not in ("strong", "tlf"):
        raise c.fail("kind", f"'order' certifies only strong and tlf, not {name}")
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
