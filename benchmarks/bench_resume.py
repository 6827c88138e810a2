"""A split proof cut at its limit and asked again, with its workers paused or with its open cubes only.

`measure` cuts r's first proof at the top level when its share runs out, climbs from below, and asks
the same level again at the end (robustcheck/api/ladders.py, *Schedule*). Inside
`robustcheck.engines.cubes.resuming()` the second ask goes on from what the first left:

* ``warm`` (the default): the local workers are paused (SIGSTOP) at the cut, with the cubes they were
  solving, and continued (SIGCONT) when the question comes back;
* ``cold`` (``cubes.MAX_PAUSED = 0``): only the open cubes are kept; the workers are killed at the cut,
  so the cubes that were running start again from nothing, on new workers with new models.

For each instance and mode this script proves that D is r-robust through ``cubes.solve_cubes`` on two
local workers: once with a deadline of ``--cut`` seconds, then again with ``--limit`` seconds, and
records both parts. Every worker notes when it starts and ends each cube, so the rows also give the
cubes running at the cut and how long they had run (the work a cold resumption repeats). Instances are
``FILE:R`` or ``gnp:N:P:SEED:R`` (``families.random_digraph(N, P, SEED, first=0)``), R being r(D), so
the proof holds.

    python benchmarks/bench_resume.py gnp:50:0.5:73665:14 --cut 40 --modes warm cold

Rows are appended to ``--out`` (default benchmarks/resume/rows.jsonl); the log of each run is kept in a
temporary folder that is removed when it ends.
"""

from __future__ import annotations

import argparse
import functools
import json
import os
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from robustcheck import families
from robustcheck.engines import cubes
from robustcheck.engines.base import Deadline, Parallel
from robustcheck.graph import Digraph
from robustcheck.io import load_graph


def graph(spec: str) -> tuple[str, Digraph, int]:
    """(name, D, r) of ``FILE:R`` or ``gnp:N:P:SEED:R``."""
    head, _, r = spec.rpartition(":")
    if head.startswith("gnp:"):
        _, n, p, seed = head.split(":")
        return head, families.random_digraph(int(n), float(p), int(seed), first=0), int(r)
    return Path(head).stem, load_graph(head).digraph, int(r)


def logged_cube(log: str, *args: object) -> dict:
    """``cubes.run_cube``, noting in ``log`` (one file per worker process) when each cube starts and ends."""
    cube = args[3]
    with open(os.path.join(log, str(os.getpid())), "a") as out:
        out.write(json.dumps({"start": time.monotonic(), "cube": cube}) + "\n")
    result = cubes.run_cube(*args)  # type: ignore[arg-type]
    with open(os.path.join(log, str(os.getpid())), "a") as out:
        out.write(json.dumps({"end": time.monotonic(), "cube": cube, "status": result["status"]}) + "\n")
    return result


def running_at(log: str, moment: float) -> list[float]:
    """Seconds each cube that had started and not ended by ``moment`` had run by then (largest first)."""
    out = []
    for name in os.listdir(log):
        started: dict[str, float] = {}
        for line in Path(log, name).read_text().splitlines():
            row = json.loads(line)
            key = json.dumps(row["cube"])
            if row.get("start", moment + 1) <= moment:
                started[key] = row["start"]
            elif row.get("end", moment + 1) <= moment:
                started.pop(key, None)
        out += [moment - t for t in started.values() if t <= moment]
    return sorted((round(s, 1) for s in out), reverse=True)


def run(spec: str, mode: str, cut: float, limit: float | None) -> dict:
    name, D, r = graph(spec)
    question = cubes.Question("r", r - 1)  # a pair in which neither set is r-reachable? (none: r-robust)
    saved = cubes.MAX_PAUSED
    cubes.MAX_PAUSED = saved if mode == "warm" else 0
    load = os.getloadavg()[0]
    try:
        with tempfile.TemporaryDirectory(prefix="robustcheck-bench-resume-") as log, cubes.resuming():
            task = functools.partial(logged_cube, log)
            began = time.monotonic()
            first = cubes.solve_cubes(D, question, Deadline(cut), parallel=Parallel(workers=2), task=task)
            at_cut = time.monotonic()
            lost = running_at(log, at_cut)
            second = cubes.solve_cubes(D, question, Deadline(limit), parallel=Parallel(workers=2), task=task)
            ended = time.monotonic()
    finally:
        cubes.MAX_PAUSED = saved
    return {"instance": name, "r": r, "mode": mode, "cut_s": cut, "limit_s": limit,
            "first": {"status": first.status, "seconds": round(at_cut - began, 2), "cubes": first.stats["cubes"]},
            "second": {"status": second.status, "seconds": round(ended - at_cut, 2), "cubes": second.stats["cubes"]},
            "total_s": round(ended - began, 2), "running_at_cut_s": lost,
            "load": [round(load, 2), round(os.getloadavg()[0], 2)]}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("instances", nargs="+", help="FILE:R or gnp:N:P:SEED:R, R = r(D)")
    parser.add_argument("--cut", type=float, required=True, help="seconds before the first part is cut")
    parser.add_argument("--limit", type=float, default=None, help="seconds for the second part (default none)")
    parser.add_argument("--modes", nargs="+", default=["warm", "cold"], choices=["warm", "cold"])
    parser.add_argument("--out", default=str(Path(__file__).resolve().parent / "resume" / "rows.jsonl"))
    args = parser.parse_args()
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    for spec in args.instances:
        for mode in args.modes:
            row = run(spec, mode, args.cut, args.limit)
            with open(args.out, "a") as out:
                out.write(json.dumps(row) + "\n")
            print(f"{row['instance']} r={row['r']} {mode}: {row['first']['status']} at {row['first']['seconds']} s, "
                  f"then {row['second']['status']} in {row['second']['seconds']} s; total {row['total_s']} s; "
                  f"running at the cut: {row['running_at_cut_s']}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
