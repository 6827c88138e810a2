"""What the report templates of a result and of a repair share: the graph's facts, figures, replays and set tables.

``render.py`` (results and measurements) and ``repair.py`` (repairs) both build their
template context from these pieces.
"""

from __future__ import annotations

import base64
from collections.abc import Hashable, Mapping
from typing import Any

from ..graph import Digraph
from ..setwriting import set_text, value_text
from .explain import Explanation

__all__ = ["NOT_REPROVED", "data_uri", "graph_facts", "figure_entry", "replay_context", "set_tables", "join_set",
           "fed", "compare"]

#: The sentence every report format uses for a statement that only the result file makes.
NOT_REPROVED = "claimed by the file, not re-proved here"


def data_uri(payload: bytes, mime: str) -> str:
    return f"data:{mime};base64,{base64.b64encode(payload).decode('ascii')}"


def graph_facts(data: Mapping[str, Any], D: Digraph, leaders: list[Hashable] | None) -> list[tuple[str, str]]:
    """What the report says about the graph: its counts from the graph itself, never from the file."""
    graph = data["graph"]
    facts = [("graph file", str(graph.get("file", "(in memory)")))]
    if graph.get("format"):
        facts.append(("format", str(graph["format"])))
    facts += [("nodes n", str(D.n)), ("edges m", str(D.edge_count)),
              ("directed", "yes" if D.directed else "no (each edge both ways)"),
              ("graph SHA-256", D.digest)]
    if leaders is not None:
        facts.append(("leaders", set_text(leaders) if leaders else "none"))
    return facts


def figure_entry(name: str, figure: Any, caption: str, files: dict[str, bytes], alt: str) -> dict[str, str]:
    from .figures import render

    rendered = render(figure)
    files[f"{name}.png"] = rendered["png"]
    files[f"{name}.svg"] = rendered["svg"]
    return {"png": f"{name}.png", "svg": f"{name}.svg", "caption": caption, "alt": alt,
            "uri": data_uri(rendered["png"], "image/png")}


def replay_context(replay: Mapping[str, Any], D: Digraph, files: dict[str, bytes],
                    sets: Mapping[str, Any], fresh: bool) -> dict[str, Any]:
    from .figures import trajectory_figure

    measured = replay.get("measured") or {}
    facts = [("attack", str(replay.get("attack", ""))), ("F", str(replay.get("F", ""))),
             ("misbehaving agents", value_text(replay.get("adversaries") or []) if replay.get("adversaries") else "none"),
             ("their behaviour", str(replay.get("behavior", ""))),
             ("leaders", value_text(replay.get("leaders")) if replay.get("leaders") else "none"),
             ("reference x_r", ", ".join(f"{v} from step {s}" for s, v in replay.get("reference") or []) or "none"),
             ("steps", str(replay.get("steps", "")))]
    def number(value: Any, digits: int = 6) -> str:
        return "—" if value is None else (f"{value:.{digits}g}" if isinstance(value, float) else str(value))
    facts += [("final spread of the normal agents", number(measured.get("final_spread"))),
              ("maximum tracking error |x_i - x_r| at the end", number(measured.get("max_error"))),
              ("converged at step", number(measured.get("converged_step")) if measured.get("converged_step") is not None
               else "did not converge"),
              ("normal agents stayed in the hull of the initial values", "yes" if measured.get("in_hull") else "no")]
    # Optional keys of the simulator's replay object, shown when present.
    pinned = replay.get("pinned")
    if isinstance(pinned, Mapping) and pinned:
        facts.append(("agents held at fixed values", "; ".join(
            f"{name} = {value_text(entry.get('nodes', []))} at {entry.get('value')}" for name, entry in pinned.items()
            if isinstance(entry, Mapping))))
    model = replay.get("adversary_model")
    if isinstance(model, Mapping) and model:
        facts.append(("adversaries fit the models", f"F-total: {'yes' if model.get('f_total') else 'no'}, "
                                                    f"F-local: {'yes' if model.get('f_local') else 'no'}"))
    if replay.get("note"):
        facts.append(("note", str(replay["note"])))
    if not fresh:
        facts.insert(0, ("how it is known", "the simulation is claimed by the file, not re-run here (robustcheck "
                                            "replay RESULT.json runs it again)"))
    # Every key the templates read is set (they run with StrictUndefined): no figure without a trajectory.
    context: dict[str, Any] = {"facts": facts, "failure_shown": bool(replay.get("failure_shown")),
                               "failure": replay.get("failure") or "", "figure": None}
    if replay.get("trajectory") and replay["trajectory"].get("steps"):
        figure, caption = trajectory_figure(replay, sets)
        context["figure"] = figure_entry("trajectory", figure, caption, files, "trajectories of the replay")
    return context


def join_set(labels: Any) -> str:
    """A cell that lists nodes is a set, written as every output writes sets: ``{0}``, ``{}`` when empty."""
    return set_text(labels or ())


def set_tables(explanation: Explanation) -> list[dict[str, Any]]:
    """One table per certificate set: headers, and per node its cells and whether it meets a threshold.

    The headers and cells are the property's own (:mod:`robustcheck.explanation`); the same tables feed
    the HTML and the Markdown report, so both state the same facts.
    """
    tables = []
    for block in explanation.sets:
        rows = [{"node": row.label, "meets": row.meets or fed(row), "cells": list(row.cells)} for row in block.rows]
        tables.append({"name": block.name, "members": value_text(block.members), "size": len(block.members),
                       "summary": block.summary, "headers": list(block.headers), "rows": rows})
    return tables


def fed(row: Any) -> bool:
    """A row whose node meets a leader threshold (TLF: F+1 leader in-neighbours)."""
    return row.leader_threshold is not None and (row.leader_count or 0) >= row.leader_threshold


def compare(count: int, threshold: int) -> str:
    return f"{count} {'≥' if count >= threshold else '<'} {threshold}"
