"""Order certificates for strong r-robustness and TLF robustness (docs/definitions.md, *Order certificates*).

A ``holds`` of these properties has a polynomial certificate: an order of the
non-leaders in which each node meets its threshold among the leaders and the
nodes before it. This finds one by greedy peeling (complete, because the
condition only gets easier as nodes are placed) and has
``robustcheck.definitions`` check it; no engine code is involved.
"""

from __future__ import annotations

from typing import Any, cast

from ..graph import Digraph
from ..properties import LeaderProperty, Property

__all__ = ["order_certificate"]


def order_certificate(D: Digraph, prop: Property) -> dict[str, Any]:
    """The certification record of a strong or TLF ``holds``: an order checked by the definitions module."""
    if prop.certified_by != "order":
        raise TypeError(f"{prop.name} has no order certificate")
    prop = cast(LeaderProperty, prop)  # the types certified by an order are the leader properties
    placed = set(prop.leaders)
    order: list[int] = []
    waiting = [i for i in range(D.n) if i not in placed]
    while waiting:
        ready = [i for i in waiting if prop.meets(D, i, placed)]
        if not ready:
            break
        for i in ready:  # each met its threshold before the others of this round were placed
            order.append(i)
            placed.add(i)
        waiting = [i for i in waiting if i not in placed]
    checker = prop.proof_checker
    if waiting or not prop.is_proof(D, {"order": order}):
        return {"certified": False, "kind": "order", "checker": checker,
                "reason": "no order of the non-leaders meets the thresholds"}
    return {"certified": True, "kind": "order", "checker": checker, "order": [D.labels[i] for i in order]}
