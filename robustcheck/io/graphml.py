"""GraphML, parsed directly with ElementTree.

Direction comes from ``edgedefault`` and from each edge's own ``directed``
attribute: an undirected edge of a directed graph becomes two arcs, and a
graph with any directed edge is a digraph. A ``<graph>`` without
``edgedefault`` is read like an edge list, with a warning. When a ``<key>``
applies to edges (``for="edge"`` or ``"all"``), every edge's ``<data>`` (by
``attr.name``, typed, with the keys' defaults) is kept in
:attr:`~robustcheck.io.LoadedGraph.edge_data`.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from typing import Any

from ..errors import GraphInputError
from ._common import DIRECTED_ONLY, Parsed, integer_labels

__all__ = ["read_graphml"]

# Parsed directly with ElementTree rather than networkx: networkx invents
# nodes that only edges name, names an id-less node 'None', rejects mixed
# directed/undirected edges and guesses "undirected" when edgedefault is absent.

_GRAPHML_TYPES = {"boolean": "boolean", "int": int, "long": int, "float": float, "double": float, "string": str}


def _graphml_value(path: str, text: str | None, kind: Any, what: str) -> Any:
    text = (text or "").strip() if kind is not str else (text or "")
    if kind == "boolean":
        lowered = text.lower()
        if lowered in ("true", "1"):
            return True
        if lowered in ("false", "0"):
            return False
        raise GraphInputError(path, f"{what}: {text!r} is not a boolean")
    try:
        return kind(text)
    except ValueError:
        raise GraphInputError(path, f"{what}: {text!r} is not a valid {kind.__name__}") from None


class _Keys:
    """The ``<key>`` declarations of a GraphML file: each id's scope, name, type and default."""

    def __init__(self, path: str, root: ET.Element, ns: str) -> None:
        self.path, self.ns = path, ns
        self.keys: dict[str, tuple[str, str, Any, Any]] = {}  # id -> (for, name, type, default)
        for key in root.findall(f"{ns}key"):
            key_id = key.get("id")
            kind = _GRAPHML_TYPES.get(key.get("attr.type", "string"))
            if key_id is None or kind is None:
                raise GraphInputError(path, f"<key> {key_id!r} needs an id and a known attr.type")
            name = key.get("attr.name", key_id)
            default = key.find(f"{ns}default")
            value = None if default is None else _graphml_value(path, default.text, kind, f"default of key {key_id!r}")
            self.keys[key_id] = (key.get("for", "all"), name, kind, value)

    def apply_to(self, domain: str) -> bool:
        """Whether some key applies to this domain (``edge``, ``node``, ``graph``)."""
        return any(scope in (domain, "all") for scope, *_ in self.keys.values())

    def attributes(self, element: ET.Element, domain: str, what: str) -> dict[str, Any]:
        """The element's ``<data>`` by attribute name, over the defaults of the keys of its domain."""
        out = {name: default for (scope, name, _, default) in self.keys.values()
               if scope in (domain, "all") and default is not None}
        for data in element.findall(f"{self.ns}data"):
            key_id = data.get("key")
            if key_id not in self.keys:
                raise GraphInputError(self.path, f"{what} has <data> for an undeclared key {key_id!r}")
            _, name, kind, _ = self.keys[key_id]
            out[name] = _graphml_value(self.path, data.text, kind, f"{what}, key {name!r}")
        return out


def read_graphml(path: str, text: str, undirected: bool) -> Parsed:
    """Nodes, edges, direction and attributes of a GraphML file with one ``<graph>``."""
    try:
        root = ET.fromstring(text)
    except ET.ParseError as error:
        raise GraphInputError(path, f"malformed XML: {error}") from None
    ns = root.tag[: root.tag.index("}") + 1] if root.tag.startswith("{") else ""
    if root.tag != f"{ns}graphml":
        raise GraphInputError(path, f"not GraphML: the root element is <{root.tag[len(ns):]}>, not <graphml>")
    keys = _Keys(path, root, ns)
    graphs = root.findall(f"{ns}graph")
    if len(graphs) != 1:
        raise GraphInputError(path, f"expected exactly one <graph>, found {len(graphs)}")
    graph = graphs[0]
    if graph.find(f"{ns}hyperedge") is not None or graph.find(f".//{ns}graph") is not None:
        raise GraphInputError(path, "hyperedges and nested graphs are not supported")
    default_directed, warnings = _edgedefault(path, graph.get("edgedefault"), undirected)
    ids: list[str] = []
    raw_node_attributes: dict[str, dict[str, Any]] = {}
    for position, node in enumerate(graph.findall(f"{ns}node")):
        node_id = node.get("id")
        if node_id is None:
            raise GraphInputError(path, f"<node> number {position + 1} has no id")
        if node_id in raw_node_attributes:
            raise GraphInputError(path, f"node id {node_id!r} is declared twice")
        ids.append(node_id)
        raw_node_attributes[node_id] = keys.attributes(node, "node", f"node {node_id!r}")
    names = integer_labels(ids)
    edges, edge_data = _edges(path, graph, keys, names, {node_id: k for k, node_id in enumerate(ids)},
                              default_directed)
    # The graph is a digraph if its default or any edge says so.
    directed = default_directed or any(edge_directed for *_, edge_directed in edges)
    if undirected and directed:
        raise GraphInputError(path, DIRECTED_ONLY)
    arcs = []
    for u, v, edge_directed in edges:
        arcs.append((u, v))
        if directed and not edge_directed and u != v:
            arcs.append((v, u))
    return Parsed([names[i] for i in ids], arcs, directed, keys.attributes(graph, "graph", "<graph>"),
                  {names[i]: a for i, a in raw_node_attributes.items()}, warnings, edge_data=edge_data,
                  edge_numbering="edge")


def _edgedefault(path: str, edgedefault: str | None, undirected: bool) -> tuple[bool, list[str]]:
    """Whether an edge without ``directed`` is directed (without an edgedefault: as an edge list, with a warning)."""
    if edgedefault is None:
        default_directed = not undirected
        return default_directed, [f"{path}: <graph> has no edgedefault; read as "
                                  f"{'directed' if default_directed else 'undirected'} (like an edge list; "
                                  "--undirected changes that)"]
    if edgedefault in ("directed", "undirected"):
        return edgedefault == "directed", []
    raise GraphInputError(path, f"edgedefault must be 'directed' or 'undirected', got {edgedefault!r}")


def _edges(path: str, graph: ET.Element, keys: _Keys, names: dict[str, Any], position_of: dict[str, int],
           default_directed: bool) -> tuple[list[tuple[Any, Any, bool]], list[tuple[int, int, int, dict[str, Any], bool]]]:
    """Each ``<edge>`` as (source, target, directed), and its attributes when some key applies to edges."""
    ns = keys.ns
    with_data = keys.apply_to("edge")
    edge_data: list[tuple[int, int, int, dict[str, Any], bool]] = []
    edges = []
    for position, edge in enumerate(graph.findall(f"{ns}edge"), start=1):
        ends = []
        for end in ("source", "target"):
            value = edge.get(end)
            if value not in names:
                raise GraphInputError(path, f"edge {position} has {end} {value!r}, which is not a declared <node> "
                                            "(missing node)")
            ends.append(names[value])
        flag = edge.get("directed")
        if flag is None:
            edge_directed = default_directed
        elif flag in ("true", "false"):
            edge_directed = flag == "true"
        else:
            raise GraphInputError(path, f"edge {position} has directed={flag!r}; expected 'true' or 'false'")
        edges.append((ends[0], ends[1], edge_directed))
        if with_data:
            edge_data.append((position, position_of[edge.get("source", "")], position_of[edge.get("target", "")],
                              keys.attributes(edge, "edge", f"edge {position}"), not edge_directed))
    return edges, edge_data
