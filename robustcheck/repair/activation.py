r"""Repair for strong r-robustness and TLF robustness: arcs that let the activation from L reach everyone.

Both properties hold iff the followers V \ L have an order certificate
(docs/definitions.md, *Order certificates*): each i has t in-neighbours among
L and the nodes before it (strong: t = r; TLF: t = 2F+1, unless i has F+1
leader in-neighbours). An added arc j -> i only enters i's own requirement,
and only if j is a leader or placed before i; arcs into leaders never help.
So a repair is an order plus, per node, the arcs covering its deficit from
the nodes before it. Repair is NP-hard even with unit costs and every arc
allowed (from a digraph H, followers H and r = Δ_in(H) leaders without
out-arcs: the cost of an order is r|V(H)| minus the arcs of H it runs
forward, so a cheapest repair is a maximum acyclic subgraph).

Monotonicity (docs/definitions.md, *Monotonicity* 4 and 5): adding arcs or
leaders never creates a counterexample C (|V_i \ C| and |V_i ∩ L| only
grow). So a repair exists iff D + all candidates has the property, and every
cut below holds for every repair.

Methods
-------
Each in its own module, all three re-exported here:

:func:`greedy` (:mod:`.activation_greedy`; any size; **an upper bound only** unless it meets its bound)
    Peel, and pay for the cheapest stalled follower to unlock; its lower
    bound is a packing of disjoint counterexamples (:func:`packing_bound`,
    :mod:`.activation_fixes`, with :func:`fix_cost`).
:func:`exact_cegar` (:mod:`.activation_cegar`; small graphs; exact)
    A master over the candidate arcs with one cut per counterexample of
    some D + A_t, from the peel.
:func:`exact_order` (:mod:`.activation_order`; small graphs; exact; also new leaders)
    The order formulation as a MILP (HiGHS).
"""

from __future__ import annotations

from .activation_cegar import exact_cegar
from .activation_fixes import MINIMISE_WORK, fix_cost, packing_bound
from .activation_greedy import PRUNE_WORK, greedy, greedy_arcs, greedy_order
from .activation_order import exact_order

__all__ = ["greedy", "exact_cegar", "exact_order", "packing_bound", "PRUNE_WORK", "fix_cost", "greedy_arcs",
           "greedy_order", "MINIMISE_WORK"]
