"""The peel engine as an oracle for leader design: does a leader set work, and if not, why not."""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import replace

import numpy as np

from ..engines.base import Deadline
from ..engines.peel import arrays, mask_of, peel
from ..errors import InternalError
from ..graph import Digraph
from ..properties import LeaderProperty

__all__ = ["Oracle", "MINIMISE_MAX"]

#: Counterexamples are shrunk to minimal ones only up to this size (each step is one peel).
MINIMISE_MAX = 400


class Oracle:
    """One design question (a leader property at a fixed r or F) on one digraph.

    ``template`` is the property with any leader set; the oracle asks it for
    its threshold and for which followers a leader set feeds, and checks
    every counterexample it hands out with the property's own definitions.
    """

    def __init__(self, D: Digraph, template: LeaderProperty) -> None:
        self.D, self.template = D, template
        self.A = arrays(D)

    def prop(self, leaders: Iterable[int]) -> LeaderProperty:
        """The property w.r.t. ``leaders``."""
        return replace(self.template, leaders=frozenset(leaders))

    def _fed(self, leaders: Iterable[int]) -> np.ndarray:
        fed_at = self.template.fed_at
        if fed_at is None:
            return np.zeros(self.D.n, dtype=bool)
        return self.A.count_from(mask_of(self.D.n, leaders)) >= fed_at

    def holds(self, leaders: frozenset[int]) -> tuple[tuple[int, ...], list[int]]:
        """(deletion order, largest counterexample) for ``leaders``; the property holds iff C is empty."""
        mask = mask_of(self.D.n, leaders)
        order, rest = peel(self.A, mask, self.template.threshold, ready=self._fed(leaders) & ~mask)
        return tuple(order), rest or []

    def largest_within(self, leaders: frozenset[int], K: Iterable[int]) -> list[int]:
        """The largest counterexample for ``leaders`` inside K ⊆ V \\ leaders (possibly empty)."""
        outside = np.ones(self.D.n, dtype=bool)
        outside[list(K)] = False
        _, rest = peel(self.A, outside, self.template.threshold, ready=self._fed(leaders) & ~outside)
        return rest or []

    def is_counterexample(self, leaders: frozenset[int], C: Iterable[int]) -> bool:
        return self.prop(leaders).is_counterexample(self.D, {"C": frozenset(C)})

    def is_order(self, leaders: frozenset[int], order: tuple[int, ...]) -> bool:
        return self.prop(leaders).is_proof(self.D, {"order": order})

    def disjoint_cuts(self, leaders: frozenset[int], C: list[int], deadline: Deadline) -> Iterator[list[int]]:
        """Disjoint minimal counterexamples for ``leaders``, the first inside ``C``: the cuts that both
        leader searches (the integer program and the SAT search) add for a rejected leader set. Each
        counterexample, before and after shrinking, is re-checked by the property's definitions."""
        remaining = [i for i in range(self.D.n) if i not in leaders]
        while C:
            if not self.is_counterexample(leaders, C):
                raise InternalError("a cut's counterexample does not check against the definitions")
            small = self.minimal(leaders, C, deadline)
            if not self.is_counterexample(leaders, small):
                raise InternalError("a minimal counterexample does not check against the definitions")
            yield small
            taken = set(small)
            remaining = [i for i in remaining if i not in taken]
            C = self.largest_within(leaders, remaining) if not deadline.expired() else []

    def minimal(self, leaders: frozenset[int], C: list[int], deadline: Deadline | None = None) -> list[int]:
        """Shrink a counterexample to an inclusion-minimal one.

        Drop one node v at a time and keep the largest counterexample inside
        C \\ {v} when there is one. A node whose removal leaves none is needed
        in every counterexample inside the current set, and the current set
        only shrinks, so when every node has been tried the set is minimal.
        Minimal sets give the strongest hitting constraints.
        """
        current = list(C)
        if len(current) > MINIMISE_MAX:
            return current
        tried: set[int] = set()
        while True:
            candidates = [v for v in current if v not in tried]
            if not candidates or (deadline is not None and deadline.expired()):
                return current
            v = candidates[0]
            tried.add(v)
            smaller = self.largest_within(leaders, [u for u in current if u != v])
            if smaller:
                current = smaller
