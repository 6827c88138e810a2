"""Tokenising edge lists and adjacency lists: the numpy fast path, and explicit delimiters.

:func:`delimited_lines` splits lines at a given delimiter (``--delimiter``),
for files whose labels contain spaces. The rest of this module is the
vectorised reading of files whose labels are all integers:

The general readers (:func:`~robustcheck.io._common.token_lines`) look at one
line at a time in Python, which takes tens of seconds on a file with millions
of lines. Most big files are only integers, spaces and line breaks; for those,
:func:`integer_tokens` finds every token, its value and whether it begins a
line with a few numpy passes over the bytes, and :func:`first_appearance`
numbers the labels in order of first appearance.

Comments are removed first, exactly where the general reader ends them. Both
give up (return None) on anything else, so that the general reader, with its
exact rules and messages, handles it: any other character (letters, commas,
non-ASCII, vertical tab, form feed, ...), a token that is not a canonical
decimal integer (``022``, ``-0``, ``1-2``), one with more than 18
characters, or a file with no token at all. Outside its comments, a
file they accept has no bad tokens and only canonical integers, so the
general reader would turn every label into an int, exactly as they do.
"""

from __future__ import annotations

import re
import warnings
from collections.abc import Iterator

import numpy as np

from ..errors import GraphInputError

__all__ = ["integer_tokens", "first_appearance", "delimited_lines"]

#: The only bytes the fast path accepts: digits, minus, space, tab, CR, LF.
_ALLOWED = b"0123456789- \t\r\n"
_SPACE, _LF, _CR, _MINUS, _ZERO, _ONE, _NINE = 32, 10, 13, 45, 48, 49, 57

#: Tokens longer than this might not fit in an int64 (18 digits always do).
_MAX_LENGTH = 18

#: A comment: from ``#`` to the end of its line, where :meth:`str.splitlines`
#: would end it (so the general reader drops exactly the same text).
_COMMENT = re.compile("#[^\n\r\x0b\x0c\x1c\x1d\x1e\x85\u2028\u2029]*")

#: A ``%`` comment line (KONECT files): a line whose first token starts with ``%``. ``^`` finds only the
#: starts of lines after LF (and of the text); a ``%`` left elsewhere sends the file to the general reader.
_PERCENT = re.compile("^[ \t]*%[^\n\r\x0b\x0c\x1c\x1d\x1e\x85\u2028\u2029]*", re.MULTILINE)


def integer_tokens(text: str) -> tuple[np.ndarray, np.ndarray] | None:
    """The tokens of ``text`` as int64 values, and for each whether it begins a line.

    Comments (``#`` to the end of the line, and lines starting with ``%``) are ignored. Lines end at LF,
    CR LF or CR, as :meth:`str.splitlines` ends them; the tokens of a line
    are separated by spaces and tabs. Returns None unless every token is a
    canonical decimal integer of at most 18 characters and the text has no
    other characters (see the module notes).
    """
    if "#" in text:
        text = _COMMENT.sub("", text)
    if "%" in text:
        text = _PERCENT.sub("", text)
    if not text.isascii():
        return None
    data = text.encode("ascii")
    if data.translate(None, _ALLOWED):
        return None  # a character the fast path does not handle
    byte = np.frombuffer(data, dtype=np.uint8)
    inside = byte > _SPACE  # a digit or a minus sign: the only non-whitespace bytes left
    edges = np.flatnonzero(inside[1:] != inside[:-1])
    edges += 1
    if inside.size and inside[0]:
        edges = np.concatenate(([0], edges))
    if inside.size and inside[-1]:
        edges = np.concatenate((edges, [inside.size]))
    starts, ends = edges[0::2], edges[1::2]
    if not starts.size:
        return None
    length = ends - starts
    if int(length.max()) > _MAX_LENGTH:
        return None
    head = byte[starts]
    negative = head == _MINUS
    minus = int(np.count_nonzero(negative))
    if data.count(b"-") != minus:
        return None  # a minus sign inside a token, such as 1-2
    if minus:
        if int(length[negative].min()) < 2:
            return None  # a lone "-"
        second = byte[starts[negative] + 1]
        if bool(((second < _ONE) | (second > _NINE)).any()):
            return None  # -0, -07
    if bool(((head == _ZERO) & (length > 1)).any()):
        return None  # a leading zero: 022 stays a string
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            values = np.fromstring(data, dtype=np.int64, sep=" ")
        except (ValueError, Warning, AttributeError):  # AttributeError: a numpy without fromstring
            return None
    if values.size != starts.size:
        return None
    # A token begins a line iff the whitespace before it holds a line break.
    # The gap between two tokens usually is one byte (or CR LF): look at its
    # first and last byte, and count breaks only in the few longer gaps.
    gap_start, gap_end = ends[:-1], starts[1:]
    first_byte, last_byte = byte[gap_start], byte[gap_end - 1]
    broken = (first_byte == _LF) | (first_byte == _CR) | (last_byte == _LF) | (last_byte == _CR)
    unsure = np.flatnonzero(~broken & (gap_end - gap_start > 2))
    if unsure.size:
        breaks = np.cumsum((byte == _LF) | (byte == _CR), dtype=np.int64)
        broken[unsure] = breaks[gap_end[unsure] - 1] > breaks[gap_start[unsure] - 1]
    begins = np.empty(starts.size, dtype=bool)
    begins[0] = True
    begins[1:] = broken
    return values, begins


def first_appearance(values: np.ndarray) -> tuple[list[int], np.ndarray]:
    """The distinct values in order of first appearance, and each value's position in that list.

    Returns ``(labels, index)`` with ``labels[index[k]] == values[k]``; the
    labels are Python ints.
    """
    count = values.size
    low, high = int(values.min()), int(values.max())
    span = high - low + 1
    if span <= 2 * count + 65536:  # labels dense enough for direct tables (0..n-1 and the like)
        offset = values - low
        first = np.full(span, count, dtype=np.int64)
        np.minimum.at(first, offset, np.arange(count, dtype=np.int64))
        present = np.flatnonzero(first < count)
        by_appearance = present[np.argsort(first[present], kind="stable")]
        rank = np.empty(span, dtype=np.int64)
        rank[by_appearance] = np.arange(by_appearance.size, dtype=np.int64)
        return (by_appearance + low).tolist(), rank[offset]
    order = np.argsort(values, kind="stable")  # equal values keep file order: the first comes first
    ordered = values[order]
    new = np.empty(count, dtype=bool)
    new[0] = True
    np.not_equal(ordered[1:], ordered[:-1], out=new[1:])
    group = np.cumsum(new) - 1  # for each sorted position, its value's rank by value
    appearance = np.argsort(order[new], kind="stable")  # value ranks in order of first appearance
    rank = np.empty(appearance.size, dtype=np.int64)
    rank[appearance] = np.arange(appearance.size, dtype=np.int64)
    index = np.empty(count, dtype=np.int64)
    index[order] = rank[group]
    return ordered[new][appearance].tolist(), index


def delimited_lines(path: str, text: str, delimiter: str) -> Iterator[tuple[int, list[str]]]:
    """(line number, tokens) for every non-blank line, split at ``delimiter``.

    ``#`` starts a comment and a line starting with ``%`` is one, as without a delimiter. Each token is stripped of
    surrounding whitespace, so ``a; b`` and ``a;b`` agree, and may contain any
    other character, spaces and commas included (a label such as ``Evelyn
    Jefferson`` or ``(0, 1)``). An empty token (``a;;b``, a trailing
    delimiter) is an error naming the line.
    """
    for number, raw in enumerate(text.splitlines(), start=1):
        if "#" in raw:
            raw = raw.split("#", 1)[0]
        if not raw.strip() or raw.lstrip().startswith("%"):
            continue
        tokens = [token.strip() for token in raw.split(delimiter)]
        if not all(tokens):
            raise GraphInputError(path, f"line {number}: an empty label between two {delimiter!r} delimiters "
                                        f"(or at the end of the line): {raw.strip()!r}")
        yield number, tokens
