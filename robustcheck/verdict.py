"""The three verdicts, their exit statuses, and the words every output uses for a certification record.

Below ``result.py`` (which re-exports all three) and ``text.py``, so that the
text renderers need not import the result types they render.
"""

from __future__ import annotations

from collections.abc import Mapping
from enum import Enum
from typing import Any

__all__ = ["Verdict", "EXIT_CODES", "certification_text"]


class Verdict(str, Enum):
    """``holds``: proved. ``fails``: re-checked counterexample. ``unknown``: a limit hit."""

    HOLDS = "holds"
    FAILS = "fails"
    UNKNOWN = "unknown"

    def __str__(self) -> str:
        return self.value


#: Exit status of ``robustcheck verify`` for each verdict (2 is input/usage error).
EXIT_CODES = {Verdict.HOLDS: 0, Verdict.FAILS: 1, Verdict.UNKNOWN: 3}


def certification_text(record: Mapping[str, Any] | None) -> str | None:
    """The words every output uses for a certification record (None when there is none).

    ``holds, certified: DRAT proof checked by ...`` is kept apart from a plain
    ``holds`` (proved by the engine, its proof not re-checked by anything).
    """
    if record is None:
        return None
    if not record.get("certified"):
        return f"certified: no, reason: {record.get('reason', 'not given')}"
    if record.get("kind") == "order":
        return f"holds, certified: order certificate checked by {record.get('checker')}"
    checkers = " and ".join(str(c.get("checker")) for c in record.get("checks", []))
    proof = record.get("proof") or {}
    return (f"holds, certified: DRAT proof checked by {checkers} ({proof.get('lines', 0):,} lines, "
            f"{proof.get('bytes', 0):,} bytes, sha256 {str(proof.get('sha256', ''))[:16]}...)")
