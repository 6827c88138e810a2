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

import base64
import json
import os
import re
from collections.abc import Hashable, Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from .._version import __version__
from ..cli._common import printable
from ..errors import InvalidParameter
from ..files import OutputDirectory
from ..graph import Digraph
from ..properties import PROPERTIES
from ..result import certification_text, set_text, value_text
from ..resultfile import (
    CLAIMED,
    MEASURED,
    REPROVED,
    Assessment,
    assess,
    is_measurement,
    load_result,
    load_result_graph,
    validate_result,
)
from .explain import Explanation, describe, explain, resolve_labels

__all__ = ["MANIFEST", "REPORT_FILES", "ReportFiles", "render_report", "write_report", "check_target", "load_result",
           "load_result_graph"]

#: Name of the manifest that records what a report directory holds.
MANIFEST = ".robustcheck-report.json"

#: The sentence every report format uses for a statement that only the result file makes.
NOT_REPROVED = "claimed by the file, not re-proved here"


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

def _data_uri(payload: bytes, mime: str) -> str:
    return f"data:{mime};base64,{base64.b64encode(payload).decode('ascii')}"


def _graph_facts(data: Mapping[str, Any], D: Digraph, leaders: list[Hashable] | None) -> list[tuple[str, str]]:
    """What the report says about the graph: its counts from the graph itself, never from the file."""
    graph = data["graph"]
    facts = [("graph file", str(graph.get("file", "(in memory)")))]
    if graph.get("format"):
        facts.append(("format", str(graph["format"])))
    facts += [("nodes n", str(D.n)), ("edges m", str(D.edge_count)),
              ("directed", "yes" if D.directed else "no (each edge both ways)"),
              ("graph SHA-256", D.digest)]
    if leaders is not None:
        facts.append(("leaders", set_text(leaders) if leaders else "none"))
    return facts


def _figure_entry(name: str, figure: Any, caption: str, files: dict[str, bytes], alt: str) -> dict[str, str]:
    from .figures import render

    rendered = render(figure)
    files[f"{name}.png"] = rendered["png"]
    files[f"{name}.svg"] = rendered["svg"]
    return {"png": f"{name}.png", "svg": f"{name}.svg", "caption": caption, "alt": alt,
            "uri": _data_uri(rendered["png"], "image/png")}


def _replay_context(replay: Mapping[str, Any], D: Digraph, files: dict[str, bytes],
                    sets: Mapping[str, Any], fresh: bool) -> dict[str, Any]:
    from .figures import trajectory_figure

    measured = replay.get("measured") or {}
    facts = [("attack", str(replay.get("attack", ""))), ("F", str(replay.get("F", ""))),
             ("misbehaving agents", value_text(replay.get("adversaries") or []) if replay.get("adversaries") else "none"),
             ("their behaviour", str(replay.get("behavior", ""))),
             ("leaders", value_text(replay.get("leaders")) if replay.get("leaders") else "none"),
             ("reference x_r", ", ".join(f"{v} from step {s}" for s, v in replay.get("reference") or []) or "none"),
             ("steps", str(replay.get("steps", "")))]
    def number(value: Any, digits: int = 6) -> str:
        return "—" if value is None else (f"{value:.{digits}g}" if isinstance(value, float) else str(value))
    facts += [("final spread of the normal agents", number(measured.get("final_spread"))),
              ("maximum tracking error |x_i - x_r| at the end", number(measured.get("max_error"))),
              ("converged at step", number(measured.get("converged_step")) if measured.get("converged_step") is not None
               else "did not converge"),
              ("normal agents stayed in the hull of the initial values", "yes" if measured.get("in_hull") else "no")]
    # Optional keys of the simulator's replay object, shown when present.
    pinned = replay.get("pinned")
    if isinstance(pinned, Mapping) and pinned:
        facts.append(("agents held at fixed values", "; ".join(
            f"{name} = {value_text(entry.get('nodes', []))} at {entry.get('value')}" for name, entry in pinned.items()
            if isinstance(entry, Mapping))))
    model = replay.get("adversary_model")
    if isinstance(model, Mapping) and model:
        facts.append(("adversaries fit the models", f"F-total: {'yes' if model.get('f_total') else 'no'}, "
                                                    f"F-local: {'yes' if model.get('f_local') else 'no'}"))
    if replay.get("note"):
        facts.append(("note", str(replay["note"])))
    if not fresh:
        facts.insert(0, ("how it is known", "the simulation is claimed by the file, not re-run here (robustcheck "
                                            "replay RESULT.json runs it again)"))
    # Every key the templates read is set (they run with StrictUndefined): no figure without a trajectory.
    context: dict[str, Any] = {"facts": facts, "failure_shown": bool(replay.get("failure_shown")),
                               "failure": replay.get("failure") or "", "figure": None}
    if replay.get("trajectory") and replay["trajectory"].get("steps"):
        figure, caption = trajectory_figure(replay, sets)
        context["figure"] = _figure_entry("trajectory", figure, caption, files, "trajectories of the replay")
    return context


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
    if data.get("verdict") == "holds" and data.get("property") in ("r-robust", "rs-robust"):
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
        "title": (f"robustcheck report: is the set S = {value_text(params.get('set', []))} {params.get('r')}-reachable?"
                  if data["property"] == "r-reachable" else f"robustcheck report: is the graph {description}?"),
        "verdict": verdict,
        "claimed": any(claim.status == CLAIMED for claim in assessment.claims if claim.subject == "verdict"),
        "headline": headline,
        "graph_facts": _graph_facts(data, D, leaders),
        "question": question,
        "answer": answer,
        "command": data.get("command"),
        "explanation": explanation,
        "tables": set_tables(explanation, data["property"], params),
        "graph_figure": _figure_entry("graph", figure, caption, files, "the graph with the certificate sets coloured"),
        "stats": [(str(k), value_text(v)) for k, v in (data.get("stats") or {}).items()],
        "replay": _replay_context(replay, D, files, explanation.roles, fresh) if replay else None,
    }
    return context


def _join(labels: Any) -> str:
    """A cell that lists nodes is a set, written as every output writes sets: ``{0}``, ``{}`` when empty."""
    return set_text(labels or ())


def set_tables(explanation: Explanation, property_name: str, params: Mapping[str, Any]) -> list[dict[str, Any]]:
    """One table per certificate set: headers, and per node its cells and whether it meets a threshold.

    The same tables feed the HTML and the Markdown report, so both state the
    same facts.
    """
    tables = []
    for block in explanation.sets:
        rows = []
        if block.name == "order":
            if property_name == "tlf":
                F = params["F"]
                headers = ["position", "node", "leader in-neighbours", f"count ≥ F+1 = {F + 1}?",
                           "supporting in-neighbours (leaders and earlier nodes)", f"count ≥ 2F+1 = {2 * F + 1}?"]
                for position, row in enumerate(block.rows, start=1):
                    rows.append({"node": row.label, "meets": row.meets, "cells": [
                        str(position), str(row.label), _join(row.leader_neighbours),
                        f"{row.leader_count} ({'yes' if _fed(row) else 'no'})",
                        _join(row.neighbours), f"{row.count} ({'yes' if row.count >= row.threshold else 'no'})"]})
            else:
                headers = ["position", "node", "supporting in-neighbours (leaders and earlier nodes)",
                           f"count ≥ r = {params['r']}?"]
                for position, row in enumerate(block.rows, start=1):
                    rows.append({"node": row.label, "meets": row.meets, "cells": [
                        str(position), str(row.label), _join(row.neighbours),
                        f"{row.count} ({'yes' if row.meets else 'no'})"]})
        elif property_name == "tlf":
            F = params["F"]
            headers = ["node", "leader in-neighbours", f"count vs F+1 = {F + 1}", f"in-neighbours outside {block.name}",
                       f"count vs 2F+1 = {2 * F + 1}"]
            for row in block.rows:
                rows.append({"node": row.label, "meets": row.meets or _fed(row),
                             "cells": [str(row.label), _join(row.leader_neighbours),
                                       _compare(row.leader_count or 0, row.leader_threshold or 0),
                                       _join(row.neighbours), _compare(row.count, row.threshold)]})
        elif property_name == "rs-robust":
            r = params["r"]
            headers = ["node", f"in-neighbours outside {block.name}", f"count vs r = {r}", f"in X_{block.name}^{r}?"]
            for row in block.rows:
                rows.append({"node": row.label, "meets": row.meets, "cells": [
                    str(row.label), _join(row.neighbours), _compare(row.count, row.threshold),
                    "yes" if row.meets else "no"]})
        else:
            r = params["r"]
            headers = ["node", f"in-neighbours outside {block.name}", f"count vs r = {r}"]
            for row in block.rows:
                rows.append({"node": row.label, "meets": row.meets, "cells": [
                    str(row.label), _join(row.neighbours), _compare(row.count, row.threshold)]})
        tables.append({"name": block.name, "members": value_text(block.members), "size": len(block.members),
                       "summary": block.summary, "headers": headers, "rows": rows})
    return tables


def _fed(row: Any) -> bool:
    """A TLF row: the node has F+1 leader in-neighbours."""
    return (row.leader_count or 0) >= (row.leader_threshold or 0)


def _compare(count: int, threshold: int) -> str:
    return f"{count} {'≥' if count >= threshold else '<'} {threshold}"


def _measure_context(data: Mapping[str, Any], D: Digraph, files: dict[str, bytes],
                     assessment: Assessment) -> dict[str, Any]:
    from .figures import graph_figure

    leaders = resolve_labels(D, data["leaders"], "the leader set") if data.get("leaders") is not None else None
    rows: list[dict[str, Any]] = []
    witnesses: list[dict[str, Any]] = []
    for key, (meaning, property_name) in MEASURED.items():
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
                              "tables": [] if same_as else set_tables(explained, property_name, params),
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
        "graph_facts": _graph_facts(data, D, leaders),
        "command": data.get("command"),
        "rows": rows,
        "claimed": any(row["claimed"] for row in rows),
        "witnesses": witnesses,
        "graph_figure": _figure_entry("graph", figure, caption, files, "the graph with a witness coloured"),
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
    (:func:`~robustcheck.cli._common.printable`), so a value never leaves its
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
    from .repair import is_repair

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
        from .repair import repair_context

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
