"""How every PuLP model in robustcheck is handed to a solver.

One place, because two of HiGHS's habits are process-wide:

* it prints a banner from C on the first solver object, straight to file
  descriptor 1, which would corrupt ``--json`` output; and
* its thread scheduler is global: once a solve has started it with one thread
  count, a later solve that asks for another count fails ("Not Solved").

So every HiGHS solve here is built by :func:`highs_solver` with the same
options, and runs inside :func:`quiet_stdout`.
"""

from __future__ import annotations

import importlib.util
import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["quiet_stdout", "highs_solver", "default_backend"]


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


def highs_solver(time_limit: float | None):
    """A silent PuLP HiGHS solver with robustcheck's one choice of options.

    The thread count is left at HiGHS's default everywhere (see the module
    docstring for why it must never differ between solves).
    """
    import pulp

    return pulp.HiGHS(msg=False, timeLimit=time_limit)


def default_backend() -> str:
    """``highs`` when highspy is installed, else ``cbc`` (bundled with PuLP)."""
    return "highs" if importlib.util.find_spec("highspy") is not None else "cbc"
