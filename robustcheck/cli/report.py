"""``robustcheck report``: turn a saved result (``verify --json`` or ``measure --json``) into a report."""

from __future__ import annotations

import argparse
import json
import os
import sys
from typing import Any

from ..errors import GraphInputError
from ._common import warn

__all__ = ["add_parser", "run", "add_report_arguments", "check_report_target", "write_cli_report"]


def add_parser(sub: argparse._SubParsersAction) -> None:
    from ..io import FORMATS

    p = sub.add_parser("report", help="write an HTML and Markdown report of a saved result",
                       description="Write DIR/report.html (self-contained, opens offline), DIR/report.md with its "
                                   "figures beside it, and DIR/result.json, from the JSON of 'verify --json' or "
                                   "'measure --json'. The graph is reloaded from the file the result names.")
    p.add_argument("result", metavar="RESULT.json", help="the saved result, or - to read it from stdin")
    p.add_argument("--out", required=True, metavar="DIR", help="directory to write the report into")
    p.add_argument("--force", action="store_true",
                   help="write into DIR even when it holds files robustcheck did not write "
                        "(only the report's own files are replaced)")
    p.add_argument("--graph", metavar="FILE", help="the graph file, instead of the one the result names")
    p.add_argument("--format", choices=sorted(FORMATS), help="format of --graph, overriding the extension")
    p.add_argument("--undirected", action="store_true", help="read --graph as undirected")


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
    """With ``--report DIR``, write the report of a result just computed and say where on stderr."""
    if getattr(args, "report", None) is None:
        return
    from ..report import write_report

    files = write_report(data, args.report, digraph, force=args.force)
    print(f"robustcheck: report written to {files.html}", file=sys.stderr)


def _read(args: argparse.Namespace) -> tuple[dict[str, Any], str | None]:
    from ..report.render import check_result, load_result

    if args.result != "-":
        return load_result(args.result), os.path.dirname(os.path.abspath(args.result))
    try:
        data = json.load(sys.stdin)
    except json.JSONDecodeError as error:
        raise GraphInputError("<stdin>", f"not JSON: {error.msg} at line {error.lineno}") from None
    check_result(data, "<stdin>")
    return data, None


def run(args: argparse.Namespace, argv: list[str]) -> int:
    from ..io import load_graph
    from ..report import load_result_graph, write_report

    data, base_dir = _read(args)
    if args.graph is not None:
        loaded = load_graph(args.graph, args.format, undirected=args.undirected)
        for message in loaded.warnings:
            warn(message)
        D = loaded.digraph
        if D.n != data["graph"]["nodes"]:
            raise GraphInputError(args.graph, f"has {D.n} nodes, but the result was computed on "
                                              f"{data['graph']['nodes']} nodes")
    else:
        D = load_result_graph(data, base_dir)
    files = write_report(data, args.out, D, force=args.force)
    print(f"robustcheck: report written to {files.html}", file=sys.stderr)
    sys.stdout.write("\n".join(str(files.directory / name) for name in files.names) + "\n")
    return 0
