"""Plain text of results: the words of the command line and of ``str()`` of every result.

The one renderer of each result type (layer 2, below the command line, so
that library types can print themselves without importing ``cli/``):
:func:`format_result` (``verify``, ``str(Result)``), :func:`format_measurement`
(``measure``, ``str(Measurement)``), :func:`format_bound` (one value of
``measure``, ``str(Bound)``), and :func:`printable`, through which every label,
file name and message from a file reaches a terminal.
"""

from __future__ import annotations

import re
import unicodedata
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Protocol

from .verdict import Verdict, certification_text

if TYPE_CHECKING:
    from .graph import Digraph

# The shapes this module reads. result.py renders its types with this module, so this module names
# no type of result.py: anything with these attributes prints (a Result, Bound or Measurement).

class Result(Protocol):
    """What :func:`format_result` reads of a :class:`robustcheck.result.Result`."""

    @property
    def params(self) -> Mapping[str, Any]: ...
    @property
    def verdict(self) -> Verdict: ...
    @property
    def certificate(self) -> Any: ...
    @property
    def engine(self) -> str: ...
    @property
    def seconds(self) -> float: ...
    @property
    def graph(self) -> Mapping[str, Any]: ...
    @property
    def certification(self) -> Mapping[str, Any] | None: ...
    @property  # last: below it, "property" names this member
    def property(self) -> str: ...


class Bound(Protocol):
    """What :func:`format_bound` reads of a :class:`robustcheck.result.Bound`."""

    @property
    def name(self) -> str: ...
    @property
    def lower(self) -> int: ...
    @property
    def upper(self) -> int: ...
    @property
    def exact(self) -> bool: ...
    @property
    def witness(self) -> Mapping[str, Any] | None: ...
    @property
    def witness_params(self) -> Mapping[str, Any] | None: ...
    @property
    def engine(self) -> str | None: ...
    @property
    def seconds(self) -> float: ...
    @property
    def note(self) -> str | None: ...
    @property
    def proofs(self) -> Mapping[str, str] | None: ...
    @property
    def certification(self) -> Mapping[str, Any] | None: ...


class Measurement(Protocol):
    """What :func:`format_measurement` reads of a :class:`robustcheck.result.Measurement`."""

    @property
    def graph(self) -> Mapping[str, Any]: ...
    @property
    def values(self) -> Mapping[str, Bound]: ...
    @property
    def leaders(self) -> list[Any] | None: ...
    @property
    def seconds(self) -> float | None: ...
    @property
    def time_limit(self) -> float | None: ...
    @property
    def interrupted(self) -> bool: ...

__all__ = ["format_result", "format_measurement", "format_bound", "graph_line", "joined_lines", "printable", "printable_set",
           "printable_text"]


#: Characters that are never printed as they are: C0 and C1 controls and DEL (escape sequences that
#: clear the screen or set the window title), format characters such as the bidirectional overrides,
#: line and paragraph separators, and lone surrogates.
_HIDDEN_CATEGORIES = frozenset({"Cc", "Cf", "Zl", "Zp", "Cs"})
_MAYBE_HIDDEN = re.compile(r"[^\x20-\x7e\xa0-\xac\xae-\u05ff]")


def _escape(char: str) -> str:
    code = ord(char)
    if code <= 0xFF:
        return f"\\x{code:02x}"
    return f"\\u{code:04x}" if code <= 0xFFFF else f"\\U{code:08x}"


def printable(value: object, *, newlines: bool = False) -> str:
    """``str(value)`` with every control or invisible formatting character shown as an escape.

    The one function through which every label, file name and message from a
    file reaches a terminal or a text report: ``\\x1b`` (ESC), ``\\x07``,
    ``\\n`` and the like appear as those four characters, so a node label
    cannot clear the screen, set the window title, reorder the text with a
    bidirectional override, or start a line that looks like robustcheck's own
    (``verdict: HOLDS``). With ``newlines`` a line break is kept (for a
    multi-line text robustcheck wrote itself).

    Examples
    --------
    >>> printable("\\x1b[2J\\x1b]0;pwned\\x07X")
    '\\\\x1b[2J\\\\x1b]0;pwned\\\\x07X'
    >>> printable("a\\nb"), printable("a\\nb", newlines=True), printable(22), printable("Zürich")
    ('a\\\\x0ab', 'a\\nb', '22', 'Zürich')
    """
    try:
        text = value if isinstance(value, str) else str(value)
    except ValueError:  # an int too long for str() (CPython's digit limit)
        text = f"<an integer of {value.bit_length()} bits>" if isinstance(value, int) else "<unprintable>"
    if not _MAYBE_HIDDEN.search(text):
        return text  # the common case: nothing to look at twice
    out = []
    for char in text:
        if (char == "\n" and newlines) or unicodedata.category(char) not in _HIDDEN_CATEGORIES:
            out.append(char)
        else:
            out.append(_escape(char))
    return "".join(out)


def printable_text(text: str) -> str:
    """A multi-line text robustcheck wrote (its line breaks kept), with any other hidden character escaped."""
    return printable(text, newlines=True)


def joined_lines(lines) -> str:
    """The text of ``lines``, one item a line, each through :func:`printable`: a line break inside an
    item (a label's) is escaped, so the only line feeds are the ones written here. Every renderer of
    this module returns its text this way; the command line turns it into its ``Text``
    (:func:`robustcheck.cli._common.text_of`)."""
    return "".join(printable(line) + "\n" for line in lines)


def _certification_lines(result: Result) -> list[str]:
    """The certification of a ``holds`` (docs/definitions.md, *Certified holds*), kept apart from the
    engine's proof; none when the result carries no record."""
    record = result.certification
    if record is None:
        return []
    lines = [certification_text(record) or ""]
    files = [record[k]["file"] for k in ("cnf", "proof") if isinstance(record.get(k), dict) and record[k].get("file")]
    if files:
        lines.append("certificate files: " + ", ".join(printable(f) for f in files))
    return lines


def printable_set(labels: Any) -> str:
    """``{a, b}`` with every label made printable: how the text outputs write a set."""
    return "{" + ", ".join(printable(x) for x in labels) + "}"



def _count(number: int, noun: str) -> str:
    """``1 node``, ``2 nodes``, ``0 edges``."""
    return f"{number} {noun}" if number == 1 else f"{number} {noun}s"


def graph_line(g) -> str:
    """``graph: FILE (10 nodes, 1 edge, directed)``: the first line of the text outputs."""
    return (f"graph: {printable(g.get('file', '<memory>'))} ({_count(g['nodes'], 'node')}, {_count(g['edges'], 'edge')}, "
            f"{'directed' if g['directed'] else 'undirected'})")


def _heading(result: Result, question: str) -> list[str]:
    """The first three lines of :func:`format_result`: the graph, the question, the verdict."""
    return [graph_line(result.graph), f"property: {printable(question)}",
            f"verdict: {result.verdict.value.upper()}  (engine {result.engine}, {result.seconds:.3f} s)"]


def _without_graph(result: Result) -> str:
    """The lines of :func:`format_result` that need only the result (a result read from a file, say)."""
    params = ", ".join(f"{k} = {printable_set(v) if isinstance(v, (list, tuple)) else printable(v)}"
                       for k, v in result.params.items())
    lines = _heading(result, f"{result.property} ({params})")
    cert = result.certificate
    if result.verdict is Verdict.FAILS and isinstance(cert, dict):
        lines.append("counterexample:")
        lines += [f"  {key} = {printable_set(members)}" for key, members in cert.items()]
    elif result.verdict is Verdict.HOLDS and isinstance(cert, dict) and "order" in cert:
        lines.append("certificate: in the order [" + ", ".join(printable(x) for x in cert["order"]) + "]")
    elif result.verdict is Verdict.UNKNOWN:
        lines.append("a limit stopped the engine before it decided; nothing is claimed")
    return joined_lines(lines + _certification_lines(result))


def format_result(result: Result, D: Digraph | None = None) -> str:
    """The text of ``verify``: the question, the verdict and the certificate node by node.

    The lines under the verdict are the property's own explanation
    (:meth:`robustcheck.properties.Property.explain`, the one the report lays
    out too), with every set in the file's node order (docs/definitions.md,
    *Graphs*), whatever order the certificate lists it in. Without the graph
    ``D`` (a result read back from JSON) the certificate is listed as it is,
    without the node-by-node lines.
    """
    if D is None:
        return _without_graph(result)
    from .properties import from_params

    prop = from_params(D, result.property, result.params)
    lines = _heading(result, prop.describe(D))
    verdict = result.verdict.value
    witness = prop.witness_from(D, verdict, result.certificate)
    lines += prop.explain(D, verdict, witness, result.engine).text
    return joined_lines(lines + _certification_lines(result))


#: How a value of -1 reads in words (docs/definitions.md, *Measured quantities*).
_NONE = {
    "F_total": "not even F = 0: D is not (1,1)-robust, that is, not 1-robust",
    "F_local": "r(D) = 0: D is not even 1-robust",
    "tlf_F": "not even TLF robust with F = 0",
}


def _sets(witness) -> str:
    return "; ".join(f"{k} = {printable_set(v)}" for k, v in witness.items())


def _value_text(name: str, lower: int, upper: int) -> str:
    def one(v: int) -> str:
        return "none" if v == -1 and name in _NONE else str(v)

    if lower == upper:
        return one(lower)
    if lower == -1 and name in _NONE:
        return f"at most {upper} (possibly none)"
    return f"between {one(lower)} and {one(upper)}"


def _headline(name: str, b, m: Measurement | None) -> str:
    """What the value means in plain words, where a bare number misleads (``m``: the measurement, if any)."""
    n = m.graph["nodes"] if m is not None else None
    r = m.values.get("r") if m is not None else None
    if b.exact and b.lower == -1 and name in _NONE:
        return f"({_NONE[name]}; -1 in JSON)"
    if name == "r" and b.exact and b.lower == 0 and b.witness is not None:
        return ("not 1-robust: " + " and ".join(f"{k} = {printable_set(v)}" for k, v in b.witness.items())
                + ": no node of either set has an in-neighbour outside its own set")
    if name == "s" and b.exact and b.lower == n and r is not None and r.exact and r.lower == 0:
        return "(= n: with r(D) = 0 this says nothing, since every graph is (0, s)-robust for every s)"
    return ""


def _bound_lines(name: str, b: Bound, m: Measurement | None) -> list[str]:
    """The lines of one value of ``measure``: value, exactness, engine, time, and the proof of each end."""
    lines: list[str] = []
    line = f"{name:8} = {_value_text(name, b.lower, b.upper)}"
    line += "   exact" if b.exact else "   bounds only"
    line += f"  ({b.engine or '-'}, {b.seconds:.2f} s)"
    headline = _headline(name, b, m)
    if headline:
        line += "   " + headline
    if b.note and not b.exact:
        line += f"   [{printable(b.note)}]"
    lines.append(line)
    if b.certification is not None:
        level = ", ".join(f"{k}={v}" for k, v in (b.certification.get("params") or {}).items())
        lines.append(f"{'':11}lower bound ({level}): {certification_text(b.certification)}")
    proofs = b.proofs or {}
    low, high = proofs.get("lower", ""), proofs.get("upper", "")
    if low and low == high and b.witness is None:
        lines.append(f"{'':11}proof: {low}")
        return lines
    if low:
        lines.append(f"{'':11}{'proof' if b.exact else 'at least ' + _value_text(name, b.lower, b.lower)}: {low}")
    if b.witness is not None:
        params = ", ".join(f"{k}={v}" for k, v in (b.witness_params or {}).items() if k != "leaders")
        high = (high + ": " if high else f"counterexample at {params}: ") + _sets(b.witness)
    if high:
        lines.append(f"{'':11}{'not higher' if b.exact else 'at most ' + str(b.upper)}: {high}")
    return lines


def format_bound(b: Bound) -> str:
    """The text of one measured value (``str(rc.r_robustness(G))``): its lines of ``measure``."""
    return joined_lines(_bound_lines(b.name, b, None))


def format_measurement(m: Measurement) -> str:
    """The text of ``measure``: each value with its engine, time, exactness and the proof of each end."""
    g = m.graph
    lines = [graph_line(g)]
    if m.leaders is not None:
        lines.append(f"leaders: {printable_set(m.leaders)}")
    engines = sorted({b.engine for b in m.values.values() if b.engine})
    timing = f"{m.seconds:.1f} s" if m.seconds is not None else "time not recorded"
    if m.time_limit is not None:
        timing += f" (time limit {m.time_limit:g} s)"
    if m.interrupted:
        timing += " (interrupted: the bounds proved by then)"
    exact = ", ".join(f"{name} {'yes' if b.exact else 'no'}" for name, b in m.values.items())
    lines.append(f"engine: {', '.join(engines) or '-'}; {timing}; exact: {exact}")
    for name, b in m.values.items():
        lines += _bound_lines(name, b, m)
    return joined_lines(lines)
