"""One set: S is r-reachable."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any, ClassVar

from .. import definitions as defs
from ..errors import InternalError, InvalidParameter
from ..explanation import Explanation, NodeRow, SetExplanation, compare, labels, outside_rows, set_of
from ..graph import Digraph
from .base import Property, Witness, set_text_of

__all__ = ["RReachable"]


@dataclass(frozen=True, kw_only=True)
class RReachable(Property):
    """S is r-reachable: some i in S has |V_i \\ S| >= r."""

    name: ClassVar[str] = "r-reachable"
    meaning: ClassVar[str] = "some node of S has at least r in-neighbours outside S"
    parameters: ClassVar[tuple[str, ...]] = ("r", "S")
    counterexample_keys: ClassVar[tuple[str, ...]] = ("S",)
    proof_keys: ClassVar[tuple[str, ...] | str | None] = "node"
    holds_needs_proof: ClassVar[bool] = True  # the reaching node
    not_replayable: ClassVar[str] = (
        "an r-reachable counterexample is not replayable: one set that is not r-reachable does not by itself "
        "stop consensus (the agents outside it may simply agree with it); verify r-robust instead")

    r: int
    S: frozenset[int]

    def describe(self, D: Digraph | None = None) -> str:
        return f"the set {'S' if D is None else set_text_of(D, self.S)} is {self.r}-reachable"

    def statement(self, D: Digraph, holds: bool) -> str:
        return f"the set S = {set_text_of(D, self.S)} is {'' if holds else 'not '}{self.r}-reachable"

    def question(self, D: Digraph) -> str:
        return f"is the set S = {set_text_of(D, self.S)} {self.r}-reachable?"

    def is_counterexample(self, D: Digraph, witness: Witness) -> bool:
        # The set itself is the counterexample.
        return not defs.is_r_reachable(D, self.S, self.r)

    def is_proof(self, D: Digraph, witness: Witness) -> bool:
        node = witness.get("node")
        return node is not None and node in self.S and defs.outside_in_degree(D, node, self.S) >= self.r

    def check(self, D: Digraph, status: str, witness: Witness | None) -> None:
        if status == "none" and not (witness and self.is_proof(D, witness)):
            raise InternalError("engine returned a reaching node that does not reach")
        super().check(D, status, witness)

    def candidates(self, D: Digraph) -> Iterator[Witness]:
        yield {"S": self.S}

    def certificate(self, D: Digraph, status: str, witness: Witness | None) -> Any:
        # holds: the reaching node; fails: the set is already in the parameters.
        if status == "none" and witness and "node" in witness:
            return D.labels[witness["node"]]
        return None

    @classmethod
    def certificate_keys(cls, verdict: str) -> tuple[str, ...] | str | None:
        # fails: the set is the parameter S, so the certificate is null.
        return "node" if verdict == "holds" else None

    def witness_from(self, D: Digraph, verdict: str, certificate: Any, prefix: str = "") -> Witness | None:
        if verdict == "fails":
            return {"S": self.S}
        return super().witness_from(D, verdict, certificate, prefix)

    def _rows(self, D: Digraph) -> tuple[NodeRow, ...]:
        r = self.r
        return tuple(NodeRow(D.labels[i], labels(D, outside), len(outside), r, len(outside) >= r,
                             cells=(str(D.labels[i]), set_of(D, outside), compare(len(outside), r)))
                     for i, outside in outside_rows(D, self.S))

    def _headers(self) -> tuple[str, ...]:
        return ("node", "in-neighbours outside S", f"count vs r = {self.r}")

    def explain_counterexample(self, D: Digraph, witness: Witness | None, roles: dict[str, Any]) -> Explanation:
        r = self.r
        roles["S"] = tuple(D.label_list(self.S))
        if not self.is_counterexample(D, {"S": self.S}):
            raise InvalidParameter(f"the result says the set is not {r}-reachable, but it is in this graph")
        block = SetExplanation("S", roles["S"], self._rows(D), f"Every node of S has fewer than r = {r} "
                               "in-neighbours outside S.", self._headers())
        return Explanation("counterexample", f"The set S is not {r}-reachable: no node of S has {r} or more "
                           "in-neighbours outside S.", (block,), (), roles,
                           text=("no node of the set has enough in-neighbours outside it",))

    def explain_proof(self, D: Digraph, witness: Witness, roles: dict[str, Any]) -> Explanation:
        r = self.r
        roles["S"] = tuple(D.label_list(self.S))
        if not self.is_proof(D, witness):
            raise InvalidParameter(f"the witness does not check: it is not a node of S with {r} in-neighbours outside S")
        node = D.labels[witness["node"]]
        block = SetExplanation("S", roles["S"], self._rows(D), f"Node {node} reaches the threshold r = {r}.",
                               self._headers())
        return Explanation("witness", f"The set S is {r}-reachable: node {node} has at least {r} in-neighbours "
                           "outside S.", (block,), (), roles, text=(f"witness: node {node}",))

    def explain(self, D: Digraph, verdict: str, witness: Witness | None, engine: str = "") -> Explanation:
        if verdict == "holds" and not witness:
            raise InvalidParameter(f"the witness does not check: it is not a node of S with {self.r} in-neighbours "
                                   "outside S")
        return super().explain(D, verdict, witness, engine)

