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
    prop, strategy = _checked_options(D, property, method, master, r, s, F, leaders)
    time_limit = check_time_limit(time_limit, positive=True)
    lc = _leader_costs(D, prop, leader_cost, leader_candidates)
    if lc is not None and method == "greedy":
        raise InvalidParameter("new leaders (leader_cost) need an exact method, not greedy")
    undirected = _undirected(D, property, strategy, undirected)
    arcs, costs = resolve_candidates(D, candidates, undirected=undirected)
    problem = Problem(D, arcs, costs, undirected=undirected)
    if lc:  # the order MILP scales arc and leader costs together: refuse a mix that cannot be, before any work
        scale_costs([problem.arc_cost(a) for a in problem.arcs] + list(lc.values()) + [1.0])
    if strategy.lists_candidates:
        problem.check_listable()  # the pair repair lists every candidate arc: refuse too many before any work
    deadline = Deadline(time_limit)

    answer = check(D, prop, Deadline(deadline.remaining()), engine=strategy.decide_engine(D))
    report = _Report(D, prop, problem, lc, labelled(D, prop, answer), started,
                     _candidate_info(D, problem, arcs, lc, candidates))
    early = _without_search(D, prop, strategy, problem, lc, report.before, deadline)
    if early is not None:
        return report.finish(early, report.before if report.before.holds else None, prop)
    outcome = strategy.search(problem, prop, deadline, method, master, lc, answer.witness or {})
    if outcome.status == "impossible" or outcome.arcs is None:
        return report.finish(outcome, None, prop)
    final_prop: Property = prop
    if outcome.leaders_added:  # only a strategy with new_leaders adds any: prop has leaders
        led = cast(LeaderProperty, prop)
        final_prop = replace(led, leaders=led.leaders | frozenset(outcome.leaders_added))
    after = _verified(D, prop, final_prop, strategy, problem, outcome)
    report.stats["after seconds"] = round(after.seconds, 3)
    return report.finish(outcome, after, final_prop)


def _checked_options(D: Digraph, property: str, method: str, master: str, r: Any, s: Any, F: Any,
                     leaders: Any) -> tuple[Property, _Strategy]:
    """The property to achieve and its repair strategy, with the method and master checked against it."""
    if property not in PROPERTIES or _strategy(PROPERTIES[property]) is None:
        raise InvalidParameter(f"repair supports {_names(lambda st: True)}, not {property!r}")
    if method not in METHODS:
        raise InvalidParameter(f"unknown method {method!r}; choose one of {', '.join(METHODS)}")
    if master not in MASTERS:
        raise InvalidParameter(f"unknown master {master!r}; choose one of {', '.join(MASTERS)}")
    prop = make_property(D, property, r=r, s=s, F=F, leaders=leaders)
    strategy = _strategy(prop)
    assert strategy is not None
    if method not in strategy.methods:
        raise InvalidParameter(f"{property} repairs are exact (counterexample-guided search); method {method!r} "
                               f"applies to {_names(lambda st: method in st.methods)}")
    return prop, strategy


def _undirected(D: Digraph, property: str, strategy: _Strategy, undirected: bool | None) -> bool:
    """Whether the repair adds edges (both arcs at once): by default on an undirected graph, where it applies."""
    if undirected is None:
        undirected = not D.directed and strategy.edges
    if undirected and not strategy.edges:
        raise InvalidParameter(f"an undirected repair (adding edges) supports {_names(lambda st: st.edges)}; "
                               f"{property} repairs add arcs (undirected=False)")
    if undirected and not _symmetric(D):
        raise InvalidParameter("an undirected repair needs an undirected graph (every arc u -> v with its v -> u)")
    return undirected


def _candidate_info(D: Digraph, problem: Problem, arcs: Any, lc: dict[int, float] | None,
                    candidates: Any) -> dict[str, Any]:
    """The ``candidates`` object of the repair's JSON: what could be added, and at what cost."""
    kind = "edge" if problem.undirected else "arc"
    listed = None if arcs is None else (len([a for a in problem.arcs if a[0] < a[1]]) if problem.undirected
                                        else len(arcs))
    info: dict[str, Any] = {
        "given": f"every {kind} not in the graph" if arcs is None else f"{listed} {kind}s not in the graph",
        "weighted": not problem.uniform,
    }
    if listed is not None:
        info["count"] = listed
    if lc is not None:
        info["leader costs"] = {str(D.labels[i]): number(c) for i, c in sorted(lc.items())}
    path = getattr(candidates, "path", None)
    if path:
        info["file"] = path
    return info


def _without_search(D: Digraph, prop: Property, strategy: _Strategy, problem: Problem, lc: dict[int, float] | None,
                    before: Result, deadline: Deadline) -> Outcome | None:
    """The outcome when no search is needed: D already holds, the first decision hit a limit, or no repair exists
    (a target no digraph meets, or one that D with every candidate added still fails); else None."""
    if before.holds:
        return Outcome("optimal", [], 0.0, "D already has the property: no arc is needed", "already holds",
                       "none needed")
    if not before.fails:
        return Outcome("unknown", None, 0.0, "a limit stopped the decision of the original graph", "none", "none")
    impossible = strategy.impossible(D, prop, lc is not None)
    if impossible is not None:
        reason, witness = impossible
        everything = with_arcs(D, problem.arcs) if not problem.all_candidates else None
        if everything is not None and not prop.is_counterexample(everything, witness):
            raise InternalError("the impossibility counterexample does not check against the definitions")
        if not prop.is_counterexample(D, witness):
            raise InternalError("the impossibility counterexample does not check against the definitions")
        return Outcome("impossible", None, 0.0, "no repair exists", "impossible", "none", reason=reason,
                       counterexample=witness)
    if problem.all_candidates or lc is not None:
        return None
    everything = with_arcs(D, problem.arcs)
    whole = check(everything, prop, Deadline(deadline.remaining()), engine=strategy.decide_engine(D))
    if whole.fails:
        witness = dict(whole.witness or {})
        if not prop.is_counterexample(D, witness):
            raise InternalError("a counterexample of D + all candidates is not one of D (monotonicity)")
        return Outcome("impossible", None, 0.0, "no repair exists", "impossible", "none",
                       reason="even with every candidate arc added the graph fails, and by monotonicity "
                              "(docs/definitions.md, Monotonicity 5) no subset can succeed",
                       counterexample=witness)
    if not whole.holds:
        return Outcome("unknown", None, 0.0, "a limit stopped the feasibility check", "none", "none")
    return None


def _verified(D: Digraph, prop: Property, final_prop: Property, strategy: _Strategy, problem: Problem,
              outcome: Outcome) -> Result:
    """The repaired graph decided again by an exact engine (or the search's own order, re-checked); a repair
    that does not hold is an InternalError."""
    assert outcome.arcs is not None
    repaired = with_arcs(D, outcome.arcs, undirected=problem.undirected)
    if outcome.order is not None and final_prop is prop:
        after = _order_result(repaired, prop, outcome.order)
    else:
        after = decide(repaired, final_prop, engine=strategy.decide_engine(repaired, final=True))
    if not after.holds:
        raise InternalError(f"the repaired graph is not {final_prop.describe(D)}: the {after.engine} engine says "
                            f"{after.verdict} ({after.certificate})")
    return after


class _Report:
    """What every answer of one repair shares, and :meth:`finish`, which turns an outcome into its Repair."""

    def __init__(self, D: Digraph, prop: Property, problem: Problem, lc: dict[int, float] | None, before: Result,
                 started: float, candidates: dict[str, Any]) -> None:
        self.D, self.prop, self.problem, self.lc, self.before = D, prop, problem, lc, before
        self.started, self.candidates = started, candidates
        self.stats: dict[str, Any] = {"before seconds": round(before.seconds, 3)}

    def finish(self, outcome: Outcome, after: Result | None, final_prop: Property) -> Repair:
        D, problem, prop = self.D, self.problem, self.prop
        added_leaders = None if outcome.leaders_added is None else D.label_list(outcome.leaders_added)
        arc_rows: list[Mapping[str, Any]] | None = None
        cost = None
        if outcome.arcs is not None:
            shown = sorted({(min(a), max(a)) for a in outcome.arcs}) if problem.undirected else outcome.arcs
            arc_rows = [{"source": D.labels[j], "target": D.labels[i], "cost": number(problem.edge_cost((j, i)))}
                        for j, i in shown]
            cost = problem.total(outcome.arcs) + sum((self.lc or {}).get(i, 0.0) for i in outcome.leaders_added or ())
        upper = cost if after is not None and after.holds else None
        if upper is not None and outcome.lower > upper + 1e-9:
            raise InternalError(f"repair proved a lower bound {outcome.lower:g} above a verified repair of cost "
                                f"{upper:g}")
        self.stats.update(outcome.stats)
        return Repair(property=prop.name, params=prop.params(D), description=prop.describe(D), status=outcome.status,
                      arcs=arc_rows, leaders_added=added_leaders, cost=cost, lower=outcome.lower, upper=upper,
                      proof=self._proof(outcome, after if upper is not None else None, final_prop),
                      method=outcome.method, exact=not outcome.method.startswith("greedy"),
                      before=_result_dict(self.before), after=None if after is None else _result_dict(after),
                      counterexample=None if outcome.counterexample is None else _label_sets(D, outcome.counterexample),
                      reason=outcome.reason, candidates=self.candidates, master=outcome.master, engine=outcome.engine,
                      seconds=time.monotonic() - self.started, stats=self.stats, graph=D.summary(),
                      undirected=bool(problem.undirected))

    def _proof(self, outcome: Outcome, verified: Result | None, final_prop: Property) -> dict[str, Any]:
        """The lower bound's proof (its cuts, by label, up to :data:`CUTS_SHOWN_MAX` labels) and the upper bound's."""
        cuts, count = _cuts_by_label(self.D, outcome.cuts)
        proof: dict[str, Any] = {"lower bound": outcome.proof, "kind": outcome.proof_kind, "cut count": count,
                                 "cuts": cuts}
        if cuts is None and count:
            proof["note"] = f"{count} cuts, too large to list (over {CUTS_SHOWN_MAX} labels)"
        if verified is not None:
            proof["upper bound"] = (f"the repaired graph is {final_prop.describe(self.D)}: decided by engine "
                                    f"{verified.engine}, certificate re-checked by robustcheck.definitions")
        return proof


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
