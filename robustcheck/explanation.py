"""What a certificate shows, node by node, as plain data: the one explanation both outputs render.

Each property type explains its own certificates
(:meth:`robustcheck.properties.Property.explain`) into an :class:`Explanation`;
nothing here knows which property it is. Two renderers read it:

* the command line (:func:`robustcheck.text.format_result`) prints
  :attr:`Explanation.text`, the short lines under the verdict;
* the report (:mod:`robustcheck.report`) lays out :attr:`~Explanation.headline`,
  one table per :class:`SetExplanation` (its :attr:`~SetExplanation.headers`
  and each row's :attr:`~NodeRow.cells`) and :attr:`~Explanation.conclusion`,
  as HTML and as Markdown.

Both are written from the same counts in the same call, so the text and the
report cannot disagree. Labels are kept as they are; every renderer makes
them printable (or escapes them) itself.
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Mapping
from dataclasses import dataclass, field

from .graph import Digraph
from .setwriting import set_text

__all__ = ["NodeRow", "SetExplanation", "Explanation", "outside_rows", "compare", "labels", "set_of"]


@dataclass(frozen=True)
class NodeRow:
    """One node of a certificate set and the counts that decide its role.

    ``neighbours`` are the in-neighbours that count (outside the set, or, for
    an order, among the leaders and earlier nodes), ``count`` their number and
    ``meets`` whether the node meets the property's condition. For TLF,
    ``leader_neighbours`` and ``leader_count`` are compared with
    ``leader_threshold`` = F+1. ``cells`` is the row of the set's table (one
    cell per header) and ``text`` the command line's words after the label.
    """

    label: Hashable
    neighbours: tuple[Hashable, ...]
    count: int
    threshold: int
    meets: bool
    leader_neighbours: tuple[Hashable, ...] = ()
    leader_count: int | None = None
    leader_threshold: int | None = None
    cells: tuple[str, ...] = ()
    text: str = ""


@dataclass(frozen=True)
class SetExplanation:
    """A named set (S1, S2, C, the order, the set S) with one row per node and its table's headers."""

    name: str
    members: tuple[Hashable, ...]
    rows: tuple[NodeRow, ...]
    summary: str
    headers: tuple[str, ...] = ()


@dataclass(frozen=True)
class Explanation:
    """What the certificate shows: the report's headline, per-set tables and conclusion, and the text lines.

    ``kind`` is ``counterexample``, ``order``, ``witness``, ``proof`` or
    ``unknown``; ``roles`` maps each named set (and the leaders) to its labels,
    for the figure.
    """

    kind: str
    headline: str
    sets: tuple[SetExplanation, ...] = ()
    conclusion: tuple[str, ...] = ()
    roles: Mapping[str, tuple[Hashable, ...]] = field(default_factory=dict)
    text: tuple[str, ...] = ()


def compare(count: int, threshold: int) -> str:
    """A table cell comparing a count with its threshold: ``2 < 3``, ``3 ≥ 3``."""
    return f"{count} {'≥' if count >= threshold else '<'} {threshold}"


def outside_rows(D: Digraph, members: frozenset[int]) -> list[tuple[int, list[int]]]:
    """Each member of the set in node order with its in-neighbours outside the set (sorted)."""
    return [(i, sorted(D.in_neighbors[i] - members)) for i in sorted(members)]


def labels(D: Digraph, nodes: Iterable[int]) -> tuple[Hashable, ...]:
    """The labels of ``nodes``, in the order given."""
    return tuple(D.labels[i] for i in nodes)


def set_of(D: Digraph, nodes: Iterable[int]) -> str:
    """``{a, b}``: the labels of ``nodes`` in the order given, as every output writes a set."""
    return set_text(labels(D, nodes))
