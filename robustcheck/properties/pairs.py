"""Properties refuted by a pair (S1, S2) of nonempty disjoint sets: r-robust and (r,s)-robust."""

from __future__ import annotations

import itertools
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any, ClassVar

from .. import definitions as defs
from ..errors import InvalidParameter
from ..explanation import Explanation, NodeRow, SetExplanation, compare, labels, outside_rows, set_of
from ..graph import Digraph
from ..setwriting import set_text
from .base import Property, Witness

__all__ = ["all_pairs", "PairProperty", "RRobust", "RSRobust"]


def all_pairs(n: int) -> Iterator[Witness]:
    """Every ordered pair of nonempty disjoint subsets of range(n) (3^n assignments)."""
    for colours in itertools.product((0, 1, 2), repeat=n):
        S1 = frozenset(i for i, c in enumerate(colours) if c == 1)
        S2 = frozenset(i for i, c in enumerate(colours) if c == 2)
        if S1 and S2:
            yield {"S1": S1, "S2": S2}


@dataclass(frozen=True, kw_only=True)
class PairProperty(Property):
    """A property refuted by a pair (S1, S2) of nonempty disjoint sets, each judged by r-reachability.

    Both pair properties are (r, s)-robustness for some s (r-robust is
    (r, 1)-robust, docs/definitions.md, *Facts*): :attr:`pair_s` is that s.
    """

    counterexample_keys: ClassVar[tuple[str, ...]] = ("S1", "S2")
    certified_by: ClassVar[str | None] = "drat"
    repaired_by: ClassVar[str | None] = "pairs"
    replayed_by: ClassVar[str | None] = "pairs"

    r: int

    @property
    def pair_s(self) -> int:
        """The s for which this property is (r, s)-robustness."""
        return 1

    @property
    def pair_level(self) -> tuple[int, int | None]:
        """How :mod:`robustcheck.pairs` counts a pair: (r, None) when neither set may be r-reachable
        (r-robustness), (r, s) when the members that reach are counted against s."""
        return self.r, (self.pair_s if self.counts_reaching else None)

    def candidates(self, D: Digraph) -> Iterator[Witness]:
        return all_pairs(D.n)

    def _pair_sets(self, D: Digraph, witness: Witness | None, roles: dict[str, Any]
                   ) -> tuple[list[SetExplanation], list[str], list[int]]:
        """Each set's table and text lines, and how many of its members reach r (|X_S^r|)."""
        if not witness or "S1" not in witness or "S2" not in witness:
            raise InvalidParameter("the result says 'fails' but carries no counterexample")
        r, rs = self.r, self.counts_reaching
        sets, text, reaching = [], [], []
        for key in self.counterexample_keys:
            S = frozenset(witness[key])
            roles[key] = labels(D, sorted(S))
            text.append(f"  {key} = {set_of(D, sorted(S))}")
            rows = []
            for i, outside in outside_rows(D, S):
                meets = len(outside) >= r
                line = (f"in-neighbours outside {key} = {set_of(D, outside)}: {len(outside)} "
                        f"{'>=' if meets else '<'} r = {r}")
                cells = [str(D.labels[i]), set_of(D, outside), compare(len(outside), r)]
                if rs:
                    line += f" ({'in' if meets else 'not in'} X_{key}^r)"
                    cells.append("yes" if meets else "no")
                rows.append(NodeRow(D.labels[i], labels(D, outside), len(outside), r, meets,
                                    cells=tuple(cells), text=line))
                text.append(f"    {D.labels[i]}: {line}")
            count = sum(row.meets for row in rows)
            reaching.append(count)
            headers = ["node", f"in-neighbours outside {key}", f"count vs r = {r}"]
            if rs:
                headers.append(f"in X_{key}^{r}?")
                summary = (f"{count} of the {len(S)} nodes of {key} have at least r = {r} in-neighbours outside "
                           f"{key}: they form X_{key}^{r}.")
            else:
                summary = (f"No node of {key} has r = {r} or more in-neighbours outside {key}, "
                           f"so {key} is not {r}-reachable.")
            sets.append(SetExplanation(key, roles[key], tuple(rows), summary, tuple(headers)))
        return sets, text, reaching

    #: Whether the explanation marks each member's place in X_S^r (the (r,s) condition counts them).
    counts_reaching: ClassVar[bool] = False


@dataclass(frozen=True, kw_only=True)
class RRobust(PairProperty):
    """Of any two nonempty disjoint sets, one is r-reachable (LeBlanc et al. 2013)."""

    name: ClassVar[str] = "r-robust"
    meaning: ClassVar[str] = "of any two nonempty disjoint sets, one is r-reachable"
    parameters: ClassVar[tuple[str, ...]] = ("r",)

    def describe(self, D: Digraph | None = None) -> str:
        return f"{self.r}-robust"

    def is_counterexample(self, D: Digraph, witness: Witness) -> bool:
        return defs.is_robust_counterexample(D, self.r, witness.get("S1", ()), witness.get("S2", ()))

    def explain_counterexample(self, D: Digraph, witness: Witness | None, roles: dict[str, Any]) -> Explanation:
        r = self.r
        sets, text, _ = self._pair_sets(D, witness, roles)
        assert witness is not None
        if not self.is_counterexample(D, witness):
            raise InvalidParameter(f"the counterexample does not check: (S1, S2) is not a pair of nonempty disjoint "
                                   f"sets that are both not {r}-reachable in this graph")
        S1, S2 = set_text(roles["S1"]), set_text(roles["S2"])
        headline = (f"The graph is not {r}-robust: the agents S1 = {S1} and S2 = {S2} form a counterexample. The "
                    f"sets are nonempty and disjoint, and neither is {r}-reachable: each of their nodes has fewer "
                    f"than {r} in-neighbours outside its own set.")
        conclusion = (f"S1 = {S1} and S2 = {S2} are disjoint and nonempty.",
                      f"Every row above has fewer than r = {r} outside in-neighbours, so neither set is "
                      f"{r}-reachable: this pair is a counterexample to {r}-robustness.")
        return Explanation("counterexample", headline, tuple(sets), conclusion, roles,
                           text=("counterexample:", *text))


@dataclass(frozen=True, kw_only=True)
class RSRobust(PairProperty):
    """(r,s)-robustness (LeBlanc et al. 2013)."""

    name: ClassVar[str] = "rs-robust"
    meaning: ClassVar[str] = "(r,s)-robustness of LeBlanc et al. 2013"
    parameters: ClassVar[tuple[str, ...]] = ("r", "s")
    counts_reaching: ClassVar[bool] = True

    s: int

    @property
    def pair_s(self) -> int:
        return self.s

    def describe(self, D: Digraph | None = None) -> str:
        return f"({self.r},{self.s})-robust"

    def is_counterexample(self, D: Digraph, witness: Witness) -> bool:
        return defs.is_rs_counterexample(D, self.r, self.s, witness.get("S1", ()), witness.get("S2", ()))

    def explain_counterexample(self, D: Digraph, witness: Witness | None, roles: dict[str, Any]) -> Explanation:
        r, s = self.r, self.s
        sets, text, (x1, x2) = self._pair_sets(D, witness, roles)
        assert witness is not None
        if not self.is_counterexample(D, witness):
            raise InvalidParameter(f"the counterexample does not check: none of (a), (b), (c) may hold for "
                                   f"({r},{s})-robustness, but one does in this graph")
        total = x1 + x2
        text.append(f"  |X_S1^r| + |X_S2^r| = {x1} + {x2} = {total} {'<' if total < s else '>='} s = {s}")
        headline = (f"The graph is not ({r},{s})-robust: the agents S1 = {set_text(roles['S1'])} and "
                    f"S2 = {set_text(roles['S2'])} form a counterexample, for which none of the conditions (a), (b), "
                    "(c) holds.")
        conclusion = (
            f"X_S^r is the set of nodes of S with at least r = {r} in-neighbours outside S (marked \"yes\" above).",
            f"(a) fails: |X_S1^{r}| = {x1} ≠ |S1| = {len(witness['S1'])}.",
            f"(b) fails: |X_S2^{r}| = {x2} ≠ |S2| = {len(witness['S2'])}.",
            f"(c) fails: |X_S1^{r}| + |X_S2^{r}| = {total} < s = {s}.",
        )
        return Explanation("counterexample", headline, tuple(sets), conclusion, roles,
                           text=("counterexample (neither set is fully r-reachable, and too few members reach):", *text))
