"""Saved results: the one schema, loader and checker of the JSON of ``verify --json`` and ``measure --json``.

``report`` and ``replay`` start from a saved result, which is a file anyone
may have edited. Everything they take from it passes through here, in this
order:

1. :func:`load_result` / :func:`parse_result`: JSON with robustcheck's limits
   (:func:`robustcheck.io._common.parse_json`), then :func:`validate_result`,
   the one schema: every field the commands read has its type and range
   checked, with a one-line error naming the file and the field. Extra keys
   are allowed (a later robustcheck may add some).
2. :func:`load_result_graph`: the graph. Only a file the user named on the
   command line (``--graph``), or the file the result names *inside the
   result file's own folder*, is ever read (a result cannot make robustcheck
   read ``/etc/passwd``), and a reader's complaint about a file the result
   named is not echoed (it could quote the file). The graph must have the
   content hash the result records (``graph.sha256``, :attr:`Digraph.digest`):
   a graph with another hash is refused, whatever its size.
3. :func:`assess`: every certificate in the file is re-checked against the
   graph by :mod:`robustcheck.definitions` (a ``fails`` counterexample, an
   order or witness that proves ``holds``, each measured value's witness at
   exactly one level above it); one that does not check is refused. What
   no certificate proves (a ``holds`` found by exhaustion or a solver, a
   measured lower bound) is a :class:`Claim` with status :data:`CLAIMED`:
   the report says "claimed by the file, not re-proved here", never shows it
   as a proof.
4. :func:`reprove` (``report --reprove``): the claims are decided again by
   :mod:`robustcheck.api` within a time limit; a claim the engine refutes is
   refused, one it confirms becomes :data:`REPROVED`, one it cannot decide in
   time stays claimed.

Every refusal is a :class:`~robustcheck.errors.GraphInputError` (the file is
bad) or :class:`~robustcheck.errors.InvalidParameter` (it does not fit the
graph): exit status 2 on the command line.
"""

from __future__ import annotations

import math
import os
import re
import stat
import sys
from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from typing import Any

from .errors import GraphInputError, InvalidParameter
from .graph import Digraph
from .result import set_text

__all__ = ["is_measurement", "parse_result", "load_result", "validate_result", "check_result", "load_result_graph",
           "Claim", "Assessment", "assess", "reprove", "MEASURED", "CHECKED", "COMPUTED", "REPROVED", "CLAIMED",
           "TRIVIAL"]

#: Claim statuses: how a statement of the result is known to be true.
CHECKED = "checked"      # a certificate in the result, re-checked here against the graph
COMPUTED = "computed"    # decided by this very run (verify --report, measure --report)
REPROVED = "reproved"    # decided again here by an engine (report --reprove)
CLAIMED = "claimed"      # only the file says so
TRIVIAL = "trivial"      # true of every graph with this many nodes

#: The words each status is shown with, in every report format and on the terminal.
STATUS_TEXT = {
    CHECKED: "certificate re-checked here",
    COMPUTED: "proved by this run",
    REPROVED: "re-proved here",
    CLAIMED: "claimed by the file, not re-proved here",
    TRIVIAL: "true of every graph",
}

#: Measured value -> (meaning, property whose counterexample is its witness).
MEASURED = {
    "r": ("r(D): the largest r for which D is r-robust", "r-robust"),
    "s": ("s*(r(D)): the largest s for which D is (r(D), s)-robust", "rs-robust"),
    "F_total": ("F-total: the largest F with D (F+1, F+1)-robust", "rs-robust"),
    "F_local": ("F-local: the largest F with D (2F+1)-robust", "r-robust"),
    "strong_r": ("the largest r with D strongly r-robust w.r.t. the leaders", "strong"),
    "tlf_F": ("the largest F with D TLF robust w.r.t. the leaders", "tlf"),
}

_VERDICTS = ("holds", "fails", "unknown")
_SHA256 = re.compile(r"[0-9a-f]{64}\Z")
#: The most entries of the lists the report draws (trajectory steps and agents).
_MAX_TRAJECTORY = 100_000
#: The largest magnitude of a number field: sums and products of a few such numbers stay finite floats.
_NUMBER_MAX = 1e300
#: The largest magnitude of an integer field (exact in a float).
_INTEGER_MAX = 2**53


def _shown(value: Any) -> str:
    """A short, escaped rendering of a value from the file, for a message."""
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 200:
        return f"an integer of {len(str(abs(value)))} digits"
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


# -- the schema ------------------------------------------------------------------------

class _Checker:
    """Type checks of one result file's fields, each failure a one-line GraphInputError."""

    def __init__(self, source: str, prefix: str = "") -> None:
        self.source = source
        self.prefix = prefix

    def at(self, field: str) -> _Checker:
        """The checker of a nested object: its fields are named ``field.key``."""
        return _Checker(self.source, f"{self.prefix}{field}.")

    def fail(self, field: str, problem: str) -> GraphInputError:
        return GraphInputError(self.source, f"{self.prefix}{field} {problem}")

    def obj(self, value: Any, field: str) -> Mapping[str, Any]:
        if not isinstance(value, dict):
            raise self.fail(field, f"must be a JSON object, got {_shown(value)}")
        return value

    def integer(self, value: Any, field: str, low: int | None = None, high: int | None = None) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.fail(field, f"must be an integer, got {_shown(value)}")
        if abs(value) > _INTEGER_MAX:  # no count or step of a result is this large; a float could not hold it
            raise self.fail(field, f"must be an integer of magnitude at most 2^53, got {_shown(value)}")
        if (low is not None and value < low) or (high is not None and value > high):
            bounds = f"between {low} and {high}" if low is not None and high is not None else (
                f"at least {low}" if low is not None else f"at most {high}")
            raise self.fail(field, f"must be {bounds}, got {_shown(value)}")
        return value

    def number(self, value: Any, field: str, *, optional: bool = False, low: float | None = None) -> None:
        if value is None and optional:
            return
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.fail(field, f"must be a number, got {_shown(value)}")
        try:
            finite = math.isfinite(value)  # an int too large for a float raises OverflowError here
        except OverflowError:
            finite = False
        if not finite or abs(value) > _NUMBER_MAX:
            raise self.fail(field, f"must be a number of magnitude at most {_NUMBER_MAX:g}, got {_shown(value)}")
        if low is not None and value < low:
            raise self.fail(field, f"must be at least {low}, got {_shown(value)}")

    def text(self, value: Any, field: str, *, optional: bool = False) -> None:
        if value is None and optional:
            return
        if not isinstance(value, str):
            raise self.fail(field, f"must be a string, got {_shown(value)}")

    def boolean(self, value: Any, field: str) -> None:
        if not isinstance(value, bool):
            raise self.fail(field, f"must be true or false, got {_shown(value)}")

    def label(self, value: Any, field: str) -> None:
        if isinstance(value, bool) or not isinstance(value, (str, int, float)) or (
                isinstance(value, float) and not math.isfinite(value)):
            raise self.fail(field, f"must be a node label (a string or a number), got {_shown(value)}")

    def labels(self, value: Any, field: str, *, limit: int | None = None) -> list:
        if not isinstance(value, list):
            raise self.fail(field, f"must be a list of node labels, got {_shown(value)}")
        if limit is not None and len(value) > limit:
            raise self.fail(field, f"lists {len(value)} nodes, more than the graph's {limit}")
        for position, item in enumerate(value):
            self.label(item, f"{field}[{position}]")
        return value


def _check_graph(c: _Checker, value: Any) -> Mapping[str, Any]:
    from .io import FORMATS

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
    from .properties import PROPERTIES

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
    from .properties import PROPERTIES, LeaderProperty, PairProperty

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
    from .properties import PROPERTIES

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
    from .io._common import parse_json

    return validate_result(parse_json(source, text), source)


def load_result(path: str | os.PathLike) -> dict[str, Any]:
    """Read and validate the JSON object of ``verify --json``, ``measure --json`` or ``repair --json``; ``-`` reads stdin.

    Raises
    ------
    GraphInputError
        When the file is missing or unreadable, is not JSON, or does not
        fit the schema (:func:`validate_result`).
    """
    from .io import read_text_file

    path = os.fspath(path)
    if path == "-":
        try:
            text = sys.stdin.read()
        except UnicodeDecodeError as error:
            raise GraphInputError("<stdin>", f"not UTF-8 text (byte {error.start})") from None
        return parse_result(text, "<stdin>")
    return parse_result(read_text_file(path, "result"), path)


# -- the graph -------------------------------------------------------------------------

def _inside(path: str, folder: str) -> bool:
    try:
        return os.path.commonpath([path, folder]) == folder
    except ValueError:  # different drives
        return False


def _named_graph(data: Mapping[str, Any], source: str, folder: str) -> str:
    """The path of the graph file a result names, when robustcheck may read it (module notes)."""
    name = data["graph"].get("file")
    if not name:
        raise GraphInputError(source, "names no graph file (it was computed on a graph in memory); "
                                      "give the graph with --graph FILE")
    base = os.path.realpath(folder)
    candidate = os.path.join(base, name)  # an absolute name stays itself
    real = os.path.realpath(candidate)
    if not _inside(real, base):
        raise GraphInputError(source, f"names the graph file {_shown(name)}, which is not inside the result file's "
                                      f"folder {base}; robustcheck reads only a graph given with --graph FILE or "
                                      "one in that folder: give the graph with --graph FILE")
    try:
        mode = os.stat(real).st_mode
    except OSError:
        raise GraphInputError(source, f"names the graph file {_shown(name)}, which is not in {base}; run from the "
                                      "result's folder, or give the graph with --graph FILE") from None
    if not stat.S_ISREG(mode):
        raise GraphInputError(source, f"names {_shown(name)}, which is not a regular file; give the graph with "
                                      "--graph FILE")
    return real


def result_graph_path(data: Mapping[str, Any], result_path: str | os.PathLike | None = None, *,
                      graph: str | os.PathLike | None = None) -> str:
    """The graph file :func:`load_result_graph` reads: ``graph`` if given, else the one the result names."""
    if graph is not None:
        return os.fspath(graph)
    source = os.fspath(result_path) if result_path is not None and os.fspath(result_path) != "-" else "<stdin>"
    folder = os.path.dirname(os.path.abspath(source)) if source != "<stdin>" else os.getcwd()
    return _named_graph(data, source, folder)


def load_result_graph(data: Mapping[str, Any], result_path: str | os.PathLike | None = None, *,
                      graph: str | os.PathLike | None = None, format: str | None = None, undirected: bool = False,
                      warn: Callable[[str], None] | None = None) -> Digraph:
    """The graph of a saved result: ``graph`` if the user gave one, else the file the result names.

    A file the result names is read only when it lies inside the folder of
    ``result_path`` (the current directory for a result read from stdin,
    ``result_path`` None or ``-``), and a reader's problem with it is
    reported without quoting the file. Either way, the graph's
    :attr:`~robustcheck.graph.Digraph.digest` must equal the result's
    ``graph.sha256``. A result without a hash (saved before robustcheck recorded one) is
    accepted only with a ``graph`` the user gave, after a warning, if the
    node and edge counts agree.

    Raises
    ------
    GraphInputError
        When no readable graph may be read, or it is not the graph the result
        was computed on.
    """
    from .io import load_graph

    source = os.fspath(result_path) if result_path is not None and os.fspath(result_path) != "-" else "<stdin>"
    recorded = data["graph"]
    say = warn or (lambda message: None)
    if graph is not None:
        loaded = load_graph(graph, format, undirected=undirected)
        for message in loaded.warnings:
            say(message)
        D, shown = loaded.digraph, os.fspath(graph)
    else:
        folder = os.path.dirname(os.path.abspath(source)) if source != "<stdin>" else os.getcwd()
        path = _named_graph(data, source, folder)
        fmt = recorded.get("format")
        try:
            loaded = load_graph(path, fmt, undirected=bool(recorded.get("undirected", False)),
                                delimiter=recorded.get("delimiter"), header=recorded.get("header"))
        except GraphInputError:
            # The reader's message may quote the file, which the user did not choose: say only that it failed.
            raise GraphInputError(recorded["file"], f"cannot be read as {fmt or 'a graph'} (the result {source} "
                                                    "names it); check it with robustcheck verify") from None
        for message in loaded.warnings:
            say(message)
        D, shown = loaded.digraph, recorded["file"]
    expected = recorded.get("sha256")
    if expected is None:
        if graph is None:
            raise GraphInputError(source, "records no graph hash (graph.sha256; results saved before robustcheck "
                                          "recorded it have none), so the graph file it names cannot be confirmed; "
                                          "give the graph with --graph FILE to use it anyway")
        if D.n != recorded["nodes"] or ("edges" in recorded and D.edge_count != recorded["edges"]):
            raise GraphInputError(shown, f"has {D.n} nodes and {D.edge_count} edges, but the result was computed on "
                                         f"{recorded['nodes']} nodes and {recorded.get('edges')} edges")
        say(f"{source} records no graph hash (graph.sha256), so robustcheck cannot confirm that {shown} is the graph "
            "it was computed on; only the node and edge counts were compared")
        return D
    if D.digest != expected:
        raise GraphInputError(shown, f"is not the graph the result was computed on: its SHA-256 is "
                                     f"{D.digest[:16]}…, the result records {expected[:16]}… (was the file changed, "
                                     "or is it another graph?)")
    return D


# -- what the file's claims rest on ----------------------------------------------------

@dataclass(frozen=True)
class Claim:
    """One statement of a result and how it is known.

    ``subject`` is ``"verdict"`` or a measured quantity (``"r"``, ...);
    ``side`` is ``"verdict"``, ``"lower"`` (the quantity is at least
    ``level``) or ``"upper"`` (it is at most ``level``). ``property_name`` and
    ``params`` (JSON-ready, labels) state the decision that proves it, and
    ``holds`` which way. ``status`` is one of :data:`CHECKED`,
    :data:`COMPUTED`, :data:`REPROVED`, :data:`CLAIMED`, :data:`TRIVIAL`;
    ``note`` says more (the engine that re-proved it, a time limit hit).
    """

    subject: str
    side: str
    statement: str
    status: str
    property_name: str | None = None
    params: Mapping[str, Any] | None = None
    holds: bool = True
    note: str = ""
    #: ``repaired``: a statement about the graph with a repair's arcs (and leaders) added, not the file's graph.
    graph: str = "original"

    @property
    def proved(self) -> bool:
        return self.status != CLAIMED

    @property
    def shown(self) -> str:
        """The status in words, with the note."""
        return STATUS_TEXT[self.status] + (f" ({self.note})" if self.note else "")


@dataclass(frozen=True)
class Assessment:
    """The claims of one result, after :func:`assess` (and perhaps :func:`reprove`)."""

    claims: tuple[Claim, ...] = ()

    def of(self, subject: str, side: str = "verdict") -> Claim | None:
        return next((c for c in self.claims if c.subject == subject and c.side == side), None)

    @property
    def unproved(self) -> tuple[Claim, ...]:
        return tuple(c for c in self.claims if c.status == CLAIMED)



def _property(D: Digraph, name: str, params: Mapping[str, Any], witness_level: bool = False) -> Any:
    from .properties import from_params

    given = dict(params)
    for key in ("leaders", "set"):
        if key in given:
            what = "the leader set" if key == "leaders" else "the set S"
            given[key] = [D.labels[i] for i in D.resolve_each(given[key], what, by_text=True)]
    return from_params(D, name, given, witness_level=witness_level)


def _verdict_claims(data: Mapping[str, Any], D: Digraph, unproved: str) -> tuple[Claim, ...]:
    from .properties import LeaderProperty, PairProperty, RReachable

    name, verdict, certificate = data["property"], data["verdict"], data.get("certificate")
    prop = _property(D, name, data["params"])
    described = prop.describe(D)
    if verdict == "unknown":
        return ()
    statement = f"the graph is {'' if verdict == 'holds' else 'not '}{described}"
    if isinstance(prop, RReachable):
        statement = (f"the set S = {set_text(D.label_list(prop.S))} is {'' if verdict == 'holds' else 'not '}"
                     f"{prop.r}-reachable")
    claim = Claim("verdict", "verdict", statement, CHECKED, name, data["params"], verdict == "holds")
    if verdict == "fails":
        if isinstance(prop, RReachable):
            witness: dict[str, Any] = {"S": prop.S}
        elif certificate is None:
            raise InvalidParameter(f"the result says the graph is not {described} but carries no counterexample")
        elif isinstance(prop, PairProperty):
            witness = {key: D.resolve(certificate[key], f"the certificate's {key}", by_text=True)
                       for key in ("S1", "S2")}
        else:
            witness = {"C": D.resolve(certificate["C"], "the certificate's C", by_text=True)}
        if not prop.is_counterexample(D, witness):
            shown = "; ".join(f"{k} = {set_text(D.label_list(v))}" for k, v in witness.items())
            raise InvalidParameter(f"the counterexample does not check: {shown} is not a counterexample to "
                                   f"{described} in this graph (the result was edited, or is of another graph)")
        return (claim,)
    # holds
    if certificate is None:
        return (replace(claim, status=unproved),)
    if isinstance(prop, RReachable):
        node = D.resolve([certificate], "the witness", by_text=True)
        if not prop.is_proof(D, {"node": next(iter(node))}):
            raise InvalidParameter(f"the witness does not check: node {certificate!r} is not a node of S with "
                                   f"{prop.r} in-neighbours outside S in this graph")
        return (claim,)
    assert isinstance(prop, LeaderProperty)
    order = D.resolve_each(certificate["order"], "the order certificate", by_text=True)
    if not prop.is_proof(D, {"order": order}):
        raise InvalidParameter(f"the order certificate does not check: it does not prove the graph {described}")
    return (claim,)


def _bound_claims(data: Mapping[str, Any], D: Digraph, key: str, unproved: str) -> tuple[Claim, ...]:
    """The two claims of a measured value, its witness re-checked at exactly one level above ``upper``."""
    from .properties import QUANTITIES

    bound = data[key]
    lower, upper = bound["lower"], bound["upper"]
    n = D.n
    leaders = data.get("leaders")
    r_value = data["r"].get("value") if isinstance(data.get("r"), Mapping) else None
    # (property, params at a level, the least and greatest value the quantity can take)
    if key in ("r", "strong_r", "tlf_F"):
        q = QUANTITIES[key]
        name = q.property.name
        fixed = {"leaders": leaders} if "leaders" in q.fixed else {}
        least, most = q.minimum, q.maximum(n)
        level_key = q.key
        def at(v: int) -> dict[str, Any]:
            return {level_key: v, **fixed}
    elif key == "s":
        name, least, most = "rs-robust", 0, n
        if r_value is None:
            # With r(D) only bounded, s's bounds must hold for every value r(D) can take: s >= 1 always
            # (r(D)-robust implies (r(D),1)-robust), and a counterexample to (r_lo, b)-robustness shows
            # s <= b - 1, since (r(D), b)-robust with r(D) >= r_lo would imply (r_lo, b)-robust
            # (docs/definitions.md, *Monotonicity*).
            if lower > 1:
                raise InvalidParameter(f"s has lower bound {lower}, but r(D) is not exact, and without it no "
                                       "lower bound above 1 on s*(r(D)) is proved")
            r_low = data["r"]["lower"]
            def at(v: int) -> dict[str, Any]:
                return {"r": r_low, "s": v}
        else:
            def at(v: int) -> dict[str, Any]:
                return {"r": r_value, "s": v}
    elif key == "F_total":
        name, least, most = "rs-robust", -1, (1 if n == 1 else (n + 1) // 2) - 1
        def at(v: int) -> dict[str, Any]:
            return {"r": v + 1, "s": v + 1}
    else:  # F_local
        name, least, most = "r-robust", -1, ((1 if n == 1 else (n + 1) // 2) - 1) // 2
        def at(v: int) -> dict[str, Any]:
            return {"r": 2 * v + 1}
    if lower < least or upper > most:
        raise InvalidParameter(f"{key} has bounds {lower}..{upper}, impossible on {n} nodes (it lies in "
                               f"{least}..{most})")
    claims = []
    if lower <= least or (key == "s" and r_value is None):  # s >= 1 needs no proof (checked above)
        claims.append(Claim(key, "lower", f"{key} ≥ {lower}", TRIVIAL))
    else:
        prop = _property(D, name, at(lower), witness_level=True)
        claims.append(Claim(key, "lower", f"{key} ≥ {lower}: the graph is {prop.describe(D)}", unproved, name,
                            at(lower), True))
    if upper >= most:
        claims.append(Claim(key, "upper", f"{key} ≤ {upper}", TRIVIAL))
        return tuple(claims)
    level = at(upper + 1)
    prop = _property(D, name, level, witness_level=True)
    statement = f"{key} ≤ {upper}: the graph is not {prop.describe(D)}"
    witness = bound.get("witness")
    if witness is None:
        claims.append(Claim(key, "upper", statement, unproved, name, level, False))
        return tuple(claims)
    stated = dict(bound.get("witness_params") or {})
    stated.pop("leaders", None)  # the leader set is the result's own, checked above
    expected = {k: v for k, v in level.items() if k != "leaders"}
    if stated != expected:
        shown = ", ".join(f"{k} = {v}" for k, v in expected.items())
        raise InvalidParameter(f"{key}'s witness is stated at {_shown(bound.get('witness_params'))}, but the "
                               f"witness that {key} ≤ {upper} is a counterexample at {shown}")
    keys = prop.counterexample_keys
    if sorted(witness) != sorted(keys):
        raise InvalidParameter(f"{key}'s witness must have the sets {', '.join(keys)}, got {_shown(sorted(witness))}")
    sets = {k: D.resolve(witness[k], f"{key}'s witness {k}", by_text=True) for k in keys}
    if not prop.is_counterexample(D, sets):
        raise InvalidParameter(f"{key}'s witness does not check: it is not a counterexample to {prop.describe(D)} in "
                               "this graph (the result was edited, or is of another graph)")
    claims.append(Claim(key, "upper", statement, CHECKED, name, level, False))
    return tuple(claims)


def repaired_graph(data: Mapping[str, Any], D: Digraph) -> Digraph:
    """``D`` with the arcs of a validated repair result added (labels as in the file); an undirected
    repair (``undirected`` true) adds each listed edge's two arcs.

    Raises
    ------
    InvalidParameter
        When an arc names a node that is not in ``D``, is a self-loop, or is
        already an arc of ``D`` (a repair adds only new arcs).
    """
    from .repair.problem import with_arcs

    added = []
    for arc in data.get("arcs") or ():
        [j] = D.resolve_each([arc["source"]], "an added arc's source", by_text=True)
        [i] = D.resolve_each([arc["target"]], "an added arc's target", by_text=True)
        if i == j or j in D.in_neighbors[i]:
            raise InvalidParameter(f"the added arc {D.labels[j]} -> {D.labels[i]} "
                                   f"is {'a self-loop' if i == j else 'already an arc of the graph'}: a repair adds "
                                   "only new arcs (the result was edited, or is of another graph)")
        if (j, i) in added:  # two labels of the file (the text "1" and the number 1) naming one node
            raise InvalidParameter(f"the added arc {D.labels[j]} -> {D.labels[i]} is listed twice (the result was "
                                   "edited)")
        added.append((j, i))
    return with_arcs(D, added, undirected=data.get("undirected") is True)  # an undirected repair adds edges


#: Above this many nodes an impossible repair's surviving counterexample is not re-checked on the complete graph.
_COMPLETE_CHECK_MAX = 2000


def _repair_claims(data: Mapping[str, Any], D: Digraph, unproved: str) -> tuple[Claim, ...]:
    """What a saved repair states, each re-checked where a certificate allows (robustcheck/repair/result.py).

    The verdict on the original graph (its counterexample re-checked), the
    verdict on the repaired graph (its certificate re-checked on D plus the
    arcs), every cut of the lower-bound proof (each a counterexample on D,
    so every repair must break it), and for an impossible target the
    counterexample that survives every allowed arc. The lower bound itself
    rests on the master problem's solver and is claimed (or computed).
    """
    name = data["property"]
    claims = [replace(c, subject="before", statement=f"before the repair, {c.statement}")
              for c in _verdict_claims(data["before"], D, unproved)]
    if data.get("after") is not None:
        repaired = repaired_graph(data, D)
        leaders = data["after"]["params"].get("leaders")
        if leaders is not None:
            known = set(map(str, (data["params"].get("leaders") or []))) | set(map(str, data.get("leaders_added") or []))
            extra = [label for label in leaders if str(label) not in known]
            if extra:
                raise InvalidParameter(f"the repaired graph's leader set names {set_text(extra)}, which are neither "
                                       "leaders of the repair nor leaders it added")
        claims += [replace(c, subject="after", statement=f"with the repair added, {c.statement}", graph="repaired")
                   for c in _verdict_claims(data["after"], repaired, unproved)]
    prop = _property(D, name, data["params"])
    keys = prop.counterexample_keys
    cuts = (data.get("proof") or {}).get("cuts") or []
    for position, cut in enumerate(cuts):
        sets = {k: D.resolve(cut[k], f"cut {position + 1}'s {k}", by_text=True) for k in keys}
        if not prop.is_counterexample(D, sets):
            raise InvalidParameter(f"cut {position + 1} of the lower-bound proof does not check: it is not a "
                                   f"counterexample to {prop.describe(D)} in this graph (the result was edited, or "
                                   "is of another graph)")
    if cuts:
        claims.append(Claim("cuts", "lower", f"each of the {len(cuts)} cuts of the lower-bound proof is a "
                                             "counterexample on the original graph, so every repair breaks it",
                            CHECKED))
    lower = data["lower"]
    if lower <= 0:
        claims.append(Claim("cost", "lower", f"the cheapest repair costs at least {lower:g}", TRIVIAL))
    else:
        claims.append(Claim("cost", "lower", f"no repair costs less than {lower:g} (the master problem's solver "
                                             "proved it over the cuts)", unproved,
                            note="" if unproved == COMPUTED else "run robustcheck repair again to re-prove it"))
    survivor = data.get("counterexample")
    if data["status"] == "impossible" and survivor is not None:
        claims.append(_survivor_claim(data, D, prop, keys, survivor, unproved))
    return tuple(claims)


def _survivor_claim(data: Mapping[str, Any], D: Digraph, prop: Any, keys: tuple[str, ...], survivor: Any,
                    unproved: str) -> Claim:
    """An impossible target's counterexample, re-checked on D with every allowed arc added when that is known."""
    from .repair.problem import with_arcs

    sets = {k: D.resolve(survivor[k], f"the surviving counterexample's {k}", by_text=True) for k in keys}
    statement = f"the counterexample {'; '.join(f'{k} = {set_text(D.label_list(v))}' for k, v in sets.items())} " \
                "survives every allowed arc"
    candidates = data.get("candidates") or {}
    every = candidates.get("given") == "every arc not in the graph" and not candidates.get("leader costs")
    if not every or D.n > _COMPLETE_CHECK_MAX:
        # the file does not list restricted candidates, and the complete graph is too big to build above the cap
        return Claim("impossible", "verdict", statement, unproved,
                     note="" if unproved == COMPUTED else "the allowed arcs are not in the file; run robustcheck repair "
                                                          "again with them")
    complete = with_arcs(D, ((j, i) for i in range(D.n) for j in range(D.n) if i != j))
    if not prop.is_counterexample(complete, sets):
        raise InvalidParameter("the surviving counterexample does not check: with every arc added it is no longer "
                               f"a counterexample to {prop.describe(D)} (the result was edited)")
    return Claim("impossible", "verdict", statement + " (re-checked on the complete graph)", CHECKED)


def assess(data: Mapping[str, Any], D: Digraph, *, fresh: bool = False) -> Assessment:
    """Re-check every certificate of a validated result against ``D``; list what it claims.

    With ``fresh`` (a result this very run computed) what no certificate
    shows is :data:`COMPUTED`; otherwise it is :data:`CLAIMED`.

    Raises
    ------
    InvalidParameter
        When a certificate does not check, names nodes that are not in
        ``D``, or a value is impossible on ``D``.
    """
    unproved = COMPUTED if fresh else CLAIMED
    if is_repair(data):
        return Assessment(_repair_claims(data, D, unproved))
    if not is_measurement(data):
        return Assessment(_verdict_claims(data, D, unproved))
    if data.get("leaders") is not None:
        D.resolve(data["leaders"], "the leader set", by_text=True)
    claims: list[Claim] = []
    for key in MEASURED:
        if isinstance(data.get(key), Mapping):
            claims += _bound_claims(data, D, key, unproved)
    return Assessment(tuple(claims))


def reprove(data: Mapping[str, Any], D: Digraph, assessment: Assessment, *, time_limit: float | None = 60.0,
            engine: str = "auto") -> Assessment:
    """Decide every claimed statement again with :mod:`robustcheck.api`, within ``time_limit`` seconds in all.

    A statement the engine proves becomes :data:`REPROVED`; one it cannot
    decide in time stays :data:`CLAIMED` (with a note).

    Raises
    ------
    InvalidParameter
        When the engine refutes a statement of the file (its verdict or
        value is false on ``D``), or the engine cannot decide the property.
    """
    from .api import decide
    from .engines import Deadline

    deadline = Deadline(time_limit)
    out = []
    for claim in assessment.claims:
        if claim.status != CLAIMED or claim.property_name is None or claim.params is None:
            out.append(claim)
            continue
        remaining = deadline.remaining()
        if remaining is not None and remaining <= 0:
            out.append(replace(claim, note=f"the re-proof time limit of {time_limit:g} s ran out first"))
            continue
        G = repaired_graph(data, D) if claim.graph == "repaired" else D
        prop = _property(G, claim.property_name, claim.params, witness_level=True)
        result = decide(G, prop, engine=engine, time_limit=remaining)
        if result.verdict.value == "unknown":
            out.append(replace(claim, note=f"the re-proof time limit of {time_limit:g} s ran out first"))
        elif (result.verdict.value == "holds") == claim.holds:
            out.append(replace(claim, status=REPROVED, note=f"engine {result.engine}, {result.seconds:.3g} s"))
        else:
            found = "; ".join(f"{k} = {set_text(v)}" for k, v in (result.certificate or {}).items()
                              if isinstance(v, list))
            raise InvalidParameter(
                f"the result claims {claim.statement}, but robustcheck proved the opposite (engine {result.engine}"
                + (f", counterexample {found}" if found else "") + "): the file was edited, or is not of this graph")
    return Assessment(tuple(out))
