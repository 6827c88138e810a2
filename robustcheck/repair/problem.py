"""The repair problem by node index: the digraph, the arcs that may be added, their costs.

Conventions (docs/definitions.md, *Graphs*): an arc ``(j, i)`` is j -> i,
agent i receives j, and ``V_i`` is the set of in-neighbours of i. Everything
here works on node indices; labels appear only in :mod:`.result`.

A *repair* of D for a property P is a set A of candidate arcs, none of them
already in D, such that D + A has P. Its cost is the sum of the arcs' costs
(1 each unless costs are given). All four properties are monotone under
adding arcs (docs/definitions.md, *Monotonicity*; the proof for repairs is
in :mod:`robustcheck.repair`): every counterexample of D + A is one of D.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping

from ..errors import EngineUnavailable, InvalidParameter
from ..graph import Digraph

__all__ = ["Arc", "Problem", "with_arcs", "MAX_LISTED_ARCS"]

#: An arc by index: (j, i) is j -> i.
Arc = tuple[int, int]

#: The most candidate arcs a repair lists (each one a Python tuple, a cost and a solver variable:
#: about 1 KB in all, so some 2 GB here). Beyond it :attr:`Problem.arcs` refuses before listing any.
MAX_LISTED_ARCS = 2_000_000


def with_arcs(D: Digraph, arcs: Iterable[Arc]) -> Digraph:
    """D plus the arcs ``(j, i)``, with D's labels (index arithmetic only; O(n + |arcs|)).

    Unchanged nodes share D's frozensets. The result is directed whenever an
    arc was added (a single arc makes a symmetric graph asymmetric); with no
    arcs, D itself is returned.
    """
    added: dict[int, set[int]] = {}
    for j, i in arcs:
        if i != j and j not in D.in_neighbors[i]:
            added.setdefault(i, set()).add(j)
    if not added:
        return D
    incoming = list(D.in_neighbors)
    for i, sources in added.items():
        incoming[i] = incoming[i] | sources
    return Digraph(labels=D.labels, in_neighbors=tuple(incoming), directed=True)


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

    With ``candidates=None`` and unit costs the arcs are never listed unless
    asked for (:attr:`arcs`), so the greedy repair runs on graphs of any size.
    """

    def __init__(self, D: Digraph, candidates: Iterable[Arc] | None = None,
                 cost: Mapping[Arc, float] | None = None) -> None:
        self.D = D
        self.n = D.n
        self.base = D.in_neighbors
        self.all_candidates = candidates is None
        self._arcs: list[Arc] | None = None
        if candidates is not None:
            self._arcs = sorted({(j, i) for j, i in candidates if j != i and j not in self.base[i]})
        given = {a: float(c) for a, c in (cost or {}).items()}
        if any(not math.isfinite(c) or c < 0 for c in given.values()):
            raise InvalidParameter("arc costs must be finite and nonnegative")
        self._given = given
        self._cost: dict[Arc, float] | None = None
        self._cand_in: list[list[tuple[float, int]]] | None = None
        values = given.values() if self._arcs is None else [given.get(a, 1.0) for a in self._arcs]
        self.uniform = all(c == 1.0 for c in values)
        self.integral = all(float(c).is_integer() for c in values)

    @property
    def count(self) -> int:
        """How many candidate arcs there are (counted, not listed)."""
        if self._arcs is not None:
            return len(self._arcs)
        return self.n * (self.n - 1) - sum(len(s) for s in self.base)

    def check_listable(self) -> None:
        """Refuse, before any work, a repair that would list more than :data:`MAX_LISTED_ARCS` arcs.

        Raises
        ------
        EngineUnavailable
            When every arc not in D is a candidate and there are too many.
        """
        if self._arcs is None and self.count > MAX_LISTED_ARCS:
            raise EngineUnavailable(f"this repair would consider all {self.count:,} arcs not in the graph, more "
                                    f"than the {MAX_LISTED_ARCS:,} it can list in bounded memory: name the "
                                    "candidate arcs that may be added")

    @property
    def arcs(self) -> list[Arc]:
        """Every candidate arc; with every arc allowed this lists all n(n-1) - m of them
        (:meth:`check_listable` first)."""
        if self._arcs is None:
            self.check_listable()
            n, base = self.n, self.base
            self._arcs = [(j, i) for i in range(n) for j in range(n) if j != i and j not in base[i]]
        return self._arcs

    @property
    def cost(self) -> dict[Arc, float]:
        """Cost of every candidate arc."""
        if self._cost is None:
            self._cost = {a: self._given.get(a, 1.0) for a in self.arcs}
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
            for (j, i), c in self.cost.items():
                rows[i].append((c, j))
            for row in rows:
                row.sort()
            self._cand_in = rows
        return self._cand_in

    def arc_cost(self, arc: Arc) -> float:
        return self._given.get(arc, 1.0)

    def total(self, arcs: Iterable[Arc]) -> float:
        get = self._given.get
        return float(sum(get(a, 1.0) for a in arcs))

    def cheapest_into(self, i: int, need: int, allowed: Callable[[int], bool],
                      exclude: set[Arc] | frozenset[Arc] = frozenset()) -> tuple[float, list[Arc]] | None:
        """The ``need`` cheapest candidate arcs j -> i with ``allowed(j)``, not in ``exclude``.

        ``(0, [])`` when ``need <= 0``; None when there are too few.
        """
        if need <= 0:
            return 0.0, []
        chosen: list[Arc] = []
        total = 0.0
        for c, j in self.cand_in[i]:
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
