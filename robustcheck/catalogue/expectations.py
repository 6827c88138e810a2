"""The expectations an instance file carries, and how one is re-checked.

An instance is a graph file (GraphML or node-link JSON) whose graph
attribute ``expectations`` is a JSON-encoded list of checks (GraphML
attributes are flat scalars, so the list travels as one string). Each check
is an object:

* a **verdict check**: ``{"id", "property", <params>, "expect": "holds" | "fails",
  "source"}`` with ``property`` one of r-reachable, r-robust, rs-robust, strong,
  tlf and its parameters ``r``, ``s``, ``F``, ``S`` as in
  :func:`robustcheck.api.verify`. ``leaders`` (labels) may be given; by default
  the file's ``leader`` node attribute is used. A ``fails`` check may carry the
  known counterexample as ``certificate`` (``{"S1", "S2"}`` or ``{"C"}`` by
  label); it is re-checked by :mod:`robustcheck.definitions` on its own.
* a **value check**: ``{"id", "quantity", "expect": <int>, "source"}`` with
  ``quantity`` one of ``r`` (r(D)), ``s`` (s*(r), give ``r``), ``strong_r`` and
  ``tlf_F`` (with respect to the leaders, as :func:`robustcheck.api.measure`).

``source`` says where the expectation comes from: a theorem, a published
example, a closed form (with its argument when elementary), or a regression
value computed when the instance was catalogued. instances/README.md
documents the schema for people.
"""

from __future__ import annotations

import json
from collections.abc import Hashable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from .. import api
from ..engines import Deadline
from ..errors import EngineUnavailable, GraphInputError, InternalError, InvalidParameter, RobustcheckError
from ..graph import Digraph
from ..properties import PROPERTIES, QUANTITIES, make_property
from ..result import Verdict

__all__ = ["Expectation", "PROPERTY_PARAMS", "QUANTITY_PARAMS", "parse_expectations", "encode_expectations",
           "check_expectation", "recheck_certificate", "Outcome", "with_fallback", "FALLBACK_ENGINES"]

#: Parameters each property takes in a verdict check (leaders come from the file unless given).
PROPERTY_PARAMS = {name: tuple(p for p in cls.parameters if p != "leaders") for name, cls in PROPERTIES.items()}
#: Parameters each quantity takes in a value check (leaders likewise).
QUANTITY_PARAMS = {name: tuple(p for p in q.fixed if p != "leaders") for name, q in QUANTITIES.items()}
_COMMON_KEYS = {"id", "expect", "source", "leaders", "certificate", "property", "quantity"}


@dataclass(frozen=True)
class Expectation:
    """One catalogued check; see the module docstring for the fields."""

    id: str
    expect: Any
    source: str
    property_name: str | None = None
    quantity: str | None = None
    params: Mapping[str, Any] = field(default_factory=dict)
    leaders: tuple[Hashable, ...] | None = None
    certificate: Mapping[str, Any] | None = None

    @property
    def kind(self) -> str:
        return "verdict" if self.property_name is not None else "value"

    @property
    def needs_leaders(self) -> bool:
        if self.property_name is not None:
            return "leaders" in PROPERTIES[self.property_name].parameters
        return self.quantity is not None and "leaders" in QUANTITIES[self.quantity].fixed

    def describe(self) -> str:
        """A short human label such as ``tlf F=2`` or ``r(D)``."""
        params = " ".join(f"{k}={v}" for k, v in self.params.items() if k != "S")
        if self.kind == "verdict":
            return f"{self.property_name} {params}".strip()
        name = {"r": "r(D)", "s": "s*(r)", "strong_r": "max strong r", "tlf_F": "max TLF F"}[self.quantity or ""]
        return f"{name} {params}".strip()

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"id": self.id}
        out["property" if self.kind == "verdict" else "quantity"] = self.property_name or self.quantity
        out.update(self.params)
        if self.leaders is not None:
            out["leaders"] = list(self.leaders)
        out["expect"] = self.expect
        if self.certificate is not None:
            out["certificate"] = dict(self.certificate)
        out["source"] = self.source
        return out


def _parse_one(path: str, position: int, raw: Any) -> Expectation:
    where = f"expectation {position}"
    if not isinstance(raw, dict):
        raise GraphInputError(path, f"{where} is not a JSON object")
    ident = raw.get("id", str(position))
    where = f"expectation {ident!r}"
    if not isinstance(raw.get("source"), str) or not raw["source"].strip():
        raise GraphInputError(path, f"{where} has no 'source' saying where it comes from")
    if ("property" in raw) == ("quantity" in raw):
        raise GraphInputError(path, f"{where} must have exactly one of 'property' (a verdict) or 'quantity' (a value)")
    if "property" in raw:
        name, table = raw["property"], PROPERTY_PARAMS
        if name not in table:
            raise GraphInputError(path, f"{where}: unknown property {name!r}; choose one of {', '.join(table)}")
        if raw.get("expect") not in ("holds", "fails"):
            raise GraphInputError(path, f"{where}: 'expect' must be \"holds\" or \"fails\", got {raw.get('expect')!r}")
    else:
        name, table = raw["quantity"], QUANTITY_PARAMS
        if name not in table:
            raise GraphInputError(path, f"{where}: unknown quantity {name!r}; choose one of {', '.join(table)}")
        value = raw.get("expect")
        if isinstance(value, bool) or not isinstance(value, int):
            raise GraphInputError(path, f"{where}: 'expect' must be an integer value, got {value!r}")
    wanted = table[name]
    extra = set(raw) - _COMMON_KEYS - set(wanted)
    if extra:
        raise GraphInputError(path, f"{where}: {name} does not take {', '.join(sorted(extra))}")
    missing = [key for key in wanted if key not in raw]
    if missing:
        raise GraphInputError(path, f"{where}: {name} needs {', '.join(missing)}")
    leaders = raw.get("leaders")
    if leaders is not None and not isinstance(leaders, list):
        raise GraphInputError(path, f"{where}: 'leaders' must be a list of node labels")
    certificate = raw.get("certificate")
    if certificate is not None and not isinstance(certificate, dict):
        raise GraphInputError(path, f"{where}: 'certificate' must be an object such as {{\"C\": [...]}}")
    return Expectation(
        id=str(ident), expect=raw["expect"], source=raw["source"],
        property_name=raw.get("property"), quantity=raw.get("quantity"),
        params={key: raw[key] for key in wanted},
        leaders=tuple(leaders) if leaders is not None else None,
        certificate=certificate,
    )


def parse_expectations(path: str, attributes: Mapping[str, Any]) -> list[Expectation] | None:
    """The checks in a file's graph attributes, or None when it has no ``expectations``.

    Raises
    ------
    GraphInputError
        When the attribute is present but malformed (naming the file and the check).
    """
    text = attributes.get("expectations")
    if text is None:
        return None
    try:
        data = json.loads(text) if isinstance(text, str) else text
    except json.JSONDecodeError as error:
        raise GraphInputError(path, f"graph attribute 'expectations' is not valid JSON: {error.msg}") from None
    if not isinstance(data, list) or not data:
        raise GraphInputError(path, "graph attribute 'expectations' must be a nonempty JSON list of checks")
    checks = [_parse_one(path, position, raw) for position, raw in enumerate(data)]
    ids = [check.id for check in checks]
    duplicates = sorted({i for i in ids if ids.count(i) > 1})
    if duplicates:
        raise GraphInputError(path, f"expectation ids must be unique; repeated: {', '.join(duplicates)}")
    return checks


def encode_expectations(checks: Sequence[Expectation | Mapping[str, Any]]) -> str:
    """The ``expectations`` attribute value for ``checks`` (compact, key order kept)."""
    return json.dumps([c.to_json() if isinstance(c, Expectation) else dict(c) for c in checks],
                      separators=(",", ":"))


# -- re-checking ------------------------------------------------------------

#: What ``auto`` tries after its own choice when that engine refuses the
#: instance: the naive reference, exact for n <= 14.
FALLBACK_ENGINES = ("naive",)


@dataclass(frozen=True)
class Outcome:
    """What re-checking one expectation found (JSON-ready through :meth:`to_dict`).

    ``status`` is ``pass`` (proved equal to the expectation), ``mismatch``
    (proved different, with ``certificate``; also an engine whose certificate
    the definitions reject), ``unknown`` (a time limit left
    it open) or ``error`` (it could not be checked: no engine, bad parameters,
    a stored certificate that does not check).
    """

    instance: str
    id: str
    check: str
    expected: Any
    found: Any
    status: str
    engine: str | None = None
    seconds: float = 0.0
    certificate: Any = None
    message: str | None = None
    #: ``regress --certify N``: "yes: DRAT proof checked by ..." or "no: reason" for a holds check, else None.
    certified: str | None = None

    def to_dict(self) -> dict[str, Any]:
        out = dict(self.__dict__)
        out["seconds"] = round(self.seconds, 6)
        return out


def _leaders_for(check: Expectation, file_leaders: Sequence[Hashable] | None) -> list[Hashable] | None:
    if check.leaders is not None:
        return list(check.leaders)
    return list(file_leaders) if file_leaders is not None else None


def recheck_certificate(D: Digraph, check: Expectation, leaders: Sequence[Hashable] | None) -> bool:
    """Whether the check's stored counterexample refutes its property, by the definitions alone."""
    cert = check.certificate or {}
    params = dict(check.params)
    if check.needs_leaders:
        params["leaders"] = leaders
    prop = make_property(D, check.property_name or "", **params)
    try:
        witness = {key: D.resolve(value, "the stored certificate") for key, value in cert.items()}
    except InvalidParameter:
        return False
    return set(witness) == set(prop.counterexample_keys) and prop.is_counterexample(D, witness)


def with_fallback(engine: str, attempt):
    """Run ``attempt(engine)``; for ``auto``, fall back to :data:`FALLBACK_ENGINES` when unavailable.

    When nothing can run, the EngineUnavailable names every engine tried and why.
    """
    try:
        return attempt(engine)
    except EngineUnavailable as first:
        if engine != "auto":
            raise
        reasons = [f"auto: {first}"]
        for name in FALLBACK_ENGINES:
            try:
                return attempt(name)
            except EngineUnavailable as error:
                reasons.append(f"{name}: {error}")
        raise EngineUnavailable("no available exact engine can check this (" + "; ".join(reasons) + ")") from None


def check_expectation(instance: str, D: Digraph, file_leaders: Sequence[Hashable] | None, check: Expectation,
                      engine: str = "auto", time_limit: float | None = None,
                      certify_up_to: int | None = None) -> Outcome:
    """Re-check one expectation on ``D``; never raises for an expected error (it becomes ``error``).

    With ``certify_up_to``, a passing ``holds`` verdict check on a graph of at
    most that many nodes is certified as well (docs/definitions.md, *Certified
    holds*; the proof is checked in a temporary directory and not kept): a
    proof the checker rejects makes the check ``error``, a certification
    stopped by ``time_limit`` makes it ``unknown``.
    """
    base = dict(instance=instance, id=check.id, check=check.describe(), expected=check.expect)
    leaders = _leaders_for(check, file_leaders)
    try:
        needs_leaders = check.needs_leaders
        if needs_leaders and leaders is None:
            return Outcome(**base, found=None, status="error",
                           message="needs leaders, but the file marks none and the check names none")
        if check.kind == "verdict":
            outcome = _check_verdict(base, D, check, leaders if needs_leaders else None, engine, time_limit)
            if certify_up_to is not None and D.n <= certify_up_to and outcome.status == "pass" and outcome.found == "holds":
                return _certify_outcome(outcome, D, check, leaders if needs_leaders else None, time_limit)
            return outcome
        return _check_value(base, D, check, leaders if needs_leaders else None, engine, time_limit)
    except InternalError as error:
        # an engine answered with a certificate the definitions reject: that is a
        # regression of the tool itself, so it fails the run like a mismatch
        return Outcome(**base, found="internal error", status="mismatch", message=str(error))
    except RobustcheckError as error:
        return Outcome(**base, found=None, status="error", message=str(error))


def _check_verdict(base, D, check, leaders, engine, time_limit) -> Outcome:
    if check.certificate is not None:
        if check.expect != "fails":
            return Outcome(**base, found=None, status="error", message="a 'holds' check cannot carry a counterexample")
        if not recheck_certificate(D, check, leaders):
            return Outcome(**base, found=None, status="error",
                           message=f"the stored counterexample {dict(check.certificate)} does not refute "
                                   f"{check.describe()} (checked by the definitions)")
    params = dict(check.params)
    if leaders is not None:
        params["leaders"] = leaders
    result = with_fallback(engine, lambda name: api.verify(D, check.property_name, engine=name, time_limit=time_limit,
                                                            **params))
    found = result.verdict.value
    if result.verdict is Verdict.UNKNOWN:
        status = "unknown"
    else:
        status = "pass" if found == check.expect else "mismatch"
    return Outcome(**base, found=found, status=status, engine=result.engine, seconds=result.seconds,
                   certificate=result.certificate,
                   message="time limit reached" if status == "unknown" else None)


def _certify_outcome(outcome: Outcome, D: Digraph, check: Expectation, leaders: Sequence[Hashable] | None,
                     time_limit: float | None) -> Outcome:
    from dataclasses import replace

    from ..certify.core import certification
    from ..result import certification_text

    params = dict(check.params)
    if leaders is not None:
        params["leaders"] = leaders
    prop = make_property(D, check.property_name or "", **params)
    record = certification(D, prop, None, time_limit=time_limit)
    if record is None:
        return outcome
    if record["certified"]:
        return replace(outcome, certified="yes: " + (certification_text(record) or "").removeprefix("holds, certified: "))
    reason = str(record.get("reason"))
    status = "unknown" if "time limit" in reason else "error"
    return replace(outcome, status=status, certified=f"no: {reason}", message=f"holds, but not certified: {reason}")


def _check_value(base, D, check, leaders, engine, time_limit) -> Outcome:
    params = dict(check.params)
    if leaders is not None:
        params["leaders"] = leaders
    bound = with_fallback(engine, lambda name: api.optimize(D, check.quantity or "", engine=name,
                                                             deadline=Deadline(time_limit), **params))
    found: Any = bound.value if bound.exact else [bound.lower, bound.upper]
    if bound.exact:
        status = "pass" if bound.value == check.expect else "mismatch"
    elif not bound.lower <= check.expect <= bound.upper:
        status = "mismatch"  # the proved bounds already exclude the expected value
    else:
        status = "unknown"
    certificate = {"witness": bound.witness, "at": bound.witness_params} if bound.witness is not None else None
    return Outcome(**base, found=found, status=status, engine=bound.engine, seconds=bound.seconds,
                   certificate=certificate, message=bound.note)
