"""The pb engine's models: its options, the density rule for cubes, and the pair models of r- and (r, s)-robustness.

Shared by :mod:`robustcheck.engines.pb` (which solves them) and
:mod:`robustcheck.engines.cubes` (which splits their proofs into cubes); the
models are described in the docstring of :mod:`robustcheck.engines.pb`.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

from ..graph import Digraph
from ..theorems import Circulant, recognise_circulant
from . import symmetry
from .base import Deadline, Status
from .solvers import PB_OPTIONS, pb_solver, solve_pb

__all__ = ["Options", "DEFAULTS", "PairModel", "RSModel", "uses_cubes", "density", "CUBE_DENSITY", "CUBE_MIN_NODES",
           "PROBE_S", "FIRST_DIRECT_MAX_NODES"]

#: Cubes are used for the final proof of graphs at least this dense (arcs / (n(n-1)))...
CUBE_DENSITY = 0.4
#: ... with at least this many nodes, that are not circulants (module docstring).
CUBE_MIN_NODES = 30
#: Seconds of monolithic solving before a dense graph's level is split into cubes.
PROBE_S = 0.5  # the default of Options.probe_s
#: Above this many nodes the "first" symmetry break y_i <= sum_{j<i} x_j (n^2/2 terms in all: 5*10^9
#: at n = 10^5) is written through prefix variables p_i (p_i <= p_{i-1} + x_{i-1}, y_i <= p_i: 2n
#: constraints of at most 3 terms), so the model is linear in the size of the graph.
FIRST_DIRECT_MAX_NODES = 2000

Pair = tuple[frozenset[int], frozenset[int]]

#: Where a circulant's pb models carry the lex-leader constraints (robustcheck/engines/symmetry.py):
#: ``"rs"`` only the (r,s) models, ``"all"`` the r-robustness models too, ``"none"`` neither. Measured
#: (reports/rs_encoding.md, round 4): on two held-out draws of circulants (n = 18-24) the (r,s) questions
#: that pb left unknown at 10 s fell from 22 to 5 of 90 and from 14 to 2 of 86; r(D) of the five bench
#: circulants with n >= 41 was mixed (2.5-2.6 times faster on two, 1.3-5 times slower on two), so the
#: r models go without.
LEX_CHOICES = ("rs", "all", "none")


@dataclass(frozen=True)
class Options:
    """The WLOG constraints, node order and Exact options of a model (module docstring).

    ``lex``: on which circulant models the lex-leader constraints are written
    (:data:`LEX_CHOICES`): ``"rs"`` (the (r,s) models only: the default, by
    :data:`LEX_CHOICES`' measurements), ``"all"``, ``"none"``.
    ``cubes``: ``"auto"`` (the density rule), True (always split the final
    proof into cubes), False (never); ``probe_s``: seconds of monolithic
    solving before a question is split.
    """

    sym: str | None = "first"
    rotation: bool = True
    reflection: bool = True
    maximality: bool = False
    implied_size: bool = False
    lex: str = "rs"
    order: str = "deg-desc"
    cubes: bool | str = "auto"
    probe_s: float = PROBE_S
    solver_options: tuple[tuple[str, str], ...] = field(default=PB_OPTIONS)

    def __post_init__(self) -> None:
        if self.sym not in ("first", "size", None):
            raise ValueError(f"unknown symmetry break {self.sym!r}")
        if self.lex not in LEX_CHOICES:
            raise ValueError(f"unknown lex-leader choice {self.lex!r}")
        if self.order not in ("deg-desc", "deg-asc", "natural"):
            raise ValueError(f"unknown node order {self.order!r}")


DEFAULTS = Options()


# -- the model's node order -----------------------------------------------------------------

def _model_order(D: Digraph, opts: Options) -> tuple[list[int] | None, Circulant | None]:
    """(perm, circulant): model node k is D's node perm[k] (None: the identity).

    A recognised circulant is listed in its cyclic order (rotation and
    reflection are stated on positions); anything else follows ``opts.order``.
    """
    circ = recognise_circulant(D, relabel=True) if D.n >= 2 and opts.rotation else None
    if circ is not None:
        return (list(circ.order) if circ.order is not None else None), circ
    if opts.order == "natural":
        return None, None
    sign = -1 if opts.order == "deg-desc" else 1
    perm = sorted(range(D.n), key=lambda i: (sign * D.in_degrees[i], i))
    return (None if perm == list(range(D.n)) else perm), None


def _relabelled(D: Digraph, perm: list[int] | None) -> Digraph:
    if perm is None:
        return D
    position = {old: k for k, old in enumerate(perm)}
    return Digraph.from_in_neighbors([[position[j] for j in D.in_neighbors[old]] for old in perm], directed=D.directed)


def density(D: Digraph) -> float:
    """Arcs over n(n-1)."""
    return D.arc_count / (D.n * (D.n - 1)) if D.n >= 2 else 0.0


def uses_cubes(D: Digraph, opts: Options = DEFAULTS) -> bool:
    """Whether the final proof is split into cubes (the density rule of the module docstring)."""
    if opts.cubes != "auto":
        return bool(opts.cubes) and D.n >= 2
    if D.n < CUBE_MIN_NODES or density(D) < CUBE_DENSITY:
        return False
    return not (opts.rotation and recognise_circulant(D, relabel=True) is not None)


# -- models ---------------------------------------------------------------------------------

Terms = list[tuple[int, str]]


class _Model:
    """Sets, disjointness, nonemptiness and the WLOG constraints, on an Exact solver."""

    #: The values of ``Options.lex`` under which this model carries the lex-leader constraints.
    lex_choices: tuple[str, ...] = ("all",)

    def __init__(self, D: Digraph, opts: Options) -> None:
        self.original = D
        self.opts = opts
        self.perm, self.circulant = _model_order(D, opts)
        self.D = G = _relabelled(D, self.perm)
        n = G.n
        self.solver = pb_solver(opts.solver_options)
        self.X = [f"x{i}" for i in range(n)]
        self.Y = [f"y{i}" for i in range(n)]
        for name in self.X + self.Y:
            self.solver.addVariable(name)
        self.constraints = 0
        self.wlog: list[str] = []
        self.calls = 0
        for i in range(n):
            self.at_most([(1, self.X[i]), (1, self.Y[i])], 1)
        self.at_least([(1, v) for v in self.X], 1)
        self.at_least([(1, v) for v in self.Y], 1)
        if opts.sym == "first" and n <= FIRST_DIRECT_MAX_NODES:
            for i in range(1, n):  # y_i <= sum_{j<i} x_j (and y_0 = 0)
                self.at_least([(1, self.X[j]) for j in range(i)] + [(-1, self.Y[i])], 0)
            self.at_most([(1, self.Y[0])], 0)
            self.wlog.append("first")
        elif opts.sym == "first":
            # The same restriction, linear in n: p_i <= x_0 + ... + x_{i-1} by induction
            # (p_1 <= x_0, p_i <= p_{i-1} + x_{i-1}), and y_i <= p_i; any pair meeting
            # y_i <= sum_{j<i} x_j meets it with p_i = min(1, sum_{j<i} x_j).
            P = [""] + [f"p{i}" for i in range(1, n)]
            for name in P[1:]:
                self.solver.addVariable(name)
            for i in range(1, n):
                self.at_most([(1, P[i]), (-1, self.X[i - 1])] + ([(-1, P[i - 1])] if i > 1 else []), 0)
                self.at_least([(1, P[i]), (-1, self.Y[i])], 0)
            self.at_most([(1, self.Y[0])], 0)
            self.wlog.append("first")
        elif opts.sym == "size":
            self.at_least([(1, v) for v in self.Y] + [(-1, v) for v in self.X], 0)
            self.wlog.append("size")
        if self.circulant is not None:
            self.at_least([(1, self.X[0])], 1)
            self.wlog.append("rotation")
            if self.circulant.kind == "undirected" and opts.reflection and n >= 3:
                self.at_least([(2, self.X[1]), (1, self.Y[1]), (-2, self.X[n - 1]), (-1, self.Y[n - 1])], 0)
                self.wlog.append("reflection")
            # Not with the |S1| <= |S2| break: the largest word of an orbit may have the larger S1.
            if opts.lex in self.lex_choices and opts.sym != "size" and n <= symmetry.LEX_MAX_NODES:
                self._lex_leader(self.circulant.kind == "undirected" and opts.reflection)
                self.wlog.append("lex-leader")

    def _lex_leader(self, reflections: bool) -> None:
        """One pair per orbit of the circulant's rotations (and reflections) and the swap of S1 and S2
        (robustcheck/engines/symmetry.py), each clause as "at least one literal true"."""
        names: dict[symmetry.Key, str] = {}
        for p in range(self.D.n):
            names["in", 1, p], names["in", 2, p] = self.X[p], self.Y[p]
        for clause in symmetry.lex_leader(self.D.n, reflections):
            terms: Terms = []
            negated = 0
            for key, positive in clause:
                if key not in names:
                    names[key] = f"e{key[1]}_{key[2]}"
                    self.solver.addVariable(names[key])
                terms.append((1 if positive else -1, names[key]))
                negated += not positive
            self.at_least(terms, 1 - negated)

    def at_least(self, terms: Terms, bound: int) -> None:
        self.solver.addConstraint(terms, True, bound, False, 0)
        self.constraints += 1

    def at_most(self, terms: Terms, bound: int) -> None:
        self.solver.addConstraint(terms, False, 0, True, bound)
        self.constraints += 1

    def to_original(self, k: int) -> int:
        return k if self.perm is None else self.perm[k]

    def pair(self) -> Pair:
        """The last solution's pair, in the original graph's indices."""
        values = self.solver.getLastSolutionFor(self.X + self.Y)
        n = self.D.n
        return (frozenset(self.to_original(i) for i in range(n) if values[i]),
                frozenset(self.to_original(i) for i in range(n) if values[n + i]))

    def solve(self, deadline: Deadline, assumptions: Iterable[tuple[str, int]] = ()) -> tuple[Status, Pair | None]:
        self.calls += 1
        answer = solve_pb(self.solver, deadline, assumptions)
        if answer is None:
            return "limit", None
        if not answer:
            return "none", None
        return "violation", self.pair()

    def conflicts(self) -> int:
        try:
            return int(dict(self.solver.getStats()).get("conflicts", 0))
        except Exception:  # pragma: no cover - statistics are informative only
            return 0

    def stats(self) -> dict[str, Any]:
        return {"solver": "exact", "solver_calls": self.calls, "constraints": self.constraints,
                "wlog": list(self.wlog), "conflicts": self.conflicts(), "relabelled": self.perm is not None}


class PairModel(_Model):
    """Counterexamples to (t+1)-robustness: pairs in which neither set is (t+1)-reachable."""

    def __init__(self, D: Digraph, t: int, opts: Options = DEFAULTS) -> None:
        super().__init__(D, opts)
        self.t = t
        G = self.D
        for i in range(G.n):
            d = len(G.in_neighbors[i])
            if d <= t:
                continue
            for V in (self.X, self.Y):
                self.at_least([(1, V[j]) for j in G.in_neighbors[i]] + [(-(d - t), V[i])], 0)
        if opts.maximality:
            for k in range(G.n):
                d = len(G.in_neighbors[k])
                for V in (self.X, self.Y):
                    # x_k = y_k = 0  ->  at most d - t - 1 in-neighbours of k inside the set
                    self.at_most([(1, V[j]) for j in G.in_neighbors[k]]
                                 + [(-(t + 1), self.X[k]), (-(t + 1), self.Y[k])], d - t - 1)
            self.wlog.append("maximality")


class RSModel(_Model):
    """Counterexamples to (r,s)-robustness for one r >= 1; :meth:`bound` (m) asks for |X1| + |X2| <= m."""

    lex_choices: tuple[str, ...] = ("all", "rs")

    def __init__(self, D: Digraph, r: int, opts: Options = DEFAULTS) -> None:
        super().__init__(D, opts)
        G = self.D
        n = G.n
        self.r = r
        self.U = [f"u{i}" for i in range(n)]
        self.V = [f"v{i}" for i in range(n)]
        self.counted: list[str] = []
        self.bounded: int | None = None
        for B, C in ((self.X, self.U), (self.Y, self.V)):
            counted = []
            for i in range(n):
                c = len(G.in_neighbors[i]) - r + 1
                if c <= 0:  # never r outside in-neighbours: never in X, no variable
                    continue
                self.solver.addVariable(C[i])
                counted.append(C[i])
                # B_i and not C_i  ->  at least d_i - r + 1 in-neighbours inside
                self.at_least([(1, B[j]) for j in G.in_neighbors[i]] + [(-c, B[i]), (c, C[i])], 0)
                self.at_least([(1, B[i]), (-1, C[i])], 0)  # C_i <= B_i
            # some member is not counted: the set is not fully r-reachable
            self.at_least([(1, b) for b in B] + [(-1, c) for c in counted], 1)
            self.counted += counted
        if opts.maximality:
            for k in range(n):
                d = len(G.in_neighbors[k])
                for B in (self.X, self.Y):
                    # x_k = y_k = 0  ->  at most d - r in-neighbours of k inside the set
                    self.at_most([(1, B[j]) for j in G.in_neighbors[k]] + [(-r, self.X[k]), (-r, self.Y[k])], d - r)
            self.wlog.append("maximality")
        if opts.implied_size:
            self._implied_size()

    def _implied_size(self) -> None:
        """The implied cardinality bounds (docs/definitions.md, *Implied sizes*), which every
        counterexample meets: a member i outside X (x_i - u_i = 1) has at least d_i - r + 1
        in-neighbours inside its set, so Σ x >= (d_i - r + 2)(x_i - u_i); and a member i outside X
        in S1 and j outside X in S2 need (d_i - r + 2) + (d_j - r + 2) <= n, as |S1| + |S2| <= n."""
        G, r, n = self.D, self.r, self.D.n
        need = {i: len(G.in_neighbors[i]) - r + 2 for i in range(n) if len(G.in_neighbors[i]) - r + 1 > 0}
        for B, C in ((self.X, self.U), (self.Y, self.V)):
            for i, size in need.items():
                self.at_least([(1, b) for b in B] + [(-size, B[i]), (size, C[i])], 0)
        for i, size_i in need.items():
            for j, size_j in need.items():
                if i != j and size_i + size_j > n:
                    self.at_most([(1, self.X[i]), (-1, self.U[i]), (1, self.Y[j]), (-1, self.V[j])], 1)
        self.wlog.append("implied-size")

    def bound(self, m: int) -> None:
        """Require |X1| + |X2| <= m from now on (valid for a downward search)."""
        if m < 0:
            self.at_least([], 1)  # no pair has a negative count
        elif m < len(self.counted) and (self.bounded is None or m < self.bounded):
            self.at_most([(1, c) for c in self.counted], m)
        self.bounded = m if self.bounded is None else min(m, self.bounded)


# -- deciders -------------------------------------------------------------------------------
