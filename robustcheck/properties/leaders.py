"""Properties with respect to a leader set, refuted by a set C of non-leaders: strong r-robust and TLF."""

from __future__ import annotations

import itertools
from abc import abstractmethod
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any, ClassVar, NamedTuple

from .. import definitions as defs
from ..errors import InvalidParameter
from ..explanation import Explanation, NodeRow, SetExplanation, compare, labels, outside_rows, set_of
from ..graph import Digraph
from ..setwriting import set_text
from .base import Property, Witness, set_text_of

__all__ = ["OrderWords", "LeaderProperty", "StrongRobust", "TLFRobust"]


class OrderWords(NamedTuple):
    """The words of an order certificate: what it proves, the condition each node meets, and the report's text."""

    claim: str
    condition: str
    headline: str
    summary: str
    conclusion: tuple[str, ...]
    headers: tuple[str, ...]


@dataclass(frozen=True, kw_only=True)
class LeaderProperty(Property):
    """A property w.r.t. a leader set, refuted by a nonempty set C of non-leaders.

    Both leader properties are a search for a set C ⊆ V \\ L that is not
    :attr:`threshold`-reachable and avoids the :meth:`barred` followers
    (docs/definitions.md, *Leaders*): for strong r-robustness the threshold
    is r and nothing is barred; for TLF robustness it is 2F+1 and the
    followers with F+1 leader in-neighbours are barred, since one of them in
    C already satisfies the first alternative of the definition. Every
    engine uses this one statement of the reduction. A ``holds`` may carry an
    order of the non-leaders (:meth:`is_proof`).
    """

    counterexample_keys: ClassVar[tuple[str, ...]] = ("C",)
    proof_keys: ClassVar[tuple[str, ...] | str | None] = ("order",)
    certified_by: ClassVar[str | None] = "order"
    repaired_by: ClassVar[str | None] = "leaders"
    replayed_by: ClassVar[str | None] = "leaders"
    #: Whether the leaders are trusted (never adversaries) in the W-MSR replay of a counterexample.
    trusted: ClassVar[bool] = False
    #: The function of robustcheck.definitions that checks an order certificate, as the records name it.
    proof_checker: ClassVar[str] = ""

    leaders: frozenset[int]

    @property
    @abstractmethod
    def threshold(self) -> int:
        """A member of C with this many in-neighbours outside C makes C reachable."""

    @property
    def fed_at(self) -> int | None:
        """A follower with this many leader in-neighbours is barred from every counterexample (None: never)."""
        return None

    @property
    @abstractmethod
    def wmsr_F(self) -> int:
        """The F of the W-MSR run that replays a counterexample, when the user gives none."""

    def barred(self, D: Digraph) -> frozenset[int]:
        """Followers that no counterexample may contain."""
        if self.fed_at is None:
            return frozenset()
        return frozenset(i for i in range(D.n)
                         if i not in self.leaders and len(D.in_neighbors[i] & self.leaders) >= self.fed_at)

    def meets(self, D: Digraph, i: int, placed: frozenset[int] | set[int]) -> bool:
        """Whether follower ``i`` meets the order condition once the nodes ``placed`` (leaders included) precede it."""
        if self.fed_at is not None and len(D.in_neighbors[i] & self.leaders) >= self.fed_at:
            return True
        return len(D.in_neighbors[i] & placed) >= self.threshold

    def followers(self, D: Digraph) -> list[int]:
        """V \\ L in node order."""
        return [i for i in range(D.n) if i not in self.leaders]

    def candidates(self, D: Digraph) -> Iterator[Witness]:
        followers = self.followers(D)
        for size in range(1, len(followers) + 1):
            for C in itertools.combinations(followers, size):
                yield {"C": frozenset(C)}

    @property
    @abstractmethod
    def condition(self) -> str:
        """The property without its leader set: ``strongly 3-robust``."""

    def describe(self, D: Digraph | None = None) -> str:
        leaders = "the leaders" if D is None else f"leaders {set_text_of(D, self.leaders)}"
        return f"{self.condition} w.r.t. {leaders}"

    def roles(self, D: Digraph) -> dict[str, tuple[Any, ...]]:
        return {"leaders": tuple(D.label_list(self.leaders))} if self.leaders else {}

    def _C(self, D: Digraph, witness: Witness | None, roles: dict[str, Any]) -> frozenset[int]:
        if not witness or "C" not in witness:
            raise InvalidParameter("the result says 'fails' but carries no counterexample")
        C = frozenset(witness["C"])
        roles["C"] = labels(D, sorted(C))
        return C

    def explain_proof(self, D: Digraph, witness: Witness, roles: dict[str, Any]) -> Explanation:
        order = list(witness.get("order", ()))
        words = self.order_words()
        if not self.is_proof(D, {"order": order}):
            raise InvalidParameter(f"the order certificate does not check for {words.claim} in this graph")
        placed = set(self.leaders)
        rows = []
        for position, i in enumerate(order, start=1):
            support = sorted(D.in_neighbors[i] & placed)
            rows.append(self._order_row(D, position, i, support))
            placed.add(i)
        roles["order"] = labels(D, order)
        shown = ", ".join(str(x) for x in roles["order"])
        text = (f"certificate: in the order [{shown}], each node has {words.condition}",)
        block = SetExplanation("order", roles["order"], tuple(rows), words.summary, words.headers)
        return Explanation("order", words.headline, (block,), words.conclusion, roles, text=text)

    @abstractmethod
    def order_words(self) -> OrderWords:
        """What an order certificate of this property says, in its own words."""

    @abstractmethod
    def _order_row(self, D: Digraph, position: int, i: int, support: list[int]) -> NodeRow:
        """The row of node ``i`` at ``position`` of the order, with its supporting in-neighbours."""

    @abstractmethod
    def too_few_leaders(self) -> str:
        """Why no digraph meets the property with these leaders when there are too few of them (repair)."""


@dataclass(frozen=True, kw_only=True)
class StrongRobust(LeaderProperty):
    """Every nonempty C ⊆ V \\ L is r-reachable (Usevitch & Panagou 2018, Definition 4)."""

    name: ClassVar[str] = "strong"
    meaning: ClassVar[str] = "every nonempty set of non-leaders is r-reachable"
    parameters: ClassVar[tuple[str, ...]] = ("r", "leaders")
    proof_checker: ClassVar[str] = "robustcheck.definitions.is_strong_order"

    r: int

    @property
    def threshold(self) -> int:
        return self.r

    @property
    def wmsr_F(self) -> int:
        # The Theorem 1 reading r = 2F+1 for odd r, else F = r - 1.
        r = self.r
        return (r - 1) // 2 if r % 2 == 1 else r - 1

    @property
    def condition(self) -> str:
        return f"strongly {self.r}-robust"

    def too_few_leaders(self) -> str:
        k = len(self.leaders)
        return (f"|L| = {k} < r = {self.r}: in every digraph the members of C = V \\ L have only "
                f"leaders outside C, at most {k}, so C is never {self.r}-reachable")

    def is_counterexample(self, D: Digraph, witness: Witness) -> bool:
        return defs.is_strong_counterexample(D, self.r, self.leaders, witness.get("C", ()))

    def is_proof(self, D: Digraph, witness: Witness) -> bool:
        return "order" in witness and defs.is_strong_order(D, self.r, self.leaders, witness["order"])

    def explain_counterexample(self, D: Digraph, witness: Witness | None, roles: dict[str, Any]) -> Explanation:
        C, r = self._C(D, witness, roles), self.r
        if not self.is_counterexample(D, {"C": C}):
            raise InvalidParameter(f"the counterexample does not check: C is not a nonempty set of non-leaders "
                                   f"that fails to be {r}-reachable in this graph")
        rows, text = [], ["counterexample:", f"  C = {set_of(D, sorted(C))}"]
        for i, outside in outside_rows(D, C):
            line = f"in-neighbours outside C = {set_of(D, outside)}: {len(outside)} {'>=' if len(outside) >= r else '<'} r = {r}"
            rows.append(NodeRow(D.labels[i], labels(D, outside), len(outside), r, len(outside) >= r,
                                cells=(str(D.labels[i]), set_of(D, outside), compare(len(outside), r)), text=line))
            text.append(f"    {D.labels[i]}: {line}")
        sets = (SetExplanation("C", roles["C"], tuple(rows), f"No node of C has r = {r} or more in-neighbours outside C.",
                               ("node", "in-neighbours outside C", f"count vs r = {r}")),)
        shown = set_text(roles["C"])
        headline = (f"The graph is not strongly {r}-robust with respect to the leaders: the non-leaders "
                    f"C = {shown} form a counterexample. C is not {r}-reachable: each of its nodes "
                    f"has fewer than {r} in-neighbours outside C.")
        conclusion = (f"C = {shown} contains no leader and is nonempty.",
                      f"Every node of C has fewer than r = {r} in-neighbours outside C, so C is not "
                      f"{r}-reachable: a counterexample to strong {r}-robustness.")
        return Explanation("counterexample", headline, sets, conclusion, roles, text=tuple(text))

    def order_words(self) -> OrderWords:
        r = self.r
        return OrderWords(
            claim=f"strong {r}-robustness",
            condition="at least r in-neighbours among the leaders and the nodes before it",
            headline=f"The graph is strongly {r}-robust with respect to the leaders, certified by an order of the "
                     "non-leaders.",
            summary=f"Each node has at least r = {r} in-neighbours among the leaders and the nodes before it.",
            conclusion=("Take any nonempty set C of non-leaders, and its first node in this order.",
                        f"All of that node's supporting in-neighbours are leaders or earlier nodes, so they lie "
                        f"outside C: at least {r} of them, so C is {r}-reachable."),
            headers=("position", "node", "supporting in-neighbours (leaders and earlier nodes)", f"count ≥ r = {r}?"))

    def _order_row(self, D: Digraph, position: int, i: int, support: list[int]) -> NodeRow:
        meets = len(support) >= self.r
        return NodeRow(D.labels[i], labels(D, support), len(support), self.r, meets,
                       cells=(str(position), str(D.labels[i]), set_of(D, support),
                              f"{len(support)} ({'yes' if meets else 'no'})"))


@dataclass(frozen=True, kw_only=True)
class TLFRobust(LeaderProperty):
    """Trusted leader-follower robustness with parameter F (Usevitch & Panagou 2018, Definition 5)."""

    name: ClassVar[str] = "tlf"
    meaning: ClassVar[str] = "trusted leader-follower robustness with parameter F"
    parameters: ClassVar[tuple[str, ...]] = ("F", "leaders")
    proof_checker: ClassVar[str] = "robustcheck.definitions.is_tlf_order"
    trusted: ClassVar[bool] = True

    F: int

    @property
    def threshold(self) -> int:
        return 2 * self.F + 1

    @property
    def fed_at(self) -> int | None:
        return self.F + 1

    @property
    def wmsr_F(self) -> int:
        return self.F

    @property
    def condition(self) -> str:
        return f"TLF robust with F = {self.F}"

    def too_few_leaders(self) -> str:
        k = len(self.leaders)
        return (f"|L| = {k} < F + 1 = {self.F + 1}: in every digraph no member of C = V \\ L has F+1 "
                f"leader in-neighbours, and C has at most {k} < 2F+1 in-neighbours outside it")

    def is_counterexample(self, D: Digraph, witness: Witness) -> bool:
        return defs.is_tlf_counterexample(D, self.F, self.leaders, witness.get("C", ()))

    def is_proof(self, D: Digraph, witness: Witness) -> bool:
        return "order" in witness and defs.is_tlf_order(D, self.F, self.leaders, witness["order"])

    def explain_counterexample(self, D: Digraph, witness: Witness | None, roles: dict[str, Any]) -> Explanation:
        C, F = self._C(D, witness, roles), self.F
        if not self.is_counterexample(D, {"C": C}):
            raise InvalidParameter("the counterexample does not check: C is not a nonempty set of non-leaders that "
                                   f"violates both conditions of TLF robustness with F = {F} in this graph")
        rows = []
        text = ["counterexample (no node of C has F+1 leader in-neighbours, and C is not (2F+1)-reachable):",
                f"  C = {set_of(D, sorted(C))}"]
        for i, outside in outside_rows(D, C):
            fed = sorted(D.in_neighbors[i] & self.leaders)
            line = (f"in-neighbours outside C = {set_of(D, outside)}: {len(outside)} "
                    f"{'>=' if len(outside) >= 2 * F + 1 else '<'} 2F+1 = {2 * F + 1}; leader in-neighbours: "
                    f"{len(fed)} {'<' if len(fed) <= F else '>='} F+1 = {F + 1}")
            rows.append(NodeRow(D.labels[i], labels(D, outside), len(outside), 2 * F + 1, len(outside) >= 2 * F + 1,
                                labels(D, fed), len(fed), F + 1,
                                cells=(str(D.labels[i]), set_of(D, fed), compare(len(fed), F + 1), set_of(D, outside),
                                       compare(len(outside), 2 * F + 1)), text=line))
            text.append(f"    {D.labels[i]}: {line}")
        sets = (SetExplanation("C", roles["C"], tuple(rows),
                               f"No node of C has F+1 = {F + 1} leader in-neighbours, and none has 2F+1 = {2 * F + 1} "
                               "in-neighbours outside C.",
                               ("node", "leader in-neighbours", f"count vs F+1 = {F + 1}", "in-neighbours outside C",
                                f"count vs 2F+1 = {2 * F + 1}")),)
        shown = set_text(roles["C"])
        headline = (f"The graph is not TLF robust with F = {F}: the non-leaders C = {shown} form a "
                    f"counterexample. No node of C hears from F+1 = {F + 1} leaders, and C is not "
                    f"{2 * F + 1}-reachable.")
        conclusion = (f"C = {shown} contains no leader and is nonempty.",
                      f"First condition fails: every node of C has fewer than F+1 = {F + 1} leader in-neighbours.",
                      f"Second condition fails: every node of C has fewer than 2F+1 = {2 * F + 1} in-neighbours "
                      "outside C, so C is not (2F+1)-reachable.")
        return Explanation("counterexample", headline, sets, conclusion, roles, text=tuple(text))

    def order_words(self) -> OrderWords:
        F = self.F
        return OrderWords(
            claim=f"TLF robustness with F = {F}",
            condition="at least F+1 leader in-neighbours, or at least 2F+1 in-neighbours among the leaders and the "
                      "nodes before it",
            headline=f"The graph is TLF robust with F = {F} with respect to the leaders, certified by an order of "
                     "the non-leaders.",
            summary=f"Each node has at least F+1 = {F + 1} leader in-neighbours, or at least 2F+1 = {2 * F + 1} "
                    "in-neighbours among the leaders and the nodes before it.",
            conclusion=("Take any nonempty set C of non-leaders, and its first node in this order.",
                        f"Either it hears from F+1 = {F + 1} leaders, or its 2F+1 = {2 * F + 1} supporting "
                        "in-neighbours all lie outside C: C meets one of the two conditions."),
            headers=("position", "node", "leader in-neighbours", f"count ≥ F+1 = {F + 1}?",
                     "supporting in-neighbours (leaders and earlier nodes)", f"count ≥ 2F+1 = {2 * F + 1}?"))

    def _order_row(self, D: Digraph, position: int, i: int, support: list[int]) -> NodeRow:
        F = self.F
        fed = sorted(D.in_neighbors[i] & self.leaders)
        meets = len(support) >= 2 * F + 1 or len(fed) >= F + 1
        return NodeRow(D.labels[i], labels(D, support), len(support), 2 * F + 1, meets, labels(D, fed), len(fed),
                       F + 1, cells=(str(position), str(D.labels[i]), set_of(D, fed),
                                     f"{len(fed)} ({'yes' if len(fed) >= F + 1 else 'no'})", set_of(D, support),
                                     f"{len(support)} ({'yes' if len(support) >= 2 * F + 1 else 'no'})"))
