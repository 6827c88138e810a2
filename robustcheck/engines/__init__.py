"""The engine registry: every search engine behind one interface.

An engine is one module (or subpackage) listed in :data:`ENGINE_MODULES`. It
calls :func:`define_engine` once per engine name it provides and registers,
on the returned :class:`~robustcheck.engines.base.Engine`, a decider per
property type it decides and an optimizer per quantity it computes. The
modules are imported on first use; solver packages are imported inside the
engine functions, so a missing backend never breaks the import.

Adding an engine: write ``robustcheck/engines/NAME.py`` (see
``CONTRIBUTING.md``), add it to :data:`ENGINE_MODULES` and its name to
:data:`ENGINE_NAMES` (the command line's choices, read before any engine module is loaded;
``tests/test_cli.py`` checks that they are the registry's names and ``auto``), and add it to the
engine agreement tests.
"""

from __future__ import annotations

import importlib

from ..errors import EngineUnavailable
from ..graph import Digraph
from ..properties import LeaderProperty, Property, RReachable, RSRobust
from .base import Deadline, Engine, Extremum, Parallel, Search

__all__ = [
    "Deadline", "Engine", "Extremum", "Parallel", "Search",
    "ENGINE_NAMES", "define_engine", "get_engine", "choose_engine", "resolve_engine",
]

#: Every engine name the command line accepts, in the order shown by --help.
ENGINE_NAMES = ("auto", "exhaustive", "sat", "pb", "portfolio", "ilp", "ilp:cbc", "ilp:highs", "peel", "naive")

#: Modules that define engines, imported lazily by :func:`get_engine`.
ENGINE_MODULES = (
    "robustcheck.engines.exhaustive",
    "robustcheck.engines.naive",
    "robustcheck.engines.sat",
    "robustcheck.engines.pb",
    "robustcheck.engines.portfolio",
    "robustcheck.engines.ilp",
    "robustcheck.engines.peel",
)

_REGISTRY: dict[str, Engine] = {}
_loaded = False


def define_engine(name: str, description: str, requires: tuple[str, ...] = ()) -> Engine:
    """Create the engine called ``name``; each name is defined in exactly one place."""
    if name in _REGISTRY:
        raise RuntimeError(f"engine {name!r} is defined twice")
    _REGISTRY[name] = engine = Engine(name, description, requires)
    return engine


def _load() -> None:
    global _loaded
    if not _loaded:
        _loaded = True
        for module in ENGINE_MODULES:
            importlib.import_module(module)


def get_engine(name: str) -> Engine:
    """The engine called ``name`` (not ``auto``).

    Raises
    ------
    EngineUnavailable
        For an unknown name (the message lists the valid ones) or a missing
        backend package.
    """
    _load()
    if name not in ENGINE_NAMES or name not in _REGISTRY:
        raise EngineUnavailable(f"unknown engine {name!r}; choose one of {', '.join(ENGINE_NAMES)}")
    engine = _REGISTRY[name]
    reason = engine.unavailable_reason()
    if reason:
        raise EngineUnavailable(reason)
    return engine


#: Up to this many nodes ``auto`` answers r-robustness and r(D) with the exhaustive engine; from 16
#: nodes on the portfolio's in-process probe is faster (the timings: reports/benchmarks.md)...
AUTO_EXHAUSTIVE_MAX_NODES = 14
#: ... and (r,s)-robustness and s*(r): there exhaustive's time, about n·2^n, stays below what the
#: solvers need on the hard (r,s) questions (reports/benchmarks.md).
AUTO_EXHAUSTIVE_RS_MAX_NODES = 24


def _usable(name: str, property_type: type[Property]) -> bool:
    engine = _REGISTRY.get(name)
    return engine is not None and engine.supports(property_type) and engine.unavailable_reason() is None


def choose_engine(D: Digraph, property_type: type[Property]) -> str:
    """The engine ``auto`` picks: the fastest exact engine for the property and the size.

    Leader properties go to peel (polynomial), r-reachable to exhaustive
    (it looks at every member of S), a property no engine has a decider of
    its own for to naive (its candidates, one by one), pair properties to exhaustive on small
    graphs and to the portfolio above (:mod:`robustcheck.engines.portfolio`).
    """
    _load()
    if not any(engine.specialises(property_type) for engine in _REGISTRY.values()):
        return "naive"  # a type no engine knows: the brute force straight from its own definition
    if property_type is RReachable:
        return "exhaustive"
    if issubclass(property_type, LeaderProperty):
        return "peel"
    limit = AUTO_EXHAUSTIVE_RS_MAX_NODES if property_type is RSRobust else AUTO_EXHAUSTIVE_MAX_NODES
    if D.n > limit and _usable("portfolio", property_type):
        return "portfolio"
    return "exhaustive"


def resolve_engine(name: str, D: Digraph, prop: Property | type[Property]) -> Engine:
    """The engine to run for ``prop`` (a property or its type): resolves ``auto`` and checks support."""
    property_type = prop if isinstance(prop, type) else type(prop)
    engine = get_engine(choose_engine(D, property_type) if name == "auto" else name)
    if not engine.supports(property_type):
        supported = ", ".join(sorted(t.name for t in engine.deciders)) or "nothing"
        raise EngineUnavailable(
            f"engine {engine.name} does not support property {property_type.name} (it supports {supported})"
        )
    return engine
