"""Circulant graphs and the window conditions of Theorems 3 and 4.

Usevitch & Panagou (ACC 2018), Theorem 3: a k-circulant digraph
C_n(1..k) (edges i -> i+a mod n, a = 1..k) is strongly (2F+1)-robust with
respect to the leader set L if some run P_L of consecutive agents (indices
mod n) has |P_L| <= k and |P_L ∩ L| >= 2F+1; it is TLF robust with parameter
F if some run has |P_L| <= k - F and |P_L ∩ L| >= F+1. Theorem 4 states the
same for undirected circulants C_n(±1..±k).

A circulant may be written with its nodes in any order: ``recognise_circulant(D,
relabel=True)`` finds a cyclic order, and :func:`in_cyclic_order` lists the
nodes in it, so that windows are runs of node indices again.

These are *sufficient* conditions. This module only recognises circulants and
evaluates the window conditions; whether the property really holds is for the
engines to decide (:func:`robustcheck.catalogue.sweep.compare_with_theorem`).
Circulants are built by :func:`robustcheck.families.circulant`.
"""

from __future__ import annotations

from collections.abc import Collection, Sequence
from dataclasses import dataclass

from .graph import Digraph

__all__ = ["Circulant", "Window", "recognise_circulant", "in_cyclic_order", "strong_window", "tlf_window"]


@dataclass(frozen=True)
class Circulant:
    """``kind`` is ``directed`` (C_n(1..k)) or ``undirected`` (C_n(±1..±k)).

    ``order`` is the cyclic order: ``order[p]`` is the index of the node at
    position p of the circulant, so the node at position p has in-neighbours
    at positions p-1, ..., p-k (directed) or p±1, ..., p±k (undirected), mod
    n. None means the node order itself. A recognised order always starts
    with node 0.
    """

    kind: str
    n: int
    k: int
    order: tuple[int, ...] | None = None

    @property
    def theorem(self) -> str:
        return "Theorem 3" if self.kind == "directed" else "Theorem 4"

    @property
    def positions(self) -> tuple[int, ...]:
        """``order``, or the node order 0..n-1 when the circulant is in node order."""
        return tuple(range(self.n)) if self.order is None else self.order

    @property
    def complete(self) -> bool:
        """K_n: C_n(1..n-1), which is also the undirected C_n(±1..±⌊n/2⌋)."""
        return self.kind == "directed" and self.k == self.n - 1


@dataclass(frozen=True)
class Window:
    """A run of consecutive node indices ``start, start+1, ...`` (mod n)."""

    start: int
    length: int
    leaders: int  # |P_L ∩ L|
    nodes: tuple[int, ...]


def _offsets(kind: str, n: int, k: int) -> list[int]:
    """The in-neighbour offsets: position p - a for a in the result."""
    if kind == "directed":
        return list(range(1, k + 1))
    return sorted({sign * a % n for a in range(1, k + 1) for sign in (1, -1)})


def _is_circulant(D: Digraph, kind: str, k: int, order: Sequence[int]) -> bool:
    """Whether the node at each position p has exactly the in-neighbours at positions p - offset."""
    n = D.n
    offsets = _offsets(kind, n, k)
    return all(D.in_neighbors[order[p]] == frozenset(order[(p - a) % n] for a in offsets) for p in range(n))


def _walk(successor: list[int], n: int) -> tuple[int, ...] | None:
    """Follow ``successor`` from node 0; the order if it is one cycle through all n nodes."""
    order = [0]
    seen = {0}
    for _ in range(n - 1):
        nxt = successor[order[-1]]
        if nxt in seen:
            return None
        order.append(nxt)
        seen.add(nxt)
    return tuple(order) if successor[order[-1]] == 0 else None


def _directed_order(D: Digraph) -> tuple[int, ...] | None:
    """The cyclic order of a C_n(1..k) with k <= n-2 under some relabelling, or None.

    In C_n(1..k), the successor p+1 of p is the one out-neighbour q of p with
    V_q ⊆ V_p ∪ {p}: V_{p+1} = {p, p-1, ..., p-k+1}, while for 2 <= j <= k
    V_{p+j} holds p+1, which is neither p nor in V_p = {p-1, ..., p-k}
    (p+1 = p-a needs a = n-1 > k). The caller checks the order found.
    """
    successor = []
    for v in range(D.n):
        own = D.in_neighbors[v] | {v}
        candidates = [q for q in D.out_neighbors[v] if D.in_neighbors[q] <= own]
        if len(candidates) != 1:
            return None
        successor.append(candidates[0])
    return _walk(successor, D.n)


def _undirected_order(D: Digraph, k: int) -> tuple[int, ...] | None:
    """The cyclic order of a C_n(±1..±k) with 2k <= n-2 under some relabelling, or None.

    With N[v] the closed neighbourhood (an arc of 2k+1 positions): for
    n >= 2k+3 the neighbours p±1 are exactly the neighbours q of p with
    |N[p] △ N[q]| = 2 (for q = p±j the arcs differ in min(j, n-2k-1)
    positions on each side), so these pairs form the Hamiltonian cycle of
    positions. For n = 2k+2 the graph is K_n minus a perfect matching
    (p and p+k+1 are the only non-adjacent pairs), and any order that puts
    each non-adjacent pair k+1 positions apart works. The caller checks the
    order found.
    """
    n = D.n
    if n == 2 * k + 2:
        everyone = frozenset(range(n))
        partner = []
        for v in range(n):
            missing = everyone - D.in_neighbors[v] - {v}
            if len(missing) != 1:
                return None
            partner.append(next(iter(missing)))
        order: list[int | None] = [None] * n
        free = iter(v for v in range(n))
        placed: set[int] = set()
        for p in range(k + 1):
            v = next(u for u in free if u not in placed)
            order[p], order[p + k + 1] = v, partner[v]
            placed.update((v, partner[v]))
        if len(placed) != n:
            return None
        return tuple(v for v in order if v is not None)
    closed = [D.in_neighbors[v] | {v} for v in range(n)]
    twins = []
    for v in range(n):
        pair = [q for q in D.in_neighbors[v] if len(closed[v] ^ closed[q]) == 2]
        if len(pair) != 2:
            return None
        twins.append(pair)
    # Walk the cycle of twins from node 0: always on to the twin we did not come from.
    walk = [0, twins[0][0]]
    while len(walk) < n:
        a, b = twins[walk[-1]]
        walk.append(b if a == walk[-2] else a)
    if len(set(walk)) != n or 0 not in twins[walk[-1]]:
        return None
    return tuple(walk)


def recognise_circulant(D: Digraph, *, relabel: bool = False) -> Circulant | None:
    """The circulant D is, under its node order (or, with ``relabel``, under any), or None.

    In node order, node i (0-based file position) must have exactly the
    in-neighbours {i-1, ..., i-k} (directed) or {i±1, ..., i±k} (undirected)
    mod n. With ``relabel`` a circulant whose nodes were written in any
    order is recognised too, and ``order`` gives its cyclic order (None when
    the node order already is one); the order found is checked against the
    definition, so a non-circulant is never accepted.

    K_n is both C_n(1..n-1) and C_n(±1..±⌊n/2⌋); it is reported as the
    directed C_n(1..n-1), because Theorem 3 with k = n-1 allows every window
    that Theorem 4 with k = ⌊n/2⌋ allows, and longer ones
    (docs/definitions.md, *Paper theorems*). Any order is a cyclic order of
    K_n.

    Examples
    --------
    >>> from robustcheck.families import circulant
    >>> recognise_circulant(circulant(5, 4, labels=range(5)))
    Circulant(kind='directed', n=5, k=4, order=None)
    >>> D = circulant(6, 2, labels=range(6))
    >>> shuffled = Digraph.from_edges([3, 0, 5, 1, 4, 2], [(D.labels[j], D.labels[i]) for j, i in D.arcs()])
    >>> recognise_circulant(shuffled) is None
    True
    >>> circ = recognise_circulant(shuffled, relabel=True)
    >>> circ.kind, circ.k, [shuffled.labels[i] for i in circ.order]
    ('directed', 2, [3, 4, 5, 0, 1, 2])
    """
    n = D.n
    if n < 2:
        return None
    degree = D.in_degrees[0]
    if degree < 1 or any(d != degree for d in D.in_degrees):
        return None
    if degree == n - 1:
        return Circulant("directed", n, n - 1)  # K_n, in every order
    symmetric = all(i in D.in_neighbors[j] for i in range(n) for j in D.in_neighbors[i])
    kind = "undirected" if symmetric else "directed"
    if symmetric and degree % 2:
        return None  # C_n(±1..±k) has in-degree 2k unless it is K_n
    k = degree // 2 if symmetric else degree
    if _is_circulant(D, kind, k, range(n)):
        return Circulant(kind, n, k)
    if not relabel or any(len(out) != degree for out in D.out_neighbors):
        return None
    order = _undirected_order(D, k) if symmetric else _directed_order(D)
    if order is None or not _is_circulant(D, kind, k, order):
        return None
    return Circulant(kind, n, k, order)


def in_cyclic_order(D: Digraph, circ: Circulant) -> Digraph:
    """D with its nodes listed in the circulant's cyclic order (labels and arcs unchanged).

    Under the new node order D is the circulant in node order, so the windows
    of Theorems 3 and 4 are runs of node indices.
    """
    if circ.order is None:
        return D
    position = {v: p for p, v in enumerate(circ.order)}
    return Digraph(labels=tuple(D.labels[v] for v in circ.order),
                   in_neighbors=tuple(frozenset(position[j] for j in D.in_neighbors[v]) for v in circ.order),
                   directed=D.directed)


def _best_window(n: int, leaders: Collection[int], max_length: int, needed: int) -> Window | None:
    """A run of at most ``max_length`` consecutive indices holding >= ``needed`` leaders.

    Returns the shortest such run (then the earliest start), or None. A run
    never wraps onto itself: its length is at most n.
    """
    max_length = min(max_length, n)
    if max_length < 1 or needed > max_length:
        return None
    L = set(leaders)
    best: Window | None = None
    for start in range(n):
        count = 0
        for length in range(1, max_length + 1):
            count += (start + length - 1) % n in L
            if count >= needed:
                if best is None or length < best.length:
                    best = Window(start, length, count, tuple((start + t) % n for t in range(length)))
                break
    return best


def strong_window(n: int, k: int, leaders: Collection[int], F: int) -> Window | None:
    """Theorem 3/4, first part: a run with |P_L| <= k and |P_L ∩ L| >= 2F+1."""
    return _best_window(n, leaders, k, 2 * F + 1)


def tlf_window(n: int, k: int, leaders: Collection[int], F: int) -> Window | None:
    """Theorem 3/4, second part: a run with |P_L| <= k - F and |P_L ∩ L| >= F+1."""
    return _best_window(n, leaders, k - F, F + 1)
