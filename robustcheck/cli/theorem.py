"""``robustcheck theorem``: Theorems 3 and 4 of the paper next to the exact verdicts.

For a directed k-circulant C_n(1..k) (Theorem 3) or an undirected circulant
C_n(±1..±k) (Theorem 4), recognised under the file's node order, it reports
whether the window conditions hold for strong (2F+1)-robustness and for TLF
robustness with parameter F, the window P_L that witnesses each, and what the
exact engine decides. The conditions are sufficient, not necessary: a robust
graph without a window is reported as such. A window with a failing verdict
would contradict the theorem; it is reported loudly, with the re-checked
counterexample, and exit status 4 (it should never happen).

Exit status: 0 report complete, 2 error (including "not circulant"),
3 an engine verdict is unknown (limit), 4 theorem violation.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ..api import verify
from ..engines import ENGINE_NAMES
from ..errors import GraphInputError, InvalidParameter
from ..graph import Digraph
from ..result import Result, Verdict
from ..theorems import Circulant, Window, recognise_circulant, strong_window, tlf_window
from ._common import add_graph_arguments, command_line, emit_json, load_from_args, time_limit

__all__ = ["add_parser", "run", "compare", "format_report", "EXIT_VIOLATION"]

#: Exit status when a window condition holds but the exact verdict is ``fails``.
EXIT_VIOLATION = 4


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "theorem", help="check Theorem 3/4 (circulant window conditions) against the exact verdicts",
        description="Recognise a directed k-circulant C_n(1..k) or an undirected circulant C_n(±1..±k) in the "
                    "file's node order, evaluate the window conditions of Theorems 3/4 for strong (2F+1)-robustness "
                    "and TLF robustness, and decide both exactly. Exit status: 0 done, 2 error or not circulant, "
                    "3 an engine hit its limit, 4 theorem violation.")
    add_graph_arguments(p)
    p.add_argument("-F", type=int, required=True, help="F, the number of misbehaving agents tolerated")
    p.add_argument("--engine", default="auto", choices=list(ENGINE_NAMES), help="exact engine (default: auto = peel)")
    p.add_argument("--time-limit", type=time_limit, metavar="SECONDS", help="per-verdict time limit")
    p.add_argument("--json", action="store_true", help="print one JSON object and nothing else")


def _window_dict(D: Digraph, window: Window | None, leaders: frozenset[int]) -> dict[str, Any] | None:
    if window is None:
        return None
    return {
        "nodes": [D.labels[i] for i in window.nodes],
        "length": window.length,
        "leaders": [D.labels[i] for i in window.nodes if i in leaders],
    }


def _meaning(theorem: str, window_holds: bool, verdict: Verdict) -> tuple[str, bool]:
    """(the sentence for this pair, whether it is a theorem violation)."""
    if window_holds and verdict is Verdict.FAILS:
        return (f"THEOREM VIOLATION: the window condition of {theorem} holds but the property fails", True)
    if window_holds and verdict is Verdict.HOLDS:
        return (f"holds, as {theorem} predicts", False)
    if window_holds:
        return (f"{theorem} predicts it holds; the engine stopped at a limit", False)
    if verdict is Verdict.HOLDS:
        return (f"holds although the window condition fails: {theorem} is sufficient, not necessary", False)
    if verdict is Verdict.FAILS:
        return (f"fails; the window condition fails too, so {theorem} makes no claim", False)
    return ("the window condition fails and the engine stopped at a limit", False)


def compare(D: Digraph, circ: Circulant, leaders: list, F: int, engine: str = "auto",
            time_limit: float | None = None) -> dict[str, Any]:
    """The report object: both window conditions and both exact verdicts.

    ``leaders`` are labels. Raises InvalidParameter when 2F+1 exceeds n (the
    strong property's r must be a valid parameter).
    """
    if 2 * F + 1 > D.n:
        raise InvalidParameter(f"-F {F} asks for strong {2 * F + 1}-robustness, more than the {D.n} nodes allow")
    L = D.indices(leaders)
    conditions: dict[str, Any] = {}
    violation = False
    for name, window, rule, kwargs in (
        ("strong", strong_window(circ.n, circ.k, L, F), f"|P_L| <= k = {circ.k} and |P_L ∩ L| >= 2F+1 = {2 * F + 1}",
         {"r": 2 * F + 1}),
        ("tlf", tlf_window(circ.n, circ.k, L, F), f"|P_L| <= k - F = {circ.k - F} and |P_L ∩ L| >= F+1 = {F + 1}",
         {"F": F}),
    ):
        result: Result = verify(D, name, leaders=leaders, engine=engine, time_limit=time_limit, **kwargs)
        meaning, broken = _meaning(circ.theorem, window is not None, result.verdict)
        violation |= broken
        conditions[name] = {
            "property": result.params,
            "window_rule": rule,
            "window_holds": window is not None,
            "window": _window_dict(D, window, L),
            "verdict": result.verdict.value,
            "certificate": result.certificate,
            "engine": result.engine,
            "seconds": round(result.seconds, 6),
            "meaning": meaning,
            "violation": broken,
        }
    return {
        "circulant": {"kind": circ.kind, "n": circ.n, "k": circ.k, "theorem": circ.theorem},
        "leaders": D.label_list(L),
        "F": F,
        "conditions": conditions,
        "violation": violation,
    }


def _set(labels) -> str:
    return "{" + ", ".join(str(x) for x in labels) + "}"


def format_report(report: dict[str, Any]) -> str:
    c = report["circulant"]
    g = report["graph"]
    shape = f"C_{c['n']}(1..{c['k']})" if c["kind"] == "directed" else f"C_{c['n']}(±1..±{c['k']})"
    lines = [
        f"graph: {g.get('file', '<memory>')}: {c['kind']} circulant {shape} ({c['theorem']} applies)",
        f"leaders: {_set(report['leaders'])}   F = {report['F']}",
        "",
    ]
    titles = {"strong": f"strong {2 * report['F'] + 1}-robustness w.r.t. L", "tlf": f"TLF robustness, F = {report['F']}"}
    for name, item in report["conditions"].items():
        window = item["window"]
        lines.append(f"{titles[name]}:")
        lines.append(f"  window condition ({item['window_rule']}): "
                     + (f"HOLDS with P_L = {_set(window['nodes'])} (leaders {_set(window['leaders'])})"
                        if item["window_holds"] else "fails (no such window)"))
        cert = item["certificate"]
        detail = ""
        if item["verdict"] == "fails" and isinstance(cert, dict):
            detail = f", counterexample C = {_set(cert['C'])}"
        elif item["verdict"] == "holds" and isinstance(cert, dict) and "order" in cert:
            detail = f", order certificate [{', '.join(str(x) for x in cert['order'])}]"
        lines.append(f"  exact verdict: {item['verdict'].upper()} (engine {item['engine']}){detail}")
        lines.append(f"  => {item['meaning']}")
    if report["violation"]:
        lines.append("")
        lines.append("*** THEOREM VIOLATION: a window condition holds but the exact engine found a re-checked "
                     "counterexample (above). Please report this. ***")
    return "\n".join(lines) + "\n"


def run(args: argparse.Namespace, argv: list[str]) -> int:
    loaded, leaders = load_from_args(args)
    D = loaded.digraph
    if leaders is None:
        raise InvalidParameter("theorem needs leaders: give --leaders, or mark nodes with the boolean attribute "
                               "'leader' in the file")
    circ = recognise_circulant(D)
    if circ is None:
        raise GraphInputError(loaded.path, "not circulant: the graph is neither C_n(1..k) nor C_n(±1..±k) "
                                           "under the file's node order, so Theorems 3 and 4 do not apply")
    if args.F < 0:
        raise InvalidParameter(f"-F must be at least 0, got {args.F}")
    report = compare(D, circ, leaders, args.F, engine=args.engine, time_limit=args.time_limit)
    graph = dict(D.summary())
    graph.update(file=loaded.path, format=loaded.format)
    report = {"graph": graph, **report, "command": command_line(argv)}
    if report["violation"]:
        print("robustcheck theorem: THEOREM VIOLATION (see the report)", file=sys.stderr)
    if args.json:
        emit_json(report)
    else:
        sys.stdout.write(format_report(report))
    if report["violation"]:
        return EXIT_VIOLATION
    if any(item["verdict"] == "unknown" for item in report["conditions"].values()):
        return 3
    return 0
