"""The front end: validate, run an engine, time it, re-check its certificate.

:func:`verify` decides one property; :func:`measure` computes r(D), s*(r(D)),
F_total and F_local, each as proved bounds with a witness. Neither prints.

Every ``fails`` verdict is re-checked by :mod:`robustcheck.definitions`,
which shares no code with the engines; a certificate that does not check is an
:class:`~robustcheck.errors.InternalError`, never a result.
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Mapping
from typing import Any

from . import definitions as defs
from .engines import Deadline, Extremum, Search, resolve_engine
from .errors import InternalError
from .graph import Digraph
from .properties import Property, make_property
from .result import Bound, Measurement, Result, Verdict

__all__ = ["verify", "decide", "measure", "check_witness", "witness_to_labels"]


def check_witness(D: Digraph, prop: Property, search: Search) -> None:
    """Re-check an engine's witness against the definitions; raise InternalError if it fails."""
    w = search.witness or {}
    if search.status == "violation":
        if prop.name == "r-robust":
            ok = defs.is_robust_counterexample(D, prop.r, w.get("S1", ()), w.get("S2", ()))
        elif prop.name == "rs-robust":
            ok = defs.is_rs_counterexample(D, prop.r, prop.s, w.get("S1", ()), w.get("S2", ()))
        elif prop.name == "strong":
            ok = defs.is_strong_counterexample(D, prop.r, prop.leaders, w.get("C", ()))
        elif prop.name == "tlf":
            ok = defs.is_tlf_counterexample(D, prop.F, prop.leaders, w.get("C", ()))
        else:  # r-reachable: the set itself is the counterexample
            ok = not defs.is_r_reachable(D, prop.S, prop.r)
        if not ok:
            raise InternalError(f"engine returned a counterexample that is not one for {prop.describe()}: {dict(w)}")
    elif search.status == "none":
        if "order" in w:
            check = defs.is_strong_order if prop.name == "strong" else defs.is_tlf_order
            param = prop.r if prop.name == "strong" else prop.F
            if prop.name not in ("strong", "tlf") or not check(D, param, prop.leaders, w["order"]):
                raise InternalError(f"engine returned an order certificate that does not check for {prop.describe()}")
        if prop.name == "r-reachable":
            node = w.get("node")
            if node is None or node not in prop.S or defs.outside_in_degree(D, node, prop.S) < prop.r:
                raise InternalError("engine returned a reaching node that does not reach")


def witness_to_labels(D: Digraph, prop_name: str, witness: Mapping[str, Any] | None) -> Any:
    """The JSON certificate (by label) for an index-based witness."""
    if not witness:
        return None
    if prop_name == "r-reachable":
        return D.labels[witness["node"]] if "node" in witness else None
    out: dict[str, Any] = {}
    for key, value in witness.items():
        if key == "order":
            out[key] = [D.labels[i] for i in value]
        elif isinstance(value, (set, frozenset)):
            out[key] = D.label_list(value)
        else:
            out[key] = value
    return out


def decide(D: Digraph, prop: Property, engine: str = "auto", time_limit: float | None = None) -> Result:
    """Decide a validated :class:`Property` on ``D``; see :func:`verify`."""
    chosen = resolve_engine(engine, D, prop)
    deadline = Deadline(time_limit)
    search = chosen.deciders[prop.name](D, prop, deadline)
    seconds = deadline.elapsed()
    check_witness(D, prop, search)
    verdict = {"violation": Verdict.FAILS, "none": Verdict.HOLDS, "limit": Verdict.UNKNOWN}[search.status]
    certificate = witness_to_labels(D, prop.name, search.witness) if verdict is not Verdict.UNKNOWN else None
    if prop.name == "r-reachable" and verdict is Verdict.FAILS:
        certificate = None
    return Result(
        property=prop.name,
        params=prop.params(D),
        verdict=verdict,
        certificate=certificate,
        engine=chosen.name,
        seconds=seconds,
        graph=D.summary(),
        stats=dict(search.stats),
    )


def verify(
    D: Digraph,
    property: str,
    *,
    r: int | None = None,
    s: int | None = None,
    F: int | None = None,
    S: Iterable[Hashable] | None = None,
    leaders: Iterable[Hashable] | None = None,
    engine: str = "auto",
    time_limit: float | None = None,
) -> Result:
    """Decide whether ``D`` has ``property``.

    Parameters
    ----------
    D
        The digraph.
    property
        ``r-reachable``, ``r-robust``, ``rs-robust``, ``strong`` or ``tlf``.
    r, s, F, S, leaders
        The property's parameters; ``S`` and ``leaders`` by node label.
    engine
        An engine name, or ``auto`` for the fastest exact engine.
    time_limit
        Seconds; when it runs out the verdict is ``unknown``.

    Returns
    -------
    Result
        ``holds`` only when proved, ``fails`` only with a re-checked
        counterexample, else ``unknown``.

    Raises
    ------
    InvalidParameter, EngineUnavailable

    Examples
    --------
    >>> import networkx as nx
    >>> D = Digraph.from_networkx(nx.complete_graph(4, nx.DiGraph))
    >>> verify(D, "r-robust", r=2).verdict
    <Verdict.HOLDS: 'holds'>
    >>> res = verify(D, "r-robust", r=3)
    >>> res.verdict.value, sorted(res.certificate)
    ('fails', ['S1', 'S2'])
    """
    prop = make_property(D, property, r=r, s=s, F=F, S=S, leaders=leaders)
    return decide(D, prop, engine=engine, time_limit=time_limit)


# -- measurement ------------------------------------------------------------

#: Quantity -> (property it optimises, parameter it maximises).
QUANTITIES = {"r": ("r-robust", "r"), "s": ("rs-robust", "s"), "strong_r": ("strong", "r"), "tlf_F": ("tlf", "F")}


def _bisect(D: Digraph, engine_name: str, quantity: str, deadline: Deadline, low: int, high: int,
            **params: Any) -> Extremum:
    """Largest v in [low, high] whose decision holds, by bisection over decisions.

    For engines without an optimizer. Valid because every quantity here is
    monotone: r-robust implies (r-1)-robust, (r,s) implies (r,s-1), strong
    r-robust implies strong (r-1)-robust, and TLF robust with F implies it
    with F-1 (both alternatives of the definition weaken as F decreases).
    ``low`` must hold trivially; it is never decided.
    """
    property_name, key = QUANTITIES[quantity]
    engine = resolve_engine(engine_name, D, property_name)
    witness = None
    while low < high and not deadline.expired():
        mid = (low + high + 1) // 2
        prop = Property(property_name, **{**params, key: mid})
        search = engine.deciders[property_name](D, prop, Deadline(deadline.remaining()))
        if search.status == "none":
            low = mid
        elif search.status == "violation":
            high, witness = mid - 1, search.witness
        else:
            break
    # A witness found at a level above high + 1 is not a witness for high + 1.
    if witness is not None:
        if not _refutes(D, Property(property_name, **{**params, key: high + 1}), witness):
            witness = None
    return Extremum(low, high, witness, {"method": "bisection over decisions"})


def _refutes(D: Digraph, prop: Property, witness: Mapping[str, Any]) -> bool:
    try:
        check_witness(D, prop, Search("violation", witness))
    except InternalError:
        return False
    return True


def optimize(D: Digraph, quantity: str, *, engine: str = "auto", deadline: Deadline | None = None,
             **params: Any) -> Bound:
    """Proved bounds on one quantity, with the re-checked witness one level up.

    Quantities: ``r`` (r(D)), ``s`` (s*(r), give ``r``), ``strong_r`` and
    ``tlf_F`` (give ``leaders`` as a frozenset of indices).
    """
    deadline = deadline or Deadline(None)
    property_name, key = QUANTITIES[quantity]
    chosen = resolve_engine(engine, D, property_name)
    n = D.n
    maximum = {"r": 1 if n == 1 else (n + 1) // 2, "s": n, "strong_r": n, "tlf_F": n}[quantity]
    # The smallest value, which holds trivially: every digraph is 0-robust and
    # strongly 0-robust; s*(r) = 0 and tlf_F = -1 say "not even s = 1 / F = 0".
    minimum = -1 if quantity == "tlf_F" else 0
    start = deadline.elapsed()
    if quantity in chosen.optimizers:
        ext = chosen.optimizers[quantity](D, deadline, **params)
    else:
        ext = _bisect(D, chosen.name, quantity, deadline, minimum, maximum, **params)
    seconds = deadline.elapsed() - start
    if not minimum <= ext.lower <= ext.upper <= maximum:
        raise InternalError(f"engine {chosen.name} returned impossible bounds {ext.lower}..{ext.upper} for {quantity}")
    witness = witness_params = None
    if ext.witness is not None:
        # Built directly (params are indices): the level above may exceed the
        # range make_property allows, and the definitions do not need it to.
        prop = Property(property_name, **{**params, key: ext.upper + 1})
        check_witness(D, prop, Search("violation", ext.witness))
        witness, witness_params = witness_to_labels(D, property_name, ext.witness), prop.params(D)
    elif ext.lower == ext.upper and ext.upper < maximum:
        raise InternalError(f"engine {chosen.name} claimed {quantity} = {ext.upper} without a witness one level up")
    note = None if ext.lower == ext.upper else "limit reached: proved bounds only"
    return Bound(quantity, ext.lower, ext.upper, witness, witness_params, chosen.name, seconds, note)


def measure(D: Digraph, *, engine: str = "auto", time_limit: float | None = None,
            leaders: Iterable[Hashable] | None = None) -> Measurement:
    """Measure r(D), s*(r(D)), F_total and F_local, each as proved bounds.

    * ``r``: r(D), the largest r for which D is r-robust.
    * ``s``: s*(r(D)), the largest s for which D is (r(D), s)-robust.
    * ``F_total``: the largest F with D (F+1, F+1)-robust (LeBlanc et al. 2013).
    * ``F_local``: the largest F with D (2F+1)-robust, i.e. ⌊(r(D) - 1)/2⌋.

    With ``leaders`` (labels), also:

    * ``strong_r``: the largest r with D strongly r-robust w.r.t. the leaders.
    * ``tlf_F``: the largest F with D TLF robust w.r.t. the leaders.

    -1 for F_total, F_local or tlf_F means not even the F = 0 condition holds. Each
    :class:`Bound` carries the re-checked counterexample one level up. When
    the time limit runs out, the bounds proved so far are reported.
    """
    deadline = Deadline(time_limit)
    n = D.n
    values: dict[str, Bound] = {}
    r_bound = values["r"] = optimize(D, "r", engine=engine, deadline=deadline)
    if r_bound.exact:
        values["s"] = optimize(D, "s", engine=engine, deadline=deadline, r=r_bound.lower)
    else:
        values["s"] = Bound("s", 0, n, note="not measured: r(D) is not known exactly")
    values["F_total"] = _f_total(D, engine, deadline, r_bound)
    values["F_local"] = _f_local(D, r_bound)
    if leaders is None:
        return Measurement(graph=D.summary(), values=values)
    leader_prop = make_property(D, "strong", r=0, leaders=leaders)  # validates the labels
    L = leader_prop.leaders
    for quantity in ("strong_r", "tlf_F"):
        values[quantity] = optimize(D, quantity, engine=engine, deadline=deadline, leaders=L)
    return Measurement(graph=D.summary(), values=values, leaders=D.label_list(L))


def _recheck(D: Digraph, prop: Property, label_witness: Mapping[str, Any]) -> None:
    """Re-check a label-based pair witness against ``prop``."""
    S = {key: D.indices(value) for key, value in label_witness.items()}
    check_witness(D, prop, Search("violation", S))


def _f_local(D: Digraph, r_bound: Bound) -> Bound:
    """F_local = ⌊(r(D)-1)/2⌋ from the bounds on r(D).

    The counterexample to (r+1)-robustness refutes (2F+3)-robustness for
    F = ⌊(r-1)/2⌋, since 2F+3 >= r+1.
    """
    low, high = (r_bound.lower - 1) // 2, (r_bound.upper - 1) // 2
    witness = witness_params = None
    if r_bound.witness is not None:
        # r = 2F+3 may exceed n, which make_property rejects; the definitions
        # do not care, so check at min(n, 2F+3) <= 2F+3 and note the level.
        _recheck(D, make_property(D, "r-robust", r=min(D.n, 2 * high + 3)), r_bound.witness)
        witness, witness_params = r_bound.witness, {"r": 2 * high + 3}
    return Bound("F_local", low, high, witness, witness_params, r_bound.engine, 0.0,
                 "from r(D): the largest F with D (2F+1)-robust")


def _f_total(D: Digraph, engine: str, deadline: Deadline, r_bound: Bound) -> Bound:
    """Largest F with D (F+1, F+1)-robust, by s*(F+1) from the top down.

    (F+1,F+1)-robust implies (F+1)-robust, so F <= r(D) - 1, and s <= n gives
    F <= n - 1. (r,s)-robustness is monotone in r and in s, so the first F
    from the top with s*(F+1) >= F+1 is the answer. A counterexample to
    (r, s')-robustness with s' <= s also refutes (r, s), so each level's
    witness refutes (F+1, F+1) there.
    """
    n = D.n
    start = deadline.elapsed()
    upper = min(r_bound.upper, n) - 1
    witness = witness_params = None
    engine_used = r_bound.engine
    if r_bound.witness is not None and upper + 2 <= n:
        _recheck(D, make_property(D, "rs-robust", r=upper + 2, s=upper + 2), r_bound.witness)
        witness, witness_params = r_bound.witness, {"r": upper + 2, "s": upper + 2}
    for F in range(upper, -1, -1):
        bound = optimize(D, "s", engine=engine, deadline=deadline, r=F + 1)
        engine_used = bound.engine
        if bound.lower >= F + 1:  # every level above F was refuted, so F is exact
            return Bound("F_total", F, F, witness, witness_params, engine_used, deadline.elapsed() - start)
        if bound.upper >= F + 1:
            # undecided at this level; F is still an upper bound
            return Bound("F_total", -1, F, witness, witness_params, engine_used, deadline.elapsed() - start,
                         "limit reached: proved bounds only")
        _recheck(D, make_property(D, "rs-robust", r=F + 1, s=F + 1), bound.witness)
        witness, witness_params = bound.witness, {"r": F + 1, "s": F + 1}
        upper = F - 1
    return Bound("F_total", -1, -1, witness, witness_params, engine_used, deadline.elapsed() - start)
