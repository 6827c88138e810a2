"""Redundant and dominance constraints on pb's pair model, measured on the final proof of r(D).

``nice -n 5 python benchmarks/bench_pair_leads.py [--limit 400] [--out benchmarks/class/pair_leads.jsonl]
INSTANCE:T [INSTANCE:T ...] [--modes plain least cross maximality minimal]``

INSTANCE is a GraphML file or ``gnp:N:P:SEED`` (``families.random_digraph(N, P, SEED, first=0)``,
the graphs of ``bench_class.py``); T is the level: "a pair in which neither set is
(T+1)-reachable?", so T = r(D) - 1 asks for the proof that D is r(D)-robust. Each mode builds
one :class:`robustcheck.engines.pb_model.PairModel` with the defaults and adds its constraints,
then solves it monolithically in this process (no cubes, no race), so the conflict counts are
Exact's own and do not depend on the machine's load; the seconds do.

Modes (each keeps at least one counterexample whenever one exists, so every mode must give
the same answer; a disagreement stops the run):

* ``plain``: the engine's model as it is.
* ``least``: |S1| >= L and |S2| >= L, where L is the least size of a nonempty set in which every
  member has at most T in-neighbours outside it, found first by a descent on a one-set Exact
  model (its seconds are reported apart, ``least_seconds``). Both sets of a pair are such sets.
* ``cross``: a member i of one set has at most T in-neighbours in the other set
  (Σ_{j ∈ V_i} y_j + (d_i - T)·x_i <= d_i, and with x and y swapped); implied by disjointness.
* ``maximality``: ``Options(maximality=True)`` (robustcheck/engines/pb.py).
* ``minimal``: the swap break is dropped; instead S1 is minimal and S2 maximal. Shrinking S1 to a
  minimal nonempty subset that is still not (T+1)-reachable, then growing S2 to the largest such
  set outside S1 (the peel), keeps a counterexample. Minimal implies that removing any one
  member v breaks S1: some out-neighbour i of v in S1 has exactly T outside in-neighbours
  (a "tight" indicator per node), and a node outside both sets would make S2 reachable if
  added. Only for graphs whose every in-degree exceeds T (no member can be alone).

Rows (one JSON object per mode and instance) are appended to ``--out``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from robustcheck import families
from robustcheck.engines.base import Deadline
from robustcheck.engines.pb_model import DEFAULTS, PairModel
from robustcheck.engines.solvers import pb_solver, solve_pb
from robustcheck.graph import Digraph
from robustcheck.io import load_graph

__all__ = ["MODES", "graph", "least_size", "build", "main"]

MODES = ("plain", "least", "cross", "maximality", "minimal")


def graph(spec: str) -> Digraph:
    if spec.startswith("gnp:"):
        _, n, p, seed = spec.split(":")
        return families.random_digraph(int(n), float(p), int(seed), first=0)
    return load_graph(spec).digraph


def least_size(D: Digraph, t: int, deadline: Deadline) -> int | None:
    """The least |S| over nonempty S whose members have at most t in-neighbours outside S (None: limit)."""
    solver = pb_solver(DEFAULTS.solver_options)
    X = [f"x{i}" for i in range(D.n)]
    for name in X:
        solver.addVariable(name)
    solver.addConstraint([(1, v) for v in X], True, 1, False, 0)
    for i, ins in enumerate(D.in_neighbors):
        if len(ins) > t:
            solver.addConstraint([(1, X[j]) for j in ins] + [(-(len(ins) - t), X[i])], True, 0, False, 0)
    best = D.n + 1
    while True:
        answer = solve_pb(solver, deadline)
        if answer is None:
            return None
        if not answer:
            return best
        best = sum(solver.getLastSolutionFor(X))
        solver.addConstraint([(1, v) for v in X], False, 0, True, best - 1)


def build(D: Digraph, t: int, mode: str, least: int | None = None) -> PairModel:
    opts = replace(DEFAULTS, maximality=mode == "maximality", sym=None if mode == "minimal" else DEFAULTS.sym)
    m = PairModel(D, t, opts)
    G = m.D
    degrees = [len(ins) for ins in G.in_neighbors]
    if mode == "least" and least is not None:
        m.at_least([(1, v) for v in m.X], least)
        m.at_least([(1, v) for v in m.Y], least)
    elif mode == "cross":
        for i, ins in enumerate(G.in_neighbors):
            if degrees[i] > t:
                for A, B in ((m.X, m.Y), (m.Y, m.X)):
                    m.at_most([(1, B[j]) for j in ins] + [(degrees[i] - t, A[i])], degrees[i])
    elif mode == "minimal":
        if min(degrees) <= t:
            raise ValueError("the minimal mode needs every in-degree above T")
        tight = [f"tau{i}" for i in range(G.n)]
        out: list[list[int]] = [[] for _ in range(G.n)]
        for i, ins in enumerate(G.in_neighbors):
            m.solver.addVariable(tight[i])
            for j in ins:
                out[j].append(i)
            m.at_most([(1, tight[i]), (-1, m.X[i])], 0)  # tight members are members
            m.at_most([(1, m.X[j]) for j in ins] + [(t, tight[i])], degrees[i])  # ... with T outside
        for v in range(G.n):  # every member of S1 has a tight out-neighbour in S1
            m.at_least([(1, tight[i]) for i in out[v]] + [(-1, m.X[v])], 0)
        for k, ins in enumerate(G.in_neighbors):  # S2 cannot take in a node outside both sets
            m.at_most([(1, m.Y[j]) for j in ins] + [(-(t + 1), m.X[k]), (-(t + 1), m.Y[k])], degrees[k] - t - 1)
    elif mode not in ("plain", "least", "maximality"):
        raise ValueError(f"unknown mode {mode!r}")
    return m


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("questions", nargs="+", metavar="INSTANCE:T")
    ap.add_argument("--modes", nargs="+", choices=MODES, default=list(MODES))
    ap.add_argument("--limit", type=float, default=400.0)
    ap.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "class" / "pair_leads.jsonl")
    args = ap.parse_args()
    for question in args.questions:
        spec, _, level = question.rpartition(":")
        D, t = graph(spec), int(level)
        least, least_s = None, None
        if "least" in args.modes:
            began = time.perf_counter()
            least = least_size(D, t, Deadline(args.limit))
            least_s = round(time.perf_counter() - began, 2)
        answers = set()
        for mode in args.modes:
            model = build(D, t, mode, least)
            load = os.getloadavg()[0]
            began = time.perf_counter()
            status, _ = model.solve(Deadline(args.limit))
            row = {"instance": spec, "t": t, "mode": mode, "status": status,
                   "seconds": round(time.perf_counter() - began, 2), "conflicts": model.conflicts(),
                   "least": least if mode == "least" else None, "least_seconds": least_s if mode == "least" else None,
                   "load": [round(load, 2), round(os.getloadavg()[0], 2)]}
            print(json.dumps(row), flush=True)
            with args.out.open("a") as fh:
                fh.write(json.dumps(row) + "\n")
            if status != "limit":
                answers.add(status)
            if len(answers) > 1:
                print(f"modes disagree on {spec} at level {t}: {answers}", file=sys.stderr)
                return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
