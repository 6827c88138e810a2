"""Measuring a digraph, anytime: r(D), s*(r(D)), F_total, F_local (and strong_r, tlf_F).

Each value is a :class:`~robustcheck.result.Bound`: a proved lower bound and a
proved upper bound, equal when the value is exact, with the re-checked
counterexample one level up and, in ``proofs``, how each bound was obtained.
A time limit leaves the narrowest interval the schedule reached. Nothing here
prints; a ``progress`` callback receives the current bounds.

What counts as a proof, and the implications every bound is read off by, are
in docs/definitions.md, *Measured bounds* (numbered there; the code cites
them by number). The pieces: :mod:`.ledger` (the proved levels and pairs,
and the bounds read off them), :mod:`.ladders` (the engine calls that narrow
r, s*(r) and F_total, and their *Schedule*), and here :func:`measure`, its
clock :class:`Budget`, the leader quantities and the final re-checked
witnesses.

Budget
------
With ``--time-limit T``, the quantities take turns in the order r, s,
F_total, strong_r, tlf_F (F_local costs nothing: it is read off r). At its
turn a quantity gets ``remaining × w / W`` seconds, where w is its weight in
:data:`WEIGHTS` and W the sum of the weights of itself and the quantities
after it that still need work; time a quantity does not use is therefore
carried forward to the ones after it. s*(r(D)) waits until r(D) is exact.
When every quantity has had its turn and time is left, the unfinished ones
take turns again, by the same rule, until the time runs out, every value is
exact, or a round makes no engine call.
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Sequence
from dataclasses import replace
from typing import Any

from ..engines import Deadline, resolve_engine
from ..engines.heuristics import shrink_pair
from ..errors import InternalError, Interrupted, InvalidParameter, brief
from ..graph import Digraph, as_digraph
from ..properties import QUANTITIES, Property, RRobust, RSRobust, StrongRobust, TLFRobust
from ..result import Bound, Measurement
from .core import optimize_indices
from .ladders import Progress, _FTotalLadder, _RLadder, _Search, _SLadder
from .ledger import _DEFS, _Bounds, _cheap_facts, _f_total_bounds, _r_bounds

__all__ = ["measure", "Budget", "MEASURED", "WEIGHTS"]

#: Quantities ``measure`` reports, in the order it reports them.
MEASURED = ("r", "s", "F_total", "F_local", "strong_r", "tlf_F")

#: Relative share of the time limit per quantity (module docstring, *Budget*).
WEIGHTS = {"r": 6.0, "s": 2.0, "F_total": 2.0, "strong_r": 1.0, "tlf_F": 1.0}


class Budget:
    """measure's clock: a total time limit, handed out as one deadline per engine call.

    ``Budget(None)`` never runs out. Tests replace it by a subclass whose
    time is a count of calls, so that schedules are deterministic.
    """

    def __init__(self, seconds: float | None) -> None:
        self._deadline = Deadline(seconds)
        self.limit = self._deadline.seconds  # checked: a limit past MAX_TIME_LIMIT_S is none

    def now(self) -> float:
        """Seconds since the measurement began."""
        return self._deadline.elapsed()

    def remaining(self) -> float | None:
        """Seconds left, or None without a limit."""
        return self._deadline.remaining()

    def expired(self) -> bool:
        return self._deadline.expired()

    def call(self, cap: float | None) -> Deadline:
        """The deadline of one engine or heuristic call: at most ``cap`` seconds, and never past the limit."""
        remaining = self.remaining()
        if cap is None:
            return Deadline(remaining)
        return Deadline(max(0.0, cap if remaining is None else min(cap, remaining)))



# -- quantities measured by one optimizer call (strong_r, tlf_F, and any registered one) ----------------

class _OneCall:
    """A quantity measured by one optimizer call at its turn (strong_r, tlf_F, or any quantity registered with
    :func:`robustcheck.properties.register_quantity`); until then, the bounds true of every digraph.

    ``bound`` is never None, so a measurement whose time ran out before this
    quantity's turn still reports it (as its widest proved bounds). ``fixed``
    holds the quantity's fixed parameters (the leaders, as indices).
    """

    def __init__(self, search: _Search, name: str, fixed: dict[str, Any]) -> None:
        self.search, self.name, self.fixed = search, name, fixed
        self.bound: Bound = _start(search.D, name, fixed, search.engine_of(name))
        self.ran = False

    def ready(self) -> bool:
        return True

    def exact(self) -> bool:
        return self.ran and self.bound.exact

    def run(self, share: float | None) -> int:
        s = self.search
        s.report(f"{self.name}: searching")
        start = s.budget.now()
        bound = optimize_indices(s.D, self.name, engine=s.engine, deadline=s.budget.call(share), **self.fixed)
        self.bound = replace(bound, proofs=_proofs(s.D, self.name, bound, self.fixed))
        self.ran = True
        s.charge(self.name, s.budget.now() - start)
        s.calls += 1
        s.report()
        return 1


def _everyone_leads(D: Digraph, fixed: dict[str, Any]) -> bool:
    """L = V: a leader property holds vacuously, and its quantity is n by convention."""
    return "leaders" in fixed and len(fixed["leaders"]) == D.n


def _start(D: Digraph, name: str, fixed: dict[str, Any], engine: str) -> Bound:
    """The bounds of ``name`` before any search: minimum..maximum (n..n when L = V, by convention)."""
    q = QUANTITIES[name]
    top = q.maximum(D.n)
    lower = top if _everyone_leads(D, fixed) else q.minimum
    bound = Bound(name, lower, top, None, None, engine, 0.0,
                  None if lower == top else "limit reached: proved bounds only")
    return replace(bound, proofs=_proofs(D, name, bound, fixed))


def _proofs(D: Digraph, name: str, bound: Bound, fixed: dict[str, Any]) -> dict[str, str]:
    q = QUANTITIES[name]
    if _everyone_leads(D, fixed):
        lower = upper = f"L = V: the property holds vacuously, and {name} = n by convention ({_DEFS}, *Edge cases*)"
        return {"lower": lower, "upper": upper}
    if bound.lower <= q.minimum:
        lower = f"{name} >= {q.minimum} by definition"
    else:
        lower = f"{bound.engine} proved D {q.at(bound.lower, **fixed).describe()}"
    if bound.witness is not None:
        upper = f"a counterexample to {q.at(bound.upper + 1, **fixed).describe()} (found by {bound.engine})"
    else:
        upper = f"{name} <= {bound.upper}, the largest value it can take"
    return {"lower": lower, "upper": upper}


# -- measure -------------------------------------------------------------------------------------

#: The quantities read off the ledger the ladders fill (r(D) and s*(r(D)), and F_total and F_local with them);
#: every other quantity is measured by one optimizer call (:class:`_OneCall`).
_LADDERED = ("r", "s", "F_total", "F_local")


def _registered() -> tuple[str, ...]:
    """Quantities registered beyond the built-in ones, that measure can take (no fixed parameter but the leaders)."""
    return tuple(name for name, q in QUANTITIES.items()
                 if name not in MEASURED and set(q.fixed) <= {"leaders"})


def _wanted(only: Iterable[str] | None, leaders: bool) -> tuple[str, ...]:
    names: tuple[str, ...] = MEASURED if leaders else MEASURED[:4]
    if only is None:
        return names
    if isinstance(only, str):
        only = only.split(",")
    asked = [name.strip() for name in only if name.strip()]
    registered = _registered()
    known = MEASURED + registered
    unknown = [name for name in asked if name not in known]
    if unknown:
        raise InvalidParameter(f"only: unknown quantity {brief(unknown[0])}; choose from {', '.join(known)}")
    names += tuple(name for name in registered if leaders or "leaders" not in QUANTITIES[name].fixed)
    needs_leaders = [name for name in asked if name not in names]
    if needs_leaders:
        raise InvalidParameter(f"{needs_leaders[0]} needs leaders")
    if not asked:
        raise InvalidParameter("only needs at least one quantity")
    return tuple(name for name in known if name in asked)


def measure(G: Any, *, engine: str = "auto", time_limit: float | None = None,
            leaders: Iterable[Hashable] | None = None, only: Iterable[str] | None = None,
            progress: Progress | None = None, budget: Budget | None = None) -> Measurement:
    """Measure r(D), s*(r(D)), F_total and F_local (and the leader values), each as proved bounds.

    * ``r``: r(D), the largest r for which D is r-robust.
    * ``s``: s*(r(D)), the largest s for which D is (r(D), s)-robust.
    * ``F_total``: the largest F with D (F+1, F+1)-robust (LeBlanc et al. 2013).
    * ``F_local``: the largest F with D (2F+1)-robust, i.e. ⌊(r(D) - 1)/2⌋.

    With ``leaders`` (labels), also:

    * ``strong_r``: the largest r with D strongly r-robust w.r.t. the leaders.
    * ``tlf_F``: the largest F with D TLF robust w.r.t. the leaders.

    -1 for F_total, F_local or tlf_F means not even the F = 0 condition holds.
    Each :class:`Bound` carries the re-checked counterexample one level up and
    ``proofs``, how each end was obtained. With ``time_limit`` the search is
    anytime (module docstring; the schedule is in :mod:`.ladders`): the bounds proved when the time runs out.

    Parameters
    ----------
    only
        Names of the quantities to report (default: all). s*(r(D)) and
        F_local need r(D), which is then searched but not reported.
    progress
        Called with ``{"elapsed", "activity", "bounds"}`` after each step
        (``bounds``: name -> (lower, upper)).
    budget
        A :class:`Budget` in place of ``time_limit`` (tests use one that
        counts calls).

    Raises
    ------
    Interrupted
        On Ctrl-C (a KeyboardInterrupt): its ``partial`` is the measurement
        of the bounds proved by then, marked ``interrupted`` (witnesses
        re-checked, not shrunk).

    Examples
    --------
    >>> import networkx as nx
    >>> m = measure(nx.complete_graph(4, nx.DiGraph))
    >>> m.values["r"].value, m.values["s"].value, m.values["F_total"].value, m.values["F_local"].value
    (2, 4, 1, 0)
    """
    D = as_digraph(G)
    if budget is not None and time_limit is not None:
        raise InvalidParameter("give time_limit or budget, not both")
    L = D.resolve(leaders, "the leader set") if leaders is not None else None
    wanted = _wanted(only, L is not None)
    budget = budget or Budget(time_limit)
    search = _Search(D, engine, budget, progress)
    for name in wanted:  # refuse an engine that cannot answer before any work
        if name in ("r", "s", "F_total", "F_local"):
            resolve_engine(engine, D, RSRobust if name in ("s", "F_total") else RRobust)
    _cheap_facts(D, search.ledger)
    workers = _workers(search, wanted, L)
    search.snapshot = lambda: _snapshot(search, workers, wanted)
    from ..engines.cubes import resuming

    try:
        # a split proof cut at its limit keeps its open cubes for the same question asked later
        # (robustcheck/engines/cubes.py, *Resuming*)
        with resuming():
            search.report("cheap bounds")
            _take_turns(budget, workers)
    except KeyboardInterrupt:  # Ctrl-C: what the ledger proved so far is still proved
        search.interrupted = True
    # the witnesses are shrunk within the time left (not at all after Ctrl-C)
    search.finishing = Deadline(0) if search.interrupted else budget.call(None)
    values = {name: _final(search, workers, name) for name in wanted}
    _leader_relations(D, values, L)
    result = Measurement(graph=D.summary(), values=values, leaders=D.label_list(L) if L is not None else None,
                         seconds=budget.now(), time_limit=budget.limit, interrupted=search.interrupted)
    if search.interrupted:
        raise Interrupted(result)
    return result


def _workers(search: _Search, wanted: Sequence[str], L: frozenset[int] | None) -> dict[str, Any]:
    """One ladder (or leader quantity) per quantity that needs a search, in the order they take turns."""
    workers: dict[str, Any] = {}
    if any(name in wanted for name in ("r", "s", "F_local")):
        workers["r"] = _RLadder(search)
    if "s" in wanted:
        workers["s"] = _SLadder(search)
    if "F_total" in wanted:
        workers["F_total"] = _FTotalLadder(search)
    for name in wanted:
        if name not in _LADDERED:
            fixed = {"leaders": L} if "leaders" in QUANTITIES[name].fixed else {}
            workers[name] = _OneCall(search, name, fixed)
    return workers


def _take_turns(budget: Budget, workers: dict[str, Any]) -> None:
    """Rounds of turns, each quantity's share by :data:`WEIGHTS` (module docstring, *Budget*)."""
    while not budget.expired():
        calls = 0
        for name, worker in workers.items():
            # Readiness is checked at each turn: s*(r(D)) can start as soon as r(D) became exact.
            if budget.expired() or not worker.ready() or worker.exact():
                continue
            remaining = budget.remaining()
            later = list(workers)[list(workers).index(name):]
            weights = [WEIGHTS.get(q, 1.0) for q in later if workers[q].ready() and not workers[q].exact()]
            share = None if remaining is None else remaining * WEIGHTS.get(name, 1.0) / sum(weights)
            calls += worker.run(share)
        if calls == 0 or budget.remaining() is None:
            break  # without a limit every quantity ran to the end in one round


def _snapshot(search: _Search, workers: dict[str, Any], wanted: Sequence[str]) -> dict[str, tuple[int, int]]:
    out: dict[str, tuple[int, int]] = {}
    L = search.ledger
    r = _r_bounds(L)
    for name in wanted:
        if name == "r":
            out[name] = (r.lower, r.upper)
        elif name == "s":
            b = workers["s"].bounds()
            out[name] = (b.lower, b.upper)
        elif name == "F_total":
            b = _f_total_bounds(L)
            out[name] = (b.lower, b.upper)
        elif name == "F_local":
            out[name] = ((r.lower - 1) // 2, (r.upper - 1) // 2)
        else:
            bound = workers[name].bound
            out[name] = (bound.lower, bound.upper)
    return out


def _witness(D: Digraph, b: _Bounds, above: Property | None = None,
             deadline: Deadline | None = None) -> tuple[Any, Any]:
    """The smallest re-checked pair (shrunk within ``deadline``) among those refuting the level above, by label."""
    above = above or b.above
    if above is None or not b.pairs:
        return None, None
    best = None
    for entry in b.pairs[:6]:
        S1, S2 = shrink_pair(D, above, *entry.pair, deadline=deadline)
        if best is None or len(S1) + len(S2) < len(best[0]) + len(best[1]):
            best = (S1, S2)
    assert best is not None
    witness = {"S1": best[0], "S2": best[1]}
    above.check(D, "violation", witness)  # InternalError unless the definitions agree
    return above.certificate(D, "violation", witness), above.params(D)


def _final(search: _Search, workers: dict[str, Any], name: str) -> Bound:
    D, L = search.D, search.ledger
    if isinstance(workers.get(name), _OneCall):
        bound = workers[name].bound
        if bound is None:  # its turn never came (Ctrl-C, or no time left): the bounds that hold by definition
            q = QUANTITIES[name]
            low, high = q.minimum, q.maximum(D.n)
            return _bound(name, low, high, None, None, search.engine, 0.0,
                          {"lower": f"{name} >= {low} by definition",
                           "upper": f"{name} <= {high}, the largest value it can take"},
                          "interrupted: proved bounds only" if search.interrupted
                          else "no time was left for it: the bounds that hold by definition")
        if search.interrupted and not bound.exact:
            return replace(bound, note="interrupted: proved bounds only")
        return bound
    if name == "F_local":
        r = _r_bounds(L)
        low, high = (r.lower - 1) // 2, (r.upper - 1) // 2
        how = f"F_local = ⌊(r(D)-1)/2⌋ ({_DEFS}, *Extremal values*, 3)"
        witness = params = None
        if r.pairs and D.n >= 2:
            witness, params = _witness(D, r, RRobust(r=2 * high + 3), search.finishing)
        return _bound("F_local", low, high, witness, params, search.engine_of("r"), 0.0,
                      {"lower": f"r(D) >= {r.lower}; {how}", "upper": f"r(D) <= {r.upper}; {how}"},
                      "from r(D): the largest F with D (2F+1)-robust")
    if name == "r":
        b = _r_bounds(L)
    elif name == "s":
        b = workers["s"].bounds()
    else:
        b = _f_total_bounds(L)
    if b.lower > b.upper:
        raise InternalError(f"measure proved contradictory bounds {b.lower} > {b.upper} on {name}")
    witness, params = _witness(D, b, deadline=search.finishing)
    note = None if b.lower == b.upper else \
        "interrupted: proved bounds only" if search.interrupted else "limit reached: proved bounds only"
    if name == "s" and workers["s"].R() is None and b.lower != b.upper:
        note = "r(D) is not known exactly: these bounds hold for every value it can take"
    return _bound(name, b.lower, b.upper, witness, params, search.engine_of(name),
                  search.seconds.get(name, 0.0), {"lower": b.lower_how, "upper": b.upper_how}, note)


def _bound(name: str, lower: int, upper: int, witness: Any, params: Any, engine: str, seconds: float,
           proofs: dict[str, str], note: str | None) -> Bound:
    return Bound(name, lower, upper, witness, params, engine, seconds, note, proofs)


def _leader_relations(D: Digraph, values: dict[str, Bound], L: frozenset[int] | None) -> None:
    """Tighten strong_r and tlf_F against each other (*Measured bounds*, 12) when either is not exact."""
    if L is None or len(L) == D.n or "strong_r" not in values or "tlf_F" not in values:
        return
    strong, tlf = values["strong_r"], values["tlf_F"]
    if strong.exact and tlf.exact:
        return
    section = f"({_DEFS}, *Leader-property relations*)"
    new: dict[str, dict[str, Any]] = {"strong_r": {}, "tlf_F": {}}
    if tlf.lower + 1 > strong.lower:
        new["strong_r"].update(lower=tlf.lower + 1, lower_how=f"tlf_F >= {tlf.lower} and tlf_F + 1 <= strong_r {section}")
    if (strong.lower - 1) // 2 > tlf.lower:
        new["tlf_F"].update(lower=(strong.lower - 1) // 2,
                            lower_how=f"strong_r >= {strong.lower} and ⌊(strong_r-1)/2⌋ <= tlf_F {section}")
    if tlf.witness is not None and 2 * tlf.upper + 2 < strong.upper:
        C = D.resolve(tlf.witness["C"], "the counterexample")
        prop: Property = StrongRobust(r=2 * tlf.upper + 3, leaders=L)
        prop.check(D, "violation", {"C": C})
        new["strong_r"].update(upper=2 * tlf.upper + 2, witness={"C": D.label_list(C)}, witness_params=prop.params(D),
                               upper_how=f"the counterexample to TLF robustness with F = {tlf.upper + 1} is one to "
                                         f"{prop.describe()} ({_DEFS}, *Anytime measurement*, 3)")
    if strong.witness is not None and strong.upper - 1 < tlf.upper:
        C = D.resolve(strong.witness["C"], "the counterexample")
        prop = TLFRobust(F=strong.upper, leaders=L)
        prop.check(D, "violation", {"C": C})
        new["tlf_F"].update(upper=strong.upper - 1, witness={"C": D.label_list(C)}, witness_params=prop.params(D),
                            upper_how=f"the counterexample to strong {strong.upper + 1}-robustness is one to "
                                      f"{prop.describe()} ({_DEFS}, *Anytime measurement*, 3)")
    for name, change in new.items():
        if not change:
            continue
        b = values[name]
        proofs = dict(b.proofs or {})
        if "lower_how" in change:
            proofs["lower"] = change.pop("lower_how")
        if "upper_how" in change:
            proofs["upper"] = change.pop("upper_how")
        b = replace(b, **change, proofs=proofs)
        values[name] = replace(b, note=None if b.exact else b.note or "limit reached: proved bounds only")
