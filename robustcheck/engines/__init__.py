"""The engine registry.

Engine modules are listed in :data:`ENGINE_MODULES` and imported on first
use; each calls :func:`define_engine` and registers deciders and optimizers on
the returned :class:`~robustcheck.engines.base.Engine`. Several modules may
register on one engine name (for example the r-robustness and the
leader-follower encodings of the SAT engine). Solver packages are imported
inside the engine functions, so a missing backend never breaks the import.
"""

from __future__ import annotations

import importlib

from ..errors import EngineUnavailable
from ..graph import Digraph
from ..properties import Property
from .base import Deadline, Engine, Extremum, Search

__all__ = [
    "Deadline", "Engine", "Extremum", "Search",
    "ENGINE_NAMES", "define_engine", "get_engine", "choose_engine", "resolve_engine",
]

#: Every engine name the command line accepts, in the order shown by --help.
ENGINE_NAMES = ("auto", "exhaustive", "sat", "ilp", "ilp:cbc", "ilp:highs", "peel", "naive")

#: Modules that register engines, imported lazily by :func:`get_engine`.
ENGINE_MODULES = (
    "robustcheck.engines.exhaustive",
    "robustcheck.engines.naive",
    "robustcheck.engines.sat",
    "robustcheck.engines.ilp",
    "robustcheck.engines.peel",
    "robustcheck.engines.leader_exhaustive",
    "robustcheck.engines.leader_sat",
    "robustcheck.engines.leader_ilp",
)

_REGISTRY: dict[str, Engine] = {}
_loaded = False


def define_engine(name: str, description: str, requires: tuple[str, ...] = ()) -> Engine:
    """Return the engine called ``name``, creating it on first definition."""
    if name not in _REGISTRY:
        _REGISTRY[name] = Engine(name, description, requires)
    return _REGISTRY[name]


def _load() -> None:
    global _loaded
    if not _loaded:
        for module in ENGINE_MODULES:
            importlib.import_module(module)
        _loaded = True


def registered_engines() -> dict[str, Engine]:
    _load()
    return dict(_REGISTRY)


def get_engine(name: str) -> Engine:
    """The engine called ``name`` (not ``auto``).

    Raises
    ------
    EngineUnavailable
        For an unknown name (the message lists the valid ones), a name that
        is planned but not implemented yet, or a missing backend.
    """
    _load()
    if name not in ENGINE_NAMES:
        raise EngineUnavailable(f"unknown engine {name!r}; choose one of {', '.join(ENGINE_NAMES)}")
    if name not in _REGISTRY:
        raise EngineUnavailable(f"engine {name} is not available in this version of robustcheck")
    engine = _REGISTRY[name]
    reason = engine.unavailable_reason()
    if reason:
        raise EngineUnavailable(reason)
    return engine


#: Above this many nodes ``auto`` leaves the exhaustive engine for SAT.
AUTO_EXHAUSTIVE_MAX_NODES = 20


def choose_engine(D: Digraph, property_name: str) -> str:
    """The engine ``auto`` picks: the fastest exact engine for the size."""
    _load()
    if property_name == "r-reachable":
        return "exhaustive"
    if property_name in ("strong", "tlf"):
        for name in ("peel", "exhaustive"):
            if name in _REGISTRY and property_name in _REGISTRY[name].deciders:
                return name
    if (D.n > AUTO_EXHAUSTIVE_MAX_NODES and "sat" in _REGISTRY and property_name in _REGISTRY["sat"].deciders
            and _REGISTRY["sat"].unavailable_reason() is None):
        return "sat"
    return "exhaustive"


def resolve_engine(name: str, D: Digraph, prop: Property | str) -> Engine:
    """The engine to run for ``prop``: resolves ``auto`` and checks support."""
    property_name = prop if isinstance(prop, str) else prop.name
    engine = get_engine(choose_engine(D, property_name) if name == "auto" else name)
    if property_name not in engine.deciders:
        supported = ", ".join(sorted(engine.deciders)) or "nothing yet"
        raise EngineUnavailable(
            f"engine {engine.name} does not support property {property_name} (it supports {supported})"
        )
    return engine
