"""The front door of repair: validate, decide the original graph, search, re-verify, report by label."""

from __future__ import annotations

import time
from collections.abc import Hashable, Iterable, Mapping
from dataclasses import replace
from typing import Any, cast

from ..api import check, decide, labelled
from ..engines.base import Deadline, check_time_limit
from ..errors import InternalError, InvalidParameter
from ..graph import Digraph, as_digraph
from ..properties import PROPERTIES, LeaderProperty, Property, make_property
from ..result import Result, Verdict
from .activation import exact_cegar, exact_order, greedy, greedy_arcs
from .candidates import resolve_candidates
from .outcome import Outcome
from .pairs import repair_pairs
from .problem import Problem, cost_value, scale_costs, with_arcs
from .result import Repair, number

__all__ = ["repair", "METHODS", "EXACT_MAX_FOLLOWERS", "MASTERS"]

#: ``method``: auto (exact when small, else greedy for strong/tlf), exact (the counterexample-guided
#: search), order (the order MILP, strong/tlf only), greedy (strong/tlf only: an upper bound).
METHODS = ("auto", "exact", "order", "greedy")

#: ``master``: the backend of the counterexample-guided search.
MASTERS = ("auto", "sat", "highs", "cbc")

#: With ``method="auto"``, strong/tlf repairs are exact up to this many followers, greedy above.
EXACT_MAX_FOLLOWERS = 40

#: Pair properties: the exact engine of the final re-verification, by size.
FINAL_EXHAUSTIVE_MAX = 20

#: The proof's list of cuts is written out only up to this many labels in all.
CUTS_SHOWN_MAX = 10_000


class _Strategy:
    """How one family of properties is repaired (:attr:`~robustcheck.properties.Property.repaired_by`)."""

    #: The methods that apply.
    methods: tuple[str, ...] = METHODS
    #: Whether an undirected graph may be repaired with edges.
    edges: bool = False
    #: Whether new leaders (``leader_cost``) may be part of the repair.
    new_leaders: bool = False
    #: Whether the search lists every candidate arc (so a huge candidate set is refused up front).
    lists_candidates: bool = False

    def decide_engine(self, D: Digraph, final: bool = False) -> str:
        """The exact engine of the decisions before and after (``final``) the repair."""
        raise NotImplementedError

    def impossible(self, D: Digraph, prop: Any, mix: bool) -> tuple[str, dict[str, frozenset[int]]] | None:
        """A target that no digraph on these nodes (and leaders) meets: the reason and the counterexample."""
        return None

    def search(self, problem: Problem, prop: Any, deadline: Deadline, method: str, master: str,
               lc: dict[int, float] | None, first: Mapping[str, frozenset[int]]) -> Outcome:
        """The repair itself, from the original graph's counterexample ``first``."""
        raise NotImplementedError


class _Pairs(_Strategy):
    """Pair properties: the counterexample-guided search with a SAT oracle (:mod:`.pairs`)."""

    methods = ("auto", "exact")
    edges = True
    lists_candidates = True

    def decide_engine(self, D: Digraph, final: bool = False) -> str:
        # sat is the oracle; the final check is exhaustive up to FINAL_EXHAUSTIVE_MAX nodes.
        return "exhaustive" if final and D.n <= FINAL_EXHAUSTIVE_MAX else "sat"

    def impossible(self, D: Digraph, prop: Any, mix: bool) -> tuple[str, dict[str, frozenset[int]]] | None:
        n, r = D.n, prop.r
        if n >= 2 and r > (n + 1) // 2:
            half = frozenset(range(n // 2))
            return (f"r = {r} > ceil(n/2) = {(n + 1) // 2}: in every digraph on {n} nodes the bisection "
                    f"(S1, S2) with |S1| = {n // 2} is a counterexample (each member has at most "
                    f"{(n + 1) // 2} < r in-neighbours outside its own set)",
                    {"S1": half, "S2": frozenset(range(n)) - half})
        return None

    def search(self, problem: Problem, prop: Any, deadline: Deadline, method: str, master: str,
               lc: dict[int, float] | None, first: Mapping[str, frozenset[int]]) -> Outcome:
        return repair_pairs(problem, prop, (first["S1"], first["S2"]), deadline, master_name=master)


class _Leaders(_Strategy):
    """Leader properties: exact (CEGAR or the order MILP) or greedy activation (:mod:`.activation`)."""

    new_leaders = True

    def decide_engine(self, D: Digraph, final: bool = False) -> str:
        return "peel"

    def impossible(self, D: Digraph, prop: Any, mix: bool) -> tuple[str, dict[str, frozenset[int]]] | None:
        followers = frozenset(range(D.n)) - prop.leaders
        need = prop.threshold if prop.fed_at is None else prop.fed_at
        if mix or not followers or len(prop.leaders) >= need:
            return None
        return prop.too_few_leaders() + " (docs/definitions.md, Edge cases)", {"C": followers}

    def search(self, problem: Problem, prop: Any, deadline: Deadline, method: str, master: str,
               lc: dict[int, float] | None, first: Mapping[str, frozenset[int]]) -> Outcome:
        return _repair_activation(problem, prop, deadline, method, master, lc, first["C"])


#: Each :attr:`~robustcheck.properties.Property.repaired_by` and how it is repaired.
STRATEGIES: dict[str, _Strategy] = {"pairs": _Pairs(), "leaders": _Leaders()}


def _strategy(prop: Property | type[Property]) -> _Strategy | None:
    return STRATEGIES.get(prop.repaired_by or "")


def _names(test: Any) -> str:
    """The repairable properties whose strategy passes ``test``, for a message: ``strong and tlf``."""
    names = [name for name, kind in PROPERTIES.items() if (st := _strategy(kind)) is not None and test(st)]
    return ", ".join(names[:-1]) + (" and " if len(names) > 1 else "") + names[-1] if names else "none"


def _leader_costs(D: Digraph, prop: Property, leader_cost: Any, leader_candidates: Any) -> dict[int, float] | None:
    if leader_cost is None:
        if leader_candidates is not None:
            raise InvalidParameter("leader_candidates needs leader_cost")
        return None
    strategy = _strategy(prop)
    if strategy is None or not strategy.new_leaders:
        raise InvalidParameter(f"new leaders (leader_cost) apply to {_names(lambda st: st.new_leaders)}, not {prop.name}")
    allowed = (frozenset(range(D.n)) if leader_candidates is None
               else D.resolve(leader_candidates, "--leader-candidates"))
    try:
        if isinstance(leader_cost, Mapping):
            costs = {i: cost_value(c) for i, c in zip(D.resolve_each(leader_cost, "leader_cost"),
                                                      leader_cost.values())}
        else:
            costs = {i: cost_value(leader_cost) for i in range(D.n)}
    except InvalidParameter as error:
        raise InvalidParameter(f"leader_cost: {error}") from None
    leaders = cast(LeaderProperty, prop).leaders  # a strategy with new_leaders repairs a leader property
    return {i: c for i, c in costs.items() if i in allowed and i not in leaders}


def _symmetric(D: Digraph) -> bool:
    """Every arc j -> i of D has its reverse i -> j."""
    return not D.directed or all(i in D.in_neighbors[j] for i in range(D.n) for j in D.in_neighbors[i])


def _result_dict(result: Result) -> dict[str, Any]:
    """``result.to_dict()`` (the ``verify --json`` object) without deep-copying the certificate, which on
    a large graph holds hundreds of thousands of labels (dataclasses.asdict would copy it)."""
    out = {"property": result.property, "params": dict(result.params), "verdict": result.verdict.value,
           "certificate": result.certificate, "engine": result.engine, "seconds": round(result.seconds, 6),
           "graph": dict(result.graph), "stats": dict(result.stats)}
    if result.command is not None:
        out["command"] = result.command
    return out


def _label_sets(D: Digraph, witness: Mapping[str, Any]) -> dict[str, list[Hashable]]:
    return {key: D.label_list(value) for key, value in witness.items()}


def _cuts_by_label(D: Digraph, cuts: list[Mapping[str, Any]]) -> tuple[list[dict[str, list[Hashable]]] | None, int]:
    total = sum(len(v) for cut in cuts for v in cut.values())
    if total > CUTS_SHOWN_MAX:
        return None, len(cuts)
    return [_label_sets(D, cut) for cut in cuts], len(cuts)


def repair(
    G: Any,
    property: str,
    *,
    r: int | None = None,
    s: int | None = None,
    F: int | None = None,
    leaders: Iterable[Hashable] | None = None,
    candidates: Any = None,
    time_limit: float | None = None,
    method: str = "auto",
    master: str = "auto",
    leader_cost: float | Mapping[Hashable, float] | None = None,
    leader_candidates: Iterable[Hashable] | None = None,
    undirected: bool | None = None,
) -> Repair:
    """The fewest (or cheapest) arcs whose addition gives ``G`` a property, with proofs.

    Parameters
    ----------
    G
        A :class:`~robustcheck.graph.Digraph` or a networkx graph.
    property
        ``r-robust`` (give ``r``), ``rs-robust`` (``r``, ``s``), ``strong``
        (``r``, ``leaders``) or ``tlf`` (``F``, ``leaders``).
    candidates
        The arcs that may be added, by label: None (every arc not in G, cost
        1), an iterable of ``(u, v)`` or ``(u, v, cost)``, a mapping
        ``{(u, v): cost}``, or what :func:`~robustcheck.repair.read_candidates`
        read from a file. The goal is the least total cost.
    time_limit
        Seconds; at the limit the best repair found so far is returned with a
        proved lower bound and status ``unknown``.
    method
        ``auto``: exact for r-robust and rs-robust, and for strong/tlf up to
        :data:`EXACT_MAX_FOLLOWERS` followers, the greedy above; ``exact``;
        ``order`` (strong/tlf: the order MILP); ``greedy`` (strong/tlf: an
        upper bound with a packing lower bound).
    master
        Backend of the exact search: ``auto`` (SAT for integer costs, HiGHS
        otherwise), ``sat``, ``highs``, ``cbc``.
    leader_cost, leader_candidates
        Strong/tlf only: also allow new leaders (from ``leader_candidates``,
        default every follower) at this cost each (or a mapping label ->
        cost): the cheapest mix of new leaders and new arcs, by the order MILP.

    Returns
    -------
    Repair
        ``optimal`` only with the solver's proof of the lower bound;
        ``upper-bound`` for a greedy repair; ``unknown`` at a limit;
        ``impossible`` with the reason and the surviving counterexample. The
        repaired graph is re-verified by an exact engine, and its certificate
        re-checked by :mod:`robustcheck.definitions`; a counterexample there
        is an :class:`~robustcheck.errors.InternalError`.

    Raises
    ------
    InvalidParameter
        Bad parameters, labels, candidates, costs or options.

    Examples
    --------
    >>> import networkx as nx
    >>> fix = repair(nx.cycle_graph(4, nx.DiGraph), "r-robust", r=2)
    >>> fix.status, fix.cost
    ('optimal', 4.0)
    """
    started = time.monotonic()
    D = as_digraph(G)
    if property not in PROPERTIES or _strategy(PROPERTIES[property]) is None:
        raise InvalidParameter(f"repair supports {_names(lambda st: True)}, not {property!r}")
    if method not in METHODS:
        raise InvalidParameter(f"unknown method {method!r}; choose one of {', '.join(METHODS)}")
    if master not in MASTERS:
        raise InvalidParameter(f"unknown master {master!r}; choose one of {', '.join(MASTERS)}")
    time_limit = check_time_limit(time_limit, positive=True)
    prop = make_property(D, property, r=r, s=s, F=F, leaders=leaders)
    strategy = _strategy(prop)
    assert strategy is not None
    if method not in strategy.methods:
        raise InvalidParameter(f"{property} repairs are exact (counterexample-guided search); method {method!r} "
                               f"applies to {_names(lambda st: method in st.methods)}")
    lc = _leader_costs(D, prop, leader_cost, leader_candidates)
    if lc is not None and method == "greedy":
        raise InvalidParameter("new leaders (leader_cost) need an exact method, not greedy")
    if undirected is None:
        undirected = not D.directed and strategy.edges
    if undirected and not strategy.edges:
        raise InvalidParameter(f"an undirected repair (adding edges) supports {_names(lambda st: st.edges)}; "
                               f"{property} repairs add arcs (undirected=False)")
    if undirected and not _symmetric(D):
        raise InvalidParameter("an undirected repair needs an undirected graph (every arc u -> v with its v -> u)")
    arcs, costs = resolve_candidates(D, candidates, undirected=undirected)
    problem = Problem(D, arcs, costs, undirected=undirected)
    if lc:  # the order MILP scales arc and leader costs together: refuse a mix that cannot be, before any work
        scale_costs([problem.arc_cost(a) for a in problem.arcs] + list(lc.values()) + [1.0])
    deadline = Deadline(time_limit)
    kind = "edge" if undirected else "arc"
    listed = None if arcs is None else (len([a for a in problem.arcs if a[0] < a[1]]) if undirected else len(arcs))
    candidate_info: dict[str, Any] = {
        "given": f"every {kind} not in the graph" if arcs is None else f"{listed} {kind}s not in the graph",
        "weighted": not problem.uniform,
    }
    if listed is not None:
        candidate_info["count"] = listed
    if lc is not None:
        candidate_info["leader costs"] = {str(D.labels[i]): number(c) for i, c in sorted(lc.items())}
    path = getattr(candidates, "path", None)
    if path:
        candidate_info["file"] = path
    stats: dict[str, Any] = {}
    if strategy.lists_candidates:
        problem.check_listable()  # the pair repair lists every candidate arc: refuse too many before any work

    answer = check(D, prop, Deadline(deadline.remaining()), engine=strategy.decide_engine(D))
    before = labelled(D, prop, answer)
    stats["before seconds"] = round(before.seconds, 3)

    def finish(outcome: Outcome, after: Result | None, final_prop: Property) -> Repair:
        added_leaders = None
        if outcome.leaders_added is not None:
            added_leaders = D.label_list(outcome.leaders_added)
        arc_rows: list[Mapping[str, Any]] | None = None
        cost = None
        if outcome.arcs is not None:
            shown = sorted({(min(a), max(a)) for a in outcome.arcs}) if undirected else outcome.arcs
            arc_rows = [{"source": D.labels[j], "target": D.labels[i], "cost": number(problem.edge_cost((j, i)))}
                        for j, i in shown]
            cost = problem.total(outcome.arcs) + sum((lc or {}).get(i, 0.0) for i in outcome.leaders_added or ())
        upper = cost if after is not None and after.holds else None
        cuts, count = _cuts_by_label(D, outcome.cuts)
        proof: dict[str, Any] = {"lower bound": outcome.proof, "kind": outcome.proof_kind, "cut count": count,
                                 "cuts": cuts}
        if cuts is None and count:
            proof["note"] = f"{count} cuts, too large to list (over {CUTS_SHOWN_MAX} labels)"
        if upper is not None:
            proof["upper bound"] = (f"the repaired graph is {final_prop.describe(D)}: decided by engine "
                                    f"{after.engine}, certificate re-checked by robustcheck.definitions")  # type: ignore[union-attr]
        status = outcome.status
        lower = outcome.lower
        if upper is not None and lower > upper + 1e-9:
            raise InternalError(f"repair proved a lower bound {lower:g} above a verified repair of cost {upper:g}")
        counterexample = None
        if outcome.counterexample is not None:
            counterexample = _label_sets(D, outcome.counterexample)
        stats.update(outcome.stats)
        return Repair(property=prop.name, params=prop.params(D), description=prop.describe(D), status=status,
                      arcs=arc_rows,
                      leaders_added=added_leaders, cost=cost, lower=lower, upper=upper, proof=proof,
                      method=outcome.method, exact=not outcome.method.startswith("greedy"),
                      before=_result_dict(before), after=None if after is None else _result_dict(after),
                      counterexample=counterexample, reason=outcome.reason, candidates=candidate_info,
                      master=outcome.master, engine=outcome.engine, seconds=time.monotonic() - started,
                      stats=stats, graph=D.summary(), undirected=bool(undirected))

    if before.holds:
        return finish(Outcome("optimal", [], 0.0, "D already has the property: no arc is needed",
                              "already holds", "none needed"), before, prop)
    if not before.fails:
        return finish(Outcome("unknown", None, 0.0, "a limit stopped the decision of the original graph",
                              "none", "none"), None, prop)
    impossible = strategy.impossible(D, prop, lc is not None)
    if impossible is not None:
        reason, witness = impossible
        everything = with_arcs(D, problem.arcs) if not problem.all_candidates else None
        if everything is not None and not prop.is_counterexample(everything, witness):
            raise InternalError("the impossibility counterexample does not check against the definitions")
        if not prop.is_counterexample(D, witness):
            raise InternalError("the impossibility counterexample does not check against the definitions")
        return finish(Outcome("impossible", None, 0.0, "no repair exists", "impossible", "none", reason=reason,
                              counterexample=witness), None, prop)
    if not problem.all_candidates and lc is None:
        everything = with_arcs(D, problem.arcs)
        whole = check(everything, prop, Deadline(deadline.remaining()), engine=strategy.decide_engine(D))
        if whole.fails:
            witness = dict(whole.witness or {})
            if not prop.is_counterexample(D, witness):
                raise InternalError("a counterexample of D + all candidates is not one of D (monotonicity)")
            return finish(Outcome("impossible", None, 0.0, "no repair exists", "impossible", "none",
                                  reason="even with every candidate arc added the graph fails, and by monotonicity "
                                         "(docs/definitions.md, Monotonicity 5) no subset can succeed",
                                  counterexample=witness), None, prop)
        if not whole.holds:
            return finish(Outcome("unknown", None, 0.0, "a limit stopped the feasibility check", "none", "none"),
                          None, prop)

    first = answer.witness or {}
    outcome = strategy.search(problem, prop, deadline, method, master, lc, first)
    if outcome.status == "impossible" or outcome.arcs is None:
        return finish(outcome, None, prop)

    final_prop: Property = prop
    if outcome.leaders_added:  # only a strategy with new_leaders adds any: prop has leaders
        led = cast(LeaderProperty, prop)
        final_prop = replace(led, leaders=led.leaders | frozenset(outcome.leaders_added))
    repaired = with_arcs(D, outcome.arcs, undirected=problem.undirected)
    if outcome.order is not None and final_prop is prop:
        after = _order_result(repaired, prop, outcome.order)
    else:
        after = decide(repaired, final_prop, engine=strategy.decide_engine(repaired, final=True))
    stats["after seconds"] = round(after.seconds, 3)
    if not after.holds:
        raise InternalError(f"the repaired graph is not {final_prop.describe(D)}: the {after.engine} engine says "
                            f"{after.verdict} ({after.certificate})")
    return finish(outcome, after, final_prop)


def _order_result(repaired: Digraph, prop: Property, order: list[int]) -> Result:
    """The ``holds`` verdict on the repaired graph from the method's own order certificate, checked by
    the property type against robustcheck.definitions (docs/definitions.md, *Order certificates*:
    a valid order proves the property); a certificate that does not check is an InternalError."""
    started = time.monotonic()
    witness = {"order": tuple(order)}
    if not prop.is_proof(repaired, witness):
        raise InternalError(f"the repair's order certificate does not prove {prop.describe(repaired)}")
    return Result(property=prop.name, params=prop.params(repaired), verdict=Verdict.HOLDS,
                  certificate=prop.certificate(repaired, "none", witness), engine="peel",
                  seconds=time.monotonic() - started, graph=repaired.summary(),
                  stats={"certificate": "the greedy's order of the followers, re-checked by robustcheck.definitions"})


def _repair_activation(problem: Problem, prop: LeaderProperty, deadline: Deadline, method: str, master: str,
                       lc: dict[int, float] | None, largest: frozenset[int]) -> Outcome:
    followers = problem.n - len(prop.leaders)
    if lc is not None:
        return exact_order(problem, prop, deadline, leader_cost=lc)
    if method == "auto":
        method = "exact" if followers <= EXACT_MAX_FOLLOWERS else "greedy"
    if method == "greedy":
        return greedy(problem, prop, deadline, largest=largest)
    upper = greedy_arcs(problem, prop, deadline)
    if method == "order":
        return exact_order(problem, prop, deadline, upper_arcs=upper, backend=master if master in ("highs", "cbc")
                           else "auto")
    return exact_cegar(problem, prop, deadline, upper_arcs=upper, master_name=master)
