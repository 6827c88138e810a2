"""``robustcheck leaders``: a smallest leader set for strong r-robustness or TLF robustness."""

from __future__ import annotations

import argparse

from ..errors import InvalidParameter
from ..leaders import minimum_leaders
from ..leaders.design import DESIGNABLE, format_design
from ..properties import PROPERTIES
from ._common import (
    add_graph_arguments,
    add_property_arguments,
    emit_json,
    load_from_args,
    parse_labels,
    stamp,
    text_of,
    time_limit,
    warn,
    write_text,
)
from .progress import progress_for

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
    add_property_arguments(p, DESIGNABLE, "the condition to achieve")
    p.add_argument("--fixed", metavar="LIST", help="labels that must be leaders (a,b or ranges 22..28)")
    p.add_argument("--candidates", metavar="LIST", help="labels allowed as leaders (default: every node)")
    p.add_argument("--solver", default="auto", choices=["auto", "sat", "highs", "cbc"],
                   help="sat: the SAT hitting-set search (strong only); highs, cbc: the integer program with that solver; auto (default): sat for strong, the integer program (HiGHS if installed, else CBC) for tlf")
    p.add_argument("--time-limit", type=time_limit, metavar="SECONDS", help="report proved bounds after this long")
    p.add_argument("--json", action="store_true", help="print one JSON object and nothing else")
    p.add_argument("--progress", action="store_true",
                   help="draw the progress line (elapsed time) even when stderr is not a terminal; --quiet hides it")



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
    with progress_for(args, "leaders", clock_only=True) as bar, \
            bar.ticking(f"{args.property} {level} {getattr(args, level)}  [solver {args.solver}]"):
        design = minimum_leaders(D, args.property, **{level: getattr(args, level)}, fixed=fixed,
                                 candidates=candidates, time_limit=args.time_limit, backend=args.solver)
    design = stamp(design, args, loaded, argv)
    if args.json:
        emit_json(design.to_dict())
    else:
        write_text(text_of(format_design(design)))
    return EXIT_STATUS[design.status]
