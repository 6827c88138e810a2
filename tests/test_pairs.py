"""The pairs module (robustcheck/pairs.py): its None convention, its counterexample test against the
trusted definitions, its array cache, and its place at the definitions layer."""

from __future__ import annotations

import ast
import gc
import weakref
from pathlib import Path

import pytest
from conftest import random_cases, random_digraph

from robustcheck import definitions as defs
from robustcheck import pairs as P
from robustcheck.errors import InternalError
from robustcheck.graph import Digraph
from robustcheck.properties import RRobust, RSRobust, StrongRobust, all_pairs


def test_the_none_convention_of_pair_values():
    """None means "no answer for this pair", never a count: r_value for a non-pair; rs_value for a
    non-pair and for a pair with a fully r-reachable side (not in P_r); an engine's known() refuses it."""
    D = Digraph.from_edges(range(4), [(0, 1), (1, 2), (2, 0), (3, 0), (0, 3)])
    for S1, S2 in [((), (1,)), ((0, 1), (1, 2)), ((0,), (7,))]:  # empty, overlapping, out of range
        assert P.r_value(D, S1, S2) is None and P.rs_value(D, 1, S1, S2) is None
        assert P.f_value(D, S1, S2) is None and P.PairCounts.of(D, S1, S2) is None
    # ({1}, {2}): V_1 = {0} and V_2 = {1} lie outside, so each side is fully 1-reachable: not in P_1 ...
    assert P.rs_value(D, 1, {1}, {2}) is None
    # ... though |X_{1}^1| + |X_{2}^1| = 2 is a count one could (wrongly) report.
    assert len(defs.reachable_members(D, {1}, 1)) + len(defs.reachable_members(D, {2}, 1)) == 2
    assert P.rs_value(D, 2, {1}, {2}) == 0  # in P_2: neither member has 2 outside in-neighbours
    assert P.r_value(D, {1}, {2}) == 1
    assert P.known(0) == 0
    with pytest.raises(InternalError):
        P.known(P.rs_value(D, 1, {1}, {2}))


def test_refutes_agrees_with_the_definitions():
    props = [RRobust(r=r) for r in range(4)] + [RSRobust(r=r, s=s) for r in range(4) for s in range(1, 5)]
    for n, p, seed in random_cases(8, 5, seed=21, n_min=2):
        D = random_digraph(n, p, seed)
        for w in all_pairs(n):
            for prop in props:
                assert P.refutes(D, prop, w["S1"], w["S2"]) == prop.is_counterexample(D, w)
    D = random_digraph(5, 0.5, 1)
    assert not P.refutes(D, StrongRobust(r=1, leaders=frozenset({0})), {1}, {2})
    assert P.pair_level(StrongRobust(r=1, leaders=frozenset({0}))) is None


def test_the_array_cache_is_weak():
    """One cache, one policy (as engines/peel.py's): the arrays live as long as their digraph."""
    D = random_digraph(30, 0.3, 4)
    first = P.arrays(D)
    assert P.arrays(D) is first
    assert (first.M.sum(axis=1) == [len(D.in_neighbors[i]) for i in range(D.n)]).all()
    assert D in P._ARRAYS
    alive = weakref.ref(first)
    del D, first
    gc.collect()
    # This digraph's entry went with it (other tests' digraphs may come and go meanwhile: only ours is asked).
    assert alive() is None


def test_pairs_sits_at_the_definitions_layer():
    """robustcheck/pairs.py imports the definitions, the graph, the errors and numpy, nothing above."""
    tree = ast.parse(Path(P.__file__).read_text())
    imported = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module is None:  # from . import definitions
            imported.update("." * node.level + alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            imported.add("." * node.level + node.module)
        elif isinstance(node, ast.Import):
            imported.update(alias.name for alias in node.names)
    project = {name for name in imported if name.startswith(".")}
    assert project <= {".definitions", ".graph", ".errors"}, project
    assert {name for name in imported if not name.startswith(".")} <= {
        "__future__", "weakref", "collections.abc", "dataclasses", "typing", "numpy"}
