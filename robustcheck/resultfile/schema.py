"""The schema of saved records: the field checks every loader applies, each failure one line naming the field."""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from typing import Any

from ..errors import GraphInputError

#: Measured value -> (meaning, property whose counterexample is its witness).
MEASURED = {
    "r": ("r(D): the largest r for which D is r-robust", "r-robust"),
    "s": ("s*(r(D)): the largest s for which D is (r(D), s)-robust", "rs-robust"),
    "F_total": ("F-total: the largest F with D (F+1, F+1)-robust", "rs-robust"),
    "F_local": ("F-local: the largest F with D (2F+1)-robust", "r-robust"),
    "strong_r": ("the largest r with D strongly r-robust w.r.t. the leaders", "strong"),
    "tlf_F": ("the largest F with D TLF robust w.r.t. the leaders", "tlf"),
}

_VERDICTS = ("holds", "fails", "unknown")
_SHA256 = re.compile(r"[0-9a-f]{64}\Z")
#: The most entries of the lists the report draws (trajectory steps and agents).
_MAX_TRAJECTORY = 100_000
#: The largest magnitude of a number field: sums and products of a few such numbers stay finite floats.
_NUMBER_MAX = 1e300
#: The largest magnitude of an integer field (exact in a float).
_INTEGER_MAX = 2**53


def _shown(value: Any) -> str:
    """A short, escaped rendering of a value from the file, for a message."""
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 200:
        return f"an integer of {len(str(abs(value)))} digits"
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


# -- the schema ------------------------------------------------------------------------

class _Checker:
    """Type checks of one result file's fields, each failure a one-line GraphInputError."""

    def __init__(self, source: str, prefix: str = "") -> None:
        self.source = source
        self.prefix = prefix

    def at(self, field: str) -> _Checker:
        """The checker of a nested object: its fields are named ``field.key``."""
        return _Checker(self.source, f"{self.prefix}{field}.")

    def fail(self, field: str, problem: str) -> GraphInputError:
        return GraphInputError(self.source, f"{self.prefix}{field} {problem}")

    def obj(self, value: Any, field: str) -> Mapping[str, Any]:
        if not isinstance(value, dict):
            raise self.fail(field, f"must be a JSON object, got {_shown(value)}")
        return value

    def integer(self, value: Any, field: str, low: int | None = None, high: int | None = None) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.fail(field, f"must be an integer, got {_shown(value)}")
        if abs(value) > _INTEGER_MAX:  # no count or step of a result is this large; a float could not hold it
            raise self.fail(field, f"must be an integer of magnitude at most 2^53, got {_shown(value)}")
        if (low is not None and value < low) or (high is not None and value > high):
            bounds = f"between {low} and {high}" if low is not None and high is not None else (
                f"at least {low}" if low is not None else f"at most {high}")
            raise self.fail(field, f"must be {bounds}, got {_shown(value)}")
        return value

    def number(self, value: Any, field: str, *, optional: bool = False, low: float | None = None) -> None:
        if value is None and optional:
            return
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.fail(field, f"must be a number, got {_shown(value)}")
        try:
            finite = math.isfinite(value)  # an int too large for a float raises OverflowError here
        except OverflowError:
            finite = False
        if not finite or abs(value) > _NUMBER_MAX:
            raise self.fail(field, f"must be a number of magnitude at most {_NUMBER_MAX:g}, got {_shown(value)}")
        if low is not None and value < low:
            raise self.fail(field, f"must be at least {low}, got {_shown(value)}")

    def text(self, value: Any, field: str, *, optional: bool = False) -> None:
        if value is None and optional:
            return
        if not isinstance(value, str):
            raise self.fail(field, f"must be a string, got {_shown(value)}")

    def boolean(self, value: Any, field: str) -> None:
        if not isinstance(value, bool):
            raise self.fail(field, f"must be true or false, got {_shown(value)}")

    def label(self, value: Any, field: str) -> None:
        if isinstance(value, bool) or not isinstance(value, (str, int, float)) or (
                isinstance(value, float) and not math.isfinite(value)):
            raise self.fail(field, f"must be a node label (a string or a number), got {_shown(value)}")

    def labels(self, value: Any, field: str, *, limit: int | None = None) -> list:
        if not isinstance(value, list):
            raise self.fail(field, f"must be a list of node labels, got {_shown(value)}")
        if limit is not None and len(value) > limit:
            raise self.fail(field, f"lists {len(value)} nodes, more than the graph's {limit}")
        for position, item in enumerate(value):
            self.label(item, f"{field}[{position}]")
        return value

