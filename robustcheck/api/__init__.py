"""The front end: every question robustcheck answers, as a function.

* :mod:`.core`: :func:`verify` (decide a property), :func:`decide`,
  :func:`optimize` (bounds on a quantity);
* :mod:`.measurement`: :func:`measure` (r(D), s*(r(D)), F_total, F_local and the
  leader quantities);
* :mod:`.named`: one networkx-style function per question
  (:func:`is_r_robust`, :func:`r_robustness`, ...).

Every function accepts a :class:`~robustcheck.graph.Digraph` or a networkx
graph and takes node labels; every certificate is re-checked against
:mod:`robustcheck.definitions` before it is returned.
"""

from typing import TYPE_CHECKING, Any

#: Each name is imported from its module on first use (PEP 562), so that a command needing only
#: :func:`verify` does not load :mod:`.measurement` and its ladders: name -> module.
_LAZY = {
    **dict.fromkeys(("Checked", "check", "decide", "labelled", "optimize", "optimize_indices", "verify"), "core"),
    "measure": "measurement",
    **dict.fromkeys(("is_r_reachable", "is_r_robust", "is_rs_robust", "is_strongly_robust", "is_tlf_robust",
                     "r_robustness", "rs_robustness", "strong_robustness", "tlf_robustness"), "named"),
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(f"{__name__}.{_LAZY[name]}"), name)
        globals()[name] = value  # the next look-up is an ordinary attribute
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))


if TYPE_CHECKING:
    from .core import Checked, check, decide, labelled, optimize, optimize_indices, verify
    from .measurement import measure
    from .named import (
        is_r_reachable,
        is_r_robust,
        is_rs_robust,
        is_strongly_robust,
        is_tlf_robust,
        r_robustness,
        rs_robustness,
        strong_robustness,
        tlf_robustness,
    )

__all__ = [
    "Checked", "check", "labelled", "verify", "decide", "optimize", "optimize_indices", "measure",
    "is_r_reachable", "is_r_robust", "is_rs_robust", "is_strongly_robust", "is_tlf_robust",
    "r_robustness", "rs_robustness", "strong_robustness", "tlf_robustness",
]
