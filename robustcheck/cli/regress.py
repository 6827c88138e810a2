"""``robustcheck regress``: re-verify every expectation of an instance catalogue.

Exit status: 0 when every check passed; 1 on any mismatch (each is printed
with the instance, the expected and the found value and the certificate);
3 when nothing mismatched but a check stayed unknown (time limit) or could
not be checked (no engine, unreadable file); 2 on a usage error.
"""

from __future__ import annotations

import argparse
import json
import os

from ..engines import ENGINE_NAMES
from ..errors import InvalidParameter
from ._common import (
    Text,
    add_quiet_argument,
    command_line,
    dask_address,
    emit_json,
    printable,
    say,
    text_lines,
    time_limit,
    warn,
    workers,
    write_text,
)
from .progress import progress_for

__all__ = ["add_parser", "run", "format_table", "add_executor_arguments", "not_instances_note"]


def add_executor_arguments(p: argparse.ArgumentParser) -> None:
    """--workers, --dask, --engine, --time-limit, --progress, --quiet (shared with sweep)."""
    p.add_argument("--workers", type=workers, metavar="N",
                   help="local worker processes (default and at most: all cores)")
    p.add_argument("--dask", type=dask_address, metavar="ADDRESS", help="run the tasks on a dask.distributed scheduler, e.g. "
                                                      "tcp://host:8786 (robustcheck must be installed on the workers)")
    p.add_argument("--engine", default="auto", choices=list(ENGINE_NAMES),
                   help="engine for every check (default: auto, which falls back to naive for n <= 14 when no "
                        "faster exact engine supports the property)")
    p.add_argument("--time-limit", type=time_limit, metavar="SECONDS", help="per check; a check cut short is 'unknown'")
    p.add_argument("--progress", action="store_true", help="draw the progress bar even when stderr is not a terminal")
    add_quiet_argument(p)


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("regress", help="re-verify every expectation in an instance catalogue",
                       description="Re-check every expectation carried by the instance files (GraphML / node-link "
                                   "JSON with an 'expectations' graph attribute) under the given paths. Exit 0: all "
                                   "pass; 1: a mismatch; 3: a check was unknown or could not be checked.")
    p.add_argument("paths", nargs="+", metavar="PATH", help="instance files or directories (searched recursively)")
    add_executor_arguments(p)
    p.add_argument("--certify", type=int, metavar="MAX_NODES",
                   help="also certify every passing 'holds' check on graphs of at most MAX_NODES nodes (a DRAT proof "
                        "checked by dratify for r-robust and rs-robust, an order certificate for strong and tlf; the "
                        "proofs are checked in a temporary directory and not kept); needs the certify extra")
    p.add_argument("--json", action="store_true", help="print one JSON object and nothing else")


def _short(value, limit: int = 70) -> str:
    text = value if isinstance(value, str) else json.dumps(value, default=str)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def format_table(outcomes) -> Text:
    """The summary table: one row per check (and a column ``certified`` after ``--certify``)."""
    certified = any(getattr(o, "certified", None) is not None for o in outcomes)
    rows = [("status", "instance", "check", "expected", "found", "engine", "seconds") + (("certified",) if certified
                                                                                          else ())]
    for o in outcomes:
        found = "-" if o.found is None else _short(o.found, 12)
        extra = (_short(o.certified or "-", 60),) if certified else ()
        rows.append((o.status, o.instance, o.check, _short(o.expected, 12),
                     found, o.engine or "-", f"{o.seconds:.2f}", *extra))
    cells = [[printable(cell) for cell in row] for row in rows]
    widths = [max(len(row[c]) for row in cells) for c in range(len(cells[0]))]
    lines = ["  ".join(cell.ljust(width) for cell, width in zip(row, widths)).rstrip() for row in cells]
    return text_lines(lines)


def format_problems(outcomes) -> Text:
    lines = []
    for o in outcomes:
        if o.status == "mismatch" and o.found == "internal error":
            lines.append(f"MISMATCH {o.instance} [{o.id}] {o.check}: {o.message}")
        elif o.status == "mismatch":
            lines.append(f"MISMATCH {o.instance} [{o.id}] {o.check}: expected {o.expected}, found {o.found} "
                         f"(engine {o.engine}); certificate: {json.dumps(o.certificate, default=str)}")
        elif o.status in ("error", "unknown"):
            lines.append(f"{o.status.upper()} {o.instance} [{o.id}] {o.check}: {o.message}")
    return text_lines(lines)


def not_instances_note(paths: list[str], named: list[str]) -> tuple[list[str], str | None]:
    """What to say about graph files without expectations: (warnings, summary).

    A file named on the command line gets its own warning (the user meant it
    to be checked). Files found in folders get one summary line (None when
    there are none), with the count per folder: ``instances/bench/`` holds 25
    benchmark graphs, which the catalogue README says are not part of the
    catalogue.
    """
    explicit = {os.path.normpath(p) for p in named}
    warnings = [f"{path} has no 'expectations' attribute; it is a graph, not a catalogued instance"
                for path in paths if os.path.normpath(path) in explicit]
    found = [path for path in paths if os.path.normpath(path) not in explicit]
    if not found:
        return warnings, None
    if len(found) == 1:
        return warnings, f"{found[0]} has no 'expectations' attribute; it is a graph, not a catalogued instance"
    folders: dict[str, int] = {}
    for path in found:
        folder = os.path.dirname(path) + os.sep
        folders[folder] = folders.get(folder, 0) + 1
    where = ", ".join(f"{folder} ({count})" for folder, count in folders.items())
    return warnings, (f"skipped {len(found)} graph files without an 'expectations' attribute (graphs, not "
                      f"catalogued instances): {where}; --json lists them under not_instances")


def run(args: argparse.Namespace, argv: list[str]) -> int:
    from ..catalogue.regress import discover, exit_status, run_regression, summarise
    from ..executor import open_executor

    if args.certify is not None:
        from ..certify.prove import require_checker

        if args.certify < 0:
            raise InvalidParameter(f"--certify must be a number of nodes, at least 0 (got {args.certify})")
        require_checker()
    discovered = discover(*args.paths)
    warnings, summary = not_instances_note(discovered.plain_graphs, args.paths)
    for message in warnings:
        warn(message)
    if summary is not None and not args.quiet:
        say(f"robustcheck: note: {summary}", err=True)
    with progress_for(args, "regress", unit="check") as bar:
        with open_executor(args.workers, args.dask) as executor:
            outcomes = run_regression(discovered, executor, engine=args.engine, time_limit=args.time_limit,
                                      progress=bar, certify_up_to=args.certify)
    counts = summarise(outcomes)
    status = exit_status(outcomes)
    if args.json:
        emit_json({"command": command_line(argv), "exit": status, "counts": counts,
                   "instances": len({o.instance for o in outcomes}),
                   "not_instances": discovered.plain_graphs,
                   "checks": [o.to_dict() for o in outcomes]})
        return status
    write_text(format_table(outcomes), format_problems(outcomes))
    files = len({o.instance for o in outcomes})
    say(f"{len(outcomes)} checks in {files} files: {counts['pass']} pass, {counts['mismatch']} mismatch, "
        f"{counts['unknown']} unknown, {counts['error']} error")
    if args.certify is not None:
        done = sum(1 for o in outcomes if (o.certified or "").startswith("yes"))
        say(f"certified: {done} of the passing holds checks on graphs of at most {args.certify} nodes "
            f"({sum(1 for o in outcomes if o.certified is not None)} attempted)")
    return status
