"""What the leader-property transcriptions (exhaustive, SAT, ILP) share."""

from __future__ import annotations

from ..graph import Digraph
from ..properties import Property

__all__ = ["tlf_as_reachability"]


def tlf_as_reachability(D: Digraph, prop: Property) -> tuple[int, frozenset[int]]:
    """TLF robustness as a search for a non-reachable follower set.

    By the definition (DEFINITIONS.md, *Leaders*), C is a TLF counterexample
    iff no node of C has F+1 leader in-neighbours and C is not
    (2F+1)-reachable. The first condition only bars single nodes from C, so
    the search is the strong-robustness search with threshold 2F+1 over the
    followers that are not leader-fed. Returns (threshold, barred nodes).
    """
    barred = frozenset(i for i in range(D.n) if len(D.in_neighbors[i] & prop.leaders) >= prop.F + 1)
    return 2 * prop.F + 1, barred
