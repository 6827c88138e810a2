"""The fast paths for big graphs give exactly what the general paths give.

* :meth:`Digraph.from_index_arcs` (numpy index arrays) equals
  :meth:`Digraph.from_edges` on the same arcs: labels, in-neighbours,
  direction and the count of dropped self-loops.
* :attr:`Digraph.in_csr` is the same for both, and so are the peel engine's
  out-arc arrays (so the peel order does not depend on how a graph was built).
"""

from __future__ import annotations

import math
import random

import numpy as np
import pytest

from robustcheck.engines.peel import arrays
from robustcheck.graph import Digraph


def same_digraph(A: Digraph, B: Digraph) -> None:
    assert A.labels == B.labels
    assert [type(x) for x in A.labels] == [type(x) for x in B.labels]
    assert A.in_neighbors == B.in_neighbors
    assert all(type(j) is int for s in A.in_neighbors for j in s)
    assert A.directed == B.directed
    assert A.self_loops_dropped == B.self_loops_dropped


def arc_cases(count: int, seed: int):
    rng = random.Random(seed)
    for _ in range(count):
        n = rng.randint(1, 12)
        labels = rng.choice([list(range(n)), [f"v{i}" for i in range(n)], list(range(100, 100 + n))[::-1]])
        m = rng.randint(0, 3 * n * n)
        sources = [rng.randrange(n) for _ in range(m)]
        targets = [rng.randrange(n) for _ in range(m)]  # duplicates and self-loops included
        yield labels, sources, targets, rng.random() < 0.5


@pytest.mark.parametrize("labels, sources, targets, directed", list(arc_cases(60, seed=7)))
def test_from_index_arcs_equals_from_edges(labels, sources, targets, directed):
    fast = Digraph.from_index_arcs(labels, np.array(sources, dtype=np.int64), np.array(targets, dtype=np.int64),
                                   directed=directed)
    slow = Digraph.from_edges(labels, [(labels[j], labels[i]) for j, i in zip(sources, targets)], directed=directed)
    same_digraph(fast, slow)
    assert fast.index == slow.index
    for part_fast, part_slow in zip(fast.in_csr, slow.in_csr):
        assert part_fast.dtype == part_slow.dtype == np.int64
        assert np.array_equal(part_fast, part_slow)
        assert not part_fast.flags.writeable and not part_slow.flags.writeable
    start, flat = fast.in_csr
    assert [sorted(s) for s in slow.in_neighbors] == [flat[start[i]:start[i + 1]].tolist() for i in range(fast.n)]
    A, B = arrays(fast), arrays(slow)
    assert np.array_equal(A.start, B.start) and np.array_equal(A.targets, B.targets)
    for j in range(fast.n):
        assert A.targets[A.start[j]:A.start[j + 1]].tolist() == sorted(slow.out_neighbors[j])


def test_from_index_arcs_accepts_lists_and_empty_arcs():
    D = Digraph.from_index_arcs(["a"], [], [])
    assert (D.n, D.arc_count, D.self_loops_dropped) == (1, 0, 0)
    assert D.in_neighbors == (frozenset(),)


@pytest.mark.parametrize("labels, sources, targets, problem", [
    ([1, 2, 1], [0], [1], "duplicate node label 1"),
    ([1, 2], [0, 2], [1, 0], "outside 0..1"),
    ([1, 2], [-1], [0], "outside 0..1"),
    ([1, 2], [0, 1], [1], "2 sources but 1 targets"),
])
def test_from_index_arcs_rejects_what_from_edges_would(labels, sources, targets, problem):
    with pytest.raises(ValueError, match=problem):
        Digraph.from_index_arcs(labels, sources, targets)


# -- edge lists and adjacency lists: the numpy path against the line-by-line path ----

from robustcheck.errors import GraphInputError
from robustcheck.io import adjlist, edgelist, load_graph
from robustcheck.io._scan import first_appearance, integer_tokens

READERS = {"edgelist": edgelist, "adjlist": adjlist}


def integer_label(rng: random.Random, style: str) -> str:
    if style == "dense":
        return str(rng.randrange(12))
    if style == "negative":
        return str(rng.randrange(-6, 6))
    return str(rng.choice([0, 7, -7, 10**17, -(10**17) + 3, 999_999_999_999_999_999, 123456789012]))


def odd_label(rng: random.Random) -> str:
    """A token that sends the file down the general path (or is an error there)."""
    return rng.choice(["022", "-0", "00", "1-2", "-", "a", "b7", "é", "x..y", "1234567890123456789", "+3"])


def generated_file(rng: random.Random, fmt: str) -> bytes:
    """A small text graph with the features the two paths must agree on."""
    style = rng.choice(["dense", "dense", "negative", "sparse"])
    odd = rng.random() < 0.25
    comments = rng.random() < 0.3
    newline = rng.choice(["\n", "\n", "\r\n", "\r", "mixed"])
    lines = []
    for _ in range(rng.randint(0, 14)):
        kind = rng.random()
        if kind < 0.08:
            lines.append(rng.choice(["", "   ", "\t"]))  # blank
            continue
        if kind < 0.16 and comments:
            lines.append(rng.choice(["# a comment, with {bad} characters: é", "1 2  # trailing", "#", "  #x",
                                     "3 4#5 6", "# ends at a form feed\x0c 5 6", "# \u2028 7"]))
            continue
        count = rng.choice([1, 2, 2, 2]) if fmt == "edgelist" else rng.randint(1, 5)
        if fmt == "edgelist" and odd and rng.random() < 0.05:
            count = 3  # an error on both paths
        tokens = [odd_label(rng) if odd and rng.random() < 0.15 else integer_label(rng, style) for _ in range(count)]
        if count >= 2 and rng.random() < 0.2:
            tokens[1] = tokens[0]  # a self-loop
        if lines and rng.random() < 0.2:
            lines.append(lines[-1])  # a parallel edge
            continue
        gaps = [rng.choice([" ", " ", "\t", "  ", " \t "]) for _ in tokens]
        if odd and rng.random() < 0.1:
            gaps[0] = rng.choice(["\x0b", "\x0c", "\x1c", "\u00a0"])  # whitespace str.split knows
        line = "".join(g + t for g, t in zip(gaps, tokens))[len(gaps[0]) if rng.random() < 0.6 else 0:]
        lines.append(line + (rng.choice(["", " ", "\t"]) if rng.random() < 0.3 else ""))
    if newline == "mixed":
        text = "".join(line + rng.choice(["\n", "\r\n", "\r"]) for line in lines)
    else:
        text = newline.join(lines) + (newline if rng.random() < 0.6 else "")  # or no final line break
    if odd and rng.random() < 0.2:
        text = text.replace("1", "1,", 1)  # a bad token
    prefix = b"\xef\xbb\xbf" if rng.random() < 0.1 else b""
    return prefix + text.encode("utf-8")


def _weight(token: str) -> bool:
    """A third column that is a number: the edge's weight (docs/definitions.md, *Files*)."""
    try:
        return math.isfinite(float(token))
    except ValueError:
        return False


def reference_read(path: str, text: str, fmt: str, undirected: bool, headers: bool = False) -> Digraph | str:
    """The text readers as they were before the fast paths (the robustcheck/io.py this package replaced):
    one line at a time, label pairs, Digraph.from_edges. The digraph, or the error message.

    Since then, a third column that is a number is an edge list's weight, and (``headers``, as
    load_graph reads edge lists) a first line of two non-integer labels is skipped when every
    other line's labels are integers, or when they appear nowhere else and a third token is no
    number."""
    import re

    integer, bad_token = re.compile(r"(0|-?[1-9][0-9]*)\Z"), re.compile(r'[,{}\[\]"]')
    labels: dict[str, None] = {}
    edges = []
    data = [(number, raw.split("#", 1)[0].strip()) for number, raw in enumerate(text.splitlines(), start=1)]
    data = [(number, line) for number, line in data if line]
    if headers and fmt == "edgelist" and len(data) > 1:
        tokens = data[0][1].split()
        first = tokens[:2]
        rest = [end for _, line in data[1:] for end in line.split()[:2]]
        named = len(tokens) == 3 and not _weight(tokens[2]) and not set(first) & set(rest)  # source target weight
        if len(first) == 2 and not any(integer.match(t) for t in first) and (
                all(integer.match(t) for t in rest) or named):
            data = data[1:]
    for number, line in data:
        tokens = line.split()
        for token in tokens:
            bad = bad_token.search(token)
            if bad:
                return (f"{path}: line {number}: bad token {token!r} (the character {bad.group()!r} cannot appear "
                        + ("in a label; separate the two ends of an edge with whitespace; a data column is a number "
                           "or a dict such as {'weight': 1})" if fmt == "edgelist" else
                           "in a label; separate the two ends of an edge with whitespace, and give no data columns)"))
        if fmt == "edgelist":
            if len(tokens) == 3 and _weight(tokens[2]):
                tokens = tokens[:2]
            if len(tokens) > 2:
                return (f"{path}: line {number}: expected 'u v' (an edge), 'u v DATA' or a single node, got "
                        f"{len(tokens)} tokens: {' '.join(tokens)!r} (a data column is one number, the weight, or a "
                        "dict such as {'weight': 1}; for labels with spaces, separate the two ends with another "
                        "character and pass --delimiter)")
            for token in tokens:
                labels.setdefault(token)
            if len(tokens) == 2:
                edges.append((tokens[0], tokens[1]))
        else:
            source, *targets = tokens
            labels.setdefault(source)
            for target in targets:
                labels.setdefault(target)
                edges.append((source, target))
    if not labels:
        return f"{path}: the graph is empty: it has no nodes"
    texts = list(labels)
    names = {t: int(t) for t in texts} if all(integer.match(t) for t in texts) else {t: t for t in texts}
    D = Digraph.from_edges([names[t] for t in texts], [(names[u], names[v]) for u, v in edges],
                           directed=not undirected)
    D.__dict__["records"] = len(edges)  # edge lines (self-loops included), for the duplicate warning
    return D


def build(parsed):
    if parsed.index_arcs is not None:
        return Digraph.from_index_arcs(parsed.labels, *parsed.index_arcs, directed=parsed.directed)
    return Digraph.from_edges(parsed.labels, parsed.edges, directed=parsed.directed)


@pytest.mark.parametrize("fmt", ["edgelist", "adjlist"])
def test_fast_and_general_text_readers_give_identical_digraphs(tmp_path, fmt):
    """800 seeded files per format: isolated nodes, comments, blank lines, string labels,
    duplicate arcs, self-loops, CRLF/CR/mixed line ends, no final newline, a BOM, odd
    whitespace, non-canonical integers, 3-token lines and bad tokens. The numpy path
    (where it accepts the file), the line-by-line path and load_graph must each give
    exactly the digraph of the readers as they were before (or fail with their message)."""
    module = READERS[fmt]
    rng = random.Random(20240611 + len(fmt))
    fast_used = 0
    for case in range(800):
        data = generated_file(rng, fmt)
        undirected = rng.random() < 0.3
        path = tmp_path / f"g{case}.{fmt}"
        path.write_bytes(data)
        text = data.decode("utf-8-sig")
        expected = reference_read(str(path), text, fmt, undirected)
        fast = module.parse_fast(text, undirected)
        if isinstance(expected, str):
            assert fast is None or expected.endswith("it has no nodes"), (case, data)
        else:
            same_digraph(build(module.parse_general(str(path), text, undirected)), expected)
            if fast is not None:
                fast_used += 1
                same_digraph(build(fast), expected)
        expected = reference_read(str(path), text, fmt, undirected, headers=True)  # as load_graph reads it
        try:
            loaded = load_graph(path, fmt, undirected=undirected)
        except GraphInputError as error:
            loaded = str(error)
        if isinstance(expected, str):
            assert loaded == expected, (case, data)
            continue
        same_digraph(loaded.digraph, expected)
        for part_loaded, part_expected in zip(loaded.digraph.in_csr, expected.in_csr):
            assert np.array_equal(part_loaded, part_expected)
        warnings = [] if not expected.self_loops_dropped else [
            f"{path}: dropped {expected.self_loops_dropped} self-loop(s); they carry no information for W-MSR"]
        distinct = expected.arc_count if expected.directed else expected.arc_count // 2
        merged = expected.__dict__["records"] - expected.self_loops_dropped - distinct
        if merged:  # docs/definitions.md, *Files*: parallel edges collapse, with a warning
            kind = "arc" if expected.directed else "edge"
            warnings.append(f"{path}: merged {merged} duplicate {kind}(s): {merged + distinct} {kind}s in the file "
                            f"are {distinct} distinct {kind}s (a digraph has no parallel arcs)")
        # The adjacency-list misreading warning has its own tests (tests/test_io_text.py).
        assert [w for w in loaded.warnings if "never start a line" not in w] == warnings, (case, data)
    assert fast_used > 300  # the fast path really was compared, not skipped


@pytest.mark.parametrize("text, values, begins", [
    ("1 2\n3 4\n", [1, 2, 3, 4], [1, 0, 1, 0]),
    ("1 2\r\n3\r\n\r\n4 5", [1, 2, 3, 4, 5], [1, 0, 1, 1, 0]),
    ("  7\t-8 \r9 10 11", [7, -8, 9, 10, 11], [1, 0, 1, 0, 0]),
    ("5 \n 6", [5, 6], [1, 1]),
    ("5   \t\t  6 \t \n \t 7", [5, 6, 7], [1, 0, 1]),
    ("0 999999999999999999 -99999999999999999", [0, 10**18 - 1, -(10**17 - 1)], [1, 0, 0]),
    ("# header, é\n1 2 # c\r\n3#4 5\n#\n6", [1, 2, 3, 6], [1, 0, 1, 1]),
])
def test_integer_tokens_finds_values_and_line_starts(text, values, begins):
    found = integer_tokens(text)
    assert found is not None
    assert found[0].tolist() == values and found[1].tolist() == [bool(b) for b in begins]


@pytest.mark.parametrize("text", ["", " \n\t\r\n", "# only a comment\n", "# c\x0c1 2", "022 1\n", "-0 1", "1-2 3", "- 1", "1 a\n",
                                  "1\x0c2\n", "1\x0b2", "1\u00a02", "1234567890123456789 1", "1,2\n", "+1 2"])
def test_integer_tokens_leaves_everything_else_to_the_general_reader(text):
    assert integer_tokens(text) is None


@pytest.mark.parametrize("values", [[5, 3, 5, 9, 3, 0], [10**17, -5, 10**17, 7, -5], [-3, -3, -3], [4]])
def test_first_appearance_numbers_labels_in_file_order(values):
    labels, index = first_appearance(np.array(values, dtype=np.int64))
    assert labels == list(dict.fromkeys(values))
    assert all(type(label) is int for label in labels)
    assert [labels[k] for k in index.tolist()] == values


def test_the_big_edge_list_shape_takes_the_fast_path(tmp_path):
    """A file like the benchmark's (integers, one arc per line) is read by the numpy path."""
    rng = np.random.default_rng(3)
    n = 5000
    sources, targets = rng.integers(0, n, 10 * n), np.repeat(np.arange(n), 10)
    text = "".join(f"{j} {i}\n" for j, i in zip(sources.tolist(), targets.tolist()))
    parsed = edgelist.parse_fast(text, False)
    assert parsed is not None and parsed.index_arcs is not None
    path = tmp_path / "big.edgelist"
    path.write_text(text)
    same_digraph(load_graph(path).digraph, reference_read(str(path), text, "edgelist", False))
