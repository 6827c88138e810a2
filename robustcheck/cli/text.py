"""Human-readable text for results and measurements (stdout of the CLI).

The renderers live in :mod:`robustcheck.text` (below the command line, so
that ``str()`` of a library result gives the same words); this module keeps
the names the commands import.
"""

from __future__ import annotations

from ..text import format_bound, format_measurement, format_result, graph_line

__all__ = ["format_result", "format_measurement", "format_bound", "graph_line"]
