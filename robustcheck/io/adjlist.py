"""Adjacency lists: ``u v1 v2 ...`` gives the edges u -> v1, u -> v2, ...

:func:`read_adjlist` tries :func:`parse_fast` (numpy, for files of integer
labels only) and otherwise :func:`parse_general`; on every file the fast
path accepts, both give the same digraph. With a ``delimiter`` (``--delimiter
';'``) the labels of a line are separated by that character instead of
whitespace, so they may contain spaces and commas.

Misreading. networkx's ``write_adjlist`` writes one line per node, the node
first, and separates labels with single spaces, so a label with a space
(``Evelyn Jefferson`` in the Davis southern women graph) becomes two tokens
and the file reads as a different graph. Such a file has a tell: every line
starts with a different node, yet some tokens never start a line.
:func:`misread_warning` then warns (only when no delimiter was given).
"""

from __future__ import annotations

import numpy as np

from ._common import Parsed, fast_or_general, from_text_indices, token_lines
from ._scan import delimited_lines, first_appearance, integer_tokens

__all__ = ["read_adjlist", "parse_fast", "parse_general", "misread_warning"]


def read_adjlist(path: str, text: str, undirected: bool, delimiter: str | None = None) -> Parsed:
    """The nodes (in order of first appearance) and edges of an adjacency list."""
    return fast_or_general(parse_fast, parse_general, path, text, undirected, delimiter)


def parse_fast(text: str, undirected: bool) -> Parsed | None:
    """The adjacency list as index arrays, or None unless every token is an integer."""
    scanned = integer_tokens(text)
    if scanned is None:
        return None
    values, begins = scanned
    labels, index = first_appearance(values)
    heads = np.flatnonzero(begins)  # the first token of each line
    line = np.cumsum(begins) - 1  # each token's line, counting non-blank lines only
    tails = np.flatnonzero(~begins)
    return Parsed(labels, [], not undirected, index_arcs=(index[heads[line[tails]]], index[tails]))


def parse_general(path: str, text: str, undirected: bool, delimiter: str | None = None) -> Parsed:
    """The adjacency list, one line at a time: any labels, and the error messages."""
    index: dict[str, int] = {}
    number_of = index.setdefault  # number_of(token, len(index)): its position, a new one if unseen
    sources: list[int] = []
    targets: list[int] = []
    heads: list[tuple[int, str]] = []  # (line number, first token), for misread_warning
    lines = token_lines(path, text) if delimiter is None else delimited_lines(path, text, delimiter)
    for number, tokens in lines:
        heads.append((number, tokens[0]))
        source = number_of(tokens[0], len(index))
        for target in tokens[1:]:
            sources.append(source)
            targets.append(number_of(target, len(index)))
    parsed = from_text_indices(index, sources, targets, not undirected)
    if delimiter is None:
        warning = misread_warning(path, text, heads, index)
        if warning is not None:
            parsed.warnings.append(warning)
    return parsed


def misread_warning(path: str, text: str, heads: list[tuple[int, str]], index: dict[str, int]) -> str | None:
    """The warning for a file that looks like one line per node but names nodes that start no line.

    Integer-only files (the numpy path) are never checked: a token that is a
    number cannot be half of a spaced label.
    """
    starters = {token for _, token in heads}
    if len(starters) < len(heads) or len(starters) == len(index):
        return None  # a node with two lines (not networkx's layout), or every token starts a line
    for number, raw in enumerate(text.splitlines(), start=1):
        tokens = raw.split("#", 1)[0].split()
        stray = [token for token in tokens[1:] if token not in starters]
        if stray:
            count = len(index) - len(starters)
            return (f"{path}: {count} label(s) never start a line although every line starts with a different "
                    f"node, as networkx writes adjacency lists (first: {stray[0]!r} on line {number}: "
                    f"{' '.join(tokens)!r}); if labels contain spaces the file is misread: write it with another "
                    "delimiter (e.g. nx.write_adjlist(G, path, delimiter=';')) and pass --delimiter ';' (a node "
                    "that only receives edges may also have no line of its own)")
    return None
