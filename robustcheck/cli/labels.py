"""The command line's node lists: ``a,b,c`` with integer ranges such as ``22..28``.

Used by ``--leaders``, ``--set``, ``--adversaries``, ``--fixed`` and
``--candidates``; a token names a node by the text of its label, so the same
list works whatever format the graph came from.

Syntax
    Items are separated by commas; spaces around an item are ignored. An item
    is a label's text, or an integer range ``a..b`` (both ends included), or a
    quoted label ``"..."`` in double quotes, which is taken literally: it may
    contain commas, ``..`` and spaces, and ``""`` inside it stands for one
    double quote. networkx's tuple nodes (hypercubes, grids) have labels such
    as ``(0, 0, 0, 0)``::

        --leaders '"(0, 0, 0, 0)","(1, 1, 1, 1)"'

    The empty list (``--leaders ''``) is the empty set, a legal question
    (strong r-robustness then fails with C = V for r >= 1,
    docs/definitions.md, *Edge cases*).

Files
    ``--leaders-file FILE`` (:func:`read_node_file`) holds one label per line,
    taken literally (no quotes, ranges or comments); blank lines are skipped,
    and an empty file is the empty set.

Ranges are checked against the graph before they are expanded: a range
longer than the graph has nodes is refused at its first member that is not a
node, after at most n + 1 look-ups, whatever its length.
"""

from __future__ import annotations

from collections.abc import Hashable

from ..errors import InvalidParameter, brief
from ..graph import Digraph, did_you_mean
from ..io._common import INTEGER, read_text_file

__all__ = ["parse_node_list", "split_node_list", "read_node_file"]


def split_node_list(text: str, what: str = "--leaders") -> list[tuple[str, bool]]:
    """The items of a node list as ``(text, quoted)`` pairs.

    Raises InvalidParameter on an unterminated quote, text after a closing
    quote, or an empty item (``1,,2``). The empty string has no items.

    >>> split_node_list('1, "(0, 1)" ,22..24')
    [('1', False), ('(0, 1)', True), ('22..24', False)]
    >>> split_node_list('"a""b"')
    [('a"b', True)]
    """
    if not text.strip():
        return []
    items: list[tuple[str, bool]] = []
    position, size = 0, len(text)
    while True:
        while position < size and text[position] in " \t":
            position += 1
        if position < size and text[position] == '"':
            chunk: list[str] = []
            position += 1
            while True:
                close = text.find('"', position)
                if close < 0:
                    raise InvalidParameter(f"{what}: unterminated quote in {text!r} (a quoted label ends with \")")
                chunk.append(text[position:close])
                if text.startswith('""', close):  # "" inside quotes is one "
                    chunk.append('"')
                    position = close + 2
                    continue
                position = close + 1
                break
            while position < size and text[position] in " \t":
                position += 1
            if position < size and text[position] != ",":
                raise InvalidParameter(f"{what}: unexpected text after the quoted label {''.join(chunk)!r} in "
                                       f"{text!r} (separate items with commas)")
            items.append(("".join(chunk), True))
        else:
            comma = text.find(",", position)
            end = size if comma < 0 else comma
            token = text[position:end].strip()
            if not token:
                raise InvalidParameter(f"{what}: empty item in {text!r}")
            if '"' in token:
                raise InvalidParameter(f"{what}: a quote inside the item {token!r}; quote the whole label, "
                                       'as in "(0, 1)", and write a quote inside it as ""')
            items.append((token, False))
            position = end
        if position >= size:
            return items
        position += 1  # the comma
        if position >= size or not text[position:].strip():
            raise InvalidParameter(f"{what}: empty item in {text!r}")


class _Labels:
    """The graph's labels by text, with the texts that name two labels."""

    def __init__(self, D: Digraph) -> None:
        texts = list(map(str, D.labels))
        self.by_text: dict[str, Hashable] = dict(zip(texts, D.labels))
        self.ambiguous: set[str] = set()
        if len(self.by_text) < len(texts):  # some text names two labels; never resolve it
            seen: set[str] = set()
            for label_text in texts:
                if label_text in seen:
                    self.ambiguous.add(label_text)
                seen.add(label_text)

    def get(self, member: str, what: str, hint: bool = True) -> Hashable:
        if member not in self.by_text:
            raise InvalidParameter(f"{what} names {brief(member, 200)}, which is not a node of the graph"
                                   + (self._hint(member) if hint else "")
                                   + did_you_mean(brief(member, 200), self.by_text))
        if member in self.ambiguous:
            raise InvalidParameter(f"{what}: {member!r} matches more than one node label "
                                   "(for example the number and the string)")
        return self.by_text[member]

    def _hint(self, member: str) -> str:
        """Point at the quoting syntax when the token is the start of a label with commas."""
        if "," in member:
            return ""
        for label_text in self.by_text:
            if "," in label_text and label_text.startswith(member):
                return (f"; labels containing commas must be quoted, e.g. '\"{label_text}\"', "
                        "or listed one per line with --leaders-file")
        return ""


def _range(labels: _Labels, token: str, what: str) -> list[Hashable]:
    """The members of ``a..b``, each checked; never more than n + 1 look-ups."""
    low, _, high = token.partition("..")
    if not (INTEGER.match(low.strip()) and INTEGER.match(high.strip())):
        raise InvalidParameter(f"{what}: {brief(token)} is not an integer range such as 22..28")
    # An end with more digits than any label's text is no node's text; the loop below stops at the
    # first non-node anyway, so such an end is capped instead of being converted (int() of more than
    # 4300 digits is a ValueError, and a long int is slow to build).
    longest = max(map(len, labels.by_text), default=0) + 1
    if len(low.strip().lstrip("+-")) > longest:
        raise InvalidParameter(f"{what}: the range {brief(token)} starts at a number with "
                               f"{len(low.strip())} characters, which is not a node of the graph")
    a = int(low)
    if len(high.strip().lstrip("+-")) > longest:
        if high.strip().startswith("-"):
            raise InvalidParameter(f"{what}: the range {brief(token)} is empty")
        b = a + len(labels.by_text) + 1  # past every node: the loop stops at the first non-node
    else:
        b = int(high)
    if a > b:
        raise InvalidParameter(f"{what}: the range {brief(token)} is empty")
    members: list[Hashable] = []
    # The labels are distinct, so at most n members can be nodes: the loop stops
    # at the first one that is not (by n + 1 steps at the latest), before any
    # long range is built.
    for value in range(a, b + 1):
        members.append(labels.get(str(value), what))
    return members


def parse_node_list(D: Digraph, text: str, what: str = "--leaders") -> list[Hashable]:
    """Resolve ``a,b,c`` (with integer ranges ``22..28`` and quoted labels ``"(0, 1)"``) to labels of ``D``.

    The labels come back in node order, each once. A token matches the label
    whose text (``str(label)``) it is; an unquoted label that itself contains
    ``..`` matches before any range reading. An empty string is the empty
    list. See the module notes for the syntax.

    Raises
    ------
    InvalidParameter
        For a token or range member that is not a node, a token that matches
        two labels (such as ``1`` and ``"1"`` in a JSON file), an empty item,
        an unterminated quote, or a malformed or empty range.

    Examples
    --------
    >>> D = Digraph.from_edges(range(20, 30), [])
    >>> parse_node_list(D, "29,22..24")
    [22, 23, 24, 29]
    >>> T = Digraph.from_edges(["(0, 0)", "(0, 1)", "(1, 0)"], [])
    >>> parse_node_list(T, '"(1, 0)", "(0, 0)"')
    ['(0, 0)', '(1, 0)']
    """
    labels = _Labels(D)
    chosen: set[Hashable] = set()
    for token, quoted in split_node_list(text, what):
        if not quoted and ".." in token and token not in labels.by_text:
            chosen.update(_range(labels, token, what))
        else:
            chosen.add(labels.get(token, what))
    return sorted(chosen, key=D.index.__getitem__)  # node order


def read_node_file(D: Digraph, path: str, what: str = "--leaders-file") -> list[Hashable]:
    """The labels listed in ``path``, one per line, taken literally, in node order.

    Surrounding whitespace is ignored and blank lines are skipped; an empty
    file is the empty list. Raises GraphInputError when the file cannot be
    read and InvalidParameter (naming the file and line) for a line that is
    not a node.
    """
    text = read_text_file(path, "label list")
    labels = _Labels(D)
    chosen: set[Hashable] = set()
    for number, line in enumerate(text.splitlines(), start=1):
        token = line.strip()
        if token:
            chosen.add(labels.get(token, f"{what} {path}, line {number},", hint=False))
    return sorted(chosen, key=D.index.__getitem__)
