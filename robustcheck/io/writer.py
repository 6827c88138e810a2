"""Writing a digraph as GraphML or node-link JSON, with attributes and leaders."""

from __future__ import annotations

import json
import os
from collections.abc import Hashable, Iterable, Mapping
from typing import TYPE_CHECKING, Any

from ..errors import GraphInputError, InvalidParameter, OutputError
from ..graph import Digraph
from ._common import detect_format

if TYPE_CHECKING:
    import networkx as nx

__all__ = ["write_graph"]


def write_graph(
    D: Digraph,
    path: str | os.PathLike,
    *,
    attributes: Mapping[str, Any] | None = None,
    leaders: Iterable[Hashable] | None = None,
    format: str | None = None,
    overwrite: bool = False,
) -> str:
    """Write ``D`` with graph attributes and (if given) the ``leader`` node attribute.

    Supports ``graphml`` and ``json``; the format comes from the extension
    unless ``format`` is given. :func:`load_graph` reads the file back with
    the same labels, arcs, leaders and attributes, with one exception that
    GraphML's text ids impose: string labels that are all integers come
    back as integers (see the module notes on labels).

    An existing file is never replaced unless ``overwrite`` is true, and a
    symbolic link is never written through or replaced. The file is written
    by :func:`robustcheck.files.write_file`, the one way robustcheck writes
    files: a new temporary file in the same directory, then moved into
    place (``os.replace``, or a hard link when not overwriting), so a failure
    while writing leaves no partial file behind and an existing file is
    either kept or replaced whole (with its permission bits).

    Returns
    -------
    str
        The format written.

    Raises
    ------
    GraphInputError
        The file exists (without ``overwrite``), is a symbolic link, cannot
        be written, the format cannot be written, or an attribute value has
        a type the format cannot hold.
    """
    path = os.fspath(path)
    fmt = detect_format(path, format)
    if fmt not in ("graphml", "json"):
        raise GraphInputError(path, f"writing {fmt} is not supported; use .graphml or .json")
    leader_set = set(leaders) if leaders is not None else None
    if leader_set is not None and not leader_set <= set(D.labels):
        raise InvalidParameter(f"leaders {sorted(map(str, leader_set - set(D.labels)))} are not nodes of the graph")
    arcs = [(D.labels[j], D.labels[i]) for j, i in D.arcs()]
    if not D.directed:  # an undirected edge is written once
        arcs = [(u, v) for u, v in arcs if D.index[u] < D.index[v]]
    if fmt == "json":
        data = {
            "directed": D.directed,
            "multigraph": False,
            "graph": dict(attributes or {}),
            "nodes": [{"id": label, **({"leader": label in leader_set} if leader_set is not None else {})}
                      for label in D.labels],
            "edges": [{"source": u, "target": v} for u, v in arcs],
        }
        try:
            payload = json.dumps(data, indent=1) + "\n"
        except (TypeError, ValueError) as error:
            raise GraphInputError(path, f"cannot write as JSON: {error}") from None
    else:
        import networkx as nx  # its GraphML writer; loaded only here, to keep start-up short

        G: nx.Graph = nx.DiGraph() if D.directed else nx.Graph()
        for label in D.labels:
            G.add_node(label, **({"leader": label in leader_set} if leader_set is not None else {}))
        G.add_edges_from(arcs)
        G.graph.update(attributes or {})
        try:
            payload = "\n".join(nx.generate_graphml(G)) + "\n"
        except (nx.NetworkXError, TypeError, ValueError) as error:
            raise GraphInputError(path, f"cannot write as GraphML: {error}") from None
    _write_whole(path, payload, overwrite)
    return fmt


def _write_whole(path: str, payload: str, overwrite: bool) -> None:
    """Put ``payload`` at ``path`` in one step, by :func:`robustcheck.files.write_file` (symbolic links refused)."""
    from ..files import write_file

    try:
        data = payload.encode("utf-8")
    except UnicodeEncodeError as error:
        raise GraphInputError(path, f"cannot be written as UTF-8: {error.reason}") from None
    try:
        write_file(path, data, force=overwrite, links=False)
    except OutputError as error:
        # The graph writer's errors name the file as GraphInputError does.
        message = str(error)
        prefix = f"{path}: "
        raise GraphInputError(path, message[len(prefix):] if message.startswith(prefix) else message) from None
