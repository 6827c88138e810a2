"""Counterexample replay: every replayed certificate shows the failure it predicts.

The constructions (robustcheck/simulate/replay.py) follow LeBlanc et al. 2013
(r-robustness and (F+1,F+1)-robustness are necessary for W-MSR under the
F-local and F-total models) and Section 3.B of Usevitch & Panagou (r- and
(r,s)-robustness do not suffice for tracking; a set C that is not reachable
enough stays away from the leaders).
"""

from __future__ import annotations

import itertools
import json
import random

import pytest
from conftest import random_cases, random_digraph

from robustcheck import definitions as defs
from robustcheck.api import verify
from robustcheck.errors import InvalidParameter
from robustcheck.families import circulant
from robustcheck.result import Verdict
from robustcheck.simulate.replay import HIGH, LOW, NO_ATTACK, REFERENCE, replay, synthesise_adversaries

CONTRACT = {"attack", "F", "adversaries", "behavior", "leaders", "reference", "steps", "measured",
            "failure_shown", "failure", "trajectory"}


def _fails(D, prop, engine, **params):
    result = verify(D, prop, engine=engine, **params)
    return result if result.verdict is Verdict.FAILS else None


@pytest.mark.parametrize("n,p,seed", list(random_cases(10, 9, seed=31, n_min=3)))
def test_r_robust_counterexample_replay_keeps_s1_and_s2_apart(n, p, seed):
    """Not (F+1)-robust: S1 held at a and S2 at b forever under W-MSR(F), no adversaries (LeBlanc et al. 2013)."""
    D = random_digraph(n, p, seed)
    r = random.Random(seed).randint(1, max(1, (n + 1) // 2))
    # the seeded r, or the first level above it that fails (no digraph with n >= 2 is (⌈n/2⌉+1)-robust)
    r, result = next((level, found) for level in range(r, n + 1)
                     if (found := _fails(D, "r-robust", "exhaustive", r=level)) is not None)
    out = replay(D, result, steps=60, seed=seed)
    assert r - 1 == out.attack.F and not out.attack.adversaries
    assert out.failure_shown
    assert out.simulation.measurements.final_spread == pytest.approx(HIGH - LOW)
    S1 = [D.index[v] for v in result.certificate["S1"]]
    assert (out.simulation.values[:, S1] == LOW).all()


@pytest.mark.parametrize("n,p,seed", list(random_cases(10, 9, seed=41, n_min=3)))
def test_rs_robust_counterexample_replay_is_an_f_total_attack(n, p, seed):
    """Not (F+1,F+1)-robust: the <= F agents of X_S1 ∪ X_S2 hold a and b and W-MSR(F) never reaches
    consensus (LeBlanc et al. 2013, F-total model)."""
    D = random_digraph(n, p, seed)
    F = random.Random(seed).randint(0, 2)
    # the seeded F, or the first F above it with D not (F+1,F+1)-robust (it is not once F+1 > ⌈n/2⌉)
    F, result = next((level, found) for level in range(F, n)
                     if (found := _fails(D, "rs-robust", "exhaustive", r=level + 1, s=level + 1)) is not None)
    out = replay(D, result, steps=60, seed=seed)
    S1, S2 = (frozenset(D.index[v] for v in result.certificate[k]) for k in ("S1", "S2"))
    assert out.attack.adversaries == defs.reachable_members(D, S1, F + 1) | defs.reachable_members(D, S2, F + 1)
    assert out.attack.F == F and out.simulation.model["f_total"]
    assert out.failure_shown and out.simulation.measurements.final_spread >= HIGH - LOW - 1e-9


def _brute_force_attack(D, F, C, leaders, trusted):
    """Is there ANY adversary set outside C (and the leaders, if trusted) that blocks C and is F-local?"""
    candidates = [j for j in range(D.n) if j not in C and not (trusted and j in leaders)]
    for size in range(len(candidates) + 1):
        for A in map(frozenset, itertools.combinations(candidates, size)):
            blocked = all(len(D.in_neighbors[i] - C - A) <= F for i in C)
            normal = [i for i in range(D.n) if i not in A and i not in leaders]
            if blocked and all(len(D.in_neighbors[i] & A) <= F for i in normal):
                return A
    return None


@pytest.mark.parametrize("trusted", [False, True])
@pytest.mark.parametrize("n,p,seed", list(random_cases(12, 9, seed=51, n_min=4)))
def test_attack_synthesis_agrees_with_brute_force(n, p, seed, trusted):
    """The SAT synthesis finds a blocking F-local set exactly when one exists, and a smallest one."""
    D = random_digraph(n, p, seed)
    rng = random.Random(seed)
    F = rng.randint(1, 2)
    leaders = frozenset(rng.sample(range(n), rng.randint(1, n // 2)))
    rest = [i for i in range(n) if i not in leaders]
    C = frozenset(rng.sample(rest, rng.randint(1, len(rest))))
    status, A = synthesise_adversaries(D, F, C, leaders, trusted)
    expected = _brute_force_attack(D, F, C, leaders, trusted)
    assert status == ("found" if expected is not None else "none")
    if A is not None:
        assert len(A) == len(expected)
        assert not (A & C) and not (trusted and A & leaders)


@pytest.mark.parametrize("n,p,seed", list(random_cases(10, 9, seed=61, n_min=4)))
def test_strong_counterexample_replay(n, p, seed):
    """Strong r-robustness fails with C: C stays at a while the leaders hold x_r (Section 3.B; Theorem 1 needs
    r = 2F+1). With r even, F = r-1 and no adversary is needed; with r odd an F-local attack is synthesised."""
    D = random_digraph(n, p, seed)
    rng = random.Random(seed)
    leaders = rng.sample(list(D.labels), rng.randint(1, n // 2))
    r = rng.randint(1, 5)
    # the seeded r, or the first r above it that fails (it does at r = n: C = V \ L hears at most |L| < n)
    r, result = next((level, found) for level in range(r, n + 1)
                     if (found := _fails(D, "strong", "naive", r=level, leaders=leaders)) is not None)
    out = replay(D, result, steps=50, seed=seed)
    C = [D.index[v] for v in result.certificate["C"]]
    if r % 2 == 0:
        assert r - 1 == out.attack.F and not out.attack.adversaries
    else:
        assert (r - 1) // 2 == out.attack.F
    if out.attack.exists:
        assert out.failure_shown and out.simulation.model["f_local"]
        assert (out.simulation.values[:, C] == LOW).all()
        if out.simulation.measurements.max_error is not None:
            assert out.simulation.measurements.max_error >= REFERENCE - LOW - 1e-9
    else:
        assert not out.failure_shown and NO_ATTACK in out.failure


def test_tlf_replay_keeps_the_leaders_trusted():
    """TLF (Theorem 2's condition) fails on C_10(1..4) with leaders {1, 5} and F = 2: the replay's adversaries
    avoid the leaders (they are trusted) and C stays at a while the leaders hold x_r."""
    D = circulant(10, 4)
    result = _fails(D, "tlf", "naive", F=2, leaders=[1, 5])
    assert result is not None
    out = replay(D, result, steps=80)
    assert not (out.attack.adversaries & out.attack.leaders)  # TLF: leaders are trusted
    assert out.failure_shown
    assert out.simulation.measurements.max_error == pytest.approx(REFERENCE - LOW)


def test_no_constant_attack_is_reported_plainly():
    """TLF fails on C_10(1..4), leaders {1, 5}, F = 1, but no F-local constant attack outside C exists:
    the replay says so in the issue's words and does not claim a failure."""
    D = circulant(10, 4)
    result = _fails(D, "tlf", "naive", F=1, leaders=[1, 5])
    out = replay(D, result, steps=30)
    C = frozenset(D.index[v] for v in result.certificate["C"])
    assert _brute_force_attack(D, 1, C, frozenset({0, 4}), trusted=True) is None
    assert not out.attack.exists and not out.failure_shown
    assert NO_ATTACK in out.failure


def test_holds_and_reachable_results_are_not_replayable():
    D = circulant(10, 4)
    with pytest.raises(InvalidParameter, match="fails"):
        replay(D, verify(D, "r-robust", r=2))
    reach = verify(D, "r-reachable", r=9, S=[1, 2])
    with pytest.raises(InvalidParameter, match="not replayable"):
        replay(D, reach)


def test_replay_json_contract():
    D = circulant(9, 4)
    result = _fails(D, "strong", "naive", r=5, leaders=[1, 2, 3])
    data = replay(D, result, steps=500).to_dict()
    assert set(data) >= CONTRACT
    assert set(data["measured"]) == {"final_spread", "max_error", "converged_step", "in_hull"}
    assert set(data["trajectory"]) == {"steps", "agents", "values", "roles"}
    assert len(data["trajectory"]["steps"]) <= 200
    assert set(data["trajectory"]["roles"].values()) <= {"normal", "leader", "adversary"}
    assert data["reference"] == [[0, REFERENCE]]
    json.dumps(data, allow_nan=False)


GRAPH = "instances/paper/example_n10_k7.graphml"


def test_cli_verify_replay_and_replay_command_agree(cli, tmp_path):
    res = cli("verify", GRAPH, "--property", "r-robust", "-r", "5", "--replay", "--steps", "40", "--json")
    assert res.code == 1
    data = res.json()
    assert data["verdict"] == "fails" and data["replay"]["failure_shown"]
    result_path = tmp_path / "result.json"
    result_path.write_text(json.dumps({k: v for k, v in data.items() if k != "replay"}))
    plot = tmp_path / "replay.png"
    # The result lies in another folder than the graph, so the graph is given (a result names only files beside it).
    again = cli("replay", result_path, "--graph", GRAPH, "--steps", "40", "--plot", plot, "--json")
    assert again.code == 0, again.err
    assert again.json()["replay"] == data["replay"]
    assert plot.exists()


def test_cli_verify_replay_text_and_holds_warning(cli):
    res = cli("verify", GRAPH, "--property", "tlf", "-F", "3", "--engine", "naive", "--replay", "--steps", "30")
    assert res.code == 1 and "FAILURE SHOWN" in res.out
    holds = cli("verify", GRAPH, "--property", "r-robust", "-r", "2", "--replay")
    assert holds.code == 0 and "nothing to replay" in holds.err


def test_cli_replay_bad_file(cli, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{}")
    res = cli("replay", bad)
    assert res.code == 2 and "not a robustcheck result" in res.err and "Traceback" not in res.err


def test_strong_without_leaders_says_there_is_nothing_to_track():
    """docs/definitions.md: with L = ∅ strong robustness fails with C = V; the replay explains instead of claiming."""
    D = circulant(6, 2)
    result = _fails(D, "strong", "naive", r=1, leaders=[])
    out = replay(D, result, steps=10)
    assert not out.failure_shown and "no leaders" in out.failure


def test_strong_without_f_local_attack_replays_with_f_r_minus_1():
    """When no F-local attack exists for F = (r-1)/2, the same C is still not r-reachable, so W-MSR with
    F = r - 1 is blocked without adversaries (the r = F+1 case); the note says so and -F shows it."""
    D = random_digraph(8, 0.5, 7)
    leaders = random.Random(7).sample(list(D.labels), 2)
    result = _fails(D, "strong", "naive", r=3, leaders=leaders)
    first = replay(D, result, steps=30)
    C = frozenset(D.index[v] for v in result.certificate["C"])
    assert _brute_force_attack(D, 1, C, frozenset(D.index[v] for v in leaders), trusted=False) is None
    assert not first.failure_shown and NO_ATTACK in first.failure and "-F 2" in first.failure
    second = replay(D, result, F=2, steps=30)
    assert second.failure_shown and not second.attack.adversaries


def test_cli_replay_of_a_repair_result_is_the_repair_replay(cli, tmp_path):
    """issue 18, item 13: `replay` on a repair --json result (a KeyError 'verdict' before) replays the
    original counterexample before and after the repair, exactly as repair --replay does; exit 0 when
    the failure is shown before and the attack defeated after. With an arc removed from the file the
    attack is not defeated (exit 1); a repair of a graph that already held has nothing to replay, and
    the verify-only options are refused: one line, exit 2."""
    res = cli("repair", GRAPH, "--property", "r-robust", "-r", "5", "--replay", "--steps", "40", "--json")
    assert res.code == 0, res.err
    data = res.json()
    saved = tmp_path / "repair.json"
    saved.write_text(json.dumps({k: v for k, v in data.items() if k != "replay"}))
    again = cli("replay", saved, "--graph", GRAPH, "--steps", "40", "--json")
    assert again.code == 0, again.err
    assert again.json()["replay"] == data["replay"]
    assert data["replay"]["before"]["failure_shown"] and data["replay"]["after"]["attack_defeated"]
    text = cli("replay", saved, "--graph", GRAPH, "--steps", "40")
    assert text.code == 0 and "FAILURE SHOWN" in text.out and "ATTACK DEFEATED" in text.out
    dropped = dict(data, arcs=data["arcs"][:-1], size=len(data["arcs"]) - 1)
    dropped.update(cost=dropped["size"], lower=dropped["size"], upper=dropped["size"])
    dropped.pop("replay")
    saved.write_text(json.dumps(dropped))
    weak = cli("replay", saved, "--graph", GRAPH, "--steps", "40")
    assert weak.code == 1 and "attack not defeated" in weak.out, weak.err
    saved.write_text(json.dumps({k: v for k, v in data.items() if k != "replay"}))
    for flags, problem in ((("-F", "1"), "-F applies to a verify result"),
                           (("--plot", tmp_path / "p.png"), "--plot applies to a verify result")):
        refused = cli("replay", saved, "--graph", GRAPH, *flags)
        assert refused.code == 2 and problem in refused.err and len(refused.err.strip().splitlines()) == 1
    holds = cli("repair", GRAPH, "--property", "r-robust", "-r", "2", "--json")
    saved.write_text(holds.out)
    nothing = cli("replay", saved, "--graph", GRAPH)
    assert nothing.code == 2 and "no attack to replay" in nothing.err and "Traceback" not in nothing.err
    assert len(nothing.err.strip().splitlines()) == 1
