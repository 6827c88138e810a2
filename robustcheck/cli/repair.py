"""``robustcheck repair``: the fewest (or cheapest) arcs that give a graph a robustness property, with proofs."""

from __future__ import annotations

import argparse
from typing import Any

from ..errors import InvalidParameter
from ..properties import PARAMS, PROPERTIES, property_names
from ..repair.result import EXIT_STATUS, STATUSES, Repair, format_repair
from ._common import (
    about_file,
    add_graph_arguments,
    add_property_arguments,
    emit_json,
    load_from_args,
    parse_labels,
    property_flags,
    stamp,
    text_of,
    time_limit,
    warn,
    write_text,
)
from .replay import add_replay_arguments, format_repair_replay
from .report import add_report_arguments, check_report_target, write_cli_report

__all__ = ["add_parser", "run", "format_repair", "EXIT_STATUS"]

#: The properties repair can achieve: those whose type names a repair strategy.
REPAIRABLE = tuple(property_names(lambda kind: kind.repaired_by is not None))


def add_parser(sub: argparse._SubParsersAction) -> None:
    statuses = "; ".join(f"{name}: {meaning}" for name, meaning in STATUSES.items())
    p = sub.add_parser(
        "repair", help="find the fewest (or cheapest) arcs whose addition makes the graph robust",
        description="Find the smallest set of arcs to add so that the graph has the property (with --cost, the "
                    "cheapest). r-robust and rs-robust are solved exactly by counterexample-guided search; strong "
                    "and tlf exactly on small graphs and by a greedy with a proved lower bound on large ones. The "
                    "repaired graph is re-verified. Statuses: " + statuses + ". Exit status: 0 optimal, "
                    "1 impossible, 3 upper bound only or limit reached, 2 error.")
    add_graph_arguments(p)
    add_property_arguments(p, list(REPAIRABLE), "the property to achieve")
    p.add_argument("--candidates", metavar="FILE",
                   help="the arcs that may be added: an edge list 'u v [cost]' or 'u v {...}', a CSV with "
                        "source,target columns, or JSON (default: every arc not in the graph). For an undirected "
                        "graph (or --undirected) with r-robust or rs-robust the repair adds edges: each line names "
                        "an edge {u, v}, which adds both arcs and costs once")
    p.add_argument("--cost", metavar="ATTR",
                   help="weight the candidate arcs by this attribute of the candidates file (the third column of "
                        "an edge list); the goal is then the least total cost")
    p.add_argument("--method", default="auto", choices=["auto", "exact", "order", "greedy"],
                   help="auto (default): exact, except greedy for strong/tlf above 40 followers; order: the order "
                        "MILP (strong/tlf); greedy: an upper bound with a proved lower bound (strong/tlf)")
    p.add_argument("--master", default="auto", choices=["auto", "sat", "highs", "cbc"],
                   help="solver of the exact search (default: SAT for integer costs, else HiGHS)")
    p.add_argument("--leader-cost", type=float, metavar="COST",
                   help="strong/tlf: also allow new leaders at this cost each (the cheapest mix of leaders and arcs)")
    p.add_argument("--leader-candidates", metavar="LIST", help="nodes that may become leaders (default: all)")
    p.add_argument("--time-limit", type=time_limit, metavar="SECONDS",
                   help="give the best repair found so far, with a proved lower bound, after this long")
    p.add_argument("--json", action="store_true", help="print one JSON object and nothing else")
    p.add_argument("--replay", action="store_true",
                   help="replay the original counterexample as a W-MSR attack, before and after the repair "
                        "(JSON gets the key 'replay')")
    add_replay_arguments(p, plot=False)
    add_report_arguments(p)



def _parse(args: argparse.Namespace, D: Any, leaders: Any) -> dict[str, Any]:
    kind = PROPERTIES[args.property]
    given = property_flags(args)
    for key, value in given.items():
        if value is not None and key not in kind.parameters:
            warn(f"{PARAMS[key].flag} is ignored for --property {args.property}")
            given[key] = None
    if "leaders" in kind.parameters:
        if leaders is None:
            raise InvalidParameter(f"property {args.property} needs leaders: give --leaders, "
                                   "or mark nodes with the boolean attribute 'leader' in the file")
    else:
        if args.leaders is not None:
            warn(f"--leaders is ignored for property {args.property}")
        leaders = None
        for flag in ("leader_cost", "leader_candidates"):
            if getattr(args, flag) is not None:
                raise InvalidParameter(f"--{flag.replace('_', '-')} applies to strong and tlf, not {args.property}")
    if args.leader_candidates is not None and args.leader_cost is None:
        raise InvalidParameter("--leader-candidates needs --leader-cost")
    if args.cost is not None and args.candidates is None:
        raise InvalidParameter("--cost needs --candidates (the file that holds the costs)")
    return {"leaders": leaders, **given}


def run(args: argparse.Namespace, argv: list[str]) -> int:
    from ..repair import read_candidates, repair
    from ..repair.replay import replay_repair

    loaded, leaders = load_from_args(args)
    check_report_target(args)  # refuse an occupied --report directory before the search, not after
    if args.steps < 1:
        raise InvalidParameter(f"--steps must be >= 1, got {args.steps}")
    D = loaded.digraph
    with about_file(loaded.path):
        options = _parse(args, D, leaders)
        leader_candidates = (parse_labels(D, args.leader_candidates, "--leader-candidates")
                             if args.leader_candidates is not None else None)
    candidates = read_candidates(args.candidates, D, args.cost) if args.candidates is not None else None
    if candidates is not None:
        for note in candidates.notes:
            warn(f"{args.candidates}: {note}")
    with about_file(loaded.path):
        result: Repair = repair(D, args.property, **options, candidates=candidates, time_limit=args.time_limit,
                                method=args.method, master=args.master, leader_cost=args.leader_cost,
                                leader_candidates=leader_candidates)
    result = stamp(result, args, loaded, argv)
    data = result.to_dict()
    if args.replay:
        if result.after is None or result.status == "impossible" or data["before"]["verdict"] != "fails":
            warn("--replay: nothing to replay (the replay needs a failing original graph and a repair)")
        else:
            repaired = result.apply(D)
            new = D.indices(result.leaders_added or [])
            from ..result import Result

            data["replay"] = replay_repair(D, Result.from_dict(data["before"]), repaired, new_leaders=new,
                                           steps=args.steps, seed=args.seed)
    write_cli_report(args, data, D)
    if args.json:
        emit_json(data)
    else:
        write_text(text_of(format_repair(data)))
        if "replay" in data:
            write_text(format_repair_replay(data["replay"]))
    return EXIT_STATUS[result.status]
