"""Lex-leader symmetry breaking for the pair models of circulants: one counterexample per orbit.

The pair models (:mod:`robustcheck.engines.sat.pairs`,
:mod:`robustcheck.engines.pb_model`) search for a pair (S1, S2) of disjoint
nonempty sets. On a circulant (recognised in any node order by
:func:`robustcheck.theorems.recognise_circulant`, which gives its cyclic
order: position p holds node ``order[p]``) many pairs are the same
counterexample seen through a symmetry, and an UNSAT proof has to refute
each copy. This module writes constraints that keep exactly one pair of
each orbit.

The group
---------
Write a pair as the word v_0 v_1 ... v_{n-1} over positions, with v_p = 2
when position p is in S1, 1 when it is in S2 and 0 otherwise. These maps
send counterexamples to counterexamples, of every condition the models ask
(r-robustness at any level, and (r,s)-robustness with its count
|X_S1^r| + |X_S2^r|), because each condition only counts, for each member,
its in-neighbours inside and outside its own set:

* a rotation by c: the pair whose word is v_{p+c} (mod n). The node at
  position q goes to position q - c, an automorphism of C_n(1..k) and of
  C_n(±1..±k);
* for an undirected circulant, a reflection: the word v_{c-p}, position q
  to c - q, also an automorphism of C_n(±1..±k) (of a directed C_n(1..k) it
  is not: it turns in-neighbours into out-neighbours);
* the swap of S1 and S2 (2 and 1 exchanged), since every condition is
  symmetric in the two sets.

The constraints
---------------
Order words lexicographically, position 0 first. Every orbit has a largest
word, and that word w satisfies w >= g(w) for every map g of the group. So
the constraints "v >= g(v)" for every g other than the identity cut no
orbit away: if any counterexample exists, the largest word of its orbit is
one and meets all of them (and with every g and every position written, a
word meets them exactly when it is the largest of its orbit). They are
stated on bits, in the order (in S1 at p = 0, in S2 at p = 0, in S1 at
p = 1, ...): since no position is in both sets, the word order is the order
of these bit strings, with "in S1" the higher bit of each position. For one
g with bit pairs (x_b, y_b), the comparison x >= y is the usual chain
(Aloul, Markov and Sakallah, *Efficient symmetry breaking for Boolean
satisfiability*, IJCAI 2003): e_b reads "the first b bits are equal",
e_0 is true, and for each bit

    e_b -> (y_b -> x_b),
    e_b and x_b = y_b -> e_{b+1}.

Cutting the chain after its first :data:`LEX_BITS` bits keeps only
consequences of the whole comparison, so it too cuts no orbit away.

How these constraints sit with the models' other ones: the largest word
of an orbit has v_0 = 2 (some member of S1 can be rotated to position 0,
and 2 is the largest letter), so position 0, which is node 0 in every
recognised order, is in S1. That is the models' rotation constraint, and it
makes node 0 the smallest node of S1 ∪ S2 in S1, which is their symmetry
break between S1 and S2 (in node order and, for the pb model, in the
cyclic order it relabels to). The pb model's reflection constraint
compares positions 1 and n-1, the second letter of the comparison with
the reflection c = 0. The maximality constraints (off by default) are
kept by every map of the group, so the largest word of an orbit of
maximal counterexamples is itself maximal. So all of them hold for the
pair this module keeps.

Measured (reports/rs_encoding.md, round 4), against the rotation constraint
alone: s*(6) of circulant_n21_k10 by CaDiCaL in 0.8 s instead of 11.8 s; on
held-out circulants with n = 18-24, the hard (r,s) questions in a third to a
sixth of the time (geometric mean).
"""

from __future__ import annotations

import functools
from collections.abc import Iterator, Sequence

__all__ = ["LEX_BITS", "LEX_MAX_NODES", "Key", "Literal", "moves", "lex_leader", "numbered"]

#: Bits of each comparison that are written (two per position): the first 8 positions. Chosen by
#: measurement (reports/rs_encoding.md, round 4): over the 29 hardest SAT (r,s) questions of held-out
#: circulants, 8, 16, 32 and 64 bits took 8.6, 6.8, 8.8 and 10.0 s in all (a longer chain removes
#: more pairs but costs more per conflict).
LEX_BITS = 16
#: Above this many nodes no lex-leader constraints are written (4n maps of a chain of LEX_BITS bits each).
LEX_MAX_NODES = 400

#: A variable: ("in", k, p) (position p is in S_k, k = 1, 2) or ("lex", g, b) (the chain variable
#: e_{b+1} of the g-th map of :func:`moves`).
Key = tuple[str, int, int]
#: A literal: (variable, positive).
Literal = tuple[Key, bool]


def moves(n: int, undirected: bool) -> list[tuple[tuple[int, ...], bool]]:
    """The group's maps other than the identity, each as (source, swap): the image of a pair has at
    position p what the pair has at position ``source[p]``, with S1 and S2 exchanged when ``swap``."""
    out = []
    for c in range(n):
        for reflect in (False, True) if undirected else (False,):
            source = tuple((c - p) % n if reflect else (p + c) % n for p in range(n))
            for swap in (False, True):
                if source != tuple(range(n)) or swap:
                    out.append((source, swap))
    return out


def lex_leader(n: int, undirected: bool, bits: int | None = None) -> Iterator[list[Literal]]:
    """The clauses "the pair's word >= its image" for every map of :func:`moves`, each comparison cut
    after its first ``bits`` bits (default :data:`LEX_BITS`; module docstring)."""
    order = [(p, k) for p in range(n) for k in (1, 2)][:LEX_BITS if bits is None else bits]
    for g, (source, swap) in enumerate(moves(n, undirected)):
        equal: list[Literal] = []  # [] while e_b is the constant true, else [(e_b, False)]
        for b, (p, k) in enumerate(order):
            x: Key = ("in", k, p)
            y: Key = ("in", 3 - k if swap else k, source[p])
            if x == y:
                continue  # a fixed bit: the two sides agree on it, e_{b+1} = e_b
            yield equal + [(x, True), (y, False)]
            if b == len(order) - 1:
                break
            following: Key = ("lex", g, b)
            yield equal + [(x, False), (y, False), (following, True)]
            yield equal + [(x, True), (y, True), (following, True)]
            equal = [(following, False)]


@functools.lru_cache(maxsize=8)
def _template(n: int, undirected: bool, bits: int) -> tuple[tuple[tuple[int, ...], ...], int]:
    """:func:`lex_leader`'s clauses over numbered variables, and the number of chain variables: the
    literal of variable v is stored as ``v + top`` (true) or ``top - v`` (false), where v = 2p + k for
    ("in", k, p) and 2n + j + 1 for the j-th chain variable; ``top`` = 2n + chains."""
    chains: dict[Key, int] = {}
    raw = []
    for clause in lex_leader(n, undirected, bits):
        numbers = []
        for key, positive in clause:
            kind, a, b = key
            v = 2 * b + a if kind == "in" else 2 * n + chains.setdefault(key, len(chains) + 1)
            numbers.append(v if positive else -v)
        raw.append(numbers)
    top = 2 * n + len(chains)
    return tuple(tuple(v + top for v in numbers) for numbers in raw), len(chains)


def numbered(n: int, undirected: bool, inside: Sequence[int], first: int,
             bits: int | None = None) -> tuple[list[list[int]], int]:
    """:func:`lex_leader` as DIMACS clauses: ``inside[2p + k - 1]`` is the variable of "position p is in
    S_k", and the chain variables are ``first``, ``first + 1``, ...; returns the clauses and how many
    chain variables they use (built once per (n, undirected, bits), then renumbered)."""
    clauses, chains = _template(n, undirected, LEX_BITS if bits is None else bits)
    positive = [0, *inside, *range(first, first + chains)]  # positive[v]: the variable numbered v
    # table[top + v] is the literal v and table[top - v] its negation (top = 2n + chains, _template).
    table = [-v for v in reversed(positive[1:])] + positive
    return [[table[v] for v in clause] for clause in clauses], chains
