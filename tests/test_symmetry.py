"""The lex-leader constraints of circulants (robustcheck/engines/symmetry.py): one pair per orbit, none lost.

The constraints are checked on their own, word by word, against orbits
computed here from the definition of the maps (rotations, reflections of an
undirected circulant, the swap of S1 and S2); then the engines that carry
them are checked against the exhaustive engine on shuffled circulants, and
every certificate they return is re-checked by the definitions.
"""

from __future__ import annotations

import itertools

import pytest
from conftest import recheck_pair, shuffled

from robustcheck.api import optimize
from robustcheck.engines import portfolio, symmetry
from robustcheck.engines.sat import pairs as sat_pairs
from robustcheck.families import circulant
from robustcheck.theorems import recognise_circulant


def _image(word: tuple[int, ...], shift: int, reflect: bool, swap: bool) -> tuple[int, ...]:
    """The word of the pair moved by a rotation (position q to q - shift), or by the reflection q to
    shift - q, then with S1 (2) and S2 (1) exchanged when ``swap``: written from the maps themselves,
    not from symmetry.moves."""
    n = len(word)
    moved = [word[(shift - p) % n] if reflect else word[(p + shift) % n] for p in range(n)]
    return tuple({2: 1, 1: 2}.get(v, v) if swap else v for v in moved)


def _largest(n: int, undirected: bool) -> set[tuple[int, ...]]:
    """The largest word of every orbit, the maps taken from their definition (as in _image)."""
    maps = [(c, reflect, swap) for c in range(n) for reflect in ((False, True) if undirected else (False,))
            for swap in (False, True)]
    return {max(_image(word, *g) for g in maps) for word in _words(n)}


def _words(n: int):
    """Every pair of disjoint nonempty sets of positions 0..n-1, as a word (2: in S1, 1: in S2, 0: neither)."""
    for word in itertools.product((0, 1, 2), repeat=n):
        if 1 in word and 2 in word:
            yield word


def _meets(n: int, undirected: bool, bits: int, word: tuple[int, ...]) -> bool:
    """Whether some value of the chain variables satisfies every clause with the sets fixed to ``word``."""
    from pysat.solvers import Solver

    ids: dict[symmetry.Key, int] = {}
    var = lambda key: ids.setdefault(key, len(ids) + 1)
    with Solver(name="cadical195") as solver:
        for clause in symmetry.lex_leader(n, undirected, bits):
            solver.add_clause([var(key) if positive else -var(key) for key, positive in clause])
        fixed = [var(("in", k, p)) if word[p] == 3 - k else -var(("in", k, p)) for p in range(n) for k in (1, 2)]
        return solver.solve(assumptions=fixed)


@pytest.mark.parametrize("undirected", (False, True), ids=("directed", "undirected"))
@pytest.mark.parametrize("n", range(2, 7))
def test_with_every_bit_exactly_the_largest_word_of_each_orbit_remains(n, undirected):
    kept = {word for word in _words(n) if _meets(n, undirected, 2 * n, word)}
    assert kept == _largest(n, undirected)
    assert all(word[0] == 2 for word in kept)  # position 0 (node 0) in S1: the models' rotation constraint


@pytest.mark.parametrize("bits", (1, 2, 5))
def test_a_cut_chain_keeps_every_largest_word(bits):
    for n, undirected in ((5, False), (6, True)):
        assert all(_meets(n, undirected, bits, word) for word in _largest(n, undirected))


def test_the_numbered_clauses_are_the_clauses():
    """symmetry.numbered, which the SAT formulas use, is lex_leader with its variables renumbered."""
    for n, undirected, bits in ((5, False, None), (6, True, 7), (9, True, None), (4, False, 8)):
        inside = [100 + 3 * j for j in range(2 * n)]
        clauses, chains = symmetry.numbered(n, undirected, inside, first=1000, bits=bits)
        chain_ids: dict = {}
        want = []
        for clause in symmetry.lex_leader(n, undirected, bits):
            lits = []
            for (kind, a, b), positive in clause:
                v = inside[2 * b + a - 1] if kind == "in" else 1000 + chain_ids.setdefault((kind, a, b), len(chain_ids))
                lits.append(v if positive else -v)
            want.append(lits)
        assert clauses == want and chains == len(chain_ids)


def test_the_maps_are_automorphisms_of_the_circulant():
    """symmetry.moves lists maps of positions that keep every arc of C_n(1..k), and of C_n(±1..±k) with
    the reflections, so they send counterexamples to counterexamples."""
    for n, k, undirected in ((7, 2, False), (8, 3, True), (9, 4, True), (6, 5, False)):
        D = circulant(n, k, undirected=undirected, labels=range(n))
        arcs = set(D.arcs())
        for source, _swap in symmetry.moves(n, undirected):
            # the node at position source[p] goes to position p
            where = {source[p]: p for p in range(n)}
            assert {(where[j], where[i]) for j, i in arcs} == arcs


#: Circulants C_n(1..k) and C_n(±1..±k), n = 5..13, their labels shuffled.
CIRCULANTS = [(n, k, undirected) for n in range(5, 14) for undirected in (False, True)
              for k in range(1, (n // 2 if undirected else n - 1) + 1) if (n * 7 + k * 3 + undirected) % 3 == 0]


@pytest.mark.parametrize("engine", ["sat", "pb"])
def test_engines_with_the_constraints_match_exhaustive_on_shuffled_circulants(engine):
    if engine == "pb" and not portfolio.pb_available():
        pytest.skip("the pb extra (Exact) is not installed")
    assert sat_pairs.LEX_LEADER
    checked = 0
    for n, k, undirected in CIRCULANTS:
        D = shuffled(circulant(n, k, undirected=undirected, labels=range(n)), seed=n * 31 + k)
        assert recognise_circulant(D, relabel=True) is not None
        formula = sat_pairs.PairFormula(D, 0)
        assert formula.lex_clauses > 0  # the constraints are there
        formula.close()
        want = optimize(D, "r", engine="exhaustive")
        got = optimize(D, "r", engine=engine)
        assert (got.lower, got.upper) == (want.lower, want.upper), (n, k, undirected)
        if got.witness:
            assert recheck_pair(D, got.witness, got.upper + 1)
        for r in range(1, want.lower + 2):
            want_s = optimize(D, "s", engine="exhaustive", r=r)
            got_s = optimize(D, "s", engine=engine, r=r)
            assert (got_s.lower, got_s.upper) == (want_s.lower, want_s.upper), (n, k, undirected, r)
            if got_s.witness:
                assert recheck_pair(D, got_s.witness, r, got_s.upper + 1)
            checked += 1
    assert checked > 40
