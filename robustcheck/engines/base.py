"""The one interface every search engine implements.

An engine answers one question per call: *find a violation of the property,
or prove there is none* (:class:`Search`), or, for a measured quantity, *prove
bounds on it* (:class:`Extremum`). Engines work on node indices and never
validate parameters, time themselves or trust their own counterexamples: the
front end (:mod:`robustcheck.api`) does all three.

Engines register the properties (by type) and quantities (by name) they
support on an :class:`Engine` object, created once per engine name in the
engine's own module; :mod:`robustcheck.engines` keeps the registry.
"""

from __future__ import annotations

import importlib
import math
import numbers
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

from ..errors import EngineUnavailable, InvalidParameter
from ..graph import Digraph
from ..properties import QUANTITIES, Property

__all__ = ["MAX_TIME_LIMIT_S", "check_time_limit", "Deadline", "Search", "Extremum", "Engine", "Decider", "Optimizer", "Status", "Parallel"]


#: A time limit above this many seconds (about 11.6 days) means no limit: the waits that a limit
#: bounds (poll(2) in the race, the solvers' own timers) take at most 2**31 - 1 ms (about 24.8 days),
#: and a limit past that cannot be waited for (``inf``, ``1e308`` and ``1e400`` are no limit too).
MAX_TIME_LIMIT_S = 1_000_000.0


def check_time_limit(value: object, name: str = "time_limit", *, positive: bool = False) -> float | None:
    """The one check of every time limit, API and command line: seconds as a float, or None for none.

    None stays None; a real number (not a bool) of at least 0 (above 0 with
    ``positive``) is taken, and one above :data:`MAX_TIME_LIMIT_S` is None.
    ``name`` is how the message names the value.

    Raises
    ------
    InvalidParameter
        For anything else: a string, a bool, nan, a negative number.
    """
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InvalidParameter(f"{name} must be a number of seconds or None, got {value!r}")
    try:
        seconds = float(value)
    except OverflowError:  # an int too large for a float: far beyond the largest limit
        seconds = math.inf
    if math.isnan(seconds):
        raise InvalidParameter(f"{name} must be a number of seconds, got nan")
    if seconds < 0 or (positive and seconds == 0):
        raise InvalidParameter(f"{name} must be {'positive' if positive else 'at least 0'}, got {value!r}")
    return None if seconds > MAX_TIME_LIMIT_S else seconds


class Deadline:
    """A wall-clock budget. ``Deadline(None)`` never expires.

    ``seconds`` goes through :func:`check_time_limit` (so a limit above
    :data:`MAX_TIME_LIMIT_S` is none, and nan, a negative number or a
    non-number is an :class:`~robustcheck.errors.InvalidParameter` naming
    ``time_limit``). Engines poll :meth:`expired` (or pass :meth:`remaining`
    to a solver) and answer ``limit`` when it runs out; they never guess.
    """

    def __init__(self, seconds: float | None) -> None:
        seconds = check_time_limit(seconds)
        self.seconds = seconds
        self.start = time.monotonic()
        self._end = None if seconds is None else self.start + seconds

    def remaining(self) -> float | None:
        """Seconds left (never negative), or None for no limit."""
        if self._end is None:
            return None
        return max(0.0, self._end - time.monotonic())

    def expired(self) -> bool:
        return self._end is not None and time.monotonic() >= self._end

    def elapsed(self) -> float:
        return time.monotonic() - self.start


Status = Literal["violation", "none", "limit"]


@dataclass(frozen=True)
class Search:
    """An engine's answer to a decision question.

    ``status``
        ``violation``: ``witness`` is a counterexample. ``none``: the engine
        proved there is none; ``witness`` may hold a proof object (an order,
        or for r-reachable the reaching node). ``limit``: a limit stopped it.
    ``witness``
        Index-based: ``{"S1": set, "S2": set}``, ``{"C": set}``,
        ``{"order": tuple}``, ``{"node": int}``, or None.
    """

    status: Status
    witness: Mapping[str, Any] | None = None
    stats: Mapping[str, Any] = field(default_factory=dict)
    #: Who answered, when it is not the engine itself: a portfolio names its winner ("portfolio(pb)").
    engine: str | None = None


@dataclass(frozen=True)
class Extremum:
    """Proved bounds ``lower <= value <= upper`` on a quantity.

    ``witness`` is the index-based counterexample at level ``upper + 1``
    (showing the value is at most ``upper``), or None when ``upper`` is the
    quantity's largest possible value. ``lower`` must be proved by the engine
    (exhaustion, a solver's proof, or a certificate).
    """

    lower: int
    upper: int
    witness: Mapping[str, Any] | None = None
    stats: Mapping[str, Any] = field(default_factory=dict)
    #: Who proved the bounds, when it is not the engine itself (see :attr:`Search.engine`).
    engine: str | None = None


@dataclass(frozen=True)
class Parallel:
    """Where an engine may split one proof into independent parts (cubes).

    ``workers`` local processes, or the Dask scheduler at ``dask`` (then
    ``workers`` is ignored). ``Parallel()`` is one process: no split.
    """

    workers: int = 1
    dask: str | None = None

    @property
    def splits(self) -> bool:
        return self.dask is not None or self.workers > 1


Decider = Callable[[Digraph, Any, Deadline], Search]
Optimizer = Callable[..., Extremum]


class Engine:
    """A named engine: the deciders and optimizers registered under its name.

    Parameters
    ----------
    name
        As used on the command line (``--engine NAME``).
    description
        One line for ``--help`` and error messages.
    requires
        Importable module names the engine needs; a missing one makes the
        engine unavailable with a clear message instead of an ImportError.
    """

    def __init__(self, name: str, description: str, requires: tuple[str, ...] = ()) -> None:
        self.name = name
        self.description = description
        self.requires = requires
        self.deciders: dict[type[Property], Decider] = {}
        self.optimizers: dict[str, Optimizer] = {}
        #: The deciders (by property type) and optimizers (by quantity) that take ``parallel=``.
        self.parallel: set[type[Property] | str] = set()
        #: The optimizers (by quantity) that take ``lower=``, a bound the caller proved.
        self.takes_lower: set[str] = set()
        #: A decider for every property type without one of its own (:meth:`decides_any`), or None.
        self.any_property: Decider | None = None

    def decider(self, *property_types: type[Property], parallel: bool = False) -> Callable[[Decider], Decider]:
        """Decorator registering ``func(D, prop, deadline) -> Search`` for the given property types.

        ``parallel``: the function also takes ``parallel=`` (a
        :class:`Parallel`) and can split its proof across workers.
        """
        def register(func: Decider) -> Decider:
            for property_type in property_types:
                if property_type in self.deciders:
                    raise RuntimeError(f"engine {self.name} decides {property_type.name} twice")
                self.deciders[property_type] = func
                if parallel:
                    self.parallel.add(property_type)
            return func
        return register

    def decides_any(self, func: Decider) -> Decider:
        """Decorator registering a decider for every property type, registered or not, that has none here: one
        that needs nothing but the type's own :meth:`~robustcheck.properties.Property.candidates` and
        :meth:`~robustcheck.properties.Property.is_counterexample` (the naive engine). It answers ``holds``
        without a proof object, so it takes no type whose ``holds`` needs one
        (:attr:`~robustcheck.properties.Property.holds_needs_proof`)."""
        if self.any_property is not None:
            raise RuntimeError(f"engine {self.name} has two deciders for any property")
        self.any_property = func
        return func

    def optimizer(self, quantity: str, parallel: bool = False, lower: bool = False
                  ) -> Callable[[Optimizer], Optimizer]:
        """Decorator registering ``func(D, deadline, **fixed) -> Extremum`` for a quantity.

        Quantities (:data:`robustcheck.properties.QUANTITIES`): ``r`` (r(D)),
        ``s`` (s*(r), fixed ``r``), ``strong_r`` and ``tlf_F`` (fixed
        ``leaders``, as indices). ``parallel`` as for :meth:`decider`.
        ``lower``: the function also takes ``lower=``, a bound the caller
        proved, and may skip the questions below it. Whether or not it does,
        the front end never reports a lower bound below what it proved
        (:func:`robustcheck.api.core.optimize_indices`).
        """
        if quantity not in QUANTITIES:
            raise ValueError(f"unknown quantity {quantity!r}")

        def register(func: Optimizer) -> Optimizer:
            if quantity in self.optimizers:
                raise RuntimeError(f"engine {self.name} optimizes {quantity} twice")
            self.optimizers[quantity] = func
            if parallel:
                self.parallel.add(quantity)
            if lower:
                self.takes_lower.add(quantity)
            return func
        return register

    def decide(self, D: Digraph, prop: Property, deadline: Deadline, parallel: Parallel | None = None) -> Search:
        """Run the decider for ``prop``; ``parallel`` only reaches deciders registered to take it.

        Raises
        ------
        EngineUnavailable
            When ``parallel`` asks for a split this decider cannot do.
        """
        func: Callable[..., Search] | None = self._decider(type(prop))
        if func is None:
            raise EngineUnavailable(f"engine {self.name} does not support property {prop.name}")
        if parallel is None or not parallel.splits:
            return func(D, prop, deadline)
        if type(prop) not in self.parallel:
            raise EngineUnavailable(f"engine {self.name} cannot split a proof of {prop.name} across workers "
                                    "(workers, dask); use the engine pb or auto")
        return func(D, prop, deadline, parallel=parallel)

    def optimize(self, name: str, D: Digraph, deadline: Deadline, parallel: Parallel | None = None,
                 lower: int | None = None, **fixed: Any) -> Extremum:
        """Run the optimizer for quantity ``name``; ``parallel`` as for :meth:`decide`.

        ``lower`` (a bound the caller proved) reaches only optimizers
        registered to take it; the caller applies it to the result either way.
        """
        func = self.optimizers[name]
        if lower is not None and name in self.takes_lower:
            fixed = {**fixed, "lower": lower}
        if parallel is None or not parallel.splits:
            return func(D, deadline, **fixed)
        if name not in self.parallel:
            raise EngineUnavailable(f"engine {self.name} cannot split the search for {name} across workers "
                                    "(workers, dask); use the engine pb or auto")
        return func(D, deadline, parallel=parallel, **fixed)

    def _decider(self, property_type: type[Property]) -> Decider | None:
        """The type's own decider, else the one for any property (not for a type whose holds needs a proof)."""
        own = self.deciders.get(property_type)
        if own is not None or property_type.holds_needs_proof:
            return own
        return self.any_property

    def supports(self, property_type: type[Property]) -> bool:
        return self._decider(property_type) is not None

    def specialises(self, property_type: type[Property]) -> bool:
        """Whether this engine has a decider of its own for the type (not only :meth:`decides_any`'s)."""
        return property_type in self.deciders

    def unavailable_reason(self) -> str | None:
        """None when usable, else why not (a missing optional package)."""
        for module in self.requires:
            try:
                importlib.import_module(module)
            except ImportError:
                return f"engine {self.name} needs the Python package providing {module!r}, which is not installed"
        return None

    def __repr__(self) -> str:
        return f"<Engine {self.name}: {sorted(t.name for t in self.deciders)}>"
