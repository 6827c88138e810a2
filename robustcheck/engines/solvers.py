"""The one place where robustcheck builds solvers and runs them under a deadline.

Every engine, the leader design and the replay's adversary synthesis get
their SAT solvers and MILP solvers here, so a backend's settings, its time
limit and the reading of its answer exist once.

SAT (python-sat)
----------------
:func:`sat_solver` builds a solver; :func:`solve_sat` runs it under a
:class:`~robustcheck.engines.base.Deadline` and answers True, False or None
(the deadline passed). Solvers that honour ``interrupt()`` from another
thread (Glucose, the MiniSat family) are stopped by a timer; CaDiCaL, which
does not, runs in chunks of a conflict budget in a loop that checks the clock
between them, keeping its learned clauses across the chunks. Each chunk's
budget is sized from the pace of the one before it to end within the time
left (:func:`robustcheck.pacing.next_budget`), so a deadline is overrun by a fraction of a
second, not by a whole fixed-size chunk (with a fixed doubling budget, a 5 s
limit ran to 7.2-7.5 s on dense G(n, 0.5) at load 2). kissat is never used:
it takes no assumptions.

MILP (PuLP)
-----------
:func:`milp_solver` builds a HiGHS or CBC solver with robustcheck's one
choice of options; :func:`solve_milp` solves a problem within a deadline and
returns a :class:`MilpAnswer` whose ``state`` distinguishes a proof
(``optimal``, ``infeasible``) from an answer cut short (``feasible``,
``unknown``), and whose ``bound`` is the solver's proved lower bound. PuLP
reports ``status == Optimal`` when a time limit stops the solver with an
integer-feasible point, so ``sol_status`` is what is read. And CBC whose
time limit runs out inside its preprocessing says "infeasible" (PuLP reports
``LpStatusInfeasible``), so an infeasibility is a proof only when the solve
ended before its limit; otherwise it is ``unknown``.

Two of HiGHS's habits are process-wide: it prints a banner from C straight to
file descriptor 1 (which would corrupt ``--json`` output), and its thread
scheduler is global, so a solve asking for another thread count than an
earlier one fails ("Not Solved"). Every HiGHS solve is therefore built here
with the same options and runs inside :func:`quiet_stdout`.

PB (Exact)
----------
:func:`pb_solver` builds an Exact solver (the optional ``exact`` package,
AGPL-3.0, the ``pb`` extra); :func:`solve_pb` runs it under a deadline and
answers True, False or None like :func:`solve_sat`. Two habits of Exact's
Python bindings (exact 2.2) shape both:

* Its constructor installs C handlers for SIGINT, SIGTERM and SIGXCPU that
  only set a flag Exact polls. Left in place, Ctrl-C no longer raises
  KeyboardInterrupt anywhere in the process, SIGTERM no longer ends it (a
  portfolio could not stop a losing racer), and the next solve raises
  "Program interrupted by user". :func:`pb_solver` puts Python's handlers
  back after the constructor.
* ``runFull`` holds the GIL and has no interrupt a thread could call; its
  timeout is per call, checked only now and then (asked for 0.2 s, it
  returned after 1.6 s on a loaded machine). A solve that times out resumes
  where it stopped at no cost (the same proof in 6 chunks took the same
  conflicts and CPU time as in one call), so :func:`solve_pb` runs chunks of
  at most :data:`PB_CHUNK` seconds, which lets Ctrl-C through between them,
  and stops a margin short of the deadline.

CBC comes from the ``cbc`` binary that the optional ``cbcbox`` package (or
the system) provides, through PuLP's ``COIN_CMD``; with PuLP 3 and no such
binary, PuLP's own bundled CBC is used.
"""

from __future__ import annotations

import importlib.util
import math
import os
import re
import sys
import tempfile
import threading
import time
import warnings
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

from ..errors import EngineUnavailable
from ..pacing import FIRST_BUDGET, next_budget
from .base import Deadline

__all__ = [
    "SAT_SOLVER", "sat_solver", "solve_sat", "PB_OPTIONS", "PB_CHUNK", "pb_solver", "solve_pb",
    "MILP_BACKENDS", "milp_backend", "milp_solver", "solve_milp", "MilpAnswer", "new_variable", "quiet_stdout",
]

#: The SAT backend of every formula, chosen by measurement (reports/benchmarks.md).
SAT_SOLVER = "cadical195"

#: Backends that honour ``interrupt()`` from another thread.
_INTERRUPTIBLE = {"glucose3", "glucose4", "glucose42", "minisat22", "minisatgh", "maplechrono", "maplecm",
                  "maplesat", "mergesat3", "minicard", "gluecard3", "gluecard4"}


# -- SAT ---------------------------------------------------------------------------

def sat_solver(name: str = SAT_SOLVER, clauses: Iterable[Iterable[int]] = ()) -> Any:
    """A python-sat solver ``name`` holding ``clauses`` (call ``.delete()`` or use it as a context manager)."""
    from pysat.solvers import Solver

    solver = Solver(name=name)
    for clause in clauses:
        solver.add_clause(list(clause))
    return solver


@contextmanager
def _interruptible() -> Iterator[None]:
    """Turn python-sat's own Ctrl-C report into the KeyboardInterrupt every other engine raises.

    The C solvers of python-sat install their own SIGINT handler while they
    solve and raise ``pysolvers.error("Caught keyboard interrupt")`` instead
    of KeyboardInterrupt, which the command line would show as a traceback.
    """
    try:
        yield
    except Exception as error:
        if type(error).__module__ == "pysolvers" and "keyboard interrupt" in str(error).lower():
            raise KeyboardInterrupt from None
        raise


def solve_sat(solver: Any, assumptions: list[int], deadline: Deadline, name: str = SAT_SOLVER) -> bool | None:
    """``solver.solve(assumptions)`` that gives up (None) when the deadline passes.

    ``name`` is the backend the solver was built with (it decides how the
    deadline is enforced). Ctrl-C during the solve raises KeyboardInterrupt.
    """
    with _interruptible():
        return _solve_sat(solver, assumptions, deadline, name)


def _solve_sat(solver: Any, assumptions: list[int], deadline: Deadline, name: str) -> bool | None:
    remaining = deadline.remaining()
    if remaining is None:
        return bool(solver.solve(assumptions=assumptions))
    if remaining <= 0:
        return None
    if name in _INTERRUPTIBLE:
        timer = threading.Timer(remaining, solver.interrupt)
        timer.start()
        try:
            answer = solver.solve_limited(assumptions=assumptions, expect_interrupt=True)
        finally:
            timer.cancel()
            timer.join()  # a timer already firing finishes its interrupt() before it is cleared
            solver.clear_interrupt()
        return answer
    budget = FIRST_BUDGET
    while True:
        solver.conf_budget(budget)
        began = time.monotonic()
        answer = solver.solve_limited(assumptions=assumptions)
        if answer is not None:
            return bool(answer)
        remaining = deadline.remaining()
        if remaining is None or remaining <= 0:
            return None
        budget = next_budget(budget, time.monotonic() - began, remaining)


# -- PB (Exact) ------------------------------------------------------------------------

#: Exact's options for every robustcheck model, chosen by measurement (reports/pb.md):
#: ``var-weight`` 0.5 (an ACIDS-like activity decay; Exact's default 0.99 is VMTF-like)
#: gave 2-4 times fewer conflicts on the final UNSAT level of dense G(n, p).
PB_OPTIONS: tuple[tuple[str, str], ...] = (("var-weight", "0.5"),)

#: Longest single ``runFull`` call, in seconds (Ctrl-C is seen between calls).
PB_CHUNK = 1.0

_PB_SIGNALS = ("SIGINT", "SIGTERM")


def pb_solver(options: Iterable[tuple[str, str]] = PB_OPTIONS) -> Any:
    """An Exact solver with ``options`` (name, value-as-text pairs), with Python's signal handlers kept.

    Exact's constructor replaces the SIGINT and SIGTERM handlers (module
    docstring); the ones Python had are put back, so Ctrl-C and SIGTERM work
    as before. (Handlers can only be set from the main thread; elsewhere
    Exact's are left, which only matters to a process that is sent signals.)
    """
    import signal

    import exact

    saved = {sig: signal.getsignal(sig) for sig in (getattr(signal, name) for name in _PB_SIGNALS)}
    solver = exact.Exact([(str(name), str(value)) for name, value in options])
    if threading.current_thread() is threading.main_thread():
        for sig, handler in saved.items():
            if handler is not None:
                signal.signal(sig, handler)
    return solver


def solve_pb(solver: Any, deadline: Deadline, assumptions: Iterable[tuple[str, int]] = (),
             chunk: float = PB_CHUNK) -> bool | None:
    """Solve under ``assumptions`` ((variable, 0 or 1) pairs): True (a solution, read it with
    ``getLastSolutionFor``), False (none: Exact's UNSAT, or INCONSISTENT under the assumptions)
    or None (the deadline passed).

    Runs ``runFull`` in chunks of at most ``chunk`` seconds, stopping a margin
    (a tenth of the time left, at most a second) short of the deadline, since
    Exact overruns a timeout (module docstring).
    """
    solver.clearAssumptions()
    assumptions = list(assumptions)
    if assumptions:
        solver.setAssumptions(assumptions)
    while True:
        remaining = deadline.remaining()
        if remaining is None:
            ask = chunk
        else:
            if remaining <= 0:
                return None
            ask = max(0.001, min(chunk, remaining - min(1.0, 0.1 * remaining)))
        state = solver.runFull(False, ask)
        if state == "SAT":
            return True
        if state in ("UNSAT", "INCONSISTENT"):
            return False
        if state != "TIMEOUT":  # pragma: no cover - Exact documents no other state
            raise RuntimeError(f"Exact answered {state!r}")


# -- MILP --------------------------------------------------------------------------

#: The MILP backends, by the name engines and the command line use.
MILP_BACKENDS = ("highs", "cbc")

_TOLERANCE = 1e-6

#: A solve that ran this fraction of its time limit or more may have been cut short.
_LIMIT_USED = 0.9

#: Solvers write "no bound" as a huge number (CBC prints 1.79769e+308 when a
#: time limit stops it before the root LP); anything this large is no bound.
_NO_BOUND = 1e20


@contextmanager
def quiet_stdout() -> Iterator[None]:
    """Point file descriptor 1 at /dev/null (C-level prints included), then restore it."""
    try:
        sys.stdout.flush()
        saved = os.dup(1)
    except (OSError, ValueError):  # no real stdout (e.g. captured): nothing to protect
        yield
        return
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)
        os.close(devnull)


def milp_backend(name: str = "auto") -> str:
    """``highs`` or ``cbc``; ``auto`` is HiGHS when highspy is installed, else CBC."""
    if name == "auto":
        return "highs" if importlib.util.find_spec("highspy") is not None else "cbc"
    if name not in MILP_BACKENDS:
        raise EngineUnavailable(f"unknown MILP backend {name!r}; choose one of auto, {', '.join(MILP_BACKENDS)}")
    return name


#: The gaps at which a solve of an objective that takes only whole values may stop: HiGHS's defaults
#: (mip_rel_gap 1e-4, mip_abs_gap 1e-6) let it stop with an incumbent of 20000 and a bound of 19998.5,
#: which proves only 19999; with no relative gap and an absolute gap of half a unit, the bound rounded
#: up is the incumbent when the solver says optimal.
INTEGRAL_GAPS = {"gapRel": 0.0, "gapAbs": 0.5}


def milp_solver(backend: str, time_limit: float | None, log_path: str | None = None, *,
                integral: bool = False) -> Any:
    """A silent PuLP solver for ``backend`` with robustcheck's one choice of options.

    The HiGHS thread count is left at its default everywhere (see the module
    docstring for why it must never differ between solves). CBC writes its
    log to ``log_path`` when given, which is where its lower bound is read.
    ``integral``: the objective takes only whole values (integer
    coefficients on integer variables), so the gaps are :data:`INTEGRAL_GAPS`.
    """
    import pulp

    gaps: dict[str, float] = dict(INTEGRAL_GAPS) if integral else {}
    if backend == "highs":
        return pulp.HiGHS(msg=False, timeLimit=time_limit, **gaps)
    limit = None if time_limit is None else max(0.01, time_limit)
    coin = pulp.COIN_CMD(msg=False, timeLimit=limit, logPath=log_path, **gaps)
    if coin.available():
        return coin
    legacy = getattr(pulp, "PULP_CBC_CMD", None)  # PuLP 3's bundled CBC, gone in PuLP 4
    if legacy is None:
        raise EngineUnavailable("no CBC solver found: install it with pip install 'robustcheck-verifier[cbc]'")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        return legacy(msg=False, timeLimit=limit, logPath=log_path, **gaps)


def new_variable(problem: Any, name: str, low: float | None = None, high: float | None = None,
                 cat: str = "Continuous") -> Any:
    """A variable attached to ``problem`` (PuLP's ``add_variable``; the old constructor before PuLP 3.3)."""
    if hasattr(problem, "add_variable"):
        return problem.add_variable(name, low, high, cat=cat)
    import pulp

    return pulp.LpVariable(name, lowBound=low, upBound=high, cat=cat)


@dataclass(frozen=True)
class MilpAnswer:
    """What a MILP solve proved.

    ``state``: ``optimal`` (optimality proved), ``infeasible`` (proved),
    ``feasible`` (an integer point, optimality not proved: a limit stopped
    the solver) or ``unknown`` (no point, no proof). ``bound`` is the
    solver's proved lower bound on a minimised objective (None when it
    gave none); ``objective`` the value of the point found.
    """

    state: str
    bound: float | None = None
    objective: float | None = None

    @property
    def has_point(self) -> bool:
        return self.state in ("optimal", "feasible")

    def lower_bound(self, cap: int | None = None) -> int:
        """The proved lower bound on an integer objective: the optimum when proved, else the ceiling of
        the solver's bound (after a small tolerance), at least 0 and at most ``cap``."""
        value = self.objective if self.state == "optimal" else self.bound
        if value is None or not math.isfinite(value) or abs(value) >= _NO_BOUND:
            proved = 0
        else:
            proved = max(0, math.ceil(value - _TOLERANCE))
        return proved if cap is None else min(cap, proved)


def _cbc_lower_bound(log_path: str) -> float | None:
    try:
        with open(log_path, encoding="utf-8", errors="replace") as log:
            text = log.read()
    except OSError:
        return None
    found = re.findall(r"Lower bound:\s*(-?[0-9.eE+-]+)", text) or re.findall(r"best possible\s*(-?[0-9.eE+-]+)", text)
    try:
        value = float(found[-1]) if found else None
    except ValueError:
        return None
    return value if value is not None and math.isfinite(value) and abs(value) < _NO_BOUND else None


def _highs_bound(problem: Any) -> float | None:
    try:
        value = float(problem.solverModel.getInfo().mip_dual_bound)
    except (AttributeError, TypeError, ValueError):
        return None
    return value if math.isfinite(value) and abs(value) < _NO_BOUND else None


@contextmanager
def _log_folder(backend: str) -> Iterator[str | None]:
    """A temporary folder for CBC's log (its lower bound is read from it), removed afterwards; HiGHS,
    which reports its bound through its API, needs none (and so runs with no writable TMPDIR).

    Raises
    ------
    EngineUnavailable
        When CBC is asked for and no temporary folder can be made.
    """
    if backend != "cbc":
        yield None
        return
    try:
        folder = tempfile.TemporaryDirectory(prefix="robustcheck-milp-")
    except OSError as error:
        raise EngineUnavailable(f"the cbc solver needs a writable temporary folder (TMPDIR): {error}") from None
    with folder as path:
        yield path


def solve_milp(problem: Any, backend: str, deadline: Deadline, *, integral: bool = False) -> MilpAnswer:
    """Solve a PuLP problem with ``backend`` ("highs" or "cbc") within the deadline, quietly.

    Reads ``sol_status``, never just ``status``: see the module docstring.
    ``integral``: the objective takes only whole values (:func:`milp_solver`).
    """
    import pulp

    remaining = deadline.remaining()
    if remaining is not None and remaining <= 0:
        return MilpAnswer("unknown")
    with _log_folder(backend) as folder:
        log_path = os.path.join(folder, "cbc.log") if folder is not None else None
        solver = milp_solver(backend, remaining, log_path, integral=integral)
        started = time.monotonic()
        with quiet_stdout():
            problem.solve(solver)
        used = time.monotonic() - started
        bound = _highs_bound(problem) if backend == "highs" else _cbc_lower_bound(log_path or "")
    expression = getattr(problem, "objective", None)
    objective = expression.value() if expression is not None else None
    if problem.status == pulp.LpStatusInfeasible:
        # CBC whose time limit runs out inside its preprocessing logs "Pre-processing
        # says infeasible" and PuLP reports Infeasible: not a proof. An infeasibility
        # counts only from a solve that ended before its limit.
        if remaining is not None and used >= _LIMIT_USED * remaining:
            return MilpAnswer("unknown", None)
        return MilpAnswer("infeasible", bound)
    if problem.sol_status == pulp.LpSolutionOptimal and problem.status == pulp.LpStatusOptimal:
        return MilpAnswer("optimal", bound, objective)
    if problem.sol_status == pulp.LpSolutionIntegerFeasible:
        return MilpAnswer("feasible", bound, objective)
    return MilpAnswer("unknown", bound)
