"""Solve a certification CNF with a proof-logging solver, stream the DRAT proof to a file, check it.

The solver is CaDiCaL 1.9.5 through python-sat (``Cadical195(with_proof=True)``),
built here rather than through ``robustcheck.engines.solvers`` so that nothing
of the engines is on the certified path. python-sat has no option that names
a proof file: CaDiCaL writes its binary DRAT trace into an anonymous temporary
file (``tempfile.TemporaryFile``, gone when the solver is deleted), and
``get_proof()`` would read all of it into a list of strings (after a
``strip()`` that can cut a binary proof short). So the trace is read here in
chunks of :data:`CHUNK` bytes, decoded to text DRAT by :func:`drat_text`, and
streamed into the user's file by :mod:`robustcheck.files`.

The checkers share no code with the solver: ``dratify`` (pure Python, with the
Rust checker of ``cdclkit-native`` when installed) and, where it is on PATH,
``drat-trim``. Every checker that runs must say VERIFIED.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from typing import Any, BinaryIO

from ..errors import EngineUnavailable
from ..pacing import FIRST_BUDGET, next_budget

__all__ = ["SolveOutcome", "CheckOutcome", "solve", "drat_text", "check", "require_checker", "checker_names",
           "Hashing", "CHUNK"]

CHUNK = 1 << 20
INSTALL = "pip install 'robustcheck-verifier[certify]' (from a checkout: pip install -e '.[certify]')"


def require_checker() -> None:
    """Raise EngineUnavailable (one line) unless dratify can be imported."""
    try:
        import dratify  # noqa: F401
    except ImportError:
        raise EngineUnavailable(f"certification needs the proof checker dratify: {INSTALL}") from None


def _dratify() -> tuple[Any, str]:
    """The dratify module, with the native checker registered when cdclkit-native is installed, and its name."""
    require_checker()
    import dratify

    if not dratify.native_available():
        try:
            import cdclkit_native

            dratify.register_native(cdclkit_native)
        except Exception:  # not installed, or a broken wheel: the pure-Python checker is complete
            pass
    engine = "native" if dratify.native_available() else "pure Python"
    return dratify, f"dratify {dratify.__version__} ({engine})"


def checker_names() -> list[str]:
    """The checkers :func:`check` would run, e.g. ``["dratify 0.1.10 (native)", "drat-trim"]``."""
    names = [_dratify()[1]]
    if shutil.which("drat-trim"):
        names.append("drat-trim")
    return names


class Hashing:
    """Wraps an iterable of byte chunks, counting bytes and lines and hashing them as they pass."""

    def __init__(self, chunks: Iterable[bytes]) -> None:
        self.chunks = chunks
        self.sha = hashlib.sha256()
        self.size = 0
        self.lines = 0

    def __iter__(self) -> Iterator[bytes]:
        for chunk in self.chunks:
            self.sha.update(chunk)
            self.size += len(chunk)
            self.lines += chunk.count(b"\n")
            yield chunk

    @property
    def sha256(self) -> str:
        return self.sha.hexdigest()


def drat_text(binary: BinaryIO) -> Iterator[bytes]:
    """Decode a binary DRAT stream ('a'/'d', variable-length literals 2v / 2v+1, 0 ends a clause) into text DRAT.

    Raises ValueError on a byte that cannot start a step, or a proof cut in the middle of a step.
    """
    out: list[str] = []
    lits: list[str] = []
    start = True
    value = shift = 0
    while True:
        chunk = binary.read(CHUNK)
        if not chunk:
            break
        for byte in chunk:
            if start:
                if byte == 97:
                    lits = []
                elif byte == 100:
                    lits = ["d"]
                else:
                    raise ValueError(f"binary DRAT: byte {byte} cannot start a step")
                start = False
            elif byte == 0 and shift == 0:
                lits.append("0")
                out.append(" ".join(lits))
                start = True
            else:
                value |= (byte & 0x7F) << shift
                shift += 7
                if not byte & 0x80:
                    lits.append(str(-(value >> 1) if value & 1 else value >> 1))
                    value = shift = 0
        if out:
            yield ("\n".join(out) + "\n").encode("ascii")
            out = []
    if not start:
        raise ValueError("binary DRAT: the proof ends in the middle of a step")


@dataclass
class SolveOutcome:
    """``status``: "unsat" (the proof is in ``proof``, a binary file to read), "sat" (``model``) or "limit"."""

    status: str
    seconds: float
    model: list[int] | None = None
    solver: str = ""


def solve(cnf_text: str, time_limit: float | None, on_unsat: Any) -> SolveOutcome:
    """Solve the DIMACS ``cnf_text`` with proof logging; on UNSAT call ``on_unsat(binary_proof_file)``.

    The proof file is only valid during that call (it belongs to the solver).
    """
    import pysat
    import pysolvers
    from pysat.formula import CNF
    from pysat.solvers import Cadical195

    name = f"CaDiCaL 1.9.5 (python-sat {pysat.__version__}, proof logging on)"
    clauses = CNF(from_string=cnf_text).clauses
    start = time.perf_counter()
    with Cadical195(bootstrap_with=clauses, with_proof=True) as solver:
        # CaDiCaL in python-sat has no interrupt(): under a time limit it runs in conflict budgets, the clock
        # checked between them; the proof trace simply continues from one call to the next.
        answer: bool | None
        try:
            if time_limit is None:
                answer = bool(solver.solve())
            else:
                # Each chunk sized from the last one's pace (robustcheck.pacing, as the engines do), so the
                # limit is overrun by a fraction of a second.
                budget = FIRST_BUDGET
                while True:
                    solver.conf_budget(budget)
                    began = time.perf_counter()
                    answer = solver.solve_limited()
                    left = time_limit - (time.perf_counter() - start)
                    if answer is not None or left <= 0:
                        break
                    budget = next_budget(budget, time.perf_counter() - began, left)
        except Exception as error:  # python-sat reports Ctrl-C as pysolvers.error: make it the usual KeyboardInterrupt
            if type(error).__module__ == "pysolvers" and "keyboard interrupt" in str(error).lower():
                raise KeyboardInterrupt from None
            raise
        seconds = time.perf_counter() - start
        if answer is None:
            return SolveOutcome("limit", seconds, solver=name)
        if answer:
            return SolveOutcome("sat", seconds, model=solver.get_model(), solver=name)
        pysolvers.flushpr(solver.prfp)  # the trace is written through a C FILE*: flush it before reading
        solver.prfile.seek(0)
        on_unsat(solver.prfile)
        return SolveOutcome("unsat", seconds, solver=name)


@dataclass
class CheckOutcome:
    """One checker's verdict on one proof."""

    checker: str
    verified: bool
    seconds: float
    reason: str = ""

    def to_dict(self) -> dict[str, Any]:
        return {"checker": self.checker, "verdict": "VERIFIED" if self.verified else "REJECTED",
                "seconds": round(self.seconds, 6), "reason": self.reason}


@dataclass
class Checked:
    outcomes: list[CheckOutcome] = field(default_factory=list)

    @property
    def verified(self) -> bool:
        return bool(self.outcomes) and all(o.verified for o in self.outcomes)


def _die_with_parent() -> None:  # pragma: no cover - runs in the child
    if sys.platform.startswith("linux"):
        import ctypes

        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG


def _drat_trim(program: str, cnf_path: str, proof_path: str, time_limit: float | None) -> CheckOutcome:
    start = time.perf_counter()
    timeout = None if time_limit is None else max(time_limit, 1.0)
    try:
        done = subprocess.run([program, cnf_path, proof_path], capture_output=True, timeout=timeout,
                              preexec_fn=_die_with_parent, check=False)
    except subprocess.TimeoutExpired:
        return CheckOutcome("drat-trim", False, time.perf_counter() - start, "time limit reached")
    seconds = time.perf_counter() - start
    lines = done.stdout.decode("utf-8", "replace").splitlines()
    verified = any(line.strip() == "s VERIFIED" for line in lines)
    return CheckOutcome("drat-trim", verified, seconds, "s VERIFIED" if verified else "s NOT VERIFIED")


def check(cnf: bytes, proof_path: str | os.PathLike, *, cnf_path: str | os.PathLike | None = None,
          time_limit: float | None = None, engine: str = "auto") -> Checked:
    """Check the text DRAT proof at ``proof_path`` against the DIMACS bytes ``cnf``.

    dratify always runs (``engine`` as in ``dratify.check_proof``); drat-trim runs too when it is on
    PATH and ``cnf_path`` (a file holding exactly ``cnf``) is given.
    """
    dratify, name = _dratify()
    if engine == "python":
        name = f"dratify {dratify.__version__} (pure Python)"
    result = Checked()
    start = time.perf_counter()
    try:
        formula = dratify.parse_dimacs(cnf.decode("ascii"))
        with open(proof_path, "rb") as handle:
            text = handle.read().decode("ascii")
        verdict = dratify.check_proof(formula, text, engine=engine)
        result.outcomes.append(CheckOutcome(name, bool(verdict.ok), time.perf_counter() - start, str(verdict.reason)))
    except (ValueError, UnicodeDecodeError) as error:
        result.outcomes.append(CheckOutcome(name, False, time.perf_counter() - start,
                                            f"unreadable proof: {str(error)[:120]}"))
    program = shutil.which("drat-trim")
    if program and cnf_path is not None:
        result.outcomes.append(_drat_trim(program, str(cnf_path), str(proof_path), time_limit))
    return result
