"""The ``robustcheck`` command line.

Each command lives in its own module with ``add_parser(subparsers)`` and
``run(args, argv) -> int``; :data:`COMMANDS` lists them. Every expected error
(:class:`~robustcheck.errors.RobustcheckError`) becomes one line on stderr and
exit status 2; with ``--json`` an ``{"error": ...}`` object is also printed.

An output that fails to be written *after* the answer is known (the report
directory of ``verify --report`` filled up or vanished during the search) does
not lose the answer: the command prints it as usual (the verdict, or its JSON
object), records the error with :func:`late_error`, and :func:`main` then
prints the error's one line on stderr and exits with status 2, because what
was asked for was not all done. Ctrl-C gives "interrupted" and exit status 130
(with ``--json`` also an error object), whichever engine was running.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from typing import TYPE_CHECKING

from .._version import __version__
from ..errors import InternalError, RobustcheckError

if TYPE_CHECKING:
    from ._common import ArgumentParser

__all__ = ["main", "COMMANDS", "late_error"]

#: Command name -> module under robustcheck.cli.
COMMANDS = {
    "verify": "verify",
    "measure": "measure",
    "simulate": "simulate",
    "replay": "replay",
    "paper": "paper",
    "report": "report",
    "generate": "generate",
    "regress": "regress",
    "sweep": "sweep",
    "leaders": "leaders",
    "theorem": "theorem",
    "repair": "repair",
    "check-proof": "check_proof",
}


def build_parser(only: str | None = None) -> ArgumentParser:
    """The parser of every command, or with ``only`` of that command alone.

    A run of one command (``robustcheck verify ...``) builds only its parser, so it
    does not import the modules of the other eleven; ``--help`` and a mistyped
    command build them all.
    """
    from ._common import ArgumentParser

    parser = ArgumentParser(
        prog="robustcheck",
        description="Decide r-robustness, (r,s)-robustness, strong r-robustness and TLF robustness of a digraph, "
                    "with re-checked counterexamples.",
    )
    parser.add_argument("--version", action="version", version=f"robustcheck {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=ArgumentParser)
    sub.required = True
    for name, module in COMMANDS.items():
        if only is None or name == only:
            importlib.import_module(f"{__name__}.{module}").add_parser(sub)
    return parser


def _subparser(parser: ArgumentParser, command: str) -> ArgumentParser:
    """The parser of one command, for its own error messages."""
    for action in parser._subparsers._group_actions if parser._subparsers else ():
        if isinstance(action, argparse._SubParsersAction):
            return action.choices[command]
    return parser


def late_error(args: argparse.Namespace, error: RobustcheckError) -> None:
    """Record an error that came after the command's answer; :func:`main` reports it after the answer is out."""
    args.late_errors = [*getattr(args, "late_errors", []), error]


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    from ._common import emit_json, say

    if argv == ["--version"]:
        # Answered before any parser is built: the commands' modules (and numpy, which they load) are
        # not needed to name the version, which then takes about 0.1 s instead of 0.5 s.
        say(f"robustcheck {__version__}")
        return 0
    parser = build_parser(argv[0] if argv and argv[0] in COMMANDS else None)
    args, extras = parser.parse_known_args(argv)
    if extras:
        # argparse would blame the top-level parser; the arguments belong to the command.
        subparser = _subparser(parser, args.command)
        subparser.error(f"unrecognized arguments: {' '.join(extras)} (not an option of {subparser.prog})")
    module = importlib.import_module(f"{__name__}.{COMMANDS[args.command]}")
    try:
        status = module.run(args, argv)
        for error in getattr(args, "late_errors", []):
            say(f"robustcheck {args.command}: error: {error}", err=True)
            status = 2
        return status
    except InternalError as error:
        say(f"robustcheck: internal error (a bug, please report it): {error}", err=True)
        return 70
    except RobustcheckError as error:
        say(f"robustcheck {args.command}: error: {error}", err=True)
        if getattr(args, "json", False):
            emit_json({"error": str(error), "exit": 2})
        return 2
    except KeyboardInterrupt:
        say("robustcheck: interrupted", err=True)
        if getattr(args, "json", False):
            emit_json({"error": "interrupted", "exit": 130})
        return 130
    except BrokenPipeError:
        # The reader (e.g. `| head`) went away: stop quietly, as Unix tools do.
        # Point stdout at /dev/null so the interpreter's final flush cannot fail.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 141
