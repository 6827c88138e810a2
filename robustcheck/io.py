"""Reading and writing graph files.

Formats (chosen by extension, or explicitly):

========== ====================== =====================================================
format     extensions             notes
========== ====================== =====================================================
json       .json                  networkx node-link; edges under ``edges`` or ``links``
graphml    .graphml, .xml         direction from ``edgedefault`` / per-edge ``directed``
gml        .gml                   direction from ``directed 1``
edgelist   .edgelist .edges .txt  ``u v`` is the edge u -> v; one token declares a node
adjlist    .adjlist .adj          ``u v1 v2 ...`` gives the edges u -> v1, u -> v2, ...
========== ====================== =====================================================

In edge lists and adjacency lists ``#`` starts a comment, and the graph is
directed unless ``undirected=True``. Self-describing formats carry their own
direction. Labels are kept as in the file; in the text formats (and GraphML,
whose ids are text), a token that is a canonical decimal integer such as
``22`` becomes the integer 22, so paper-numbered instances print as numbers.

Leaders come from a boolean node attribute ``leader``. Graph-level
attributes (used by the instance catalogue for expectations) are kept in
:attr:`LoadedGraph.attributes`.

Every problem raises :class:`~robustcheck.errors.GraphInputError` naming the
file; nothing here prints.
"""

from __future__ import annotations

import json
import os
import re
import xml.etree.ElementTree as ET
from collections.abc import Hashable, Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import networkx as nx

from .errors import GraphInputError, InvalidParameter
from .graph import Digraph

__all__ = ["FORMATS", "LoadedGraph", "load_graph", "read_graph", "parse_node_list", "write_graph", "detect_format"]

FORMATS: dict[str, tuple[str, ...]] = {
    "json": (".json",),
    "graphml": (".graphml", ".xml"),
    "gml": (".gml",),
    "edgelist": (".edgelist", ".edges", ".txt"),
    "adjlist": (".adjlist", ".adj"),
}

_INTEGER = re.compile(r"-?(0|[1-9][0-9]*)\Z")


@dataclass(frozen=True)
class LoadedGraph:
    """A graph read from a file, with what else the file said."""

    digraph: Digraph
    path: str
    format: str
    leaders: tuple[Hashable, ...] | None = None
    attributes: Mapping[str, Any] = field(default_factory=dict)
    node_attributes: Mapping[Hashable, Mapping[str, Any]] = field(default_factory=dict)
    warnings: tuple[str, ...] = ()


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


def _label(token: str) -> Hashable:
    return int(token) if _INTEGER.match(token) else token


def _is_true(value: Any) -> bool:
    if isinstance(value, str):
        return value.strip().lower() in ("true", "1", "yes")
    return bool(value) and value == value  # NaN-safe


def _read_text(path: str) -> str:
    try:
        with open(path, encoding="utf-8") as handle:
            return handle.read()
    except FileNotFoundError:
        raise GraphInputError(path, "no such file") from None
    except IsADirectoryError:
        raise GraphInputError(path, "is a directory, not a graph file") from None
    except PermissionError:
        raise GraphInputError(path, "permission denied") from None
    except UnicodeDecodeError as error:
        raise GraphInputError(path, f"not UTF-8 text (byte {error.start})") from None
    except OSError as error:
        raise GraphInputError(path, f"cannot be read: {error.strerror or error}") from None


def _tokens(path: str, text: str):
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if line:
            yield number, line.split()


def _read_edgelist(path: str, text: str, undirected: bool):
    labels: dict[Hashable, None] = {}
    edges = []
    for number, tokens in _tokens(path, text):
        if len(tokens) > 2:
            raise GraphInputError(
                path, f"line {number}: expected 'u v' (an edge) or a single node, got {len(tokens)} tokens: "
                      f"{' '.join(tokens)!r}")
        ends = [_label(t) for t in tokens]
        for label in ends:
            labels.setdefault(label)
        if len(ends) == 2:
            edges.append((ends[0], ends[1]))
    return list(labels), edges, not undirected, {}, {}


def _read_adjlist(path: str, text: str, undirected: bool):
    labels: dict[Hashable, None] = {}
    edges = []
    for _number, tokens in _tokens(path, text):
        source, *targets = (_label(t) for t in tokens)
        labels.setdefault(source)
        for target in targets:
            labels.setdefault(target)
            edges.append((source, target))
    return list(labels), edges, not undirected, {}, {}


def _read_json(path: str, text: str, undirected: bool):
    try:
        data = json.loads(text)
    except json.JSONDecodeError as error:
        raise GraphInputError(path, f"malformed JSON at line {error.lineno} column {error.colno}: {error.msg}") from None
    if not isinstance(data, dict) or "nodes" not in data:
        raise GraphInputError(path, "not a node-link JSON graph: expected an object with a 'nodes' list")
    if "edges" in data and "links" in data:
        raise GraphInputError(path, "has both 'edges' and 'links'; node-link JSON uses one of them")
    key = "edges" if "edges" in data else "links"
    nodes, links = data["nodes"], data.get(key, [])
    if not isinstance(nodes, list) or not isinstance(links, list):
        raise GraphInputError(path, f"'nodes' and '{key}' must be lists")
    labels: list[Hashable] = []
    node_attributes: dict[Hashable, dict[str, Any]] = {}
    for position, node in enumerate(nodes):
        if not isinstance(node, dict) or "id" not in node:
            raise GraphInputError(path, f"node {position} has no 'id'")
        label = node["id"]
        if isinstance(label, (list, dict)):
            raise GraphInputError(path, f"node {position} has an id that is not a string or number: {label!r}")
        if label in node_attributes:
            raise GraphInputError(path, f"node id {label!r} is declared twice")
        labels.append(label)
        node_attributes[label] = {k: v for k, v in node.items() if k != "id"}
    edges = []
    for position, link in enumerate(links):
        if not isinstance(link, dict) or "source" not in link or "target" not in link:
            raise GraphInputError(path, f"{key}[{position}] needs 'source' and 'target'")
        for end in ("source", "target"):
            if link[end] not in node_attributes:
                raise GraphInputError(path, f"{key}[{position}] has {end} {link[end]!r}, which is not in 'nodes'")
        edges.append((link["source"], link["target"]))
    directed = data.get("directed")
    if directed is None:
        raise GraphInputError(path, "node-link JSON must say 'directed': true or false")
    if undirected and directed:
        raise GraphInputError(path, "the file declares a directed graph; --undirected applies only to edge lists "
                                    "and adjacency lists")
    graph_attributes = data.get("graph") or {}
    if not isinstance(graph_attributes, dict):
        raise GraphInputError(path, "'graph' must be an object of graph attributes")
    return labels, edges, bool(directed), graph_attributes, node_attributes


def _check_graphml_nodes(path: str, text: str) -> None:
    """networkx silently creates nodes that edges name; a GraphML file must declare them."""
    try:
        root = ET.fromstring(text)
    except ET.ParseError as error:
        raise GraphInputError(path, f"malformed XML: {error}") from None
    ns = root.tag[: root.tag.index("}") + 1] if root.tag.startswith("{") else ""
    graphs = root.findall(f"{ns}graph")
    if len(graphs) != 1:
        raise GraphInputError(path, f"expected exactly one <graph>, found {len(graphs)}")
    declared = {node.get("id") for node in graphs[0].iter(f"{ns}node")}
    for number, edge in enumerate(graphs[0].iter(f"{ns}edge")):
        for end in ("source", "target"):
            if edge.get(end) not in declared:
                raise GraphInputError(path, f"edge {number} has {end} {edge.get(end)!r}, which is not a declared <node>")


def _read_networkx(path: str, text: str, undirected: bool, reader, relabel: bool):
    try:
        G = reader()
    except GraphInputError:
        raise
    except (nx.NetworkXError, ET.ParseError, ValueError, KeyError, TypeError, SyntaxError) as error:
        message = str(error).strip().splitlines()[0] if str(error).strip() else type(error).__name__
        raise GraphInputError(path, f"malformed file: {message}") from None
    if undirected and G.is_directed():
        raise GraphInputError(path, "the file declares a directed graph; --undirected applies only to edge lists "
                                    "and adjacency lists")
    mapping = {v: _label(v) if relabel and isinstance(v, str) else v for v in G.nodes}
    if len(set(mapping.values())) != len(mapping):
        mapping = {v: v for v in G.nodes}
    labels = [mapping[v] for v in G.nodes]
    edges = [(mapping[u], mapping[v]) for u, v, *_ in G.edges]
    node_attributes = {mapping[v]: dict(data) for v, data in G.nodes(data=True)}
    return labels, edges, G.is_directed(), dict(G.graph), node_attributes


def read_graph(path: str | os.PathLike, format: str | None = None, *, undirected: bool = False) -> Digraph:
    """The :class:`Digraph` in ``path`` (see :func:`load_graph`)."""
    return load_graph(path, format, undirected=undirected).digraph


def load_graph(path: str | os.PathLike, format: str | None = None, *, undirected: bool = False) -> LoadedGraph:
    """Read a graph file.

    Parameters
    ----------
    path
        The file.
    format
        One of :data:`FORMATS`; default from the extension.
    undirected
        Read an edge list or adjacency list as undirected.

    Raises
    ------
    GraphInputError
        Missing or unreadable file, unknown format, malformed content, an
        edge naming an undeclared node, or a graph with no nodes.
    """
    path = os.fspath(path)
    fmt = detect_format(path, format)
    text = _read_text(path)
    if fmt == "edgelist":
        parsed = _read_edgelist(path, text, undirected)
    elif fmt == "adjlist":
        parsed = _read_adjlist(path, text, undirected)
    elif fmt == "json":
        parsed = _read_json(path, text, undirected)
    elif fmt == "graphml":
        _check_graphml_nodes(path, text)
        parsed = _read_networkx(path, text, undirected, lambda: nx.read_graphml(path), relabel=True)
    else:
        parsed = _read_networkx(path, text, undirected, lambda: nx.parse_gml(text.splitlines()), relabel=False)
    labels, edges, directed, graph_attributes, node_attributes = parsed
    if not labels:
        raise GraphInputError(path, "the graph is empty: it has no nodes")
    try:
        D = Digraph.from_edges(labels, edges, directed=directed)
    except ValueError as error:
        raise GraphInputError(path, str(error)) from None
    warnings = []
    if D.self_loops_dropped:
        warnings.append(f"{path}: dropped {D.self_loops_dropped} self-loop(s); they carry no information for W-MSR")
    leaders = None
    if any("leader" in attrs for attrs in node_attributes.values()):
        leaders = tuple(v for v in labels if _is_true(node_attributes.get(v, {}).get("leader", False)))
    return LoadedGraph(D, path, fmt, leaders, graph_attributes, node_attributes, tuple(warnings))


def parse_node_list(D: Digraph, text: str, what: str = "--leaders") -> list[Hashable]:
    """Resolve ``a,b,c`` (with integer ranges ``22..28``) to labels of ``D``, in node order.

    A token matches a label whose text is the token. An empty string is the
    empty list.

    Raises
    ------
    InvalidParameter
        For a token or range member that is not a node, or a malformed range.
    """
    by_text: dict[str, Hashable] = {}
    for label in D.labels:
        by_text.setdefault(str(label), label)
    chosen: set[Hashable] = set()
    for token in (t.strip() for t in text.split(",")):
        if not token:
            if text.strip():
                raise InvalidParameter(f"{what}: empty item in {text!r}")
            continue
        if ".." in token:
            low, _, high = token.partition("..")
            if not (_INTEGER.match(low.strip()) and _INTEGER.match(high.strip())):
                raise InvalidParameter(f"{what}: {token!r} is not an integer range such as 22..28")
            a, b = int(low), int(high)
            if a > b:
                raise InvalidParameter(f"{what}: the range {token!r} is empty")
            members = [str(i) for i in range(a, b + 1)]
        else:
            members = [token]
        for member in members:
            if member not in by_text:
                raise InvalidParameter(f"{what} names {member!r}, which is not a node of the graph")
            chosen.add(by_text[member])
    return [label for label in D.labels if label in chosen]


def write_graph(
    D: Digraph,
    path: str | os.PathLike,
    *,
    attributes: Mapping[str, Any] | None = None,
    leaders: Iterable[Hashable] | None = None,
    format: str | None = None,
    overwrite: bool = False,
) -> str:
    """Write ``D`` (with graph attributes and the ``leader`` node attribute).

    Supports ``graphml`` and ``json``; the format comes from the extension.
    An existing file is never replaced unless ``overwrite`` is true.
    Returns the format written.
    """
    path = os.fspath(path)
    fmt = detect_format(path, format)
    if os.path.exists(path) and not overwrite:
        raise GraphInputError(path, "already exists; not overwriting it (pass --force to replace it)")
    leader_set = set(leaders) if leaders is not None else None
    G: nx.Graph = nx.DiGraph() if D.directed else nx.Graph()
    for label in D.labels:
        G.add_node(label, **({"leader": label in leader_set} if leader_set is not None else {}))
    G.add_edges_from((D.labels[j], D.labels[i]) for j, i in D.arcs())
    G.graph.update(attributes or {})
    if fmt == "graphml":
        nx.write_graphml(G, path)
    elif fmt == "json":
        data = nx.node_link_data(G, edges="edges")
        with open(path, "w", encoding="utf-8") as handle:
            json.dump(data, handle, indent=1)
            handle.write("\n")
    else:
        raise GraphInputError(path, f"writing {fmt} is not supported; use .graphml or .json")
    return fmt
