"""Minimum leader sets (``robustcheck leaders``) against brute force over all leader sets.

Brute force: for every size from 0 up, every leader set L ⊇ fixed within the
candidates, decided by the exhaustive engine's enumeration of all
C ⊆ V \\ L (docs/definitions.md, *Leaders*); the first size with a valid
set is the minimum.
"""

from __future__ import annotations

import itertools
import random
from functools import cache

import pytest
from conftest import INSTANCES, random_digraph

from robustcheck import definitions as defs
from robustcheck.engines.exhaustive import counterexamples
from robustcheck.errors import InvalidParameter
from robustcheck.io import write_graph
from robustcheck.leaders import minimum_leaders
from robustcheck.properties import StrongRobust, TLFRobust

CASES = 160
BATCH = 40


@cache
def case(index: int):
    rng = random.Random(5000 + index)
    n = rng.randint(1, 9)
    D = random_digraph(n, rng.choice((0.3, 0.5, 0.7, 0.9, 1.0)), rng.randrange(10**9))
    name = rng.choice(("strong", "tlf"))
    level = rng.randint(0, min(n, 4)) if name == "strong" else rng.randint(0, min(n, 2))
    fixed = [v for v in range(n) if rng.random() < 0.15]
    candidates = None if rng.random() < 0.6 else [v for v in range(n) if rng.random() < 0.6]
    return D, name, level, fixed, candidates


def _valid(D, name, level, L) -> bool:
    prop = StrongRobust(r=level, leaders=L) if name == "strong" else TLFRobust(F=level, leaders=L)
    return not counterexamples(D, prop)[1].any()


@cache
def brute_force_minimum(index: int) -> int | None:
    D, name, level, fixed, candidates = case(index)
    fixed = frozenset(fixed)
    allowed = range(D.n) if candidates is None else set(candidates) | fixed
    rest = sorted(set(allowed) - fixed)
    for size in range(len(rest) + 1):
        for extra in itertools.combinations(rest, size):
            if _valid(D, name, level, fixed | frozenset(extra)):
                return len(fixed) + size
    return None


def _kwargs(name, level):
    return {"r": level} if name == "strong" else {"F": level}


# CBC solves the same model as HiGHS through another backend, one subprocess per solve: it gets the
# first batch; HiGHS and auto (SAT for strong) get every batch.
@pytest.mark.parametrize("batch, backend, compact",
                         [pytest.param(batch, "highs", True, id=f"highs-order-{batch}") for batch in range(CASES // BATCH)]
                         + [pytest.param(0, "cbc", True, id="cbc-order-0", marks=pytest.mark.slow)]
                         + [pytest.param(batch, "highs", False, id=f"highs-cuts-only-{batch}")
                            for batch in range(CASES // BATCH)]
                         + [pytest.param(batch, "auto", True, id=f"auto-sat-for-strong-{batch}")
                            for batch in range(CASES // BATCH)])
def test_minimum_matches_brute_force(batch, backend, compact):
    """The size is the brute-force minimum, the set is valid and within the rules, and its
    order certificate checks against the definitions."""
    for index in range(batch * BATCH, (batch + 1) * BATCH):
        D, name, level, fixed, candidates = case(index)
        design = minimum_leaders(D, name, fixed=fixed, candidates=candidates, backend=backend, compact=compact,
                                 **_kwargs(name, level))
        expected = brute_force_minimum(index)
        if expected is None:
            assert design.status == "infeasible"
            L_all = D.indices(set(fixed) | set(range(D.n) if candidates is None else candidates))
            C = D.indices(design.counterexample)
            check = defs.is_strong_counterexample if name == "strong" else defs.is_tlf_counterexample
            assert check(D, level, L_all, C)
            continue
        assert design.status == "optimal", index
        assert len(design.leaders) == design.lower == design.upper == expected, index
        L = D.indices(design.leaders)
        assert set(fixed) <= L
        if candidates is not None:
            assert set(candidates) | set(fixed) >= L
        order = [D.index[v] for v in design.certificate["order"]]
        check = defs.is_strong_order if name == "strong" else defs.is_tlf_order
        assert check(D, level, L, order)
        assert design.greedy["size"] >= expected  # the greedy set is only an upper bound
        if backend == "auto":
            assert design.backend == ("sat" if name == "strong" else "highs")


def test_every_cut_is_a_counterexample_every_valid_set_defuses():
    """The lower bound rests on cuts; each must be hit by every valid leader set (design module)."""
    for index in range(40):
        D, name, level, _, _ = case(index)
        design = minimum_leaders(D, name, compact=False, **_kwargs(name, level))
        if design.status != "optimal" or D.n > 7:
            continue
        valid_sets = [frozenset(L) for size in range(D.n + 1) for L in itertools.combinations(range(D.n), size)
                      if _valid(D, name, level, frozenset(L))]
        for cut in design.cuts:
            C = D.indices(cut)
            for L in valid_sets:
                if name == "strong":
                    assert C & L
                else:
                    assert C & L or any(len(D.in_neighbors[i] & L) >= level + 1 for i in C)


def test_paper_network_needs_seven_leaders(cli):
    """Strong 7-robustness needs |L| >= 7 (the first follower needs 7 leader in-neighbours);
    Theorem 3 says 7 consecutive leaders suffice on C_30(1..15), so the minimum is 7."""
    res = cli("leaders", INSTANCES / "paper" / "fig2_n30_k15.graphml", "--property", "strong", "-r", "7",
              "--candidates", "20..30", "--json")
    assert res.code == 0
    data = res.json()
    assert data["status"] == "optimal" and data["size"] == 7 and data["lower"] == 7
    assert set(data["leaders"]) <= set(range(20, 31))
    assert data["greedy"]["note"].startswith("greedy")
    text = cli("leaders", INSTANCES / "paper" / "fig2_n30_k15.graphml", "--property", "strong", "-r", "7")
    assert "OPTIMAL" in text.out and "upper bound only" in text.out


def test_leaders_command_reports_infeasible(cli, tmp_path):
    """A node with in-degree 0 can never be reached, so only making it a leader helps."""
    from robustcheck.graph import Digraph

    D = Digraph.from_in_neighbors([[], *[[j for j in range(6) if j != i] for i in range(1, 6)]])
    path = tmp_path / "g.json"
    write_graph(D, path)
    res = cli("leaders", path, "--property", "strong", "-r", "1", "--candidates", "1,2,3", "--json")
    assert res.code == 1
    assert res.json()["status"] == "infeasible" and 0 in res.json()["counterexample"]
    ok = cli("leaders", path, "--property", "strong", "-r", "1", "--json")
    assert ok.code == 0 and ok.json()["leaders"] == [0]


def test_leaders_command_validates_input(cli, tmp_path):
    path = tmp_path / "g.json"
    write_graph(random_digraph(4, 0.5, 2), path)
    assert cli("leaders", path, "--property", "strong").code == 2
    bad = cli("leaders", path, "--property", "tlf", "-F", "1", "--fixed", "9")
    assert bad.code == 2 and "9" in bad.err and bad.out == ""
    with pytest.raises(InvalidParameter):
        minimum_leaders(random_digraph(4, 0.5, 2), "r-robust", r=1)


def test_time_limit_reports_proved_bounds(cli, tmp_path):
    """With a short limit the answer is 'unknown' with lower <= upper (exit 3), or 'optimal'
    (exit 0) on a fast machine; either way the set returned is valid."""
    D = random_digraph(40, 0.3, 40)
    path = tmp_path / "g.json"
    write_graph(D, path)
    res = cli("leaders", path, "--property", "strong", "-r", "8", "--time-limit", "0.5", "--json")
    data = res.json()
    assert res.code == {"optimal": 0, "unknown": 3}[data["status"]]
    assert data["lower"] <= data["upper"] == data["size"]
    if data["status"] == "unknown":
        assert data["lower"] < data["upper"]
    L = D.indices(data["leaders"])
    assert defs.is_strong_order(D, 8, L, [D.index[v] for v in data["certificate"]["order"]])


def test_sat_backend_refuses_tlf():
    D = random_digraph(5, 0.8, 1)
    with pytest.raises(InvalidParameter, match="strong r-robustness only"):
        minimum_leaders(D, "tlf", F=1, backend="sat")


def test_sat_search_on_the_4_cube():
    """Q4 at r = 2 needs 3 leaders (brute force over the 136 sets of at most 2 nodes), and 3 suffice."""
    import networkx as nx

    from robustcheck.graph import as_digraph

    D = as_digraph(nx.hypercube_graph(4))
    assert not any(_valid(D, "strong", 2, frozenset(L)) for size in range(3)
                   for L in itertools.combinations(range(D.n), size))
    design = minimum_leaders(D, "strong", r=2, backend="sat")
    assert design.status == "optimal" and len(design.leaders) == design.lower == 3
    assert _valid(D, "strong", 2, D.indices(design.leaders))


@pytest.mark.parametrize("seed", range(6))
def test_sat_and_integer_program_agree_on_larger_graphs(seed):
    """n = 12..14 (past the brute force): both exact searches prove the same minimum."""
    rng = random.Random(seed)
    D = random_digraph(rng.randint(12, 14), rng.choice((0.4, 0.6)), seed)
    r = rng.randint(2, 4)
    a = minimum_leaders(D, "strong", r=r, backend="sat")
    b = minimum_leaders(D, "strong", r=r, backend="highs")
    assert a.status == b.status == "optimal"
    assert len(a.leaders) == len(b.leaders) == a.lower == b.lower
