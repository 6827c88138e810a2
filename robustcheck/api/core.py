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
before it is returned, by :func:`robustcheck.pairs.shrink_pair`
(nodes removed while the pair stays a counterexample at the same level, the
smaller |S1| + |S2| preferred), and re-checked again after shrinking. The
verdict never changes; only the certificate gets smaller, so a report shows
the structure of the failure rather than "one node against everything
else". ``shrink=False`` keeps the engine's own pair.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Hashable, Iterable, Mapping
from dataclasses import dataclass, replace
from typing import Any

from ..engines import Deadline, Extremum, Parallel, resolve_engine
from ..errors import EngineUnavailable, InternalError, InvalidParameter
from ..executor import check_dask_address, worker_count
from ..graph import Digraph, as_digraph
from ..pairs import shrink_pair
from ..properties import QUANTITIES, Property, Quantity, RRobust, make_property, quantity
from ..result import Bound, Measurement, Result, Verdict

__all__ = ["Checked", "check", "labelled", "verify", "decide", "optimize", "optimize_indices", "parallel_for", "certified", "prepare_certify",
           "certified_measurement"]

_VERDICTS = {"violation": Verdict.FAILS, "none": Verdict.HOLDS, "limit": Verdict.UNKNOWN}


def _shrunk(D: Digraph, prop: Property, witness: Any, deadline: Deadline | None = None) -> Any:
    """A re-checked counterexample to ``prop`` no larger than ``witness`` (pairs only; others unchanged),
    shrunk within ``deadline`` (not at all once it passed)."""
    if not witness or "S1" not in witness or "S2" not in witness:
        return witness
    S1, S2 = shrink_pair(D, prop, witness["S1"], witness["S2"], deadline=deadline)
    smaller = {**witness, "S1": S1, "S2": S2}
    prop.check(D, "violation", smaller)
    return smaller


@dataclass(frozen=True)
class Checked:
    """The index-level answer of :func:`check`: re-checked, and shrunk where asked.

    ``status`` is ``violation`` (``witness`` is a counterexample, node
    indices), ``none`` (proved; ``witness`` may hold a proof object) or
    ``limit``. :func:`decide` turns it into a labelled :class:`Result` at the
    edge; measure, repair and leader design keep the indices.
    """

    status: str
    witness: Mapping[str, Any] | None
    engine: str
    seconds: float
    stats: Mapping[str, Any]

    @property
    def holds(self) -> bool:
        return self.status == "none"

    @property
    def fails(self) -> bool:
        return self.status == "violation"


def check(D: Digraph, prop: Property, deadline: Deadline | None = None, *, engine: str = "auto",
          shrink: bool = True, parallel: Parallel | None = None) -> Checked:
    """Decide a validated property on ``D`` by node index: run the engine, re-check its answer, shrink it.

    The one place an engine's answer is re-checked (:meth:`Property.check`,
    by the definitions) and a pair counterexample shrunk (module docstring;
    not with ``shrink=False``). ``parallel`` as for :func:`decide`.
    """
    chosen = resolve_engine(engine, D, prop)
    if engine == "auto" and type(prop) not in chosen.parallel:
        parallel = None  # auto splits where its engine can (not on small graphs, where exhaustive is faster)
    deadline = deadline or Deadline(None)
    start = deadline.elapsed()
    search = chosen.decide(D, prop, deadline, parallel)
    seconds = deadline.elapsed() - start
    prop.check(D, search.status, search.witness)
    witness = search.witness
    if search.status == "violation" and shrink:
        witness = _shrunk(D, prop, witness, deadline)
    return Checked(search.status, witness, search.engine or chosen.name, seconds, dict(search.stats))


def decide(D: Digraph, prop: Property, engine: str = "auto", time_limit: float | None = None, *,
           deadline: Deadline | None = None, shrink: bool = True, parallel: Parallel | None = None) -> Result:
    """Decide a validated property on ``D``; see :func:`verify`.

    :func:`check`, with its answer by label. ``deadline`` (a running
    :class:`~robustcheck.engines.base.Deadline`) may replace ``time_limit``.
    A pair counterexample is shrunk (module docstring) unless ``shrink`` is
    false. ``parallel`` lets an engine that can (pb, and the portfolio of
    ``auto``) split its proof into cubes on local worker processes or a Dask
    cluster.
    """
    if deadline is not None and time_limit is not None:
        raise InvalidParameter("give time_limit or deadline, not both")
    answer = check(D, prop, deadline or Deadline(time_limit), engine=engine, shrink=shrink, parallel=parallel)
    return labelled(D, prop, answer)


def labelled(D: Digraph, prop: Property, answer: Checked) -> Result:
    """The :class:`Result` of :func:`check`'s answer: the edge where indices become labels."""
    return Result(
        property=prop.name,
        params=prop.params(D),
        verdict=_VERDICTS[answer.status],
        certificate=prop.certificate(D, answer.status, answer.witness),
        engine=answer.engine,
        seconds=answer.seconds,
        graph=D.summary(),
        stats=dict(answer.stats),
    ).with_graph(D)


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
    certify: bool | str | os.PathLike = False,
    certify_time_limit: float | None = None,
    graph_name: str | None = None,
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
    certify
        Certify a ``holds`` (docs/definitions.md, *Certified holds*): for
        r-robust and rs-robust a DRAT proof of the plain CNF, checked by
        dratify (the ``certify`` extra) and drat-trim where on PATH, written
        into this directory (``True``: a temporary one, removed afterwards);
        for strong and tlf an order certificate checked by the definitions
        module. The record is ``result.certification``; a certification that
        fails or runs out of ``certify_time_limit`` says ``certified: false``
        with the reason and never changes the verdict. ``graph_name`` names
        the proof files.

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
    if certify is not False:
        prepare_certify(prop, certify)
    result = decide(D, prop, engine=engine, time_limit=time_limit, parallel=parallel_for(workers, dask))
    if certify is False:
        return result
    return certified(D, prop, result, None if certify is True else certify, certify_time_limit, graph_name)


def prepare_certify(prop: Property, directory: bool | str | os.PathLike) -> None:
    """Refuse certification before the search when it cannot be done: no checker installed, no such directory."""
    # robustcheck.certify (hashlib, tempfile, the proof checker's glue) is loaded only when a proof is asked for.
    from ..certify.core import certifiable
    from ..certify.prove import require_checker

    if certifiable(prop):
        require_checker()
    if not isinstance(directory, bool) and not os.path.isdir(directory):
        raise InvalidParameter(f"{os.fspath(directory)}: the certify directory does not exist (create it first)")


def certified(D: Digraph, prop: Property, result: Result, directory: str | os.PathLike | None,
              time_limit: float | None = None, graph_name: str | None = None) -> Result:
    """``result`` with its certification record when it is a ``holds`` (others are returned unchanged)."""
    if not result.holds:
        return result
    from ..certify.core import certification

    record = certification(D, prop, directory, graph_name=graph_name, time_limit=time_limit)
    return result if record is None else dataclasses.replace(result, certification=record)


def parallel_for(workers: int | None, dask: str | None) -> Parallel | None:
    """The :class:`~robustcheck.engines.base.Parallel` of ``workers``/``dask``, or None for neither.

    ``workers`` is capped at the cores this process may use
    (:func:`robustcheck.executor.worker_count`); ``dask`` must be a scheduler
    address (:func:`robustcheck.executor.check_dask_address`).
    """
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


#: The share of a time limit that the question "is D r-robust?" may take before an s*(r) search.
R_ROBUST_SHARE = 0.5


def _r_robust_first(D: Digraph, engine: str, r: int, deadline: Deadline, parallel: Parallel | None
                    ) -> tuple[int, Extremum | None]:
    """Before s*(r) under a time limit: decide r-robustness, the level s = 1 (docs/definitions.md,
    *(r,s) versus r*, 3), with at most :data:`R_ROBUST_SHARE` of the time left.

    Returns (the proved lower bound on s*(r), and the exact answer when D is
    not r-robust: s*(r) = 0 with the re-checked pair). The optimizers that
    descend from s = n ask this question last, so a limit used to leave
    lower = 0 even where r-robustness is quick to prove.
    """
    prop = RRobust(r=r)
    try:
        chosen = resolve_engine(engine, D, prop)
    except EngineUnavailable:  # an engine that decides (r,s) but not r: its optimizer asks, as before
        return 0, None
    if engine == "auto" and RRobust not in chosen.parallel:
        parallel = None
    remaining = deadline.remaining()
    cap = None if remaining is None else R_ROBUST_SHARE * remaining
    search = chosen.decide(D, prop, Deadline(cap), parallel)
    prop.check(D, search.status, search.witness)
    if search.status == "none":
        return 1, None
    if search.status == "violation":
        return 0, Extremum(0, 0, search.witness, {"r_robust": "violation"}, engine=search.engine or chosen.name)
    return 0, None


def optimize_indices(D: Digraph, name: str, *, engine: str = "auto", deadline: Deadline | None = None,
                     shrink: bool = True, parallel: Parallel | None = None, lower: int | None = None,
                     **fixed: Any) -> Bound:
    """:func:`optimize` with its fixed parameters already validated (``leaders`` as node indices).

    The pair witness one level up is shrunk (module docstring) unless ``shrink`` is false;
    ``parallel`` as for :func:`decide`.

    ``lower``: a lower bound the caller proved. No bound returned is weaker
    than what is proved in the call: the lower end is at least ``lower``
    whatever the engine's optimizer reports (which gets ``lower`` too where
    it can use it), and for s*(r) under a time limit without ``lower``,
    r-robustness (s*(r) >= 1) is decided first, so that a limit in the
    optimizer's descent from s = n cannot leave lower = 0 where it was
    provable.
    """
    q = quantity(name)
    deadline = deadline or Deadline(None)
    chosen = resolve_engine(engine, D, q.property)
    if engine == "auto" and q.name not in chosen.parallel:
        parallel = None  # as in decide
    maximum = q.maximum(D.n)
    proved = q.minimum if lower is None else max(q.minimum, lower)
    start = deadline.elapsed()
    ext: Extremum | None = None
    if (q.name == "s" and proved < 1 and fixed.get("r", 0) >= 1 and D.n >= 2
            and deadline.remaining() is not None):
        proved, ext = _r_robust_first(D, engine, fixed["r"], deadline, parallel)
    if ext is not None:
        pass  # not r-robust: s*(r) = 0, with its pair
    elif q.name in chosen.optimizers:
        ext = chosen.optimize(q.name, D, deadline, parallel, lower=proved if proved > q.minimum else None, **fixed)
    else:
        ext = _bisect(D, chosen.name, q, deadline, proved, maximum, fixed, parallel)
    if ext.lower < proved:
        if ext.upper < proved:
            raise InternalError(f"engine {chosen.name} bounded {q.name} by {ext.upper}, below the proved {proved}")
        ext = replace(ext, lower=proved)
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


def certified_measurement(D: Digraph, m: Measurement, directory: str | os.PathLike | None,
                          time_limit: float | None = None, graph_name: str | None = None) -> Measurement:
    """``m`` with the lower bounds of r(D) and s*(r(D)) certified by DRAT proofs (``measure --certify DIR``).

    r(D) >= L is the statement "D is L-robust"; s*(r) >= L (r = r(D) when it is
    exact) is "D is (r, L)-robust". A lower bound of 0 for s says nothing that
    needs a proof and is left alone; so is s when r(D) is only bounded. The
    counterexamples above the values are re-checked as always.
    """
    values = dict(m.values)
    targets: list[tuple[str, dict[str, Any]]] = []
    if "r" in values:
        targets.append(("r", {"r": values["r"].lower}))
    if "s" in values and values["s"].lower >= 1 and "r" in values and values["r"].exact:
        targets.append(("s", {"r": values["r"].lower, "s": values["s"].lower}))
    from ..certify.core import certify

    for key, params in targets:
        prop = QUANTITIES[key].property.build(D, **params)  # r: D is L-robust; s: D is (r, L)-robust
        record = certify(D, prop, directory, graph_name=graph_name, time_limit=time_limit)
        values[key] = dataclasses.replace(values[key], certification={**record, "params": params})
    return dataclasses.replace(m, values=values)
