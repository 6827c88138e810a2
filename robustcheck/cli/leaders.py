"""``robustcheck leaders``: a smallest leader set for strong r-robustness or TLF robustness."""

from __future__ import annotations

import argparse

from ..errors import InvalidParameter
from ..leaders import LeaderDesign, minimum_leaders
from ..properties import PROPERTIES
from ._common import (
    Text,
    add_graph_arguments,
    emit_json,
    load_from_args,
    parse_labels,
    printable,
    printable_set,
    stamp,
    text_lines,
    time_limit,
    warn,
    write_text,
)

__all__ = ["add_parser", "run", "format_design", "EXIT_STATUS"]

#: Exit status per design status (2 is an input or usage error).
EXIT_STATUS = {"optimal": 0, "infeasible": 1, "unknown": 3}


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "leaders", help="find a smallest leader set making strong r-robustness or TLF robustness hold",
        description="Find a minimum-size leader set for which the graph is strongly r-robust (--property strong -r R) "
                    "or TLF robust (--property tlf -F F), with its order certificate and the solver's proof that no "
                    "smaller set works. Exit status: 0 optimal, 1 no allowed set works, 3 limit reached "
                    "(bounds only), 2 error.")
    add_graph_arguments(p, leaders=False)
    p.add_argument("--property", required=True, choices=["strong", "tlf"], help="the condition to achieve")
    p.add_argument("-r", type=int, help="r (strong)")
    p.add_argument("-F", type=int, help="F (tlf)")
    p.add_argument("--fixed", metavar="LIST", help="labels that must be leaders (a,b or ranges 22..28)")
    p.add_argument("--candidates", metavar="LIST", help="labels allowed as leaders (default: every node)")
    p.add_argument("--solver", default="auto", choices=["auto", "highs", "cbc"],
                   help="ILP solver (default: HiGHS if installed, else CBC)")
    p.add_argument("--time-limit", type=time_limit, metavar="SECONDS", help="report proved bounds after this long")
    p.add_argument("--json", action="store_true", help="print one JSON object and nothing else")



def format_design(design: LeaderDesign) -> Text:
    """The text report of a leader design."""
    g = design.graph
    p = design.params
    what = (f"strongly {p['r']}-robust" if design.property == "strong" else f"TLF robust with F = {p['F']}")
    lines = [
        f"graph: {printable(g.get('file', '<memory>'))} ({g['nodes']} nodes, {g['edges']} edges, "
        f"{'directed' if g['directed'] else 'undirected'})",
        f"goal: smallest leader set making the graph {what}"
        + (f", fixed {printable_set(p['fixed'])}" if p.get("fixed") else "")
        + (f", candidates {printable_set(p['candidates'])}" if p.get("candidates") is not None else ""),
    ]
    if design.status == "infeasible":
        lines.append("status: INFEASIBLE  (no allowed leader set works)")
        lines.append(f"proof: with every allowed node a leader, C = {printable_set(design.counterexample)} is still a "
                     "counterexample, and fewer leaders only make it worse")
        return text_lines(lines)
    assert design.leaders is not None and design.certificate is not None  # only infeasible has none
    size = len(design.leaders)
    if design.status == "optimal":
        lines.append(f"status: OPTIMAL  minimum size {size}  ({design.backend}, {design.seconds:.3f} s)")
    else:
        lines.append(f"status: UNKNOWN  minimum size between {design.lower} and {design.upper}  "
                     f"(limit reached; {design.backend}, {design.seconds:.3f} s)")
    lines.append(f"leaders: {printable_set(design.leaders)}")
    lines.append("certificate: order [" + ", ".join(printable(x) for x in design.certificate['order']) + "]")
    lines.append(f"lower bound: {design.stats.get('lower bound proof')}")
    if design.greedy is not None:
        lines.append(f"greedy: {printable_set(design.greedy['leaders'])} (size {design.greedy['size']}; an upper bound only)")
    return text_lines(lines)


def run(args: argparse.Namespace, argv: list[str]) -> int:
    loaded, _ = load_from_args(args)
    D = loaded.digraph
    level = PROPERTIES[args.property].parameters[0]  # r (strong) or F (tlf)
    ignored = "F" if level == "r" else "r"
    if getattr(args, level) is None:
        raise InvalidParameter(f"--property {args.property} needs -{level}")
    if getattr(args, ignored) is not None:
        warn(f"-{ignored} is ignored for --property {args.property}")
    fixed = parse_labels(D, args.fixed, "--fixed") if args.fixed is not None else []
    candidates = parse_labels(D, args.candidates, "--candidates") if args.candidates is not None else None
    design = minimum_leaders(D, args.property, **{level: getattr(args, level)}, fixed=fixed, candidates=candidates,
                             time_limit=args.time_limit, backend=args.solver)
    design = stamp(design, args, loaded, argv)
    if args.json:
        emit_json(design.to_dict())
    else:
        write_text(format_design(design))
    return EXIT_STATUS[design.status]
