"""Human-readable text for results and measurements (stdout of the CLI)."""

from __future__ import annotations

from ..graph import Digraph
from ..result import Measurement, Result, Verdict

__all__ = ["format_result", "format_measurement"]


def _describe(result: Result) -> str:
    p = result.params
    return {
        "r-reachable": lambda: f"the set {_labels(p.get('set', []))} is {p.get('r')}-reachable",
        "r-robust": lambda: f"{p.get('r')}-robust",
        "rs-robust": lambda: f"({p.get('r')},{p.get('s')})-robust",
        "strong": lambda: f"strongly {p.get('r')}-robust w.r.t. leaders {_labels(p.get('leaders', []))}",
        "tlf": lambda: f"TLF robust with F = {p.get('F')} w.r.t. leaders {_labels(p.get('leaders', []))}",
    }[result.property]()


def _labels(labels) -> str:
    return "{" + ", ".join(str(x) for x in labels) + "}"


def format_result(result: Result, D: Digraph | None = None) -> str:
    g = result.graph
    lines = [
        f"graph: {g.get('file', '<memory>')} ({g['nodes']} nodes, {g['edges']} edges, "
        f"{'directed' if g['directed'] else 'undirected'})",
        f"property: {_describe(result)}",
        f"verdict: {result.verdict.value.upper()}  (engine {result.engine}, {result.seconds:.3f} s)",
    ]
    cert = result.certificate
    if result.verdict is Verdict.FAILS and isinstance(cert, dict):
        threshold = result.params.get("r")
        if result.property == "tlf":
            threshold = 2 * result.params["F"] + 1
        name = "r" if result.property != "tlf" else "2F+1"
        lines.append({
            "rs-robust": "counterexample (neither set is fully r-reachable, and too few members reach):",
            "tlf": "counterexample (no node of C has F+1 leader in-neighbours, and C is not (2F+1)-reachable):",
        }.get(result.property, "counterexample:"))
        for key in ("S1", "S2", "C"):
            if key in cert:
                lines.append(f"  {key} = {_labels(cert[key])}")
                if D is not None and threshold is not None:
                    members = D.indices(cert[key])
                    for i in sorted(members):
                        outside = sorted(D.in_neighbors[i] - members)
                        relation = "<" if len(outside) < threshold else ">="
                        line = (f"    {D.labels[i]}: in-neighbours outside {key} = "
                                f"{_labels(D.labels[j] for j in outside)}: {len(outside)} {relation} {name} = {threshold}")
                        if result.property == "tlf":
                            fed = len(D.in_neighbors[i] & D.indices(result.params["leaders"]))
                            line += f"; leader in-neighbours: {fed} {'<' if fed <= result.params['F'] else '>='} F+1 = {result.params['F'] + 1}"
                        lines.append(line)
    elif result.verdict is Verdict.FAILS and result.property == "r-reachable":
        lines.append("no node of the set has enough in-neighbours outside it")
    elif result.verdict is Verdict.HOLDS:
        if isinstance(cert, dict) and "order" in cert:
            lines.append("certificate: in the order [" + ", ".join(str(x) for x in cert["order"]) + "], each node has "
                         + ("at least r in-neighbours among the leaders and the nodes before it"
                            if result.property == "strong" else
                            "at least F+1 leader in-neighbours, or at least 2F+1 in-neighbours among the leaders "
                            "and the nodes before it"))
        elif result.property == "r-reachable":
            lines.append(f"witness: node {cert}")
        else:
            lines.append("proof: " + ("exhaustive search found no counterexample" if result.engine in ("exhaustive", "naive")
                                       else f"engine {result.engine} proved no counterexample exists"))
    else:
        lines.append("a limit stopped the engine before it decided; nothing is claimed")
    return "\n".join(lines) + "\n"


def format_measurement(m: Measurement) -> str:
    g = m.graph
    lines = [f"graph: {g.get('file', '<memory>')} ({g['nodes']} nodes, {g['edges']} edges, "
             f"{'directed' if g['directed'] else 'undirected'})"]
    if m.leaders is not None:
        lines.append(f"leaders: {_labels(m.leaders)}")
    for name, b in m.values.items():
        value = str(b.value) if b.exact else f"between {b.lower} and {b.upper}"
        line = f"{name:8} = {value}"
        if b.witness is not None:
            params = ", ".join(f"{k}={v}" for k, v in (b.witness_params or {}).items())
            sets = "; ".join(f"{k}={_labels(v)}" for k, v in b.witness.items())
            line += f"   (not higher: counterexample at {params}: {sets})"
        if b.note:
            line += f"   [{b.note}]"
        lines.append(line)
    return "\n".join(lines) + "\n"
