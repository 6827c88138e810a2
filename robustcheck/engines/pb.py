"""The ``pb`` engine: counterexamples as pseudo-Boolean constraints, decided by Exact.

Exact (https://gitlab.com/nonfiction-software/exact, PyPI ``exact``) is a
cutting-planes pseudo-Boolean solver. It is licensed under the AGPL-3.0, so
it is an optional extra (``pip install 'robustcheck-verifier[pb]'``), imported only
inside :mod:`robustcheck.engines.solvers`; without it this engine is
unavailable and nothing else changes.

Encoding
--------
One 0/1 variable per (set, node): ``x{i}`` is "node i is in S1", ``y{i}``
"node i is in S2". Every counting condition of docs/definitions.md,
*Reachability and robustness*, is one linear constraint; there are no
auxiliary counters (the SAT engine needs a totalizer per node and side).

* disjoint ``x_i + y_i <= 1``; nonempty ``Σ x >= 1``, ``Σ y >= 1``;
* level t, "neither set is (t+1)-reachable" (every member has at most t
  in-neighbours outside its set), for each i with d_i > t and each side:
  ``Σ_{j ∈ V_i} x_j >= (d_i - t)·x_i`` (and the same with y);
* (r,s): ``u{i}`` / ``v{i}`` over-approximate X_{S1}^r / X_{S2}^r: a member
  outside X has at most r-1 outside in-neighbours,
  ``Σ_{j ∈ V_i} x_j >= (d_i - r + 1)·(x_i - u_i)``, ``u_i <= x_i``;
  ``Σ u <= Σ x - 1`` (S1 is not fully r-reachable: (a) fails), the same for
  S2 ((b) fails), and ``Σ u + Σ v <= s - 1`` ((c) fails). Nodes with
  d_i < r never reach and get no ``u``/``v``.

Constraints that hold without loss of generality (docs/definitions.md,
*Symmetry constraints*; each removes only solutions that have an equivalent
image, and the tests compare every combination with the exhaustive engine):

* ``sym="first"`` (1, swap): the smallest node of S1 ∪ S2 lies in S1,
  ``y_i <= Σ_{j<i} x_j``; ``sym="size"``: |S1| <= |S2| instead; ``None``: off.
* ``rotation`` (2): on a circulant, recognised in any node order by
  :func:`robustcheck.theorems.recognise_circulant`, the model lists the nodes
  in the cyclic order and requires ``x_0 = 1``.
* ``reflection`` (4): on an undirected circulant the reflection p -> -p of
  the cyclic order fixes position 0; one lexicographic step
  ``2x_1 + y_1 >= 2x_{n-1} + y_{n-1}``.
* ``lex`` (5): on a circulant, one pair per orbit of its rotations, its
  reflections (undirected) and the swap of S1 and S2: the lex-leader
  clauses of :mod:`robustcheck.engines.symmetry`, each written as "at least
  one literal true". Not with ``sym="size"``.
* ``maximality`` (3): a node outside both sets has at least t+1
  in-neighbours outside each set (r-robust) or at least r ((r,s)).

``implied_size`` ((r,s) only, off by default) is not a WLOG constraint but
an implied one (docs/definitions.md, *Implied sizes*): every solution of
the model already meets it, so it removes none. A member i with
x_i - u_i = 1 has at least d_i - r + 1 in-neighbours in S1, so
``Σ x >= (d_i - r + 2)(x_i - u_i)`` (the same for S2), and two such members
i in S1, j in S2 with (d_i - r + 2) + (d_j - r + 2) > n cannot coexist.

Node order: the symmetry break and Exact's variable order follow the model's
node order, so a non-circulant is relabelled by decreasing in-degree
(``order="deg-desc"``; stable, so regular graphs keep their order). Witnesses
are mapped back to the caller's indices.

The defaults (:data:`DEFAULTS`: "first", rotation, reflection, no
maximality, deg-desc, Exact's ``var-weight`` 0.5 from
:data:`~robustcheck.engines.solvers.PB_OPTIONS`) were chosen by measurement
(reports/pb.md): on the final UNSAT level of dense G(n, p) the relabelling
and the option together need 2-4 times fewer conflicts than Exact's defaults
in node order; "first" beats "size" and no break by 1.4-1.8 times; rotation
saves 12 times on C_40(1..20); maximality is mixed and stays off.

Searches
--------
Decisions build one model for the level asked. r(D) descends from the best
of the cheap pairs (a least in-degree node against the rest, a bisection) or
a pair the caller gives (``start``), one fresh model per level (measured:
fewer conflicts at the final level than one solver carried through the SAT
levels); each answer's own value is the next bound, and the first UNSAT
proves the optimum. s*(r) descends over |X_S1^r| + |X_S2^r| on one model,
tightening the bound; its last question, "a pair with both X empty?", is
exactly "is D not r-robust?" (docs/definitions.md, *(r,s) versus r*, 3), so
it is asked of the pair model, which proves it much faster. A caller that
has proved r-robustness can pass ``lower=1`` and skip it.

Cubes: the final "no pair at level t" proof of a dense graph that is not a
circulant (arc density at least :data:`CUBE_DENSITY`, n >= :data:`CUBE_MIN_NODES`)
is solved as the prefix cubes of :mod:`robustcheck.engines.cubes` after a
short monolithic probe (which answers the easy SAT levels): fixing the first
(highest-degree) nodes is a branching Exact does not find itself, and the
same proof needed 0.5-0.6 times the CPU time of the monolithic solve on
G(36..50, 0.5) (reports/pb.md). On k-in graphs, circulants and SAT levels
cubes cost more, so those stay monolithic. ``parallel`` runs the cubes on
worker processes or a Dask cluster.

Time limits: solves run under :func:`robustcheck.engines.solvers.solve_pb`
(chunks of at most a second, a margin short of the deadline); a limit is
``limit``, never a guess.
"""

from __future__ import annotations

import time
from typing import Any

from ..graph import Digraph
from ..pairs import known, r_value, rs_value
from ..properties import RRobust, RSRobust
from . import cubes, define_engine
from .base import Deadline, Extremum, Parallel, Search, Status
from .pb_model import (
    CUBE_DENSITY,
    CUBE_MIN_NODES,
    DEFAULTS,
    PROBE_S,
    Options,
    Pair,
    PairModel,
    RSModel,
    uses_cubes,
)
from .sat.pairs import cheap_pairs

__all__ = ["ENGINE", "Options", "DEFAULTS", "PairModel", "RSModel", "decide_r_robust", "decide_rs_robust",
           "decide_level", "finish_level", "robustness", "s_star", "uses_cubes", "CUBE_DENSITY", "CUBE_MIN_NODES", "PROBE_S"]

ENGINE = define_engine("pb", "pseudo-Boolean search (Exact, AGPL-3.0, optional: pip install 'robustcheck-verifier[pb]'), "
                             "any size", requires=("exact",))


def _search(status: Status, pair: Pair | None, stats: dict[str, Any]) -> Search:
    witness = {"S1": pair[0], "S2": pair[1]} if pair else None
    return Search(status, witness, stats)


def decide_level(D: Digraph, t: int, deadline: Deadline, opts: Options = DEFAULTS,
                 parallel: Parallel | None = None) -> Search:
    """Is there a pair in which neither set is (t+1)-reachable? (``violation`` with it, or ``none``.)

    Monolithic, or (the density rule, or ``parallel``) a probe of
    :data:`PROBE_S` seconds and then the prefix cubes, on this solver or on
    ``parallel``'s workers.
    """
    if D.n < 2 or t < 0:
        return Search("none", stats={"solver_calls": 0})
    model = PairModel(D, t, opts)
    return finish_level(D, model, deadline, opts, parallel)


def finish_level(D: Digraph, model: PairModel, deadline: Deadline, opts: Options = DEFAULTS,
                 parallel: Parallel | None = None) -> Search:
    """Solve a built (possibly already partly solved) pair model, with cubes where they help."""
    split = (parallel is not None and parallel.splits) or uses_cubes(D, opts)
    started = time.perf_counter()
    remaining = deadline.remaining()
    probe = Deadline(opts.probe_s if remaining is None else min(opts.probe_s, remaining)) if split else deadline
    status, pair = model.solve(probe)
    stats: dict[str, Any] = {"level": model.t}
    if status != "limit" or not split or deadline.expired():
        return _search(status, pair, {**stats, **model.stats(), "seconds": round(time.perf_counter() - started, 3)})
    search = cubes.solve_cubes(D, cubes.Question("r", model.t), deadline, opts=opts, parallel=parallel, model=model)
    return Search(search.status, search.witness, {**stats, **model.stats(), **search.stats,
                                                  "seconds": round(time.perf_counter() - started, 3)})


def decide_r_robust(D: Digraph, prop: RRobust, deadline: Deadline, *, opts: Options = DEFAULTS,
                    parallel: Parallel | None = None) -> Search:
    if prop.r == 0 or D.n < 2:
        return Search("none", stats={"solver_calls": 0})  # 0-robust always; no pair when n = 1
    return decide_level(D, prop.r - 1, deadline, opts, parallel)


def decide_rs_robust(D: Digraph, prop: RSRobust, deadline: Deadline, *, opts: Options = DEFAULTS,
                     parallel: Parallel | None = None) -> Search:
    if prop.r == 0 or D.n < 2:
        return Search("none", stats={"solver_calls": 0})  # X_S^0 = S: (a) always holds
    if prop.s == 1:
        # (r,1)-robust is r-robust (docs/definitions.md, *(r,s) versus r*, 1), and a pair in which
        # neither set is r-reachable has X_S1^r = X_S2^r = ∅: a counterexample to (r,1) as well.
        return decide_level(D, prop.r - 1, deadline, opts, parallel)
    if parallel is not None and parallel.splits:
            return cubes.solve_cubes(D, cubes.Question("rs", prop.r, prop.s - 1), deadline, opts=opts,
                                 parallel=parallel)
    model = RSModel(D, prop.r, opts)
    model.bound(prop.s - 1)
    status, pair = model.solve(deadline)
    return _search(status, pair, model.stats())


# -- optimizers -----------------------------------------------------------------------------

def robustness(D: Digraph, deadline: Deadline, *, opts: Options = DEFAULTS, start: Pair | None = None,
               parallel: Parallel | None = None, trace: list | None = None) -> Extremum:
    """r(D) by a descent from the best cheap pair (or ``start``), one fresh model per level.

    ``trace`` (a list) receives (level, status, seconds) per level.
    """
    if D.n == 1:
        return Extremum(1, 1, None, {})
    pairs = cheap_pairs(D) + ([start] if start is not None else [])
    best = min(pairs, key=lambda p: known(r_value(D, *p)))
    upper, lower = known(r_value(D, *best)), 0
    calls, last = 0, {}
    while lower < upper:
        calls += 1
        began = time.perf_counter()
        search = decide_level(D, upper - 1, deadline, opts, parallel)
        last = dict(search.stats)
        if trace is not None:
            trace.append((upper - 1, search.status, round(time.perf_counter() - began, 3)))
        if search.status == "limit":
            break
        if search.status == "none":
            lower = upper  # no pair of value <= upper - 1: D is upper-robust
        else:
            assert search.witness is not None
            pair = (frozenset(search.witness["S1"]), frozenset(search.witness["S2"]))
            value = known(r_value(D, *pair))
            if value >= upper:
                raise AssertionError("the pb model returned a pair above its level: an encoding bug")
            best, upper = pair, value
    return Extremum(lower, upper, {"S1": best[0], "S2": best[1]}, {**last, "solver_calls": calls})


def s_star(D: Digraph, deadline: Deadline, r: int, *, lower: int = 0, opts: Options = DEFAULTS,
           parallel: Parallel | None = None, trace: list | None = None) -> Extremum:
    """s*(r): the least |X_S1^r| + |X_S2^r| over pairs with neither set fully r-reachable (n if none).

    ``lower``: a bound the caller proved. In particular s*(r) >= 1 exactly
    when D is r-robust (docs/definitions.md, *(r,s) versus r*, 3), so a
    caller that proved r-robustness may pass ``lower=1``; without it the
    search asks that question itself, of the pair model.
    """
    n = D.n
    if r == 0 or n < 2:
        return Extremum(n, n, None, {"solver_calls": 0})
    model = RSModel(D, r, opts)
    calls = 0
    best: Pair | None = None
    upper = n
    stats: dict[str, Any] = {}
    while lower < upper:
        calls += 1
        began = time.perf_counter()
        if best is not None and upper - 1 == 0:
            search = decide_level(D, r - 1, deadline, opts, parallel)  # |X1| + |X2| = 0: not r-robust
            status: Status = search.status
            pair = (frozenset(search.witness["S1"]), frozenset(search.witness["S2"])) if search.witness else None
            stats["r_robust_proof"] = {k: v for k, v in search.stats.items() if k in ("seconds", "cubes")}
        else:
            if best is not None:
                model.bound(upper - 1)
            status, pair = model.solve(deadline)
        if trace is not None:
            trace.append((upper - 1 if best is not None else None, status, round(time.perf_counter() - began, 3)))
        if status == "limit":
            break
        if status == "none":
            lower = upper
        else:
            assert pair is not None
            value = known(rs_value(D, r, *pair))
            if best is not None and value >= upper:
                raise AssertionError("the pb model returned a pair above its bound: an encoding bug")
            best, upper = pair, value
    if best is None and lower == upper == n:
        return Extremum(n, n, None, {**stats, "solver_calls": calls, **model.stats()})  # no pair at all
    if best is None:
        return Extremum(min(lower, n), n, None, {**stats, "solver_calls": calls, **model.stats()})
    return Extremum(min(lower, upper), upper, {"S1": best[0], "S2": best[1]},
                    {**stats, "solver_calls": calls, **model.stats()})


ENGINE.decider(RRobust, parallel=True)(decide_r_robust)
ENGINE.decider(RSRobust, parallel=True)(decide_rs_robust)
ENGINE.optimizer("r", parallel=True)(robustness)
ENGINE.optimizer("s", parallel=True, lower=True)(s_star)
