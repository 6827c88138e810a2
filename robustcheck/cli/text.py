"""Human-readable text for results and measurements (stdout of the CLI)."""

from __future__ import annotations

from dataclasses import replace

from ..graph import Digraph
from ..properties import LeaderProperty, RReachable, RSRobust, TLFRobust, from_params
from ..result import Measurement, Result, Verdict
from ._common import printable, printable_set

__all__ = ["format_result", "format_measurement", "graph_line"]



def _count(number: int, noun: str) -> str:
    """``1 node``, ``2 nodes``, ``0 edges``."""
    return f"{number} {noun}" if number == 1 else f"{number} {noun}s"


def graph_line(g) -> str:
    """``graph: FILE (10 nodes, 1 edge, directed)``: the first line of the text outputs."""
    return (f"graph: {printable(g.get('file', '<memory>'))} ({_count(g['nodes'], 'node')}, {_count(g['edges'], 'edge')}, "
            f"{'directed' if g['directed'] else 'undirected'})")


def format_result(result: Result, D: Digraph) -> str:
    """The text of ``verify``: the question, the verdict and the certificate node by node.

    Every set is printed in the file's node order (docs/definitions.md,
    *Graphs*), whatever order the certificate lists it in. For (r,s)
    failures each member says whether it is in X_S^r, and the last line
    compares |X_S1^r| + |X_S2^r| with s (condition (c)).
    """
    prop = from_params(D, result.property, result.params)
    lines = [
        graph_line(result.graph),
        f"property: {printable(prop.describe(D))}",
        f"verdict: {result.verdict.value.upper()}  (engine {result.engine}, {result.seconds:.3f} s)",
    ]
    cert = result.certificate
    if result.verdict is Verdict.FAILS and isinstance(cert, dict):
        tlf = isinstance(prop, TLFRobust)
        rs = isinstance(prop, RSRobust)
        threshold = prop.threshold if isinstance(prop, LeaderProperty) else getattr(prop, "r")  # noqa: B009
        name = "2F+1" if tlf else "r"
        if rs:
            lines.append("counterexample (neither set is fully r-reachable, and too few members reach):")
        elif tlf:
            lines.append("counterexample (no node of C has F+1 leader in-neighbours, and C is not (2F+1)-reachable):")
        else:
            lines.append("counterexample:")
        reaching: list[tuple[str, int]] = []
        for key in prop.counterexample_keys:
            if key not in cert:
                continue
            members = D.resolve(cert[key], key, by_text=True)
            lines.append(f"  {key} = {printable_set(D.labels[i] for i in sorted(members))}")
            count = 0
            for i in sorted(members):
                outside = sorted(D.in_neighbors[i] - members)
                relation = "<" if len(outside) < threshold else ">="
                line = (f"    {printable(D.labels[i])}: in-neighbours outside {key} = "
                        f"{printable_set(D.labels[j] for j in outside)}: {len(outside)} {relation} {name} = {threshold}")
                if rs:
                    reaches = len(outside) >= threshold
                    count += reaches
                    line += f" ({'in' if reaches else 'not in'} X_{key}^r)"
                if isinstance(prop, TLFRobust):
                    fed = len(D.in_neighbors[i] & prop.leaders)
                    line += f"; leader in-neighbours: {fed} {'<' if fed <= prop.F else '>='} F+1 = {prop.F + 1}"
                lines.append(line)
            reaching.append((key, count))
        if isinstance(prop, RSRobust) and len(reaching) == 2:
            (k1, c1), (k2, c2) = reaching
            total = c1 + c2
            lines.append(f"  |X_{k1}^r| + |X_{k2}^r| = {c1} + {c2} = {total} "
                         f"{'<' if total < prop.s else '>='} s = {prop.s}")
    elif result.verdict is Verdict.FAILS and isinstance(prop, RReachable):
        lines.append("no node of the set has enough in-neighbours outside it")
    elif result.verdict is Verdict.HOLDS:
        if isinstance(cert, dict) and "order" in cert:
            lines.append("certificate: in the order [" + ", ".join(printable(x) for x in cert["order"]) + "], each node has "
                         + ("at least F+1 leader in-neighbours, or at least 2F+1 in-neighbours among the leaders "
                            "and the nodes before it" if isinstance(prop, TLFRobust) else
                            "at least r in-neighbours among the leaders and the nodes before it"))
        elif isinstance(prop, RReachable):
            lines.append(f"witness: node {printable(cert)}")
        else:
            lines.append("proof: " + ("exhaustive search found no counterexample" if result.engine in ("exhaustive", "naive")
                                       else f"engine {result.engine} proved no counterexample exists"))
    else:
        lines.append("a limit stopped the engine before it decided; nothing is claimed")
    return "\n".join(lines) + "\n"


#: How a value of -1 reads in words (docs/definitions.md, *Measured quantities*).
_NONE = {
    "F_total": "not even F = 0: D is not (1,1)-robust, that is, not 1-robust",
    "F_local": "r(D) = 0: D is not even 1-robust",
    "tlf_F": "not even TLF robust with F = 0",
}


def _sets(witness) -> str:
    return "; ".join(f"{k} = {printable_set(v)}" for k, v in witness.items())


def _value_text(name: str, b, n: int) -> str:
    def one(v: int) -> str:
        return "none" if v == -1 and name in _NONE else str(v)

    if b.exact:
        return one(b.lower)
    if b.lower == -1 and name in _NONE:
        return f"at most {b.upper} (possibly none)"
    return f"between {one(b.lower)} and {one(b.upper)}"


def _headline(name: str, b, m: Measurement) -> str:
    """What the value means in plain words, where a bare number misleads."""
    n = m.graph["nodes"]
    r = m.values.get("r")
    if b.exact and b.lower == -1 and name in _NONE:
        return f"({_NONE[name]}; -1 in JSON)"
    if name == "r" and b.exact and b.lower == 0 and b.witness is not None:
        return ("not 1-robust: " + " and ".join(f"{k} = {printable_set(v)}" for k, v in b.witness.items())
                + ": no node of either set has an in-neighbour outside its own set")
    if name == "s" and b.exact and b.lower == n and r is not None and r.exact and r.lower == 0:
        return "(= n: with r(D) = 0 this says nothing, since every graph is (0, s)-robust for every s)"
    return ""


def format_measurement(m: Measurement) -> str:
    """The text of ``measure``: each value with its engine, time, exactness and the proof of each end."""
    g = m.graph
    n = g["nodes"]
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
        line = f"{name:8} = {_value_text(name, b, n)}"
        line += "   exact" if b.exact else "   bounds only"
        line += f"  ({b.engine or '-'}, {b.seconds:.2f} s)"
        headline = _headline(name, b, m)
        if headline:
            line += "   " + headline
        if b.note and not b.exact:
            line += f"   [{printable(b.note)}]"
        lines.append(line)
        proofs = b.proofs or {}
        low, high = proofs.get("lower", ""), proofs.get("upper", "")
        if low and low == high and b.witness is None:
            lines.append(f"{'':11}proof: {low}")
            continue
        if low:
            lines.append(f"{'':11}{'proof' if b.exact else 'at least ' + _value_text(name, replace(b, upper=b.lower), n)}: {low}")
        if b.witness is not None:
            params = ", ".join(f"{k}={v}" for k, v in (b.witness_params or {}).items() if k != "leaders")
            high = (high + ": " if high else f"counterexample at {params}: ") + _sets(b.witness)
        if high:
            lines.append(f"{'':11}{'not higher' if b.exact else 'at most ' + str(b.upper)}: {high}")
    return "\n".join(lines) + "\n"
