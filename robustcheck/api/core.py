"""Deciding and optimising: validate, run an engine, time it, re-check its answer.

:func:`decide` answers one validated :class:`~robustcheck.properties.Property`;
:func:`verify` builds the property from user-facing parameters first.
:func:`optimize` proves bounds on one quantity (r(D), s*(r), strong_r,
tlf_F), with the counterexample one level up. Nothing here prints.

Every witness an engine returns is re-checked by the property's own checks,
which call :mod:`robustcheck.definitions` and nothing else (the definitions
module imports no engine or solver code). A certificate that does not check
is an :class:`~robustcheck.errors.InternalError`, never a result.

Small certificates: a pair counterexample (r-robust, rs-robust) is shrunk
before it is returned, by :func:`robustcheck.engines.heuristics.shrink_pair`
(nodes removed while the pair stays a counterexample at the same level, the
smaller |S1| + |S2| preferred), and re-checked again after shrinking. The
verdict never changes; only the certificate gets smaller, so a report shows
the structure of the failure rather than "one node against everything
else". ``shrink=False`` keeps the engine's own pair.
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable
from typing import Any

from ..engines import Deadline, Extremum, Parallel, resolve_engine
from ..engines.heuristics import shrink_pair
from ..errors import InternalError, InvalidParameter
from ..graph import Digraph, as_digraph
from ..properties import PairProperty, Property, Quantity, make_property, quantity
from ..result import Bound, Result, Verdict

__all__ = ["verify", "decide", "optimize", "optimize_indices", "parallel_for"]

_VERDICTS = {"violation": Verdict.FAILS, "none": Verdict.HOLDS, "limit": Verdict.UNKNOWN}


def _shrunk(D: Digraph, prop: Property, witness: Any, deadline: Deadline | None = None) -> Any:
    """A re-checked counterexample to ``prop`` no larger than ``witness`` (pairs only; others unchanged),
    shrunk within ``deadline`` (not at all once it passed)."""
    if not isinstance(prop, PairProperty) or not witness or "S1" not in witness or "S2" not in witness:
        return witness
    S1, S2 = shrink_pair(D, prop, witness["S1"], witness["S2"], deadline=deadline)
    smaller = {**witness, "S1": S1, "S2": S2}
    prop.check(D, "violation", smaller)
    return smaller


def decide(D: Digraph, prop: Property, engine: str = "auto", time_limit: float | None = None, *,
           deadline: Deadline | None = None, shrink: bool = True, parallel: Parallel | None = None) -> Result:
    """Decide a validated property on ``D``; see :func:`verify`.

    ``deadline`` (a running :class:`~robustcheck.engines.base.Deadline`) may
    replace ``time_limit``. A pair counterexample is shrunk (module
    docstring) unless ``shrink`` is false. ``parallel`` lets an engine that
    can (pb, and the portfolio of ``auto``) split its proof into cubes on
    local worker processes or a Dask cluster.
    """
    if deadline is not None and time_limit is not None:
        raise InvalidParameter("give time_limit or deadline, not both")
    chosen = resolve_engine(engine, D, prop)
    if engine == "auto" and type(prop) not in chosen.parallel:
        parallel = None  # auto splits where its engine can (not on small graphs, where exhaustive is faster)
    deadline = deadline or Deadline(time_limit)
    start = deadline.elapsed()
    search = chosen.decide(D, prop, deadline, parallel)
    seconds = deadline.elapsed() - start
    prop.check(D, search.status, search.witness)
    witness = search.witness
    if search.status == "violation" and shrink:
        witness = _shrunk(D, prop, witness, deadline)
    return Result(
        property=prop.name,
        params=prop.params(D),
        verdict=_VERDICTS[search.status],
        certificate=prop.certificate(D, search.status, witness),
        engine=search.engine or chosen.name,
        seconds=seconds,
        graph=D.summary(),
        stats=dict(search.stats),
    )


def verify(
    G: Any,
    property: str,
    *,
    r: int | None = None,
    s: int | None = None,
    F: int | None = None,
    S: Iterable[Hashable] | None = None,
    leaders: Iterable[Hashable] | None = None,
    engine: str = "auto",
    time_limit: float | None = None,
    workers: int | None = None,
    dask: str | None = None,
) -> Result:
    """Decide whether ``G`` has ``property``.

    Parameters
    ----------
    G
        A :class:`~robustcheck.graph.Digraph` or a networkx graph (an
        undirected graph means both directions of every edge).
    property
        ``r-reachable``, ``r-robust``, ``rs-robust``, ``strong`` or ``tlf``.
    r, s, F, S, leaders
        The property's parameters; ``S`` and ``leaders`` by node label.
    engine
        An engine name, or ``auto`` for the fastest exact engine.
    time_limit
        Seconds; when it runs out the verdict is ``unknown``.
    workers, dask
        Split the final proof into independent cubes on this many local
        processes, or on the Dask scheduler at this address (engines pb and
        auto; see :mod:`robustcheck.engines.cubes`).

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
    >>> K4 = nx.complete_graph(4, nx.DiGraph)
    >>> verify(K4, "r-robust", r=2).verdict
    <Verdict.HOLDS: 'holds'>
    >>> res = verify(K4, "r-robust", r=3)
    >>> res.verdict.value, sorted(res.certificate)
    ('fails', ['S1', 'S2'])
    """
    D = as_digraph(G)
    prop = make_property(D, property, r=r, s=s, F=F, S=S, leaders=leaders)
    return decide(D, prop, engine=engine, time_limit=time_limit, parallel=parallel_for(workers, dask))


def parallel_for(workers: int | None, dask: str | None) -> Parallel | None:
    """The :class:`~robustcheck.engines.base.Parallel` of ``workers``/``dask``, or None for neither.

    ``workers`` is capped at the cores this process may use
    (:func:`robustcheck.executor.worker_count`); ``dask`` must be a scheduler
    address (:func:`robustcheck.executor.check_dask_address`).
    """
    from ..executor import check_dask_address, worker_count

    if workers is not None:
        workers = worker_count(workers)
    if dask is not None:
        check_dask_address(dask)
    if dask is None and (workers is None or workers == 1):
        return None
    return Parallel(workers or 1, dask)


# -- optimisation -------------------------------------------------------------

def _bisect(D: Digraph, engine_name: str, q: Quantity, deadline: Deadline, low: int, high: int,
            fixed: dict[str, Any], parallel: Parallel | None = None) -> Extremum:
    """Largest v in [low, high] whose decision holds, by bisection over decisions.

    For engines without an optimizer. Valid because every quantity is
    monotone (docs/definitions.md, *Facts*). ``low`` must hold trivially; it
    is never decided.
    """
    engine = resolve_engine(engine_name, D, q.property)
    witness = None
    while low < high and not deadline.expired():
        mid = (low + high + 1) // 2
        search = engine.decide(D, q.at(mid, **fixed), Deadline(deadline.remaining()), parallel)
        if search.status == "none":
            low = mid
        elif search.status == "violation":
            high, witness = mid - 1, search.witness
        else:
            break
    # A witness found at a level above high + 1 is not a witness for high + 1.
    if witness is not None and not q.at(high + 1, **fixed).is_counterexample(D, witness):
        witness = None
    return Extremum(low, high, witness, {"method": "bisection over decisions"})


def optimize_indices(D: Digraph, name: str, *, engine: str = "auto", deadline: Deadline | None = None,
                     shrink: bool = True, parallel: Parallel | None = None, **fixed: Any) -> Bound:
    """:func:`optimize` with its fixed parameters already validated (``leaders`` as node indices).

    The pair witness one level up is shrunk (module docstring) unless ``shrink`` is false;
    ``parallel`` as for :func:`decide`.
    """
    q = quantity(name)
    deadline = deadline or Deadline(None)
    chosen = resolve_engine(engine, D, q.property)
    if engine == "auto" and q.name not in chosen.parallel:
        parallel = None  # as in decide
    maximum = q.maximum(D.n)
    start = deadline.elapsed()
    if q.name in chosen.optimizers:
        ext = chosen.optimize(q.name, D, deadline, parallel, **fixed)
    else:
        ext = _bisect(D, chosen.name, q, deadline, q.minimum, maximum, fixed, parallel)
    seconds = deadline.elapsed() - start
    if not q.minimum <= ext.lower <= ext.upper <= maximum:
        raise InternalError(f"engine {chosen.name} returned impossible bounds {ext.lower}..{ext.upper} for {q.name}")
    witness = witness_params = None
    if ext.witness is not None:
        # The level above may exceed the range make_property allows; the definitions do not care.
        above = q.at(ext.upper + 1, **fixed)
        above.check(D, "violation", ext.witness)
        found = _shrunk(D, above, ext.witness, deadline) if shrink else ext.witness
        witness, witness_params = above.certificate(D, "violation", found), above.params(D)
    elif ext.lower == ext.upper and ext.upper < maximum:
        raise InternalError(f"engine {chosen.name} claimed {q.name} = {ext.upper} without a witness one level up")
    note = None if ext.lower == ext.upper else "limit reached: proved bounds only"
    return Bound(q.name, ext.lower, ext.upper, witness, witness_params, ext.engine or chosen.name, seconds, note)


def optimize(G: Any, name: str, *, r: int | None = None, leaders: Iterable[Hashable] | None = None,
             engine: str = "auto", time_limit: float | None = None, deadline: Deadline | None = None,
             workers: int | None = None, dask: str | None = None) -> Bound:
    """Proved bounds on one quantity, with the re-checked counterexample one level up.

    Parameters
    ----------
    G
        A Digraph or a networkx graph.
    name
        ``r`` (r(D)), ``s`` (s*(r); give ``r``), ``strong_r`` or ``tlf_F``
        (give ``leaders``, by label).
    time_limit, deadline
        Seconds (or a running :class:`~robustcheck.engines.base.Deadline`);
        when it runs out, the bounds proved so far.
    workers, dask
        As for :func:`verify`.

    Examples
    --------
    >>> import networkx as nx
    >>> optimize(nx.cycle_graph(6), "r").value
    1
    >>> optimize(nx.complete_graph(5, nx.DiGraph), "s", r=3).value
    5
    """
    D = as_digraph(G)
    q = quantity(name)
    if deadline is not None and time_limit is not None:
        raise InvalidParameter("give time_limit or deadline, not both")
    fixed: dict[str, Any] = {}
    if "r" in q.fixed:
        if r is None:
            raise InvalidParameter(f"quantity {q.name} needs r")
        fixed["r"] = make_property(D, "r-robust", r=r).r  # type: ignore[attr-defined]
    elif r is not None:
        raise InvalidParameter(f"quantity {q.name} does not take r")
    if "leaders" in q.fixed:
        if leaders is None:
            raise InvalidParameter(f"quantity {q.name} needs leaders")
        fixed["leaders"] = D.resolve(leaders, "leaders")
    elif leaders is not None:
        raise InvalidParameter(f"quantity {q.name} does not take leaders")
    return optimize_indices(D, q.name, engine=engine, deadline=deadline or Deadline(time_limit),
                            parallel=parallel_for(workers, dask), **fixed)
