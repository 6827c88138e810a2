"""The answer of a repair: a frozen record by node label, with its JSON object and a notebook table."""

from __future__ import annotations

import builtins
from collections.abc import Hashable, Mapping
from dataclasses import dataclass, field
from typing import Any

from ..text import joined_lines, printable, printable_set

__all__ = ["Repair", "STATUSES", "EXIT_STATUS", "format_repair"]

#: What each status means (also the text of ``robustcheck repair --help``).
STATUSES = {
    "optimal": "a cheapest repair, with the solver's proof that nothing cheaper works",
    "upper-bound": "a valid repair from the greedy; its cost is an upper bound only (a weaker lower bound is proved)",
    "unknown": "a limit stopped the exact search: the best repair found and a proved lower bound; optimality unknown",
    "impossible": "no allowed set of arcs works; the reason, and the counterexample that survives them all",
}

#: Exit status of ``robustcheck repair`` per status (2 is an input or usage error).
EXIT_STATUS = {"optimal": 0, "impossible": 1, "upper-bound": 3, "unknown": 3}


def number(value: float | None) -> float | int | None:
    """An integral float as an int (costs read better), anything else unchanged."""
    if value is None:
        return None
    return int(value) if float(value).is_integer() else float(value)


def _cost(value: Any) -> str:
    return "—" if value is None else f"{value:g}" if isinstance(value, float) else str(value)


def _certificate(cert: Any) -> str:
    if isinstance(cert, dict):
        return "; ".join(f"{key} = {printable_set(value)}" for key, value in cert.items())
    return str(cert)


def format_repair(data: dict[str, Any]) -> str:
    """The text report of a repair (the JSON object of ``repair --json``), every line through
    :func:`robustcheck.text.printable`."""
    g = data["graph"]
    weighted = data["candidates"].get("weighted") or "leader costs" in data["candidates"]
    undirected = bool(data.get("undirected"))
    kind = "edges" if undirected else "arcs"
    lines = [
        f"graph: {g.get('file', '<memory>')} ({g['nodes']} nodes, {g['edges']} edges, "
        f"{'directed' if g['directed'] else 'undirected'})",
        f"goal: {'cheapest' if weighted else 'fewest'} {kind} making the graph {data['description']}"
        + (" (each edge adds both arcs and costs once)" if undirected else ""),
        f"candidates: {data['candidates'].get('given')}"
        + (f" from {data['candidates']['file']}" if data["candidates"].get("file") else ""),
    ]
    before = data["before"]
    line = f"before: {before['verdict'].upper()} (engine {before['engine']})"
    if before["verdict"] == "fails":
        line += f": counterexample {_certificate(before['certificate'])}"
    lines.append(line)
    status = data["status"]
    seconds = f"{data['seconds']:.3f} s"
    if status == "impossible":
        lines.append(f"status: IMPOSSIBLE  no allowed set of {kind} works ({seconds})")
        lines.append(f"reason: {data['reason']}")
        if data.get("counterexample"):
            lines.append(f"surviving counterexample: {_certificate(data['counterexample'])}")
        return joined_lines(lines)
    if status == "optimal":
        lines.append(f"status: OPTIMAL  minimum {'cost' if weighted else 'number of ' + kind} {_cost(data['cost'])}  "
                     f"({data['method']}, {seconds})")
    elif status == "upper-bound":
        lines.append(f"status: UPPER BOUND ONLY  a repair of cost {_cost(data['cost'])}; the minimum is at least "
                     f"{_cost(data['lower'])}  ({data['method']}, {seconds})")
    else:
        shown = "" if data["upper"] is None else f" and {_cost(data['upper'])}"
        lines.append(f"status: UNKNOWN  the minimum is between {_cost(data['lower'])}{shown}  (limit reached: "
                     f"optimality unknown; {data['method']}, {seconds})")
    if data["arcs"] is not None:
        lines.append(f"{kind} added ({len(data['arcs'])}):")
        joint = "--" if undirected else "->"
        for arc in data["arcs"]:
            cost = f"  (cost {_cost(arc['cost'])})" if weighted else ""
            lines.append(f"  {printable(arc['source'])} {joint} {printable(arc['target'])}{cost}")
    if data.get("leaders_added"):
        lines.append(f"leaders added: {printable_set(data['leaders_added'])}")
    proof = data["proof"]
    lines.append(f"lower bound {_cost(data['lower'])}: {proof.get('lower bound')}"
                 + ("" if data["exact"] or status == "optimal" else " (the greedy's repair is an upper bound only)"))
    if proof.get("upper bound"):
        lines.append(f"upper bound {_cost(data['upper'])}: {proof['upper bound']}")
    after = data.get("after")
    if after is not None:
        line = f"after: {after['verdict'].upper()} (engine {after['engine']})"
        if isinstance(after.get("certificate"), dict) and "order" in after["certificate"]:
            order = after["certificate"]["order"]
            shown = ", ".join(str(x) for x in order[:30]) + (", ..." if len(order) > 30 else "")
            line += f": order certificate [{shown}]"
        lines.append(line)
    return joined_lines(lines)


@dataclass(frozen=True, repr=False)
class Repair:
    """The fewest (cheapest) arcs that give a digraph a property, with the proofs (labels throughout).

    Attributes
    ----------
    property, params, description
        The target, as for :func:`robustcheck.verify`, and in words.
    status
        ``optimal``, ``upper-bound``, ``unknown`` or ``impossible`` (:data:`STATUSES`).
    arcs
        The arcs added, ``{"source": u, "target": v, "cost": c}`` (u -> v),
        or None when no repair is known. In an undirected repair
        (``undirected``), one entry per edge {u, v} added (both arcs), with
        the edge's cost.
    leaders_added
        New leaders (the leader/arc mix), else None.
    cost
        Total cost of the repair (arcs plus new leaders), None when none is known.
    lower, upper
        Proved bounds on the cheapest cost: ``lower`` by ``proof["lower bound"]``,
        ``upper`` by the repaired graph, re-verified (``after``).
    proof
        ``lower bound`` (in words), ``kind`` (the kind of proof), ``cuts`` (the
        counterexamples of the original graph behind it, re-checked by the
        definitions) and ``upper bound``.
    method, exact
        How the repair was found, and whether the method is exact (a greedy
        answer is an upper bound only unless its bound meets it).
    before, after
        The verdicts (the JSON of ``verify --json``) on the original graph,
        with its counterexample, and on the repaired graph, with its
        certificate (``after`` is None without a repair).
    counterexample, reason
        Why a target is impossible: the counterexample that survives every
        allowed arc (by label), and the reason in words.
    """

    property: str
    params: Mapping[str, Any]
    description: str
    status: str
    arcs: list[Mapping[str, Any]] | None
    leaders_added: list[Hashable] | None
    cost: float | None
    lower: float
    upper: float | None
    proof: Mapping[str, Any]
    method: str
    exact: bool
    before: Mapping[str, Any]
    after: Mapping[str, Any] | None
    counterexample: Mapping[str, Any] | None = None
    reason: str | None = None
    candidates: Mapping[str, Any] = field(default_factory=dict)
    master: str | None = None
    engine: str | None = None
    seconds: float = 0.0
    stats: Mapping[str, Any] = field(default_factory=dict)
    graph: Mapping[str, Any] = field(default_factory=dict)
    command: str | None = None
    undirected: bool = False

    def __bool__(self) -> bool:
        raise TypeError("Repair has no truth value; look at its status")

    @builtins.property  # (the field ``property`` shadows the builtin in the class body)
    def optimal(self) -> bool:
        """True when the repair is proved cheapest."""
        return self.status == "optimal"

    def arc_list(self) -> list[tuple[Hashable, Hashable]]:
        """The arcs added as ``(u, v)`` label pairs (an undirected repair: one pair per edge)."""
        return [(a["source"], a["target"]) for a in self.arcs or []]

    def apply(self, G: Any) -> Any:
        """``G`` with the repair (and ``leader`` attributes for new leaders), as a copy.

        A directed repair makes a networkx graph a DiGraph with the arcs. An
        undirected repair adds edges: an ``nx.Graph`` stays an ``nx.Graph``,
        a DiGraph gets both arcs of each edge. A Digraph becomes a Digraph
        (undirected when it was and the repair is)."""
        import networkx as nx

        from ..graph import Digraph

        if isinstance(G, Digraph):
            from .problem import with_arcs

            return with_arcs(G, [(G.index[u], G.index[v]) for u, v in self.arc_list()], undirected=self.undirected)
        if self.undirected and not G.is_directed():
            H = G.copy()
            H.add_edges_from(self.arc_list())
        else:
            H = nx.DiGraph(G)
            H.add_edges_from(self.arc_list())
            if self.undirected:
                H.add_edges_from((v, u) for u, v in self.arc_list())
        for label in self.leaders_added or ():
            H.nodes[label]["leader"] = True
        return H

    def __str__(self) -> str:
        """The words of ``robustcheck repair`` (:func:`format_repair`)."""
        return format_repair(self.to_dict()).rstrip("\n")

    def __repr__(self) -> str:
        cost = "" if self.cost is None else f", cost {number(self.cost)}"
        arcs = "" if self.arcs is None else f", {len(self.arcs)} arcs"
        return f"<Repair {self.property}: {self.status}{arcs}{cost}; {self.method}, {self.seconds:.3g} s>"

    def _repr_html_(self) -> str:
        from ..result import _html_table

        rows: list[tuple[str, Any]] = [("status", self.status.upper()), ("parameters", dict(self.params))]
        if self.arcs is not None:
            joint = " -- " if self.undirected else " -> "
            rows.append((f"{'edges' if self.undirected else 'arcs'} added",
                         [f"{a['source']}{joint}{a['target']}" for a in self.arcs] or "none"))
        if self.leaders_added:
            rows.append(("leaders added", self.leaders_added))
        if self.cost is not None:
            rows.append(("cost", number(self.cost)))
        rows.append(("cheapest cost", number(self.lower) if self.status == "optimal"
                     else f"between {number(self.lower)} and {number(self.upper)}"))
        rows.append(("lower bound proof", self.proof.get("lower bound", "")))
        if self.reason:
            rows.append(("reason", self.reason))
        if self.counterexample is not None:
            rows.append(("surviving counterexample", self.counterexample))
        rows.append(("method", self.method))
        return _html_table(f"robustcheck repair: {self.property}", rows)

    def to_dict(self) -> dict[str, Any]:
        """The JSON object of ``robustcheck repair --json`` (its declaration:
        :data:`robustcheck.resultfile.schema.REPAIR`)."""
        from ..resultfile.schema import REPAIR

        return REPAIR.write(self)
