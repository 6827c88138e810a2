"""Look-ahead choice of the node on which a heavy cube of an r question is split.

:mod:`robustcheck.engines.cubes` splits a cube that ran out of its time
slice into three (a free node in S1, in S2, in neither). Which node is split
decides how much each part weighs. The default before this module was the
first free node in model order (highest in-degree first). Here, in the
manner of look-ahead SAT solvers, each of the first :data:`CANDIDATES`
free nodes is tried: each of its three parts is propagated by the rules
below and scored by how much it narrowed, and the node whose parts narrow
most (the product of the three scores, so that no part stays wide) is split.

The choice only orders the search. Any node splits a cube into a partition
of it (:func:`robustcheck.engines.cubes.split`), and every part is still
refuted or solved by the solver; a part that propagation finds empty is
also sent to the solver, which refutes it at once. So the rules below can
make a proof slower or faster but never change a verdict.

Propagation
-----------
The question at level t (:class:`~robustcheck.engines.pb_model.PairModel`)
asks for disjoint non-empty S1, S2 in which every member i of S_k has at most
t in-neighbours outside S_k, that is at least need_i = d_i - t in-neighbours
inside S_k. Each node has a domain, a subset of {S1, S2, neither}; a cube
fixes some domains to one state. To a fixed point:

* a node keeps S_k in its domain only if at least need_i of its
  in-neighbours still have S_k in theirs;
* a node fixed in S_k with exactly need_i such in-neighbours forces them all
  into S_k;
* each set needs a member: no candidate left is a conflict, one candidate
  left is forced;
* the "first" symmetry break (the smallest node of S1 ∪ S2 in model order is
  in S1; docs/definitions.md, *Symmetry constraints*, 1), when the model
  carries it: a node none of whose predecessors can be in S1 is not in S2.

A domain that becomes empty is a conflict: the part holds no pair. Each rule
only removes states that no pair of the part can have, so the domains
over-approximate the pairs (tests/test_lookahead.py checks this against every
pair of small graphs). The other constraints of the model (a circulant's
lex-leader chain, maximality) are left out, which only weakens propagation.

Scores
------
A part's score is 1 + the number of domain states it removed + the rise of
its *tension*, Σ 1 / (1 + slack) over the nodes fixed in a set, slack being
their in-neighbours still able to join the set minus need_i (a fixed node
with no slack forces its in-neighbours; one with little is close to it). A
part found empty scores as if it had removed every state there is. The
(r,s) questions keep the model order: their members need in-neighbours only
when they are not counted in X, so these rules do not apply to them.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .pb_model import PairModel

__all__ = ["Lookahead", "CANDIDATES", "S1", "S2", "OUT"]

#: How many free nodes (the first ones in model order) a split tries.
CANDIDATES = 64

S1, S2, OUT = 1, 2, 4
_ALL = S1 | S2 | OUT
_POP = (0, 1, 1, 2, 1, 2, 2, 3)

# A domain per node and, for S1 and S2 (indices 1 and 2), how many in-neighbours of each node may
# still join that set.
_State = tuple[list[int], list[list[int]]]


class _Conflict(Exception):
    """A domain became empty: the part holds no pair."""


class Lookahead:
    """The propagation and the split choice of the module docstring, for one pair model."""

    def __init__(self, model: PairModel) -> None:
        G = model.D
        self.n = n = G.n
        self.inn = [list(G.in_neighbors[i]) for i in range(n)]
        self.out: list[list[int]] = [[] for _ in range(n)]
        for i in range(n):
            for j in self.inn[i]:
                self.out[j].append(i)
        self.need = [len(self.inn[i]) - model.t for i in range(n)]
        self.first = "first" in model.wlog

    # -- propagation ------------------------------------------------------------------------

    def domains(self, cube: Sequence[tuple[str, int]]) -> list[int] | None:
        """Each node's domain (bits S1, S2, OUT) after propagating ``cube``; None when it holds no pair."""
        state = self._propagated(cube)
        return None if state is None else list(state[0])

    def _propagated(self, cube: Sequence[tuple[str, int]]) -> _State | None:
        n = self.n
        state: _State = ([_ALL] * n, [[], [len(a) for a in self.inn], [len(a) for a in self.inn]])
        queue = list(range(n))
        try:
            for name, value in cube:
                k, bit = int(name[1:]), S1 if name[0] == "x" else S2
                self._restrict(state, k, bit if value else _ALL & ~bit, queue)
            self._propagate(state, queue)
        except _Conflict:
            return None
        return state

    def _restrict(self, state: _State, i: int, mask: int, queue: list[int]) -> None:
        dom, avail = state
        old = dom[i]
        new = old & mask
        if new == old:
            return
        if not new:
            raise _Conflict
        dom[i] = new
        lost = old & ~new
        for bit in (S1, S2):
            if lost & bit:
                counts = avail[bit]
                for k in self.out[i]:
                    counts[k] -= 1
                queue.extend(self.out[i])
        queue.append(i)

    def _check(self, state: _State, k: int, queue: list[int]) -> None:
        need = self.need[k]
        if need <= 0:
            return
        dom, avail = state
        for bit in (S1, S2):
            if not dom[k] & bit:
                continue
            room = avail[bit][k]
            if room < need:
                self._restrict(state, k, _ALL & ~bit, queue)
            elif room == need and dom[k] == bit:
                for j in self.inn[k]:
                    if dom[j] & bit:
                        self._restrict(state, j, bit, queue)

    def _global(self, state: _State, queue: list[int]) -> None:
        dom = state[0]
        for bit in (S1, S2):
            holders = [i for i in range(self.n) if dom[i] & bit]
            if not holders:
                raise _Conflict
            if len(holders) == 1:
                self._restrict(state, holders[0], bit, queue)
        if self.first:
            seen = False
            for i in range(self.n):
                if not seen and dom[i] & S2:
                    self._restrict(state, i, _ALL & ~S2, queue)
                if dom[i] & S1:
                    seen = True

    def _propagate(self, state: _State, queue: list[int]) -> None:
        while True:
            while queue:
                self._check(state, queue.pop(), queue)
            self._global(state, queue)
            if not queue:
                return

    # -- scores ---------------------------------------------------------------------------------

    def _measure(self, state: _State) -> tuple[int, float]:
        """(domain states left, tension) of a propagated state."""
        dom, avail = state
        tension = 0.0
        for i, d in enumerate(dom):
            if d in (S1, S2) and self.need[i] > 0:
                tension += 1.0 / (1 + avail[d][i] - self.need[i])
        return sum(_POP[d] for d in dom), tension

    def choose(self, cube: Sequence[tuple[str, int]], free: Sequence[int]) -> int | None:
        """The node of ``free`` (free nodes of ``cube``, in model order) to split ``cube`` on: the best
        product of its three parts' scores among the first :data:`CANDIDATES`, the earliest on a tie;
        None when ``free`` is empty. A cube that propagation finds empty gets the first free node."""
        if not free:
            return None
        base = self._propagated(cube)
        if base is None:
            return free[0]
        states, tension = self._measure(base)
        best, best_score = free[0], -1.0
        for v in free[:CANDIDATES]:
            score = 1.0
            for mask in (S1, S2, OUT):
                part: _State = (list(base[0]), [[], list(base[1][1]), list(base[1][2])])
                queue: list[int] = []
                try:
                    self._restrict(part, v, mask, queue)
                    self._propagate(part, queue)
                except _Conflict:
                    score *= 1 + states
                    continue
                left, strain = self._measure(part)
                score *= 1 + (states - left) + (strain - tension)
            if score > best_score:
                best, best_score = v, score
        return best
