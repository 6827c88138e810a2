"""The single result type of a verification, and the measurement type.

A :class:`Result` is a frozen record of one decided question: what was asked,
the verdict, the certificate (by node label), the engine, the time and the
engine's statistics. It refuses to be used as a boolean, so nobody writes
``if result:`` and mistakes an object for a verdict (which may be
``unknown``); ``result.holds`` and ``result.fails`` say whether it was proved
either way. Every result type renders as a small table in a Jupyter notebook.
"""

from __future__ import annotations

import builtins
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from .records import BOUND, MEASUREMENT, RESULT
from .setwriting import set_text, value_text
from .text import format_bound, format_measurement, format_result
from .verdict import EXIT_CODES, Verdict, certification_text

__all__ = ["Verdict", "Result", "Bound", "Measurement", "EXIT_CODES", "set_text", "value_text", "certification_text"]


def _no_bool(self: object) -> bool:
    raise TypeError(
        f"{type(self).__name__} has no truth value (a verdict may be unknown); use result.holds or "
        "result.fails, or compare result.verdict, e.g. result.verdict is Verdict.HOLDS"
    )


def _html_table(caption: str, rows: list[tuple[str, Any]]) -> str:
    import html  # only for notebooks' tables: about 9 ms of every start-up otherwise

    body = "".join(f"<tr><th style='text-align:left'>{html.escape(k)}</th><td style='text-align:left'>"
                   f"{html.escape(value_text(v))}</td></tr>" for k, v in rows)
    return f"<table><caption style='text-align:left'><b>{html.escape(caption)}</b></caption>{body}</table>"


def _short(value: Any, limit: int = 60) -> str:
    """``value_text`` cut to ``limit`` characters, for a one-line repr."""
    text = value_text(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


@dataclass(frozen=True, repr=False)
class Result:
    """The outcome of deciding one property on one graph.

    Attributes
    ----------
    property, params
        The question, parameters JSON-ready (sets as label lists).
    verdict
        :class:`Verdict`.
    certificate
        JSON-ready, by label: ``{"S1": [...], "S2": [...]}`` for r-robust and
        rs-robust failures, ``{"C": [...]}`` for strong and tlf failures,
        ``{"order": [...]}`` for order-certified ``holds``, the witness node
        (or None) for r-reachable, otherwise None.
    engine
        The engine that decided it (never ``auto``).
    seconds
        Wall time of the engine's search.
    graph
        ``{"nodes": n, "edges": m, "directed": bool}`` plus, when the graph
        came from a file, ``file``, ``format`` and ``undirected``.
    stats
        Engine statistics (JSON-ready).
    command
        The command line that reproduces the result, when it came from one.
    certification
        When certification was asked for (``certify`` in the API, ``verify
        --certify DIR``): the record of :func:`robustcheck.certify.core.certify`
        (``certified`` true or false with the reason, the CNF and proof hashes
        and sizes, the checkers and their verdicts); None otherwise.
    """

    property: str
    params: Mapping[str, Any]
    verdict: Verdict
    certificate: Any
    engine: str
    seconds: float
    graph: Mapping[str, Any]
    stats: Mapping[str, Any] = field(default_factory=dict)
    command: str | None = None
    certification: Mapping[str, Any] | None = None

    __bool__ = _no_bool

    @builtins.property  # the field "property" shadows the builtin inside this class
    def holds(self) -> bool:
        """True when the property was proved."""
        return self.verdict is Verdict.HOLDS

    @builtins.property
    def fails(self) -> bool:
        """True when a re-checked counterexample refutes the property."""
        return self.verdict is Verdict.FAILS

    def with_graph(self, D: Any) -> Result:
        """This result, remembering the digraph it was decided on, so :func:`str` shows the certificate node by node.

        The graph is not a field: it is not compared, saved or pickled.
        """
        object.__setattr__(self, "_digraph", D)
        return self

    def __getstate__(self) -> dict[str, Any]:
        return {k: v for k, v in self.__dict__.items() if k != "_digraph"}

    def __str__(self) -> str:
        """The words of ``robustcheck verify`` (:func:`robustcheck.text.format_result`)."""
        return format_result(self, self.__dict__.get("_digraph")).rstrip("\n")

    def __repr__(self) -> str:
        params = ", ".join(f"{k}={_short(v, 30)}" for k, v in self.params.items())
        cert = f", certificate {_short(self.certificate)}" if self.certificate is not None else ""
        return f"<Result {self.property}({params}): {self.verdict.value}{cert}; {self.engine}, {self.seconds:.3g} s>"

    def _repr_html_(self) -> str:
        params = ", ".join(f"{k} = {value_text(v)}" for k, v in self.params.items())
        rows: list[tuple[str, Any]] = [("verdict", self.verdict.value.upper()), ("parameters", params)]
        if self.certificate is not None:
            rows.append(("certificate", self.certificate))
        rows += [("engine", self.engine), ("seconds", f"{self.seconds:.3g}")]
        if self.certification is not None:
            rows.append(("certification", certification_text(self.certification)))
        return _html_table(f"robustcheck: {self.property}", rows)

    def to_dict(self) -> dict[str, Any]:
        """The JSON object of ``verify --json`` (its declaration: :data:`robustcheck.records.RESULT`)."""
        return RESULT.write(self)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Result:
        """Inverse of :meth:`to_dict` (for ``replay`` and ``report``)."""
        return cls(**RESULT.read(data))


@dataclass(frozen=True, repr=False)
class Bound:
    """A measured quantity: proved ``lower <= value <= upper``.

    ``witness`` is the re-checked counterexample showing the value cannot be
    higher (the certificate at level ``upper + 1``, with ``witness_params``),
    or None when ``upper`` is the largest value the quantity can take.
    ``proofs``, when given, says how each end was obtained: ``{"lower": ...,
    "upper": ...}`` in words (an engine's answer, or an implication with the
    section of docs/definitions.md that proves it). ``certification``, after
    ``measure --certify``, is the record of the certified lower bound (that of
    :attr:`Result.certification`, plus ``params``: the level certified).
    """

    name: str
    lower: int
    upper: int
    witness: Any = None
    witness_params: Mapping[str, Any] | None = None
    engine: str = ""
    seconds: float = 0.0
    note: str | None = None
    proofs: Mapping[str, str] | None = None
    certification: Mapping[str, Any] | None = None

    __bool__ = _no_bool

    @property
    def exact(self) -> bool:
        return self.lower == self.upper

    @property
    def value(self) -> int | None:
        return self.lower if self.exact else None

    def __str__(self) -> str:
        """The lines of this value in ``robustcheck measure`` (:func:`robustcheck.text.format_bound`)."""
        return format_bound(self).rstrip("\n")

    def __repr__(self) -> str:
        shown = str(self.lower) if self.exact else f"{self.lower}..{self.upper}"
        witness = f", not higher: {_short(self.witness)}" if self.witness is not None else ""
        return f"<Bound {self.name} = {shown}{witness}; {self.engine or '-'}, {self.seconds:.3g} s>"

    def _repr_html_(self) -> str:
        shown = str(self.value) if self.exact else f"between {self.lower} and {self.upper}"
        rows: list[tuple[str, Any]] = [("value", shown)]
        if self.witness is not None:
            rows.append((f"not higher: counterexample at {value_text(self.witness_params or {})}", self.witness))
        rows.append(("engine", self.engine))
        if self.note:
            rows.append(("note", self.note))
        return _html_table(f"robustcheck: {self.name}", rows)

    def to_dict(self) -> dict[str, Any]:
        """One value's object in ``measure --json`` (its declaration: :data:`robustcheck.records.BOUND`)."""
        return BOUND.write(self)


@dataclass(frozen=True, repr=False)
class Measurement:
    """The values ``robustcheck measure`` reports, each a :class:`Bound`.

    ``seconds`` is the wall time of the whole measurement and ``time_limit``
    the limit it ran under (None: none), when known. ``interrupted``: Ctrl-C
    stopped it, and the values are the bounds proved by then.
    """

    graph: Mapping[str, Any]
    values: Mapping[str, Bound]
    leaders: list[Any] | None = None
    command: str | None = None
    seconds: float | None = None
    time_limit: float | None = None
    interrupted: bool = False

    __bool__ = _no_bool

    def __str__(self) -> str:
        """The words of ``robustcheck measure`` (:func:`robustcheck.text.format_measurement`)."""
        return format_measurement(self).rstrip("\n")

    def __repr__(self) -> str:
        shown = ", ".join(f"{name}={b.lower if b.exact else f'{b.lower}..{b.upper}'}" for name, b in self.values.items())
        return f"<Measurement of {self.graph.get('nodes')} nodes: {shown}>"

    def _repr_html_(self) -> str:
        rows: list[tuple[str, Any]] = []
        for name, b in self.values.items():
            shown = str(b.value) if b.exact else f"between {b.lower} and {b.upper}"
            if b.witness is not None:
                shown += f" (not higher: {value_text(b.witness)})"
            rows.append((name, shown))
        return _html_table(f"robustcheck measurement ({self.graph.get('nodes')} nodes)", rows)

    def to_dict(self) -> dict[str, Any]:
        """The JSON object of ``measure --json`` (its declaration: :data:`robustcheck.records.MEASUREMENT`)."""
        return MEASUREMENT.write(self)
