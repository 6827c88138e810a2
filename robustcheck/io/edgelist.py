"""Edge lists: ``u v`` is the edge u -> v; a line with one token declares a node.

:func:`read_edgelist` tries :func:`parse_fast` (numpy, for files of integer
labels only) and otherwise :func:`parse_general`; on every file the fast
path accepts, both give the same digraph. With a ``delimiter`` (``--delimiter
';'``) the two ends of an edge are separated by that character instead of
whitespace, so labels may contain spaces and commas; the numpy path is then
not used. A ``.tsv`` file is an edge list with the delimiter tab.

Data columns, as ``nx.read_edgelist`` reads them: after the two ends, a
literal dict ``{'weight': 4, 'color': 'red'}`` (``nx.write_edgelist``'s
default, ``data=True``) gives the edge's attributes, and a single number
``4`` (``nx.write_weighted_edgelist``) its ``weight``. The dict is parsed
safely (:func:`ast.literal_eval`, never ``eval``), from at most
:data:`MAX_DATA` characters, and must map names to scalars (numbers,
strings, booleans). The attributes are kept in
:attr:`~robustcheck.io.LoadedGraph.edge_data` for ``simulate --weights
file``; they do not change the graph.

Headers (docs/definitions.md, *Files*): :func:`header_line` decides whether
the first non-comment line is a header. ``#`` starts a comment anywhere; a
line whose first token starts with ``%`` is a comment (KONECT files).
"""

from __future__ import annotations

import ast
import math
from collections.abc import Iterator
from typing import Any

import numpy as np

from ..errors import GraphInputError
from ._common import BAD_TOKEN, INTEGER, Parsed, check_tokens, fast_or_general, from_text_indices, text_number
from ._scan import first_appearance, integer_tokens

__all__ = ["read_edgelist", "read_tsv", "parse_fast", "parse_general", "edge_lines", "data_column", "header_line",
           "MAX_DATA"]

#: The longest data column read, in characters; a longer one is refused before it is parsed.
MAX_DATA = 4096

#: An integer attribute beyond this has no floating-point value (a weight or a cost must have one).
_LARGEST = int(1.7976931348623157e308)


def read_edgelist(path: str, text: str, undirected: bool, delimiter: str | None = None,
                  header: bool | None = None) -> Parsed:
    """The nodes (in order of first appearance) and edges of an edge list.

    ``header``: True skips the first non-comment line, False reads it as
    data, None (the default) skips it only when :func:`header_line` finds
    it is a header, with a warning, and warns when it may be one.
    """
    notes: list[str] = []
    skip = _first_line(text) if header else None
    if header is None:
        verdict = _header_verdict(text, delimiter)
        if verdict is not None:
            kind, number, shown = verdict
            if kind == "header":
                skip = number, shown
                notes.append(f"{path}: line {number} {shown!r} looks like a header (its labels are not integers "
                             "and appear on no other line); skipped (--no-header reads it as an edge)")
            else:
                notes.append(f"{path}: line {number} {shown!r} may be a header (its two labels appear on no other "
                             "line); read as an edge (--header skips it, --no-header silences this warning)")
    if skip is not None:
        text = _blank_line(text, skip[0])
    parsed = fast_or_general(parse_fast, parse_general, path, text, undirected, delimiter)
    parsed.notes.extend(notes)
    return parsed


def read_tsv(path: str, text: str, undirected: bool, delimiter: str | None = None,
             header: bool | None = None) -> Parsed:
    """A ``.tsv`` file: an edge list whose fields are separated by tabs (unless ``delimiter`` says otherwise)."""
    return read_edgelist(path, text, undirected, "\t" if delimiter is None else delimiter, header)


def parse_fast(text: str, undirected: bool) -> Parsed | None:
    """The edge list as index arrays, or None unless every token is an integer and no line has 3+."""
    scanned = integer_tokens(text)
    if scanned is None:
        return None
    values, begins = scanned
    continues = ~begins
    if bool((continues[1:] & continues[:-1]).any()):
        return None  # a line with three or more tokens: parse_general reads its data column
    labels, index = first_appearance(values)
    second = np.flatnonzero(continues)  # the v of each line "u v"; u is the token before it
    return Parsed(labels, [], not undirected, index_arcs=(index[second - 1], index[second]))


def _comment_free(raw: str) -> str:
    return raw.split("#", 1)[0] if "#" in raw else raw


def _is_comment(line: str) -> bool:
    return not line.strip() or line.lstrip().startswith("%")


_number = text_number  # the number a weight column holds (an int when canonical), or None


def data_column(path: str, number: int, text: str) -> dict[str, Any]:
    """The attributes a data column gives: a literal dict of scalars, or one number (the ``weight``).

    Raises GraphInputError naming the line for anything else: a column
    longer than :data:`MAX_DATA`, text that is not a Python literal, a
    literal that is not a dict, a key that is not a string or a value that
    is not a number, string or boolean.
    """
    text = text.strip()
    if not text.startswith("{"):
        value = _number(text)
        if value is None:
            raise GraphInputError(path, f"line {number}: the third column {text!r} is not a number (a weight) "
                                        "or a dict of edge attributes such as {'weight': 1}")
        return {"weight": value}
    if len(text) > MAX_DATA:
        raise GraphInputError(path, f"line {number}: the data column has {len(text)} characters, more than the "
                                    f"{MAX_DATA} robustcheck reads")
    try:
        value = ast.literal_eval(text)
    except (ValueError, TypeError, SyntaxError, MemoryError, RecursionError):
        raise GraphInputError(path, f"line {number}: the data column is not a literal dict such as "
                                    "{'weight': 1} (as networkx's write_edgelist writes it)") from None
    if not isinstance(value, dict):
        raise GraphInputError(path, f"line {number}: the data column is a {type(value).__name__}, not a dict of "
                                    "edge attributes such as {'weight': 1}")
    for key, item in value.items():
        if not isinstance(key, str):
            raise GraphInputError(path, f"line {number}: the data column has the key {key!r}; attribute names "
                                        "are strings")
        if not isinstance(item, (bool, int, float, str)):
            raise GraphInputError(path, f"line {number}: the attribute {key!r} is a {type(item).__name__}; "
                                        "robustcheck reads numbers, strings and booleans")
        if isinstance(item, int) and not isinstance(item, bool) and abs(item) > _LARGEST:
            raise GraphInputError(path, f"line {number}: the attribute {key!r} is an integer of "
                                        f"{len(str(abs(item)))} digits, beyond any floating-point number")
        if isinstance(item, float) and not math.isfinite(item):
            raise GraphInputError(path, f"line {number}: the attribute {key!r} is {item!r}; NaN and infinite "
                                        "numbers are not read")
    return value


def _split(raw: str, delimiter: str | None) -> list[str]:
    """At most three fields: the two ends and the rest (a data column), stripped."""
    if delimiter is None:
        return raw.split(None, 2)
    return [field.strip() for field in raw.split(delimiter, 2)]


def edge_lines(path: str, text: str, delimiter: str | None = None
               ) -> Iterator[tuple[int, list[str], dict[str, Any] | None]]:
    """``(line number, ends, attributes)`` for every edge or node line of an edge list.

    ``ends`` is ``[u, v]`` or ``[u]`` (a node); ``attributes`` is the data
    column read by :func:`data_column`, or None when the line has none.
    Errors name the line: a bad token in a label, an empty label between
    delimiters, more than three columns.
    """
    check = BAD_TOKEN.search(text) is not None  # else no line can hold a bad token
    for number, raw in enumerate(text.splitlines(), start=1):
        raw = _comment_free(raw)
        if _is_comment(raw):
            continue
        fields = _split(raw, delimiter)
        data: dict[str, Any] | None = None
        if len(fields) == 3 and fields[2].startswith("{"):
            data = data_column(path, number, fields[2])
            fields = fields[:2]
        else:
            fields = raw.split() if delimiter is None else [field.strip() for field in raw.split(delimiter)]
            if len(fields) == 3 and all(fields) and _number(fields[2]) is not None:
                data = {"weight": _number(fields[2])}
                fields = fields[:2]
        if delimiter is None:
            if check and BAD_TOKEN.search(" ".join(fields)):
                check_tokens(path, number, fields, "separate the two ends of an edge with whitespace; a data column "
                                                   "is a number or a dict such as {'weight': 1}")
            if len(fields) > 2:
                raise GraphInputError(
                    path, f"line {number}: expected 'u v' (an edge), 'u v DATA' or a single node, got "
                          f"{len(fields)} tokens: {' '.join(fields)!r} (a data column is one number, the weight, "
                          "or a dict such as {'weight': 1}; for labels with spaces, separate the two ends with "
                          "another character and pass --delimiter)")
        else:
            if not all(fields):
                raise GraphInputError(path, f"line {number}: an empty label between two {delimiter!r} delimiters "
                                            f"(or at the end of the line): {raw.strip()!r}")
            if len(fields) > 2:
                raise GraphInputError(
                    path, f"line {number}: expected 'u{delimiter}v' (an edge), 'u{delimiter}v{delimiter}DATA' or a "
                          f"single node, got {len(fields)} labels: {delimiter.join(fields)!r} (a data column is one "
                          "number, the weight, or a dict such as {'weight': 1})")
        yield number, fields, data


def parse_general(path: str, text: str, undirected: bool, delimiter: str | None = None) -> Parsed:
    """The edge list, one line at a time: any labels, data columns, and the error messages."""
    index: dict[str, int] = {}
    number_of = index.setdefault  # number_of(token, len(index)): its position, a new one if unseen
    sources: list[int] = []
    targets: list[int] = []
    data: list[tuple[int, int, int, dict[str, Any], bool]] = []
    for number, ends, attributes in edge_lines(path, text, delimiter):
        if len(ends) == 2:
            sources.append(number_of(ends[0], len(index)))
            targets.append(number_of(ends[1], len(index)))
            if attributes is not None:
                data.append((number, sources[-1], targets[-1], attributes, undirected))
        else:
            number_of(ends[0], len(index))
    parsed = from_text_indices(index, sources, targets, not undirected)
    parsed.edge_data = data
    return parsed


# -- headers --------------------------------------------------------------

def _first_line(text: str) -> tuple[int, str] | None:
    """The number and text of the first non-comment line, or None.

    Reads the text in growing prefixes, so a large file is not split into
    lines just to find its first one; the numbers are those of
    :meth:`str.splitlines` on the whole text.
    """
    size = 4096
    while True:
        whole = size >= len(text)
        lines = text[:size].splitlines()
        for number, raw in enumerate(lines if whole else lines[:-1], start=1):  # the last may be cut short
            raw = _comment_free(raw)
            if not _is_comment(raw):
                return number, raw.strip()
        if whole:
            return None
        size *= 8


def _ends(raw: str, delimiter: str | None) -> list[str]:
    """A line's labels: its first two fields."""
    return _split(raw, delimiter)[:2]


def _header_verdict(text: str, delimiter: str | None) -> tuple[str, int, str] | None:
    """``("header", number, text)``, ``("maybe", number, text)`` or None for the first non-comment line.

    The rule (docs/definitions.md, *Files*): the line is a header when its
    first two fields are labels that are not integers and every label of
    every other line is a (canonical) integer, so the two appear nowhere
    else (reading it as an edge would add two string nodes to a graph of
    integers); and when its two labels appear on no other line and its
    third field is neither a number nor a dict (``source target weight``:
    the line cannot be an edge). It *may* be one when its two non-integer
    labels appear on no other line of a file of other labels. Files whose
    first line starts with an integer (every large integer file) are not
    scanned.
    """
    first = _first_line(text)
    if first is None:
        return None
    number, shown = first
    ends = _ends(shown, delimiter)
    if len(ends) < 2 or any(INTEGER.match(end) for end in ends):
        return None
    names = set(ends)
    fields = _split(shown, delimiter)
    named = len(fields) == 3 and not fields[2].startswith("{") and _number(fields[2]) is None  # "weight"
    integers, elsewhere, others = True, False, False
    for at, raw in enumerate(text.splitlines(), start=1):
        if at <= number:
            continue
        raw = _comment_free(raw)
        if _is_comment(raw):
            continue
        for label in _ends(raw, delimiter):
            others = True
            integers = integers and INTEGER.match(label) is not None
            elsewhere = elsewhere or label in names
        if elsewhere and not integers:
            return None
    if not others or elsewhere:
        return None
    return ("header" if integers or named else "maybe"), number, shown


def header_line(text: str, delimiter: str | None = None) -> tuple[int, str] | None:
    """The number and text of the first non-comment line when the header rule skips it, else None."""
    verdict = _header_verdict(text, delimiter)
    return None if verdict is None or verdict[0] != "header" else verdict[1:]


def _blank_line(text: str, number: int) -> str:
    """``text`` with line ``number`` emptied, so every other line keeps its number."""
    lines = text.splitlines(keepends=True)
    line = lines[number - 1]
    lines[number - 1] = line[len(line.rstrip("\r\n\x0b\x0c\x1c\x1d\x1e\x85\u2028\u2029")):]
    return "".join(lines)
