"""The certificate of a result, explained node by node, as plain data.

Nothing here draws or formats: :func:`explain` turns a result (the JSON
object of ``verify --json``) and its digraph into rows of labels and counts
that the templates lay out. Every count is recomputed from the graph and the
certificate is re-checked with :mod:`robustcheck.definitions`, so a report
never explains a certificate that is not one (for instance after the graph
file changed).

The explanations follow docs/definitions.md: a set S is r-reachable when
some i in S has |V_i \\ S| >= r, so a counterexample is explained by listing,
for each node of the set, the in-neighbours outside it and comparing their
number with the threshold. Which explanation applies is decided once, by the
property's type (:data:`EXPLAINERS`); the certificate is re-checked by the
same type's checks.
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from ..errors import InvalidParameter
from ..graph import Digraph
from ..properties import (
    LeaderProperty,
    PairProperty,
    Property,
    RReachable,
    RRobust,
    RSRobust,
    StrongRobust,
    TLFRobust,
    from_params,
)
from ..result import set_text

__all__ = ["NodeRow", "SetExplanation", "Explanation", "explain", "describe", "resolve_labels"]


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
    summary: str


@dataclass(frozen=True)
class Explanation:
    """What the certificate shows, the per-set tables and the concluding lines."""

    kind: str  # "counterexample", "order", "witness", "proof", "unknown"
    headline: str
    sets: tuple[SetExplanation, ...] = ()
    conclusion: tuple[str, ...] = ()
    roles: Mapping[str, tuple[Hashable, ...]] = field(default_factory=dict)


def resolve_labels(D: Digraph, labels: Iterable[Any], what: str) -> list[Hashable]:
    """The digraph's labels for labels read back from JSON (see :meth:`Digraph.resolve`), in their order."""
    return [D.labels[i] for i in D.resolve_each(labels, what, by_text=True)]



def _outside_rows(D: Digraph, members: frozenset[int], threshold: int, set_name: str) -> tuple[NodeRow, ...]:
    rows = []
    for i in sorted(members):
        outside = sorted(D.in_neighbors[i] - members)
        rows.append(NodeRow(D.labels[i], tuple(D.labels[j] for j in outside), len(outside), threshold,
                            len(outside) >= threshold))
    return tuple(rows)


def _indices(D: Digraph, labels: Iterable[Any], what: str) -> frozenset[int]:
    return D.resolve(labels, what, by_text=True)


def explain(result: Mapping[str, Any], D: Digraph) -> Explanation:
    """Explain the certificate of ``result`` (a ``verify --json`` object) on ``D``.

    Raises
    ------
    InvalidParameter
        When the parameters or the certificate name nodes that are not in
        ``D``, or the certificate does not check against the definitions (the
        graph is not the one the result was computed on).
    """
    params, verdict = result.get("params") or {}, result["verdict"]
    prop = from_params(D, result["property"], _by_text(D, params), witness_level=True)
    certificate = result.get("certificate")
    roles: dict[str, tuple[Hashable, ...]] = {}
    if isinstance(prop, LeaderProperty) and prop.leaders:
        roles["leaders"] = tuple(D.label_list(prop.leaders))
    if verdict == "unknown":
        return Explanation("unknown", f"A limit stopped the engine before it decided whether the graph is "
                                      f"{_described(prop)}; nothing is claimed either way.", roles=roles)
    if isinstance(prop, RReachable):
        return _explain_reachable(D, prop, verdict, certificate, roles)
    if verdict == "fails":
        if not isinstance(certificate, Mapping):
            raise InvalidParameter("the result says 'fails' but carries no counterexample")
        return EXPLAINERS[type(prop)](D, prop, certificate, roles)
    if isinstance(prop, LeaderProperty) and isinstance(certificate, Mapping) and "order" in certificate:
        return _explain_order(D, prop, certificate["order"], roles)
    engine = result.get("engine", "")
    how = ("an exhaustive search of every candidate found no counterexample" if engine in ("exhaustive", "naive")
           else f"the {engine} engine proved that no counterexample exists")
    return Explanation("proof", f"The graph is {_described(prop)}: {how}.", roles=roles)


def _by_text(D: Digraph, params: Mapping[str, Any]) -> dict[str, Any]:
    """Parameters read back from JSON, with their sets matched to D's labels leniently."""
    out = dict(params)
    for key in ("leaders", "set"):
        if isinstance(out.get(key), list):
            out[key] = resolve_labels(D, out[key], "the leader set" if key == "leaders" else "the set S")
    return out


def _described(prop: Property) -> str:
    """The property in the report's words (``with respect to`` spelled out)."""
    return prop.describe().replace("w.r.t.", "with respect to")


def describe(D: Digraph, name: str, params: Mapping[str, Any]) -> str:
    """The property of a saved result in the report's words, e.g. ``(2,3)-robust``."""
    return _described(from_params(D, name, _by_text(D, params), witness_level=True))


def _explain_pair(D: Digraph, prop: PairProperty, certificate: Mapping[str, Any], roles: dict) -> Explanation:
    assert isinstance(prop, (RRobust, RSRobust))
    r = prop.r
    S1 = _indices(D, certificate["S1"], "S1")
    S2 = _indices(D, certificate["S2"], "S2")
    sets = []
    for set_name, S in (("S1", S1), ("S2", S2)):
        rows = _outside_rows(D, S, r, set_name)
        reaching = sum(row.meets for row in rows)
        if isinstance(prop, RRobust):
            summary = (f"No node of {set_name} has r = {r} or more in-neighbours outside {set_name}, "
                       f"so {set_name} is not {r}-reachable.")
        else:
            summary = (f"{reaching} of the {len(S)} nodes of {set_name} have at least r = {r} in-neighbours outside "
                       f"{set_name}: they form X_{set_name}^{r}.")
        sets.append(SetExplanation(set_name, tuple(D.label_list(S)), rows, summary))
        roles[set_name] = tuple(D.label_list(S))
    checked = prop.is_counterexample(D, {"S1": S1, "S2": S2})
    if isinstance(prop, RRobust):
        if not checked:
            raise InvalidParameter(f"the counterexample does not check: (S1, S2) is not a pair of nonempty disjoint "
                                   f"sets that are both not {r}-reachable in this graph")
        headline = (f"The graph is not {r}-robust: the agents S1 = {set_text(roles['S1'])} and "
                    f"S2 = {set_text(roles['S2'])} form a counterexample. The sets are nonempty and disjoint, and "
                    f"neither is {r}-reachable: each of their nodes has fewer than {r} in-neighbours outside its own set.")
        conclusion: tuple[str, ...] = (f"S1 = {set_text(roles['S1'])} and S2 = {set_text(roles['S2'])} are disjoint and nonempty.",
                      f"Every row above has fewer than r = {r} outside in-neighbours, so neither set is "
                      f"{r}-reachable: this pair is a counterexample to {r}-robustness.")
        return Explanation("counterexample", headline, tuple(sets), conclusion, roles)
    s = prop.s
    if not checked:
        raise InvalidParameter(f"the counterexample does not check: none of (a), (b), (c) may hold for "
                               f"({r},{s})-robustness, but one does in this graph")
    x1 = sum(row.meets for row in sets[0].rows)
    x2 = sum(row.meets for row in sets[1].rows)
    headline = (f"The graph is not ({r},{s})-robust: the agents S1 = {set_text(roles['S1'])} and "
                f"S2 = {set_text(roles['S2'])} form a counterexample, for which none of the conditions (a), (b), (c) "
                "holds.")
    conclusion = (
        f"X_S^r is the set of nodes of S with at least r = {r} in-neighbours outside S (marked \"yes\" above).",
        f"(a) fails: |X_S1^{r}| = {x1} ≠ |S1| = {len(S1)}.",
        f"(b) fails: |X_S2^{r}| = {x2} ≠ |S2| = {len(S2)}.",
        f"(c) fails: |X_S1^{r}| + |X_S2^{r}| = {x1 + x2} < s = {s}.",
    )
    return Explanation("counterexample", headline, tuple(sets), conclusion, roles)


def _explain_strong_set(D: Digraph, prop: StrongRobust, certificate: Mapping[str, Any], roles: dict) -> Explanation:
    C = _indices(D, certificate["C"], "C")
    roles["C"] = tuple(D.label_list(C))
    r = prop.r
    if not prop.is_counterexample(D, {"C": C}):
        raise InvalidParameter(f"the counterexample does not check: C is not a nonempty set of non-leaders "
                               f"that fails to be {r}-reachable in this graph")
    rows = _outside_rows(D, C, r, "C")
    sets = (SetExplanation("C", roles["C"], rows,
                           f"No node of C has r = {r} or more in-neighbours outside C."),)
    headline = (f"The graph is not strongly {r}-robust with respect to the leaders: the non-leaders "
                f"C = {set_text(roles['C'])} form a counterexample. C is not {r}-reachable: each of its nodes "
                f"has fewer than {r} in-neighbours outside C.")
    conclusion = (f"C = {set_text(roles['C'])} contains no leader and is nonempty.",
                  f"Every node of C has fewer than r = {r} in-neighbours outside C, so C is not "
                  f"{r}-reachable: a counterexample to strong {r}-robustness.")
    return Explanation("counterexample", headline, sets, conclusion, roles)


def _explain_tlf_set(D: Digraph, prop: TLFRobust, certificate: Mapping[str, Any], roles: dict) -> Explanation:
    C = _indices(D, certificate["C"], "C")
    roles["C"] = tuple(D.label_list(C))
    F = prop.F
    if not prop.is_counterexample(D, {"C": C}):
        raise InvalidParameter("the counterexample does not check: C is not a nonempty set of non-leaders that "
                               f"violates both conditions of TLF robustness with F = {F} in this graph")
    rows = []
    for row in _outside_rows(D, C, 2 * F + 1, "C"):
        i = D.index[row.label]
        fed = sorted(D.in_neighbors[i] & prop.leaders)
        rows.append(NodeRow(row.label, row.neighbours, row.count, row.threshold, row.meets,
                            tuple(D.labels[j] for j in fed), len(fed), F + 1))
    sets = (SetExplanation("C", roles["C"], tuple(rows),
                           f"No node of C has F+1 = {F + 1} leader in-neighbours, and none has 2F+1 = {2 * F + 1} "
                           "in-neighbours outside C."),)
    headline = (f"The graph is not TLF robust with F = {F}: the non-leaders C = {set_text(roles['C'])} form a "
                f"counterexample. No node of C hears from F+1 = {F + 1} leaders, and C is not "
                f"{2 * F + 1}-reachable.")
    conclusion = (f"C = {set_text(roles['C'])} contains no leader and is nonempty.",
                  f"First condition fails: every node of C has fewer than F+1 = {F + 1} leader in-neighbours.",
                  f"Second condition fails: every node of C has fewer than 2F+1 = {2 * F + 1} in-neighbours "
                  "outside C, so C is not (2F+1)-reachable.")
    return Explanation("counterexample", headline, sets, conclusion, roles)


#: Property type -> the explanation of its counterexample.
EXPLAINERS: dict[type[Property], Any] = {RRobust: _explain_pair, RSRobust: _explain_pair,
                                         StrongRobust: _explain_strong_set, TLFRobust: _explain_tlf_set}


def _explain_order(D: Digraph, prop: LeaderProperty, order_labels: Sequence[Any], roles: dict) -> Explanation:
    order = D.resolve_each(order_labels, "the order certificate", by_text=True)
    if not prop.is_proof(D, {"order": order}):
        what = (f"strong {prop.threshold}-robustness" if isinstance(prop, StrongRobust)
                else f"TLF robustness with F = {getattr(prop, 'F', '?')}")
        raise InvalidParameter(f"the order certificate does not check for {what} in this graph")
    placed = set(prop.leaders)
    rows = []
    if isinstance(prop, StrongRobust):
        r = prop.r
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
        assert isinstance(prop, TLFRobust)
        F = prop.F
        for i in order:
            support = sorted(D.in_neighbors[i] & placed)
            fed = sorted(D.in_neighbors[i] & prop.leaders)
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
    sets = (SetExplanation("order", roles["order"], tuple(rows), summary),)
    return Explanation("order", headline, sets, conclusion, roles)




def _explain_reachable(D: Digraph, prop: RReachable, verdict: str, certificate: Any, roles: dict) -> Explanation:
    r, S = prop.r, prop.S
    roles["S"] = tuple(D.label_list(S))
    rows = _outside_rows(D, S, r, "S")
    if verdict == "fails":
        if not prop.is_counterexample(D, {"S": S}):
            raise InvalidParameter(f"the result says the set is not {r}-reachable, but it is in this graph")
        headline = f"The set S is not {r}-reachable: no node of S has {r} or more in-neighbours outside S."
        summary = f"Every node of S has fewer than r = {r} in-neighbours outside S."
    else:
        node = resolve_labels(D, [certificate], "the witness")[0] if certificate is not None else None
        if node is None or not prop.is_proof(D, {"node": D.index[node]}):
            raise InvalidParameter(f"the witness does not check: it is not a node of S with {r} in-neighbours outside S")
        headline = f"The set S is {r}-reachable: node {node} has at least {r} in-neighbours outside S."
        summary = f"Node {node} reaches the threshold r = {r}."
    sets = (SetExplanation("S", roles["S"], rows, summary),)
    return Explanation("counterexample" if verdict == "fails" else "witness", headline, sets, (), roles)
