"""Leader-set design: a smallest leader set making strong r-robustness or TLF robustness hold.

The question is a hitting-set problem. By docs/definitions.md (*Leaders*),
D is strongly r-robust w.r.t. L iff L meets every nonempty set C that is not
r-reachable: whether C is r-reachable does not depend on L, and C is a
counterexample exactly when it also avoids L. For TLF robustness with
parameter F, a set C that is not (2F+1)-reachable stops being a
counterexample iff L meets C or some i in C gets F+1 leader in-neighbours.

:func:`minimum_leaders` solves it with an integer program
(:class:`~robustcheck.leaders.model.LeaderModel`) and lazily added
constraints (a cutting-plane loop):

* minimise the number of leaders subject to the fixed leaders, the allowed
  candidates, and one *cut* per counterexample C found so far (every valid
  leader set meets C, or for TLF feeds a member of C, by the two facts
  above);
* solve; run the peel engine on the solution
  (:class:`~robustcheck.leaders.oracle.Oracle`); if it fails, its
  counterexample (shrunk to a minimal one, and more disjoint ones besides)
  becomes new cuts; repeat.

When the solution passes, it is optimal: the program is a relaxation of
the true problem (it keeps only some of the constraints) and the solver
proved its optimum, so no smaller set exists. Only a solver status of
*optimal* (or a proof of infeasibility below the best known size) is used as
a lower bound; a time limit reports the best proved bounds, with
``unknown``. A greedy answer (:func:`~robustcheck.leaders.greedy.greedy_leaders`)
is computed first as an upper bound and is labelled as one.

Leader sets are monotone for both properties (a superset of a valid set is
valid), so the problem is infeasible exactly when the fixed leaders plus all
candidates fail; that counterexample is the proof.
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any, cast

from ..engines.base import Deadline
from ..engines.solvers import milp_backend
from ..errors import InternalError, InvalidParameter
from ..graph import as_digraph
from ..properties import LeaderProperty, make_property, property_names, property_type
from ..result import _short
from ..text import joined_lines, printable, printable_set
from .greedy import greedy_leaders
from .model import LeaderModel
from .oracle import Oracle
from .sat import SatLeaderSearch

__all__ = ["LeaderDesign", "minimum_leaders", "format_design", "DESIGNABLE"]

#: The properties a leader set is designed for: those defined w.r.t. leaders (the oracle peels by
#: their threshold and barred followers).
DESIGNABLE = property_names(lambda kind: issubclass(kind, LeaderProperty))


@dataclass(frozen=True, repr=False)
class LeaderDesign:
    """The answer of :func:`minimum_leaders` (labels throughout).

    Attributes
    ----------
    property, params
        ``strong`` with ``r`` or ``tlf`` with ``F``; ``fixed`` and
        ``candidates`` (None: every node) as label lists.
    status
        ``optimal`` (``leaders`` is a smallest valid set, proved),
        ``infeasible`` (no allowed set works; ``counterexample`` refutes the
        largest one) or ``unknown`` (a limit hit; ``lower``/``upper`` proved).
    leaders
        The best valid set found (None when none is known).
    lower, upper
        Proved bounds on the minimum size (upper None when infeasible).
    certificate
        ``{"order": [...]}``: the re-checked holds certificate of ``leaders``.
    greedy
        ``{"leaders": [...], "size": k}``: the greedy set, an upper bound only.
    cuts
        The counterexamples whose hitting constraints gave the lower bound.
    """

    property: str
    params: Mapping[str, Any]
    status: str
    leaders: list[Hashable] | None
    lower: int
    upper: int | None
    certificate: Mapping[str, Any] | None
    greedy: Mapping[str, Any] | None
    cuts: list[list[Hashable]]
    counterexample: list[Hashable] | None
    backend: str
    seconds: float
    stats: Mapping[str, Any] = field(default_factory=dict)
    graph: Mapping[str, Any] = field(default_factory=dict)
    command: str | None = None

    def __bool__(self) -> bool:
        raise TypeError("LeaderDesign has no truth value; look at its status")

    def __str__(self) -> str:
        """The words of ``robustcheck leaders`` (:func:`format_design`)."""
        return format_design(self).rstrip("\n")

    def __repr__(self) -> str:
        level = ", ".join(f"{k}={v}" for k, v in self.params.items() if k in ("r", "F"))
        leaders = "" if self.leaders is None else f", leaders {_short(self.leaders)}"
        size = self.lower if self.status == "optimal" else f"{self.lower}..{self.upper}"
        return f"<LeaderDesign {self.property}({level}): {self.status}, size {size}{leaders}; {self.seconds:.3g} s>"

    def _repr_html_(self) -> str:
        from ..result import _html_table

        rows: list[tuple[str, Any]] = [("status", self.status.upper()), ("parameters", dict(self.params))]
        if self.leaders is not None:
            rows.append(("leaders", self.leaders))
        rows.append(("minimum size", self.lower if self.status == "optimal" else f"{self.lower}..{self.upper}"))
        if self.counterexample is not None:
            rows.append(("counterexample", self.counterexample))
        return _html_table(f"robustcheck leader design: {self.property}", rows)

    def to_dict(self) -> dict[str, Any]:
        """The JSON object of ``robustcheck leaders --json`` (its declaration:
        :data:`robustcheck.resultfile.schema.DESIGN`)."""
        from ..resultfile.schema import DESIGN

        return DESIGN.write(self)


def format_design(design: LeaderDesign) -> str:
    """The text report of a leader design."""
    g = design.graph
    p = design.params
    kind = cast(type[LeaderProperty], property_type(design.property))
    what = kind(leaders=frozenset(), **{k: p[k] for k in kind.parameters if k != "leaders"}).condition
    lines = [
        f"graph: {printable(g.get('file', '<memory>'))} ({g['nodes']} nodes, {g['edges']} edges, "
        f"{'directed' if g['directed'] else 'undirected'})",
        f"goal: smallest leader set making the graph {what}"
        + (f", fixed {printable_set(p['fixed'])}" if p.get("fixed") else "")
        + (f", candidates {printable_set(p['candidates'])}" if p.get("candidates") is not None else ""),
    ]
    if design.status == "infeasible":
        lines.append("status: INFEASIBLE  (no allowed leader set works)")
        lines.append(f"proof: with every allowed node a leader, C = {printable_set(design.counterexample)} is still a "
                     "counterexample, and fewer leaders only make it worse")
        return joined_lines(lines)
    assert design.leaders is not None and design.certificate is not None  # only infeasible has none
    size = len(design.leaders)
    if design.status == "optimal":
        lines.append(f"status: OPTIMAL  minimum size {size}  ({design.backend}, {design.seconds:.3f} s)")
    else:
        lines.append(f"status: UNKNOWN  minimum size between {design.lower} and {design.upper}  "
                     f"(limit reached; {design.backend}, {design.seconds:.3f} s)")
    lines.append(f"leaders: {printable_set(design.leaders)}")
    lines.append("certificate: order [" + ", ".join(printable(x) for x in design.certificate['order']) + "]")
    lines.append(f"lower bound: {design.stats.get('lower bound proof')}")
    if design.greedy is not None:
        lines.append(f"greedy: {printable_set(design.greedy['leaders'])} (size {design.greedy['size']}; an upper bound only)")
    return joined_lines(lines)


class _CuttingPlanes:
    """The search of :func:`minimum_leaders` on index sets (module docstring)."""

    def __init__(self, oracle: Oracle, fixed: frozenset[int], allowed: frozenset[int], deadline: Deadline,
                 backend: str, order_rows: bool) -> None:
        self.oracle, self.fixed, self.allowed = oracle, fixed, allowed
        self.deadline, self.backend, self.order_rows = deadline, backend, order_rows

    def add_cuts(self, model: LeaderModel, leaders: frozenset[int], C: list[int]) -> None:
        """Cuts from disjoint minimal counterexamples for ``leaders``, the first one inside C."""
        for small in self.oracle.disjoint_cuts(leaders, C, self.deadline):
            model.add_cut(small)

    def run(self, best: frozenset[int]) -> tuple[frozenset[int], int, str, LeaderModel, int]:
        """Improve on the valid set ``best``: (best set, proved lower bound, proof, model, iterations)."""
        oracle, deadline = self.oracle, self.deadline
        model = LeaderModel(oracle.D, oracle.template, self.fixed, self.allowed, order_rows=self.order_rows)
        _, C0 = oracle.holds(self.fixed)
        if C0:
            self.add_cuts(model, self.fixed, C0)
        # Every lower bound comes from the solver (its proof of optimality,
        # infeasibility or its dual bound), even the counting bounds in the model.
        lower = 0
        proof = "none: a limit stopped the solver before it proved a lower bound"
        # Only sets smaller than the best one are worth finding; if there is
        # none, the solver's proof of infeasibility proves the best set optimal.
        model.bound_size(len(best) - 1)
        iterations = 0
        while lower < len(best) and not deadline.expired():
            iterations += 1
            answer = model.solve(self.backend, deadline)
            if answer.state == "infeasible":
                lower = len(best)
                proof = f"the solver proved that no valid leader set has fewer than {lower} nodes (infeasible)"
                break
            if answer.state != "optimal":
                # A time limit or other stop: only bounds the solver proved count.
                lower = max(lower, answer.lower_bound(len(best)))
                proof = "the solver's dual bound when the limit stopped it"
                break
            chosen = model.chosen()
            lower = max(lower, answer.lower_bound())
            _, C = oracle.holds(chosen)
            if not C:
                best = chosen
                proof = f"the solver proved {lower} optimal for the integer program"
                break
            self.add_cuts(model, chosen, C)
        return best, lower, proof, model, iterations


def minimum_leaders(
    G: Any,
    property: str,
    *,
    r: int | None = None,
    F: int | None = None,
    fixed: Iterable[Hashable] = (),
    candidates: Iterable[Hashable] | None = None,
    time_limit: float | None = None,
    backend: str = "auto",
    compact: bool = True,
) -> LeaderDesign:
    """A smallest leader set for strong r-robustness or TLF robustness, with proof.

    Parameters
    ----------
    G
        A Digraph or a networkx graph.
    property
        ``strong`` (give ``r``) or ``tlf`` (give ``F``).
    fixed
        Labels that must be leaders.
    candidates
        Labels allowed as (further) leaders; None allows every node.
    time_limit
        Seconds; when it runs out, the best proved bounds are reported.
    backend
        ``sat`` (strong only: the implicit hitting-set search of
        :mod:`robustcheck.leaders.sat`), ``highs`` or ``cbc`` (the integer
        program, with that MILP solver), or ``auto``: ``sat`` for strong, the
        integer program for tlf.
    compact
        (integer program only) Add the order rows (:meth:`LeaderModel._add_order_rows`), which make
        the program exact by itself; without them only lazily added cuts
        constrain it (kept for cross-checking, slow on symmetric graphs).

    Returns
    -------
    LeaderDesign

    Raises
    ------
    InvalidParameter
        On a property other than strong/tlf, or bad parameters or labels.

    Examples
    --------
    >>> import networkx as nx
    >>> design = minimum_leaders(nx.circulant_graph(6, [1, 2]), "strong", r=2)
    >>> design.status, len(design.leaders)
    ('optimal', 2)
    """
    D = as_digraph(G)
    if property not in DESIGNABLE:
        raise InvalidParameter(f"leader design supports properties {' and '.join(DESIGNABLE)}, not {property!r}")
    template = make_property(D, property, r=r, F=F, leaders=list(fixed))  # validates r/F and the labels
    template = cast(LeaderProperty, template)  # DESIGNABLE holds leader properties only
    fixed_set = template.leaders
    allowed = frozenset(range(D.n)) if candidates is None else D.resolve(candidates, "--candidates")
    oracle = Oracle(D, template)
    deadline = Deadline(time_limit)
    if backend not in ("auto", "sat", "highs", "cbc"):
        raise InvalidParameter(f"leader design backend must be auto, sat, highs or cbc, not {backend!r}")
    if backend == "sat" and template.fed_at is not None:
        raise InvalidParameter("the sat backend designs leaders for strong r-robustness only; use highs or cbc for tlf")
    # auto: the SAT hitting-set search for strong (reports/leaders.md), the integer program for tlf
    use_sat = backend == "sat" or (backend == "auto" and template.fed_at is None)
    backend = "sat" if use_sat else milp_backend(backend)
    level_key = template.parameters[0]
    params = {level_key: getattr(template, level_key), "fixed": D.label_list(fixed_set),
              "candidates": None if candidates is None else D.label_list(allowed)}

    def finish(status: str, leaders: frozenset[int] | None, lower: int, upper: int | None,
               certificate: Mapping[str, Any] | None, greedy: Mapping[str, Any] | None, cuts: list[list[int]],
               counterexample: list[int] | None, stats: dict[str, Any]) -> LeaderDesign:
        return LeaderDesign(property, params, status, None if leaders is None else D.label_list(leaders), lower,
                            upper, certificate, greedy, [D.label_list(C) for C in cuts],
                            None if counterexample is None else D.label_list(counterexample), backend,
                            deadline.elapsed(), stats, D.summary())

    everyone = fixed_set | allowed
    _, C_all = oracle.holds(everyone)
    if C_all:
        if not oracle.is_counterexample(everyone, C_all):
            raise InternalError("peel returned a counterexample that does not check")
        return finish("infeasible", None, 0, None, None, None, [], C_all,
                      {"note": "even the fixed leaders plus every candidate fail"})

    greedy = greedy_leaders(oracle, fixed_set, allowed, deadline)
    greedy_info = None
    if greedy is not None:
        greedy_info = {"leaders": D.label_list(greedy), "size": len(greedy), "note": "greedy: an upper bound only"}
    # Everyone works, so only the deadline stops the greedy; the full set is then the upper bound.
    start = greedy if greedy is not None else everyone
    if use_sat:
        sat = SatLeaderSearch(oracle, fixed_set, allowed, deadline)
        best, lower, proof, iterations = sat.run(start)
        cuts = sat.cuts
        method = "SAT implicit hitting sets (cuts and the peel's first rounds)"
    else:
        search = _CuttingPlanes(oracle, fixed_set, allowed, deadline, backend, compact)
        best, lower, proof, model, iterations = search.run(start)
        cuts = model.cuts
        method = "ILP (order formulation and cuts)" if compact else "ILP with lazily added cuts"
    order, C = oracle.holds(best)
    if C or not oracle.is_order(best, order):
        raise InternalError("the designed leader set has no valid order certificate")
    upper = len(best)
    if lower > upper:
        raise InternalError(f"leader design proved a lower bound {lower} above a valid set of size {upper}")
    stats = {"iterations": iterations, "cuts": len(cuts), "lower bound proof": proof, "method": method}
    return finish("optimal" if lower == upper else "unknown", best, lower, upper,
                  {"order": [D.labels[i] for i in order]}, greedy_info, cuts, None, stats)
