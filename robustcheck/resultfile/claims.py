"""What a saved result claims and how each claim is known: re-checked certificates, claims, re-proofs."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

from ..errors import InvalidParameter
from ..graph import Digraph
from ..records import _shown, measured
from ..result import set_text
from .validate import is_measurement, is_repair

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
    from ..properties import from_params

    return from_params(D, name, params, witness_level=witness_level, by_text=True)


def _verdict_claims(data: Mapping[str, Any], D: Digraph, unproved: str) -> tuple[Claim, ...]:
    """The claim of a verdict, its certificate re-checked by the property's type (which asks the definitions)."""
    name, verdict, certificate = data["property"], data["verdict"], data.get("certificate")
    prop = _property(D, name, data["params"])
    described = prop.describe(D)
    if verdict == "unknown":
        return ()
    claim = Claim("verdict", "verdict", prop.statement(D, verdict == "holds"), CHECKED, name, data["params"],
                  verdict == "holds")
    if verdict == "fails":
        witness = prop.witness_from(D, "fails", certificate, prefix="the certificate's ")
        if witness is None:
            raise InvalidParameter(f"the result says the graph is not {described} but carries no counterexample")
        if not prop.is_counterexample(D, witness):
            shown = "; ".join(f"{k} = {set_text(D.label_list(v))}" for k, v in witness.items())
            raise InvalidParameter(f"the counterexample does not check: {shown} is not a counterexample to "
                                   f"{described} in this graph (the result was edited, or is of another graph)")
        return (claim,)
    # holds
    if certificate is None:
        return (replace(claim, status=unproved),)
    witness = prop.witness_from(D, "holds", certificate)
    if witness is None or not prop.is_proof(D, witness):
        raise InvalidParameter(f"the {'witness' if prop.proof_keys == 'node' else 'proof certificate'} "
                               f"{_shown(certificate)} does not check: it does not prove {prop.statement(D, True)} "
                               "in this graph")
    return (claim,)


def _bound_claims(data: Mapping[str, Any], D: Digraph, key: str, unproved: str) -> tuple[Claim, ...]:
    """The two claims of a measured value, its witness re-checked at exactly one level above ``upper``."""
    from ..properties import QUANTITIES

    bound = data[key]
    lower, upper = bound["lower"], bound["upper"]
    n = D.n
    leaders = data.get("leaders")
    r_value = data["r"].get("value") if isinstance(data.get("r"), Mapping) else None
    # (property, params at a level, the least and greatest value the quantity can take)
    # s, F_total and F_local are read off the (r, s) and r levels below; every other quantity is its
    # property at a level, with the fixed parameters (the leaders) of the measurement.
    if key in QUANTITIES and key != "s":
        q = QUANTITIES[key]
        name = q.property.name
        fixed = {"leaders": leaders} if "leaders" in q.fixed else {}
        least, most = q.minimum, q.maximum(n)
        level_key = q.key
        def at(v: int) -> dict[str, Any]:
            return {level_key: v, **fixed}
    elif key == "s":
        name, least, most = QUANTITIES["s"].property.name, 0, n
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
        name, least, most = QUANTITIES["s"].property.name, -1, (1 if n == 1 else (n + 1) // 2) - 1
        def at(v: int) -> dict[str, Any]:
            return {"r": v + 1, "s": v + 1}
    else:  # F_local
        name, least, most = QUANTITIES["r"].property.name, -1, ((1 if n == 1 else (n + 1) // 2) - 1) // 2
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
    from ..repair.problem import with_arcs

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
    from ..repair.problem import with_arcs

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
    for key in measured():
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
    from ..api import decide
    from ..engines import Deadline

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
