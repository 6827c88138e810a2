"""The graph of a saved result: which file may be read, and that it is the graph the result was computed on."""

from __future__ import annotations

import os
import stat
from collections.abc import Callable, Mapping
from typing import Any

from ..errors import GraphInputError
from ..graph import Digraph
from .schema import _shown


def _inside(path: str, folder: str) -> bool:
    try:
        return os.path.commonpath([path, folder]) == folder
    except ValueError:  # different drives
        return False


def _named_graph(data: Mapping[str, Any], source: str, folder: str) -> str:
    """The path of the graph file a result names, when robustcheck may read it (module notes)."""
    name = data["graph"].get("file")
    if not name:
        raise GraphInputError(source, "names no graph file (it was computed on a graph in memory); "
                                      "give the graph with --graph FILE")
    base = os.path.realpath(folder)
    candidate = os.path.join(base, name)  # an absolute name stays itself
    real = os.path.realpath(candidate)
    if not _inside(real, base):
        raise GraphInputError(source, f"names the graph file {_shown(name)}, which is not inside the result file's "
                                      f"folder {base}; robustcheck reads only a graph given with --graph FILE or "
                                      "one in that folder: give the graph with --graph FILE")
    try:
        mode = os.stat(real).st_mode
    except OSError:
        raise GraphInputError(source, f"names the graph file {_shown(name)}, which is not in {base}; run from the "
                                      "result's folder, or give the graph with --graph FILE") from None
    if not stat.S_ISREG(mode):
        raise GraphInputError(source, f"names {_shown(name)}, which is not a regular file; give the graph with "
                                      "--graph FILE")
    return real


def result_graph_path(data: Mapping[str, Any], result_path: str | os.PathLike | None = None, *,
                      graph: str | os.PathLike | None = None) -> str:
    """The graph file :func:`load_result_graph` reads: ``graph`` if given, else the one the result names."""
    if graph is not None:
        return os.fspath(graph)
    source = os.fspath(result_path) if result_path is not None and os.fspath(result_path) != "-" else "<stdin>"
    folder = os.path.dirname(os.path.abspath(source)) if source != "<stdin>" else os.getcwd()
    return _named_graph(data, source, folder)


def load_result_graph(data: Mapping[str, Any], result_path: str | os.PathLike | None = None, *,
                      graph: str | os.PathLike | None = None, format: str | None = None, undirected: bool = False,
                      warn: Callable[[str], None] | None = None) -> Digraph:
    """The graph of a saved result: ``graph`` if the user gave one, else the file the result names.

    A file the result names is read only when it lies inside the folder of
    ``result_path`` (the current directory for a result read from stdin,
    ``result_path`` None or ``-``), and a reader's problem with it is
    reported without quoting the file. Either way, the graph's
    :attr:`~robustcheck.graph.Digraph.digest` must equal the result's
    ``graph.sha256``. A result without a hash (saved before robustcheck recorded one) is
    accepted only with a ``graph`` the user gave, after a warning, if the
    node and edge counts agree.

    Raises
    ------
    GraphInputError
        When no readable graph may be read, or it is not the graph the result
        was computed on.
    """
    from ..io import load_graph

    source = os.fspath(result_path) if result_path is not None and os.fspath(result_path) != "-" else "<stdin>"
    recorded = data["graph"]
    say = warn or (lambda message: None)
    if graph is not None:
        loaded = load_graph(graph, format, undirected=undirected)
        for message in loaded.warnings:
            say(message)
        D, shown = loaded.digraph, os.fspath(graph)
    else:
        folder = os.path.dirname(os.path.abspath(source)) if source != "<stdin>" else os.getcwd()
        path = _named_graph(data, source, folder)
        fmt = recorded.get("format")
        try:
            loaded = load_graph(path, fmt, undirected=bool(recorded.get("undirected", False)),
                                delimiter=recorded.get("delimiter"), header=recorded.get("header"))
        except GraphInputError:
            # The reader's message may quote the file, which the user did not choose: say only that it failed.
            raise GraphInputError(recorded["file"], f"cannot be read as {fmt or 'a graph'} (the result {source} "
                                                    "names it); check it with robustcheck verify") from None
        for message in loaded.warnings:
            say(message)
        D, shown = loaded.digraph, recorded["file"]
    expected = recorded.get("sha256")
    if expected is None:
        if graph is None:
            raise GraphInputError(source, "records no graph hash (graph.sha256; results saved before robustcheck "
                                          "recorded it have none), so the graph file it names cannot be confirmed; "
                                          "give the graph with --graph FILE to use it anyway")
        if D.n != recorded["nodes"] or ("edges" in recorded and D.edge_count != recorded["edges"]):
            raise GraphInputError(shown, f"has {D.n} nodes and {D.edge_count} edges, but the result was computed on "
                                         f"{recorded['nodes']} nodes and {recorded.get('edges')} edges")
        say(f"{source} records no graph hash (graph.sha256), so robustcheck cannot confirm that {shown} is the graph "
            "it was computed on; only the node and edge counts were compared")
        return D
    if D.digest != expected:
        raise GraphInputError(shown, f"is not the graph the result was computed on: its SHA-256 is "
                                     f"{D.digest[:16]}…, the result records {expected[:16]}… (was the file changed, "
                                     "or is it another graph?)")
    return D
