"""CSV edge lists, as pandas and networkx write them (``df.to_csv``, ``nx.to_pandas_edgelist``).

The first row is a header naming the columns; the columns ``source`` and
``target`` (any case) are the two ends of each edge, ``source -> target``.
Every other named column (``weight``, ``cost``, attributes) is kept as an
edge attribute under its lower-case name, in
:attr:`~robustcheck.io.LoadedGraph.edge_data` (a canonical number as a
number, other text as text, an empty field left out); it does not change
the graph, and pandas's unnamed index column is ignored. ``robustcheck
simulate --weights file`` reads the ``weight`` attribute. Fields follow the CSV
rules (RFC 4180): a field in double quotes may hold the delimiter, so labels
such as ``"(0, 1)"`` or ``Evelyn Jefferson`` are read whole. A row whose
target is empty declares its source as a node (an isolated node, if no
edge names it). Blank rows are skipped; there are no comments.

The delimiter is ``,`` unless ``--delimiter`` says otherwise (``tab`` for
tab-separated files). Edges are directed unless ``undirected``, as in the
other text formats, and the all-or-nothing integer rule applies to labels
(docs/definitions.md, *Files*).

Large files of integer labels with exactly the header ``source,target`` are
read by the numpy path of the edge lists.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Iterator
from typing import Any

import numpy as np

from ..errors import GraphInputError
from ._common import Parsed, from_text_indices, text_number
from ._scan import first_appearance, integer_tokens

__all__ = ["read_csv", "csv_rows", "ENDS"]

#: The column names of the two ends of an edge (pandas/networkx's defaults).
ENDS = ("source", "target")


def csv_rows(path: str, text: str, delimiter: str) -> Iterator[tuple[int, list[str]]]:
    """(line number, stripped fields) of every non-blank row; errors name the line."""
    reader = csv.reader(io.StringIO(text, newline=""), delimiter=delimiter, strict=True)
    try:
        for row in reader:
            if not row or not any(field.strip() for field in row):
                continue
            yield reader.line_num, [field.strip() for field in row]
    except csv.Error as error:
        raise GraphInputError(path, f"line {reader.line_num}: not valid CSV ({error})") from None


def _header(path: str, header: list[str], delimiter: str) -> dict[str, int]:
    """Column positions by lower-case name; source and target must be among them."""
    names = [name.lower() for name in header]
    missing = [end for end in ENDS if end not in names]
    if missing:
        raise GraphInputError(
            path, f"line 1: the header {delimiter.join(header)!r} has no {' and no '.join(repr(m) for m in missing)} "
                  f"column; a CSV edge list starts with a header naming the columns source and target (as "
                  f"pandas and networkx write them), e.g. 'source{delimiter}target'")
    for name in ENDS:
        if names.count(name) > 1:
            raise GraphInputError(path, f"line 1: the header names the column {name!r} twice")
    return {name: position for position, name in reversed(list(enumerate(names)))}


def _fast(text: str, delimiter: str, undirected: bool) -> Parsed | None:
    """The numpy path: header exactly ``source,target`` and two integers on every row."""
    first, _, body = text.partition("\n")
    if [cell.strip().lower() for cell in first.split(delimiter)] != list(ENDS) or delimiter not in ",;\t":
        return None
    if '"' in body or "#" in body:
        return None  # quoting, or a character the edge-list scanner would take for a comment
    scanned = integer_tokens(body.replace(delimiter, " "))
    if scanned is None:
        return None
    values, begins = scanned
    if values.size != 2 * int(np.count_nonzero(begins)) or not bool(begins[0::2].all()):
        return None  # a row without two fields: the general path names it
    if body.count(delimiter) != values.size // 2:
        return None  # an empty field next to a delimiter (",5", "5,,6")
    labels, index = first_appearance(values)
    return Parsed(labels, [], not undirected, index_arcs=(index[0::2], index[1::2]))


def read_csv(path: str, text: str, undirected: bool, delimiter: str | None = None) -> Parsed:
    """The nodes (in order of first appearance) and edges of a CSV edge list."""
    delimiter = "," if delimiter is None else delimiter
    fast = _fast(text, delimiter, undirected)
    if fast is not None:
        return fast
    rows = csv_rows(path, text, delimiter)
    first = next(rows, None)
    if first is None:
        return Parsed([], [], not undirected)
    columns = _header(path, first[1], delimiter)
    width = len(first[1])
    source_at, target_at = columns["source"], columns["target"]
    # The attribute columns: named, not an end (a repeated name: its first column, as for the ends).
    extra = [(name, at) for name, at in columns.items() if name and name not in ENDS]
    index: dict[str, int] = {}
    number_of = index.setdefault
    sources: list[int] = []
    targets: list[int] = []
    data: list[tuple[int, int, int, dict[str, Any], bool]] = []
    for number, row in rows:
        if len(row) != width:
            raise GraphInputError(path, f"line {number}: {len(row)} fields, but the header has {width}")
        source, target = row[source_at], row[target_at]
        if not source:
            raise GraphInputError(path, f"line {number}: the source field is empty")
        if target:
            sources.append(number_of(source, len(index)))
            targets.append(number_of(target, len(index)))
            if extra:
                attributes = {name: _value(row[at]) for name, at in extra if row[at]}
                data.append((number, sources[-1], targets[-1], attributes, undirected))
        else:
            number_of(source, len(index))
    parsed = from_text_indices(index, sources, targets, not undirected)
    parsed.edge_data = data
    return parsed


def _value(text: str) -> Any:
    """An attribute field: the number it holds (:func:`~robustcheck.io._common.text_number`), else its text."""
    number = text_number(text)
    return text if number is None else number

