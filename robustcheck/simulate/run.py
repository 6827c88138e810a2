"""W-MSR on any graph, by label: the simulator's front door for notebooks and scripts."""

from __future__ import annotations

from collections.abc import Hashable, Iterable
from typing import Any

import numpy as np

from ..graph import as_digraph
from .adversaries import Behavior, parse_behavior
from .wmsr import Reference, Simulation, simulate

__all__ = ["simulate_wmsr"]


def simulate_wmsr(
    G: Any,
    F: int,
    *,
    leaders: Iterable[Hashable] = (),
    adversaries: Iterable[Hashable] = (),
    behavior: str | Behavior = "constant:100",
    reference: float | str | Reference | None = None,
    initial: tuple[float, float] | np.ndarray = (-25.0, 25.0),
    steps: int = 200,
    seed: int = 0,
    alpha: float | None = None,
    tol: float = 1e-3,
) -> Simulation:
    """Run W-MSR with parameter F on ``G`` (a Digraph or a networkx graph), with agents named by label.

    ``behavior`` is a rule as on the command line (``constant:V``,
    ``sinusoid:A,P,PHI``, ``ramp:SLOPE,START``, ``random:LOW,HIGH``,
    ``byzantine:A,P``, or a script file) or a :class:`Behavior`;
    ``reference`` is a number, a piecewise-constant ``"0:30,100:-20"`` or a
    :class:`Reference` (default 40 when some leader follows it). The other
    parameters are those of :func:`robustcheck.simulate.wmsr.simulate`, which
    this calls. The :class:`~robustcheck.simulate.wmsr.Simulation` it returns
    is read by label: ``sim.leaders``, ``sim.adversaries``, ``sim.normal``,
    ``sim.trajectories[label]``, ``sim.final_values[label]``,
    ``sim.role(label)``.

    Examples
    --------
    >>> import networkx as nx
    >>> sim = simulate_wmsr(nx.complete_graph(7), 1, adversaries=[0], behavior="constant:100", steps=50)
    >>> round(sim.measurements.final_spread, 6)
    0.0
    >>> sorted(sim.adversaries), sim.final_values[0]
    ([0], 100.0)
    """
    D = as_digraph(G)
    if isinstance(reference, str):
        reference = Reference.parse(reference)
    elif isinstance(reference, (int, float)):
        reference = Reference.constant(float(reference))
    leader_set = D.resolve(leaders, "leaders")
    if reference is None and leader_set:
        reference = Reference.constant(40.0)
    return simulate(D, F, leaders=sorted(leader_set), adversaries=sorted(D.resolve(adversaries, "adversaries")),
                    behavior=parse_behavior(behavior) if isinstance(behavior, str) else behavior,
                    reference=reference, initial=initial, steps=steps, seed=seed, alpha=alpha, tol=tol)
