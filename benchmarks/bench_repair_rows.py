"""Single G(n, 0.3) repair rows to r(D)+1, old oracle against new, interleaved (reports/repair.md).

Each row is ``repair(random_digraph(n, 0.3, seed), 'r-robust', r=r(D)+1,
time_limit=60, undirected=False)``, as in benchmarks/bench_repair.py. With
``--oracle both`` every row runs with the fresh SAT oracle (one
:func:`robustcheck.api.check` per repaired graph) and then with the warm one
(robustcheck.repair.oracle), one after the other, so both see about the same
load; the 1-minute load average is printed beside each run. Run from the
repository root::

    nice -n 5 python benchmarks/bench_repair_rows.py 20:9 30:5 --oracle both
    nice -n 5 python benchmarks/bench_repair_rows.py 20:21-30 30:11-15 25:6-10 --oracle both
    nice -n 5 python benchmarks/bench_repair_rows.py 20:9 30:5 --replay

``--replay``: run each row once with the warm oracle, keeping the arc sets
it was asked about, then ask those same questions of a fresh and a warm
oracle in turn (twice each), and print their CPU and wall seconds: the
oracles compared on identical questions, which a whole run cannot give (the
two oracles return different pairs, so the searches part ways).
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from robustcheck.api import optimize
from robustcheck.engines.base import Deadline
from robustcheck.families import random_digraph
from robustcheck.properties import make_property
from robustcheck.repair import repair
from robustcheck.repair.oracle import WarmPairOracle
from robustcheck.repair.problem import Problem

pairs_module = importlib.import_module("robustcheck.repair.pairs")


def rows(text: str) -> list[tuple[int, int]]:
    """``20:9,11-12`` -> [(20, 9), (20, 11), (20, 12)]."""
    n, _, seeds = text.partition(":")
    out = []
    for part in seeds.split(","):
        low, _, high = part.partition("-")
        out += [(int(n), s) for s in range(int(low), int(high or low) + 1)]
    return out


def run(n: int, seed: int, oracle: str, limit: float) -> str:
    pairs_module.WARM_ORACLE = oracle == "warm"
    D = random_digraph(n, 0.3, seed)
    r = optimize(D, "r").value + 1
    load = os.getloadavg()[0]
    started = time.perf_counter()
    fix = repair(D, "r-robust", r=r, time_limit=limit, undirected=False)
    seconds = time.perf_counter() - started
    st = fix.stats
    return (f"| G({n},0.3) seed {seed} to {r} | {oracle} | {load:.1f} | {fix.status} | {fix.lower:g}..{fix.upper:g} "
            f"| {seconds:.1f} | {st.get('master seconds', 0):.1f} | {st.get('oracle calls', 0)} / "
            f"{st.get('oracle seconds', 0):.1f} | {st.get('iterations', 0)} / {st.get('cuts', 0)} |")


def replay(n: int, seed: int, limit: float) -> list[str]:
    """The questions of one warm run, asked again of a fresh and a warm oracle, twice each."""
    pairs_module.WARM_ORACLE = True
    D = random_digraph(n, 0.3, seed)
    r = optimize(D, "r").value + 1
    questions: list[list[tuple[int, int]]] = []
    ask = WarmPairOracle.__call__

    def recording(self, arcs, deadline):
        arcs = sorted(arcs)
        questions.append(arcs)
        return ask(self, arcs, deadline)

    WarmPairOracle.__call__ = recording
    try:
        repair(D, "r-robust", r=r, time_limit=limit, undirected=False)
    finally:
        WarmPairOracle.__call__ = ask
    prop = make_property(D, "r-robust", r=r)
    problem = Problem(D)
    out = []
    for kind in ("fresh", "warm", "fresh", "warm"):
        load = os.getloadavg()[0]
        cpu, wall = time.process_time(), time.perf_counter()
        oracle = pairs_module.PairOracle(problem, prop, "sat") if kind == "fresh" else WarmPairOracle(problem, prop)
        holds = sum(oracle(q, Deadline(None)) is None for q in questions)
        if kind == "warm":
            oracle.close()
        out.append(f"| G({n},0.3) seed {seed} to {r} | {kind} | {load:.1f} | {len(questions)} ({holds} hold) | "
                   f"{time.process_time() - cpu:.2f} | {time.perf_counter() - wall:.2f} |")
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("rows", nargs="+", help="n:seeds, as 20:9 or 30:11-15")
    parser.add_argument("--oracle", choices=("fresh", "warm", "both"), default="both")
    parser.add_argument("--limit", type=float, default=60.0)
    parser.add_argument("--replay", action="store_true", help="compare the oracles on one run's questions")
    args = parser.parse_args()
    if args.replay:
        print("| row | oracle | load | questions | cpu s | wall s |\n|---|---|---|---|---|---|", flush=True)
        for text in args.rows:
            for n, seed in rows(text):
                print("\n".join(replay(n, seed, args.limit)), flush=True)
        return
    kinds = ("fresh", "warm") if args.oracle == "both" else (args.oracle,)
    print("| row | oracle | load | status | lower..upper | s | master s | oracle calls / s | iterations / cuts |")
    print("|---|---|---|---|---|---|---|---|---|", flush=True)
    for text in args.rows:
        for n, seed in rows(text):
            for kind in kinds:
                print(run(n, seed, kind, args.limit), flush=True)


if __name__ == "__main__":
    main()
