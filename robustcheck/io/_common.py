"""What every format reader shares: the parsed-graph record, the label rules, file reading.

Nothing here prints; every problem is a :class:`~robustcheck.errors.GraphInputError`
naming the file.
"""

from __future__ import annotations

import json
import math
import os
import re
from collections.abc import Callable, Hashable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from ..errors import GraphInputError
from ..graph import Digraph

__all__ = ["FORMATS", "INTEGER", "BAD_TOKEN", "check_tokens", "DIRECTED_ONLY", "MAX_DIGITS", "InputLimit", "LoadedGraph", "EdgeData", "EdgeRecords", "Parsed",
           "detect_format", "integer_labels", "check_label", "parse_json", "leader_flag", "read_text_file",
           "token_lines", "from_text_indices", "fast_or_general", "text_number"]

FORMATS: dict[str, tuple[str, ...]] = {
    "json": (".json",),
    "graphml": (".graphml", ".xml"),
    "gml": (".gml",),
    "edgelist": (".edgelist", ".edges", ".txt"),
    "tsv": (".tsv",),  # an edge list whose two ends (and data column) are separated by tabs
    "adjlist": (".adjlist", ".adj"),
    "csv": (".csv",),  # robustcheck.io.csvfile: source,target header, as pandas writes edge lists
}

#: Canonical decimal integers only, so that "022" and "-0" keep their text.
INTEGER = re.compile(r"(0|-?[1-9][0-9]*)\Z")

#: Characters that never belong in a label of a text format: they signal a
#: CSV file, a networkx data column ({'weight': 1}) or quoting we do not parse.
BAD_TOKEN = re.compile(r'[,{}\[\]"]')

#: The most digits (sign included) an integer in a file may have: a longer
#: one is refused, never converted (CPython's own limit on int() of a string
#: is 4300 digits, and converting is quadratic in the length).
MAX_DIGITS = 4300

DIRECTED_ONLY = ("the file declares a directed graph; --undirected applies only to edge lists "
                 "and adjacency lists (and to files that do not state their direction)")


class InputLimit(GraphInputError):
    """A file exceeds one of robustcheck's limits on numbers or nesting (a kind of GraphInputError).

    Raised by the shared rules here, which may not know the file's name;
    :func:`~robustcheck.io.load_graph` names the file.
    """

    def __init__(self, problem: str, path: object = "the file") -> None:
        super().__init__(path, problem)


def _shown(text: str, limit: int = 12) -> str:
    return text if len(text) <= limit else f"{text[:limit]}… ({len(text)} characters)"


@dataclass(frozen=True)
class LoadedGraph:
    """A graph read from a file, with what else the file said.

    ``leaders`` is None when no node has a ``leader`` attribute, else the
    labels (in node order) whose attribute is true. ``edge_data`` holds the
    edge attributes the file gives (weights, costs), in file order: an edge
    list's data columns, a CSV file's columns other than the two ends,
    GraphML ``<data>`` of edges, GML edge attributes, the fields of a JSON
    link other than ``source`` and ``target``; empty when the file gives
    none (and always for adjacency lists). ``notes`` say how the file was read where a
    reader had to choose (a header line skipped, or one that may be a
    header); the command line shows them as warnings, silenced by
    ``--quiet`` and ``--json`` as its hints are.
    """

    digraph: Digraph
    path: str
    format: str
    leaders: tuple[Hashable, ...] | None = None
    attributes: Mapping[str, Any] = field(default_factory=dict)
    node_attributes: Mapping[Hashable, Mapping[str, Any]] = field(default_factory=dict)
    warnings: tuple[str, ...] = ()
    edge_data: Sequence[EdgeData] = ()
    notes: tuple[str, ...] = ()


class EdgeData(NamedTuple):
    """The attributes the file gives one edge record, as read (never converted beyond the format's own
    types): in an edge list the data column ``{'weight': 4}`` (networkx's ``write_edgelist``) or ``4``
    (``write_weighted_edgelist``, read as ``{'weight': 4}``); in a CSV file the other columns by
    lower-case name (a canonical number as a number, anything else as its text; empty fields left
    out); in GraphML the edge's ``<data>`` by ``attr.name``, with the keys' defaults; in GML and JSON
    the edge's attributes.

    ``source -> target`` as the file wrote it, self-loops included (the
    digraph drops them; a weight reader may not); ``undirected`` says that
    the record stands for both directions (an undirected file, or a GraphML
    edge with ``directed="false"``). ``line`` is the line number in the text
    formats and the edge's position (from 1) in GraphML, GML and JSON;
    :attr:`where` names the record for messages. (A named tuple: one is
    made per edge record, about four times faster to build than a frozen
    dataclass.)
    """

    line: int
    source: Hashable
    target: Hashable
    attributes: Mapping[str, Any]
    undirected: bool = False
    numbered: str = "line"

    @property
    def where(self) -> str:
        """``line 4`` (text formats) or ``edge 2 (a -> b)`` (GraphML, GML, JSON)."""
        if self.numbered == "line":
            return f"line {self.line}"
        return f"edge {self.line} ({self.source} -> {self.target})"


class EdgeRecords(Sequence[EdgeData]):
    """The :class:`EdgeData` of a file, built when asked for (a graph read only for its arcs pays
    for its attributes' parsing, not for one record object per edge).

    ``records`` are a reader's ``(number, source position, target position,
    attributes, undirected)``; ``labels`` turn positions into labels.
    """

    __slots__ = ("_labels", "_numbered", "_records")

    def __init__(self, records: Sequence[tuple[int, int, int, Mapping[str, Any], bool]], labels: Sequence[Hashable],
                 numbered: str = "line") -> None:
        self._records, self._labels, self._numbered = records, labels, numbered

    def __len__(self) -> int:
        return len(self._records)

    def _make(self, record: tuple[int, int, int, Mapping[str, Any], bool]) -> EdgeData:
        number, j, i, attributes, undirected = record
        return EdgeData(number, self._labels[j], self._labels[i], attributes, undirected, self._numbered)

    def __getitem__(self, index):
        if isinstance(index, slice):
            return tuple(self._make(record) for record in self._records[index])
        return self._make(self._records[index])

    def __iter__(self) -> Iterator[EdgeData]:
        return map(self._make, self._records)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Sequence) and tuple(self) == tuple(other)

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return f"EdgeRecords({len(self)} records)"


@dataclass
class Parsed:
    """What a format reader found, before the digraph is built.

    The arcs are either ``edges``, as ``(u, v)`` label pairs, or (from the
    fast text readers) ``index_arcs``, two int64 arrays ``(sources,
    targets)`` of positions in ``labels``, with ``edges`` empty.
    """

    labels: Sequence[Hashable]
    edges: list[tuple[Hashable, Hashable]]
    directed: bool
    graph_attributes: dict[str, Any] = field(default_factory=dict)
    node_attributes: dict[Hashable, dict[str, Any]] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)
    index_arcs: tuple[Any, Any] | None = None
    #: ``(number, source position, target position, attributes, undirected)`` for each edge record with
    #: attributes (:class:`EdgeData`; positions in ``labels``).
    edge_data: list[tuple[int, int, int, dict[str, Any], bool]] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    #: What ``number`` in ``edge_data`` counts: ``"line"`` (text formats) or ``"edge"`` (position from 1).
    edge_numbering: str = "line"


def detect_format(path: str | os.PathLike, format: str | None = None) -> str:
    """The format name for ``path``: ``format`` if given, else from the extension."""
    if format is not None:
        if format not in FORMATS:
            raise GraphInputError(path, f"unknown format {format!r}; choose one of {', '.join(FORMATS)}")
        return format
    suffix = Path(path).suffix.lower()
    for name, suffixes in FORMATS.items():
        if suffix in suffixes:
            return name
    known = ", ".join(s for suffixes in FORMATS.values() for s in suffixes)
    raise GraphInputError(
        path, f"cannot tell the format from the extension {suffix or '(none)'!r}; "
              f"use --format ({', '.join(FORMATS)}) or one of the extensions {known}"
    )


def integer_labels(texts: Iterable[str]) -> dict[str, Hashable]:
    """Map each text label to itself, or every one to an int if all are integers.

    The one integer-label rule of the text formats, GraphML and GML
    (module notes of :mod:`robustcheck.io`).

    Raises
    ------
    InputLimit
        When every label is an integer but one has more than
        :data:`MAX_DIGITS` digits.
    """
    texts = list(texts)
    if texts and all(INTEGER.match(t) for t in texts):
        for t in texts:
            if len(t) - t.startswith("-") > MAX_DIGITS:
                raise InputLimit(f"node label {_shown(t)} has more than {MAX_DIGITS} digits, the most robustcheck "
                                 "reads as an integer")
        return {t: int(t) for t in texts}
    return {t: t for t in texts}


def text_number(text: str) -> int | float | None:
    """The number a field of a text format holds (an int when canonical), or None when it holds none.

    The one rule for edge-list data columns and CSV attribute columns: a
    canonical integer of at most 300 digits is an int (a longer one is
    beyond any float too), anything ``float`` reads as a finite number is a
    float, and the rest (text, NaN, infinities) is not a number.
    """
    if INTEGER.match(text) and len(text) <= 300:
        return int(text)
    try:
        value = float(text)
    except ValueError:
        return None
    return value if math.isfinite(value) else None


def check_label(path: str, label: Any, where: str) -> None:
    """Refuse a label that no output could name faithfully: NaN and the infinities (they are not JSON)."""
    if isinstance(label, float) and not math.isfinite(label):
        raise GraphInputError(path, f"{where} is {label!r}; NaN and infinite numbers cannot be node labels")


def _here(message: str) -> str:
    """json's message for a position given apart: "Unterminated string starting at" -> "... starting here"."""
    return message[:-3] + " here" if message.endswith(" at") else message


def parse_json(path: str, text: str) -> Any:
    """``json.loads`` with robustcheck's limits, and every problem a one-line GraphInputError naming ``path``.

    Refused: malformed JSON (with its line and column), ``NaN``,
    ``Infinity`` and numbers too large for a float (none of them is JSON
    that any other reader accepts), integers of more than
    :data:`MAX_DIGITS` digits, and nesting deeper than Python's recursion
    limit allows.
    """

    def constant(name: str) -> Any:
        raise InputLimit(f"{name} is not a JSON number (NaN and infinities are not allowed)", path)

    def real(token: str) -> float:
        value = float(token)
        if not math.isfinite(value):
            raise InputLimit(f"the number {_shown(token)} is too large for a floating-point number", path)
        return value

    try:
        return json.loads(text, parse_float=real, parse_constant=constant)
    except json.JSONDecodeError as error:
        raise GraphInputError(path, f"malformed JSON at line {error.lineno} column {error.colno}: "
                                    f"{_here(error.msg)}") from None
    except RecursionError:
        raise GraphInputError(path, "malformed JSON: arrays and objects nested too deeply") from None
    except InputLimit:
        raise
    except ValueError as error:  # CPython's limit on the digits of an int
        if "digits" in str(error):
            raise GraphInputError(path, f"a number has more than {MAX_DIGITS} digits, the most robustcheck "
                                        "reads") from None
        raise GraphInputError(path, f"malformed JSON: {str(error).splitlines()[0]}") from None


def leader_flag(path: str, label: Hashable, value: Any) -> bool:
    """The boolean a ``leader`` attribute means; anything else is an input error."""
    if isinstance(value, bool):
        return value
    if isinstance(value, (int, float)) and value in (0, 1):
        return bool(value)
    if isinstance(value, str) and value.strip().lower() in ("true", "1", "yes", "false", "0", "no"):
        return value.strip().lower() in ("true", "1", "yes")
    raise GraphInputError(path, f"node {label!r} has leader = {value!r}, which is not a boolean (true/false)")


def read_text_file(path: str, kind: str = "graph") -> str:
    """The UTF-8 text of ``path``; every failure is a one-line GraphInputError naming it.

    ``kind`` names what the file should be, for the directory message.
    """
    try:
        # utf-8-sig: a byte-order mark would otherwise become part of the first label.
        with open(path, encoding="utf-8-sig") as handle:
            return handle.read()
    except FileNotFoundError:
        raise GraphInputError(path, "no such file") from None
    except IsADirectoryError:
        raise GraphInputError(path, f"is a directory, not a {kind} file") from None
    except PermissionError:
        raise GraphInputError(path, "permission denied") from None
    except UnicodeDecodeError as error:
        raise GraphInputError(path, f"not UTF-8 text (byte {error.start})") from None
    except OSError as error:
        raise GraphInputError(path, f"cannot be read: {error.strerror or error}") from None


def check_tokens(path: str, number: int, tokens: Iterable[str], advice: str) -> None:
    """Refuse the first of ``tokens`` (line ``number``) holding a character no label may hold
    (:data:`BAD_TOKEN`), with ``advice`` on what the line should look like.

    Raises
    ------
    GraphInputError
        Naming the file, the line, the token and the character.
    """
    for token in tokens:
        bad = BAD_TOKEN.search(token)
        if bad:
            raise GraphInputError(path, f"line {number}: bad token {token!r} (the character {bad.group()!r} cannot "
                                        f"appear in a label; {advice})")


def token_lines(path: str, text: str) -> Iterator[tuple[int, list[str]]]:
    """(line number, tokens) for every non-blank line, comments removed, tokens checked.

    ``#`` starts a comment anywhere; a line whose first token starts with
    ``%`` is a comment (KONECT files).
    """
    check = BAD_TOKEN.search(text) is not None  # else no line can hold a bad token
    for number, raw in enumerate(text.splitlines(), start=1):
        if "#" in raw:
            raw = raw.split("#", 1)[0]
        tokens = raw.split()
        if not tokens or tokens[0].startswith("%"):
            continue
        if check and BAD_TOKEN.search(raw):
            check_tokens(path, number, tokens, "separate the two ends of an edge with whitespace, and give no data "
                                               "columns")
        yield number, tokens


def from_text_indices(index: dict[str, int], sources: list[int], targets: list[int], directed: bool) -> Parsed:
    """The parsed graph of a text format read as label texts numbered in order of first appearance.

    ``index`` maps each label text to its position; ``sources[t] ->
    targets[t]`` are the arcs by position. The all-or-nothing integer rule
    turns the texts into labels.
    """
    names = integer_labels(index)
    return Parsed(list(names.values()), [], directed,
                  index_arcs=(np.array(sources, dtype=np.int64), np.array(targets, dtype=np.int64)))


def fast_or_general(fast: Callable[[str, bool], Parsed | None], general: Callable[..., Parsed], path: str, text: str,
                    undirected: bool, delimiter: str | None) -> Parsed:
    """A text format's reading: the numpy path ``fast`` when it applies (integer labels, no delimiter given),
    else the line-by-line ``general`` path, which names the line of any problem."""
    if delimiter is not None:
        return general(path, text, undirected, delimiter)
    parsed = fast(text, undirected)
    return parsed if parsed is not None else general(path, text, undirected)
