"""The arcs a repair may add: reading a candidates file, and resolving labels to indices.

A candidates file lists the arcs that may be added (for instance the links
the radios can physically make), one arc ``u -> v`` per entry, in one of
three formats chosen by the extension:

* **edge list** (any extension but ``.csv`` and ``.json``): a line ``u v``,
  ``u v cost`` or ``u v {'cost': 2, ...}`` (a data column as
  ``nx.write_edgelist`` writes it), split by the graph reader's own line
  reader, :func:`~robustcheck.io.edgelist.edge_lines` (its token checks, and
  :func:`~robustcheck.io.edgelist.data_column`: a literal, never evaluated);
  ``#`` starts a comment and so does a line starting with ``%``. With
  ``--cost ATTR`` a third column that is a number is the cost whatever
  ATTR's name, and a dict's ATTR is; without it they are ignored.
* **CSV** (``.csv``): a header row naming the columns ``source`` and
  ``target`` (or ``u``/``v``, ``from``/``to``) and, with ``--cost ATTR``, the
  column ``ATTR``; rows split by the graph reader's CSV rules
  (:func:`~robustcheck.io.csvfile.csv_rows`).
* **JSON** (``.json``): a list of arcs, or an object with the list under
  ``edges``, ``links`` or ``arcs`` (node-link JSON). An arc is an object
  ``{"source": u, "target": v, ATTR: cost}`` or an array ``[u, v]`` /
  ``[u, v, cost]``.

Labels are resolved against the graph with :meth:`Digraph.resolve`
(``by_text``, so the text ``7`` names the node 7). Costs must be finite and
nonnegative. An arc already in the graph costs nothing and is dropped; a
self-loop is an error (W-MSR ignores self-loops, so one cannot help); an arc
listed twice with different costs is an error. Every problem is one
:class:`~robustcheck.errors.GraphInputError` naming the file.
"""

from __future__ import annotations

import os
from collections.abc import Hashable, Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

from ..errors import GraphInputError, InvalidParameter
from ..graph import Digraph
from ..io import parse_json
from .problem import Arc, cost_value, scale_costs

__all__ = ["CandidateArcs", "read_candidates", "resolve_candidates"]

_ENDS = (("source", "target"), ("u", "v"), ("from", "to"))


@dataclass(frozen=True)
class CandidateArcs:
    """Candidate arcs by label with their costs, as read from a file (or given to the API).

    ``costs`` maps ``(u, v)`` (u -> v) to its cost; ``weighted`` says whether
    the costs came from the file (``--cost``) or are all 1.
    """

    costs: Mapping[tuple[Hashable, Hashable], float]
    weighted: bool = False
    path: str | None = None
    already_present: int = 0
    notes: tuple[str, ...] = field(default=())


def _number(path: str, where: str, value: Any, attribute: str) -> float:
    try:
        return cost_value(value)
    except InvalidParameter as error:
        raise GraphInputError(path, f"{where}: {attribute!r}: {error}") from None


def _rows_edgelist(path: str, text: str, attribute: str | None) -> Iterable[tuple[str, Any, Any, Any]]:
    """The lines of an edge list, split by the graph reader's own line reader
    (:func:`robustcheck.io.edgelist.edge_lines`: its comments, token checks and data columns)."""
    from ..io.edgelist import edge_lines

    for number, ends, data in edge_lines(path, text):
        where = f"line {number}"
        if len(ends) != 2:
            raise GraphInputError(path, f"{where}: expected 'u v' or 'u v cost', got {len(ends)} tokens: "
                                        f"{' '.join(ends)!r}")
        if attribute is None:
            yield where, ends[0], ends[1], None
            continue
        if data is None:
            raise GraphInputError(path, f"{where}: a cost is asked for (--cost), but the line has none "
                                        "(expected 'u v cost')")
        if attribute not in data:
            bare = _bare_number(text, number)
            if bare is None:
                raise GraphInputError(path, f"{where}: a cost is asked for (--cost {attribute}), but the data "
                                            f"column has no {attribute!r}")
            yield where, ends[0], ends[1], bare
            continue
        yield where, ends[0], ends[1], data[attribute]


def _bare_number(text: str, number: int) -> Any:
    """The number of a third column that is one number (``u v 2.5``), not a dict: the cost whatever
    --cost names; None for a dict."""
    line = text.splitlines()[number - 1].split("#", 1)[0]
    if "{" in line:
        return None
    return line.split()[2]


def _rows_csv(path: str, text: str, attribute: str | None) -> Iterable[tuple[str, Any, Any, Any]]:
    """The rows of a CSV file, split by the graph reader's CSV rules (:func:`robustcheck.io.csvfile.csv_rows`)."""
    from ..io.csvfile import csv_rows

    rows = csv_rows(path, text, ",")
    first = next(rows, None)
    if first is None:
        raise GraphInputError(path, "is empty: a CSV candidates file needs a header row (source,target)")
    names = first[1]
    lowered = [h.lower() for h in names]
    ends = next(((lowered.index(a), lowered.index(b)) for a, b in _ENDS if a in lowered and b in lowered), None)
    if ends is None:
        raise GraphInputError(path, f"the CSV header {','.join(names)!r} has no source and target columns "
                                    "(name them source,target or u,v or from,to)")
    cost_column = None
    if attribute is not None:
        if attribute not in names:
            raise GraphInputError(path, f"the CSV header {','.join(names)!r} has no cost column {attribute!r}")
        cost_column = names.index(attribute)
    for number, row in rows:
        where = f"line {number}"
        if len(row) != len(names):
            raise GraphInputError(path, f"{where}: {len(row)} fields, but the header has {len(names)}")
        yield where, row[ends[0]], row[ends[1]], None if cost_column is None else row[cost_column]


def _rows_json(path: str, text: str, attribute: str | None) -> Iterable[tuple[str, Any, Any, Any]]:
    data = parse_json(path, text)  # the readers' limits: digits, nesting, NaN and overflowing numbers
    if isinstance(data, dict):
        key = next((k for k in ("edges", "links", "arcs") if k in data), None)
        if key is None:
            raise GraphInputError(path, "a JSON candidates file is a list of arcs, or an object with the list under "
                                        "'edges', 'links' or 'arcs'")
        data = data[key]
    if not isinstance(data, list):
        raise GraphInputError(path, "the arcs must be a JSON list")
    for number, item in enumerate(data, start=1):
        where = f"arc {number}"
        if isinstance(item, dict):
            if "source" not in item or "target" not in item:
                raise GraphInputError(path, f"{where}: an arc object needs 'source' and 'target'")
            if attribute is not None and attribute not in item:
                raise GraphInputError(path, f"{where}: no cost attribute {attribute!r}")
            yield where, item["source"], item["target"], None if attribute is None else item[attribute]
        elif isinstance(item, list) and len(item) in (2, 3):
            if attribute is not None and len(item) != 3:
                raise GraphInputError(path, f"{where}: a cost is asked for (--cost), but {item!r} has none")
            yield where, item[0], item[1], item[2] if attribute is not None else None
        else:
            raise GraphInputError(path, f"{where}: {item!r} is not an arc (an object with source and target, or "
                                        "[u, v] or [u, v, cost])")


def read_candidates(path: str | os.PathLike, D: Digraph, cost: str | None = None) -> CandidateArcs:
    """The candidate arcs of the file ``path`` for the digraph ``D`` (module docstring for the formats).

    ``cost`` names the cost attribute (``--cost ATTR``); without it every
    arc costs 1.

    Raises
    ------
    GraphInputError
        Naming the file: unreadable, malformed, an unknown node, a self-loop,
        a bad cost, or an arc listed twice with different costs.
    """
    from ..io import read_text_file

    path = os.fspath(path)
    if os.path.isdir(path):
        raise GraphInputError(path, "is a directory, not a candidates file")
    text = read_text_file(path, "candidates")
    suffix = os.path.splitext(path)[1].lower()
    if suffix == ".csv":
        rows = _rows_csv(path, text, cost)
    elif suffix == ".json":
        rows = _rows_json(path, text, cost)
    else:
        rows = _rows_edgelist(path, text, cost)
    costs: dict[tuple[Hashable, Hashable], float] = {}
    present = 0
    for where, u, v, value in rows:
        ends = []
        for label in (u, v):
            try:
                ends.append(D.labels[D.resolve_each([label], "the arc", by_text=True)[0]])
            except InvalidParameter:
                raise GraphInputError(path, f"{where}: names {label!r}, which is not a node of the graph") from None
        a, b = ends
        if a == b:
            raise GraphInputError(path, f"{where}: the self-loop {a!r} -> {b!r} cannot be a candidate (W-MSR "
                                        "ignores self-loops)")
        c = 1.0 if cost is None else _number(path, where, value, cost)
        if D.index[a] in D.in_neighbors[D.index[b]]:
            present += 1
            continue
        if (a, b) in costs and costs[(a, b)] != c:
            raise GraphInputError(path, f"{where}: the arc {a!r} -> {b!r} is listed twice with different costs "
                                        f"({costs[(a, b)]:g} and {c:g})")
        costs[(a, b)] = c
    if cost is not None:
        try:  # the exact scaling to whole units (repair.problem.scale_costs), refused here naming the file
            scale_costs(costs.values())
        except InvalidParameter as error:
            raise GraphInputError(path, str(error)) from None
    notes = (f"{present} listed arc(s) are already in the graph and were dropped",) if present else ()
    return CandidateArcs(costs, weighted=cost is not None, path=path, already_present=present, notes=notes)


def resolve_candidates(D: Digraph, candidates: Any, *, undirected: bool = False
                       ) -> tuple[list[Arc] | None, dict[Arc, float]]:
    """Candidate arcs given by label (the API's ``candidates``), by index with their costs.

    With ``undirected`` each candidate names an edge {u, v} (either
    orientation); the same edge listed twice with different costs is an
    error.

    ``candidates`` is None (every arc not in D, cost 1), a
    :class:`CandidateArcs`, a mapping ``{(u, v): cost}``, or an iterable of
    pairs ``(u, v)`` (cost 1) or triples ``(u, v, cost)``.

    Raises
    ------
    InvalidParameter
        For a label that is not a node, a self-loop, a malformed arc, or a
        cost that is negative or not finite.
    """
    if candidates is None:
        return None, {}
    if isinstance(candidates, CandidateArcs):
        items: Iterable[Any] = ((u, v, c) for (u, v), c in candidates.costs.items())
    elif isinstance(candidates, Mapping):
        items = ((key[0], key[1], c) for key, c in candidates.items())
    elif isinstance(candidates, (str, bytes)):
        raise InvalidParameter("candidates must be arcs (u, v), not a string; read a file with read_candidates")
    else:
        items = candidates
    arcs: list[Arc] = []
    costs: dict[Arc, float] = {}
    for item in items:
        try:
            u, v, *rest = item
        except (TypeError, ValueError):
            raise InvalidParameter(f"candidate {item!r} is not an arc (u, v) or (u, v, cost)") from None
        if len(rest) > 1:
            raise InvalidParameter(f"candidate {item!r} is not an arc (u, v) or (u, v, cost)")
        j, i = D.resolve_each([u, v], "a candidate arc")
        if i == j:
            raise InvalidParameter(f"candidate {item!r} is a self-loop, which W-MSR ignores")
        try:
            c = cost_value(rest[0]) if rest else 1.0
        except InvalidParameter as error:
            raise InvalidParameter(f"candidate ({u!r}, {v!r}): {error}") from None
        if j in D.in_neighbors[i]:
            continue
        if undirected and (i, j) in costs:
            if costs[(i, j)] != c:
                raise InvalidParameter(f"candidate {item!r}: the edge is listed twice with different costs "
                                       f"({costs[(i, j)]:g} and {c:g})")
            continue
        arcs.append((j, i))
        costs[(j, i)] = c
    return arcs, costs
