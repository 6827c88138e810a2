"""Reports of results: a self-contained HTML page, a Markdown file with its figures, and the JSON.

``robustcheck verify ... --report DIR`` and ``robustcheck report RESULT.json
--out DIR`` call :func:`write_report`. The modules:

* :mod:`.explain`: the certificate node by node, as data (counts recomputed
  from the graph, certificate re-checked with the definitions);
* :mod:`.figures`: the graph picture (or adjacency matrix) and the replay's
  trajectories, with matplotlib imported lazily;
* :mod:`.render`: Jinja2 templates, the files, and the rule that no file the
  user had is replaced without ``force``;
* :mod:`.repair`: the report of ``robustcheck repair`` (the new arcs drawn in
  their own colour, listed, and the before and after verdicts).
"""

from .explain import Explanation, explain
from .render import MANIFEST, ReportFiles, load_result, load_result_graph, render_report, write_report

__all__ = ["write_report", "render_report", "load_result", "load_result_graph", "explain", "Explanation",
           "ReportFiles", "MANIFEST"]
