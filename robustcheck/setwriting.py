"""How every output writes a set of labels and a JSON-ready value: ``{a, b, c}``, ``S1 = {..}; S2 = {..}``.

Pure string helpers below ``properties/`` and ``result.py``, which both use them.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

__all__ = ["set_text", "value_text"]


def set_text(labels: Any) -> str:
    """``{a, b, c}``: a set of labels as every output writes it."""
    return "{" + ", ".join(str(x) for x in labels) + "}"


def value_text(value: Any) -> str:
    """Plain text of a JSON-ready value: sets in braces, certificates as ``S1 = {..}; S2 = {..}``."""
    if isinstance(value, (list, tuple)):
        return set_text(value)
    if isinstance(value, Mapping):
        return "; ".join(f"{k} = {value_text(v)}" for k, v in value.items())
    return str(value)
