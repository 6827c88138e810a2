"""Exceptions raised by robustcheck.

Every exception subclasses :class:`RobustcheckError` and, where it fits, a
builtin, so callers may catch either ``RobustcheckError`` or ``ValueError``.
The command line turns each of them into a one-line message and exit status 2,
except :class:`InternalError`, which signals a bug in robustcheck itself.
"""

from __future__ import annotations

__all__ = [
    "RobustcheckError",
    "GraphInputError",
    "InvalidParameter",
    "EngineUnavailable",
    "InternalError",
    "OutputError",
    "brief",
    "Interrupted",
]


def brief(value: object, limit: int = 60) -> str:
    """``repr(value)`` for an error message: at most ``limit`` characters, and never an error itself.

    An int beyond CPython's digit limit for ``str()`` (``10**5000``) is
    described by its size instead, so that the message about a bad value can
    always be built.

    >>> brief(10**5000)
    '<an integer of 16610 bits>'
    >>> brief("x" * 100)[-5:]
    'xx...'
    """
    try:
        text = repr(value)
    except ValueError:
        return f"<an integer of {value.bit_length()} bits>" if isinstance(value, int) else "<unprintable value>"
    return text if len(text) <= limit else text[:limit - 3] + "..."


class RobustcheckError(Exception):
    """Base class of every error robustcheck raises on purpose."""


class GraphInputError(RobustcheckError, ValueError):
    """A graph file is missing, unreadable or malformed.

    The message names the file (``path``) and the problem.
    """

    def __init__(self, path: object, problem: str) -> None:
        self.path = str(path)
        self.problem = problem
        super().__init__(f"{self.path}: {problem}")


class InvalidParameter(RobustcheckError, ValueError):
    """A property parameter (r, s, F, a set or a leader set) is out of range."""


class EngineUnavailable(RobustcheckError, ValueError):
    """The requested engine does not exist, is not installed, does not support
    the property, or refuses the instance (for example, it is too large)."""


class OutputError(InvalidParameter):
    """An output file or directory may not, or cannot, be written (see :mod:`robustcheck.files`).

    A kind of :class:`InvalidParameter`: the output path is a parameter of
    the command, and the message names it.
    """


class InternalError(RobustcheckError, RuntimeError):
    """An engine produced a certificate that the trusted definitions reject.

    This is a bug in robustcheck, never a verdict about the user's graph.
    """


class Interrupted(KeyboardInterrupt):
    """Ctrl-C stopped an anytime computation (:func:`robustcheck.api.measure`).

    A KeyboardInterrupt, so a caller that does not look for it still stops;
    ``partial`` is what had been proved by then (a result marked
    ``interrupted``), for a caller that wants to show it.
    """

    def __init__(self, partial: object) -> None:
        super().__init__("interrupted")
        self.partial = partial
