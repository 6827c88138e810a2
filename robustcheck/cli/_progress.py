"""A one-line text progress bar on stderr (never stdout), drawn only on a terminal."""

from __future__ import annotations

import sys
import time

__all__ = ["ProgressBar"]


class ProgressBar:
    """``bar(done, total)`` redraws ``label [#####.....] done/total`` on stderr.

    When stderr is not a terminal it stays silent unless ``force`` is set,
    so logs and CI output are not filled with carriage returns.
    """

    def __init__(self, label: str, *, force: bool = False, width: int = 30) -> None:
        self.label, self.width = label, width
        self.enabled = force or sys.stderr.isatty()
        self.start = time.monotonic()
        self.drawn = False

    def __call__(self, done: int, total: int) -> None:
        if not self.enabled:
            return
        filled = self.width if total == 0 else self.width * done // total
        elapsed = time.monotonic() - self.start
        sys.stderr.write(f"\r{self.label} [{'#' * filled}{'.' * (self.width - filled)}] {done}/{total} "
                         f"{elapsed:5.1f}s")
        sys.stderr.flush()
        self.drawn = True

    def close(self) -> None:
        if self.drawn:
            sys.stderr.write("\n")
            sys.stderr.flush()
            self.drawn = False
