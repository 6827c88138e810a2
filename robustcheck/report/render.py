"""Render a result or a measurement as report.html, report.md and result.json.

:func:`render_report` is pure: it returns file names and their bytes.
:func:`write_report` puts them in a directory by the rules of
:mod:`robustcheck.files`: a directory that holds anything else is refused
unless ``force`` is given, and even then only the report's own file names
(:data:`REPORT_FILES`) are replaced. A small manifest
(``.robustcheck-report.json``, names and SHA-256 of the files written) lets
the same command rewrite its own report, and tells a report file the user
edited since (its hash changed) from one it may replace.

Templates are Jinja2 files in ``templates/`` (autoescaped for HTML). The HTML
page is self-contained: figures are embedded as ``data:`` URIs and the style
sheet is inline, so it opens offline from disk. Nothing in the output
depends on the clock, so two renders of one result are byte-identical.
"""

from __future__ import annotations

import json
import os
import re
from collections.abc import Hashable, Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from .._version import __version__
from ..errors import InvalidParameter
from ..files import OutputDirectory
from ..graph import Digraph
from ..properties import PROPERTIES, property_type
from ..result import certification_text, value_text
from ..resultfile import (
    CLAIMED,
    REPROVED,
    Assessment,
    assess,
    is_measurement,
    load_result,
    load_result_graph,
    measured,
    validate_result,
)
from ..text import printable
from ._context import NOT_REPROVED, figure_entry, graph_facts, replay_context, set_tables
from .explain import Explanation, describe, explain, property_of, resolve_labels
from .repair import is_repair, repair_context

__all__ = ["MANIFEST", "REPORT_FILES", "ReportFiles", "render_report", "write_report", "check_target", "load_result",
           "load_result_graph"]

#: Name of the manifest that records what a report directory holds.
MANIFEST = ".robustcheck-report.json"

@dataclass(frozen=True)
class ReportFiles:
    """The files of one written report (paths inside ``directory``)."""

    directory: Path
    names: tuple[str, ...]

    @property
    def html(self) -> Path:
        return self.directory / "report.html"

    @property
    def markdown(self) -> Path:
        return self.directory / "report.md"


# -- context for the templates -------------------------------------------------

def _verdict_assurance(data: Mapping[str, Any], assessment: Assessment,
                       explanation: Explanation) -> tuple[str, str, Explanation]:
    """(how the verdict is known, the headline, the explanation) for a verdict and its claim."""
    claim = assessment.of("verdict")
    if claim is None:  # unknown: nothing is claimed
        return "nothing is claimed", explanation.headline, explanation
    if claim.status == CLAIMED:
        headline = (f"The result file says that {claim.statement} (engine {data.get('engine', '')}); this is "
                    f"{NOT_REPROVED}. It carries no certificate that robustcheck could check here: run "
                    "robustcheck report --reprove to decide it again.")
        return NOT_REPROVED.capitalize(), headline, replace(explanation, headline=headline)
    if claim.status == REPROVED:
        headline = f"It is true that {claim.statement}: re-proved here ({claim.note})."
        return claim.shown.capitalize(), headline, replace(explanation, headline=headline)
    return claim.shown.capitalize(), explanation.headline, explanation


def _certification_row(data: Mapping[str, Any]) -> str | None:
    """How a ``holds`` is certified, in the words of every output (docs/definitions.md, *Certified holds*).

    A DRAT certification recorded in the file is reported as recorded (the
    report does not re-run the checker: ``robustcheck check-proof`` does);
    a ``holds`` of r-robust or rs-robust without one is "proved by the solver".
    """
    record = data.get("certification")
    if record is not None:
        shown = certification_text(record) or ""
        return shown + (" (as recorded; re-check it with robustcheck check-proof)" if record.get("certified") else "")
    if data.get("verdict") == "holds" and property_type(data["property"]).certified_by == "drat":
        engine = str(data.get("engine", ""))
        how = "exhaustive search" if engine in ("exhaustive", "naive") else "the solver"
        return (f"holds, proved by {how} (engine {engine}); not certified "
                "(verify --certify DIR writes a checkable proof)")
    return None


def _result_context(data: Mapping[str, Any], D: Digraph, files: dict[str, bytes], assessment: Assessment,
                    fresh: bool) -> dict[str, Any]:
    from .figures import graph_figure

    params = data.get("params") or {}
    explanation = explain(data, D)
    assurance, headline, explanation = _verdict_assurance(data, assessment, explanation)
    leaders = list(explanation.roles.get("leaders", ())) if "leaders" in params else None
    adversaries: list[Hashable] = []
    replay = data.get("replay")
    if replay:
        adversaries = resolve_labels(D, replay.get("adversaries") or [], "the replay's misbehaving agents")
    parameter_text = ", ".join(f"{k} = {value_text(v)}" for k, v in params.items()) or "none"
    description = describe(D, data["property"], params)
    verdict = data["verdict"]
    question = [("property", f"{data['property']} ({description})"), ("parameters", parameter_text)]
    answer = [("verdict", verdict.upper()), ("how it is known", assurance), ("engine", str(data.get("engine", ""))),
              ("time", f"{float(data.get('seconds', 0.0)):.6f} s")]
    certification = _certification_row(data)
    if certification is not None:
        answer.append(("certification", certification))
    title = f"{description}: {verdict.upper()}"
    figure, caption = graph_figure(D, explanation.roles, adversaries=adversaries, title=title)
    context = {
        "kind": "result",
        "title": f"robustcheck report: {property_of(D, data).question(D)}",
        "verdict": verdict,
        "claimed": any(claim.status == CLAIMED for claim in assessment.claims if claim.subject == "verdict"),
        "headline": headline,
        "graph_facts": graph_facts(data, D, leaders),
        "question": question,
        "answer": answer,
        "command": data.get("command"),
        "explanation": explanation,
        "tables": set_tables(explanation),
        "graph_figure": figure_entry("graph", figure, caption, files, "the graph with the certificate sets coloured"),
        "stats": [(str(k), value_text(v)) for k, v in (data.get("stats") or {}).items()],
        "replay": replay_context(replay, D, files, explanation.roles, fresh) if replay else None,
    }
    return context


def _measure_context(data: Mapping[str, Any], D: Digraph, files: dict[str, bytes],
                     assessment: Assessment) -> dict[str, Any]:
    from .figures import graph_figure

    leaders = resolve_labels(D, data["leaders"], "the leader set") if data.get("leaders") is not None else None
    rows: list[dict[str, Any]] = []
    witnesses: list[dict[str, Any]] = []
    for key, (meaning, property_name) in measured().items():
        bound = data.get(key)
        if not isinstance(bound, Mapping):
            continue
        exact = bound["lower"] == bound["upper"]  # the schema checked that 'exact' and 'value', if given, agree
        value = str(bound["lower"]) if exact else f"between {bound['lower']} and {bound['upper']}"
        witness = bound.get("witness")
        level = bound.get("witness_params") or {}
        level_text = ", ".join(f"{k} = {value_text(v)}" for k, v in level.items() if k != "leaders")
        sets_text = "; ".join(f"{k} = {value_text(v)}" for k, v in witness.items()) if isinstance(witness, Mapping) else ""
        sides = {side: assessment.of(key, side) for side in ("lower", "upper")}
        why = {side: (claim.shown if claim is not None else "—") for side, claim in sides.items()}
        record = bound.get("certification")
        if isinstance(record, Mapping):  # measure --certify: the lower bound's DRAT proof, as recorded
            why["lower"] += "; " + (certification_text(record) or "") + (
                " (as recorded; re-check it with robustcheck check-proof)" if record.get("certified") else "")
        claimed = any(claim is not None and claim.status == CLAIMED for claim in sides.values())
        rows.append({"name": key, "meaning": meaning, "value": value + (" (claimed)" if claimed else ""),
                     "lower": bound.get("lower"), "upper": bound.get("upper"), "level": level_text,
                     "witness": sets_text, "note": bound.get("note") or "", "why_lower": why["lower"],
                     "why_upper": why["upper"], "claimed": claimed})
        if isinstance(witness, Mapping) and level:
            params = dict(level)
            if "leaders" in PROPERTIES[property_name].parameters and "leaders" not in params and leaders is not None:
                params["leaders"] = leaders
            pseudo = {"property": property_name, "params": params, "verdict": "fails", "certificate": witness,
                      "engine": bound.get("engine", "")}
            explained = explain(pseudo, D)
            # F_local and F_total often reuse r's witness at the same level: explain it once.
            identity = json.dumps([property_name, params, witness], sort_keys=True, default=str)
            same_as = next((w["name"] for w in witnesses if w["identity"] == identity), None)
            witnesses.append({"name": key, "level": level_text, "explanation": explained, "identity": identity,
                              "same_as": same_as,
                              "tables": [] if same_as else set_tables(explained),
                              "description": describe(D, property_name, params)})
    roles: dict[str, Any] = {}
    if witnesses:
        roles = dict(witnesses[0]["explanation"].roles)
    if leaders:
        roles["leaders"] = tuple(leaders)
    figure, caption = graph_figure(D, roles, title="the graph, with the witness that r(D) is not higher"
                                   if witnesses and witnesses[0]["name"] == "r" else "the graph")
    return {
        "kind": "measure",
        "title": "robustcheck report: how robust is the graph?",
        "graph_facts": graph_facts(data, D, leaders),
        "command": data.get("command"),
        "rows": rows,
        "claimed": any(row["claimed"] for row in rows),
        "witnesses": witnesses,
        "graph_figure": figure_entry("graph", figure, caption, files, "the graph with a witness coloured"),
        "stats": [],
        "replay": None,
    }


# -- rendering -------------------------------------------------------------

#: What starts raw HTML or an autolink in Markdown: "<" before a letter, "/", "!" or "?".
_MARKUP_OPEN = re.compile(r"<(?=[A-Za-z/!?])")
#: Markdown's inline markup: emphasis, code spans, links and images, table cells, and the escape itself.
_MARKDOWN_SPECIAL = re.compile(r"([\\`*\[\]|]|(?<![A-Za-z0-9])_|_(?![A-Za-z0-9]))")
#: What starts a block at the beginning of a line: a heading, a quote, a list item, a setext underline.
_BLOCK_START = re.compile(r"[#>+=~:-]|[0-9]+[.)]")


def markdown_text(value: Any) -> str:
    """Any text as inert Markdown on one line: shown as it is, never read as markup.

    Hidden characters, line breaks included, are made visible
    (:func:`~robustcheck.text.printable`), so a value never leaves its
    line or table cell; ``&`` and a ``<`` that could open a tag are
    HTML-escaped (Markdown passes raw HTML through); the characters of
    inline markup are backslash-escaped (an underscore inside a word, as in
    F_total, cannot start emphasis and is left alone); and what could start a block at the
    beginning of a line (``#``, ``>``, ``-``, ``1.``, leading spaces) is
    escaped too.

    Examples
    --------
    >>> markdown_text("<img src=x onerror=alert(1)> [a](b) *c* | 4 < 5")
    '&lt;img src=x onerror=alert(1)> \\\\[a\\\\](b) \\\\*c\\\\* \\\\| 4 < 5'
    >>> markdown_text("F_total _x_")
    'F_total \\\\_x\\\\_'
    >>> markdown_text("# title"), markdown_text("  1. item")
    ('\\\\# title', '&#32;&#32;1\\\\. item')
    """
    text = printable(value)
    text = text.replace("&", "&amp;")
    text = _MARKUP_OPEN.sub("&lt;", text)
    text = _MARKDOWN_SPECIAL.sub(r"\\\1", text)
    stripped = text.lstrip(" ")
    lead = "&#32;" * (len(text) - len(stripped))
    block = _BLOCK_START.match(stripped)
    if block:
        stripped = stripped[:block.end() - 1] + "\\" + stripped[block.end() - 1:]
    return lead + stripped


def markdown_code(value: Any) -> str:
    """A fenced Markdown code block holding ``value`` verbatim, its fence longer than any backtick run in it."""
    text = printable(value)
    longest = max((len(run) for run in re.findall(r"`+", text)), default=0)
    fence = "`" * max(3, longest + 1)
    return f"{fence}\n{text}\n{fence}"


def _environment() -> Any:
    import jinja2
    import markupsafe

    def finalize(value: Any) -> Any:
        # Every value the HTML shows goes through printable() before autoescaping (the result's JSON keeps its
        # lines); a macro's output (Markup) was made of values that already did.
        if isinstance(value, str) and not isinstance(value, markupsafe.Markup):
            return printable(value, newlines=True)
        return value

    env = jinja2.Environment(loader=jinja2.PackageLoader("robustcheck.report", "templates"),
                             autoescape=jinja2.select_autoescape(["html.j2"]),
                             trim_blocks=True, lstrip_blocks=True, keep_trailing_newline=True,
                             undefined=jinja2.StrictUndefined, finalize=finalize)
    env.filters["md"] = markdown_text
    env.filters["mdcode"] = markdown_code
    env.filters["settext"] = value_text
    return env


def _json_bytes(data: Mapping[str, Any]) -> bytes:
    return (json.dumps(data, indent=2, default=str, ensure_ascii=False) + "\n").encode("utf-8")


def render_report(data: Mapping[str, Any] | Any, D: Digraph, *, assessment: Assessment | None = None,
                  proved: bool | None = None) -> dict[str, bytes]:
    """Every file of the report, by name: report.html, report.md, result.json and the figures.

    ``data`` is the JSON object of ``verify --json`` (optionally with a
    ``replay`` object), of ``measure --json`` or of ``repair --json``
    (:mod:`.repair`), or a Result, Measurement or Repair.

    What the report presents as proved: every certificate is re-checked
    against ``D`` (:func:`robustcheck.resultfile.assess`). A statement no
    certificate shows (a ``holds`` found by exhaustion or a solver, a
    measured lower bound) is shown as proved only when ``proved`` is true
    (the caller computed the result in this process; the default for a
    Result or Measurement object) or ``assessment`` says it was re-proved;
    otherwise the report says it is claimed by the file, not re-proved here
    (the default for a dict, which may have been read from a file).

    Raises
    ------
    GraphInputError
        When ``data`` is not a valid result.
    InvalidParameter
        When a certificate does not check against ``D``, or ``D`` is not the
        graph the result records (its SHA-256).
    """
    fresh = hasattr(data, "to_dict") if proved is None else proved
    if hasattr(data, "to_dict"):
        data = data.to_dict()
    files: dict[str, bytes] = {}

    template = "report"
    validate_result(data)
    expected = data["graph"].get("sha256")
    if expected is not None and expected != D.digest:
        raise InvalidParameter(f"the graph is not the one the result was computed on (SHA-256 {D.digest[:16]}…, "
                               f"the result records {expected[:16]}…)")
    if assessment is None:
        assessment = assess(data, D, fresh=fresh)
    if is_repair(data):
        # The before and after certificates are also re-checked node by node as they are explained.

        context, template = repair_context(data, D, files, assessment), "repair"
    else:
        if is_measurement(data):
            context = _measure_context(data, D, files, assessment)
        else:
            context = _result_context(data, D, files, assessment, fresh)
    context["not_reproved"] = NOT_REPROVED
    context["result_json"] = _json_bytes(data).decode("utf-8")
    context["version"] = __version__
    environment = _environment()
    files["report.html"] = environment.get_template(f"{template}.html.j2").render(context).encode("utf-8")
    files["report.md"] = environment.get_template(f"{template}.md.j2").render(context).encode("utf-8")
    files["result.json"] = _json_bytes(data)
    return dict(sorted(files.items()))


# -- writing ---------------------------------------------------------------

#: Every file name a report may hold; nothing else is ever written or removed.
REPORT_FILES = ("report.html", "report.md", "result.json", "graph.png", "graph.svg", "trajectory.png",
                "trajectory.svg", "trajectory-before.png", "trajectory-before.svg")


def report_directory(out_dir: str | os.PathLike) -> OutputDirectory:
    """The report directory's rules (:mod:`robustcheck.files`): it holds only robustcheck's files."""
    return OutputDirectory(out_dir, names=REPORT_FILES, manifest=MANIFEST, kind="robustcheck report",
                           exclusive=True)


def check_target(out_dir: str | os.PathLike, force: bool) -> None:
    """Raise OutputError unless a report may be written into ``out_dir``; see :func:`write_report`."""
    report_directory(out_dir).check(force)


def write_report(data: Mapping[str, Any] | Any, out_dir: str | os.PathLike, D: Digraph, *,
                 force: bool = False, assessment: Assessment | None = None, proved: bool | None = None) -> ReportFiles:
    """Render the report of ``data`` on ``D`` into ``out_dir``.

    ``out_dir`` is created when missing. When it holds files this tool did not
    write (or report files edited since), nothing is written unless ``force``
    is true; with ``force`` the report's own names are replaced and every other
    file is left alone. Report files of an earlier run that this run does not
    produce (a trajectory figure, say) are removed, but only when unchanged.

    Raises
    ------
    OutputError
        When ``out_dir`` is a file or a link, cannot be written, or holds
        other files and ``force`` is false.

    ``assessment`` and ``proved`` are those of :func:`render_report`.
    """
    files = render_report(data, D, assessment=assessment, proved=proved)
    report_directory(out_dir).write(files, force=force)
    return ReportFiles(Path(out_dir), tuple(files))
