"""Saved results: the one schema, loader and checker of the JSON of ``verify --json`` and ``measure --json``.

``report`` and ``replay`` start from a saved result, which is a file anyone
may have edited. Everything they take from it passes through here, in this
order:

1. :func:`load_result` / :func:`parse_result`: JSON with robustcheck's limits
   (:func:`robustcheck.io._common.parse_json`), then :func:`validate_result`,
   the one schema: every field the commands read has its type and range
   checked, with a one-line error naming the file and the field. Extra keys
   are allowed (a later robustcheck may add some). Each saved record is
   declared once (:mod:`.schema`: :data:`RESULT`, :data:`MEASUREMENT`,
   :data:`REPAIR`, :data:`DESIGN` and the records nested in them); the
   objects' ``to_dict`` and the type checks follow the declaration, and
   :mod:`.validate` adds the checks across fields. The record is the one the
   file's ``kind`` names; a file saved before ``kind`` was written is
   recognised by its shape (:func:`record_kind`).
2. :func:`load_result_graph`: the graph. Only a file the user named on the
   command line (``--graph``), or the file the result names *inside the
   result file's own folder*, is ever read (a result cannot make robustcheck
   read ``/etc/passwd``), and a reader's complaint about a file the result
   named is not echoed (it could quote the file). The graph must have the
   content hash the result records (``graph.sha256``, :attr:`Digraph.digest`):
   a graph with another hash is refused, whatever its size.
3. :func:`assess`: every certificate in the file is re-checked against the
   graph by :mod:`robustcheck.definitions` (a ``fails`` counterexample, an
   order or witness that proves ``holds``, each measured value's witness at
   exactly one level above it); one that does not check is refused. What
   no certificate proves (a ``holds`` found by exhaustion or a solver, a
   measured lower bound) is a :class:`Claim` with status :data:`CLAIMED`:
   the report says "claimed by the file, not re-proved here", never shows it
   as a proof.
4. :func:`reprove` (``report --reprove``): the claims are decided again by
   :mod:`robustcheck.api` within a time limit; a claim the engine refutes is
   refused, one it confirms becomes :data:`REPROVED`, one it cannot decide in
   time stays claimed.

The modules: :mod:`.schema` (the declarations and their generic checks),
:mod:`.validate` (loading, and the checks across fields), :mod:`.binding`
(the result's graph), :mod:`.claims` (what the file claims, re-checked).

Every refusal is a :class:`~robustcheck.errors.GraphInputError` (the file is
bad) or :class:`~robustcheck.errors.InvalidParameter` (it does not fit the
graph): exit status 2 on the command line.
"""

from .binding import load_result_graph, result_graph_path
from .claims import (
    CHECKED,
    CLAIMED,
    COMPUTED,
    REPROVED,
    STATUS_TEXT,
    TRIVIAL,
    Assessment,
    Claim,
    assess,
    repaired_graph,
    reprove,
)
from .schema import (
    DESIGN,
    MEASURED,
    MEASUREMENT,
    RECORDS,
    REPAIR,
    REPAIR_STATUSES,
    REPAIRABLE,
    RESULT,
    Field,
    Record,
    measured,
)
from .validate import (
    check_certification,
    check_result,
    is_measurement,
    is_repair,
    load_result,
    parse_result,
    record_kind,
    validate_design,
    validate_result,
)

__all__ = ["is_measurement", "is_repair", "parse_result", "load_result", "validate_result", "check_result",
           "load_result_graph", "result_graph_path", "repaired_graph", "check_certification", "Claim", "Assessment",
           "assess", "reprove", "MEASURED", "measured", "CHECKED", "COMPUTED", "REPROVED", "CLAIMED", "TRIVIAL", "STATUS_TEXT",
           "REPAIRABLE", "REPAIR_STATUSES", "record_kind", "validate_design", "Field", "Record", "RECORDS",
           "RESULT", "MEASUREMENT", "REPAIR", "DESIGN"]
