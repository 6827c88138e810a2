"""``robustcheck measure``: r(D), s*(r(D)), F_total, F_local (and leader values), anytime."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from ..api import measure
from ..api.core import certified_measurement, prepare_certify
from ..api.measurement import MEASURED
from ..engines import ENGINE_NAMES
from ..errors import Interrupted, InvalidParameter
from ..properties import make_property
from ..result import Measurement
from ._common import (
    about_file,
    add_graph_arguments,
    emit_json,
    load_from_args,
    say,
    stamp,
    time_limit,
    warn,
    write_text,
)
from .progress import progress_for
from .report import add_report_arguments, check_report_target, write_cli_report
from .text import format_measurement


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("measure", help="compute r(D), s*(r(D)), F_total and F_local with witnesses",
                       description="Measure the robustness of a graph. Each value comes with the counterexample "
                                   "one level up; with a time limit, the bounds proved when it runs out (cheap "
                                   "bounds first, then proofs from the bottom up and counterexamples from the top "
                                   "down, the time split between the quantities). "
                                   "Exit status: 0 all values exact, 3 some value only bounded (limit), 2 error.")
    add_graph_arguments(p)
    p.add_argument("--engine", default="auto", choices=list(ENGINE_NAMES), help="search engine (default: auto)")
    p.add_argument("--time-limit", type=time_limit, metavar="SECONDS", help="report bounds after this long")
    p.add_argument("--only", metavar="LIST",
                   help=f"compute only these quantities, comma-separated, from {','.join(MEASURED)} "
                        "(s and F_local need r, which is then searched but not shown)")
    p.add_argument("--json", action="store_true", help="print one JSON object and nothing else")
    p.add_argument("--certify", metavar="DIR", help="certify the lower bounds of r(D) and s*(r(D)) by DRAT proofs "
                   "written into DIR and checked by dratify (and drat-trim where on PATH); needs the certify extra")
    p.add_argument("--certify-time-limit", type=time_limit, metavar="SECONDS",
                   help="give up each certification after this long ('certified: no'); the values stand")
    p.add_argument("--progress", action="store_true",
                   help="draw the progress line (current bounds) even when stderr is not a terminal; --quiet hides it")
    add_report_arguments(p)


def _bounds_text(state: dict[str, Any]) -> str:
    """``r 3..5  s 1  F_total 1..2  [activity]``: the live text after the progress counter.

    No time of its own: the counter already shows tqdm's elapsed time, the one clock of the line.
    """
    bounds = "  ".join(f"{name} {lo}" if lo == hi else f"{name} {lo}..{hi}"
                       for name, (lo, hi) in state["bounds"].items())
    return f"{bounds}  [{state['activity']}]"


def run(args: argparse.Namespace, argv: list[str]) -> int:
    loaded, leaders = load_from_args(args)
    check_report_target(args)  # refuse an occupied --report directory before the search, not after
    only = args.only.split(",") if args.only is not None else None
    if only is not None and args.report is not None and "r" not in [name.strip() for name in only]:
        raise InvalidParameter("--report needs r among the --only quantities")
    if only is not None and leaders is None:  # the library's message names no flag; this one does
        needs = [name.strip() for name in only if name.strip() in ("strong_r", "tlf_F")]
        if needs:
            raise InvalidParameter(f"--only {needs[0]} needs leaders: give --leaders, or mark nodes with the "
                                   "boolean attribute 'leader' in the file")
    D = loaded.digraph
    if args.certify is not None:
        prepare_certify(make_property(D, "r-robust", r=0), args.certify)
    with progress_for(args, "measure", unit="step") as bar:
        last = {"activity": None}

        def shown(state: dict[str, Any]) -> None:
            if state["activity"] != last["activity"]:  # one step per decision begun
                last["activity"] = state["activity"]
                bar.update()
            bar.status(_bounds_text(state))

        try:
            with about_file(loaded.path):
                result = measure(D, engine=args.engine, time_limit=args.time_limit, leaders=leaders, only=only,
                                 progress=shown)
        except Interrupted as stop:  # Ctrl-C: print what was proved, marked as interrupted
            assert isinstance(stop.partial, Measurement)
            result = stop.partial
    if args.certify is not None and not result.interrupted:
        result = certified_measurement(D, result, args.certify, args.certify_time_limit, Path(loaded.path).stem)
        for bound in result.values.values():
            if bound.certification is not None and bound.certification.get("note"):
                warn(str(bound.certification["note"]))
    result = stamp(result, args, loaded, argv)
    if result.interrupted:
        say("robustcheck: interrupted; the bounds proved by then follow", err=True)
    else:  # an interrupted search has no report (it would read as the answer)
        write_cli_report(args, result.to_dict(), D)
    if args.json:
        emit_json(result.to_dict())
    else:
        write_text(format_measurement(result))
    if result.interrupted:
        return 130
    # 3, as for verify, when a limit left any value as bounds only.
    return 0 if all(b.exact for b in result.values.values()) else 3
