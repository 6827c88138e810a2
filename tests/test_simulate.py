"""The W-MSR simulator against an obviously-correct scalar reference, and its measurements.

docs/definitions.md, *W-MSR*, is the specification: only values strictly
above or below the agent's own are filtered (all of them when F or fewer,
else the F extreme ones), equal values are never removed, and the update is a
convex combination of the remaining set, own value included.
"""

from __future__ import annotations

import json
import math
import random

import numpy as np
import pytest
from conftest import random_cases, random_digraph

from robustcheck.errors import InvalidParameter
from robustcheck.families import circulant
from robustcheck.graph import Digraph
from robustcheck.simulate import Behavior, Reference, adversary_model, parse_behavior, read_script, simulate
from robustcheck.simulate.wmsr import HULL_SLACK, measure_run, random_weights, trajectory_dict, wmsr_step


def reference_remaining(own: float, received: list[float], F: int) -> list[float]:
    """R_i[t], written straight from the definition (scalar, no cleverness)."""
    greater = sorted(v for v in received if v > own)
    smaller = sorted(v for v in received if v < own)
    equal = [v for v in received if v == own]
    kept_greater = [] if len(greater) <= F else greater[: len(greater) - F]
    kept_smaller = [] if len(smaller) <= F else smaller[F:]
    return [own] + equal + kept_greater + kept_smaller


def reference_run(sim) -> np.ndarray:
    """Re-run ``sim`` with the scalar rule, taking leaders' and adversaries' values from ``sim``."""
    D, F, values = sim.D, sim.F, sim.values
    sent = {}
    if sim.sent is not None:
        sources, receivers, arc_values = sim.sent
        for e, (j, i) in enumerate(zip(sources, receivers)):
            sent[(int(j), int(i))] = arc_values[:, e]
    x = values[0].copy()
    out = [x.copy()]
    for t in range(sim.steps):
        new = values[t + 1].copy()  # leaders and adversaries as recorded
        for i in sim.normal_indices:
            received = [sent[(j, i)][t] if (j, i) in sent else x[j] for j in D.in_neighbors[i]]
            remaining = reference_remaining(x[i], received, F)
            new[i] = sum(remaining) / len(remaining)
        x = new
        out.append(x.copy())
    return np.array(out)


def _case(n, p, seed, rule):
    D = random_digraph(n, p, seed)
    rng = random.Random(seed)
    F = rng.randint(0, 3)
    nodes = list(range(n))
    rng.shuffle(nodes)
    adversaries = nodes[: rng.randint(0, max(0, n // 3))]
    leaders = nodes[len(adversaries): len(adversaries) + rng.randint(0, n // 3)]
    if rng.random() < 0.5 and adversaries:
        leaders = leaders + adversaries[:1]  # a misbehaving leader
    return D, F, leaders, adversaries


@pytest.mark.parametrize("rule", ["constant", "sinusoid:30,7", "ramp:2,1", "random", "byzantine:40,9"])
@pytest.mark.parametrize("n,p,seed", list(random_cases(8, 12, seed=5, n_min=2)))
def test_vectorised_matches_scalar_reference(n, p, seed, rule):
    """The vectorised update equals the scalar definition on random digraphs, every step and agent."""
    D, F, leaders, adversaries = _case(n, p, seed, rule)
    if len(set(leaders) | set(adversaries)) == n:
        pytest.skip("no normal agent")
    sim = simulate(D, F, leaders=leaders, adversaries=adversaries, behavior=parse_behavior(rule),
                   reference=Reference.parse("0:7,5:-3"), steps=12, seed=seed)
    expected = reference_run(sim)
    assert np.allclose(sim.values, expected, rtol=1e-12, atol=1e-9)


def test_ties_are_never_filtered():
    """Equal values stay: an agent with F+2 in-neighbours all equal to it keeps them all (docs/definitions.md)."""
    received = np.array([[5.0, 5.0, 5.0, 5.0, 9.0, np.inf]])
    out = wmsr_step(received, np.array([5]), F=1)
    assert out[0] == pytest.approx(5.0)  # 9 is the one strictly greater value: F = 1 removes it
    received = np.array([[5.0, 9.0, 9.0, 1.0, 5.0, np.inf]])
    # two greater (> F = 1): remove the largest 9, keep the other; one smaller (<= F): removed
    assert wmsr_step(received, np.array([5]), F=1)[0] == pytest.approx((5 + 9 + 5) / 3)


def test_random_weights_bounded_below_and_summing_to_one():
    """Weights w_ij >= alpha and sum_j w_ij = 1 over R_i[t] (the paper's weight conditions)."""
    rng = np.random.default_rng(3)
    mask = rng.random((200, 9)) < 0.6
    mask[:, 0] = True
    weights = random_weights(mask, 0.1, rng)
    assert np.allclose(weights.sum(axis=1), 1.0)
    assert (weights[mask] >= 0.1 - 1e-15).all()
    assert (weights[~mask] == 0).all()


@pytest.mark.parametrize("n,p,seed", list(random_cases(6, 12, seed=11, n_min=3)))
def test_random_weights_stay_in_the_hull_of_the_remaining_set(n, p, seed):
    """With random weights every update lies within [min R_i[t], max R_i[t]]."""
    D, F, leaders, adversaries = _case(n, p, seed, "random")
    if len(set(leaders) | set(adversaries)) == n:
        pytest.skip("no normal agent")
    width = max(len(D.in_neighbors[i]) for i in range(n)) + 1
    sim = simulate(D, F, leaders=leaders, adversaries=adversaries, behavior=parse_behavior("random"),
                   reference=Reference.constant(3.0), steps=10, seed=seed, alpha=1.0 / width / 2)
    for t in range(sim.steps):
        x = sim.values[t]
        for i in sim.normal_indices:
            remaining = reference_remaining(x[i], [x[j] for j in D.in_neighbors[i]], F)
            assert min(remaining) - 1e-9 <= sim.values[t + 1, i] <= max(remaining) + 1e-9


def test_alpha_that_cannot_be_met_is_refused():
    with pytest.raises(InvalidParameter, match="alpha"):
        simulate(circulant(6, 3), 1, alpha=0.3, steps=3)


@pytest.mark.parametrize("rule", ["constant", "sinusoid", "ramp:3", "random", "byzantine"])
@pytest.mark.parametrize("n,p,seed", list(random_cases(6, 14, seed=21, n_min=4)))
def test_lemma3_hull_invariant_under_f_local_adversaries(n, p, seed, rule):
    """Lemma 3 (m̄[t], M̄[t]): with an F-local adversary set, normal agents never leave
    [m̄[t1], M̄[t1]] on an interval where x_r is constant (its proof uses only F-locality)."""
    D = random_digraph(n, p, seed)
    rng = random.Random(seed)
    F = rng.randint(1, 2)
    leaders = rng.sample(range(n), rng.randint(0, n // 3))
    # Greedily add adversaries while the set stays F-local.
    adversaries: list[int] = []
    for j in rng.sample(range(n), n):
        trial = frozenset(adversaries + [j])
        normal = [i for i in range(n) if i not in trial and i not in leaders]
        if normal and adversary_model(D.in_neighbors, F, trial, normal)["f_local"] and len(trial) < n // 2:
            adversaries.append(j)
    sim = simulate(D, F, leaders=leaders, adversaries=adversaries, behavior=parse_behavior(rule),
                   reference=Reference.parse("0:40,15:-30,30:5"), steps=45, seed=seed)
    assert sim.model["f_local"]
    assert sim.measurements.in_hull


def test_hull_check_can_fail_without_f_locality():
    """The hull measurement is not vacuous: F = 0 on a complete digraph with a constant adversary at 100
    pulls every normal agent out of the hull of their initial values."""
    D = Digraph.from_edges(range(5), [(u, v) for u in range(5) for v in range(5) if u != v])
    sim = simulate(D, 0, adversaries=[0], behavior=parse_behavior("constant:100"), steps=20, seed=1)
    assert not sim.model["f_local"] and not sim.model["f_total"]
    assert not sim.measurements.in_hull


def test_measurements_on_a_known_trajectory():
    """converged_step is the first step after which the error stays <= tol; None when it ends above."""
    values = np.array([[0.0, 10.0], [4.0, 6.0], [4.9995, 5.0004], [5.0, 5.0]])
    m = measure_run(values, [0, 1], np.full(4, 5.0), [(0, 4, 5.0)], tol=1e-3)
    assert m.converged_step == 2 and m.final_spread == 0 and m.max_error == 0 and m.in_hull
    values[3, 0] = 4.0
    m = measure_run(values, [0, 1], np.full(4, 5.0), [(0, 4, 5.0)], tol=1e-3)
    assert m.converged_step is None and m.max_error == pytest.approx(1.0)
    escaped = np.array([[0.0, 10.0], [-1.0, 6.0]])
    assert not measure_run(escaped, [0, 1], None, [], tol=1e-3).in_hull
    inside = np.array([[0.0, 10.0], [-HULL_SLACK / 2, 6.0]])
    assert measure_run(inside, [0, 1], None, [], tol=1e-3).in_hull


def test_reference_parsing_and_intervals():
    ref = Reference.parse("0:30,100:-20,200:0")
    assert ref.intervals(250) == [(0, 100, 30.0), (100, 200, -20.0), (200, 251, 0.0)]
    assert ref.values(250)[[0, 99, 100, 250]].tolist() == [30, 30, -20, 0]
    assert ref.intervals(150) == [(0, 100, 30.0), (100, 151, -20.0)]
    for bad in ("5:1", "0:1,0:2", "0:x", ""):
        with pytest.raises(InvalidParameter):
            Reference.parse(bad)


def test_behaviour_rules():
    rng = np.random.default_rng(0)
    ramp = parse_behavior("ramp:2,1").states(100, ["a", "b"], rng)
    assert ramp[100].tolist() == [201.0, -201.0]  # unbounded, alternately up and down
    sine = parse_behavior("sinusoid:10,20,0").states(40, ["a"], rng)
    assert sine[5, 0] == pytest.approx(10 * math.sin(2 * math.pi * 5 / 20))
    first = parse_behavior("random:-1,1").states(50, ["a", "b"], np.random.default_rng(4))
    again = parse_behavior("random:-1,1").states(50, ["a", "b"], np.random.default_rng(4))
    assert np.array_equal(first, again) and (np.abs(first) <= 1).all()
    assert Behavior.hold([1.0, 2.0]).states(3, ["a", "b"], rng)[3].tolist() == [1.0, 2.0]
    with pytest.raises(InvalidParameter):
        parse_behavior("sinusoid:1,0")
    with pytest.raises(InvalidParameter):
        parse_behavior("no-such-rule-or-file")


def test_byzantine_sends_different_values_per_out_neighbour():
    """A Byzantine agent may send a different value to each out-neighbour (docs/definitions.md)."""
    sim = simulate(circulant(8, 3), 1, adversaries=[0], behavior=parse_behavior("byzantine"), steps=5, seed=2)
    sources, receivers, values = sim.sent
    assert set(sources.tolist()) == {0} and set(receivers.tolist()) == {1, 2, 3}
    assert len({round(v, 9) for v in values[3]}) == 3


def test_scripted_csv_and_json(tmp_path):
    csv_path = tmp_path / "script.csv"
    csv_path.write_text("step,1,6\n0,5,-5\n10,50,-50\n")
    json_path = tmp_path / "script.json"
    json_path.write_text(json.dumps({"1": [[0, 5], [10, 50]], "6": [[0, -5], [10, -50]]}))
    states = [read_script(str(p)).states(20, [1, 6], np.random.default_rng(0)) for p in (csv_path, json_path)]
    assert np.array_equal(states[0], states[1])
    assert states[0][9].tolist() == [5, -5] and states[0][10].tolist() == [50, -50]
    with pytest.raises(InvalidParameter, match="no values for adversary 15"):
        read_script(str(csv_path)).states(5, [1, 6, 15], np.random.default_rng(0))
    bad = tmp_path / "bad.csv"
    bad.write_text("step,1\n3,4\n")
    with pytest.raises(InvalidParameter, match="step 0"):
        read_script(str(bad))


def test_adversary_model():
    """F-total: |A| <= F; F-local: |V_i ∩ A| <= F for every normal i (docs/definitions.md)."""
    D = circulant(10, 3)
    assert adversary_model(D.in_neighbors, 1, frozenset({0}), range(1, 10))["f_total"]
    spread = adversary_model(D.in_neighbors, 1, frozenset({0, 5}), [1, 2, 3, 4, 6, 7, 8, 9])
    assert spread["f_local"] and not spread["f_total"]
    close = adversary_model(D.in_neighbors, 1, frozenset({0, 1}), range(2, 10))
    assert not close["f_local"] and close["most_adversarial_in_neighbours"] == 2


def test_trajectory_is_downsampled_and_json_clean():
    sim = simulate(circulant(12, 4), 1, adversaries=[0], behavior=parse_behavior("ramp"), steps=1000, seed=0)
    traj = trajectory_dict(sim)
    assert len(traj["steps"]) <= 200 and traj["steps"][0] == 0 and traj["steps"][-1] == 1000
    json.dumps(traj, allow_nan=False)
    assert traj["roles"]["1"] == "adversary"  # circulant labels are 1..n


# -- command line -------------------------------------------------------------

FIG3 = "instances/paper/fig3_n30_k12.graphml"


def test_cli_simulate_json(cli, tmp_path):
    plot = tmp_path / "run.png"
    res = cli("simulate", FIG3, "-F", "3", "--adversaries", "22,26,28", "--behavior", "ramp",
              "--reference", "0:30,60:-20", "--steps", "120", "--seed", "4", "--plot", plot, "--json")
    assert res.code == 0, res.err
    data = res.json()
    assert data["adversary_model"]["f_local"] and data["leaders"] == list(range(22, 29))
    assert set(data["measured"]) >= {"final_spread", "max_error", "converged_step", "in_hull"}
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    again = cli("simulate", FIG3, "-F", "3", "--steps", "5", "--plot", plot)
    assert again.code == 2 and "already exists" in again.err


def test_cli_warns_when_neither_f_total_nor_f_local(cli):
    res = cli("simulate", FIG3, "-F", "1", "--leaders", "", "--adversaries", "1..6", "--steps", "5")
    assert res.code == 0
    assert "neither F-total nor F-local" in res.err
    assert "F-local no" in res.out


def test_cli_bad_behaviour_is_one_line(cli):
    res = cli("simulate", FIG3, "-F", "3", "--behavior", "sinusoid:1,-2")
    assert res.code == 2 and len(res.err.strip().splitlines()) == 1 and "Traceback" not in res.err


def test_cli_scripted_behaviour_and_initial_file(cli, tmp_path):
    """--behavior FILE and --init FILE: a scripted adversary and given initial values are used as written."""
    script = tmp_path / "attack.csv"
    script.write_text("step,1\n0,100\n3,-100\n")
    init = tmp_path / "init.json"
    init.write_text(json.dumps({str(v): float(v) for v in range(1, 21)}))
    res = cli("simulate", "instances/paper/fig1_n20_k15.graphml", "-F", "3", "--adversaries", "1",
              "--behavior", script, "--init", init, "--steps", "6", "--json")
    assert res.code == 0, res.err
    data = res.json()["trajectory"]
    column = data["agents"].index(1)
    assert [row[column] for row in data["values"]] == [100, 100, 100, -100, -100, -100, -100]
    assert data["values"][0][data["agents"].index(7)] == 7.0
