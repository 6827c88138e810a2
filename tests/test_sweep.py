"""Theorem sweeps: configurations, window flags and verdicts against brute force, reports and exit codes."""

from __future__ import annotations

import itertools
import json
import random

import pytest

from robustcheck import definitions as defs
from robustcheck.catalogue import sweep
from robustcheck.executor import open_executor
from robustcheck.families import circulant
from robustcheck.theorems import Window


def _orbits(n: int, undirected: bool) -> int:
    """Distinct nonempty proper leader sets up to rotation (and reflection), by brute force."""
    seen, count = set(), 0
    for subset in range(1, (1 << n) - 1):
        if subset in seen:
            continue
        count += 1
        members = [i for i in range(n) if subset >> i & 1]
        images = [[(sign * i + shift) % n for i in members] for shift in range(n)
                  for sign in ((1, -1) if undirected else (1,))]
        seen.update(sum(1 << i for i in image) for image in images)
    return count


# OEIS A000031 (binary necklaces) and A000029 (binary bracelets), n = 1..10.
NECKLACES = [2, 3, 4, 6, 8, 14, 20, 36, 60, 108]
BRACELETS = [2, 3, 4, 6, 8, 13, 18, 30, 46, 78]


@pytest.mark.parametrize("n", range(2, 11))
@pytest.mark.parametrize("undirected", [False, True])
def test_leader_sets_are_one_per_symmetry_class(n, undirected):
    masks = sweep.leader_sets(n, undirected, None, random.Random(0))
    assert len(masks) == _orbits(n, undirected) == (BRACELETS if undirected else NECKLACES)[n - 1] - 2
    assert all(sweep.canonical_mask(m, n, undirected) == m for m in masks)


def test_sampled_leader_sets_are_seeded_canonical_and_distinct():
    first = sweep.leader_sets(16, True, 25, random.Random(5))
    assert first == sweep.leader_sets(16, True, 25, random.Random(5))
    assert len(first) == len(set(first)) == 25
    assert all(sweep.canonical_mask(m, 16, True) == m and 0 < m < (1 << 16) - 1 for m in first)


def _window_by_brute_force(n, L, max_length, needed):
    """Some run of <= max_length consecutive agents (mod n) holding >= needed leaders."""
    return any(sum((start + t) % n in L for t in range(length)) >= needed
               for start in range(n) for length in range(1, min(max_length, n) + 1))


def _holds_by_brute_force(D, name, F, L):
    followers = [i for i in range(D.n) if i not in L]
    check = defs.is_strong_counterexample if name == "strong" else defs.is_tlf_counterexample
    param = 2 * F + 1 if name == "strong" else F
    return not any(check(D, param, frozenset(L), frozenset(C))
                   for size in range(1, len(followers) + 1) for C in itertools.combinations(followers, size))


@pytest.mark.parametrize("theorem,n,k", [("theorem3", 6, 2), ("theorem3", 7, 4), ("theorem3", 8, 5),
                                         ("theorem4", 7, 2), ("theorem4", 8, 3)])
def test_rows_agree_with_brute_force_windows_and_definitions(theorem, n, k):
    undirected = sweep.THEOREMS[theorem][0]
    masks = sweep.leader_sets(n, undirected, None, random.Random(0))
    rows = sweep.sweep_task(theorem, n, k, masks, [0, 1, 2], "naive", None)
    D = circulant(n, k, undirected=undirected)
    assert len(rows) == 3 * len(masks)
    for row in rows:
        L = {label - 1 for label in row["leaders"]}
        F = row["F"]
        assert row["strong"]["window"] == _window_by_brute_force(n, L, k, 2 * F + 1)
        assert row["tlf"]["window"] == _window_by_brute_force(n, L, k - F, F + 1)
        for name in sweep.PROPERTIES:
            assert row[name]["verdict"] == ("holds" if _holds_by_brute_force(D, name, F, L) else "fails")


@pytest.mark.parametrize("theorem", ["theorem3", "theorem4"])
def test_no_configuration_contradicts_the_theorem_for_small_n(theorem):
    """Usevitch & Panagou, ACC 2018, Theorems 3 and 4: the window conditions are sufficient (n <= 9, F <= 2)."""
    tasks = sweep.plan_tasks(theorem, range(3, 10), [0, 1, 2], samples=None, enumerate_max=10, seed=0,
                             engine="naive", time_limit=None)
    with open_executor(workers=1) as executor:
        result = sweep.run_sweep(theorem, tasks, executor)
    assert result.rows and not result.problems("contradiction") and not result.problems("unchecked")
    gaps = {name for name, _ in result.problems("gap")}
    if theorem == "theorem3":
        # in C_n(1..k) the in-neighbours of i are the run i-k..i-1, so without a strong window C = V \ L
        # is a counterexample: the strong condition is also necessary; TLF's is not
        assert gaps == {"tlf"}
    else:
        assert gaps == {"strong", "tlf"}


def test_a_known_gap_is_counted():
    """C_3(1,2) = K_3 with leaders {1,2}, F = 1: the TLF window needs a run of <= k-F = 1 agent with 2 leaders,
    yet follower 3 has both leaders as in-neighbours (F+1 = 2), so TLF robustness holds."""
    rows = sweep.sweep_task("theorem3", 3, 2, [0b011], [1], "naive", None)
    assert rows[0]["tlf"] == {"window": False, "verdict": "holds", "engine": "naive", "certificate": None}


def test_cli_writes_the_report_and_refuses_to_overwrite_it(cli, tmp_path):
    report = tmp_path / "t3.md"
    res = cli("sweep", "theorem3", "--n", "3..6", "--F", "0..1", "--workers", "1", "--report", report)
    assert res.code == 0, res.err
    text = report.read_text()
    assert text.startswith("# Theorem 3 sweep") and "| 6 | 5 | 1 |" in text and "Smallest gap examples" in text
    again = cli("sweep", "theorem3", "--n", "3..6", "--workers", "1", "--report", report)
    assert again.code == 2 and "--force" in again.err


def test_cli_json_is_one_object_and_sampling_is_seeded(cli):
    argv = ("sweep", "theorem4", "--n", "12", "--F", "1", "--samples", "3", "--enumerate-max", "5", "--seed", "7",
            "--workers", "1", "--report", "-", "--json")
    first, second = cli(*argv), cli(*argv)
    assert first.code == 0 and first.json() == second.json()
    assert first.json()["configurations"] == 3 * 6  # 3 leader sets for each k = 1..6, one F


def test_a_contradiction_is_printed_with_its_certificate_and_exits_1(cli, monkeypatch):
    """Simulate a false theorem: pretend every leader set has a strong window."""
    from robustcheck.catalogue import theorem

    monkeypatch.setattr(theorem, "strong_window", lambda n, k, L, F: Window(0, 1, 1, (0,)))
    res = cli("sweep", "theorem3", "--n", "4", "--F", "1", "--workers", "1", "--report", "-")
    assert res.code == 1
    line = next(line for line in res.out.splitlines() if line.startswith("CONTRADICTION"))
    certificate = json.loads(line.split("certificate ", 1)[1])
    assert certificate.get("C")


def test_unchecked_configurations_exit_3(cli):
    """--engine naive refuses n > 14: the configurations are reported as unchecked, never as passing."""
    res = cli("sweep", "theorem3", "--n", "15", "--F", "0", "--samples", "1", "--enumerate-max", "3",
              "--engine", "naive", "--workers", "1", "--report", "-", "--json")
    data = res.json()
    assert res.code == 3 and data["unchecked_count"] == 2 * data["configurations"] > 0


@pytest.fixture(scope="module")
def dask_address(tmp_path_factory):
    distributed = pytest.importorskip("distributed")
    import dask

    # The scheduler's and worker's scratch folder is the module's own (the default, before a test's root is set, is /tmp).
    with dask.config.set({"temporary-directory": str(tmp_path_factory.mktemp("dask"))}), \
            distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False, protocol="tcp",
                                     host="127.0.0.1", dashboard_address=":0") as cluster:
        yield cluster.scheduler_address


def test_the_dask_path_gives_the_same_sweep_as_the_local_one(dask_address):
    tasks = sweep.plan_tasks("theorem4", range(5, 9), [0, 1], samples=None, enumerate_max=10, seed=0,
                             engine="auto", time_limit=None)
    with open_executor(workers=1) as local:
        expected = sweep.run_sweep("theorem4", tasks, local)
    with open_executor(dask=dask_address) as remote:
        found = sweep.run_sweep("theorem4", tasks, remote)
    assert found.rows == expected.rows
