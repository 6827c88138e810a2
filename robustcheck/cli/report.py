"""``robustcheck report``: turn a saved result (``verify``, ``measure`` or ``repair --json``) into a report."""

from __future__ import annotations

import argparse
from typing import Any

from ..errors import InvalidParameter, OutputError
from ._common import say, time_limit, warn

__all__ = ["add_parser", "run", "add_report_arguments", "check_report_target", "write_cli_report"]


#: --time-limit's default: not given (None would mean "no limit").
NOT_GIVEN = object()


def add_parser(sub: argparse._SubParsersAction) -> None:
    from ..engines import ENGINE_NAMES
    from ..io import FORMATS

    p = sub.add_parser("report", help="write an HTML and Markdown report of a saved result",
                       description="Write DIR/report.html (self-contained, opens offline), DIR/report.md with its "
                                   "figures beside it, and DIR/result.json, from the JSON of 'verify --json', "
                                   "'measure --json' or 'repair --json'. The graph is the file the result names in "
                                   "the result file's "
                                   "folder, or --graph FILE; either way it must have the SHA-256 the result records. "
                                   "Every certificate is re-checked against it; what no certificate shows (a 'holds' "
                                   "found by exhaustion or a solver, a measured lower bound) is reported as claimed "
                                   "by the file, not re-proved here, unless --reprove decides it again.")
    p.add_argument("result", metavar="RESULT.json", help="the saved result, or - to read it from stdin")
    p.add_argument("--out", required=True, metavar="DIR", help="directory to write the report into")
    p.add_argument("--force", action="store_true",
                   help="write into DIR even when it holds files robustcheck did not write "
                        "(only the report's own files are replaced)")
    p.add_argument("--graph", metavar="FILE", help="the graph file, instead of the one the result names")
    p.add_argument("--format", choices=sorted(FORMATS), help="format of --graph, overriding the extension")
    p.add_argument("--undirected", action="store_true", help="read --graph as undirected")
    p.add_argument("--reprove", action="store_true",
                   help="decide again, with an engine, what the result claims without a certificate (a 'holds', "
                        "each measured value's lower bound); a claim the engine refutes is an error (exit 2)")
    p.add_argument("--time-limit", type=time_limit, metavar="SECONDS", default=NOT_GIVEN,
                   help=f"with --reprove: the time all the decisions may take together (default "
                        f"{REPROVE_TIME_LIMIT:g} s; 'inf': none); what is not decided by then stays 'claimed'")
    p.add_argument("--engine", default="auto", choices=list(ENGINE_NAMES),
                   help="with --reprove: the engine that decides (default: auto)")


#: How a warning names a claim, by its subject (a measured quantity is named with its side).
_CLAIM_SUBJECTS = {"verdict": "the verdict", "before": "the verdict before the repair",
                   "after": "the verdict after the repair", "cost": "the lower bound on the repair's cost",
                   "impossible": "the impossibility of the repair"}

#: Seconds that ``report --reprove`` spends on re-proving by default.
REPROVE_TIME_LIMIT = 60.0


def add_report_arguments(parser: argparse.ArgumentParser) -> None:
    """``--report DIR`` and ``--force`` for the commands that can write a report (verify, measure)."""
    parser.add_argument("--report", metavar="DIR",
                        help="also write DIR/report.html, DIR/report.md (with figures) and DIR/result.json")
    parser.add_argument("--force", action="store_true",
                        help="let --report write into a directory holding files robustcheck did not write")


def check_report_target(args: argparse.Namespace) -> None:
    """Refuse ``--report DIR`` up front when DIR may not be written (so no search is wasted)."""
    if getattr(args, "report", None) is not None:
        from ..report.render import check_target

        check_target(args.report, args.force)


def write_cli_report(args: argparse.Namespace, data: dict[str, Any], digraph) -> None:
    """With ``--report DIR``, write the report of a result just computed and say where on stderr.

    The result was computed by this run, so what it says is proved. A
    failure to write (the directory was checked before the search, but a
    disk can fill up or a directory vanish since) does not lose the answer:
    it is recorded with :func:`~robustcheck.cli.late_error`, the command
    prints its answer as usual, and the exit status is then 2.
    """
    if getattr(args, "report", None) is None:
        return
    from ..report import write_report
    from . import late_error

    try:
        files = write_report(data, args.report, digraph, force=args.force, proved=True)
    except OutputError as error:
        late_error(args, error)
        return
    say(f"robustcheck: report written to {files.html}", err=True)


def run(args: argparse.Namespace, argv: list[str]) -> int:
    from ..report import write_report
    from ..report.render import check_target
    from ..resultfile import STATUS_TEXT, assess, load_result, load_result_graph, reprove

    if not args.reprove and args.time_limit is not NOT_GIVEN:
        raise InvalidParameter("--time-limit applies only with --reprove")
    data = load_result(args.result)
    source = "<stdin>" if args.result == "-" else args.result
    D = load_result_graph(data, args.result, graph=args.graph, format=args.format, undirected=args.undirected,
                          warn=warn)
    check_target(args.out, args.force)  # before a re-proof that may take a while
    assessment = assess(data, D)
    if args.reprove:
        # --time-limit inf (or anything past MAX_TIME_LIMIT_S) is None: no limit, not the default
        limit = REPROVE_TIME_LIMIT if args.time_limit is NOT_GIVEN else args.time_limit
        assessment = reprove(data, D, assessment, time_limit=limit, engine=args.engine)
    files = write_report(data, args.out, D, force=args.force, assessment=assessment, proved=False)
    for claim in assessment.unproved:
        what = _CLAIM_SUBJECTS.get(claim.subject, f"{claim.subject}'s {claim.side} bound")
        hint = f" ({claim.note})" if claim.note else " (pass --reprove to decide it again)"
        warn(f"{source}: {what} is {STATUS_TEXT[claim.status]}: {claim.statement}{hint}")
    say(f"robustcheck: report written to {files.html}", err=True)
    say(*(files.directory / name for name in files.names))
    return 0
