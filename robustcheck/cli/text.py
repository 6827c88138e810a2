"""Human-readable text for results and measurements (stdout of the CLI).

The renderers live in :mod:`robustcheck.text` (below the command line, so
that ``str()`` of a library result gives the same words); this module gives
the commands their ``Text`` (every line through ``printable``), the only kind
of text :func:`robustcheck.cli._common.write_text` writes.
"""

from __future__ import annotations

from .. import text as _text
from ..graph import Digraph
from ..result import Bound, Measurement, Result
from ..text import graph_line
from ._common import Text, text_of

__all__ = ["format_result", "format_measurement", "format_bound", "graph_line"]


def format_result(result: Result, D: Digraph | None = None) -> Text:
    """The text of ``verify`` (:func:`robustcheck.text.format_result`)."""
    return text_of(_text.format_result(result, D))


def format_measurement(m: Measurement) -> Text:
    """The text of ``measure`` (:func:`robustcheck.text.format_measurement`)."""
    return text_of(_text.format_measurement(m))


def format_bound(b: Bound) -> Text:
    """The text of one measured value (:func:`robustcheck.text.format_bound`)."""
    return text_of(_text.format_bound(b))
