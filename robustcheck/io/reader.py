"""Reading a graph file of any format into a :class:`~robustcheck.graph.Digraph`."""

from __future__ import annotations

import os

import numpy as np

from ..errors import GraphInputError
from ..graph import Digraph
from ._common import EdgeRecords, InputLimit, LoadedGraph, detect_format, leader_flag, read_text_file
from .adjlist import read_adjlist
from .csvfile import read_csv
from .edgelist import read_edgelist, read_tsv
from .gml import read_gml
from .graphml import read_graphml
from .nodelink import read_nodelink

__all__ = ["READERS", "DELIMITED", "HEADED", "load_graph", "read_graph", "direction_hint", "DIRECTION_HINT"]

#: Format name -> reader(path, text, undirected) -> Parsed.
READERS = {
    "edgelist": read_edgelist,
    "tsv": read_tsv,
    "adjlist": read_adjlist,
    "csv": read_csv,
    "json": read_nodelink,
    "graphml": read_graphml,
    "gml": read_gml,
}

#: The formats whose readers take ``delimiter=`` (and whose direction is the reader's choice).
DELIMITED = ("edgelist", "tsv", "adjlist", "csv")

#: The formats whose readers take ``header=`` (a header line is detected, or forced with --header/--no-header).
HEADED = ("edgelist", "tsv")

#: The hint for an edge list read as directed (printed by the command line, in text mode).
DIRECTION_HINT = "u v means u → v; pass --undirected if each line is an undirected edge"


def read_graph(path: str | os.PathLike, format: str | None = None, *, undirected: bool = False,
               delimiter: str | None = None, header: bool | None = None) -> Digraph:
    """The :class:`Digraph` in ``path`` (see :func:`load_graph`)."""
    return load_graph(path, format, undirected=undirected, delimiter=delimiter, header=header).digraph


def load_graph(path: str | os.PathLike, format: str | None = None, *, undirected: bool = False,
               delimiter: str | None = None, header: bool | None = None) -> LoadedGraph:
    """Read a graph file.

    Parameters
    ----------
    path
        The file.
    format
        One of :data:`FORMATS`; default from the extension.
    undirected
        Read an edge list, adjacency list or CSV file (or a file that does
        not state its direction) as undirected.
    delimiter
        For edge lists, adjacency lists and CSV files: the character that
        separates labels (default: runs of whitespace; ``,`` for CSV), so
        that labels may contain spaces. A space means the default.
    header
        For edge lists (and ``.tsv``): True skips the first non-comment line
        (``--header``), False reads it as an edge (``--no-header``), None
        skips it only when it is a header by the rule of docs/definitions.md,
        *Files*, with a warning (and warns when it may be one).

    Returns
    -------
    LoadedGraph
        The digraph, leaders and attributes, and warnings for the caller to
        show: a dropped self-loop, merged duplicate
        edges, an unstated direction, an adjacency list that looks misread.
        The edge attributes of every format but adjacency lists are in
        ``edge_data`` (:class:`~robustcheck.io.LoadedGraph`), and what an
        edge list said about a header line in ``notes``.

    Raises
    ------
    GraphInputError
        Missing or unreadable file, unknown format, malformed content, an
        edge naming an undeclared node, ``undirected`` on a directed file, a
        non-boolean ``leader`` attribute, a graph with no nodes, or a
        ``delimiter`` for a format that has none.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     path = pathlib.Path(folder) / "g.edgelist"
    ...     _ = path.write_text("1 2\\n2 3\\n3 1\\n4  # isolated\\n")
    ...     loaded = load_graph(path)
    >>> loaded.digraph.labels, loaded.digraph.arc_count
    ((1, 2, 3, 4), 3)
    """
    path = os.fspath(path)
    # A missing file or a directory says more than "unknown extension" would.
    if os.path.isdir(path):
        raise GraphInputError(path, "is a directory, not a graph file")
    if not os.path.exists(path):
        raise GraphInputError(path, "no such file")
    fmt = detect_format(path, format)
    if delimiter is not None and fmt not in DELIMITED:
        raise GraphInputError(path, f"--delimiter applies to edge lists, adjacency lists and CSV files, not to {fmt}")
    if header is not None and fmt not in HEADED:
        raise GraphInputError(path, f"--header and --no-header apply to edge lists, not to {fmt} (a CSV file always "
                                    "starts with its header)")
    if delimiter is not None and delimiter.isspace() and delimiter != "\t":
        delimiter = None  # a space: the default, runs of whitespace
    text = read_text_file(path)
    try:
        if fmt in HEADED:
            parsed = READERS[fmt](path, text, undirected, delimiter, header)  # type: ignore[call-arg]
        elif fmt in DELIMITED:
            parsed = READERS[fmt](path, text, undirected, delimiter)  # type: ignore[call-arg]
        else:
            parsed = READERS[fmt](path, text, undirected)
    except InputLimit as error:  # raised by a shared rule that does not know the file's name
        raise GraphInputError(path, error.problem) from None
    except RecursionError:  # the shared net under every reader; JSON and GML say so themselves
        raise GraphInputError(path, f"nested too deeply to read as {fmt}") from None
    if not parsed.labels:
        raise GraphInputError(path, "the graph is empty: it has no nodes")
    try:
        if parsed.index_arcs is not None:
            D = Digraph.from_index_arcs(parsed.labels, *parsed.index_arcs, directed=parsed.directed)
        else:
            D = Digraph.from_edges(parsed.labels, parsed.edges, directed=parsed.directed)
    except ValueError as error:
        raise GraphInputError(path, str(error)) from None
    warnings = list(parsed.warnings)
    if D.self_loops_dropped:
        warnings.append(f"{path}: dropped {D.self_loops_dropped} self-loop(s); they carry no information for W-MSR")
    merged = _merged_duplicates(parsed, D)
    if merged:
        records = merged + (D.arc_count if parsed.directed else D.arc_count // 2)
        kind = "arc" if parsed.directed else "edge"
        warnings.append(f"{path}: merged {merged} duplicate {kind}(s): {records} {kind}s in the file are "
                        f"{records - merged} distinct {kind}s (a digraph has no parallel arcs)")
    leaders = None
    if any("leader" in attrs for attrs in parsed.node_attributes.values()):
        leaders = tuple(v for v in parsed.labels
                        if leader_flag(path, v, parsed.node_attributes.get(v, {}).get("leader", False)))
    labels = parsed.labels
    edge_data = EdgeRecords(parsed.edge_data, labels, parsed.edge_numbering) if parsed.edge_data else ()
    return LoadedGraph(D, path, fmt, leaders, parsed.graph_attributes, parsed.node_attributes, tuple(warnings),
                       edge_data, tuple(parsed.notes))


def _merged_duplicates(parsed, D: Digraph) -> int:
    """How many edge records of the file repeat an earlier one (self-loops aside).

    Directed: records - loops - arcs. Undirected: each distinct edge is two
    arcs, so records - loops - arcs / 2 (``u v`` and ``v u`` are then the
    same edge). A GraphML undirected edge in a directed graph comes as its
    two arcs, so it counts as two records of two arcs.
    """
    if parsed.index_arcs is not None:
        records = len(parsed.index_arcs[0])
    else:
        records = len(parsed.edges)
    distinct = D.arc_count if parsed.directed else D.arc_count // 2
    return max(0, records - D.self_loops_dropped - distinct)


def direction_hint(loaded: LoadedGraph) -> str | None:
    """The hint to show when an edge list, adjacency list or CSV file was read as directed.

    None unless the file is one of those, was read as directed, has an arc,
    and no arc whose reverse is also present: a file with some ``u v`` and
    ``v u`` was written with directions in mind, while an undirected graph
    written one line per edge (as networkx writes it) has no such pair.
    """
    D = loaded.digraph
    if loaded.format not in DELIMITED or not D.directed or not D.arc_count:
        return None
    start, source = D.in_csr
    receiver = np.repeat(np.arange(D.n, dtype=np.int64), np.diff(start))
    forward = receiver * D.n + source
    backward = source * D.n + receiver
    if np.intersect1d(forward, backward, assume_unique=True).size:
        return None
    return DIRECTION_HINT
