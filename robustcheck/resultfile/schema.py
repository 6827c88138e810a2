"""The schema of saved records: the field checks every loader applies, each failure one line naming the field."""

from __future__ import annotations

import copy
import math
import re
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from typing import Any

from ..errors import GraphInputError
from ..properties import QUANTITIES


def measured() -> dict[str, tuple[str, str]]:
    """:data:`MEASURED` and every quantity registered beyond it (robustcheck.properties.register_quantity),
    each with its meaning and the property whose counterexample is its witness (read at each call: the
    registry can grow after this module is imported)."""
    extra = {name: (q.meaning, q.property.name) for name, q in QUANTITIES.items() if name not in MEASURED}
    return {**MEASURED, **extra}


#: Measured value -> (meaning, property whose counterexample is its witness): F_total is read off
#: (F+1, F+1)-robustness (the property of s), F_local off (2F+1)-robustness (the property of r).
MEASURED = {
    "r": ("r(D): the largest r for which D is r-robust", QUANTITIES["r"].property.name),
    "s": ("s*(r(D)): the largest s for which D is (r(D), s)-robust", QUANTITIES["s"].property.name),
    "F_total": ("F-total: the largest F with D (F+1, F+1)-robust", QUANTITIES["s"].property.name),
    "F_local": ("F-local: the largest F with D (2F+1)-robust", QUANTITIES["r"].property.name),
    "strong_r": ("the largest r with D strongly r-robust w.r.t. the leaders", QUANTITIES["strong_r"].property.name),
    "tlf_F": ("the largest F with D TLF robust w.r.t. the leaders", QUANTITIES["tlf_F"].property.name),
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



# -- the declarations ------------------------------------------------------------------
#
# Every record robustcheck saves is declared once below, as a Record: its fields in the order the JSON has
# them, each with its JSON key, its type and how the writer gets it from the object. Record.write (the
# objects' to_dict), Record.check (the loader's type checks) and Record.read (from_dict) all walk the same
# declaration; what relates two fields (a cost that must be the sum of the arcs, a certificate whose keys
# depend on the verdict) is written by hand in validate.py.

_MISSING: Any = object()

#: The types a field may have: what the loader checks (each with the _Checker method of the same meaning).
TYPES = ("any", "integer", "number", "text", "boolean", "label", "labels", "object", "sets", "record", "map")


@dataclass(frozen=True)
class Field:
    """One key of a saved record.

    Loader
    ------
    type
        One of :data:`TYPES`. ``sets``: an object of label lists (a
        counterexample); ``record``: an object checked as ``record``;
        ``map``: an object whose every value is checked as ``record``;
        ``any``: not checked here (a check across fields, in validate.py,
        reads it).
    need
        ``required``: a file without the key is not this record;
        ``given``: a missing key is checked as null (so ``null=False``
        refuses it with the type's message); ``optional``: it may be absent.
    null
        Whether null is accepted.
    low, high
        Bounds of an integer (``high`` may be a function of the graph's
        node count n); ``low`` bounds a number too.
    limit
        A label list lists at most n nodes.
    choices, pattern
        The strings a text may be (a function: computed when checked) or
        the pattern it must match, described by ``words``.
    check
        ``check(checker, value, key, n)``: the check of a structure the
        types do not describe (a list of arcs, a trajectory).

    Writer
    ------
    attr, get, encode, omit
        The value is ``get(obj)``, else ``obj.<attr>`` (``attr`` defaults
        to the key); ``encode`` turns it into JSON (default: a mapping is
        copied, anything else is written as it is); the key is left out when
        ``omit(value)`` is true.
    written
        False for a key another part of robustcheck adds to the record (a
        command's ``replay``): checked, never written by the record.
    spread
        The keys of a mapping of records written at this level, one per key
        (a measurement's bounds); the loader checks each of them present.
    decode
        How :meth:`Record.read` turns the JSON value into the attribute.
    """

    key: str
    type: str = "any"
    need: str = "optional"
    null: bool = True
    low: float | None = None
    high: int | Callable[[int], int] | None = None
    limit: bool = False
    choices: tuple[str, ...] | Callable[[], Iterable[str]] | None = None
    pattern: re.Pattern[str] | None = None
    words: str = ""
    record: Record | None = None
    check: Callable[[_Checker, Any, str, int], Any] | None = None
    attr: str | None = None
    get: Callable[[Any], Any] | None = None
    encode: Callable[[Any], Any] | None = None
    omit: Callable[[Any], bool] | None = None
    written: bool = True
    spread: tuple[str, ...] | Callable[[], tuple[str, ...]] = ()
    decode: Callable[[Any], Any] | None = None

    def __post_init__(self) -> None:
        assert self.type in TYPES and self.need in ("required", "given", "optional"), self
        assert (self.record is not None) == (self.type in ("record", "map")), self


def _plain(value: Any) -> Any:
    return dict(value) if isinstance(value, Mapping) else value


def _is_none(value: Any) -> bool:
    return value is None


@dataclass(frozen=True)
class Record:
    """A saved record: its fields in JSON order, and the ``kind`` a top-level record is saved with."""

    name: str
    fields: tuple[Field, ...]
    kind: str | None = None

    def write(self, obj: Any) -> dict[str, Any]:
        """The JSON object of ``obj``: ``kind`` first, then every written field in order."""
        out: dict[str, Any] = {"kind": self.kind} if self.kind is not None else {}
        for f in self.fields:
            if not f.written:
                continue
            value = f.get(obj) if f.get is not None else getattr(obj, f.attr or f.key)
            if f.omit is not None and f.omit(value):
                continue
            if f.spread:
                assert f.record is not None
                out.update((name, f.record.write(item)) for name, item in value.items())
                continue
            out[f.key] = f.encode(value) if f.encode is not None else _plain(value)
        return out

    def read(self, data: Mapping[str, Any]) -> dict[str, Any]:
        """The constructor's keyword arguments from a checked JSON object (the inverse of :meth:`write`)."""
        out = {}
        for f in self.fields:
            if f.written and f.get is None:
                value = data.get(f.key)
                out[f.attr or f.key] = f.decode(value) if f.decode is not None else value
        return out

    def check(self, c: _Checker, data: Any, n: int, missing: Callable[[str], GraphInputError] | None = None,
              field: str | None = None) -> Mapping[str, Any]:
        """Check every declared field of ``data`` (an object) and return it; the checks across fields are not here.

        ``missing(key)`` is the error of a missing required key (by default:
        the file, or ``field``, is not this record). Keys not declared are
        allowed: a later robustcheck may add some.
        """
        if field is not None:
            data = c.obj(data, field)
            c = c.at(field)
        elif not isinstance(data, dict):
            raise GraphInputError(c.source, f"{c.prefix[:-1] + ' ' if c.prefix else ''}is not {self.name} "
                                            "(expected a JSON object)")
        if missing is None:
            def missing(key: str) -> GraphInputError:
                if field is None and not c.prefix:
                    return GraphInputError(c.source, f"is not {self.name} (missing {key})")
                return GraphInputError(c.source, f"{c.prefix[:-1]} is not {self.name} (missing {key})")
        if self.kind is not None and data.get("kind", self.kind) != self.kind:
            raise c.fail("kind", f"must be {self.kind!r} in {self.name}, got {_shown(data['kind'])}")
        for f in self.fields:
            if f.spread:
                for key in (f.spread() if callable(f.spread) else f.spread):
                    if key in data:
                        check_value(c, f, data[key], key, n)
                continue
            if f.key in data:
                value = data[f.key]
            elif f.need == "required":
                raise missing(f.key)
            elif f.need == "optional":
                continue
            else:
                value = None
            if value is None and f.null:
                continue
            check_value(c, f, value, f.key, n)
        return data


def _check_text(c: _Checker, f: Field, value: Any, key: str, n: int) -> None:
    choices = tuple(f.choices() if callable(f.choices) else f.choices or ())
    if choices and (not isinstance(value, str) or value not in choices):
        raise c.fail(key, f"{f.words}must be one of {', '.join(choices)}, got {_shown(value)}")
    if f.pattern is not None and not (isinstance(value, str) and f.pattern.match(value)):
        raise c.fail(key, f"must be {f.words}, got {_shown(value)}")
    c.text(value, key)


def _check_integer(c: _Checker, f: Field, value: Any, key: str, n: int) -> None:
    c.integer(value, key, None if f.low is None else int(f.low), f.high(n) if callable(f.high) else f.high)


def _check_sets_of_labels(c: _Checker, f: Field, value: Any, key: str, n: int) -> None:
    for name, members in c.obj(value, key).items():
        c.labels(members, f"{key}.{name}", limit=n if f.limit else None)


def _check_map(c: _Checker, f: Field, value: Any, key: str, n: int) -> None:
    assert f.record is not None
    for name, entry in c.obj(value, key).items():
        f.record.check(c.at(key), entry, n, field=str(name))


def _check_record(c: _Checker, f: Field, value: Any, key: str, n: int) -> None:
    assert f.record is not None
    f.record.check(c, value, n, field=key)


#: The check of each type (:data:`TYPES`), as ``check(checker, field, value, key, n)``.
_TYPE_CHECKS: dict[str, Callable[[_Checker, Field, Any, str, int], Any]] = {
    "any": lambda c, f, value, key, n: None,
    "integer": _check_integer,
    "number": lambda c, f, value, key, n: c.number(value, key, low=f.low),
    "text": _check_text,
    "boolean": lambda c, f, value, key, n: c.boolean(value, key),
    "label": lambda c, f, value, key, n: c.label(value, key),
    "labels": lambda c, f, value, key, n: c.labels(value, key, limit=n if f.limit else None),
    "object": lambda c, f, value, key, n: c.obj(value, key),
    "sets": _check_sets_of_labels,
    "record": _check_record,
    "map": _check_map,
}


def check_value(c: _Checker, f: Field, value: Any, key: str, n: int) -> None:
    """The check of one field's value (not null, or null where the field refuses it) by its declared type."""
    _TYPE_CHECKS[f.type](c, f, value, key, n)
    if f.check is not None:
        f.check(c, value, key, n)

# -- the structures the types do not describe ------------------------------------------

def _label_key(label: Any) -> tuple[str, Any]:
    """A label as a dictionary key that keeps the text "1" apart from the number 1 (two nodes)."""
    return ("text", label) if isinstance(label, str) else ("number", label)


def check_arcs(c: _Checker, value: Any, field: str, n: int) -> list[Mapping[str, Any]]:
    """A list of arcs ``{"source", "target", "cost"}``: no self-loop, none twice, at most n(n-1)."""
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


def _check_reference(c: _Checker, reference: Any, field: str, n: int) -> None:
    if not isinstance(reference, list):
        raise c.fail(field, f"must be a list of [step, value] pairs, got {_shown(reference)}")
    for position, pair in enumerate(reference):
        if not (isinstance(pair, list) and len(pair) == 2):
            raise c.fail(f"{field}[{position}]", f"must be a [step, value] pair, got {_shown(pair)}")
        c.integer(pair[0], f"{field}[{position}][0]", 0)
        c.number(pair[1], f"{field}[{position}][1]")


def _check_trajectory(c: _Checker, value: Any, field: str, n: int) -> None:
    trajectory = c.obj(value, field)
    steps = trajectory.get("steps", [])
    if not isinstance(steps, list) or len(steps) > _MAX_TRAJECTORY:
        raise c.fail(f"{field}.steps", f"must be a list of at most {_MAX_TRAJECTORY} steps")
    for position, step in enumerate(steps):
        c.integer(step, f"{field}.steps[{position}]", 0)
    agents = c.labels(trajectory.get("agents", []), f"{field}.agents", limit=n)
    values = trajectory.get("values", [])
    if not isinstance(values, list) or len(values) != len(steps):
        raise c.fail(f"{field}.values", "must be a list with one row per step")
    for position, row in enumerate(values):
        if not isinstance(row, list) or len(row) != len(agents):
            raise c.fail(f"{field}.values[{position}]", "must be a list with one value per agent")
        for column, number in enumerate(row):
            c.number(number, f"{field}.values[{position}][{column}]")
    if trajectory.get("roles") is not None:
        for key, role in c.obj(trajectory["roles"], f"{field}.roles").items():
            c.text(role, f"{field}.roles.{key}")


def _check_level(c: _Checker, value: Any, field: str, n: int) -> None:
    """A witness's level: integers, and the leader set."""
    for name, level in c.obj(value, field).items():
        if name == "leaders":
            c.labels(level, f"{field}.leaders")
        else:
            c.integer(level, f"{field}.{name}", 0)


def _check_prices(c: _Checker, value: Any, field: str, n: int) -> None:
    for label, price in c.obj(value, field).items():
        c.number(price, f"{field}.{label}", low=0)


def _check_cuts(c: _Checker, value: Any, field: str, n: int) -> None:
    """A leader design's cuts: each the label list of a counterexample."""
    if not isinstance(value, list):
        raise c.fail(field, f"must be a list of counterexamples, got {_shown(value)}")
    for position, cut in enumerate(value):
        c.labels(cut, f"{field}[{position}]", limit=n)

# -- the records -----------------------------------------------------------------------

def _formats() -> Iterable[str]:
    from ..io import FORMATS

    return FORMATS


def _properties() -> Iterable[str]:
    from ..properties import PROPERTIES

    return PROPERTIES


def _designable() -> Iterable[str]:
    from ..leaders.design import DESIGNABLE

    return DESIGNABLE


def _rounded(seconds: float) -> float:
    return round(seconds, 6)


def _whole(value: float | None) -> float | int | None:
    from ..repair.result import number

    return number(value)


#: The ``graph`` object of every result (robustcheck.io: the graph's counts, hash and the file it came from).
GRAPH = Record("a graph description", (
    Field("nodes", "integer", need="given", null=False, low=1),
    Field("edges", "integer", null=False, low=0),
    Field("directed", "boolean", null=False),
    Field("sha256", "text", pattern=_SHA256, words="64 hexadecimal digits"),
    Field("file", "text"),
    Field("format", "text", choices=_formats),
    Field("undirected", "boolean", null=False),
    Field("header", "boolean", null=False),
))

#: What a replay measured (robustcheck.simulate.wmsr.Measurements, as the replay writes it).
REPLAY_MEASURED = Record("the measurements of a replay", (
    Field("final_spread", "number"),
    Field("max_error", "number"),
    Field("converged_step", "integer", low=0),
    Field("in_hull", "boolean"),
))

#: One pinned group of a replay's adversaries (nodes held at one value).
REPLAY_PIN = Record("a pinned group", (
    Field("nodes", "labels", null=False, limit=True),
    Field("value", "number"),
))

_REPLAY_FIELDS = (
    Field("attack", "text"),
    Field("F", "integer", low=-1),
    Field("adversaries", "labels", limit=True),
    Field("behavior", "text"),
    Field("leaders", "labels", limit=True),
    Field("reference", check=_check_reference),
    Field("steps", "integer", low=0),
    Field("measured", "record", record=REPLAY_MEASURED),
    Field("failure_shown", "boolean"),
    Field("failure", "text"),
    Field("trajectory", check=_check_trajectory),
    Field("kind", "text"),  # the attack's kind (this nested record has no record kind)
    Field("attack_exists", "boolean"),
    Field("adversary_model", "record", record=Record("an adversary model", (
        Field("f_total", "boolean"), Field("f_local", "boolean")))),
    Field("certificate"),
    Field("pinned", "map", record=REPLAY_PIN),
    Field("note", "text"),
    Field("weights"),
)
#: A replay of the attack a certificate describes (robustcheck.simulate.replay.Replay.to_dict).
REPLAY = Record("a replay", _REPLAY_FIELDS)
#: The replay after a repair: the same, and whether the attack was defeated (robustcheck.repair.replay).
REPLAY_AFTER = Record("a replay after a repair", _REPLAY_FIELDS + (
    Field("sets_held", "boolean"),
    Field("attack_defeated", "boolean"),
    Field("statement", "text"),
))

#: ``verify --json`` (robustcheck.result.Result); the before and after verdicts of a repair too.
RESULT = Record("a robustcheck result", (
    Field("property", "text", need="required", choices=_properties),
    Field("params", "object", need="required", null=False, encode=copy.deepcopy, decode=dict),
    Field("verdict", "text", need="required", choices=_VERDICTS, encode=lambda v: v.value,
          decode=lambda v: _verdict(v)),
    Field("certificate", encode=copy.deepcopy),  # its keys follow the verdict: validate._check_certificate
    Field("engine", "text", need="required", null=False),
    Field("seconds", "number", need="required", null=False, low=0, encode=_rounded, decode=float),
    Field("graph", "record", record=GRAPH, encode=copy.deepcopy, decode=dict),
    Field("stats", "object", encode=copy.deepcopy, decode=lambda v: dict(v or {})),
    Field("command", "text", omit=_is_none),
    Field("certification", omit=_is_none, encode=copy.deepcopy),  # validate.check_certification
    Field("replay", "record", record=REPLAY, written=False),  # verify --replay adds it
), kind="result")


def _verdict(value: Any) -> Any:
    from ..verdict import Verdict

    return Verdict(value)


#: One measured value of ``measure --json`` (robustcheck.result.Bound).
BOUND = Record("a measured value", (
    Field("value", get=lambda b: b.value),  # value and exact follow lower and upper: validate._check_bound
    Field("exact", get=lambda b: b.exact),
    Field("lower", "integer", need="given", null=False, low=-1),
    Field("upper", "integer", need="given", null=False, low=-1),
    Field("witness", "sets"),
    Field("witness_params", check=_check_level),
    Field("engine", "text"),
    Field("seconds", "number", low=0, encode=_rounded),
    Field("note", "text", omit=lambda note: not note),
    Field("proofs", omit=_is_none),
    Field("certification", omit=_is_none),  # validate._check_bound and check_certification
))

#: ``measure --json`` (robustcheck.result.Measurement): the bounds are written at the top level, by name.
MEASUREMENT = Record("a robustcheck measurement", (
    Field("graph", "record", record=GRAPH),
    Field("nodes", "integer", null=False, low=1, get=lambda m: m.graph["nodes"]),
    Field("edges", "integer", null=False, low=0, get=lambda m: m.graph["edges"]),
    Field("leaders", "labels", limit=True, omit=_is_none),
    Field("values", "record", record=BOUND, spread=lambda: tuple(measured())),
    Field("seconds", "number", low=0, omit=_is_none, encode=_rounded),
    Field("time_limit", "number", low=0, omit=_is_none),
    Field("interrupted", "boolean", omit=lambda interrupted: not interrupted),
    Field("command", "text", omit=_is_none),
), kind="measurement")

def _repairable() -> list[str]:
    from ..properties import property_names

    return property_names(lambda kind: kind.repaired_by is not None)


#: What ``repair`` can make true (the types with a repair strategy), and the statuses of its answer (those of
#: robustcheck.repair.STATUSES).
REPAIRABLE = tuple(_repairable())
REPAIR_STATUSES = ("optimal", "upper-bound", "unknown", "impossible")

#: The proof of a repair's lower bound; the cuts' sets follow the property (validate._check_repair).
REPAIR_PROOF = Record("the proof of a repair", (
    Field("lower bound", "text"),
    Field("kind", "text"),
    Field("cuts"),
    Field("cut count", "integer", low=0),
    Field("upper bound", "text"),
    Field("note", "text"),
))

#: The arcs (and leaders) a repair could add.
REPAIR_CANDIDATES = Record("the candidates of a repair", (
    Field("given", "text"),
    Field("file", "text"),
    Field("weighted", "boolean"),
    Field("count", "integer", low=0, high=lambda n: n * (n - 1)),
    Field("arcs", check=check_arcs),
    Field("leader costs", check=_check_prices),  # only strong and tlf take new leaders: validate._check_repair
))

#: ``repair --json`` (robustcheck.repair.result.Repair).
REPAIR = Record("a repair result", (
    Field("property", "text", need="required", choices=_repairable, words="of a repair "),
    Field("params", "object", need="required", null=False),  # validate._check_params
    Field("description", "text"),
    Field("status", "text", need="required", choices=REPAIR_STATUSES),
    Field("arcs", need="required", check=check_arcs,
          encode=lambda arcs: None if arcs is None else [dict(a) for a in arcs]),
    Field("size", get=lambda r: None if r.arcs is None else len(r.arcs)),  # the number of arcs
    Field("leaders_added", "labels", limit=True),
    Field("cost", "number", need="required", low=0, encode=_whole),
    Field("lower", "number", need="required", null=False, low=0, encode=_whole),
    Field("upper", "number", need="required", low=0, encode=_whole),
    Field("proof", "record", need="required", null=False, record=REPAIR_PROOF),
    Field("method", "text"),
    Field("exact", "boolean"),
    Field("before", need="required"),  # each a RESULT, checked with the repair's parameters
    Field("after", need="required"),
    Field("counterexample"),  # its sets follow the property: validate._check_repair
    Field("reason", "text"),
    Field("candidates", "record", need="required", null=False, record=REPAIR_CANDIDATES),
    Field("master", "text"),
    Field("engine", "text"),
    Field("seconds", "number", need="required", null=False, low=0, encode=_rounded),
    Field("stats", "object"),
    Field("graph", "record", record=GRAPH),
    Field("undirected", "boolean", null=False),
    Field("command", "text", omit=_is_none),
    Field("replay", "record", written=False, record=Record("the replays of a repair", (
        Field("before", "record", need="given", null=False, record=REPLAY),
        Field("after", "record", need="given", null=False, record=REPLAY_AFTER),
    ))),
), kind="repair")

#: ``leaders --json`` (robustcheck.leaders.design.LeaderDesign).
DESIGN = Record("a leader design", (
    Field("property", "text", need="required", choices=_designable, words="of a leader design "),
    Field("params", "object", need="required", null=False),
    Field("status", "text", need="required", choices=("optimal", "infeasible", "unknown")),
    Field("leaders", "labels", need="required", limit=True),
    Field("size", "integer", low=0, get=lambda d: None if d.leaders is None else len(d.leaders)),
    Field("lower", "integer", need="required", null=False, low=0),
    Field("upper", "integer", need="required", low=0),
    Field("certificate", "sets", limit=True),
    Field("greedy", "object"),
    Field("proof", "record", null=False, get=lambda d: {
        "lower bound": d.stats.get("lower bound proof"), "model": d.stats.get("method"), "cuts": d.cuts},
        record=Record("the proof of a leader design", (
            Field("lower bound", "text"), Field("model", "text"), Field("cuts", check=_check_cuts)))),
    Field("counterexample", "labels", limit=True),
    Field("backend", "text"),
    Field("seconds", "number", null=False, low=0, encode=_rounded),
    Field("stats", "object", null=False),
    Field("graph", "record", record=GRAPH),
    Field("command", "text", omit=_is_none),
), kind="design")

#: Every top-level record, by its kind.
RECORDS: dict[str, Record] = {"result": RESULT, "measurement": MEASUREMENT, "repair": REPAIR, "design": DESIGN}
