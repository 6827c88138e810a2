"""The certification CNF against the definitions module, by brute force (docs/definitions.md, *Certified holds*).

For every small seeded graph and every r (and s), the CNF of
robustcheck.certify.encode is satisfiable exactly when definitions.py finds
a counterexample pair, and every model decodes to a pair that definitions.py
accepts as a counterexample.
"""

from __future__ import annotations

import itertools
import random

import pytest

from robustcheck import definitions as defs
from robustcheck.certify.encode import encode_robust, encode_rs
from robustcheck.graph import Digraph


def _graphs(count: int, seed: int) -> list[Digraph]:
    rng = random.Random(seed)
    out = []
    for _ in range(count):
        n = rng.randint(1, 6)
        p = rng.choice([0.2, 0.5, 0.8])
        arcs = [(i, j) for i in range(n) for j in range(n) if i != j and rng.random() < p]
        out.append(Digraph.from_in_neighbors([[i for i, j in arcs if j == k] for k in range(n)]))
    return out


def _pairs(n: int):
    for labels in itertools.product((0, 1, 2), repeat=n):
        S1 = [i for i in range(n) if labels[i] == 1]
        S2 = [i for i in range(n) if labels[i] == 2]
        if S1 and S2:
            yield S1, S2


def _solve(text: str) -> list[int] | None:
    from pysat.formula import CNF
    from pysat.solvers import Solver

    cnf = CNF(from_string=text)
    with Solver(name="minisat22", bootstrap_with=cnf.clauses) as solver:
        return solver.get_model() if solver.solve() else None


def _decode(model: list[int], n: int) -> tuple[list[int], list[int]]:
    true = {lit for lit in model if lit > 0}
    return [i for i in range(n) if i + 1 in true], [i for i in range(n) if n + i + 1 in true]


GRAPHS = _graphs(40, 19)


@pytest.mark.parametrize("D", GRAPHS, ids=lambda D: f"n{D.n}m{D.edge_count}")
def test_robust_cnf_is_satisfiable_exactly_when_a_counterexample_exists(D: Digraph) -> None:
    for r in range(D.n + 2):
        expected = any(defs.is_robust_counterexample(D, r, S1, S2) for S1, S2 in _pairs(D.n))
        model = _solve(encode_robust(D, r).text)
        assert (model is not None) == expected, (r, D.in_neighbors)
        if model is not None:
            assert defs.is_robust_counterexample(D, r, *_decode(model, D.n))


@pytest.mark.parametrize("D", GRAPHS[:25], ids=lambda D: f"n{D.n}m{D.edge_count}")
def test_rs_cnf_is_satisfiable_exactly_when_a_counterexample_exists(D: Digraph) -> None:
    for r in range(D.n + 1):
        for s in range(1, D.n + 1):
            expected = any(defs.is_rs_counterexample(D, r, s, S1, S2) for S1, S2 in _pairs(D.n))
            model = _solve(encode_rs(D, r, s).text)
            assert (model is not None) == expected, (r, s, D.in_neighbors)
            if model is not None:
                assert defs.is_rs_counterexample(D, r, s, *_decode(model, D.n))


def test_the_cnf_is_deterministic_and_names_the_graph() -> None:
    D = GRAPHS[7]
    again = Digraph.from_in_neighbors([sorted(s) for s in D.in_neighbors])
    assert encode_robust(D, 2).data == encode_robust(again, 2).data
    assert encode_rs(D, 2, 2).data == encode_rs(again, 2, 2).data
    assert D.digest in encode_robust(D, 2).text.splitlines()[1]
    header = [line for line in encode_rs(D, 2, 2).text.splitlines() if line.startswith("p ")]
    enc = encode_rs(D, 2, 2)
    assert header == [f"p cnf {enc.variables} {enc.clauses}"]


def test_the_encoder_shares_no_code_with_the_engines() -> None:
    import ast
    import pathlib

    import robustcheck.certify as package

    for path in pathlib.Path(package.__file__).parent.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom):
                assert "engines" not in (node.module or ""), path
            if isinstance(node, ast.Import):
                assert all("engines" not in alias.name for alias in node.names), path
