"""Saved results: reading back the JSON of ``verify --json`` and ``measure --json``.

``replay`` and ``report`` both start from a saved result and the graph file it
names; this module is the one place that reads them, checks their shape, and
makes sure the graph file still is the graph the result was computed on.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from .errors import GraphInputError
from .graph import Digraph

__all__ = ["is_measurement", "load_result", "check_result", "load_result_graph"]


def is_measurement(data: Mapping[str, Any]) -> bool:
    """True for the JSON object of ``measure --json`` (no ``property`` key, bounds as objects)."""
    return "property" not in data and isinstance(data.get("r"), Mapping) and "lower" in data["r"]


def load_result(path: str | os.PathLike) -> dict[str, Any]:
    """Read the JSON object of ``verify --json`` or ``measure --json``.

    Raises
    ------
    GraphInputError
        When the file is missing, is not JSON, or is neither kind of object.
    """
    from .io import read_text_file

    path = os.fspath(path)
    text = read_text_file(path, "result")
    try:
        data = json.loads(text)
    except json.JSONDecodeError as error:
        raise GraphInputError(path, f"not JSON: {error.msg} at line {error.lineno}") from None
    check_result(data, path)
    return data


def check_result(data: Any, path: str = "the result") -> None:
    """Raise GraphInputError unless ``data`` looks like a verify or measure result."""
    if not isinstance(data, dict):
        raise GraphInputError(path, "is not a robustcheck result (expected a JSON object)")
    if "error" in data and "graph" not in data:
        raise GraphInputError(path, f"records an error, not a result: {data['error']}")
    if not isinstance(data.get("graph"), dict) or "nodes" not in data["graph"]:
        raise GraphInputError(path, "is not a robustcheck result (no 'graph' object with 'nodes')")
    if is_measurement(data):
        return
    missing = [key for key in ("property", "params", "verdict", "engine") if key not in data]
    if missing:
        raise GraphInputError(path, f"is not a robustcheck result (missing {', '.join(missing)})")
    if data["verdict"] not in ("holds", "fails", "unknown"):
        raise GraphInputError(path, f"has an unknown verdict {data['verdict']!r}")


def load_result_graph(data: Mapping[str, Any], base_dir: str | os.PathLike | None = None) -> Digraph:
    """Reload the graph a result names (``graph.file`` with ``graph.format``).

    A relative path is tried from the current directory (where the command
    ran), then from ``base_dir`` (where the result file lies).

    Raises
    ------
    GraphInputError
        When the result names no file, the file cannot be read, or it is not
        the graph the result describes (different node or edge count).
    """
    from .io import load_graph

    graph = data["graph"]
    name = graph.get("file")
    if not name:
        raise GraphInputError("the result", "names no graph file (it was computed on a graph in memory); "
                                            "give the graph with --graph")
    path = Path(name)
    if not path.is_absolute() and not path.exists() and base_dir is not None and (Path(base_dir) / path).exists():
        path = Path(base_dir) / path
    if not path.exists():
        raise GraphInputError(name, "no such file: the result names this graph file, relative to the directory it "
                                    "was computed in; run from there, or give the graph with --graph FILE")
    loaded = load_graph(path, graph.get("format"), undirected=bool(graph.get("undirected", False)))
    D = loaded.digraph
    if D.n != graph["nodes"] or ("edges" in graph and D.edge_count != graph["edges"]):
        raise GraphInputError(path, f"has {D.n} nodes and {D.edge_count} edges, but the result was computed on "
                                    f"{graph['nodes']} nodes and {graph.get('edges')} edges; was the file changed?")
    return D
