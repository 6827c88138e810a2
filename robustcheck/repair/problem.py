"""The repair problem by node index: the digraph, the arcs that may be added, their costs.

Conventions (docs/definitions.md, *Graphs*): an arc ``(j, i)`` is j -> i,
agent i receives j, and ``V_i`` is the set of in-neighbours of i. Everything
here works on node indices; labels appear only in :mod:`.result`.

A *repair* of D for a property P is a set A of candidate arcs, none of them
already in D, such that D + A has P. Its cost is the sum of the arcs' costs
(1 each unless costs are given).

An *undirected* repair (docs/definitions.md, *Repair*) adds edges: the
candidates are unordered pairs {u, v}, a chosen pair adds both arcs u -> v
and v -> u, and it costs its cost once. By index, the candidate arcs are
closed under reversal (:meth:`Problem.twin`), every arc set the search
builds is closed (:meth:`Problem.close`), and an edge's cost sits on its arc
(min, max): :meth:`Problem.arc_cost` of the reverse arc is 0, so every sum
of arc costs (:meth:`Problem.total`, the masters' objectives) counts each
edge once. The masters give an arc and its twin one shared variable. All four properties are monotone under
adding arcs (docs/definitions.md, *Monotonicity*; the proof for repairs is
in :mod:`robustcheck.repair`): every counterexample of D + A is one of D.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping

from ..errors import InvalidParameter
from ..graph import Digraph

__all__ = ["Arc", "Problem", "with_arcs"]

#: An arc by index: (j, i) is j -> i.
Arc = tuple[int, int]


def with_arcs(D: Digraph, arcs: Iterable[Arc], *, undirected: bool = False) -> Digraph:
    """D plus the arcs ``(j, i)``, with D's labels (index arithmetic only; O(n + |arcs|)).

    Unchanged nodes share D's frozensets. The result is directed whenever an
    arc was added (a single arc makes a symmetric graph asymmetric), unless
    ``undirected``: then each arc is added with its reverse and a symmetric
    D stays undirected. With no arcs, D itself is returned.
    """
    if undirected:
        arcs = [a for j, i in arcs for a in ((j, i), (i, j))]
    added: dict[int, set[int]] = {}
    for j, i in arcs:
        if i != j and j not in D.in_neighbors[i]:
            added.setdefault(i, set()).add(j)
    if not added:
        return D
    incoming = list(D.in_neighbors)
    for i, sources in added.items():
        incoming[i] = incoming[i] | sources
    return Digraph(labels=D.labels, in_neighbors=tuple(incoming), directed=not (undirected and not D.directed))


class Problem:
    """The digraph, the candidate arcs and their costs, by index.

    Parameters
    ----------
    D
        The digraph to repair.
    candidates
        Arcs ``(j, i)`` that may be added; None means every arc not in D
        (self-loops never). Arcs already in D and self-loops are dropped.
    cost
        ``{(j, i): cost}`` (default 1 for every arc not named); finite and
        nonnegative.
    undirected
        Add edges (module notes): the candidates are closed under reversal,
        and ``cost`` is read for the arc (min, max) of each pair.

    With ``candidates=None`` and unit costs the arcs are never listed unless
    asked for (:attr:`arcs`), so the greedy repair runs on graphs of any size.
    """

    def __init__(self, D: Digraph, candidates: Iterable[Arc] | None = None,
                 cost: Mapping[Arc, float] | None = None, *, undirected: bool = False) -> None:
        self.D = D
        self.n = D.n
        self.base = D.in_neighbors
        self.undirected = undirected
        self.all_candidates = candidates is None
        self._arcs: list[Arc] | None = None
        if candidates is not None:
            wanted = {(j, i) for j, i in candidates if j != i and j not in self.base[i]}
            if undirected:
                wanted = {a for j, i in wanted for a in ((j, i), (i, j)) if a[0] not in self.base[a[1]]}
            self._arcs = sorted(wanted)
        given = {a: float(c) for a, c in (cost or {}).items()}
        if undirected:  # an edge's cost on its arc (min, max); its twin costs 0
            given = {(min(a), max(a)): c for a, c in given.items()}
            given.update({(i, j): 0.0 for j, i in list(given) if i != j})
        if any(not math.isfinite(c) or c < 0 for c in given.values()):
            raise InvalidParameter("arc costs must be finite and nonnegative")
        self._given = given
        self._cost: dict[Arc, float] | None = None
        self._cand_in: list[list[tuple[float, int]]] | None = None
        values = [self.arc_cost(a) for a in (given if self._arcs is None else self._arcs)
                  if not (undirected and a[0] > a[1])]
        self.uniform = all(c == 1.0 for c in values)
        self.integral = all(float(c).is_integer() for c in values)

    @property
    def arcs(self) -> list[Arc]:
        """Every candidate arc; with every arc allowed this lists all n(n-1) - m of them."""
        if self._arcs is None:
            n, base = self.n, self.base
            self._arcs = [(j, i) for i in range(n) for j in range(n) if j != i and j not in base[i]]
        return self._arcs

    @property
    def cost(self) -> dict[Arc, float]:
        """Cost of every candidate arc."""
        if self._cost is None:
            self._cost = {a: self.arc_cost(a) for a in self.arcs}
        return self._cost

    @property
    def implicit_unit(self) -> bool:
        """Every missing arc allowed at cost 1: counts can replace arc lists."""
        return self.all_candidates and self.uniform

    @property
    def cand_in(self) -> list[list[tuple[float, int]]]:
        """``cand_in[i]``: the candidate sources j of i as ``(cost, j)``, cheapest first."""
        if self._cand_in is None:
            rows: list[list[tuple[float, int]]] = [[] for _ in range(self.n)]
            for j, i in self.cost:
                rows[i].append((self.edge_cost((j, i)), j))
            for row in rows:
                row.sort()
            self._cand_in = rows
        return self._cand_in

    def arc_cost(self, arc: Arc) -> float:
        """The cost of adding ``arc``; in an undirected problem, the edge's cost on (min, max), 0 on (max, min)."""
        if self.undirected and arc[0] > arc[1]:
            return 0.0
        return self._given.get(arc, 1.0)

    def edge_cost(self, arc: Arc) -> float:
        """What adding ``arc`` costs: its own cost, or (undirected) the cost of its edge."""
        return self.arc_cost((min(arc), max(arc)) if self.undirected else arc)

    def twin(self, arc: Arc) -> Arc | None:
        """The reverse arc that an undirected repair adds with ``arc``; None in a directed problem."""
        return (arc[1], arc[0]) if self.undirected else None

    def close(self, arcs: Iterable[Arc]) -> set[Arc]:
        """``arcs`` with every twin: the arcs that choosing them adds."""
        out = set(arcs)
        if self.undirected:
            out |= {(i, j) for j, i in out}
        return out

    def without(self, arcs: Iterable[Arc], arc: Arc) -> set[Arc]:
        """``arcs`` less ``arc`` (and its twin): the choice with that arc (edge) not taken."""
        twin = self.twin(arc)
        return {a for a in arcs if a != arc and a != twin}

    def total(self, arcs: Iterable[Arc]) -> float:
        """The cost of the arcs: each edge of an undirected problem once."""
        cost = self.arc_cost
        return float(sum(cost(a) for a in (self.close(arcs) if self.undirected else arcs)))

    def cheapest_into(self, i: int, need: int, allowed: Callable[[int], bool],
                      exclude: set[Arc] | frozenset[Arc] = frozenset()) -> tuple[float, list[Arc]] | None:
        """The ``need`` cheapest candidate arcs j -> i with ``allowed(j)``, not in ``exclude``.

        ``(0, [])`` when ``need <= 0``; None when there are too few.
        """
        if need <= 0:
            return 0.0, []
        chosen: list[Arc] = []
        total = 0.0
        for c, j in self.cand_in[i]:  # (an undirected problem: arcs at the cost of their edges)
            if allowed(j) and (j, i) not in exclude:
                chosen.append((j, i))
                total += c
                if len(chosen) == need:
                    return total, chosen
        return None

    def round_lower(self, value: float) -> float:
        """A solver's proved lower bound, rounded up when every cost is an integer."""
        if self.integral:
            return float(max(0, math.ceil(value - 1e-6)))
        return max(0.0, value - 1e-6 * max(1.0, abs(value)))
