"""How long the next chunk of a solver without an interrupt may run: its conflict budget from the last chunk's pace.

CaDiCaL in python-sat has no ``interrupt()``, so a solve under a time limit
runs in chunks of a conflict budget, the clock read between them. Both the
engines (:mod:`robustcheck.engines.solvers`) and the proof logging of
``--certify`` (:mod:`robustcheck.certify.prove`, which imports nothing from
the engines) size their chunks here. The size only decides when the clock is
read; it has no part in any answer or proof.
"""

from __future__ import annotations

__all__ = ["FIRST_BUDGET", "LEAST_BUDGET", "CHUNK_S", "next_budget"]

#: Conflict budget of the first chunk, and the least a chunk is given.
FIRST_BUDGET, LEAST_BUDGET = 1000, 100

#: Longest a chunk is meant to run, in seconds; a chunk is also meant to take at
#: most half the time left before the deadline (:func:`next_budget`).
CHUNK_S = 0.5


def next_budget(budget: int, seconds: float, remaining: float) -> int:
    """The conflict budget of the next chunk, after one of ``budget`` conflicts took ``seconds``.

    Twice the last budget, but no more than the last chunk's pace would fit
    into :data:`CHUNK_S` or half of the ``remaining`` seconds, whichever is
    less, and never below :data:`LEAST_BUDGET`. Halving the time left makes the
    chunks shrink as the deadline nears, so only a pace more than twice as slow
    as the last chunk's can carry the solve past it. (With a budget that simply
    doubled up to 20,000 conflicts, a 5 s limit ran to 7.2-7.5 s on dense
    G(n, 0.5) at load 2.)
    """
    target = min(CHUNK_S, remaining / 2)
    fit = budget * 2 if seconds <= 0 else int(budget * target / seconds)
    return max(LEAST_BUDGET, min(budget * 2, fit))
