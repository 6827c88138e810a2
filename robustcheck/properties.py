"""The questions robustcheck answers: one frozen type per property.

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

A type owns everything that depends on which property it is: validating its
parameters (:meth:`Property.build`, from node labels), saying what it means
(:meth:`~Property.describe`), deciding whether a witness refutes or proves it
(:meth:`~Property.is_counterexample`, :meth:`~Property.is_proof`, both by
calling :mod:`robustcheck.definitions` and nothing else), the keys its
certificates use, and the witness space a brute-force search walks
(:meth:`~Property.candidates`). Everything else dispatches on the type, so no
other module compares property names.

:data:`PROPERTIES` maps each name to its type; :data:`QUANTITIES` lists the
measured quantities r(D), s*(r), strong_r and tlf_F, each the largest level
of one property. The conventions are those of ``docs/definitions.md``.
"""

from __future__ import annotations

import itertools
from abc import ABC, abstractmethod
from collections.abc import Hashable, Iterable, Iterator, Mapping
from dataclasses import dataclass, fields, replace
from typing import Any, ClassVar

from . import definitions as defs
from .errors import InternalError, InvalidParameter, brief
from .graph import Digraph
from .setwriting import set_text

__all__ = [
    "Property", "PairProperty", "LeaderProperty",
    "RReachable", "RRobust", "RSRobust", "StrongRobust", "TLFRobust",
    "PROPERTIES", "make_property", "property_type", "from_params", "all_pairs",
    "Quantity", "QUANTITIES", "quantity",
]

#: An index-based witness: ``{"S1": set, "S2": set}``, ``{"C": set}``,
#: ``{"S": set}``, ``{"order": tuple}`` or ``{"node": int}``.
Witness = Mapping[str, Any]

#: The parameters a property may take. Messages name them so, as the Python API spells them (``r``,
#: ``leaders``); the command line, which spells them ``-r``, ``--leaders``, checks its own flags first
#: (robustcheck.cli.verify), so a library error never names a command-line flag.
PARAMETERS = ("r", "s", "F", "S", "leaders")


def _check_int(name: str, value: Any, low: int, high: int, n: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise InvalidParameter(f"{name} must be an integer, got {brief(value)}")
    if not low <= value <= high:
        raise InvalidParameter(f"{name} = {brief(value)} is out of range: it must be between {low} and {high} "
                               f"(n = {n})")
    return value


def _set_text(D: Digraph, nodes: Iterable[int]) -> str:
    return set_text(D.label_list(nodes))


@dataclass(frozen=True, kw_only=True)
class Property(ABC):
    """A property of a digraph with validated parameters (sets as node indices).

    Build one from labels with :meth:`build` (or :func:`make_property`);
    engines build them from indices directly.
    """

    #: The name used on the command line and in JSON.
    name: ClassVar[str]
    #: One line saying what the property means.
    meaning: ClassVar[str]
    #: Parameter names, in the order JSON lists them.
    parameters: ClassVar[tuple[str, ...]]
    #: Keys of a counterexample (the certificate of ``fails``).
    counterexample_keys: ClassVar[tuple[str, ...]]

    # -- construction --------------------------------------------------------
    @classmethod
    def build(cls, D: Digraph, *, witness_level: bool = False, **given: Any) -> Property:
        """Validate user-facing parameters (sets by label) and return the property.

        With ``witness_level`` the integer parameters may exceed n (up to
        2n+3): a measured value's witness is stated one level above the
        value, where the definitions still apply.

        Raises
        ------
        InvalidParameter
            A missing or superfluous parameter, a value out of range, or a
            label that is not a node.
        """
        # A parameter that does not apply is named first: F on r-robust is a wrong parameter, not a missing r.
        extra = [key for key in PARAMETERS if key not in cls.parameters and given.get(key) is not None]
        missing = [key for key in PARAMETERS if key in cls.parameters and given.get(key) is None]
        if extra:
            raise InvalidParameter(f"property {cls.name} does not take {' or '.join(extra)}; "
                                   f"it takes {', '.join(cls.parameters)}")
        if missing:
            raise InvalidParameter(f"property {cls.name} needs {missing[0]}")
        unknown = set(given) - set(PARAMETERS)
        if unknown:
            raise InvalidParameter(f"property {cls.name} has no parameter {', '.join(sorted(unknown))}")
        n = D.n
        top = 2 * n + 3 if witness_level else n
        values: dict[str, Any] = {}
        if "r" in cls.parameters:
            values["r"] = _check_int("r", given["r"], 0, top, n)
        if "s" in cls.parameters:
            values["s"] = _check_int("s", given["s"], 1, top, n)
        if "F" in cls.parameters:
            values["F"] = _check_int("F", given["F"], 0, top, n)
        if "S" in cls.parameters:
            values["S"] = D.resolve(given["S"], "S")
            if not values["S"]:
                raise InvalidParameter("S must name at least one node")
        if "leaders" in cls.parameters:
            values["leaders"] = D.resolve(given["leaders"], "leaders")
        return cls(**values)

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, (set, list, tuple)):
                object.__setattr__(self, f.name, frozenset(value))

    # -- what it says ----------------------------------------------------------
    def params(self, D: Digraph) -> dict[str, Any]:
        """The parameters as JSON-ready values, sets by label in node order."""
        out: dict[str, Any] = {}
        for key in self.parameters:
            value = getattr(self, key)
            out["set" if key == "S" else key] = D.label_list(value) if isinstance(value, frozenset) else value
        return out

    @abstractmethod
    def describe(self, D: Digraph | None = None) -> str:
        """A short human name, e.g. ``(2,3)-robust``; with ``D``, sets are named by label."""

    def level(self, value: int) -> Property:
        """The same property with its measured parameter (see :class:`Quantity`) set to ``value``."""
        for q in QUANTITIES.values():
            if q.property is type(self):
                return replace(self, **{q.key: value})
        raise TypeError(f"{self.name} has no measured level")

    # -- certificates ------------------------------------------------------------
    @abstractmethod
    def is_counterexample(self, D: Digraph, witness: Witness) -> bool:
        """Whether ``witness`` refutes the property on ``D`` (checked by the definitions)."""

    def is_proof(self, D: Digraph, witness: Witness) -> bool:
        """Whether ``witness`` is a proof object that the property holds (an order, a node)."""
        return False

    @abstractmethod
    def candidates(self, D: Digraph) -> Iterator[Witness]:
        """Every possible counterexample, for an exhaustive search straight from the definition."""

    def check(self, D: Digraph, status: str, witness: Witness | None) -> None:
        """Re-check an engine's answer; raise :class:`InternalError` when its witness is not a certificate.

        ``violation`` needs a counterexample; ``none`` may carry a proof
        object, which must then be one.
        """
        if status == "violation":
            if not self.is_counterexample(D, witness or {}):
                shown = {key: sorted(value) if isinstance(value, (set, frozenset)) else value
                         for key, value in (witness or {}).items()}
                raise InternalError(f"engine returned a counterexample that is not one for {self.describe()}: {shown}")
        elif status == "none" and witness and not self.is_proof(D, witness):
            raise InternalError(f"engine returned a proof certificate that does not check for {self.describe()}")

    def certificate(self, D: Digraph, status: str, witness: Witness | None) -> Any:
        """The JSON certificate, by label, of a decided answer (None when there is none)."""
        if not witness or status == "limit":
            return None
        out: dict[str, Any] = {}
        for key, value in witness.items():
            if key == "order":
                out[key] = [D.labels[i] for i in value]
            elif isinstance(value, (set, frozenset)):
                out[key] = D.label_list(value)
            else:
                out[key] = value
        return out


# -- one set ---------------------------------------------------------------------

@dataclass(frozen=True, kw_only=True)
class RReachable(Property):
    """S is r-reachable: some i in S has |V_i \\ S| >= r."""

    name: ClassVar[str] = "r-reachable"
    meaning: ClassVar[str] = "some node of S has at least r in-neighbours outside S"
    parameters: ClassVar[tuple[str, ...]] = ("r", "S")
    counterexample_keys: ClassVar[tuple[str, ...]] = ("S",)

    r: int
    S: frozenset[int]

    def describe(self, D: Digraph | None = None) -> str:
        return f"the set {'S' if D is None else _set_text(D, self.S)} is {self.r}-reachable"

    def is_counterexample(self, D: Digraph, witness: Witness) -> bool:
        # The set itself is the counterexample.
        return not defs.is_r_reachable(D, self.S, self.r)

    def is_proof(self, D: Digraph, witness: Witness) -> bool:
        node = witness.get("node")
        return node is not None and node in self.S and defs.outside_in_degree(D, node, self.S) >= self.r

    def check(self, D: Digraph, status: str, witness: Witness | None) -> None:
        if status == "none" and not (witness and self.is_proof(D, witness)):
            raise InternalError("engine returned a reaching node that does not reach")
        super().check(D, status, witness)

    def candidates(self, D: Digraph) -> Iterator[Witness]:
        yield {"S": self.S}

    def certificate(self, D: Digraph, status: str, witness: Witness | None) -> Any:
        # holds: the reaching node; fails: the set is already in the parameters.
        if status == "none" and witness and "node" in witness:
            return D.labels[witness["node"]]
        return None


# -- pairs of sets -------------------------------------------------------------------

def all_pairs(n: int) -> Iterator[Witness]:
    """Every ordered pair of nonempty disjoint subsets of range(n) (3^n assignments)."""
    for colours in itertools.product((0, 1, 2), repeat=n):
        S1 = frozenset(i for i, c in enumerate(colours) if c == 1)
        S2 = frozenset(i for i, c in enumerate(colours) if c == 2)
        if S1 and S2:
            yield {"S1": S1, "S2": S2}


@dataclass(frozen=True, kw_only=True)
class PairProperty(Property):
    """A property refuted by a pair (S1, S2) of nonempty disjoint sets."""

    counterexample_keys: ClassVar[tuple[str, ...]] = ("S1", "S2")

    def candidates(self, D: Digraph) -> Iterator[Witness]:
        return all_pairs(D.n)


@dataclass(frozen=True, kw_only=True)
class RRobust(PairProperty):
    """Of any two nonempty disjoint sets, one is r-reachable (LeBlanc et al. 2013)."""

    name: ClassVar[str] = "r-robust"
    meaning: ClassVar[str] = "of any two nonempty disjoint sets, one is r-reachable"
    parameters: ClassVar[tuple[str, ...]] = ("r",)

    r: int

    def describe(self, D: Digraph | None = None) -> str:
        return f"{self.r}-robust"

    def is_counterexample(self, D: Digraph, witness: Witness) -> bool:
        return defs.is_robust_counterexample(D, self.r, witness.get("S1", ()), witness.get("S2", ()))


@dataclass(frozen=True, kw_only=True)
class RSRobust(PairProperty):
    """(r,s)-robustness (LeBlanc et al. 2013)."""

    name: ClassVar[str] = "rs-robust"
    meaning: ClassVar[str] = "(r,s)-robustness of LeBlanc et al. 2013"
    parameters: ClassVar[tuple[str, ...]] = ("r", "s")

    r: int
    s: int

    def describe(self, D: Digraph | None = None) -> str:
        return f"({self.r},{self.s})-robust"

    def is_counterexample(self, D: Digraph, witness: Witness) -> bool:
        return defs.is_rs_counterexample(D, self.r, self.s, witness.get("S1", ()), witness.get("S2", ()))


# -- leader sets ------------------------------------------------------------------------

@dataclass(frozen=True, kw_only=True)
class LeaderProperty(Property):
    """A property w.r.t. a leader set, refuted by a nonempty set C of non-leaders.

    Both leader properties are a search for a set C ⊆ V \\ L that is not
    :attr:`threshold`-reachable and avoids the :meth:`barred` followers
    (docs/definitions.md, *Leaders*): for strong r-robustness the threshold
    is r and nothing is barred; for TLF robustness it is 2F+1 and the
    followers with F+1 leader in-neighbours are barred, since one of them in
    C already satisfies the first alternative of the definition. Every
    engine uses this one statement of the reduction.
    """

    counterexample_keys: ClassVar[tuple[str, ...]] = ("C",)

    leaders: frozenset[int]

    @property
    @abstractmethod
    def threshold(self) -> int:
        """A member of C with this many in-neighbours outside C makes C reachable."""

    @property
    def fed_at(self) -> int | None:
        """A follower with this many leader in-neighbours is barred from every counterexample (None: never)."""
        return None

    def barred(self, D: Digraph) -> frozenset[int]:
        """Followers that no counterexample may contain."""
        if self.fed_at is None:
            return frozenset()
        return frozenset(i for i in range(D.n)
                         if i not in self.leaders and len(D.in_neighbors[i] & self.leaders) >= self.fed_at)

    def followers(self, D: Digraph) -> list[int]:
        """V \\ L in node order."""
        return [i for i in range(D.n) if i not in self.leaders]

    def candidates(self, D: Digraph) -> Iterator[Witness]:
        followers = self.followers(D)
        for size in range(1, len(followers) + 1):
            for C in itertools.combinations(followers, size):
                yield {"C": frozenset(C)}

    def _leader_text(self, D: Digraph | None) -> str:
        return "the leaders" if D is None else f"leaders {_set_text(D, self.leaders)}"


@dataclass(frozen=True, kw_only=True)
class StrongRobust(LeaderProperty):
    """Every nonempty C ⊆ V \\ L is r-reachable (Usevitch & Panagou 2018, Definition 4)."""

    name: ClassVar[str] = "strong"
    meaning: ClassVar[str] = "every nonempty set of non-leaders is r-reachable"
    parameters: ClassVar[tuple[str, ...]] = ("r", "leaders")

    r: int

    @property
    def threshold(self) -> int:
        return self.r

    def describe(self, D: Digraph | None = None) -> str:
        return f"strongly {self.r}-robust w.r.t. {self._leader_text(D)}"

    def is_counterexample(self, D: Digraph, witness: Witness) -> bool:
        return defs.is_strong_counterexample(D, self.r, self.leaders, witness.get("C", ()))

    def is_proof(self, D: Digraph, witness: Witness) -> bool:
        return "order" in witness and defs.is_strong_order(D, self.r, self.leaders, witness["order"])


@dataclass(frozen=True, kw_only=True)
class TLFRobust(LeaderProperty):
    """Trusted leader-follower robustness with parameter F (Usevitch & Panagou 2018, Definition 5)."""

    name: ClassVar[str] = "tlf"
    meaning: ClassVar[str] = "trusted leader-follower robustness with parameter F"
    parameters: ClassVar[tuple[str, ...]] = ("F", "leaders")

    F: int

    @property
    def threshold(self) -> int:
        return 2 * self.F + 1

    @property
    def fed_at(self) -> int | None:
        return self.F + 1

    def describe(self, D: Digraph | None = None) -> str:
        return f"TLF robust with F = {self.F} w.r.t. {self._leader_text(D)}"

    def is_counterexample(self, D: Digraph, witness: Witness) -> bool:
        return defs.is_tlf_counterexample(D, self.F, self.leaders, witness.get("C", ()))

    def is_proof(self, D: Digraph, witness: Witness) -> bool:
        return "order" in witness and defs.is_tlf_order(D, self.F, self.leaders, witness["order"])


#: Property name -> type, in the order the command line lists them.
PROPERTIES: dict[str, type[Property]] = {
    cls.name: cls for cls in (RReachable, RRobust, RSRobust, StrongRobust, TLFRobust)
}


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


# -- measured quantities ---------------------------------------------------------------------

@dataclass(frozen=True)
class Quantity:
    """A measured quantity: the largest level at which a property holds.

    ``key`` is the parameter being maximised, ``fixed`` the parameters held
    fixed (``r`` for s*(r), ``leaders`` for the leader quantities). Every
    quantity is monotone (docs/definitions.md, *Facts*): the property at a
    level implies it at every lower level, so the value is well defined and
    a counterexample at ``value + 1`` shows it is not higher.
    """

    name: str
    property: type[Property]
    key: str
    fixed: tuple[str, ...]
    meaning: str
    #: The level that holds on every digraph (-1 for tlf_F: "not even F = 0").
    minimum: int = 0

    def maximum(self, n: int) -> int:
        """The largest value the quantity can take on n nodes."""
        if self.name == "r":
            return 1 if n == 1 else (n + 1) // 2
        return n

    def at(self, level: int, **fixed: Any) -> Property:
        """The property at ``level`` (no range check: a witness level may exceed n)."""
        missing = [key for key in self.fixed if key not in fixed]
        if missing or set(fixed) - set(self.fixed):
            raise TypeError(f"quantity {self.name} takes {', '.join(self.fixed) or 'no parameters'}")
        return self.property(**{self.key: level, **fixed})


#: Quantity name -> :class:`Quantity`.
QUANTITIES: dict[str, Quantity] = {q.name: q for q in (
    Quantity("r", RRobust, "r", (), "r(D): the largest r for which D is r-robust"),
    Quantity("s", RSRobust, "s", ("r",), "s*(r): the largest s for which D is (r, s)-robust"),
    Quantity("strong_r", StrongRobust, "r", ("leaders",),
             "the largest r for which D is strongly r-robust w.r.t. the leaders"),
    Quantity("tlf_F", TLFRobust, "F", ("leaders",), "the largest F for which D is TLF robust w.r.t. the leaders",
             minimum=-1),
)}


def quantity(name: str) -> Quantity:
    """The quantity called ``name`` (InvalidParameter listing the names if unknown)."""
    try:
        return QUANTITIES[name]
    except (KeyError, TypeError):
        raise InvalidParameter(f"unknown quantity {name!r}; choose one of {', '.join(QUANTITIES)}") from None


def from_params(D: Digraph, name: str, params: Mapping[str, Any], *, witness_level: bool = False) -> Property:
    """Rebuild a property from the JSON ``property`` and ``params`` of a result (labels, ``set`` for S).

    Raises InvalidParameter for an unknown property or bad parameters (see
    :meth:`Property.build`).
    """
    if not isinstance(params, Mapping):
        raise InvalidParameter(f"the parameters of {name!r} must be an object, got {params!r}")
    given = {("S" if key == "set" else key): value for key, value in params.items()}
    return property_type(name).build(D, witness_level=witness_level, **given)
