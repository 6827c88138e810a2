"""networkx node-link JSON: ``nodes`` with ``id``, edges under ``edges`` or ``links``.

JSON ids keep their JSON type (``1`` and ``"1"`` differ). A file without a
``directed`` key is read like an edge list, with a warning. When some link
has fields other than ``source`` and ``target`` (``weight``, ``cost``), every
link's are kept in :attr:`~robustcheck.io.LoadedGraph.edge_data`.
"""

from __future__ import annotations

from collections.abc import Hashable
from typing import Any

from ..errors import GraphInputError
from ._common import DIRECTED_ONLY, Parsed, check_label, parse_json

__all__ = ["read_nodelink"]


def _is_json_label(value: Any) -> bool:
    # bool is an int subclass, but true/false as node ids is almost surely a mistake.
    return isinstance(value, (str, int, float)) and not isinstance(value, bool)


def read_nodelink(path: str, text: str, undirected: bool) -> Parsed:
    """Nodes, edges, direction and attributes of a networkx node-link JSON file."""
    data = parse_json(path, text)
    if not isinstance(data, dict) or "nodes" not in data:
        raise GraphInputError(path, "not a node-link JSON graph: expected an object with a 'nodes' list")
    if "edges" in data and "links" in data:
        raise GraphInputError(path, "has both 'edges' and 'links'; node-link JSON uses one of them")
    key = "edges" if "edges" in data else "links"
    nodes, links = data["nodes"], data.get(key, [])
    if not isinstance(nodes, list) or not isinstance(links, list):
        raise GraphInputError(path, f"'nodes' and '{key}' must be lists")
    labels, node_attributes = _nodes(path, nodes)
    edges = _links(path, key, links, node_attributes)
    directed, warnings = _direction(path, data.get("directed"), undirected)
    graph_attributes = data.get("graph") or {}
    if not isinstance(graph_attributes, dict):
        raise GraphInputError(path, "'graph' must be an object of graph attributes")
    edge_data: list[tuple[int, int, int, dict[str, Any], bool]] = []
    if any(len(link) > 2 for link in links):
        position_of = {label: position for position, label in enumerate(labels)}
        for number, link in enumerate(links, start=1):
            attributes = dict(link)
            del attributes["source"], attributes["target"]
            edge_data.append((number, position_of[link["source"]], position_of[link["target"]], attributes,
                              not directed))
    return Parsed(labels, edges, directed, dict(graph_attributes), node_attributes, warnings, edge_data=edge_data,
                  edge_numbering="edge")


def _nodes(path: str, nodes: list[Any]) -> tuple[list[Hashable], dict[Hashable, dict[str, Any]]]:
    """The labels in file order and each node's attributes (a label declared twice is refused)."""
    labels: list[Hashable] = []
    node_attributes: dict[Hashable, dict[str, Any]] = {}
    for position, node in enumerate(nodes):
        if not isinstance(node, dict) or "id" not in node:
            raise GraphInputError(path, f"nodes[{position}] has no 'id'")
        label = node["id"]
        if not _is_json_label(label):
            raise GraphInputError(path, f"nodes[{position}] has an id that is not a string or number: {label!r}")
        check_label(path, label, f"nodes[{position}].id")
        if label in node_attributes:
            raise GraphInputError(path, f"node id {label!r} is declared twice")
        labels.append(label)
        node_attributes[label] = {k: v for k, v in node.items() if k != "id"}
    return labels, node_attributes


def _links(path: str, key: str, links: list[Any], nodes: dict[Hashable, Any]) -> list[tuple[Hashable, Hashable]]:
    """Each link's (source, target), both declared nodes."""
    edges = []
    for position, link in enumerate(links):
        if not isinstance(link, dict) or "source" not in link or "target" not in link:
            raise GraphInputError(path, f"{key}[{position}] needs 'source' and 'target'")
        for end in ("source", "target"):
            value = link[end]
            if not _is_json_label(value) or value not in nodes:
                raise GraphInputError(path, f"{key}[{position}] has {end} {value!r}, which is not in 'nodes' "
                                            "(missing node)")
        edges.append((link["source"], link["target"]))
    return edges


def _direction(path: str, directed: Any, undirected: bool) -> tuple[bool, list[str]]:
    """The file's ``directed`` (without one: as an edge list, with a warning), checked against --undirected."""
    if directed is None:
        directed = not undirected
        return directed, [f"{path}: no 'directed' key; read as {'directed' if directed else 'undirected'} "
                          "(like an edge list; --undirected changes that)"]
    if not isinstance(directed, bool):
        raise GraphInputError(path, f"'directed' must be true or false, got {directed!r}")
    if undirected and directed:
        raise GraphInputError(path, DIRECTED_ONLY)
    return directed, []
