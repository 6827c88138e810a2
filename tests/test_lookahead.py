"""The look-ahead that picks a heavy cube's split node (robustcheck/engines/lookahead.py).

Its propagation must over-approximate the pairs: every counterexample pair
of a cube (checked by robustcheck.definitions, over every state vector of
small graphs) keeps each node's state inside the propagated domain, and a
cube found empty holds no pair. The choice must be a free node of the cube;
the engine's answers with either split rule are checked in tests/test_cubes.py.
"""

from __future__ import annotations

import itertools
import random

import pytest
from conftest import random_cases, random_digraph

from robustcheck import definitions as defs

pytest.importorskip("exact")

from robustcheck.engines import cubes
from robustcheck.engines.lookahead import OUT, S1, S2, Lookahead
from robustcheck.engines.pb_model import Options, PairModel
from robustcheck.graph import Digraph

BIT = {0: OUT, 1: S1, 2: S2}


def pairs_of(model: PairModel):
    """Every state vector (0 neither, 1 S1, 2 S2) of a counterexample pair of the model's question,
    with the "first" symmetry break when the model carries it (node indices in model order)."""
    G, n = model.D, model.D.n
    for states in itertools.product((0, 1, 2), repeat=n):
        S1_, S2_ = ([i for i in range(n) if states[i] == k] for k in (1, 2))
        if not defs.is_robust_counterexample(G, model.t + 1, S1_, S2_):
            continue
        if "first" in model.wlog and states[min(S1_ + S2_)] != 1:
            continue
        yield states


def random_cube(n: int, rng: random.Random) -> tuple[tuple[str, int], ...]:
    """Some nodes fixed to a state, as the cubes of robustcheck.engines.cubes write them."""
    cube: list[tuple[str, int]] = []
    for k in rng.sample(range(n), rng.randint(0, n)):
        state = rng.choice((0, 1, 2))
        cube += [(f"x{k}", 1)] if state == 1 else [(f"y{k}", 1)] if state == 2 else [(f"x{k}", 0), (f"y{k}", 0)]
    return tuple(cube)


def inside(cube, states) -> bool:
    return all((states[int(name[1:])] == (1 if name[0] == "x" else 2)) == bool(value) for name, value in cube)


@pytest.mark.parametrize("sym", ("first", None))
def test_propagation_keeps_every_pair_of_a_cube(sym):
    rng = random.Random(20261220)
    narrowed = emptied = 0
    for n, p, seed in random_cases(24, 6, 7, n_min=2):
        D = random_digraph(n, p, seed)
        for t in range(max(1, min(D.in_degrees)) + 1):
            model = PairModel(D, t, Options(sym=sym, rotation=False))
            look = Lookahead(model)
            pairs = list(pairs_of(model))
            for _ in range(6):
                cube = random_cube(n, rng)
                domains = look.domains(cube)
                held = [states for states in pairs if inside(cube, states)]
                if domains is None:
                    assert not held, (D.arcs(), t, cube)
                    emptied += 1
                    continue
                for states in held:
                    assert all(BIT[states[i]] & domains[i] for i in range(n)), (D.arcs(), t, cube, states)
                fixed = {int(name[1:]) for name, _ in cube}
                narrowed += any(d not in (S1, S2, OUT, 7) or (d != 7 and i not in fixed)
                                for i, d in enumerate(domains))
    # the rules do something: some cubes are found empty, some domains of free nodes are narrowed
    assert emptied > 20 and narrowed > 20


def test_a_tight_member_forces_its_in_neighbours():
    # at level t = 0 a member of S1 needs every in-neighbour inside S1 (nodes 4 and 5 can form S2)
    D = Digraph.from_in_neighbors([[1, 2], [0, 2], [0, 1], [0, 1, 2], [5], [4]])
    model = PairModel(D, 0, Options(sym=None, rotation=False))
    node = next(i for i in range(D.n) if len(model.D.in_neighbors[i]) == 2)
    domains = Lookahead(model).domains(((f"x{node}", 1),))
    assert domains is not None
    assert all(domains[j] == S1 for j in model.D.in_neighbors[node])
    # and the node with three in-neighbours cannot be in S2 then: two of them are in S1
    big = next(i for i in range(D.n) if len(model.D.in_neighbors[i]) == 3)
    assert not domains[big] & S2


def test_the_choice_is_a_free_node_and_the_rules_are_named():
    rng = random.Random(5)
    D = random_digraph(12, 0.5, 3)
    model = PairModel(D, 3)
    choose = cubes.split_chooser(model, "lookahead")
    order = cubes.split_chooser(model, "order")
    for _ in range(40):
        cube = random_cube(D.n, rng)
        fixed = {int(name[1:]) for name, _ in cube}
        node = choose(cube)
        assert (node is None) == (len(fixed) == D.n)
        assert node is None or node not in fixed
        assert order(cube) == cubes.next_free(cube, D.n)
    with pytest.raises(ValueError, match="unknown split choice"):
        cubes.split_chooser(model, "random")
