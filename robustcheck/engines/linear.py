"""Pair questions with a linear-time answer, which the portfolio (and so ``auto``) asks before any solver.

:func:`decide_pairs` answers "is D (r, s)-robust?" (s = 1: r-robust,
docs/definitions.md, *(r,s) versus r*, 1) without a solver when one of these
settles it, in time linear in the size of D, and returns None otherwise:

1. r = 1 and s = 1: D is 1-robust exactly when one node reaches every node
   (a rooted out-branching; docs/definitions.md, *One-robustness and
   out-branchings*). Otherwise two
   disjoint *source* components (strongly connected components no arc
   enters from outside) are the counterexample: every member has no
   in-neighbour outside its set, so neither set is 1-reachable and
   X_S1^1 = X_S2^1 = ∅.
2. r > ⌈n/2⌉: no graph is r-robust (docs/definitions.md, *Extremal values*, 1);
   the halves of V are a counterexample: a member of either has at most
   ⌈n/2⌉ < r in-neighbours outside its half, so X_S1^r = X_S2^r = ∅, which
   fails (a), (b) and (c) for every s >= 1.
3. r >= 2 and some node v has in-degree below r: ({v}, V ∖ {v}) is a
   counterexample (docs/definitions.md, *Degree bounds*): v has d_v < r outside in-neighbours, every other node at
   most 1 < r, so again both X sets are empty.

Every witness is re-checked by :mod:`robustcheck.api` as any engine's is;
the proof of case 1 is the traversal from the root that reaches every node.
Two nodes of in-degree 0 (two one-node source components) are looked for
first, as they are found without a traversal.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence

from ..graph import Digraph
from .base import Search

__all__ = ["decide_pairs", "source_component", "reach"]


def reach(neighbours: Sequence[frozenset[int]], start: int, allowed: bytearray | None = None,
          seen: bytearray | None = None) -> bytearray:
    """The nodes reachable from ``start`` along ``neighbours`` (inside ``allowed`` when given), as a 0/1 mask.

    With ``seen``, the search marks into that mask and does not enter the nodes it already marks (a
    traversal that continues earlier ones)."""
    seen = bytearray(len(neighbours)) if seen is None else seen
    seen[start] = 1
    queue = deque([start])
    while queue:
        for j in neighbours[queue.popleft()]:
            if not seen[j] and (allowed is None or allowed[j]):
                seen[j] = 1
                queue.append(j)
    return seen


def source_component(D: Digraph, allowed: bytearray | None = None) -> tuple[int, bytearray]:
    """A node x and its strongly connected component in D[allowed], which no arc of D[allowed] enters
    from outside it; x reaches every allowed node exactly when D[allowed] has a rooted out-branching.

    x is the root of the last tree of a traversal of D[allowed], each tree
    collecting every unvisited node its root reaches. Every source
    component holds the root of some tree (nothing outside it reaches it);
    if a source component other than x's own reached x, its tree, started
    before x's, would have collected x, so x's component is a source.
    """
    out = D.out_neighbors
    visited = bytearray(D.n)
    last = -1
    for v in range(D.n):
        if not visited[v] and (allowed is None or allowed[v]):
            last = v
            reach(out, v, allowed, seen=visited)
    forward = reach(out, last, allowed)
    backward = reach(D.in_neighbors, last, allowed)
    return last, bytearray(f & b for f, b in zip(forward, backward))


def _members(mask: bytearray) -> frozenset[int]:
    return frozenset(i for i, m in enumerate(mask) if m)


def decide_pairs(D: Digraph, r: int, s: int = 1) -> Search | None:
    """The linear-time answer to "is D (r, s)-robust?" (module docstring), or None when there is none."""
    n = D.n
    if n < 2 or r < 1 or s < 1:
        return None
    if r > (n + 1) // 2:
        half = frozenset(range(n // 2))
        return Search("violation", {"S1": half, "S2": frozenset(range(n // 2, n))}, {"linear": "halves"})
    if r >= 2:
        low = min(range(n), key=lambda i: len(D.in_neighbors[i]))
        if len(D.in_neighbors[low]) < r:
            return Search("violation", {"S1": frozenset({low}), "S2": frozenset(range(n)) - {low}},
                          {"linear": "in-degree"})
        return None
    if s != 1:
        return None
    sources = [i for i, ins in enumerate(D.in_neighbors) if not ins][:2]
    if len(sources) == 2:  # two nodes of in-degree 0 (docs/definitions.md, *In-degree zero*)
        return Search("violation", {"S1": frozenset(sources[:1]), "S2": frozenset(sources[1:])},
                      {"linear": "in-degree 0"})
    root, component = source_component(D)
    reached = reach(D.out_neighbors, root)
    if all(reached):
        return Search("none", None, {"linear": "rooted out-branching", "root": root})
    rest = bytearray(1 - x for x in reached)  # no arc enters it from the reached nodes
    _, other = source_component(D, rest)
    return Search("violation", {"S1": _members(component), "S2": _members(other)}, {"linear": "source components"})
