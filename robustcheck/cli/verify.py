"""``robustcheck verify``: decide one property and print the verdict with its certificate."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..api import verify
from ..engines import ENGINE_NAMES
from ..errors import InvalidParameter
from ..properties import PROPERTIES
from ..result import EXIT_CODES
from ._common import (
    about_file,
    add_graph_arguments,
    add_property_arguments,
    check_property_flags,
    dask_address,
    emit_json,
    load_from_args,
    parse_labels,
    property_flags,
    stamp,
    time_limit,
    warn,
    workers,
    write_text,
)
from .progress import progress_for
from .replay import add_replay_arguments, check_replay_arguments, format_replay, replay_if_asked
from .report import add_report_arguments, check_report_target, write_cli_report
from .text import format_result


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("verify", help="decide a property of a graph file",
                       description="Decide a property. Exit status: 0 holds, 1 fails, 3 unknown (limit), 2 error.")
    add_graph_arguments(p)
    add_property_arguments(p, list(PROPERTIES), "the property to decide")
    p.add_argument("--engine", default="auto", choices=list(ENGINE_NAMES), help="search engine (default: auto)")
    p.add_argument("--time-limit", type=time_limit, metavar="SECONDS", help="give 'unknown' after this long")
    p.add_argument("--workers", type=workers, metavar="N", help="split the proof into independent cubes on N local "
                   "processes (at most the cores there are; engines pb and auto; needs the pb extra)")
    p.add_argument("--dask", type=dask_address, metavar="ADDRESS", help="split the proof into cubes on a dask.distributed scheduler, "
                   "e.g. tcp://host:8786 (robustcheck and the pb extra must be installed on the workers)")
    p.add_argument("--json", action="store_true", help="print one JSON object and nothing else")
    p.add_argument("--progress", action="store_true",
                   help="draw the progress line (elapsed time) even when stderr is not a terminal; --quiet hides it")
    p.add_argument("--replay", action="store_true", help="replay a 'fails' certificate as a W-MSR attack "
                   "(see robustcheck replay); JSON gets the key 'replay'")
    add_certify_arguments(p)
    add_replay_arguments(p)
    add_report_arguments(p)


def check_flags(args: argparse.Namespace) -> None:
    """Refuse a missing or superfluous -r, -s, -F or --set, naming the flag (leaders are handled in :func:`run`)."""
    check_property_flags(args)
    if args.workers is not None and args.workers < 1:
        raise InvalidParameter(f"--workers must be at least 1 (got {args.workers})")


def add_certify_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--certify", metavar="DIR", help="certify a 'holds': write the plain CNF and its DRAT proof into "
                   "DIR and check the proof with dratify (and drat-trim where on PATH); strong and tlf get an order "
                   "certificate. Needs the certify extra. Existing files are never replaced")
    p.add_argument("--certify-time-limit", type=time_limit, metavar="SECONDS",
                   help="give up certifying after this long ('certified: no'); the verdict stands")


def run(args: argparse.Namespace, argv: list[str]) -> int:
    loaded, leaders = load_from_args(args)
    check_report_target(args)  # refuse an occupied --report directory before the search, not after
    D = loaded.digraph
    check_replay_arguments(args)
    with about_file(loaded.path):
        check_flags(args)
        S = parse_labels(D, args.set, "--set") if args.set is not None else None
        if "leaders" not in PROPERTIES[args.property].parameters:
            given = "--leaders" if args.leaders is not None else "--leaders-file" if args.leaders_file else None
            if given:
                warn(f"{given} is ignored for property {args.property}")
            leaders = None
        elif leaders is None:
            raise InvalidParameter(f"property {args.property} needs leaders: give --leaders, "
                                   "or mark nodes with the boolean attribute 'leader' in the file")
        flags = property_flags(args)
        question = " ".join(f"{key} {value}" for key, value in flags.items() if value is not None)
        with progress_for(args, "verify", clock_only=True) as bar, \
                bar.ticking(f"{args.property} {question}  [engine {args.engine}]"):
            result = verify(D, args.property, **flags, S=S, leaders=leaders,
                            engine=args.engine, time_limit=args.time_limit, workers=args.workers, dask=args.dask,
                            certify=args.certify if args.certify is not None else False,
                            certify_time_limit=args.certify_time_limit, graph_name=Path(loaded.path).stem)
    if result.certification is not None and result.certification.get("note"):
        warn(str(result.certification["note"]))
    result = stamp(result, args, loaded, argv)
    replayed = replay_if_asked(args, D, result)
    data = result.to_dict() | ({"replay": replayed.to_dict()} if replayed is not None else {})
    write_cli_report(args, data, D)
    if args.json:
        emit_json(data)
    else:
        write_text(format_result(result, D))
        if replayed is not None:
            write_text(format_replay(replayed))
    return EXIT_CODES[result.verdict]
