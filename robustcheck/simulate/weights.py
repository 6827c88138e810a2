"""Fixed W-MSR weights read from a graph file's ``weight`` edge attribute (``--weights file``).

Meaning. The weight w of the edge j -> i is w_ij, the weight agent i gives
to j's value; an undirected edge {i, j} gives w_ij = w_ji = w. A self-loop
i -> i, if the file has one, gives i's own weight w_ii (the loader drops
self-loops from the graph, not from the weights); without one, w_ii is
what the row leaves: 1 - sum_j w_ij.

Conditions (docs/definitions.md, *W-MSR*; [LZKS13, Sec. III]): W-MSR needs,
for every agent i and step t, weights w_ij[t] >= alpha > 0 on the values it
keeps, R_i[t], summing to 1. For weights fixed in a file this is asked of
the whole inclusive neighbourhood J_i = V_i ∪ {i}: every w_ij (own weight
included) is finite and positive, at least ``alpha`` when a bound is given,
and each row sums to 1 (within 1e-6, for files written with few digits).
:func:`read_weights` refuses anything else, naming the agent or edge.

Renormalisation. W-MSR removes up to 2F values at each step, so the file's
row no longer sums to 1 over R_i[t]. The simulator uses the weights of the
kept values, renormalised proportionally:

    w_ij[t] = w_ij / sum_{k in R_i[t]} w_ik      (j in R_i[t]).

This keeps both conditions: the denominator is at most 1, so w_ij[t] >=
w_ij >= alpha, and the row sums to 1. It is also the rule under which
uniform file weights (w_ij = 1/|J_i|) give exactly the default uniform
weights 1/|R_i[t]|; moving the removed weight to the agent's own value,
the other common choice, would not. When equal values from different
in-neighbours straddle the cut, the value removed is that of the later
node in the file's order among the large values, and of the earlier node
among the small ones (the values are sorted stably, own value first, then
in-neighbours in node order); with unequal weights this choice matters,
and it is fixed so that runs are reproducible.

Formats: GraphML, node-link JSON and GML edge attributes ``weight``, the
``weight`` column of a CSV edge list, and an edge list's data column (a
dict ``{'weight': 0.25}`` as ``nx.write_edgelist`` writes it, or a third
column ``0.25`` as ``nx.write_weighted_edgelist`` does). They are the edge
attributes the graph reader keeps (:attr:`robustcheck.io.LoadedGraph.edge_data`),
so the file is read once, by :func:`robustcheck.io.load_graph`, with the
same labels, limits and one-line errors as the graph itself. Adjacency
lists carry no weights.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import GraphInputError, InvalidParameter
from ..graph import Digraph
from ..io import LoadedGraph, load_graph
from ..io.reader import DELIMITED

__all__ = ["ArcWeights", "read_weights", "weights_from_arcs", "ROW_TOLERANCE"]

#: How far a row's sum may be from 1 (files often hold 6 significant digits).
ROW_TOLERANCE = 1e-6


@dataclass(frozen=True, eq=False)
class ArcWeights:
    """w_ij for every agent i and j in J_i, by node index; checked as the module docstring says.

    ``incoming[i][j]`` is w_ij for j in V_i, ``own[i]`` is w_ii; ``alpha`` is
    the smallest weight, ``source`` says where they came from.
    """

    own: tuple[float, ...]
    incoming: tuple[dict[int, float], ...]
    alpha: float
    source: str

    def table(self, rows: Iterable[int], columns: np.ndarray) -> np.ndarray:
        """Weights aligned with the simulator's received-value table (column 0 own, then in-neighbours).

        ``columns[k, c]`` is the node whose value row k receives in column c
        (n for padding, which gets weight 0).
        """
        out = np.zeros(columns.shape)
        for k, i in enumerate(rows):
            out[k, 0] = self.own[i]
            for c in range(1, columns.shape[1]):
                j = int(columns[k, c])
                if j in self.incoming[i]:
                    out[k, c] = self.incoming[i][j]
        return out

    def describe(self) -> str:
        return f"fixed ({self.source}, smallest {self.alpha:g}, renormalised over the kept values)"


def weights_from_arcs(D: Digraph, weights: dict[tuple[int, int], float], source: str, *,
                      alpha: float | None = None, where: str = "the weights") -> ArcWeights:
    """Check and assemble ``weights[(j, i)]`` = w_ij (``(i, i)`` for an own weight) into :class:`ArcWeights`.

    Raises InvalidParameter naming ``where`` and the agent: a missing or
    non-positive weight, one below ``alpha``, or a row that does not sum to 1.
    """
    if alpha is not None and not alpha > 0:
        raise InvalidParameter(f"--alpha must be positive, got {alpha}")
    label = D.labels
    own: list[float] = []
    incoming: list[dict[int, float]] = []
    for i in range(D.n):
        row: dict[int, float] = {}
        for j in sorted(D.in_neighbors[i]):
            if (j, i) not in weights:
                raise InvalidParameter(f"{where}: the edge {label[j]!r} -> {label[i]!r} has no weight; give every "
                                       "edge one (the weight agent i gives to j's value)")
            row[j] = weights[(j, i)]
        for j, w in row.items():
            if not (math.isfinite(w) and w > 0):
                raise InvalidParameter(f"{where}: the edge {label[j]!r} -> {label[i]!r} has weight {w!r}; W-MSR "
                                       "weights are positive (every kept value is weighted by at least alpha > 0)")
        total = sum(row.values())
        if (i, i) in weights:
            w_ii = weights[(i, i)]
            if not (math.isfinite(w_ii) and w_ii > 0):
                raise InvalidParameter(f"{where}: agent {label[i]!r} gives its own value weight {w_ii!r} "
                                       "(its self-loop); W-MSR weights are positive")
            if abs(total + w_ii - 1) > ROW_TOLERANCE:
                raise InvalidParameter(
                    f"{where}: the weights of agent {label[i]!r} sum to {total + w_ii:.9g} over its in-neighbours "
                    f"and itself (own weight {w_ii:g}), not 1; W-MSR needs each row to sum to 1 over J_i")
        else:
            w_ii = 1.0 - total
            if not w_ii > ROW_TOLERANCE:
                raise InvalidParameter(
                    f"{where}: the edges into agent {label[i]!r} weigh {total:.9g} in all, leaving its own value "
                    f"{w_ii:.3g} (own weight = 1 - the sum, as it has no self-loop weight); W-MSR needs a positive "
                    "own weight and each row to sum to 1")
        own.append(w_ii)
        incoming.append(row)
    smallest = min(min(own), min((w for row in incoming for w in row.values()), default=math.inf))
    if alpha is not None and smallest < alpha:
        i, j = next((i, j) for i in range(D.n) for j, w in [(i, own[i]), *incoming[i].items()]
                    if w == smallest)
        raise InvalidParameter(f"{where}: the weight {smallest:g} of {label[j]!r} -> {label[i]!r} is below "
                               f"--alpha {alpha:g}")
    return ArcWeights(tuple(own), tuple(incoming), smallest, source)


def _number(path: str, value: Any, what: str) -> float:
    if isinstance(value, bool):
        raise GraphInputError(path, f"{what}: the weight {value!r} is not a number")
    try:
        return float(value)
    except (TypeError, ValueError):
        raise GraphInputError(path, f"{what}: the weight {value!r} is not a number") from None


def _collect(D: Digraph, loaded: LoadedGraph) -> dict[tuple[int, int], float]:
    """The ``weight`` of every edge record of ``loaded`` -> {(j, i): w_ij}, by node index of ``D``.

    ``D`` need not be ``loaded.digraph`` (a replay's graph comes from its
    result file), so labels are matched by their text.
    """
    path = loaded.path
    by_text: dict[str, int] = {}
    for i, label in enumerate(D.labels):
        by_text.setdefault(str(label), i)
    out: dict[tuple[int, int], float] = {}
    for edge in loaded.edge_data:
        where = edge.where
        ends = []
        for end in (edge.source, edge.target):
            if str(end) not in by_text:
                raise GraphInputError(path, f"{where}: {str(end)!r} is not a node of the graph")
            ends.append(by_text[str(end)])
        value = edge.attributes.get("weight")
        if value is None:
            raise GraphInputError(path, f"{where} has no 'weight'; with --weights file every edge needs one (on "
                                        "j -> i, the weight agent i gives to j's value)")
        w = _number(path, value, where)
        j, i = ends
        for key in [(j, i)] + ([(i, j)] if edge.undirected and i != j else []):
            if key in out and out[key] != w:
                raise GraphInputError(path, f"{where}: a second weight {w:g} for the edge {D.labels[key[0]]!r} -> "
                                            f"{D.labels[key[1]]!r}, which already has {out[key]:g}")
            out[key] = w
    return out


#: The formats whose files can carry edge weights.
WEIGHTED = ("graphml", "json", "gml", "csv", "edgelist", "tsv")


def read_weights(D: Digraph, path: str, format: str, *, undirected: bool = False, delimiter: str | None = None,
                 alpha: float | None = None, header: bool | None = None) -> ArcWeights:
    """The checked W-MSR weights of ``path``, the file ``D`` was read from (see the module notes).

    ``format`` is the format it was read as; ``undirected``,
    ``delimiter`` and ``header`` as when it was loaded (the file is read
    again by :func:`robustcheck.io.load_graph`). ``alpha``, if given, is a
    lower bound every weight must meet.

    Raises
    ------
    GraphInputError
        Whatever the graph reader refuses, a format without weights, an
        edge without a weight, a weight that is not a number, two weights
        for one arc.
    InvalidParameter
        Weights that break the W-MSR conditions.
    """
    if format not in WEIGHTED:
        raise GraphInputError(path, f"--weights file: {format} files carry no edge weights; use an edge list with "
                                    "a data column (nx.write_edgelist), a CSV edge list with a weight column, or "
                                    "GraphML, node-link JSON or GML with a 'weight' edge attribute")
    # A text format is read the way D was: undirected when D is (a replay's D comes from its result file).
    undirected = undirected or (format in DELIMITED and not D.directed)
    loaded = load_graph(path, format, undirected=undirected, delimiter=delimiter, header=header)
    if not loaded.edge_data:
        if format in ("edgelist", "tsv"):
            raise GraphInputError(path, "--weights file: the edge list has no data column; write it with "
                                        "nx.write_edgelist(G, path) (a dict such as {'weight': 0.25} after each "
                                        "edge) or nx.write_weighted_edgelist(G, path) (u v weight)")
        raise GraphInputError(path, f"--weights file: the edges of this {format} file have no attributes; give "
                                    "every edge a 'weight'")
    weights = _collect(D, loaded)
    return weights_from_arcs(D, weights, f"the 'weight' attribute of {path}", alpha=alpha, where=path)
