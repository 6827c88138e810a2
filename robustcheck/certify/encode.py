"""The plain CNF of "there is a counterexample pair", for certified ``holds`` verdicts.

This module is the whole encoding that a certified proof rests on, and it
is kept short on purpose so it can be audited against docs/definitions.md,
*Certified holds*, where every clause family below is stated and the
equivalence (the CNF is unsatisfiable if and only if D is r-robust, resp.
(r,s)-robust) is proved. It imports nothing from ``robustcheck.engines``:
no symmetry breaking, no solver-specific tricks, one self-written
cardinality encoding (a sequential counter, :class:`_Formula.at_least`).

The output is deterministic: the same graph and parameters give the same
DIMACS bytes, so ``robustcheck check-proof`` can re-derive the CNF and compare
its SHA-256 with the one a result records.

Variables (DIMACS numbering, n = |V|, nodes by index 0..n-1):

* ``x_i = i + 1``: node i is in S1; ``y_i = n + i + 1``: node i is in S2;
* for (r,s) only, ``u_i``, ``v_i`` ("i is a member of S1 (S2) with fewer than
  r in-neighbours outside it") and ``a_i``, ``b_i`` (an upper estimate of
  membership of X_S1^r, X_S2^r), then
* the counter registers, numbered in the order they are created.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from ..graph import Digraph

__all__ = ["Encoding", "encode_robust", "encode_rs", "ENCODING"]

#: The name and version of this encoding, recorded with every certificate.
ENCODING = "robustcheck-certify-1"

#: ``at_least`` returns a literal, or one of these constants.
ALWAYS, NEVER = True, False


@dataclass(frozen=True)
class Encoding:
    """A CNF in DIMACS form: the text, and the counts in its header."""

    text: str
    variables: int
    clauses: int

    @property
    def data(self) -> bytes:
        return self.text.encode("ascii")


class _Formula:
    def __init__(self, first_free: int) -> None:
        self.top = first_free - 1
        self.clauses: list[tuple[int, ...]] = []

    def var(self) -> int:
        self.top += 1
        return self.top

    def add(self, *lits: int) -> None:
        self.clauses.append(lits)

    def at_least(self, lits: Sequence[int], k: int) -> int | bool:
        """A literal t with: in every model, (at least k of ``lits`` true) implies t;
        and for every assignment of ``lits`` the registers can be set so that t is
        exactly "at least k of ``lits`` are true" (the sequential counter of
        docs/definitions.md, *Certified holds*). ALWAYS when k <= 0, NEVER when
        k > len(lits)."""
        if k <= 0:
            return ALWAYS
        if k > len(lits):
            return NEVER
        # R[j][c], 1 <= c <= min(j, k): "at least c of lits[0..j-1] are true" (forced upwards).
        previous: dict[int, int] = {}
        for j, lit in enumerate(lits, start=1):
            current = {c: self.var() for c in range(1, min(j, k) + 1)}
            for c, reg in current.items():
                if c == 1:
                    self.add(-lit, reg)                      # (C1) l_j -> R[j][1]
                else:
                    self.add(-lit, -previous[c - 1], reg)    # (C2) l_j & R[j-1][c-1] -> R[j][c]
                if c in previous:
                    self.add(-previous[c], reg)              # (C3) R[j-1][c] -> R[j][c]
            previous = current
        return previous[k]

    def dimacs(self, comments: Sequence[str]) -> Encoding:
        lines = [f"c {line}" for line in comments]
        lines.append(f"p cnf {self.top} {len(self.clauses)}")
        lines += [" ".join(map(str, clause)) + " 0" for clause in self.clauses]
        return Encoding("\n".join(lines) + "\n", self.top, len(self.clauses))


def _members(D: Digraph) -> tuple[list[int], list[int]]:
    n = D.n
    return [i + 1 for i in range(n)], [n + i + 1 for i in range(n)]


def _outside(D: Digraph, i: int, member: list[int]) -> list[int]:
    """The literals "j is outside the set" for the in-neighbours j of i, in index order."""
    return [-member[j] for j in sorted(D.in_neighbors[i])]


def _header(D: Digraph, question: str) -> list[str]:
    return [f"{ENCODING}: {question}",
            f"graph sha256 {D.digest}, {D.n} nodes; x_i = i + 1 (S1), y_i = n + i + 1 (S2), i = 0..n-1"]


def _pair(F: _Formula, x: list[int], y: list[int]) -> None:
    for xi, yi in zip(x, y):
        F.add(-xi, -yi)                                      # (D) disjoint


def _implies_not(F: _Formula, guard: list[int], t: int | bool) -> None:
    """The clause "guard implies not t" (guard a conjunction of literals), dropped when t is NEVER."""
    if t is NEVER:
        return
    F.add(*(-g for g in guard), *(() if t is ALWAYS else (-int(t),)))


def encode_robust(D: Digraph, r: int) -> Encoding:
    """The CNF satisfiable exactly when D has nonempty disjoint S1, S2, neither r-reachable."""
    x, y = _members(D)
    F = _Formula(2 * D.n + 1)
    _pair(F, x, y)
    F.add(*x)                                                # (N) S1 nonempty
    F.add(*y)                                                #     S2 nonempty
    for member in (x, y):
        for i in range(D.n):
            # (R) i in S implies fewer than r in-neighbours of i outside S
            _implies_not(F, [member[i]], F.at_least(_outside(D, i, member), r))
    return F.dimacs(_header(D, f"a pair (S1, S2) showing D is not {r}-robust"))


def encode_rs(D: Digraph, r: int, s: int) -> Encoding:
    """The CNF satisfiable exactly when some nonempty disjoint S1, S2 meet none of (a), (b), (c)."""
    n = D.n
    x, y = _members(D)
    u = [2 * n + i + 1 for i in range(n)]
    v = [3 * n + i + 1 for i in range(n)]
    a = [4 * n + i + 1 for i in range(n)]
    b = [5 * n + i + 1 for i in range(n)]
    F = _Formula(6 * n + 1)
    _pair(F, x, y)
    for member, low, reach in ((x, u, a), (y, v, b)):
        F.add(*low)                                          # (U) some member is not r-reachable: not (a), not (b)
        for i in range(n):
            F.add(-low[i], member[i])                        # (U1) u_i -> x_i
            t = F.at_least(_outside(D, i, member), r)
            _implies_not(F, [low[i]], t)                     # (U2) u_i -> fewer than r outside
            if t is not NEVER:                               # (X) x_i and at least r outside -> a_i
                F.add(-member[i], *(() if t is ALWAYS else (-int(t),)), reach[i])
    _implies_not(F, [], F.at_least(a + b, s))                # (S) not (c): fewer than s of the a_i, b_i
    return F.dimacs(_header(D, f"a pair (S1, S2) showing D is not ({r},{s})-robust"))
