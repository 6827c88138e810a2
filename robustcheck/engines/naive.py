"""The naive baseline: try every candidate witness, straight from the definitions.

For the pair properties this is the 3^n enumeration of assignments of nodes
to (S1, S2, rest), the LeBlanc–Koutsoukos style search the exhaustive engine
improves on; for the leader properties it is every nonempty set of
followers; for any other property (a registered type with no engine of its
own) it is what the type's :meth:`~robustcheck.properties.Property.candidates`
yields. Each candidate is tested by the property's own
:meth:`~robustcheck.properties.Property.is_counterexample`, which calls the
trusted definitions directly, so this engine is also the reference the tests
compare every other engine against. Limited to n <= :data:`MAX_NODES`.
"""

from __future__ import annotations

from ..errors import EngineUnavailable
from ..graph import Digraph
from ..properties import Property
from . import define_engine
from .base import Deadline, Search

__all__ = ["MAX_NODES", "decide"]

MAX_NODES = 14

ENGINE = define_engine("naive", f"reference baseline: enumerate all 3^n pairs (n <= {MAX_NODES})")


@ENGINE.decides_any
def decide(D: Digraph, prop: Property, deadline: Deadline) -> Search:
    """The first candidate that is a counterexample, or exhaustion."""
    if D.n > MAX_NODES:
        raise EngineUnavailable(f"the naive engine is limited to n <= {MAX_NODES}; this graph has {D.n} nodes")
    what = "pairs" if prop.counterexample_keys == ("S1", "S2") else "sets"
    examined = 0
    for witness in prop.candidates(D):
        examined += 1
        if examined % 4096 == 0 and deadline.expired():
            return Search("limit", stats={what: examined})
        if prop.is_counterexample(D, witness):
            return Search("violation", witness, stats={what: examined})
    return Search("none", stats={what: examined})
