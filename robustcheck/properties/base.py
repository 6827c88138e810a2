"""The property type: what every property owns, and the parameters and quantities they share.

A property is a frozen dataclass whose fields are its parameters, each set
held as node indices. Its type is the single owner of everything that depends
on which property it is (see the package docstring); the rest of robustcheck
asks the type and never compares property names.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass, fields, replace
from typing import Any, ClassVar, Literal

from ..errors import InternalError, InvalidParameter, brief
from ..explanation import Explanation
from ..graph import Digraph
from ..setwriting import set_text

__all__ = ["Witness", "Param", "PARAMS", "PARAMETERS", "Property", "Quantity", "QUANTITIES", "PROPERTIES",
           "set_text_of"]

#: An index-based witness: ``{"S1": set, "S2": set}``, ``{"C": set}``,
#: ``{"S": set}``, ``{"order": tuple}`` or ``{"node": int}``.
Witness = Mapping[str, Any]


@dataclass(frozen=True)
class Param:
    """One parameter a property may take: the spec from which the library, the CLI and the schema derive.

    ``kind`` is ``int`` (checked against ``low`` .. n, or .. 2n+3 at a
    witness level) or ``set`` (node labels, resolved to indices).
    ``key`` is how JSON names it, ``flag`` the command line's option, ``dest``
    its argparse attribute; messages of the library name the parameter as the
    API spells it (``name``), so a library error never names a flag.
    """

    name: str
    kind: Literal["int", "set"]
    key: str
    flag: str
    dest: str
    help: str = ""
    low: int = 0
    #: A set that must name at least one node.
    nonempty: bool = False
    #: How a message names the set when it is read back from a file.
    what: str = ""


#: Every parameter, in the order messages and JSON list them.
PARAMS: dict[str, Param] = {p.name: p for p in (
    Param("r", "int", "r", "-r", "r", "r ({users})"),
    Param("s", "int", "s", "-s", "s", "s ({users})", low=1),
    Param("F", "int", "F", "-F", "F", "F ({users})"),
    Param("S", "set", "set", "--set", "set", "the set S for {users}, as labels a,b,c", nonempty=True,
          what="the set S"),
    Param("leaders", "set", "leaders", "--leaders", "leaders", "", what="the leader set"),
)}

#: The parameter names (the API's spelling).
PARAMETERS = tuple(PARAMS)

#: Property name -> type, in the order the command line lists them (filled by :func:`register`).
PROPERTIES: dict[str, type[Property]] = {}

#: Quantity name -> :class:`Quantity` (filled by :func:`robustcheck.properties.register_quantity`).
QUANTITIES: dict[str, Quantity] = {}


def _check_int(name: str, value: Any, low: int, high: int, n: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise InvalidParameter(f"{name} must be an integer, got {brief(value)}")
    if not low <= value <= high:
        raise InvalidParameter(f"{name} = {brief(value)} is out of range: it must be between {low} and {high} "
                               f"(n = {n})")
    return value


def set_text_of(D: Digraph, nodes: Iterable[int]) -> str:
    """``{a, b}``: the labels of ``nodes`` in node order."""
    return set_text(D.label_list(nodes))


@dataclass(frozen=True, kw_only=True)
class Property(ABC):
    """A property of a digraph with validated parameters (sets as node indices).

    Build one from labels with :meth:`build` (or
    :func:`~robustcheck.properties.make_property`); engines build them from
    indices directly. A subclass sets the class attributes below and
    implements :meth:`describe`, :meth:`is_counterexample`,
    :meth:`candidates` and :meth:`explain_counterexample`.
    """

    #: The name used on the command line and in JSON.
    name: ClassVar[str]
    #: One line saying what the property means.
    meaning: ClassVar[str]
    #: Parameter names (keys of :data:`PARAMS`), in the order JSON lists them.
    parameters: ClassVar[tuple[str, ...]]
    #: Keys of a counterexample (the certificate of ``fails``), each a set of nodes.
    counterexample_keys: ClassVar[tuple[str, ...]]
    #: The certificate of ``holds``: ``None`` (none: the engine's proof is the certificate), a tuple of keys
    #: of an object (an order: ``("order",)``), or ``"node"``: one node label.
    proof_keys: ClassVar[tuple[str, ...] | str | None] = None
    #: Whether a ``holds`` must carry its proof object (:meth:`is_proof`): then only an engine that finds one
    #: may decide the property, never a bare search that found no counterexample.
    holds_needs_proof: ClassVar[bool] = False
    #: The kind of independent certificate ``--certify`` writes for a ``holds`` (``drat``, ``order``), or None.
    certified_by: ClassVar[str | None] = None
    #: How ``repair`` changes the graph until the property holds (``pairs``, ``leaders``), or None:
    #: the strategy of :mod:`robustcheck.repair` that applies.
    repaired_by: ClassVar[str | None] = None
    #: How ``replay`` turns a counterexample into a W-MSR attack (``pairs``, ``leaders``), or None.
    replayed_by: ClassVar[str | None] = None
    #: Why a counterexample of this property is not replayed, when :attr:`replayed_by` is None.
    not_replayable: ClassVar[str] = ""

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
        for name in cls.parameters:
            p = PARAMS[name]
            if p.kind == "int":
                values[name] = _check_int(name, given[name], p.low, top, n)
            else:
                values[name] = D.resolve(given[name], name)
                if p.nonempty and not values[name]:
                    raise InvalidParameter(f"{name} must name at least one node")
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
        for name in self.parameters:
            value = getattr(self, name)
            out[PARAMS[name].key] = D.label_list(value) if isinstance(value, frozenset) else value
        return out

    @abstractmethod
    def describe(self, D: Digraph | None = None) -> str:
        """A short human name, e.g. ``(2,3)-robust``; with ``D``, sets are named by label."""

    def statement(self, D: Digraph, holds: bool) -> str:
        """What a verdict claims, in words: ``the graph is (not) 2-robust``."""
        return f"the graph is {'' if holds else 'not '}{self.describe(D)}"

    def question(self, D: Digraph) -> str:
        """The report's title question: ``is the graph 2-robust?``."""
        return f"is the graph {self.describe().replace('w.r.t.', 'with respect to')}?"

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

    @classmethod
    def certificate_keys(cls, verdict: str) -> tuple[str, ...] | str | None:
        """The shape of the JSON certificate of ``verdict``: the keys of its object (each a list of labels),
        ``"node"`` for one label, or None when it must be null."""
        if verdict == "fails":
            return cls.counterexample_keys
        return cls.proof_keys if verdict == "holds" else None

    def witness_from(self, D: Digraph, verdict: str, certificate: Any, prefix: str = "") -> Witness | None:
        """The index-based witness of a JSON certificate (labels matched leniently, :meth:`Digraph.resolve`).

        ``prefix`` starts the name of each set in a message (``the certificate's ``).

        Raises
        ------
        InvalidParameter
            A label that is not a node, or a certificate of the wrong shape.
        """
        keys = self.certificate_keys(verdict)
        if certificate is None or keys is None:
            return None
        if keys == "node":
            return {"node": next(iter(D.resolve([certificate], "the witness", by_text=True)))}
        if not isinstance(certificate, Mapping) or any(key not in certificate for key in keys):
            raise InvalidParameter(f"the certificate must be an object with {', '.join(keys)}, got {brief(certificate)}")
        witness: dict[str, Any] = {}
        for key in keys:
            if key == "order":
                witness[key] = D.resolve_each(certificate[key], "the order certificate", by_text=True)
            else:
                witness[key] = D.resolve(certificate[key], prefix + key, by_text=True)
        return witness

    # -- explanation -----------------------------------------------------------------
    def explain(self, D: Digraph, verdict: str, witness: Witness | None, engine: str = "") -> Explanation:
        """The certificate of a verdict explained node by node (:mod:`robustcheck.explanation`).

        Every count is recomputed from ``D`` and the witness is re-checked by
        the definitions first.

        Raises
        ------
        InvalidParameter
            When the witness is not a certificate in ``D`` (the result was
            edited, or is of another graph), or a ``fails`` carries none.
        """
        roles = self.roles(D)
        described = self.describe().replace("w.r.t.", "with respect to")
        if verdict == "unknown":
            return Explanation("unknown", f"A limit stopped the engine before it decided whether the graph is "
                                          f"{described}; nothing is claimed either way.", roles=roles,
                               text=("a limit stopped the engine before it decided; nothing is claimed",))
        if verdict == "fails":
            return self.explain_counterexample(D, witness, roles)
        if witness:
            return self.explain_proof(D, witness, roles)
        exhausted = engine in ("exhaustive", "naive")
        how = ("an exhaustive search of every candidate found no counterexample" if exhausted
               else f"the {engine} engine proved that no counterexample exists")
        text = ("proof: " + ("exhaustive search found no counterexample" if exhausted
                             else f"engine {engine} proved no counterexample exists"),)
        return Explanation("proof", f"The graph is {described}: {how}.", roles=roles, text=text)

    def roles(self, D: Digraph) -> dict[str, tuple[Any, ...]]:
        """The named sets of the parameters a figure marks (the leaders)."""
        return {}

    @abstractmethod
    def explain_counterexample(self, D: Digraph, witness: Witness | None, roles: dict[str, Any]) -> Explanation:
        """The explanation of a ``fails`` (``witness`` as :meth:`witness_from` gives it)."""

    def explain_proof(self, D: Digraph, witness: Witness, roles: dict[str, Any]) -> Explanation:
        """The explanation of a ``holds`` that carries a proof object."""
        raise InvalidParameter(f"a {self.name} 'holds' carries no certificate, got {brief(dict(witness))}")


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
    #: The largest value on n nodes (default: n).
    top: Callable[[int], int] | None = None

    def maximum(self, n: int) -> int:
        """The largest value the quantity can take on n nodes."""
        return n if self.top is None else self.top(n)

    def at(self, level: int, **fixed: Any) -> Property:
        """The property at ``level`` (no range check: a witness level may exceed n)."""
        missing = [key for key in self.fixed if key not in fixed]
        if missing or set(fixed) - set(self.fixed):
            raise TypeError(f"quantity {self.name} takes {', '.join(self.fixed) or 'no parameters'}")
        return self.property(**{self.key: level, **fixed})
