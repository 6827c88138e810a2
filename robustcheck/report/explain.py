"""The certificate of a result, explained node by node, as plain data.

Nothing here draws or formats: :func:`explain` turns a result (the JSON
object of ``verify --json``) and its digraph into rows of labels and counts
that the templates lay out. Every count is recomputed from the graph and the
certificate is re-checked with :mod:`robustcheck.definitions`, so a report
never explains a certificate that is not one (for instance after the graph
file changed).

The explanations follow ``DEFINITIONS.md``: a set S is r-reachable when some
i in S has |V_i \\ S| >= r, so a counterexample is explained by listing, for
each node of the set, the in-neighbours outside it and comparing their number
with the threshold.
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from .. import definitions as defs
from ..errors import InvalidParameter
from ..graph import Digraph

__all__ = ["NodeRow", "SetExplanation", "Explanation", "explain", "resolve_labels",
           "describe_property"]


@dataclass(frozen=True)
class NodeRow:
    """One node of a certificate set and the counts that decide its role.

    ``neighbours`` are the in-neighbours that count (outside the set, or, for
    an order, among the leaders and earlier nodes), ``count`` their number and
    ``meets`` whether ``count >= threshold``. For TLF, ``leader_neighbours``
    and ``leader_count`` are compared with ``leader_threshold`` = F+1.
    """

    label: Hashable
    neighbours: tuple[Hashable, ...]
    count: int
    threshold: int
    meets: bool
    leader_neighbours: tuple[Hashable, ...] = ()
    leader_count: int | None = None
    leader_threshold: int | None = None
    note: str = ""


@dataclass(frozen=True)
class SetExplanation:
    """A named set (S1, S2, C, the order, the set S) with one row per node."""

    name: str
    members: tuple[Hashable, ...]
    rows: tuple[NodeRow, ...]
    neighbour_heading: str
    summary: str


@dataclass(frozen=True)
class Explanation:
    """What the certificate shows, the per-set tables and the concluding lines."""

    kind: str  # "counterexample", "order", "witness", "proof", "unknown"
    headline: str
    sets: tuple[SetExplanation, ...] = ()
    conclusion: tuple[str, ...] = ()
    roles: Mapping[str, tuple[Hashable, ...]] = field(default_factory=dict)


def describe_property(name: str, params: Mapping[str, Any]) -> str:
    """The property in words, e.g. ``(2,3)-robust`` or ``TLF robust with F = 2``."""
    return {
        "r-reachable": lambda: f"the set S is {params.get('r')}-reachable",
        "r-robust": lambda: f"{params.get('r')}-robust",
        "rs-robust": lambda: f"({params.get('r')},{params.get('s')})-robust",
        "strong": lambda: f"strongly {params.get('r')}-robust with respect to the leaders",
        "tlf": lambda: f"TLF robust with F = {params.get('F')} with respect to the leaders",
    }[name]()


def resolve_labels(D: Digraph, labels: Iterable[Any], what: str) -> list[Hashable]:
    """The digraph's labels for labels read back from JSON.

    JSON may turn an integer label into a string (object keys) or keep it, so
    a label matches either itself or the node whose label prints the same.
    """
    by_text = {str(label): label for label in D.labels}
    out = []
    for label in labels:
        if isinstance(label, Hashable) and label in D.index:
            out.append(label)
        elif str(label) in by_text:
            out.append(by_text[str(label)])
        else:
            raise InvalidParameter(f"{what} names node {label!r}, which is not in the graph")
    return out


def _set_text(labels: Iterable[Hashable]) -> str:
    return "{" + ", ".join(str(x) for x in labels) + "}"


def _outside_rows(D: Digraph, members: frozenset[int], threshold: int, set_name: str) -> tuple[NodeRow, ...]:
    rows = []
    for i in sorted(members):
        outside = sorted(D.in_neighbors[i] - members)
        rows.append(NodeRow(D.labels[i], tuple(D.labels[j] for j in outside), len(outside), threshold,
                            len(outside) >= threshold))
    return tuple(rows)


def _indices(D: Digraph, labels: Iterable[Any], what: str) -> frozenset[int]:
    return D.indices(resolve_labels(D, labels, what))


def explain(result: Mapping[str, Any], D: Digraph) -> Explanation:
    """Explain the certificate of ``result`` (a ``verify --json`` object) on ``D``.

    Raises
    ------
    InvalidParameter
        When the certificate names nodes that are not in ``D`` or does not
        check against the definitions (the graph is not the one the result
        was computed on).
    """
    name, params, verdict = result["property"], result.get("params") or {}, result["verdict"]
    certificate = result.get("certificate")
    leaders = _indices(D, params.get("leaders") or [], "the leader set") if "leaders" in params else frozenset()
    roles: dict[str, tuple[Hashable, ...]] = {}
    if leaders:
        roles["leaders"] = tuple(D.label_list(leaders))
    if verdict == "unknown":
        return Explanation("unknown", f"A limit stopped the engine before it decided whether the graph is "
                                      f"{describe_property(name, params)}; nothing is claimed either way.",
                           roles=roles)
    if name == "r-reachable":
        return _explain_reachable(D, params, verdict, certificate, roles)
    if verdict == "fails":
        if not isinstance(certificate, Mapping):
            raise InvalidParameter("the result says 'fails' but carries no counterexample")
        if name in ("r-robust", "rs-robust"):
            return _explain_pair(D, name, params, certificate, roles)
        return _explain_follower_set(D, name, params, leaders, certificate, roles)
    if isinstance(certificate, Mapping) and "order" in certificate:
        return _explain_order(D, name, params, leaders, certificate["order"], roles)
    engine = result.get("engine", "")
    how = ("an exhaustive search of every candidate found no counterexample" if engine in ("exhaustive", "naive")
           else f"the {engine} engine proved that no counterexample exists")
    return Explanation("proof", f"The graph is {describe_property(name, params)}: {how}.", roles=roles)


def _explain_pair(D: Digraph, name: str, params: Mapping[str, Any], certificate: Mapping[str, Any],
                  roles: dict) -> Explanation:
    r = int(params["r"])
    S1 = _indices(D, certificate["S1"], "S1")
    S2 = _indices(D, certificate["S2"], "S2")
    sets = []
    for set_name, S in (("S1", S1), ("S2", S2)):
        rows = _outside_rows(D, S, r, set_name)
        reaching = sum(row.meets for row in rows)
        if name == "r-robust":
            summary = (f"No node of {set_name} has r = {r} or more in-neighbours outside {set_name}, "
                       f"so {set_name} is not {r}-reachable.")
        else:
            summary = (f"{reaching} of the {len(S)} nodes of {set_name} have at least r = {r} in-neighbours outside "
                       f"{set_name}: they form X_{set_name}^{r}.")
        sets.append(SetExplanation(set_name, tuple(D.label_list(S)), rows, f"in-neighbours outside {set_name}",
                                   summary))
        roles[set_name] = tuple(D.label_list(S))
    if name == "r-robust":
        if not defs.is_robust_counterexample(D, r, S1, S2):
            raise InvalidParameter(f"the counterexample does not check: (S1, S2) is not a pair of nonempty disjoint "
                                   f"sets that are both not {r}-reachable in this graph")
        headline = (f"The graph is not {r}-robust: the agents S1 = {_set_text(roles['S1'])} and "
                    f"S2 = {_set_text(roles['S2'])} form a counterexample. The sets are nonempty and disjoint, and "
                    f"neither is {r}-reachable: each of their nodes has fewer than {r} in-neighbours outside its own set.")
        conclusion = (f"S1 = {_set_text(roles['S1'])} and S2 = {_set_text(roles['S2'])} are disjoint and nonempty.",
                      f"Every row above has fewer than r = {r} outside in-neighbours, so neither set is "
                      f"{r}-reachable: this pair is a counterexample to {r}-robustness.")
        return Explanation("counterexample", headline, tuple(sets), conclusion, roles)
    s = int(params["s"])
    if not defs.is_rs_counterexample(D, r, s, S1, S2):
        raise InvalidParameter(f"the counterexample does not check: none of (a), (b), (c) may hold for "
                               f"({r},{s})-robustness, but one does in this graph")
    x1 = sum(row.meets for row in sets[0].rows)
    x2 = sum(row.meets for row in sets[1].rows)
    headline = (f"The graph is not ({r},{s})-robust: the agents S1 = {_set_text(roles['S1'])} and "
                f"S2 = {_set_text(roles['S2'])} form a counterexample, for which none of the conditions (a), (b), (c) "
                "holds.")
    conclusion = (
        f"X_S^r is the set of nodes of S with at least r = {r} in-neighbours outside S (marked \"yes\" above).",
        f"(a) fails: |X_S1^{r}| = {x1} ≠ |S1| = {len(S1)}.",
        f"(b) fails: |X_S2^{r}| = {x2} ≠ |S2| = {len(S2)}.",
        f"(c) fails: |X_S1^{r}| + |X_S2^{r}| = {x1 + x2} < s = {s}.",
    )
    return Explanation("counterexample", headline, tuple(sets), conclusion, roles)


def _explain_follower_set(D: Digraph, name: str, params: Mapping[str, Any], leaders: frozenset[int],
                          certificate: Mapping[str, Any], roles: dict) -> Explanation:
    C = _indices(D, certificate["C"], "C")
    roles["C"] = tuple(D.label_list(C))
    if name == "strong":
        r = int(params["r"])
        if not defs.is_strong_counterexample(D, r, leaders, C):
            raise InvalidParameter(f"the counterexample does not check: C is not a nonempty set of non-leaders "
                                   f"that fails to be {r}-reachable in this graph")
        rows = _outside_rows(D, C, r, "C")
        sets = (SetExplanation("C", roles["C"], rows, "in-neighbours outside C",
                               f"No node of C has r = {r} or more in-neighbours outside C."),)
        headline = (f"The graph is not strongly {r}-robust with respect to the leaders: the non-leaders "
                    f"C = {_set_text(roles['C'])} form a counterexample. C is not {r}-reachable: each of its nodes "
                    f"has fewer than {r} in-neighbours outside C.")
        conclusion = (f"C = {_set_text(roles['C'])} contains no leader and is nonempty.",
                      f"Every node of C has fewer than r = {r} in-neighbours outside C, so C is not "
                      f"{r}-reachable: a counterexample to strong {r}-robustness.")
        return Explanation("counterexample", headline, sets, conclusion, roles)
    F = int(params["F"])
    if not defs.is_tlf_counterexample(D, F, leaders, C):
        raise InvalidParameter("the counterexample does not check: C is not a nonempty set of non-leaders that "
                               f"violates both conditions of TLF robustness with F = {F} in this graph")
    rows = []
    for row in _outside_rows(D, C, 2 * F + 1, "C"):
        i = D.index[row.label]
        fed = sorted(D.in_neighbors[i] & leaders)
        rows.append(NodeRow(row.label, row.neighbours, row.count, row.threshold, row.meets,
                            tuple(D.labels[j] for j in fed), len(fed), F + 1))
    sets = (SetExplanation("C", roles["C"], tuple(rows), "in-neighbours outside C",
                           f"No node of C has F+1 = {F + 1} leader in-neighbours, and none has 2F+1 = {2 * F + 1} "
                           "in-neighbours outside C."),)
    headline = (f"The graph is not TLF robust with F = {F}: the non-leaders C = {_set_text(roles['C'])} form a "
                f"counterexample. No node of C hears from F+1 = {F + 1} leaders, and C is not "
                f"{2 * F + 1}-reachable.")
    conclusion = (f"C = {_set_text(roles['C'])} contains no leader and is nonempty.",
                  f"First condition fails: every node of C has fewer than F+1 = {F + 1} leader in-neighbours.",
                  f"Second condition fails: every node of C has fewer than 2F+1 = {2 * F + 1} in-neighbours "
                  "outside C, so C is not (2F+1)-reachable.")
    return Explanation("counterexample", headline, sets, conclusion, roles)


def _explain_order(D: Digraph, name: str, params: Mapping[str, Any], leaders: frozenset[int],
                   order_labels: Sequence[Any], roles: dict) -> Explanation:
    order = [D.index[label] for label in resolve_labels(D, order_labels, "the order certificate")]
    placed = set(leaders)
    rows = []
    if name == "strong":
        r = int(params["r"])
        if not defs.is_strong_order(D, r, leaders, order):
            raise InvalidParameter(f"the order certificate does not check for strong {r}-robustness in this graph")
        for i in order:
            support = sorted(D.in_neighbors[i] & placed)
            rows.append(NodeRow(D.labels[i], tuple(D.labels[j] for j in support), len(support), r,
                                len(support) >= r))
            placed.add(i)
        summary = f"Each node has at least r = {r} in-neighbours among the leaders and the nodes before it."
        headline = f"The graph is strongly {r}-robust with respect to the leaders, certified by an order of the non-leaders."
        conclusion = ("Take any nonempty set C of non-leaders, and its first node in this order.",
                      f"All of that node's supporting in-neighbours are leaders or earlier nodes, so they lie outside "
                      f"C: at least {r} of them, so C is {r}-reachable.")
    else:
        F = int(params["F"])
        if not defs.is_tlf_order(D, F, leaders, order):
            raise InvalidParameter(f"the order certificate does not check for TLF robustness with F = {F} in this graph")
        for i in order:
            support = sorted(D.in_neighbors[i] & placed)
            fed = sorted(D.in_neighbors[i] & leaders)
            meets = len(support) >= 2 * F + 1 or len(fed) >= F + 1
            rows.append(NodeRow(D.labels[i], tuple(D.labels[j] for j in support), len(support), 2 * F + 1, meets,
                                tuple(D.labels[j] for j in fed), len(fed), F + 1))
            placed.add(i)
        summary = (f"Each node has at least F+1 = {F + 1} leader in-neighbours, or at least 2F+1 = {2 * F + 1} "
                   "in-neighbours among the leaders and the nodes before it.")
        headline = f"The graph is TLF robust with F = {F} with respect to the leaders, certified by an order of the non-leaders."
        conclusion = ("Take any nonempty set C of non-leaders, and its first node in this order.",
                      f"Either it hears from F+1 = {F + 1} leaders, or its 2F+1 = {2 * F + 1} supporting in-neighbours "
                      "all lie outside C: C meets one of the two conditions.")
    roles["order"] = tuple(D.labels[i] for i in order)
    sets = (SetExplanation("order", roles["order"], tuple(rows),
                           "supporting in-neighbours (leaders and earlier nodes)", summary),)
    return Explanation("order", headline, sets, conclusion, roles)


def _explain_reachable(D: Digraph, params: Mapping[str, Any], verdict: str, certificate: Any,
                       roles: dict) -> Explanation:
    r = int(params["r"])
    S = _indices(D, params.get("set") or [], "the set S")
    roles["S"] = tuple(D.label_list(S))
    rows = _outside_rows(D, S, r, "S")
    if verdict == "fails":
        if defs.is_r_reachable(D, S, r):
            raise InvalidParameter(f"the result says the set is not {r}-reachable, but it is in this graph")
        headline = f"The set S is not {r}-reachable: no node of S has {r} or more in-neighbours outside S."
        summary = f"Every node of S has fewer than r = {r} in-neighbours outside S."
    else:
        node = resolve_labels(D, [certificate], "the witness")[0] if certificate is not None else None
        if node is None or D.index[node] not in S or defs.outside_in_degree(D, D.index[node], S) < r:
            raise InvalidParameter(f"the witness does not check: it is not a node of S with {r} in-neighbours outside S")
        headline = f"The set S is {r}-reachable: node {node} has at least {r} in-neighbours outside S."
        summary = f"Node {node} reaches the threshold r = {r}."
    sets = (SetExplanation("S", roles["S"], rows, "in-neighbours outside S", summary),)
    return Explanation("counterexample" if verdict == "fails" else "witness", headline, sets, (), roles)
