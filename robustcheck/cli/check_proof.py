"""``robustcheck check-proof``: re-check the certificates of a saved result (docs/definitions.md, *Certified holds*).

Exit status: 0 when every statement of the result checked, 1 when one did
not (a rejected proof, a hash that differs, a ``holds`` with nothing to
check), 2 on bad input.
"""

from __future__ import annotations

import argparse
import os

from ..io import FORMATS
from ._common import emit_json, say, time_limit


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("check-proof", help="re-check the certificates of a saved result (DRAT proofs, orders)",
                       description="Re-derive the CNF from the graph, compare its SHA-256 and the proof's with the "
                                   "recorded ones, and re-run the proof checker; order certificates and "
                                   "counterexamples are re-checked by robustcheck.definitions. Exit status: 0 all "
                                   "certified, 1 not, 2 error.")
    p.add_argument("result", metavar="RESULT.json", help="a result of verify --json or measure --json (or - for stdin)")
    p.add_argument("--dir", metavar="DIR", help="where the proof files are (default: the result file's folder)")
    p.add_argument("--graph", metavar="FILE", help="the graph file, instead of the one the result names")
    p.add_argument("--format", choices=sorted(FORMATS), help="format of --graph, overriding the extension")
    p.add_argument("--undirected", action="store_true", help="read --graph as undirected")
    p.add_argument("--time-limit", type=time_limit, metavar="SECONDS", help="time limit of drat-trim, when it runs")
    p.add_argument("--json", action="store_true", help="print one JSON object and nothing else")


def run(args: argparse.Namespace, argv: list[str]) -> int:
    from ..certify.recheck import recheck
    from ..resultfile import load_result, load_result_graph
    from ._common import warn

    data = load_result(args.result)
    D = load_result_graph(data, args.result, graph=args.graph, format=args.format, undirected=args.undirected,
                          warn=warn)
    folder = args.dir if args.dir is not None else (
        os.path.dirname(os.path.abspath(args.result)) if args.result != "-" else ".")
    findings = recheck(data, D, folder, time_limit=args.time_limit)
    ok = bool(findings) and all(f.ok for f in findings)
    if args.json:
        emit_json({"certified": ok, "findings": [f.to_dict() for f in findings]})
    else:
        if not findings:
            say("nothing to check: the result holds no certified statement")
        for f in findings:
            say(f"{f.subject}: {f.how}")
        say("all certified" if ok else "NOT all certified")
    return 0 if ok else 1
