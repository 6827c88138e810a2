"""The questions robustcheck answers: one frozen type per property, and the registry of them.

Each property is a small frozen dataclass whose fields are its parameters,
with every set held as node indices:

=====================  ==========================  ===========================================
type                   name (CLI, JSON)            parameters
=====================  ==========================  ===========================================
:class:`RReachable`    ``r-reachable``             ``r``, the set ``S``
:class:`RRobust`       ``r-robust``                ``r``
:class:`RSRobust`      ``rs-robust``               ``r``, ``s``
:class:`StrongRobust`  ``strong``                  ``r``, ``leaders``
:class:`TLFRobust`     ``tlf``                     ``F``, ``leaders``
=====================  ==========================  ===========================================

A type is the single owner of everything that depends on which property it
is (:class:`~.base.Property`):

* its parameters, named from the one spec :data:`PARAMS`, from which
  :meth:`~Property.build`, the command line's flags and the result file's
  checks derive;
* what it means (:meth:`~Property.describe`, :meth:`~Property.statement`);
* whether a witness refutes or proves it (:meth:`~Property.is_counterexample`,
  :meth:`~Property.is_proof`, both by calling :mod:`robustcheck.definitions`
  and nothing else), and the shape of its certificate per verdict
  (:meth:`~Property.certificate_keys`, :meth:`~Property.witness_from`);
* the explanation of its certificates, node by node
  (:meth:`~Property.explain`, read by the command line and the report alike);
* the witness space a brute-force search walks (:meth:`~Property.candidates`);
* how ``--certify``, ``repair`` and ``replay`` treat it
  (:attr:`~Property.certified_by`, :attr:`~Property.repaired_by`,
  :attr:`~Property.replayed_by`).

Everything else asks the type, so no other module compares property names.
A new property is one module here, registered with :func:`register` (and a
measured :class:`Quantity` with :func:`register_quantity`); CONTRIBUTING.md
walks through one. The conventions are those of ``docs/definitions.md``.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Iterable, Mapping
from typing import Any

from ..errors import InvalidParameter
from ..graph import Digraph
from .base import PARAMETERS, PARAMS, PROPERTIES, QUANTITIES, Param, Property, Quantity, Witness
from .leaders import LeaderProperty, OrderWords, StrongRobust, TLFRobust
from .pairs import PairProperty, RRobust, RSRobust, all_pairs
from .reachable import RReachable

__all__ = [
    "Property", "PairProperty", "LeaderProperty", "OrderWords", "Param", "PARAMS", "PARAMETERS", "Witness",
    "RReachable", "RRobust", "RSRobust", "StrongRobust", "TLFRobust",
    "PROPERTIES", "register", "property_names", "leader_properties", "make_property", "property_type", "from_params", "all_pairs",
    "Quantity", "QUANTITIES", "register_quantity", "quantity",
]


def register(cls: type[Property]) -> type[Property]:
    """Add a property type to :data:`PROPERTIES` under its ``name`` (usable as a class decorator).

    Raises
    ------
    ValueError
        For a name already taken, or a parameter that :data:`PARAMS` does not know.
    """
    if cls.name in PROPERTIES:
        raise ValueError(f"property {cls.name!r} is registered twice")
    unknown = [p for p in cls.parameters if p not in PARAMS]
    if unknown:
        raise ValueError(f"property {cls.name!r} takes unknown parameters {unknown}; PARAMS lists the known ones")
    PROPERTIES[cls.name] = cls
    return cls


def register_quantity(q: Quantity) -> Quantity:
    """Add a measured quantity to :data:`QUANTITIES` (ValueError for a name already taken)."""
    if q.name in QUANTITIES:
        raise ValueError(f"quantity {q.name!r} is registered twice")
    QUANTITIES[q.name] = q
    return q


for _cls in (RReachable, RRobust, RSRobust, StrongRobust, TLFRobust):
    register(_cls)

for _q in (
    Quantity("r", RRobust, "r", (), "r(D): the largest r for which D is r-robust",
             top=lambda n: 1 if n == 1 else (n + 1) // 2),
    Quantity("s", RSRobust, "s", ("r",), "s*(r): the largest s for which D is (r, s)-robust"),
    Quantity("strong_r", StrongRobust, "r", ("leaders",),
             "the largest r for which D is strongly r-robust w.r.t. the leaders"),
    Quantity("tlf_F", TLFRobust, "F", ("leaders",), "the largest F for which D is TLF robust w.r.t. the leaders",
             minimum=-1),
):
    register_quantity(_q)


def property_names(test: Callable[[type[Property]], bool] | None = None) -> list[str]:
    """The registered names, in order, of the types that pass ``test`` (all with None): e.g. the repairable
    ones, ``property_names(lambda kind: kind.repaired_by is not None)``."""
    return [name for name, kind in PROPERTIES.items() if test is None or test(kind)]


def leader_properties() -> list[str]:
    """The properties defined with respect to a leader set (a leader set can be designed for them)."""
    return property_names(lambda kind: issubclass(kind, LeaderProperty))


def property_type(name: str) -> type[Property]:
    """The type of the property called ``name`` (InvalidParameter listing the names if unknown)."""
    try:
        return PROPERTIES[name]
    except (KeyError, TypeError):
        raise InvalidParameter(f"unknown property {name!r}; choose one of {', '.join(PROPERTIES)}") from None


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
    """Validate the parameters of property ``name`` on ``D``; sets are given by label.

    Ranges: ``0 <= r <= n``, ``1 <= s <= n``, ``0 <= F <= n``; ``S`` must be
    nonempty; ``leaders`` may be empty (strong robustness then fails with
    C = V, docs/definitions.md).

    Examples
    --------
    >>> D = Digraph.from_edges("abc", [("a", "b"), ("b", "c")])
    >>> make_property(D, "strong", r=1, leaders=["a"])
    StrongRobust(leaders=frozenset({0}), r=1)
    >>> make_property(D, "r-robust", r=9)
    Traceback (most recent call last):
    ...
    robustcheck.errors.InvalidParameter: r = 9 is out of range: it must be between 0 and 3 (n = 3)
    """
    return property_type(name).build(D, r=r, s=s, F=F, S=S, leaders=leaders)


def quantity(name: str) -> Quantity:
    """The quantity called ``name`` (InvalidParameter listing the names if unknown)."""
    try:
        return QUANTITIES[name]
    except (KeyError, TypeError):
        raise InvalidParameter(f"unknown quantity {name!r}; choose one of {', '.join(QUANTITIES)}") from None


def from_params(D: Digraph, name: str, params: Mapping[str, Any], *, witness_level: bool = False,
                by_text: bool = False) -> Property:
    """Rebuild a property from the JSON ``property`` and ``params`` of a result (labels, ``set`` for S).

    With ``by_text`` the sets' labels are matched to D's leniently (:meth:`Digraph.resolve`: the text
    ``"1"`` finds the node 1), as a result read back from a file needs.

    Raises InvalidParameter for an unknown property or bad parameters (see
    :meth:`Property.build`).
    """
    if not isinstance(params, Mapping):
        raise InvalidParameter(f"the parameters of {name!r} must be an object, got {params!r}")
    by_key = {p.key: p for p in PARAMS.values()}
    given: dict[str, Any] = {}
    for key, value in params.items():
        p = by_key.get(key)
        if by_text and p is not None and p.kind == "set" and value is not None:
            value = [D.labels[i] for i in D.resolve_each(value, p.what, by_text=True)]
        given[p.name if p is not None else key] = value
    return property_type(name).build(D, witness_level=witness_level, **given)
