"""Edge lists: ``u v`` is the edge u -> v; a line with one token declares a node.

:func:`read_edgelist` tries :func:`parse_fast` (numpy, for files of integer
labels only) and otherwise :func:`parse_general`; on every file the fast
path accepts, both give the same digraph. With a ``delimiter`` (``--delimiter
';'``) the two ends of an edge are separated by that character instead of
whitespace, so labels may contain spaces and commas; the numpy path is then
not used.
"""

from __future__ import annotations

import numpy as np

from ..errors import GraphInputError
from ._common import Parsed, fast_or_general, from_text_indices, token_lines
from ._scan import delimited_lines, first_appearance, integer_tokens

__all__ = ["read_edgelist", "parse_fast", "parse_general"]


def read_edgelist(path: str, text: str, undirected: bool, delimiter: str | None = None) -> Parsed:
    """The nodes (in order of first appearance) and edges of an edge list."""
    return fast_or_general(parse_fast, parse_general, path, text, undirected, delimiter)


def parse_fast(text: str, undirected: bool) -> Parsed | None:
    """The edge list as index arrays, or None unless every token is an integer and no line has 3+."""
    scanned = integer_tokens(text)
    if scanned is None:
        return None
    values, begins = scanned
    continues = ~begins
    if bool((continues[1:] & continues[:-1]).any()):
        return None  # a line with three or more tokens: parse_general names it
    labels, index = first_appearance(values)
    second = np.flatnonzero(continues)  # the v of each line "u v"; u is the token before it
    return Parsed(labels, [], not undirected, index_arcs=(index[second - 1], index[second]))


def parse_general(path: str, text: str, undirected: bool, delimiter: str | None = None) -> Parsed:
    """The edge list, one line at a time: any labels, and the error messages."""
    index: dict[str, int] = {}
    number_of = index.setdefault  # number_of(token, len(index)): its position, a new one if unseen
    sources: list[int] = []
    targets: list[int] = []
    lines = token_lines(path, text) if delimiter is None else delimited_lines(path, text, delimiter)
    for number, tokens in lines:
        if len(tokens) == 2:
            sources.append(number_of(tokens[0], len(index)))
            targets.append(number_of(tokens[1], len(index)))
        elif len(tokens) == 1:
            number_of(tokens[0], len(index))
        elif delimiter is None:
            raise GraphInputError(
                path, f"line {number}: expected 'u v' (an edge) or a single node, got {len(tokens)} tokens: "
                      f"{' '.join(tokens)!r} (edge weights and data columns are not supported; for labels "
                      "with spaces, separate the two ends with another character and pass --delimiter)")
        else:
            raise GraphInputError(
                path, f"line {number}: expected 'u{delimiter}v' (an edge) or a single node, got {len(tokens)} "
                      f"labels: {delimiter.join(tokens)!r} (edge weights and data columns are not supported; "
                      "a CSV file with a header reads them)")
    return from_text_indices(index, sources, targets, not undirected)
