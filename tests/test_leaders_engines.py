"""Every engine decides strong r-robustness and TLF robustness exactly.

The reference is the naive engine, which enumerates every nonempty
C ⊆ V \\ L and applies the definitions of docs/definitions.md (section *Leaders*)
through :mod:`robustcheck.definitions`. 600 seeded random (graph, leader set,
r or F) cases with n <= 10 are split into batches so each engine is one
parametrized test per batch; every certificate (counterexample C, or order)
is re-checked against the definitions by the front end and again here.
"""

from __future__ import annotations

import random
from functools import cache

import pytest
from conftest import random_digraph, sweep

from robustcheck import definitions as defs
from robustcheck.api import verify
from robustcheck.result import Verdict

ENGINES = ["peel", "exhaustive", "sat", "ilp:highs"]
#: "ilp" is HiGHS under another name (checked on the first batch), and CBC solves the same MILP through
#: another backend in a subprocess per solve (1-2 s a case on a loaded machine): both get the first
#: batch of 100 cases; the MILP itself is checked on all 600 through HiGHS.
ALIASES_AND_SLOW_BACKENDS = ["ilp", "ilp:cbc"]
CASES = 600
BATCH = 100


@cache
def case(index: int):
    """Case ``index``: (digraph, property, parameters, leader labels), seeded by the index."""
    rng = random.Random(1000 + index)
    n = rng.randint(1, 10)
    D = random_digraph(n, rng.choice((0.15, 0.3, 0.5, 0.7, 0.85, 1.0)), rng.randrange(10**9))
    leader_share = rng.choice((0.0, 0.2, 0.4, 0.6, 1.0))
    leaders = [v for v in range(n) if rng.random() < leader_share]
    if rng.random() < 0.5:
        return D, "strong", {"r": rng.randint(0, min(n, 5))}, leaders
    return D, "tlf", {"F": rng.randint(0, min(n, 3))}, leaders


@cache
def reference(index: int) -> Verdict:
    D, name, params, leaders = case(index)
    return verify(D, name, leaders=leaders, engine="naive", **params).verdict


def _recheck(D, name, params, leaders, result) -> None:
    L = D.indices(leaders)
    if result.verdict is Verdict.FAILS:
        C = D.indices(result.certificate["C"])
        if name == "strong":
            assert defs.is_strong_counterexample(D, params["r"], L, C)
        else:
            assert defs.is_tlf_counterexample(D, params["F"], L, C)
    elif result.certificate and "order" in result.certificate:
        order = [D.index[v] for v in result.certificate["order"]]
        check = defs.is_strong_order if name == "strong" else defs.is_tlf_order
        assert check(D, params.get("r", params.get("F")), L, order)


@pytest.mark.parametrize("engine, batch", [param for engine in ENGINES for param in sweep(range(CASES // BATCH), before=(engine,))]
                         + [pytest.param(engine, 0, marks=pytest.mark.slow) for engine in ALIASES_AND_SLOW_BACKENDS])
def test_engine_agrees_with_definitions(engine, batch):
    """Verdicts equal the naive enumeration of the definitions on every case of the batch."""
    for index in range(batch * BATCH, (batch + 1) * BATCH):
        D, name, params, leaders = case(index)
        result = verify(D, name, leaders=leaders, engine=engine, **params)
        assert result.verdict is reference(index), (index, engine, name, params, leaders)
        _recheck(D, name, params, leaders, result)


@pytest.mark.parametrize("batch", sweep(range(CASES // BATCH)))
def test_peel_returns_the_largest_counterexample(batch):
    """Counterexamples are closed under union (peel module docstring), so the largest is unique:
    peel's C must equal the largest one the exhaustive engine finds by enumeration."""
    for index in range(batch * BATCH, (batch + 1) * BATCH):
        D, name, params, leaders = case(index)
        peel = verify(D, name, leaders=leaders, engine="peel", **params)
        exhaustive = verify(D, name, leaders=leaders, engine="exhaustive", **params)
        assert peel.verdict is exhaustive.verdict
        if peel.verdict is Verdict.FAILS:
            assert peel.certificate == exhaustive.certificate
        else:
            assert "order" in peel.certificate  # holds always comes with a checkable order


def test_union_closure_on_enumerated_counterexamples():
    """Directly: the union of any two counterexamples is one (docs/definitions.md, strong and TLF)."""
    from robustcheck.properties import StrongRobust

    for index in range(60):
        D, name, params, leaders = case(index)
        L = D.indices(leaders)
        if name == "strong":
            is_cx = lambda C: defs.is_strong_counterexample(D, params["r"], L, C)
        else:
            is_cx = lambda C: defs.is_tlf_counterexample(D, params["F"], L, C)
        found = [w["C"] for w in StrongRobust(r=0, leaders=L).candidates(D) if is_cx(w["C"])][:12]
        for A in found:
            for B in found:
                assert is_cx(A | B)


@pytest.mark.parametrize("engine", ["ilp:highs", "ilp:cbc", "sat"])
def test_solver_engines_print_nothing_on_stdout(engine, tmp_path):
    """Library code never prints: in a fresh process (HiGHS prints its banner once per
    process, from C), --json output is exactly one JSON object."""
    import json
    import subprocess
    import sys

    from conftest import ROOT

    from robustcheck.io import write_graph

    path = tmp_path / "g.json"
    write_graph(random_digraph(7, 0.6, 9), path)
    out = subprocess.run(
        [sys.executable, "-m", "robustcheck", "verify", str(path), "--property", "tlf", "-F", "1",
         "--leaders", "0,1,2", "--engine", engine, "--json"],
        cwd=ROOT, capture_output=True, text=True, timeout=120,
    )
    assert out.returncode in (0, 1), out.stderr
    assert json.loads(out.stdout)["engine"] == engine
    design = subprocess.run(
        [sys.executable, "-m", "robustcheck", "leaders", str(path), "--property", "strong", "-r", "2", "--json"],
        cwd=ROOT, capture_output=True, text=True, timeout=120,
    )
    assert design.returncode in (0, 1), design.stderr
    assert json.loads(design.stdout)["property"] == "strong"
