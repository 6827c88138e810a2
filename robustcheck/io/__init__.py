"""Reading and writing graph files.

Formats (chosen by extension, or explicitly):

========== ====================== =====================================================
format     extensions             notes
========== ====================== =====================================================
json       .json                  networkx node-link; edges under ``edges`` or ``links``
graphml    .graphml, .xml         direction from ``edgedefault`` and per-edge ``directed``
gml        .gml                   ``directed 1``; absent or 0 is undirected (GML's default)
edgelist   .edgelist .edges .txt  ``u v`` is the edge u -> v; one token declares a node
tsv        .tsv                   an edge list whose fields are separated by tabs
adjlist    .adjlist .adj          ``u v1 v2 ...`` gives the edges u -> v1, u -> v2, ...
csv        .csv                   header naming ``source`` and ``target`` (pandas, networkx)
========== ====================== =====================================================

Data columns, headers, comments
    After ``u v`` an edge list may have a data column, as networkx writes
    it: a literal dict ``{'weight': 4}`` (parsed safely, never evaluated)
    or one number, the ``weight``; the attributes are kept in
    :attr:`LoadedGraph.edge_data`. A first line that is a header by the
    rule of docs/definitions.md, *Files* is skipped (``header=True`` always
    skips it, ``header=False`` never), with a note in
    :attr:`LoadedGraph.notes`. ``#`` starts a comment; a line starting with
    ``%`` is one (KONECT files).

Delimiters
    Edge lists and adjacency lists split lines at runs of whitespace; with
    ``delimiter=";"`` (``--delimiter``) at that character instead, so labels
    may contain spaces and commas. CSV files use ``,`` unless told otherwise.

Direction
    Edge lists, adjacency lists and CSV files are directed unless ``undirected=True``
    (``--undirected``). The self-describing formats carry their own direction,
    and asking for ``undirected`` on a file that declares itself directed is
    an error rather than a silent reinterpretation. A JSON file without a
    ``directed`` key, or a GraphML ``<graph>`` without ``edgedefault``, does
    not say its direction; it is read like an edge list (directed unless
    ``undirected``), with a warning. In GraphML an edge may override
    ``edgedefault`` with its own ``directed`` attribute: an undirected edge of
    a directed graph becomes two arcs, and a graph with any directed edge is
    a digraph.

Labels
    Labels are kept as in the file. JSON ids keep their JSON type (``1`` and
    ``"1"`` differ). GraphML ids, GML labels and the tokens of the text
    formats are text; if *every* label of such a file is a canonical decimal
    integer (``22``, ``-3``, not ``022``), all become integers, so
    paper-numbered instances print as numbers; otherwise all stay strings
    (so one file never mixes integer and string labels). In GML the node's
    ``label`` is its name when every node has one and they are distinct;
    otherwise the integer ``id`` is (edges always refer to ids).

Leaders and attributes
    Leaders come from a boolean node attribute ``leader`` (true/false, 1/0,
    or the strings "true"/"false"/"1"/"0"/"yes"/"no"; anything else is an
    error). Graph-level attributes (used by the instance catalogue for
    expectations) are kept in :attr:`LoadedGraph.attributes`.

Cleaning
    Self-loops are dropped and parallel edges collapse, each with one
    warning per file in :attr:`LoadedGraph.warnings` (the number merged).
    An adjacency list that looks misread (every line starts with a
    different node, yet some labels start none) is warned about too.
    :func:`~robustcheck.io.reader.direction_hint` gives the command line's
    hint for a one-way edge list read as directed.

Every problem raises :class:`~robustcheck.errors.GraphInputError` naming the
file; nothing here prints.

Modules: :mod:`._common` (the parsed-graph record, the label rules, file
reading), one reader per format (:mod:`.edgelist`, :mod:`.adjlist`,
:mod:`.csvfile`, :mod:`.nodelink`, :mod:`.graphml`, :mod:`.gml`), :mod:`.reader`
(:func:`load_graph`) and :mod:`.writer` (:func:`write_graph`).
"""

from __future__ import annotations

from ._common import FORMATS, LoadedGraph, detect_format, parse_json, read_text_file
from .reader import load_graph, read_graph
from .writer import write_graph

__all__ = ["FORMATS", "LoadedGraph", "load_graph", "read_graph", "write_graph", "detect_format", "read_text_file",
           "parse_json"]
