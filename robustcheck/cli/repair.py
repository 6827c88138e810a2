"""``robustcheck repair``: the fewest (or cheapest) arcs that give a graph a robustness property, with proofs."""

from __future__ import annotations

import argparse
from typing import Any

from ..errors import InvalidParameter
from ..properties import PROPERTIES
from ..repair.result import EXIT_STATUS, STATUSES, Repair
from ._common import (
    Text,
    about_file,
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
from .replay import add_replay_arguments
from .report import add_report_arguments, check_report_target, write_cli_report

__all__ = ["add_parser", "run", "format_repair", "EXIT_STATUS"]

REPAIRABLE = ("r-robust", "rs-robust", "strong", "tlf")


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
    p.add_argument("--property", required=True, choices=REPAIRABLE, help="the property to achieve")
    p.add_argument("-r", type=int, help="r (r-robust, rs-robust, strong)")
    p.add_argument("-s", type=int, help="s (rs-robust)")
    p.add_argument("-F", type=int, help="F (tlf)")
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



def _cost(value: Any) -> str:
    return "—" if value is None else f"{value:g}" if isinstance(value, float) else str(value)


def _certificate(cert: Any) -> str:
    if isinstance(cert, dict):
        return "; ".join(f"{key} = {printable_set(value)}" for key, value in cert.items())
    return str(cert)


def format_repair(data: dict[str, Any]) -> Text:
    """The text report of a repair (the JSON object of ``repair --json``)."""
    g = data["graph"]
    weighted = data["candidates"].get("weighted") or "leader costs" in data["candidates"]
    undirected = bool(data.get("undirected"))
    kind = "edges" if undirected else "arcs"
    lines = [
        f"graph: {g.get('file', '<memory>')} ({g['nodes']} nodes, {g['edges']} edges, "
        f"{'directed' if g['directed'] else 'undirected'})",
        f"goal: {'cheapest' if weighted else 'fewest'} {kind} making the graph {data['description']}"
        + (" (each edge adds both arcs and costs once)" if undirected else ""),
        f"candidates: {data['candidates'].get('given')}"
        + (f" from {data['candidates']['file']}" if data["candidates"].get("file") else ""),
    ]
    before = data["before"]
    line = f"before: {before['verdict'].upper()} (engine {before['engine']})"
    if before["verdict"] == "fails":
        line += f": counterexample {_certificate(before['certificate'])}"
    lines.append(line)
    status = data["status"]
    seconds = f"{data['seconds']:.3f} s"
    if status == "impossible":
        lines.append(f"status: IMPOSSIBLE  no allowed set of {kind} works ({seconds})")
        lines.append(f"reason: {data['reason']}")
        if data.get("counterexample"):
            lines.append(f"surviving counterexample: {_certificate(data['counterexample'])}")
        return text_lines(lines)
    if status == "optimal":
        lines.append(f"status: OPTIMAL  minimum {'cost' if weighted else 'number of ' + kind} {_cost(data['cost'])}  "
                     f"({data['method']}, {seconds})")
    elif status == "upper-bound":
        lines.append(f"status: UPPER BOUND ONLY  a repair of cost {_cost(data['cost'])}; the minimum is at least "
                     f"{_cost(data['lower'])}  ({data['method']}, {seconds})")
    else:
        shown = "" if data["upper"] is None else f" and {_cost(data['upper'])}"
        lines.append(f"status: UNKNOWN  the minimum is between {_cost(data['lower'])}{shown}  (limit reached: "
                     f"optimality unknown; {data['method']}, {seconds})")
    if data["arcs"] is not None:
        lines.append(f"{kind} added ({len(data['arcs'])}):")
        joint = "--" if undirected else "->"
        for arc in data["arcs"]:
            cost = f"  (cost {_cost(arc['cost'])})" if weighted else ""
            lines.append(f"  {printable(arc['source'])} {joint} {printable(arc['target'])}{cost}")
    if data.get("leaders_added"):
        lines.append(f"leaders added: {printable_set(data['leaders_added'])}")
    proof = data["proof"]
    lines.append(f"lower bound {_cost(data['lower'])}: {proof.get('lower bound')}"
                 + ("" if data["exact"] or status == "optimal" else " (the greedy's repair is an upper bound only)"))
    if proof.get("upper bound"):
        lines.append(f"upper bound {_cost(data['upper'])}: {proof['upper bound']}")
    after = data.get("after")
    if after is not None:
        line = f"after: {after['verdict'].upper()} (engine {after['engine']})"
        if isinstance(after.get("certificate"), dict) and "order" in after["certificate"]:
            order = after["certificate"]["order"]
            shown = ", ".join(str(x) for x in order[:30]) + (", ..." if len(order) > 30 else "")
            line += f": order certificate [{shown}]"
        lines.append(line)
    return text_lines(lines)


def format_replay(replayed: dict[str, Any]) -> Text:
    before, after = replayed["before"], replayed["after"]
    return text_lines([
        f"replay: {before['attack']}",
        f"  before the repair: {'FAILURE SHOWN' if before['failure_shown'] else 'failure not shown'}: "
        f"{before['failure']}",
        f"  after the repair: {'ATTACK DEFEATED' if after['attack_defeated'] else 'attack not defeated'}: "
        f"{after['statement']}",
    ])


def _parse(args: argparse.Namespace, D: Any, leaders: Any) -> dict[str, Any]:
    kind = PROPERTIES[args.property]
    given = {"r": args.r, "s": args.s, "F": args.F}
    for key, value in given.items():
        if value is not None and key not in kind.parameters:
            warn(f"-{key} is ignored for --property {args.property}")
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
        write_text(format_repair(data))
        if "replay" in data:
            write_text(format_replay(data["replay"]))
    return EXIT_STATUS[result.status]
