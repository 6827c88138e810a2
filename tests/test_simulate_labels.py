"""What a user reads from a simulation is keyed by node label (issue 21, item 7; docs/definitions.md, *W-MSR*)."""

from __future__ import annotations

import networkx as nx
import numpy as np
import pytest

import robustcheck as rc
from robustcheck.errors import InvalidParameter


def test_florentine_leaders_adversaries_and_values_are_labels():
    G = nx.florentine_families_graph()
    leaders = ["Medici", "Strozzi", "Guadagni", "Albizzi", "Ridolfi"]
    sim = rc.simulate_wmsr(G, 1, leaders=leaders, adversaries=["Barbadori"], steps=30, seed=3)
    assert sim.leaders == frozenset(leaders)
    assert sim.adversaries == frozenset({"Barbadori"})
    assert set(sim.normal) == set(G) - set(leaders) - {"Barbadori"}
    assert sim.role("Medici") == "leader" and sim.role("Barbadori") == "adversary" and sim.role("Pazzi") == "normal"
    with pytest.raises(InvalidParameter):
        sim.role(0)  # an index is not a label of this graph
    assert set(sim.trajectories) == set(G) and set(sim.final_values) == set(G)
    for label, trajectory in sim.trajectories.items():
        i = sim.D.index[label]
        assert trajectory.shape == (31,) and np.array_equal(trajectory, sim.values[:, i])
        assert sim.final_values[label] == float(sim.values[-1, i])
    # leaders that follow x_r hold the reference (default 40), the adversary its constant 100
    assert sim.final_values["Medici"] == 40.0 and sim.final_values["Barbadori"] == 100.0
    assert not sim.trajectories["Medici"].flags.writeable  # a view the user cannot corrupt


def test_integer_labels_are_labels_not_indices(tmp_path):
    """On a file numbered 1..n, sim.leaders holds the file's numbers, not the positions 0..n-1."""
    path = tmp_path / "c.edgelist"
    G = nx.relabel_nodes(nx.circulant_graph(8, [1, 2]), {i: i + 1 for i in range(8)})
    nx.write_edgelist(G, path, data=False)
    D = rc.load_graph(path, undirected=True).digraph
    sim = rc.simulate_wmsr(D, 1, adversaries=[8], steps=5)
    assert sim.adversaries == frozenset({8}) and sim.adversary_indices == frozenset({D.index[8]})
    assert 8 not in sim.normal and sorted(sim.normal) == list(range(1, 8))
