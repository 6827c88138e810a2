"""The immutable digraph model every other module works on.

Nodes are stored by internal index ``0..n-1``; ``labels[i]`` is the label the
node had in its file. Only the I/O layer and the result layer ever look at
labels: the definitions and engines work with indices.

Conventions (docs/definitions.md, section *Graphs*): an edge ``(j, i)`` means
j -> i, agent i receives j's value, and ``V_i`` is the set of in-neighbours of
i. Self-loops carry no information and are removed here; parallel edges
collapse.
"""

from __future__ import annotations

import difflib
import gc
import hashlib
import json
import sys
from collections.abc import Hashable, Iterable, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from itertools import chain, islice
from typing import TYPE_CHECKING, Any

import numpy as np

from .errors import InvalidParameter, brief

if TYPE_CHECKING:
    import networkx as nx  # imported where a conversion needs it: it costs about 0.1 s of every start-up

__all__ = ["Digraph", "as_digraph", "EMPTY_GRAPH"]

#: The one message for a graph with no nodes (docs/definitions.md, *Graphs*: n >= 1), file or networkx graph.
EMPTY_GRAPH = "the graph is empty: it has no nodes"



def did_you_mean(text: str, choices: Iterable[str]) -> str:
    """``"; did you mean 'X'?"`` for the closest of ``choices`` to a mistyped ``text``, or ``""``.

    >>> did_you_mean("Strozi", ["Medici", "Strozzi", "Peruzzi"])
    "; did you mean 'Strozzi'?"
    >>> did_you_mean("zz", ["a", "b"])
    ''
    """
    close = difflib.get_close_matches(text, list(islice(choices, 100_000)), n=3, cutoff=0.75)
    close = [c for c in close if c != text]
    if not close:
        return ""
    return "; did you mean " + " or ".join(repr(c) for c in close) + "?"


@dataclass(frozen=True, eq=False)
class Digraph:
    """A finite simple digraph with labelled nodes.

    Parameters
    ----------
    labels
        The node labels, in node order (the order of the file).
    in_neighbors
        ``in_neighbors[i]`` is ``V_i`` as a frozenset of node indices.
    directed
        False when the graph came from an undirected description; the arc set
        is then symmetric. It only affects how edges are counted and shown.

    Use :meth:`from_edges` or :meth:`from_networkx` rather than the
    constructor.
    """

    labels: tuple[Hashable, ...]
    in_neighbors: tuple[frozenset[int], ...]
    directed: bool = True
    self_loops_dropped: int = field(default=0, compare=False)

    # -- construction -----------------------------------------------------
    @classmethod
    def from_edges(
        cls,
        labels: Iterable[Hashable],
        edges: Iterable[tuple[Hashable, Hashable]],
        *,
        directed: bool = True,
    ) -> Digraph:
        """Build a digraph from labels and ``(u, v)`` edges meaning u -> v.

        Every endpoint must be among ``labels``. With ``directed=False`` each
        edge is added in both directions. Self-loops are dropped and counted
        in ``self_loops_dropped``.

        Examples
        --------
        >>> D = Digraph.from_edges("abc", [("a", "b"), ("b", "c"), ("c", "c")])
        >>> D.n, D.arc_count, D.self_loops_dropped
        (3, 2, 1)
        >>> sorted(D.labels[j] for j in D.in_neighbors[D.index["c"]])
        ['b']
        """
        labels = tuple(labels)
        index: dict[Hashable, int] = {}
        for position, label in enumerate(labels):
            if label in index:
                raise ValueError(f"duplicate node label {label!r}")
            index[label] = position
        incoming: list[set[int]] = [set() for _ in labels]
        loops = 0
        for u, v in edges:
            try:
                j, i = index[u], index[v]
            except KeyError as missing:
                raise ValueError(f"edge ({u!r}, {v!r}) names an unknown node {missing.args[0]!r}") from None
            if i == j:
                loops += 1
                continue
            incoming[i].add(j)
            if not directed:
                incoming[j].add(i)
        return cls(
            labels=labels,
            in_neighbors=tuple(frozenset(s) for s in incoming),
            directed=directed,
            self_loops_dropped=loops,
        )

    @classmethod
    def from_index_arcs(
        cls,
        labels: Iterable[Hashable],
        sources: Iterable[int],
        targets: Iterable[int],
        *,
        directed: bool = True,
    ) -> Digraph:
        """Build a digraph from labels and arcs ``sources[t] -> targets[t]`` given by node index.

        The fast counterpart of :meth:`from_edges` for large inputs:
        ``sources`` and ``targets`` are integer arrays (or anything
        ``numpy.asarray`` accepts) of positions in ``labels``. As in
        :meth:`from_edges`, parallel arcs collapse, self-loops are dropped and
        each occurrence is counted in ``self_loops_dropped``, and with
        ``directed=False`` each arc is added in both directions; the result
        equals ``from_edges(labels, [(labels[j], labels[i]) for j, i in
        zip(sources, targets)], directed=directed)``. Its :attr:`in_csr` and
        :attr:`index` come already built.

        Examples
        --------
        >>> D = Digraph.from_index_arcs("abc", [0, 1, 2, 0], [1, 2, 2, 1])
        >>> D.n, D.arc_count, D.self_loops_dropped
        (3, 2, 1)
        >>> D.in_neighbors == Digraph.from_edges("abc", [("a", "b"), ("b", "c"), ("c", "c")]).in_neighbors
        True
        """
        labels = tuple(labels)
        n = len(labels)
        index = dict(zip(labels, range(n)))
        if len(index) != n:
            seen: set[Hashable] = set()
            for label in labels:
                if label in seen:
                    raise ValueError(f"duplicate node label {label!r}")
                seen.add(label)
        j = np.asarray(sources, dtype=np.int64).ravel()
        i = np.asarray(targets, dtype=np.int64).ravel()
        if j.shape != i.shape:
            raise ValueError(f"{j.size} sources but {i.size} targets")
        if j.size and (min(j.min(), i.min()) < 0 or max(j.max(), i.max()) >= n):
            raise ValueError(f"an arc names a node index outside 0..{n - 1}")
        loop = j == i
        loops = int(np.count_nonzero(loop))
        if loops:
            j, i = j[~loop], i[~loop]
        if not directed:
            j, i = np.concatenate((j, i)), np.concatenate((i, j))
        # One sort of the keys i*n + j groups the arcs by receiver, sources increasing.
        key = i * n + j
        key.sort()
        if key.size:
            key = key[np.concatenate(([True], key[1:] != key[:-1]))]
        receiver = key // n if n else key
        source = key - receiver * n
        start = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(np.bincount(receiver, minlength=n), out=start[1:])
        members = iter(source.tolist())
        # Frozensets of ints cannot form reference cycles, so the cyclic garbage
        # collector has nothing to find while they are made; left on, it would
        # rescan the growing heap many times (about half the time on 200,000 nodes).
        collecting = gc.isenabled()
        gc.disable()
        try:
            in_neighbors = tuple([frozenset(islice(members, d)) for d in np.diff(start).tolist()])
        finally:
            if collecting:
                gc.enable()
        D = cls(labels=labels, in_neighbors=in_neighbors, directed=directed, self_loops_dropped=loops)
        start.flags.writeable = source.flags.writeable = False
        D.__dict__["in_csr"] = (start, source)  # fill the cached properties
        D.__dict__["index"] = index
        return D

    @classmethod
    def from_networkx(cls, G: nx.Graph) -> Digraph:
        """Convert a networkx graph; undirected graphs become symmetric digraphs.

        A ``MultiGraph`` or ``MultiDiGraph`` is read the same way: its
        parallel edges collapse to one arc, as in a file that repeats a line
        (docs/definitions.md, *Graphs*), since every property depends only on
        the in-neighbour sets.
        """
        # G.edges() yields (u, v) for every graph class; iterating a multigraph's
        # edge view itself would yield (u, v, key).
        return cls.from_edges(G.nodes, ((u, v) for u, v in G.edges()), directed=G.is_directed())

    @classmethod
    def from_in_neighbors(
        cls, in_neighbors: Sequence[Iterable[int]], *, labels: Sequence[Hashable] | None = None,
        directed: bool = True,
    ) -> Digraph:
        """Build from index-based in-neighbour lists (labels default to 0..n-1)."""
        n = len(in_neighbors)
        labels = tuple(range(n)) if labels is None else tuple(labels)
        edges = [(labels[j], labels[i]) for i, vs in enumerate(in_neighbors) for j in vs]
        return cls.from_edges(labels, edges, directed=directed)

    # -- basic quantities -------------------------------------------------
    @property
    def n(self) -> int:
        return len(self.labels)

    @cached_property
    def index(self) -> dict[Hashable, int]:
        """Map from label to node index."""
        return {label: i for i, label in enumerate(self.labels)}

    @cached_property
    def arc_count(self) -> int:
        """Number of arcs (directed edges) after collapsing and loop removal."""
        return sum(len(s) for s in self.in_neighbors)

    @property
    def edge_count(self) -> int:
        """Edges as the file's model counts them: arcs, or undirected pairs."""
        return self.arc_count if self.directed else self.arc_count // 2

    @cached_property
    def out_neighbors(self) -> tuple[frozenset[int], ...]:
        out: list[set[int]] = [set() for _ in range(self.n)]
        for i, sources in enumerate(self.in_neighbors):
            for j in sources:
                out[j].add(i)
        return tuple(frozenset(s) for s in out)

    @cached_property
    def in_masks(self) -> tuple[int, ...]:
        """``V_i`` as an integer bitmask (bit j set iff j -> i)."""
        return tuple(sum(1 << j for j in s) for s in self.in_neighbors)

    @cached_property
    def in_csr(self) -> tuple[np.ndarray, np.ndarray]:
        """``V_i`` as compressed sparse rows ``(start, sources)``.

        ``sources[start[i]:start[i+1]]`` are the in-neighbours of i in
        increasing order; both are read-only int64 arrays, built once.
        """
        start = np.zeros(self.n + 1, dtype=np.int64)
        np.cumsum(np.fromiter(map(len, self.in_neighbors), dtype=np.int64, count=self.n), out=start[1:])
        sources = np.fromiter(chain.from_iterable(map(sorted, self.in_neighbors)), dtype=np.int64,
                              count=int(start[-1]))
        start.flags.writeable = sources.flags.writeable = False
        return start, sources

    @cached_property
    def in_degrees(self) -> tuple[int, ...]:
        return tuple(len(s) for s in self.in_neighbors)

    def arcs(self) -> list[tuple[int, int]]:
        """All arcs ``(j, i)`` (j -> i) as index pairs, in a stable order."""
        return [(j, i) for i in range(self.n) for j in sorted(self.in_neighbors[i])]

    def to_networkx(self) -> nx.DiGraph:
        """A networkx DiGraph on the labels, with every arc."""
        import networkx as nx

        G = nx.DiGraph()
        G.add_nodes_from(self.labels)
        G.add_edges_from((self.labels[j], self.labels[i]) for j, i in self.arcs())
        return G

    # -- label <-> index --------------------------------------------------
    def indices(self, labels: Iterable[Hashable]) -> frozenset[int]:
        """Node indices of ``labels`` (KeyError on an unknown label)."""
        return frozenset(self.index[label] for label in labels)

    @cached_property
    def _by_text(self) -> dict[str, int | None]:
        """``str(label)`` -> index, None where two labels print the same."""
        out: dict[str, int | None] = {}
        for i, label in enumerate(self.labels):
            out[str(label)] = None if str(label) in out else i
        return out

    def resolve(self, labels: Iterable[Any], what: str, *, by_text: bool = False) -> frozenset[int]:
        """Node indices of user-given ``labels``; the one place labels are resolved.

        A label matches the node that has it. With ``by_text`` (labels read
        back from JSON, where an integer label may have become a string and
        a tuple a list) a label that matches no node also matches the node
        whose label prints the same, when exactly one does.

        Raises
        ------
        InvalidParameter
            Naming ``what`` and the first label that is not a node.

        Examples
        --------
        >>> D = Digraph.from_edges([1, 2, "x"], [])
        >>> sorted(D.resolve([2, "x"], "--leaders"))
        [1, 2]
        >>> sorted(D.resolve(["1"], "the certificate", by_text=True))
        [0]
        """
        return frozenset(self.resolve_each(labels, what, by_text=by_text))

    def resolve_each(self, labels: Iterable[Any], what: str, *, by_text: bool = False) -> list[int]:
        """The node index of each of ``labels``, in their order (repeats kept); the rules of :meth:`resolve`.

        >>> Digraph.from_edges(["a", "b"], []).resolve_each(["b", "a", "b"], "the order")
        [1, 0, 1]
        """
        if isinstance(labels, (str, bytes)):
            raise InvalidParameter(f"{what} must be a collection of node labels, not the string {labels!r}")
        if not isinstance(labels, Iterable):
            raise InvalidParameter(f"{what} must be a collection of node labels, not the {type(labels).__name__} "
                                   f"{brief(labels)}")
        out = []
        for label in labels:
            try:
                out.append(self.index[label])
                continue
            except (KeyError, TypeError):  # TypeError: an unhashable label read from JSON
                pass
            if by_text:
                text = str(tuple(label)) if isinstance(label, list) else str(label)
                match = self._by_text.get(text)
                if match is not None:
                    out.append(match)
                    continue
            raise InvalidParameter(f"{what} names {brief(label, 200)}, which is not a node of the graph"
                                   + did_you_mean(brief(label, 200), map(str, self.labels)))
        return out

    def label_list(self, nodes: Iterable[int]) -> list[Hashable]:
        """Labels of node indices, in node order."""
        return [self.labels[i] for i in sorted(nodes)]

    @cached_property
    def digest(self) -> str:
        """SHA-256 (hex) of the labelled digraph: its labels, its arcs and whether it is directed.

        The content hash that a saved result records (``graph.sha256``), so
        that ``report`` and ``replay`` can tell the graph a result was computed
        on from any other. It depends on the graph, not on the file: not on
        the order of the nodes or edges in the file, nor on its format. What
        is hashed, in this order:

        * ``robustcheck-digraph-v1``, ``directed`` or ``undirected``, and n, one per line;
        * the labels in their canonical order: when every label is an int
          of at most 62 bits, ``int64`` and the sorted values as
          little-endian 64-bit integers; when every label is a string,
          ``str`` and the JSON text of the sorted list; otherwise ``mixed``
          and the JSON list of the labels' canonical texts
          (:func:`_label_key`), sorted by kind and then by value;
        * the arcs ``j -> i`` as ``rank(j) * n + rank(i)`` (ranks in that
          canonical order), sorted, as little-endian 64-bit integers.

        Examples
        --------
        >>> a = Digraph.from_edges([1, 2, 3], [(1, 2), (2, 3)])
        >>> b = Digraph.from_edges([3, 1, 2], [(2, 3), (1, 2)])
        >>> a.digest == b.digest, len(a.digest)
        (True, 64)
        >>> a.digest == Digraph.from_edges([1, 2, 3], [(1, 2), (3, 2)]).digest
        False
        >>> a.digest == Digraph.from_edges(["1", "2", "3"], [("1", "2"), ("2", "3")]).digest
        False
        """
        n, labels = self.n, self.labels
        order: Any = None
        ints: list[int] = [label for label in labels if type(label) is int]
        if len(ints) == n and (n == 0 or max(abs(min(ints)), abs(max(ints))) < 2**62):
            values = np.array(ints, dtype=np.int64)
            order = np.argsort(values, kind="stable")
            text = b"int64\n" + values[order].astype("<i8").tobytes()
        texts: list[str] = [label for label in labels if type(label) is str]
        if order is None and len(texts) == n:
            order = np.array(sorted(range(n), key=texts.__getitem__), dtype=np.int64)
            text = b"str\n" + json.dumps([texts[i] for i in order.tolist()]).encode("ascii")
        if order is None:
            keys = [_label_key(label) for label in labels]
            order = np.array(sorted(range(n), key=lambda i: keys[i][:2]), dtype=np.int64)
            text = b"mixed\n" + json.dumps([keys[i][2] for i in order.tolist()]).encode("ascii")
        rank = np.empty(n, dtype=np.int64)
        rank[order] = np.arange(n, dtype=np.int64)
        start, sources = self.in_csr
        receivers = np.repeat(np.arange(n, dtype=np.int64), np.diff(start))
        arcs = np.sort(rank[sources] * n + rank[receivers]).astype("<i8")
        h = hashlib.sha256()
        h.update(f"robustcheck-digraph-v1\n{'directed' if self.directed else 'undirected'}\n{n}\n".encode())
        h.update(text)
        h.update(b"\n")
        h.update(arcs.tobytes())
        return h.hexdigest()

    def summary(self) -> dict[str, object]:
        """The ``graph`` object of the JSON output: n, the edge count, the direction and :attr:`digest`."""
        return {"nodes": self.n, "edges": self.edge_count, "directed": self.directed, "sha256": self.digest}

    def __repr__(self) -> str:
        kind = "directed" if self.directed else "undirected"
        return f"<Digraph n={self.n} edges={self.edge_count} {kind}>"


def _label_key(label: Any) -> tuple[str, Any, str]:
    """(kind, sort value, canonical text) of a label, for :attr:`Digraph.digest`."""
    if isinstance(label, bool):
        return ("b", int(label), f"b:{int(label)}")
    if isinstance(label, int):
        return ("i", label, f"i:{label:x}")  # hexadecimal: no limit on the number of digits
    if isinstance(label, str):
        return ("s", label, "s:" + json.dumps(label))
    if isinstance(label, float):
        text = "f:" + label.hex()
        return ("f", text, text)
    if isinstance(label, tuple):
        text = "t:(" + ",".join(_label_key(x)[2] for x in label) + ")"
        return ("t", text, text)
    text = f"o:{type(label).__qualname__}:{label!r}"
    return ("o", text, text)


def as_digraph(G: Any) -> Digraph:
    """``G`` as a :class:`Digraph`: a Digraph itself, or any networkx graph.

    An undirected networkx graph means both directions of every edge; the
    arcs of a multigraph collapse; self-loops are dropped (counted in
    ``self_loops_dropped``). Node labels are kept.

    Raises
    ------
    InvalidParameter
        For a graph with no nodes (docs/definitions.md, *Graphs*: n >= 1), with
        the message a graph file with no nodes gets.
    TypeError
        For anything else.

    Examples
    --------
    >>> import networkx as nx
    >>> as_digraph(nx.path_graph(3))
    <Digraph n=3 edges=2 undirected>
    """
    # A networkx graph means networkx is loaded: look it up rather than import it for the test.
    networkx = sys.modules.get("networkx")
    if networkx is not None and isinstance(G, networkx.Graph):
        G = Digraph.from_networkx(G)
    if isinstance(G, Digraph):
        if G.n == 0:
            raise InvalidParameter(EMPTY_GRAPH)
        return G
    raise TypeError(f"expected a robustcheck Digraph or a networkx graph, got {type(G).__name__}")
