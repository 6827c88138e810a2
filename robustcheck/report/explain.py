"""The certificate of a saved result, explained node by node, as plain data.

Nothing here draws, formats or knows a property: :func:`explain` rebuilds the
property of a result (the JSON object of ``verify --json``) on its digraph and
asks the property's type for its explanation
(:meth:`robustcheck.properties.Property.explain`, in
:mod:`robustcheck.explanation`), the same one the command line prints. Every
count is recomputed from the graph and the certificate is re-checked with
:mod:`robustcheck.definitions`, so a report never explains a certificate that
is not one (for instance after the graph file changed).
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Mapping
from typing import Any

from ..explanation import Explanation, NodeRow, SetExplanation
from ..graph import Digraph
from ..properties import Property, from_params

__all__ = ["NodeRow", "SetExplanation", "Explanation", "explain", "describe", "property_of", "resolve_labels"]


def resolve_labels(D: Digraph, labels: Iterable[Any], what: str) -> list[Hashable]:
    """The digraph's labels for labels read back from JSON (see :meth:`Digraph.resolve`), in their order."""
    return [D.labels[i] for i in D.resolve_each(labels, what, by_text=True)]


def property_of(D: Digraph, result: Mapping[str, Any]) -> Property:
    """The property of a saved result, its sets matched to D's labels leniently."""
    return from_params(D, result["property"], result.get("params") or {}, witness_level=True, by_text=True)


def explain(result: Mapping[str, Any], D: Digraph) -> Explanation:
    """Explain the certificate of ``result`` (a ``verify --json`` object) on ``D``.

    Raises
    ------
    InvalidParameter
        When the parameters or the certificate name nodes that are not in
        ``D``, or the certificate does not check against the definitions (the
        graph is not the one the result was computed on).
    """
    prop = property_of(D, result)
    verdict = result["verdict"]
    witness = prop.witness_from(D, verdict, result.get("certificate"))
    return prop.explain(D, verdict, witness, result.get("engine", ""))


def describe(D: Digraph, name: str, params: Mapping[str, Any]) -> str:
    """The property of a saved result in the report's words, e.g. ``(2,3)-robust``."""
    return property_of(D, {"property": name, "params": params}).describe().replace("w.r.t.", "with respect to")
