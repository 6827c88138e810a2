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

import sys
import types
from typing import TYPE_CHECKING, Any

from ._version import __version__
from .errors import EngineUnavailable, GraphInputError, InternalError, InvalidParameter, RobustcheckError

#: The public names, each imported from its submodule on first use (PEP 562): name -> submodule.
#: ``import robustcheck`` (and every ``import robustcheck.<module>``, which runs this file first)
#: then loads only what is used: ``robustcheck --version`` needs no numpy, and a ``verify`` does not
#: load the repair search, leader design or the simulator.
_LAZY = {
    **dict.fromkeys(("decide", "is_r_reachable", "is_r_robust", "is_rs_robust", "is_strongly_robust", "is_tlf_robust",
                     "measure", "optimize", "r_robustness", "rs_robustness", "strong_robustness", "tlf_robustness",
                     "verify"), "api"),
    "Digraph": "graph", "as_digraph": "graph",
    "load_graph": "io", "read_graph": "io",
    "Repair": "repair", "repair": "repair",
    **dict.fromkeys(("Bound", "Measurement", "Result", "Verdict"), "result"),
    "LeaderDesign": "leaders", "minimum_leaders": "leaders",
    "simulate_wmsr": "simulate",
}


class _Package(types.ModuleType):
    """The type of this package's module: ``robustcheck.repair`` is the function :func:`repair`.

    Importing the subpackage of the same name makes the import system bind the subpackage here
    (``setattr(robustcheck, "repair", <module>)``); that one binding is ignored, so the name keeps
    meaning the function whichever is imported first. The subpackage stays reachable as
    ``sys.modules["robustcheck.repair"]`` and through ``from robustcheck.repair import ...``.
    """

    def __setattr__(self, name: str, value: Any) -> None:
        if name == "repair" and isinstance(value, types.ModuleType):
            return
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package


def __getattr__(name: str) -> Any:
    import importlib

    if name in _LAZY:
        value = getattr(importlib.import_module(f"{__name__}.{_LAZY[name]}"), name)
        globals()[name] = value  # the next look-up is an ordinary attribute
        return value
    if not name.startswith("_"):
        import importlib.util

        # A submodule (``rc.definitions``, ``rc.io``), as when this file imported them all eagerly.
        if importlib.util.find_spec(f"{__name__}.{name}") is not None:
            return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))


if TYPE_CHECKING:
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
    from .graph import Digraph, as_digraph
    from .io import load_graph, read_graph
    from .leaders import LeaderDesign, minimum_leaders
    from .repair import Repair, repair
    from .result import Bound, Measurement, Result, Verdict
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
