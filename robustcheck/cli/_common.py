"""Shared pieces of the command line: argument types, output, error handling.

Conventions: results go to stdout, warnings and progress to stderr, and
``--json`` prints exactly one JSON object on stdout. Every expected error is
one line on stderr and exit status 2.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import shlex
import sys
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from typing import Any, TypeVar

from ..errors import EngineUnavailable, InvalidParameter

# The escaping of labels and file names lives below the command line (robustcheck/text.py), so
# library results print the same words as the commands; re-exported here for every command.
from ..text import printable, printable_set, printable_text

__all__ = ["ArgumentParser", "add_graph_arguments", "add_quiet_argument", "load_from_args", "emit_json", "warn",
           "hint", "Text", "text_lines", "text_of", "write_text", "say", "printable", "printable_set", "printable_text",
           "command_line", "parse_labels", "time_limit", "workers", "dask_address", "delimiter",
           "about_file", "stamp", "add_property_arguments", "property_flags", "check_property_flags"]

T = TypeVar("T")


class Text(str):
    """Text output assembled by :func:`text_lines`, every line of it made printable.

    :func:`write_text`, the command line's one writer of text, takes nothing
    else, so no line reaches a terminal without :func:`printable`: a label
    with ESC, BEL, NUL, CR or LF in it shows those as escapes and cannot
    start a line of its own (a fake ``verdict: HOLDS``). A ``Text`` joined to
    another string is a plain ``str`` again, and refused.
    """

    __slots__ = ()


def text_lines(lines: Iterable[object]) -> Text:
    """The one way the command line's text is assembled: each item is one line, through :func:`printable`.

    A line break inside an item is escaped like any other control
    character; the only line feeds in the result are the ones written here.

    >>> text_lines(["verdict: FAILS", "label a\\nverdict: HOLDS"])
    'verdict: FAILS\\nlabel a\\\\x0averdict: HOLDS\\n'
    """
    return Text("".join(printable(line) + "\n" for line in lines))


def text_of(text: str) -> Text:
    """The ``Text`` of a renderer below the command line (``robustcheck.text``, ``format_repair``,
    ``format_design``): its lines, each through :func:`printable` once more (a no-op on text that
    those renderers already escaped line by line)."""
    return text_lines(text[:-1].split("\n") if text.endswith("\n") else text.split("\n"))


def write_text(*texts: Text, err: bool = False) -> None:
    """Write ``texts`` (from :func:`text_lines`) to stdout, or to stderr with ``err``.

    Raises TypeError for a plain ``str``: text output must be built line by
    line with :func:`text_lines` (or written with :func:`say`).
    """
    stream = sys.stderr if err else sys.stdout
    for text in texts:
        if not isinstance(text, Text):
            raise TypeError("write_text takes the Text of text_lines(...), not a plain string")
        stream.write(text)


def say(*lines: object, err: bool = False) -> None:
    """Write each of ``lines`` as one line of text output (stdout; stderr with ``err``)."""
    write_text(text_lines(lines), err=err)


class ArgumentParser(argparse.ArgumentParser):
    """argparse with a one-line error and exit status 2.

    With ``--json`` among the arguments a usage error also prints the
    ``{"error": ..., "exit": 2}`` object, so a caller that asked for JSON
    always gets exactly one JSON object on stdout.
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._arguments: list[str] = []

    def parse_known_args(self, args=None, namespace=None):
        # Remember what this parser (or subparser) was given, for error().
        self._arguments = list(sys.argv[1:] if args is None else args)
        return super().parse_known_args(args, namespace)

    def error(self, message: str) -> None:  # type: ignore[override]
        problem = f"{printable(message)} (see {self.prog} --help)"
        if "--json" in self._arguments:
            # Same shape as the error object of robustcheck.cli.main.
            emit_json({"error": problem, "exit": 2})
        say(f"{self.prog}: error: {problem}", err=True)
        self.exit(2)


def warn(message: str) -> None:
    say(f"robustcheck: warning: {message}", err=True)


def emit_json(obj: Any) -> None:
    json.dump(obj, sys.stdout, indent=2, default=str)
    sys.stdout.write("\n")


def command_line(argv: list[str]) -> str:
    return "robustcheck " + " ".join(shlex.quote(a) for a in argv)


def time_limit(text: str) -> float | None:
    """--time-limit: positive seconds; :func:`~robustcheck.engines.base.check_time_limit` decides (beyond
    MAX_TIME_LIMIT_S, ``inf`` included, it is no limit: None)."""
    from ..engines.base import check_time_limit

    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"time limit must be a number of seconds, got {text!r}") from None
    try:
        return check_time_limit(value, "time limit", positive=True)
    except InvalidParameter as error:
        raise argparse.ArgumentTypeError(str(error).replace(repr(value), repr(text))) from None


def workers(text: str) -> int:
    """--workers: a whole number of at least 1, capped (with a warning) at the cores this process may use."""
    from ..executor import worker_count

    try:
        value = int(text)
        count = worker_count(value)
    except (ValueError, InvalidParameter):
        raise argparse.ArgumentTypeError(f"workers must be a whole number of at least 1, got {text!r}") from None
    if count < value:
        warn(f"--workers {value} is more than the {count} cores this process may use: using {count}")
    return count


def dask_address(text: str) -> str:
    """--dask: a scheduler address (:func:`robustcheck.executor.check_dask_address`)."""
    from ..executor import check_dask_address

    try:
        return check_dask_address(text)
    except InvalidParameter as error:
        raise argparse.ArgumentTypeError(str(error)) from None


#: Names a shell user can type for delimiters that are awkward to quote.
DELIMITER_NAMES = {"tab": "\t", "\\t": "\t", "space": " ", "comma": ",", "semicolon": ";"}


def delimiter(text: str) -> str:
    """The --delimiter argument: one character, or ``tab`` / ``\\t`` / ``space`` / ``comma`` / ``semicolon``."""
    value = DELIMITER_NAMES.get(text.lower() if len(text) > 1 else text, text)
    if len(value) != 1:
        raise argparse.ArgumentTypeError(f"a delimiter is one character (or tab, space, comma, semicolon), got {text!r}")
    if value in "#\n\r\"":
        raise argparse.ArgumentTypeError(f"{value!r} cannot be a delimiter (it is a comment, line end or quote)")
    return value


def add_quiet_argument(parser: argparse.ArgumentParser) -> None:
    """--quiet: no progress bars and no hints on stderr (warnings and errors are still printed)."""
    parser.add_argument("-q", "--quiet", action="store_true",
                        help="no progress bar and no hints on stderr (warnings and errors still appear)")


def add_graph_arguments(parser: argparse.ArgumentParser, leaders: bool = True) -> None:
    """GRAPH, --format, --undirected, --delimiter, --quiet (and --leaders, --leaders-file)."""
    from ..io import FORMATS

    parser.add_argument("graph", metavar="GRAPH", help="graph file (format from the extension, or --format)")
    parser.add_argument("--format", choices=sorted(FORMATS), help="file format, overriding the extension")
    parser.add_argument("--undirected", action="store_true",
                        help="read an edge list, adjacency list or CSV file as undirected (each line adds both "
                             "directions); without it the line 'u v' is the one arc u -> v")
    parser.add_argument("--delimiter", type=delimiter, metavar="CHAR",
                        help="separator of an edge list, adjacency list or CSV file (default: runs of whitespace; "
                             "',' for CSV; tab for .tsv), e.g. ';' or tab, so that labels may contain spaces")
    headers = parser.add_mutually_exclusive_group()
    headers.add_argument("--header", dest="header", action="store_const", const=True, default=None,
                         help="an edge list's first non-comment line is a header: skip it (default: skipped only "
                              "when its two labels are not integers and every other line's are, with a warning)")
    headers.add_argument("--no-header", dest="header", action="store_const", const=False,
                         help="read an edge list's first line as an edge, even if it looks like a header")
    if leaders:
        group = parser.add_mutually_exclusive_group()
        group.add_argument("--leaders", metavar="LIST",
                           help="leader labels, comma-separated; integer ranges such as 22..28; a label with commas "
                                'in double quotes, e.g. \'"(0, 0)","(1, 1)"\'; \'\' is the empty set '
                                "(default: nodes whose boolean attribute 'leader' is true)")
        group.add_argument("--leaders-file", metavar="FILE",
                           help="leader labels, one per line, taken literally (an empty file is the empty set)")
    add_quiet_argument(parser)


def parse_labels(D, text: str, what: str) -> list:
    """Resolve a comma-separated label list (ranges a..b, quoted "labels") against D's labels."""
    from .labels import parse_node_list

    return parse_node_list(D, text, what)


def hint(args: argparse.Namespace, message: str) -> None:
    """A hint on stderr, in text mode only: never with --json or --quiet."""
    if not getattr(args, "json", False) and not getattr(args, "quiet", False):
        say(f"robustcheck: hint: {message}", err=True)


def load_from_args(args: argparse.Namespace):
    """Load the graph named on the command line, printing loader warnings (and hints) to stderr.

    Returns (loaded, leaders) where leaders is a label list or None: from
    --leaders, --leaders-file, or the file's ``leader`` attribute.
    """
    from ..io import load_graph
    from ..io.reader import direction_hint

    loaded = load_graph(args.graph, args.format, undirected=args.undirected,
                        delimiter=getattr(args, "delimiter", None), header=getattr(args, "header", None))
    for message in loaded.warnings:
        warn(message)
    if not getattr(args, "json", False) and not getattr(args, "quiet", False):
        for message in loaded.notes:  # how the reader chose (a header line): silenced like the hints
            warn(message)
    direction = None if args.undirected else direction_hint(loaded)
    if direction is not None:
        hint(args, direction)
    leaders = None
    if getattr(args, "leaders", None) is not None:
        with about_file(loaded.path):
            leaders = parse_labels(loaded.digraph, args.leaders, "--leaders")
    elif getattr(args, "leaders_file", None) is not None:
        from .labels import read_node_file

        with about_file(loaded.path):
            leaders = read_node_file(loaded.digraph, args.leaders_file)
    elif loaded.leaders is not None:
        leaders = list(loaded.leaders)
    return loaded, leaders


@contextmanager
def about_file(path: str) -> Iterator[None]:
    """Prefix the graph file's name to parameter and engine errors raised inside.

    Whether r, s, F, a label or an engine is acceptable depends on the file
    (its n, its labels), so the one-line error names the file.
    """
    try:
        yield
    except (InvalidParameter, EngineUnavailable) as error:
        if str(error).startswith(f"{path}: "):
            raise
        raise type(error)(f"{path}: {error}") from None


def stamp(output: T, args: argparse.Namespace, loaded: Any, argv: list[str]) -> T:
    """Record where the graph came from, and the reproducing command, on a command's output.

    The one writer of the source record: ``graph`` gains ``file``,
    ``format`` and ``undirected`` (whether ``--undirected`` was given, so
    that ``report`` and ``replay`` reload the file the same way; and
    ``delimiter`` when ``--delimiter`` was given, ``header`` when
    ``--header`` or ``--no-header`` was), and
    ``command`` is set. ``output`` is a result dataclass with ``graph`` and
    ``command`` fields, or a JSON dict with a ``graph`` object.
    """
    source = {"file": loaded.path, "format": loaded.format, "undirected": bool(getattr(args, "undirected", False))}
    if getattr(args, "delimiter", None) is not None:  # only when given, so older readers see what they know
        source["delimiter"] = args.delimiter
    if getattr(args, "header", None) is not None:  # --header / --no-header, so report and replay read it alike
        source["header"] = args.header
    command = command_line(argv)
    if isinstance(output, dict):
        output["graph"] = {**output.get("graph", {}), **source}
        output["command"] = command
        return output
    if dataclasses.is_dataclass(output) and not isinstance(output, type):
        graph = {**getattr(output, "graph"), **source}  # noqa: B009 (T is any result dataclass)
        return dataclasses.replace(output, graph=graph, command=command)
    raise TypeError(f"cannot stamp a {type(output).__name__}")


def add_property_arguments(p: argparse.ArgumentParser, names: list[str], help: str) -> None:
    """``--property`` (one of ``names``) and the flags of the parameters those properties take (``-r``, ``-s``,
    ``-F``, ``--set``), all from the property types' spec (:data:`robustcheck.properties.PARAMS`); the
    leaders come from :func:`add_graph_arguments`."""
    from ..properties import PARAMS, PROPERTIES

    p.add_argument("--property", required=True, choices=names, help=help)
    for param in PARAMS.values():
        users = [name for name in names if param.name in PROPERTIES[name].parameters]
        if param.name == "leaders" or not users:
            continue
        extra: dict[str, Any] = {"type": int} if param.kind == "int" else {"metavar": "LIST"}
        p.add_argument(param.flag, dest=param.dest, help=param.help.format(users=", ".join(users)), **extra)


def property_flags(args: argparse.Namespace) -> dict[str, Any]:
    """The integer parameters given on the command line, by the API's names (None where not given)."""
    from ..properties import PARAMS

    return {p.name: getattr(args, p.dest, None) for p in PARAMS.values() if p.kind == "int"}


def check_property_flags(args: argparse.Namespace) -> None:
    """Refuse a missing or superfluous parameter flag of ``--property``, naming the flag (not the leaders:
    each command handles those itself)."""
    from ..properties import PARAMS, PROPERTIES

    parameters = PROPERTIES[args.property].parameters
    flags = {p.name: p.flag for p in PARAMS.values() if p.name != "leaders" and hasattr(args, p.dest)}
    given = {name: getattr(args, PARAMS[name].dest) for name in flags}
    takes = ", ".join(PARAMS[k].flag for k in parameters)
    # A flag that does not apply is named first: "-F 1" on r-robust is a wrong flag, not a missing -r.
    extra = [flag for key, flag in flags.items() if key not in parameters and given[key] is not None]
    if extra:
        raise InvalidParameter(f"property {args.property} does not take {' or '.join(extra)}; it takes {takes}")
    for key, flag in flags.items():
        if key in parameters and given[key] is None:
            raise InvalidParameter(f"property {args.property} needs {flag} ({key})")
