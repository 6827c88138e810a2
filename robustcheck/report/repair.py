"""The report of a repair (``robustcheck repair ... --report DIR``): what was added, and the proofs.

The page shows the new arcs in their own colour on the repaired graph (with
the original counterexample's sets coloured, so one sees the new arcs enter
them), lists them, puts the before and after verdicts side by side with
their certificates explained node by node (:mod:`.explain`, which re-checks
each certificate against its graph), states what proves the lower bound,
and, with ``--replay``, shows the original attack before and after the
repair. Impossible targets show the reason and the surviving counterexample.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ..errors import InvalidParameter
from ..graph import Digraph
from ..result import value_text
from ..resultfile import CLAIMED, Assessment, is_repair, validate_result
from ._context import NOT_REPROVED, figure_entry, graph_facts, replay_context, set_tables
from .explain import describe, explain, resolve_labels

__all__ = ["is_repair", "repair_context"]

#: Above this many certificate members the node-by-node tables are left out (the JSON has everything).
TABLE_MEMBERS_MAX = 300
#: The arc table lists at most this many arcs.
ARCS_SHOWN_MAX = 1000
#: The proof section lists at most this many cuts.
CUTS_SHOWN_MAX = 60


def _number(value: Any) -> str:
    if value is None:
        return "—"
    return f"{value:g}" if isinstance(value, float) else str(value)


def _explained(result: Mapping[str, Any], D: Digraph, property_name: str) -> dict[str, Any]:

    explanation = explain(result, D)
    size = sum(len(s.members) for s in explanation.sets)
    shown = size <= TABLE_MEMBERS_MAX
    return {"headline": explanation.headline, "kind": explanation.kind, "roles": explanation.roles,
            "tables": set_tables(explanation) if shown else [],
            "conclusion": list(explanation.conclusion) if shown else [],
            "omitted": None if shown else f"the certificate has {size} members, too many to list (see result.json)"}


def repair_context(data: Mapping[str, Any], D: Digraph, files: dict[str, bytes],
                   assessment: Assessment | None = None) -> dict[str, Any]:
    """The template context of a repair report; figures are added to ``files``.

    ``assessment`` (:func:`robustcheck.resultfile.assess`) says how each
    statement is known: re-checked from a certificate here, computed by this
    run, or only claimed by a saved file.
    """
    from ..resultfile import repaired_graph
    from .figures import graph_figure

    if not is_repair(data):
        raise InvalidParameter("not a repair result (kind is not 'repair')")
    validate_result(data, "the repair result")  # the one schema (robustcheck.resultfile), not a weaker copy of it
    status = data["status"]
    params = data.get("params") or {}
    # The property's own description from its parameters, never the file's free text ``description``.
    description = describe(D, data["property"], params)
    arcs = data.get("arcs") or []
    added = [(resolve_labels(D, [a["source"]], "an added arc")[0], resolve_labels(D, [a["target"]], "an added arc")[0])
             for a in arcs]
    repaired = repaired_graph(data, D)
    leaders = resolve_labels(D, params["leaders"], "the leader set") if "leaders" in params else None
    new_leaders = resolve_labels(D, data.get("leaders_added") or [], "the new leaders")
    candidates = data.get("candidates") or {}
    weighted = bool(candidates.get("weighted")) or "leader costs" in candidates
    kind = "edges" if data.get("undirected") is True else "arcs"  # an undirected repair adds edges (both arcs)
    before = data["before"]
    before_view = _explained(before, D, data["property"]) if before.get("verdict") in ("fails", "holds") else None
    after = data.get("after")
    after_view = _explained(after, repaired, data["property"]) if after else None
    impossible = _impossible_view(data, D, status, params)
    roles = _figure_roles(before, before_view, impossible, leaders, new_leaders)
    headline = _headline(data, status, description, len(arcs), assessment)
    title = (f"{description}: " if len(description) <= 40 else "") + status.upper() + (
        f", {len(arcs)} arc(s) added" if arcs else "")
    figure, caption = graph_figure(repaired if arcs else D, roles, title=title, added=added)
    replay_view = _replay_views(data.get("replay"), D, files, roles)
    return {
        "kind": "repair",
        "title": f"robustcheck repair: making the graph {description}",
        "status": status,
        "headline": headline,
        "headline_claimed": headline.startswith(_AS_CLAIMED),
        "graph_facts": graph_facts(data, D, leaders),
        "question": _question(data, description, params, candidates, weighted, kind),
        "answer": _answer(data, status, kind),
        "command": data.get("command"),
        "arcs": [{"source": a["source"], "target": a["target"], "cost": _number(a.get("cost"))}
                 for a in arcs[:ARCS_SHOWN_MAX]],
        "arcs_omitted": max(0, len(arcs) - ARCS_SHOWN_MAX),
        "weighted": weighted,
        "verdicts": _verdicts(before, after),
        "before": before_view,
        "after": after_view,
        "impossible": impossible,
        "reason": data.get("reason"),
        "proof": _proof_view(data),
        "graph_figure": figure_entry("graph", figure, caption, files,
                                      "the repaired graph with the added arcs in black"),
        "stats": [(str(k), value_text(v)) for k, v in (data.get("stats") or {}).items()],
        "replay": replay_view,
        **_claims(assessment),
    }


def _question(data: Mapping[str, Any], description: str, params: Mapping[str, Any], candidates: Mapping[str, Any],
              weighted: bool, kind: str) -> list[tuple[str, str]]:
    """The rows saying what was asked: the property, its parameters, what may be added, and the goal."""
    return [("property", f"{data['property']} ({description})"),
            ("parameters", ", ".join(f"{k} = {value_text(v)}" for k, v in params.items()) or "none"),
            (f"{kind} that may be added", str(candidates.get("given", "")) +
             (f" (from {candidates['file']})" if candidates.get("file") else "")),
            ("goal", "least total cost" if weighted else f"fewest {kind}")]


def _answer(data: Mapping[str, Any], status: str, kind: str) -> list[tuple[str, str]]:
    """The rows of the answer: status, size and cost, the proved bounds, method and time."""
    bounds = (_number(data.get("lower")) if status == "optimal"
              else f"between {_number(data.get('lower'))} and {_number(data.get('upper'))}")
    answer = [("status", status.upper()), (f"{kind} added", _number(data.get("size"))),
              ("cost of the repair", _number(data.get("cost"))), ("cheapest possible cost", bounds),
              ("method", str(data.get("method", ""))), ("time", f"{float(data.get('seconds', 0.0)):.3f} s")]
    if data.get("leaders_added"):
        answer.insert(2, ("leaders added", value_text(data["leaders_added"])))
    return answer


def _impossible_view(data: Mapping[str, Any], D: Digraph, status: str, params: Mapping[str, Any]
                     ) -> dict[str, Any] | None:
    """An impossible target's surviving counterexample, explained as a failing verdict of D."""
    if status != "impossible" or not data.get("counterexample"):
        return None
    pseudo = {"property": data["property"], "params": params, "verdict": "fails",
              "certificate": data["counterexample"], "engine": "repair"}
    return _explained(pseudo, D, data["property"])


def _figure_roles(before: Mapping[str, Any], before_view: dict[str, Any] | None, impossible: dict[str, Any] | None,
                  leaders: Any, new_leaders: Any) -> dict[str, Any]:
    """The sets coloured in the figure: the original (or surviving) counterexample's, and every leader."""
    roles: dict[str, Any] = {}
    if before_view is not None and before.get("verdict") == "fails":
        roles = dict(before_view["roles"])
    if impossible is not None:
        roles = dict(impossible["roles"])
    if leaders is not None or new_leaders:
        roles["leaders"] = tuple(list(leaders or []) + list(new_leaders))
    return roles


def _replay_views(replay: Mapping[str, Any] | None, D: Digraph, files: dict[str, bytes],
                  roles: Mapping[str, Any]) -> dict[str, Any] | None:
    """The original attack before and after the repair (``--replay``), their figures added to ``files``."""
    if not replay:
        return None
    replay_view = {"before": replay_context(replay["before"], D, files, roles, True),
                   "after": _after_replay(replay["after"], files, roles)}
    # the figure of the original replay is named trajectory-before
    if replay_view["before"].get("figure"):
        entry = replay_view["before"]["figure"]
        files["trajectory-before.png"] = files.pop("trajectory.png")
        files["trajectory-before.svg"] = files.pop("trajectory.svg")
        entry.update(png="trajectory-before.png", svg="trajectory-before.svg")
    if replay_view["after"].get("pending"):
        replay_view["after"]["figure"] = figure_entry("trajectory", replay_view["after"].pop("pending"),
                                                       replay_view["after"].pop("caption"), files,
                                                       "trajectories of the replay after the repair")
    return replay_view


def _verdicts(before: Mapping[str, Any], after: Mapping[str, Any] | None) -> list[tuple[str, str]]:
    return [("before (original graph)", f"{before.get('verdict', '').upper()} (engine {before.get('engine')})"),
            ("after (repaired graph)", "—" if not after else
             f"{after.get('verdict', '').upper()} (engine {after.get('engine')})")]


def _proof_view(data: Mapping[str, Any]) -> dict[str, Any]:
    """What proves the lower bound, with at most :data:`CUTS_SHOWN_MAX` of its cuts."""
    proof = data.get("proof") or {}
    cuts = proof.get("cuts") or []
    return {"lower": _number(data.get("lower")), "text": proof.get("lower bound", ""),
            "kind": proof.get("kind", ""), "upper": proof.get("upper bound"),
            "count": proof.get("cut count", len(cuts)), "note": proof.get("note"),
            "cuts": [value_text(c) for c in cuts[:CUTS_SHOWN_MAX]],
            "more": max(0, len(cuts) - CUTS_SHOWN_MAX)}


def _claims(assessment: Assessment | None) -> dict[str, Any]:
    """How each statement is known (``claims``), and whether any is only claimed by the file (``claimed``)."""
    return {"claims": [{"statement": c.statement, "status": c.shown, "claimed": not c.proved}
                       for c in (assessment.claims if assessment is not None else ())],
            "claimed": assessment is not None and bool(assessment.unproved)}


#: How a headline that only repeats the file's claims begins (the status line then says it is claimed).
_AS_CLAIMED = "As the result file says"


def _headline(data: Mapping[str, Any], status: str, description: str, count: int,
              assessment: Assessment | None) -> str:
    """The report's first sentence, stating as fact only what a certificate or this run proved.

    As a verify report does (render._verdict_assurance): a statement the
    assessment only has as claimed by the file ("the repaired graph has the
    property", "no cheaper repair exists", "no allowed arcs suffice") is
    headlined as what the file says, with the words of
    :data:`robustcheck.resultfile.STATUS_TEXT`, never as a proved fact.
    """

    cost, lower = _number(data.get("cost")), _number(data.get("lower"))
    claims = assessment.claims if assessment is not None else ()

    def claimed(subject: str, side: str = "verdict") -> bool:
        return any(c.subject == subject and c.side == side and c.status == CLAIMED for c in claims)

    works = f"adding {count} arc(s) (cost {cost}) makes the graph {description}"
    if status == "impossible":
        statement = f"no allowed set of arcs makes the graph {description}"
        if claimed("impossible") or claimed("before"):
            return (f"{_AS_CLAIMED}, {statement}; this is {NOT_REPROVED}. "
                    f"{data.get('reason') or ''}").rstrip()
        return f"Impossible: {statement}. {data.get('reason') or ''}".rstrip()
    if status == "unknown":
        found = (f"The best repair found costs {cost}" + (" (claimed by the file)" if claimed("after") else "")
                 if data.get("arcs") is not None else "No repair was found")
        bound = "" if lower == "0" else (f"; the file says the cheapest costs at least {lower}, {NOT_REPROVED}"
                                         if claimed("cost", "lower") else f"; the cheapest costs at least {lower}")
        return f"Unknown: a limit stopped the search. {found}{bound}."
    if status == "optimal" and count == 0 and not claimed("before"):
        return f"Optimal: the graph is already {description}; no arc is needed."
    unproved = [what for what, subject, side in (
        (f"that {works}", "after", "verdict"),
        ("that no cheaper repair exists" if status == "optimal" else f"that the cheapest repair costs at least {lower}",
         "cost", "lower"),
        ("that the original graph fails", "before", "verdict")) if claimed(subject, side)]
    if unproved:
        label = "optimal" if status == "optimal" else "an upper bound only"
        return (f"{_AS_CLAIMED}, the repair is {label}: {' and '.join(unproved)} {'are' if len(unproved) > 1 else 'is'} {NOT_REPROVED} (see What this "
                "report re-checked; robustcheck report --reprove decides the verdicts again, robustcheck repair "
                "re-proves the bound).")
    if status == "optimal":
        return f"Optimal: {works}, and no cheaper repair exists."
    return f"Upper bound only: {works}; the cheapest repair costs at least {lower}."


def _after_replay(after: Mapping[str, Any], files: dict[str, bytes], roles: Mapping[str, Any]) -> dict[str, Any]:
    from .figures import trajectory_figure

    measured = after.get("measured") or {}

    def number(value: Any) -> str:
        return "—" if value is None else (f"{value:.6g}" if isinstance(value, float) else str(value))

    facts = [("the same attack", str(after.get("attack", ""))), ("F", str(after.get("F", ""))),
             ("misbehaving agents", value_text(after.get("adversaries") or []) if after.get("adversaries") else "none"),
             ("final spread of the normal agents", number(measured.get("final_spread"))),
             ("maximum tracking error |x_i - x_r| at the end", number(measured.get("max_error"))),
             ("converged at step", number(measured.get("converged_step")) if measured.get("converged_step") is not None
              else "did not converge"),
             ("the attacked sets kept their values", "yes" if after.get("sets_held") else "no")]
    context: dict[str, Any] = {"facts": facts, "defeated": bool(after.get("attack_defeated")),
                               "statement": str(after.get("statement", "")), "figure": None}
    if after.get("trajectory") and after["trajectory"].get("steps"):
        figure, caption = trajectory_figure(after, {k: v for k, v in roles.items() if k != "leaders"})
        context["pending"], context["caption"] = figure, caption
    return context
