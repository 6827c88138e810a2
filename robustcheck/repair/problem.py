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
from fractions import Fraction

from ..errors import EngineUnavailable, InvalidParameter
from ..graph import Digraph

__all__ = ["Arc", "Problem", "with_arcs", "cost_value", "exact_cost", "scale_costs", "UNITS_MAX", "COST_MAX", "MAX_LISTED_ARCS"]

#: The largest cost an arc or a leader may have: sums of many such costs stay far from overflow, and
#: whole-number costs up to it are exact in a double.
COST_MAX = 1e15

#: The largest cost in units after exact scaling (:func:`scale_costs`); far below 2**53, so that
#: sums of up to millions of such integers stay exact in a double and a solver sees moderate numbers.
UNITS_MAX = 10**12

#: An arc by index: (j, i) is j -> i.
Arc = tuple[int, int]

#: The most candidate arcs a repair lists (each one a Python tuple, a cost and a solver variable:
#: about 1 KB in all, so some 2 GB here). Beyond it :attr:`Problem.arcs` refuses before listing any.
MAX_LISTED_ARCS = 2_000_000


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


def cost_value(value: object) -> float:
    """A cost as a float: a number (not a bool), finite, at least 0 and at most :data:`COST_MAX`.

    The one check of every cost (candidate files, the API's candidates and
    leader costs, :class:`Problem`); the message says what is wrong with it
    (the caller names where it came from).

    Raises
    ------
    InvalidParameter
        For anything else: text, None, a bool, NaN, an infinity, a negative
        number, or one too large (``10**400`` included).
    """
    if isinstance(value, bool) or not isinstance(value, (int, float, Fraction, str)):
        raise InvalidParameter(f"the cost {_shown(value)} is not a number")
    try:
        cost = float(value)
    except OverflowError:
        raise InvalidParameter(f"the cost {_shown(value)} is larger than {COST_MAX:g}, the most allowed") from None
    except ValueError:
        raise InvalidParameter(f"the cost {_shown(value)} is not a number") from None
    if not math.isfinite(cost) or cost < 0:
        raise InvalidParameter(f"the cost {_shown(value)} is not allowed: costs must be finite and >= 0")
    if cost > COST_MAX:
        raise InvalidParameter(f"the cost {_shown(value)} is larger than {COST_MAX:g}, the most allowed")
    return cost


def _shown(value: object, limit: int = 24) -> str:
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 64:
        return f"an integer of {value.bit_length()} bits"
    text = repr(value)
    return text if len(text) <= limit else f"{text[:limit]}… ({len(text)} characters)"


def exact_cost(value: float) -> Fraction:
    """The cost as an exact fraction: the decimal that ``repr`` writes for the float (``5e-09`` is
    5/10**9, not the binary fraction nearest to it), which is the number the user wrote."""
    return Fraction(repr(float(value)))


def scale_costs(costs: Iterable[float]) -> tuple[Fraction, dict[float, int]]:
    """``(unit, units)``: every cost c is exactly ``units[c] * unit``, the units are integers with no
    common factor, and the largest is at most :data:`UNITS_MAX`.

    The common denominator of the exact fractions (:func:`exact_cost`) makes
    them integers; dividing by their greatest common divisor makes them as
    small as exact scaling allows (``5e-09, 3e-09, 1e-09`` become 5, 3, 1, and
    so do ``5000, 3000, 1000``). Solvers then see only these integers, so no
    tolerance of theirs (HiGHS's ``mip_abs_gap`` is 1e-6) can be larger than
    the difference between two repairs.

    Raises
    ------
    InvalidParameter
        When the largest unit exceeds :data:`UNITS_MAX` (costs whose ratio
        needs more than 12 significant digits).
    """
    values = sorted(set(costs))
    fractions = {c: exact_cost(c) for c in values}
    denominator = 1
    for q in fractions.values():
        denominator = denominator * q.denominator // math.gcd(denominator, q.denominator)
    numerators = {c: int(q * denominator) for c, q in fractions.items()}
    common = 0
    for v in numerators.values():
        common = math.gcd(common, v)
    common = common or 1
    units = {c: v // common for c, v in numerators.items()}
    largest = max(units.values(), default=0)
    if largest > UNITS_MAX:
        low = min((c for c in values if c > 0), default=0.0)
        raise InvalidParameter(f"the arc costs cannot be scaled exactly to integers of at most 10^12 (the costs "
                               f"{low!r} and {max(values)!r} need {largest} units); give costs with fewer "
                               "significant digits")
    return Fraction(common, denominator), units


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
        given = {a: cost_value(c) for a, c in (cost or {}).items()}
        if undirected:  # an edge's cost on its arc (min, max); its twin costs 0
            given = {(min(a), max(a)): c for a, c in given.items()}
            given.update({(i, j): 0.0 for j, i in list(given) if i != j})
        self._given = given
        self._cost: dict[Arc, float] | None = None
        self._cand_in: list[list[tuple[float, int]]] | None = None
        values = [self.arc_cost(a) for a in (given if self._arcs is None else self._arcs)
                  if not (undirected and a[0] > a[1])]
        if self._arcs is None or not values:
            values.append(1.0)  # the default cost of arcs not named
        self.uniform = all(c == 1.0 for c in values)
        #: Every cost is ``units * unit`` exactly, the units whole numbers (:func:`scale_costs`).
        self.unit, self._units = scale_costs(values + [0.0] if undirected else values)  # (a twin costs 0)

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

    def arc_units(self, arc: Arc) -> int:
        """The arc's cost in units (:func:`scale_costs`): ``arc_cost = arc_units * unit`` exactly (in an
        undirected problem the edge's units on its arc (min, max), 0 on its twin)."""
        return self._units[self.arc_cost(arc)]

    def total_units(self, arcs: Iterable[Arc]) -> int:
        """The exact cost of ``arcs`` in units: each edge of an undirected problem once."""
        units, cost = self._units, self.arc_cost
        return sum(units[cost(a)] for a in (self.close(arcs) if self.undirected else arcs))

    def cost_of_units(self, units: int) -> float:
        """A cost in units as a number (exact arithmetic, then the nearest float)."""
        return float(units * self.unit)

    def total(self, arcs: Iterable[Arc]) -> float:
        """The cost of ``arcs``: the exact sum (in units), as the nearest float; each edge of an
        undirected problem once."""
        return self.cost_of_units(self.total_units(arcs))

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
