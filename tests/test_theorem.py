"""Theorems 3 and 4 of Usevitch & Panagou (ACC 2018) and the ``theorem`` command.

Theorem 3 (directed C_n(1..k)) and Theorem 4 (undirected C_n(±1..±k)): a run
P_L of at most k consecutive agents with >= 2F+1 leaders gives strong
(2F+1)-robustness w.r.t. L; a run of at most k-F agents with >= F+1 leaders
gives TLF robustness with parameter F.
"""

from __future__ import annotations

import itertools
import json
import random

import pytest
from conftest import INSTANCES, shuffled

from robustcheck.api import verify
from robustcheck.families import circulant
from robustcheck.io import load_graph, write_graph
from robustcheck.result import Verdict
from robustcheck.theorems import recognise_circulant, strong_window, tlf_window

PAPER = INSTANCES / "paper"


def _sweep(undirected: bool):
    rng = random.Random(4 if undirected else 3)
    for n in range(3, 11):
        # C_n(±1..±k) has 2k distinct offsets only while 2k < n
        for k in range(1, (n - 1) // 2 + 1 if undirected else n):
            D = circulant(n, k, undirected=undirected)
            for _ in range(4):
                leaders = frozenset(v for v in range(n) if rng.random() < rng.choice((0.3, 0.5, 0.8)))
                for F in range((n - 1) // 2 + 1):
                    yield D, n, k, leaders, F


@pytest.mark.parametrize("undirected", [False, True], ids=["theorem3-directed", "theorem4-undirected"])
def test_window_condition_implies_the_property(undirected):
    """Theorem 3 / Theorem 4: whenever a window exists, the exact verdict is holds."""
    checked = 0
    for D, n, k, L, F in _sweep(undirected):
        assert recognise_circulant(D) is not None
        labels = D.label_list(L)
        if strong_window(n, k, L, F) is not None:
            assert verify(D, "strong", r=2 * F + 1, leaders=labels, engine="peel").verdict is Verdict.HOLDS
            checked += 1
        if tlf_window(n, k, L, F) is not None:
            assert verify(D, "tlf", F=F, leaders=labels, engine="peel").verdict is Verdict.HOLDS
            checked += 1
    assert checked > 100  # the sweep really exercises the theorem


@pytest.mark.parametrize("engine", ["peel", "exhaustive", "sat", "ilp:cbc", "ilp:highs"])
def test_paper_example_is_tlf_robust(engine):
    """Paper's example (Section on TLF robustness): n = 10, k = 7, F = 2, leaders {1,4,5} is TLF robust."""
    loaded = load_graph(PAPER / "example_n10_k7.graphml")
    assert recognise_circulant(loaded.digraph).k == 7
    result = verify(loaded.digraph, "tlf", F=2, leaders=[1, 4, 5], engine=engine)
    assert result.verdict is Verdict.HOLDS


@pytest.mark.parametrize("engine", ["peel", "exhaustive", "sat", "ilp:highs", "ilp:cbc"])
@pytest.mark.parametrize("name", ["fig2_n30_k15", "fig3_n30_k12"])
def test_paper_simulation_networks_are_strongly_7_robust(name, engine):
    """Paper simulations (Figs. 2-3, F = 3): C_30(1..15) and C_30(1..12) with leaders {22..28}
    are strongly (2F+1) = 7-robust w.r.t. the leaders; Theorem 3 with P_L = {22..28}."""
    loaded = load_graph(PAPER / f"{name}.graphml")
    assert list(loaded.leaders) == list(range(22, 29))  # stored as the node attribute 'leader'
    D = loaded.digraph
    circ = recognise_circulant(D)
    assert circ is not None and circ.kind == "directed"
    window = strong_window(circ.n, circ.k, D.indices(loaded.leaders), 3)
    assert window is not None and [D.labels[i] for i in window.nodes] == list(range(22, 29))
    assert verify(D, "strong", r=7, leaders=list(loaded.leaders), engine=engine).verdict is Verdict.HOLDS


def test_theorem_command_on_the_paper_example(cli):
    res = cli("theorem", PAPER / "example_n10_k7.graphml", "--leaders", "1,4,5", "-F", "2", "--json")
    assert res.code == 0
    report = res.json()  # exactly one JSON object
    assert report["circulant"] == {"kind": "directed", "n": 10, "k": 7, "theorem": "Theorem 3"}
    tlf = report["conditions"]["tlf"]
    assert tlf["window_holds"] and tlf["verdict"] == "holds"
    assert set(tlf["window"]["leaders"]) >= {1, 4, 5} and tlf["window"]["length"] <= 7 - 2
    assert report["violation"] is False
    text = cli("theorem", PAPER / "example_n10_k7.graphml", "--leaders", "1,4,5", "-F", "2")
    assert "as Theorem 3 predicts" in text.out


def test_theorem_command_says_sufficient_not_necessary(cli, tmp_path):
    """A robust circulant without a window: Theorem 4 is sufficient, not necessary.

    The first undirected circulant (smallest n, k, leader set) that is
    strongly 3-robust w.r.t. L without a Theorem 4 window for F = 1. K_n
    (2k >= n-1) is left out: it is read as C_n(1..n-1) under Theorem 3.
    """
    found = None
    for n, k in itertools.product(range(5, 10), range(1, 4)):
        if 2 * k >= n - 1:
            continue
        D = circulant(n, k, undirected=True)
        for size in range(1, n):
            for L in itertools.combinations(range(n), size):
                L = frozenset(L)
                if strong_window(n, k, L, 1) is None and verify(
                        D, "strong", r=3, leaders=D.label_list(L)).verdict is Verdict.HOLDS:
                    found = (D, L)
                    break
            if found:
                break
        if found:
            break
    assert found is not None
    D, L = found
    path = tmp_path / "circ.graphml"
    write_graph(D, path)
    res = cli("theorem", path, "--leaders", ",".join(str(v) for v in D.label_list(L)), "-F", "1")
    assert res.code == 0
    assert "sufficient, not necessary" in res.out


def test_theorem_command_rejects_a_non_circulant(cli, tmp_path):
    path = tmp_path / "g.edgelist"
    path.write_text("1 2\n2 3\n")
    res = cli("theorem", path, "--leaders", "1", "-F", "0")
    assert res.code == 2
    assert "not circulant" in res.err and str(path) in res.err
    assert res.out == ""


def test_theorem_violation_is_loud(cli, monkeypatch):
    """If a window ever coexisted with a failing verdict, the command must say so and exit 4.

    The real theorem never allows it, so a fake window is planted on a case that fails.
    """
    import robustcheck.catalogue.theorem as theorem_checks
    import robustcheck.cli.theorem as theorem_cli
    from robustcheck.theorems import Window

    monkeypatch.setattr(theorem_checks, "strong_window", lambda n, k, L, F: Window(0, 1, 1, (0,)))
    res = cli("theorem", PAPER / "example_n10_k7.graphml", "--leaders", "1,4,5", "-F", "2", "--json")
    assert res.code == theorem_cli.EXIT_VIOLATION
    report = json.loads(res.out)
    assert report["violation"] and report["conditions"]["strong"]["violation"]
    assert report["conditions"]["strong"]["certificate"]["C"]  # the counterexample is shown
    assert "THEOREM VIOLATION" in res.err


# -- circulants in any node order, and K_n (issue 13, item 5) ---------------------------------

def _template(kind: str, n: int, k: int):
    return circulant(n, k, undirected=kind == "undirected", labels=range(n))


def test_circulants_are_recognised_in_any_node_order():
    """Every C_n(1..k) and C_n(±1..±k) with n <= 16, shuffled three ways: recognised with the
    right kind and k, and the cyclic order returned (starting at node 0) satisfies the definition."""
    from robustcheck.theorems import _is_circulant

    checked = 0
    for n in range(2, 17):
        for undirected in (False, True):
            for k in range(1, (n - 1) // 2 + 1 if undirected else n):
                complete = (2 * k >= n - 1) if undirected else (k == n - 1)
                for seed in range(3):
                    S = shuffled(circulant(n, k, undirected=undirected), seed)
                    circ = recognise_circulant(S, relabel=True)
                    assert circ is not None, (n, k, undirected, seed)
                    if complete:  # K_n is read as C_n(1..n-1), docs/definitions.md, *Paper theorems*
                        assert (circ.kind, circ.k, circ.order) == ("directed", n - 1, None)
                        continue
                    assert (circ.kind, circ.k) == ("undirected" if undirected else "directed", k)
                    assert _is_circulant(S, circ.kind, circ.k, circ.positions) and circ.positions[0] == 0
                    checked += 1
    assert checked > 300


def _regular_lookalike(rng: random.Random, n: int):
    """A seeded digraph whose in- and out-degrees are all equal, often not a circulant.

    Either a circulant with two arcs swapped (a j -> i, b -> c becomes a -> c, b -> i), a union of
    random fixed-point-free permutations, or an undirected random regular graph.
    """
    import networkx as nx

    kind = rng.choice(["moved", "permutations", "regular"])
    if kind == "regular":
        d = rng.randint(2, n - 2)
        if n * d % 2:
            d -= 1
        G = nx.random_regular_graph(d, n, seed=rng.randrange(10**6))
        return {(u, v) for u, v in G.edges} | {(v, u) for u, v in G.edges}
    if kind == "permutations":
        edges: set[tuple[int, int]] = set()
        for _ in range(rng.randint(1, 3)):
            while True:
                image = list(range(n))
                rng.shuffle(image)
                new = {(v, image[v]) for v in range(n)}
                if all(v != w for v, w in new) and not new & edges:
                    edges |= new
                    break
        return edges
    undirected = rng.random() < 0.4
    k = rng.randint(1, (n - 2) // 2 if undirected else n - 2)
    D = circulant(n, k, undirected=undirected, labels=range(n))
    edges = {(D.labels[j], D.labels[i]) for j, i in D.arcs()}
    a, b = rng.sample(sorted(edges), 2)
    if (a[0], b[1]) not in edges and (b[0], a[1]) not in edges and a[0] != b[1] and b[0] != a[1]:
        edges = (edges - {a, b}) | {(a[0], b[1]), (b[0], a[1])}
    return edges


def test_recognition_up_to_relabelling_agrees_with_networkx_isomorphism():
    """On 400 seeded digraphs with regular degrees (near-circulants, unions of permutations,
    random regular graphs, their nodes shuffled), relabel=True recognises exactly those
    isomorphic to the circulant template of their degree (networkx's VF2)."""
    import networkx as nx

    from robustcheck.graph import Digraph

    rng = random.Random(5)
    positives = negatives = 0
    for case in range(400):
        n = rng.randint(4, 9)
        edges = _regular_lookalike(rng, n)
        labels = list(range(n))
        rng.shuffle(labels)
        S = Digraph.from_edges(labels, sorted(edges))
        circ = recognise_circulant(S, relabel=True)
        G = nx.DiGraph(sorted(edges))
        G.add_nodes_from(range(n))
        degree = S.in_degrees[0]
        candidates = []
        if degree and all(d == degree for d in S.in_degrees):
            candidates = [("directed", degree)] + ([("undirected", degree // 2)] if degree % 2 == 0 else [])
        iso = [(kind, kk) for kind, kk in candidates
               if nx.is_isomorphic(G, _template(kind, n, kk).to_networkx())]
        if circ is None:
            assert not iso, (case, sorted(edges))
            negatives += 1
        else:
            assert (circ.kind, circ.k) in iso, (case, circ)
            positives += 1
    assert positives > 50 and negatives > 100


def test_theorem_command_on_a_shuffled_circulant(cli, tmp_path):
    """The paper's example C_10(1..7), leaders {1, 4, 5}, F = 2, written in a shuffled order:
    same windows and verdicts as the file in order, and the cyclic order is printed."""
    D = load_graph(PAPER / "example_n10_k7.graphml").digraph
    path = tmp_path / "shuffled.graphml"
    write_graph(shuffled(D, 1), path)
    before = cli("theorem", PAPER / "example_n10_k7.graphml", "--leaders", "1,4,5", "-F", "2", "--json").json()
    after = cli("theorem", path, "--leaders", "1,4,5", "-F", "2", "--json")
    assert after.code == 0, after.err
    report = after.json()
    assert report["circulant"] == before["circulant"]
    cyclic = report["cyclic_order"]
    start = cyclic.index(1)
    assert cyclic[start:] + cyclic[:start] == list(range(1, 11))  # agents 1..10, rotated
    for name in ("strong", "tlf"):
        assert report["conditions"][name]["verdict"] == before["conditions"][name]["verdict"]
        assert report["conditions"][name]["window_holds"] == before["conditions"][name]["window_holds"]
    window = report["conditions"]["tlf"]["window"]["nodes"]
    assert len(window) == 5 and set(window) >= {1, 4, 5}
    text = cli("theorem", path, "--leaders", "1,4,5", "-F", "2")
    assert "cyclic order" in text.out and "as Theorem 3 predicts" in text.out


def test_complete_graph_uses_theorem_3(cli, tmp_path):
    """K_5 with L = {1, 2, 3}, F = 1 (the docs writer's case): Theorem 3 with k = n - 1 = 4 gives
    the window {1, 2, 3} for strong 3-robustness; Theorem 4 with k = 2 gives none."""
    path = tmp_path / "k5.graphml"
    write_graph(circulant(5, 2, undirected=True), path)
    res = cli("theorem", path, "--leaders", "1,2,3", "-F", "1", "--json")
    assert res.code == 0
    report = res.json()
    assert report["circulant"] == {"kind": "directed", "n": 5, "k": 4, "theorem": "Theorem 3",
                                   "also": {"kind": "undirected", "k": 2, "theorem": "Theorem 4"}}
    strong = report["conditions"]["strong"]
    assert strong["window_holds"] and strong["window"]["nodes"] == [1, 2, 3] and strong["verdict"] == "holds"
    assert strong_window(5, 2, frozenset({0, 1, 2}), 1) is None  # what Theorem 4 alone would say
    assert "Theorem 3 is used" in cli("theorem", path, "--leaders", "1,2,3", "-F", "1").out


def test_sat_rotation_break_on_shuffled_circulants_keeps_every_answer():
    """The SAT formula pins node 0 in S1 on circulants recognised in any order (rotations of the
    cyclic order are automorphisms taking any node to node 0, docs/definitions.md, *Symmetry
    constraints*): r(D) and s*(r) still match the exhaustive engine."""
    from robustcheck.api import optimize

    relabelled = 0
    for n in range(4, 11):
        for undirected in (False, True):
            for k in range(1, (n - 2) // 2 + 1 if undirected else n - 1):
                S = shuffled(circulant(n, k, undirected=undirected), n + k)
                relabelled += recognise_circulant(S) is None  # not a circulant in its own node order
                r = optimize(S, "r", engine="sat").value
                assert r == optimize(S, "r", engine="exhaustive").value, (n, k, undirected)
                if r >= 1:
                    assert optimize(S, "s", engine="sat", r=r).value == optimize(S, "s", engine="exhaustive",
                                                                                   r=r).value
    assert relabelled > 40
