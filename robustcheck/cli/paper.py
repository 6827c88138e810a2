"""``robustcheck paper``: regenerate the four simulations of the paper's Section 6."""

from __future__ import annotations

import argparse

from ._common import emit_json, say

__all__ = ["add_parser", "run"]


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "paper", help="reproduce the four Section 6 simulations of Usevitch & Panagou (ACC 2018)",
        description="Run the four simulations with fixed seeds and write fig1.png .. fig4.png, measurements.md, "
                    "measurements.json and MANIFEST.json into --out. Files that are this command's own unedited "
                    "output (recorded in MANIFEST.json) are regenerated; any other existing file of those names "
                    "is refused unless --force. Other files in the directory are never touched.")
    p.add_argument("--out", default="reports/paper", metavar="DIR", help="output directory (default reports/paper)")
    p.add_argument("--instances", metavar="DIR", help="directory of the paper instances (default instances/paper)")
    p.add_argument("--force", action="store_true", help="replace existing output files even if edited")
    p.add_argument("--json", action="store_true", help="print one JSON object and nothing else")


def run(args: argparse.Namespace, argv: list[str]) -> int:
    from ..simulate.paper import write_paper

    written = write_paper(args.out, force=args.force, directory=args.instances)
    if args.json:
        emit_json({"out": args.out, "files": written})
    else:
        for path in written:
            say(f"wrote {path}")
    return 0
