"""``robustcheck sweep theorem3|theorem4``: check the paper's circulant theorems against an exact engine.

Exit status: 0 when no configuration contradicts the theorem and every one
was decided; 1 when one contradicts it (printed with its counterexample);
3 when none contradicts it but some stayed undecided; 2 on a usage error.
"""

from __future__ import annotations

import argparse
import json
import os
from typing import Any

from ..errors import InvalidParameter, OutputError
from ..files import check_file_target, write_file
from ._common import command_line, emit_json, printable, say, warn
from .progress import progress_for
from .regress import add_executor_arguments

__all__ = ["add_parser", "run", "parse_range"]


#: The largest n or F a sweep takes: every value is checked against it before a range is expanded.
MAX_VALUE = 100_000


def parse_range(text: str) -> list[int]:
    """``3..40`` or ``0,1,3`` or ``5`` -> a sorted list of integers, each in 0..:data:`MAX_VALUE`.

    Every bound is checked before a range is expanded, so ``0..1000000000``
    is an error, not a list of a billion numbers.
    """
    pieces: list[tuple[int, int]] = []
    try:
        for token in text.split(","):
            low, sep, high = token.strip().partition("..")
            if len(low) > 12 or len(high) > 12:  # longer than any allowed value: no int() of a huge string
                raise ValueError
            pieces.append((int(low), int(high)) if sep else (int(low), int(low)))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a range such as 3..40 or a list such as 0,1,3, got {text[:40]!r}") from None
    for first, last in pieces:
        if not 0 <= first <= MAX_VALUE or not 0 <= last <= MAX_VALUE:
            raise argparse.ArgumentTypeError(f"values must lie between 0 and {MAX_VALUE:,}, got {text[:40]!r}")
    values = {value for first, last in pieces for value in range(first, last + 1)}
    if not values:
        raise argparse.ArgumentTypeError(f"the range {text[:40]!r} is empty")
    return sorted(values)


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("sweep", help="check Theorem 3 / Theorem 4 of the paper on many circulant configurations",
                       description="Enumerate (small n) or sample (n, k, F, leader set) configurations of k-circulant "
                                   "digraphs (theorem3) or undirected circulants (theorem4), decide strong "
                                   "(2F+1)-robustness and TLF robustness exactly, and count where the window "
                                   "condition is not necessary. Writes a markdown report.")
    p.add_argument("theorem", choices=["theorem3", "theorem4"])
    p.add_argument("--n", type=parse_range, required=True, metavar="RANGE",
                   help=f"numbers of agents, e.g. 3..40 (at most {MAX_VALUE:,})")
    p.add_argument("--F", type=parse_range, default=[0, 1, 2], metavar="RANGE",
                   help="values of F (default 0..2); only F with 2F+1 <= n are swept")
    p.add_argument("--samples", type=int, metavar="K",
                   help="for n above --enumerate-max, sample K leader sets per (n, k) (default: enumerate every n)")
    p.add_argument("--enumerate-max", type=int, default=10, metavar="N",
                   help="with --samples, still enumerate every leader set for n <= N (default 10)")
    p.add_argument("--seed", type=int, default=0, help="seed for the sampled leader sets (default 0)")
    p.add_argument("--report", metavar="FILE", help="markdown report (default reports/THEOREM.md; '-' for none)")
    p.add_argument("--force", action="store_true", help="replace an existing report")
    add_executor_arguments(p)
    p.add_argument("--json", action="store_true", help="print one JSON object and nothing else")


def run(args: argparse.Namespace, argv: list[str]) -> int:
    from ..catalogue.sweep import format_report, plan_tasks, run_sweep
    from ..executor import open_executor

    if args.samples is not None and args.samples < 1:
        raise InvalidParameter(f"--samples must be at least 1 (got {args.samples})")
    if args.samples is None and max(args.n) > 20:
        raise InvalidParameter(f"enumerating every leader set for n = {max(args.n)} is 2^n work per (n, k); "
                               "pass --samples K")
    report = args.report if args.report is not None else os.path.join("reports", f"{args.theorem}.md")
    if report != "-":
        check_file_target(report, args.force)
    tasks = plan_tasks(args.theorem, args.n, args.F, samples=args.samples, enumerate_max=args.enumerate_max,
                       seed=args.seed, engine=args.engine, time_limit=args.time_limit)
    enumerated = {}
    for n in sorted({task[1] for task in tasks}):
        sampled = args.samples is not None and n > args.enumerate_max
        enumerated[n] = f"{args.samples} sampled per k" if sampled else "all"
    with progress_for(args, f"sweep {args.theorem}", unit="task") as bar:
        with open_executor(args.workers, args.dask) as executor:
            result = run_sweep(args.theorem, tasks, executor, progress=bar)
    contradictions = result.problems("contradiction")
    unchecked = result.problems("unchecked")
    # The theorem's two parts, strong (2F+1)-robustness and TLF robustness: how often each held without its window.
    gap_counts = {name: sum(1 for prop, _ in result.problems("gap") if prop == name) for name in ("strong", "tlf")}
    status = 1 if contradictions else 3 if unchecked else 0
    if report != "-":
        try:
            write_file(report, format_report(result, command=command_line(argv), enumerated=enumerated),
                       force=args.force)
        except OutputError as error:  # the sweep's findings are still printed; the exit status is then 2
            from . import late_error

            late_error(args, error)
            report = "-"
    if args.json:
        emit_json({"command": command_line(argv), "exit": status, "configurations": len(result.rows),
                   "report": None if report == "-" else report,
                   "contradictions": [dict(row, property=name) for name, row in contradictions],
                   "gaps": gap_counts,
                   "unchecked": [dict(row, property=name) for name, row in unchecked[:20]],
                   "unchecked_count": len(unchecked)})
        return status
    _say_findings(args.theorem, result, contradictions, unchecked, gap_counts, report)
    if unchecked and not contradictions:
        warn("some configurations were not decided; raise --time-limit or use an engine that handles this size")
    return status


def _say_findings(theorem: str, result: Any, contradictions: list, unchecked: list, gap_counts: dict[str, int],
                  report: str) -> None:
    """The text of a sweep: each contradiction, the first unchecked configurations, and the totals."""
    for name, row in contradictions:
        say(f"CONTRADICTION {theorem} {name}: n={row['n']} k={row['k']} F={row['F']} leaders {row['leaders']} "
            f"window {row[name].get('P_L')} but the property fails; certificate {json.dumps(row[name]['certificate'])}")
    for name, row in unchecked[:10]:
        say(f"UNCHECKED {name}: n={row['n']} k={row['k']} F={row['F']} leaders {row['leaders']}: "
            f"{printable(row[name].get('message', row[name]['verdict']))}")
    if len(unchecked) > 10:
        say(f"... and {len(unchecked) - 10} more unchecked")
    say(f"{theorem}: {len(result.rows)} configurations (n, k, F, L); {len(contradictions)} contradictions, "
        f"{len(unchecked)} unchecked; robust without the window condition: strong {gap_counts['strong']}, "
        f"tlf {gap_counts['tlf']}" + (f"; report {printable(report)}" if report != "-" else ""))
