"""The naive baseline: enumerate all 3^n assignments of nodes to (S1, S2, rest).

This is the LeBlanc–Koutsoukos style search the exhaustive engine improves on.
It calls the trusted definitions directly, which also makes it the reference
the tests compare every other engine against. Limited to n <= 14.
"""

from __future__ import annotations

import itertools

from ..errors import EngineUnavailable
from ..graph import Digraph
from ..properties import Property
from .. import definitions as defs
from . import define_engine
from .base import Deadline, Search

__all__ = ["MAX_NODES", "pairs", "follower_sets"]

MAX_NODES = 14

ENGINE = define_engine("naive", "reference baseline: enumerate all 3^n pairs (n <= %d)" % MAX_NODES)


def pairs(n: int):
    """Every ordered pair of nonempty disjoint subsets of range(n)."""
    for labels in itertools.product((0, 1, 2), repeat=n):
        S1 = frozenset(i for i, c in enumerate(labels) if c == 1)
        S2 = frozenset(i for i, c in enumerate(labels) if c == 2)
        if S1 and S2:
            yield S1, S2


def follower_sets(n: int, leaders: frozenset[int]):
    """Every nonempty subset of V \\ leaders."""
    followers = [i for i in range(n) if i not in leaders]
    for size in range(1, len(followers) + 1):
        for C in itertools.combinations(followers, size):
            yield frozenset(C)


def _check_size(D: Digraph) -> None:
    if D.n > MAX_NODES:
        raise EngineUnavailable(f"the naive engine is limited to n <= {MAX_NODES}; this graph has {D.n} nodes")


def _search_pairs(D: Digraph, deadline: Deadline, is_counterexample) -> Search:
    _check_size(D)
    examined = 0
    for S1, S2 in pairs(D.n):
        examined += 1
        if examined % 4096 == 0 and deadline.expired():
            return Search("limit", stats={"pairs": examined})
        if is_counterexample(S1, S2):
            return Search("violation", {"S1": S1, "S2": S2}, stats={"pairs": examined})
    return Search("none", stats={"pairs": examined})


@ENGINE.decider("r-robust")
def decide_r_robust(D: Digraph, prop: Property, deadline: Deadline) -> Search:
    return _search_pairs(D, deadline, lambda S1, S2: defs.is_robust_counterexample(D, prop.r, S1, S2))


@ENGINE.decider("rs-robust")
def decide_rs_robust(D: Digraph, prop: Property, deadline: Deadline) -> Search:
    return _search_pairs(D, deadline, lambda S1, S2: defs.is_rs_counterexample(D, prop.r, prop.s, S1, S2))


def _search_sets(D: Digraph, prop: Property, deadline: Deadline, is_counterexample) -> Search:
    _check_size(D)
    examined = 0
    for C in follower_sets(D.n, prop.leaders):
        examined += 1
        if examined % 4096 == 0 and deadline.expired():
            return Search("limit", stats={"sets": examined})
        if is_counterexample(C):
            return Search("violation", {"C": C}, stats={"sets": examined})
    return Search("none", stats={"sets": examined})


@ENGINE.decider("strong")
def decide_strong(D: Digraph, prop: Property, deadline: Deadline) -> Search:
    return _search_sets(D, prop, deadline, lambda C: defs.is_strong_counterexample(D, prop.r, prop.leaders, C))


@ENGINE.decider("tlf")
def decide_tlf(D: Digraph, prop: Property, deadline: Deadline) -> Search:
    return _search_sets(D, prop, deadline, lambda C: defs.is_tlf_counterexample(D, prop.F, prop.leaders, C))
