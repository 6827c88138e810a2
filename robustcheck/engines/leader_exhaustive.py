"""The exhaustive engine for strong r-robustness and TLF robustness.

A direct transcription of the definitions (DEFINITIONS.md, section
*Leaders*), vectorised over every subset C of the followers V \\ L by
bitmask: C is a counterexample iff it is nonempty, (TLF only) no member has
F+1 leader in-neighbours, and no member i has |V_i \\ C| >= r (strong) or
>= 2F+1 (TLF). It exists to cross-check the peel engine; it answers with the
largest counterexample so the two can be compared set for set.

Limited to :data:`MAX_FOLLOWERS` followers (2^m subsets).
"""

from __future__ import annotations

import numpy as np

from ..errors import EngineUnavailable
from ..graph import Digraph
from ..properties import Property
from . import define_engine
from ._leaders import tlf_as_reachability
from .base import Deadline, Search

__all__ = ["MAX_FOLLOWERS", "counterexamples"]

#: Largest number of non-leaders the engine enumerates (2^24 subsets: about 0.3 GiB peak, seconds).
MAX_FOLLOWERS = 24

ENGINE = define_engine("exhaustive", "exact search over all subsets (bitmask DP, n·2^n), n <= 24")


class _OutOfTime(Exception):
    pass


def counterexamples(D: Digraph, leaders: frozenset[int], threshold: int, barred: frozenset[int] = frozenset(),
                    deadline: Deadline | None = None) -> tuple[list[int], np.ndarray]:
    """For every subset C of the followers: is it a counterexample?

    ``threshold`` is r (strong) or 2F+1 (TLF); ``barred`` are the followers
    with F+1 leader in-neighbours, which no TLF counterexample may contain.
    Returns (followers, flags): bit b of a mask stands for ``followers[b]``
    and ``flags[mask]`` is True iff that C is a counterexample.
    """
    followers = [i for i in range(D.n) if i not in leaders]
    m = len(followers)
    if m > MAX_FOLLOWERS:
        raise EngineUnavailable(
            f"the exhaustive engine enumerates subsets of the non-leaders and is limited to {MAX_FOLLOWERS} of them; "
            f"this leader set leaves {m}; use --engine peel"
        )
    bit = {v: b for b, v in enumerate(followers)}
    subsets = np.arange(1 << m, dtype=np.uint32)
    reachable = np.zeros(1 << m, dtype=bool)
    for b, i in enumerate(followers):
        if deadline is not None and deadline.expired():
            raise _OutOfTime
        member = ((subsets >> np.uint32(b)) & np.uint32(1)).astype(bool)
        if i in barred:
            # Not a counterexample when a member is leader-fed: treat as "reaching".
            reachable |= member
            continue
        inside_mask = np.uint32(sum(1 << bit[j] for j in D.in_neighbors[i] if j in bit))
        # |V_i \ C| = |V_i| - |V_i ∩ C|, since C never holds leaders
        outside = np.int16(len(D.in_neighbors[i])) - np.bitwise_count(subsets & inside_mask).astype(np.int16)
        reachable |= member & (outside >= threshold)
    flags = ~reachable
    flags[0] = False  # C must be nonempty
    return followers, flags


def _decide(D: Digraph, leaders: frozenset[int], threshold: int, barred: frozenset[int], deadline: Deadline) -> Search:
    try:
        followers, flags = counterexamples(D, leaders, threshold, barred, deadline)
    except _OutOfTime:
        return Search("limit")
    stats = {"subsets": len(flags)}
    if not flags.any():
        return Search("none", stats=stats)
    masks = np.flatnonzero(flags).astype(np.uint32)
    largest = int(masks[np.argmax(np.bitwise_count(masks))])
    return Search("violation", {"C": frozenset(v for b, v in enumerate(followers) if largest >> b & 1)}, stats)


@ENGINE.decider("strong")
def decide_strong(D: Digraph, prop: Property, deadline: Deadline) -> Search:
    return _decide(D, prop.leaders, prop.r, frozenset(), deadline)


@ENGINE.decider("tlf")
def decide_tlf(D: Digraph, prop: Property, deadline: Deadline) -> Search:
    threshold, barred = tlf_as_reachability(D, prop)
    return _decide(D, prop.leaders, threshold, barred, deadline)
