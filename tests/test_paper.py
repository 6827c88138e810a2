"""The claims of Section 6 of Usevitch & Panagou (ACC 2018), asserted on our reproduction.

Each figure's run is the one ``robustcheck paper`` writes (fixed seeds).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from robustcheck.errors import InvalidParameter
from robustcheck.simulate.paper import FIGURES, OUTPUT_FILES, load_instance, measurements_table, run_figure, write_paper
from robustcheck.theorems import strong_window

ROOT = Path(__file__).resolve().parent.parent
BY_NAME = {fig.name: fig for fig in FIGURES}
TOL = 1e-3


@pytest.fixture(scope="module")
def runs():
    return {fig.name: run_figure(fig) for fig in FIGURES}


@pytest.mark.parametrize("name", [f.name for f in FIGURES])
def test_adversaries_are_f_local_and_instances_are_the_papers_circulants(name, runs):
    """Section 2: the threat model is F-local; Section 6 uses k-circulant digraphs (load_instance checks it)."""
    fig = BY_NAME[name]
    D = load_instance(fig)
    assert D.n == fig.n and all(len(D.in_neighbors[i]) == fig.k for i in range(D.n))
    assert runs[name].model["f_local"]


@pytest.mark.parametrize("name", ["fig2", "fig3", "fig4"])
def test_leader_window_gives_strong_7_robustness(name):
    """Theorem 3: P_L = {22..28} has 2F+1 = 7 leaders and |P_L| <= k, so the graph is strongly 7-robust
    w.r.t. L (Section 6, second to fourth simulations)."""
    fig = BY_NAME[name]
    D = load_instance(fig)
    assert strong_window(fig.n, fig.k, frozenset(D.index[v] for v in fig.leaders), fig.F) is not None


def test_fig1_consensus_inside_the_hull_of_initial_values(runs):
    """Fig. 1 (Section 6): with no leaders and malicious {1, 6, 15}, the normal agents reach consensus on a
    value inside the convex hull of their initial states."""
    sim = runs["fig1"]
    normal = sim.values[:, sim.normal_indices]
    assert sim.measurements.final_spread <= TOL and sim.measurements.converged_step is not None
    assert sim.measurements.in_hull
    assert normal[0].min() <= normal[-1].min() and normal[-1].max() <= normal[0].max()
    adversarial = sim.values[:, sorted(sim.adversary_indices)]
    assert adversarial.max() > normal[0].max()  # the malicious agents did leave the hull


def test_fig2_tracking_outside_the_initial_interval(runs):
    """Fig. 2 (Section 6, Theorem 1): x_r = 40 lies outside [-25, 25], yet every normal agent tracks it
    while leaders {22, 26, 28} misbehave."""
    sim = runs["fig2"]
    assert not -25 <= sim.reference[-1] <= 25
    assert np.abs(sim.values[0, sim.normal_indices]).max() <= 25
    assert sim.measurements.max_error <= TOL and sim.measurements.converged_step is not None
    assert sim.measurements.in_hull


@pytest.mark.parametrize("name", ["fig3", "fig4"])
def test_fig3_fig4_tracking_on_every_constant_interval(name, runs):
    """Figs. 3 and 4 (Section 6, Lemma 3, Theorem 1): on every interval where x_r is constant (30, -20, 0)
    the normal agents approach x_r and stay inside [m̄[t1], M̄[t1]]."""
    sim = runs[name]
    intervals = sim.measurements.intervals
    assert [i["value"] for i in intervals] == [30.0, -20.0, 0.0]
    for interval in intervals:
        assert interval["final_error"] <= TOL, interval
        assert interval["converged_step"] is not None and interval["in_hull"]


def test_fig4_ramps_are_unbounded(runs):
    """Fig. 4 (Section 6): the misbehaving agents follow unbounded ramps, yet the normal agents track x_r."""
    sim = runs["fig4"]
    adversarial = np.abs(sim.values[:, sorted(sim.adversary_indices)])
    assert adversarial[-1].min() >= sim.steps * 0.99 and (np.diff(adversarial, axis=0) > 0).all()
    assert sim.measurements.max_error <= TOL


def test_committed_tables_are_what_the_command_writes(runs):
    """reports/paper/ is generated: its measurements table equals a fresh run's."""
    committed = ROOT / "reports" / "paper" / "measurements.md"
    fresh = measurements_table([(fig, runs[fig.name]) for fig in FIGURES])
    assert committed.read_text(encoding="utf-8") == fresh


def test_write_paper_is_deterministic_and_never_clobbers(tmp_path):
    """Two runs give identical bytes; the command's own unedited files are regenerated; an edited or foreign
    file is refused without --force; unrelated files are left alone."""
    out = tmp_path / "paper"
    write_paper(out)
    first = {name: (out / name).read_bytes() for name in OUTPUT_FILES}
    (out / "notes.txt").write_text("mine")
    write_paper(out)  # own unedited outputs: regenerated
    assert {name: (out / name).read_bytes() for name in OUTPUT_FILES} == first
    (out / "measurements.md").write_text("edited by hand")
    with pytest.raises(InvalidParameter, match="measurements.md"):
        write_paper(out)
    assert (out / "measurements.md").read_text() == "edited by hand"
    write_paper(out, force=True)
    assert (out / "measurements.md").read_bytes() == first["measurements.md"]
    assert (out / "notes.txt").read_text() == "mine"
    json.loads((out / "measurements.json").read_text())
    other = tmp_path / "other"
    other.mkdir()
    (other / "fig1.png").write_bytes(b"not ours")
    with pytest.raises(InvalidParameter, match="fig1.png"):
        write_paper(other)


def test_cli_paper(cli, tmp_path):
    res = cli("paper", "--out", tmp_path / "p", "--json")
    assert res.code == 0
    assert len(res.json()["files"]) == len(OUTPUT_FILES) + 1
