"""Progress bars for long commands (``regress``, ``sweep``, ``measure``, ``verify``, ``leaders``), on stderr, through tqdm.

tqdm draws the bar, its rate and ETA, redraws at most a few times a second,
adapts to the terminal width and keeps nested bars apart. The command line
uses it only through :class:`Progress`, so every command's bar looks and
behaves the same:

* it goes to stderr, never stdout, so ``--json`` output stays one object;
* ``--quiet`` silences it; ``--progress`` (regress, sweep) draws it even when
  stderr is not a terminal; otherwise it appears only on a terminal, so logs
  and CI output get no carriage returns;
* :meth:`Progress.status` shows live text after the bar (``measure``'s
  current bounds, such as ``r in [2, 5]``), and :meth:`Progress.write`
  prints a line above it without tearing it;
* :meth:`Progress.ticking` keeps the clock of a line moving during one long
  call that reports nothing (``verify``, ``leaders``): tqdm's elapsed time is
  the one clock every line shows.

Example (a command's ``run``)::

    with progress_for(args, "regress", unit="check") as bar:
        outcomes = run_regression(discovered, executor, progress=bar)   # bar(done, total)

    with progress_for(args, "measure", unit="step") as bar:             # no total: a counter
        bar.status("r in [2, 5]")
        bar.update()
"""

from __future__ import annotations

import argparse
import sys
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from types import TracebackType
from typing import Any

__all__ = ["Progress", "progress_for", "progress_enabled"]


def progress_enabled(args: argparse.Namespace) -> bool | None:
    """False with ``--quiet``, True with ``--progress``, else None (draw only on a terminal)."""
    if getattr(args, "quiet", False):
        return False
    if getattr(args, "progress", False):
        return True
    return None


class Progress:
    """One progress bar on stderr; a no-op when disabled.

    Parameters
    ----------
    label
        Shown before the bar (the command's name).
    total
        The number of steps, or None for a counter without a bar (it can be
        set later by calling the object).
    unit
        The name of one step (``check``, ``configuration``).
    enabled
        True to draw it, False never, None only when stderr is a terminal.
    """

    def __init__(self, label: str, *, total: int | None = None, unit: str = "task",
                 enabled: bool | None = None, clock_only: bool = False) -> None:
        self.enabled = bool(sys.stderr.isatty()) if enabled is None else enabled
        self._bar: Any = None
        if not self.enabled:
            return  # nothing to draw, so tqdm is not even imported (a short verify stays light)
        from tqdm import tqdm

        # clock_only: one long call with no steps to count (verify, leaders): the label, the
        # elapsed time and the status text, without a counter that would read "0 steps".
        extra = {"bar_format": "{desc}: {elapsed}{postfix}"} if clock_only else {}

        # On a terminal a run shorter than half a second shows no bar at all;
        # a bar that was asked for (--progress) is drawn from the start.
        self._bar = tqdm(total=total, desc=label, unit=f" {unit}", file=sys.stderr, disable=False,
                         dynamic_ncols=True, mininterval=0.2, leave=True, delay=0.5 if enabled is None else 0,
                         **extra)

    def __call__(self, done: int, total: int | None = None) -> None:
        """The callback of :func:`robustcheck.executor.run_tasks`: ``done`` of ``total`` finished."""
        if not self.enabled:
            return
        if total is not None and total != self._bar.total:
            self._bar.total = total
        self._bar.update(done - self._bar.n)

    def update(self, steps: int = 1) -> None:
        """Advance by ``steps``."""
        if self.enabled:
            self._bar.update(steps)

    def status(self, text: str) -> None:
        """Live text after the bar, e.g. the current bounds of a measurement."""
        if self.enabled:
            from ._common import printable

            self._bar.set_postfix_str(printable(text), refresh=True)

    def write(self, message: str) -> None:
        """Print a line on stderr above the bar (or plainly, when there is no bar)."""
        from ._common import printable, say

        if self.enabled:
            self._bar.write(printable(message), file=sys.stderr)
        else:
            say(message, err=True)

    @contextmanager
    def ticking(self, text: str, every: float = 0.5) -> Iterator[None]:
        """Show ``text`` and redraw the line (its elapsed time) every ``every`` seconds until the block ends."""
        if not self.enabled:
            yield
            return
        self.status(text)
        stop = threading.Event()

        def tick() -> None:
            while not stop.wait(every):
                self._bar.refresh()

        thread = threading.Thread(target=tick, name="robustcheck-progress", daemon=True)
        thread.start()
        try:
            yield
        finally:
            stop.set()
            thread.join()

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, kind: type[BaseException] | None, value: BaseException | None,
                 traceback: TracebackType | None) -> None:
        self.close()


def progress_for(args: argparse.Namespace, label: str, **options: Any) -> Progress:
    """The :class:`Progress` a command draws, honouring ``--quiet`` and ``--progress`` in ``args``."""
    return Progress(label, enabled=progress_enabled(args), **options)
