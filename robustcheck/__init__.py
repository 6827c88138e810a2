"""robustcheck: a formal verifier of the graph conditions behind resilient consensus.

Every function takes a networkx graph (an undirected graph means both
directions of every edge) or a :class:`Digraph`, and names nodes by label::

    >>> import networkx as nx
    >>> import robustcheck as rc
    >>> G = nx.circulant_graph(8, [1, 2])
    >>> rc.is_r_robust(G, 2).holds
    True
    >>> rc.r_robustness(G).value
    2

The public namespace:

* decisions, each a :class:`Result` carrying its certificate:
  :func:`verify`, :func:`is_r_reachable`, :func:`is_r_robust`,
  :func:`is_rs_robust`, :func:`is_strongly_robust`, :func:`is_tlf_robust`;
* quantities, each a :class:`Bound` with the counterexample one level up:
  :func:`optimize`, :func:`r_robustness`, :func:`rs_robustness`,
  :func:`strong_robustness`, :func:`tlf_robustness`, and :func:`measure`
  (all of them at once, a :class:`Measurement`);
* :func:`minimum_leaders` (leader design), :func:`repair` (the fewest arcs
  that make a graph robust, a :class:`Repair`) and :func:`simulate_wmsr`
  (the W-MSR simulator);
* graphs and files: :class:`Digraph`, :func:`load_graph`, :func:`read_graph`.

The submodules: :mod:`robustcheck.definitions` (the trusted predicates),
:mod:`robustcheck.properties` (one type per property),
:mod:`robustcheck.engines` (search engines), :mod:`robustcheck.io` (file
formats), :mod:`robustcheck.families` (graph families),
:mod:`robustcheck.theorems` (circulant windows of Theorems 3 and 4).
"""

from typing import TYPE_CHECKING, Any

from ._version import __version__
from .api import (
    decide,
    is_r_reachable,
    is_r_robust,
    is_rs_robust,
    is_strongly_robust,
    is_tlf_robust,
    measure,
    optimize,
    r_robustness,
    rs_robustness,
    strong_robustness,
    tlf_robustness,
    verify,
)
from .errors import EngineUnavailable, GraphInputError, InternalError, InvalidParameter, RobustcheckError
from .graph import Digraph, as_digraph
from .io import load_graph, read_graph

# Eager: importing the subpackage robustcheck.repair binds the name "repair" in this
# package to the module, so the function must be bound after it, here.
from .repair import Repair, repair
from .result import Bound, Measurement, Result, Verdict

#: Public names whose subpackage is imported on first use (PEP 562), so that
#: ``import robustcheck`` and a ``verify`` do not load leader design and
#: the simulator: name -> submodule.
_LAZY = {
    "LeaderDesign": "leaders", "minimum_leaders": "leaders",
    "simulate_wmsr": "simulate",
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(f"{__name__}.{_LAZY[name]}"), name)
        globals()[name] = value  # the next look-up is an ordinary attribute
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))


if TYPE_CHECKING:
    from .leaders import LeaderDesign, minimum_leaders
    from .simulate import simulate_wmsr

__all__ = [
    "__version__",
    "verify", "decide", "measure", "optimize",
    "is_r_reachable", "is_r_robust", "is_rs_robust", "is_strongly_robust", "is_tlf_robust",
    "r_robustness", "rs_robustness", "strong_robustness", "tlf_robustness",
    "minimum_leaders", "LeaderDesign", "repair", "Repair", "simulate_wmsr",
    "Digraph", "as_digraph", "load_graph", "read_graph",
    "Result", "Verdict", "Bound", "Measurement",
    "RobustcheckError", "GraphInputError", "InvalidParameter", "EngineUnavailable", "InternalError",
]
