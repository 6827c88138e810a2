"""What a repair method hands back to :func:`robustcheck.repair.repair`, by node index."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from .problem import Arc

__all__ = ["Outcome"]


@dataclass
class Outcome:
    """One method's answer, before the front end re-verifies it and turns indices into labels.

    ``status``: ``optimal`` (``lower`` equals the cost of ``arcs``, proved),
    ``unknown`` (a limit stopped an exact search: ``arcs`` is the best repair
    found, ``lower`` still proved), ``upper-bound`` (a heuristic repair:
    ``lower`` is a weaker proved bound) or ``impossible``. ``proof`` says in
    words what proves ``lower``; ``proof_kind`` names the kind of proof;
    ``cuts`` are the counterexamples of D (by index) behind it; ``order``, when
    given, is an order certificate of D + arcs, which the front end re-checks
    with the definitions instead of deciding D + arcs again.
    """

    status: str
    arcs: list[Arc] | None
    lower: float
    proof: str
    proof_kind: str
    method: str
    master: str | None = None
    engine: str | None = None
    leaders_added: list[int] | None = None
    cuts: list[Mapping[str, Any]] = field(default_factory=list)
    counterexample: Mapping[str, Any] | None = None
    reason: str | None = None
    #: An order certificate of D + arcs (followers by index) when the method has one (the greedy).
    order: list[int] | None = None
    stats: dict[str, Any] = field(default_factory=dict)
