"""``robustcheck theorem``: Theorems 3 and 4 of the paper next to the exact verdicts.

For a directed k-circulant C_n(1..k) (Theorem 3) or an undirected circulant
C_n(±1..±k) (Theorem 4), recognised in any node order (the cyclic order found
is printed when it is not the file's), it reports whether the window
conditions hold for strong (2F+1)-robustness and for TLF robustness with
parameter F, the window P_L (a run of consecutive positions in the cyclic
order) that witnesses each, and what the exact engine decides. K_n, which is
both C_n(1..n-1) and C_n(±1..±⌊n/2⌋), is read as C_n(1..n-1) under Theorem 3,
whose windows include every window Theorem 4 allows. The conditions are sufficient, not necessary: a robust
graph without a window is reported as such. A window with a failing verdict
would contradict the theorem; it is reported loudly, with the re-checked
counterexample, and exit status 4 (it should never happen).

Exit status: 0 report complete, 2 error (including "not circulant"),
3 an engine verdict is unknown (limit), 4 theorem violation.
"""

from __future__ import annotations

import argparse
from typing import Any

from ..catalogue.theorem import TheoremCheck, theorem_checks
from ..engines import ENGINE_NAMES
from ..errors import EngineUnavailable, GraphInputError, InvalidParameter
from ..graph import Digraph
from ..theorems import Circulant, Window, in_cyclic_order, recognise_circulant
from ._common import (
    Text,
    about_file,
    add_graph_arguments,
    emit_json,
    load_from_args,
    printable,
    printable_set,
    say,
    stamp,
    text_lines,
    time_limit,
    write_text,
)

__all__ = ["add_parser", "run", "compare", "format_report", "EXIT_VIOLATION"]

#: Exit status when a window condition holds but the exact verdict is ``fails``.
EXIT_VIOLATION = 4


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "theorem", help="check Theorem 3/4 (circulant window conditions) against the exact verdicts",
        description="Recognise a directed k-circulant C_n(1..k) or an undirected circulant C_n(±1..±k), in any "
                    "node order (K_n is read as C_n(1..n-1), Theorem 3), evaluate the window conditions of Theorems 3/4 for strong (2F+1)-robustness "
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


def _meaning(theorem: str, check: TheoremCheck) -> str:
    """The sentence for one condition and its verdict."""
    if check.contradiction:
        return f"THEOREM VIOLATION: the window condition of {theorem} holds but the property fails"
    if check.window is not None:
        if check.verdict == "holds":
            return f"holds, as {theorem} predicts"
        return f"{theorem} predicts it holds; the engine stopped at a limit"
    if check.gap:
        return f"holds although the window condition fails: {theorem} is sufficient, not necessary"
    if check.verdict == "fails":
        return f"fails; the window condition fails too, so {theorem} makes no claim"
    return "the window condition fails and the engine stopped at a limit"


def compare(D: Digraph, circ: Circulant, leaders: list, F: int, engine: str = "auto",
            time_limit: float | None = None) -> dict[str, Any]:
    """The report object: both window conditions and both exact verdicts.

    ``leaders`` are labels. ``D`` must be in the circulant's cyclic order
    (:func:`robustcheck.theorems.in_cyclic_order`), so that windows are runs
    of node indices. Raises InvalidParameter when 2F+1 exceeds n (the strong
    property's r must be a valid parameter).
    """
    if D.n < 2 * F + 1:
        raise InvalidParameter(f"-F {F} asks for strong {2 * F + 1}-robustness, more than the {D.n} nodes allow")
    L = D.resolve(leaders, "--leaders")
    conditions: dict[str, Any] = {}
    for check in theorem_checks(D, circ, L, F, engine=engine, time_limit=time_limit):
        if check.result is None:
            raise EngineUnavailable(check.error or "no engine can decide this")
        result = check.result
        conditions[check.name] = {
            "property": result.params,
            "window_rule": check.rule,
            "window_holds": check.window is not None,
            "window": _window_dict(D, check.window, L),
            "verdict": result.verdict.value,
            "certificate": result.certificate,
            "engine": result.engine,
            "seconds": round(result.seconds, 6),
            "meaning": _meaning(circ.theorem, check),
            "violation": check.contradiction,
        }
    circulant: dict[str, Any] = {"kind": circ.kind, "n": circ.n, "k": circ.k, "theorem": circ.theorem}
    if circ.complete and circ.n >= 3:
        circulant["also"] = {"kind": "undirected", "k": circ.n // 2, "theorem": "Theorem 4"}
    return {
        "circulant": circulant,
        "leaders": D.label_list(L),
        "F": F,
        "conditions": conditions,
        "violation": any(item["violation"] for item in conditions.values()),
    }



def format_report(report: dict[str, Any]) -> Text:
    c = report["circulant"]
    g = report["graph"]
    shape = f"C_{c['n']}(1..{c['k']})" if c["kind"] == "directed" else f"C_{c['n']}(±1..±{c['k']})"
    lines = [f"graph: {printable(g.get('file', '<memory>'))}: {c['kind']} circulant {shape} ({c['theorem']} applies)"]
    if "also" in c:
        lines.append(f"  (K_{c['n']} is also the undirected C_{c['n']}(±1..±{c['also']['k']}); Theorem 3 with "
                     f"k = {c['k']} allows every window that Theorem 4 with k = {c['also']['k']} allows, and longer "
                     "ones, so Theorem 3 is used)")
    if report.get("cyclic_order") is not None:
        lines.append(f"  cyclic order (positions 0..{c['n'] - 1}; the file lists the nodes in another order): "
                     f"[{', '.join(str(x) for x in report['cyclic_order'])}]")
    lines += [f"leaders: {printable_set(report['leaders'])}   F = {report['F']}", ""]
    titles = {"strong": f"strong {2 * report['F'] + 1}-robustness w.r.t. L", "tlf": f"TLF robustness, F = {report['F']}"}
    for name, item in report["conditions"].items():
        window = item["window"]
        lines.append(f"{titles[name]}:")
        lines.append(f"  window condition ({item['window_rule']}): "
                     + (f"HOLDS with P_L = {printable_set(window['nodes'])} (leaders {printable_set(window['leaders'])})"
                        if item["window_holds"] else "fails (no such window)"))
        cert = item["certificate"]
        detail = ""
        if item["verdict"] == "fails" and isinstance(cert, dict):
            detail = f", counterexample C = {printable_set(cert['C'])}"
        elif item["verdict"] == "holds" and isinstance(cert, dict) and "order" in cert:
            detail = f", order certificate [{', '.join(printable(x) for x in cert['order'])}]"
        lines.append(f"  exact verdict: {item['verdict'].upper()} (engine {item['engine']}){detail}")
        lines.append(f"  => {item['meaning']}")
    if report["violation"]:
        lines.append("")
        lines.append("*** THEOREM VIOLATION: a window condition holds but the exact engine found a re-checked "
                     "counterexample (above). Please report this. ***")
    return text_lines(lines)


def _in_file_order(D: Digraph, report: dict[str, Any]) -> dict[str, Any]:
    """The sets of the report (leaders, each counterexample C) in the file's node order.

    Windows keep the cyclic order (they are runs), and an order certificate is
    a sequence, so both stay as they are.
    """
    def ordered(labels):
        return sorted(labels, key=D.index.__getitem__)

    report["leaders"] = ordered(report["leaders"])
    for item in report["conditions"].values():
        cert = item["certificate"]
        if isinstance(cert, dict) and "C" in cert:
            item["certificate"] = {**cert, "C": ordered(cert["C"])}
        if item["window"] is not None:
            item["window"]["leaders"] = ordered(item["window"]["leaders"])
    return report


def run(args: argparse.Namespace, argv: list[str]) -> int:
    loaded, leaders = load_from_args(args)
    D = loaded.digraph
    if leaders is None:
        raise InvalidParameter("theorem needs leaders: give --leaders, or mark nodes with the boolean attribute "
                               "'leader' in the file")
    circ = recognise_circulant(D, relabel=True)
    if circ is None:
        raise GraphInputError(loaded.path, "not circulant: the graph is neither C_n(1..k) nor C_n(±1..±k) "
                                           "under any order of its nodes, so Theorems 3 and 4 do not apply")
    if args.F < 0:
        raise InvalidParameter(f"-F must be at least 0, got {args.F}")
    cyclic = in_cyclic_order(D, circ)
    with about_file(loaded.path):
        report = compare(cyclic, Circulant(circ.kind, circ.n, circ.k), leaders, args.F, engine=args.engine,
                         time_limit=args.time_limit)
    report["cyclic_order"] = None if circ.order is None else list(cyclic.labels)
    report = stamp({"graph": D.summary(), **_in_file_order(D, report)}, args, loaded, argv)
    if report["violation"]:
        say("robustcheck theorem: THEOREM VIOLATION (see the report)", err=True)
    if args.json:
        emit_json(report)
    else:
        write_text(format_report(report))
    if report["violation"]:
        return EXIT_VIOLATION
    if any(item["verdict"] == "unknown" for item in report["conditions"].values()):
        return 3
    return 0
