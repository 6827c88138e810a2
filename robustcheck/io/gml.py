"""GML, through networkx's parser.

``directed 1`` makes a digraph; absent or 0 is undirected (GML's default).
Any other value of ``directed`` (or ``multigraph``), such as the string
``"0"``, is refused, as JSON refuses a non-boolean ``directed``. A node's
``label`` is its name when every node has one and they are distinct;
otherwise the integer ``id`` is (edges always refer to ids). NaN and
infinite ids or labels are refused. When some edge has attributes (other
than ``source`` and ``target``), every edge's are kept in
:attr:`~robustcheck.io.LoadedGraph.edge_data`.
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING, Any

from ..errors import GraphInputError
from ._common import DIRECTED_ONLY, MAX_DIGITS, Parsed, check_label, integer_labels

if TYPE_CHECKING:
    import networkx as nx

__all__ = ["read_gml"]


#: GML's tokens, as networkx's tokenizer reads them (strings first, so a bracket in a string is no bracket).
_TOKEN = re.compile(r'"[^"]*"|#[^\n]*|\[|\]|[A-Za-z][0-9A-Za-z_]*\b|[^\s\[\]"#]+')


def _check_flags(path: str, text: str) -> None:
    """Refuse a graph-level ``directed`` or ``multigraph`` that is not the integer 0 or 1.

    networkx reads the value's truth, so ``directed "0"`` would make a
    digraph; the value is looked up here on the tokens, at the graph's own
    level (not inside a node, an edge or an attribute list).
    """
    depth = 0
    tokens = _TOKEN.finditer(text)
    for match in tokens:
        token = match.group()
        if token == "[":
            depth += 1
        elif token == "]":
            depth -= 1
        elif depth == 1 and token in ("directed", "multigraph"):
            value = next(tokens, None)
            shown = value.group() if value is not None else "nothing"
            if shown not in ("0", "1"):
                raise GraphInputError(path, f"'{token}' must be 0 or 1, got {shown[:40]}")


def _parse_gml(path: str, text: str) -> nx.Graph:
    import networkx as nx

    lines = text.splitlines()
    try:
        return nx.parse_gml(lines, label="id")
    except nx.NetworkXError as error:
        # networkx rejects repeated edges unless the file says "multigraph 1";
        # docs/definitions.md, *Graphs*: parallel edges collapse, so read it as one.
        if "is duplicated" in str(error) and str(error).startswith("edge"):
            patched = re.sub(r"\bmultigraph\s+0\b", "", text, count=1)
            patched = re.sub(r"\bgraph\s*\[", "graph [ multigraph 1 ", patched, count=1)
            return nx.parse_gml(patched.splitlines(), label="id")
        raise


def read_gml(path: str, text: str, undirected: bool) -> Parsed:
    """Nodes, edges, direction and attributes of a GML file (networkx's parser)."""
    import networkx as nx  # loaded for GML files only, to keep start-up short

    try:
        G = _parse_gml(path, text)
    except RecursionError:
        raise GraphInputError(path, "malformed GML: lists nested too deeply") from None
    except (nx.NetworkXError, ValueError, KeyError, TypeError, SyntaxError, AttributeError, IndexError) as error:
        message = str(error).strip().splitlines()[0] if str(error).strip() else type(error).__name__
        if "integer string conversion" in message:
            message = f"a number has more than {MAX_DIGITS} digits, the most robustcheck reads"
        if "undefined" in message:
            message += " (missing node)"
        raise GraphInputError(path, f"malformed GML: {message[:300]}") from None
    _check_flags(path, text)
    if undirected and G.is_directed():
        raise GraphInputError(path, DIRECTED_ONLY)
    warnings = []
    label_of = {v: data.get("label") for v, data in G.nodes(data=True)}
    texts = [str(x) for x in label_of.values() if isinstance(x, (str, int))]
    if len(G) and len(texts) == len(G) and len(set(texts)) == len(texts):
        names = integer_labels(texts)
        mapping = {v: names[str(label_of[v])] for v in G.nodes}
        strip = "label"
    else:
        if any(x is not None for x in label_of.values()):
            warnings.append(f"{path}: node labels are missing or repeated, so nodes are named by their GML id")
        mapping = {v: v for v in G.nodes}
        strip = None
    for v in G.nodes:
        check_label(path, mapping[v], "a node's id or label")
    node_attributes = {mapping[v]: {k: x for k, x in data.items() if k != strip} for v, data in G.nodes(data=True)}
    edge_data: list[tuple[int, int, int, dict[str, Any], bool]] = []
    if any(data for *_, data in G.edges(data=True)):
        position_of = {v: position for position, v in enumerate(G.nodes)}
        edge_data = [(number, position_of[u], position_of[v], dict(data), not G.is_directed())
                     for number, (u, v, data) in enumerate(G.edges(data=True), start=1)]
    return Parsed([mapping[v] for v in G.nodes], [(mapping[u], mapping[v]) for u, v, *_ in G.edges],
                  G.is_directed(), dict(G.graph), node_attributes, warnings, edge_data=edge_data,
                  edge_numbering="edge")
