"""The properties robustcheck decides, with their parameters validated.

A :class:`Property` is the question asked of a digraph: its name and its
parameters, with sets stored as node indices. :func:`make_property` builds one
from user-facing values (labels) and raises :class:`InvalidParameter` with a
clear message when a parameter is missing, superfluous or out of range.
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable
from dataclasses import dataclass
from typing import Any

from .errors import InvalidParameter
from .graph import Digraph

__all__ = ["PROPERTIES", "Property", "make_property"]

#: Property name -> (required parameters, one-line meaning).
PROPERTIES: dict[str, tuple[tuple[str, ...], str]] = {
    "r-reachable": (("r", "S"), "some node of S has at least r in-neighbours outside S"),
    "r-robust": (("r",), "of any two nonempty disjoint sets, one is r-reachable"),
    "rs-robust": (("r", "s"), "(r,s)-robustness of LeBlanc et al. 2013"),
    "strong": (("r", "leaders"), "every nonempty set of non-leaders is r-reachable"),
    "tlf": (("F", "leaders"), "trusted leader-follower robustness with parameter F"),
}

_ALL_PARAMETERS = ("r", "s", "F", "S", "leaders")


@dataclass(frozen=True)
class Property:
    """A property with validated parameters; sets hold node indices."""

    name: str
    r: int | None = None
    s: int | None = None
    F: int | None = None
    S: frozenset[int] | None = None
    leaders: frozenset[int] | None = None

    def params(self, D: Digraph) -> dict[str, Any]:
        """The parameters as JSON-ready values, sets given by label in node order."""
        out: dict[str, Any] = {}
        for key in PROPERTIES[self.name][0]:
            value = getattr(self, key)
            out["set" if key == "S" else key] = D.label_list(value) if isinstance(value, frozenset) else value
        return out

    def describe(self) -> str:
        """A short human name, e.g. ``(2,3)-robust`` or ``strongly 7-robust``."""
        return {
            "r-reachable": f"{self.r}-reachable",
            "r-robust": f"{self.r}-robust",
            "rs-robust": f"({self.r},{self.s})-robust",
            "strong": f"strongly {self.r}-robust w.r.t. the leaders",
            "tlf": f"TLF robust with F = {self.F}",
        }[self.name]


def _check_int(name: str, value: Any, low: int, high: int, n: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise InvalidParameter(f"{name} must be an integer, got {value!r}")
    if not low <= value <= high:
        raise InvalidParameter(f"{name} = {value} is out of range: it must be between {low} and {high} (n = {n})")
    return value


def _check_nodes(D: Digraph, what: str, labels: Iterable[Hashable]) -> frozenset[int]:
    indices = []
    for label in labels:
        if label not in D.index:
            raise InvalidParameter(f"{what} names {label!r}, which is not a node of the graph")
        indices.append(D.index[label])
    return frozenset(indices)


def make_property(
    D: Digraph,
    name: str,
    *,
    r: int | None = None,
    s: int | None = None,
    F: int | None = None,
    S: Iterable[Hashable] | None = None,
    leaders: Iterable[Hashable] | None = None,
) -> Property:
    """Validate the parameters of property ``name`` on ``D``.

    ``S`` and ``leaders`` are given by label. Ranges: ``0 <= r <= n``,
    ``1 <= s <= n``, ``0 <= F <= n``; ``S`` must be nonempty; ``leaders`` may be
    empty (DEFINITIONS.md: strong robustness then fails with C = V).

    Raises
    ------
    InvalidParameter
        On an unknown property, a missing or superfluous parameter, a value
        out of range, or a label that is not a node.
    """
    if name not in PROPERTIES:
        raise InvalidParameter(f"unknown property {name!r}; choose one of {', '.join(PROPERTIES)}")
    required = PROPERTIES[name][0]
    given = {"r": r, "s": s, "F": F, "S": S, "leaders": leaders}
    flag = {"r": "-r", "s": "-s", "F": "-F", "S": "--set", "leaders": "--leaders"}
    for key in _ALL_PARAMETERS:
        if key in required and given[key] is None:
            raise InvalidParameter(f"property {name} needs {flag[key]} ({key})")
        if key not in required and given[key] is not None:
            raise InvalidParameter(f"property {name} does not take {flag[key]}; it takes {', '.join(flag[k] for k in required)}")
    n = D.n
    values: dict[str, Any] = {}
    if r is not None:
        values["r"] = _check_int("r", r, 0, n, n)
    if s is not None:
        values["s"] = _check_int("s", s, 1, n, n)
    if F is not None:
        values["F"] = _check_int("F", F, 0, n, n)
    if S is not None:
        nodes = _check_nodes(D, "--set", S)
        if not nodes:
            raise InvalidParameter("--set must name at least one node")
        values["S"] = nodes
    if leaders is not None:
        values["leaders"] = _check_nodes(D, "--leaders", leaders)
    return Property(name=name, **values)
