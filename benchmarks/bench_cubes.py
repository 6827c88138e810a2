"""How the final proof's time falls with the number of cube workers; writes reports/cubes.md.

``python benchmarks/bench_cubes.py [--instance SPEC ...] [--workers 1 2 4] [--limit 300]``

For each instance (a bench file name or a held-out spec of bench_robustness,
e.g. ``gnp:36:0.5:3``) r(D) is first found with ``auto`` (not timed). Then
the proof that D is r(D)-robust, the unsatisfiable question at level
r(D) - 1 that ends every r(D) search, is timed with ``verify(engine="pb")``
on one process without a split, and with ``workers=N`` (cubes on N local
processes, robustcheck/engines/cubes.py) for each N asked. Each verdict is
re-checked as always; every run must say ``holds``.

On a 2-core machine 4 workers oversubscribe the cores: the table shows what
the split costs there, not what 4 cores would give.
"""

from __future__ import annotations

import argparse
import datetime
import os
import resource
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from bench_robustness import load_instance

from robustcheck.api import optimize, verify

REPORT = ROOT / "reports" / "cubes.md"


def _cpu() -> float:
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--instance", nargs="*", default=["gnp:36:0.5:3", "gnp_n40_p50"])
    parser.add_argument("--workers", nargs="*", type=int, default=[1, 2, 4])
    parser.add_argument("--limit", type=float, default=300.0)
    parser.add_argument("--output", default=str(REPORT))
    args = parser.parse_args()
    started = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M")
    rows = []
    for name in args.instance:
        D = load_instance(name)
        bound = optimize(D, "r", engine="auto")
        if bound.lower != bound.upper:
            print(f"{name}: r(D) not found exactly ({bound.lower}..{bound.upper}); skipped", file=sys.stderr)
            continue
        r = bound.lower
        cells = []
        for workers in [None, *args.workers]:
            load, cpu, start = os.getloadavg()[0], _cpu(), time.perf_counter()
            result = verify(D, "r-robust", r=r, engine="pb", time_limit=args.limit, workers=workers)
            wall = time.perf_counter() - start
            cells.append((workers, result.verdict.value, wall, _cpu() - cpu, load, result.stats.get("cubes")))
            print(f"{name} r={r} workers={workers}: {result.verdict.value} {wall:.1f} s", file=sys.stderr)
        rows.append((name, D.n, D.arc_count, r, cells))
    lines = ["# Cube-and-conquer: the final proof of r(D) on 1, 2 and 4 workers", "",
             f"- Command: `python benchmarks/bench_cubes.py {' '.join(sys.argv[1:])}`".rstrip() + f" ({started} UTC)",
             f"- Machine: {os.cpu_count()} cores, shared with other work; 1-minute load average before each run "
             "is given. Wall and CPU seconds of `verify(D, 'r-robust', r=r(D), engine='pb', workers=N)`, "
             "which proves that no pair has both sets below r(D) outside in-neighbours (unsatisfiable).",
             "- `none`: one process, no split. `N`: the question is split into cubes "
             "(robustcheck/engines/cubes.py; heavy cubes split again) on N worker processes.",
             "- With 2 cores, 4 workers share 2 cores: the proof is CPU-bound, so beyond 2 workers the wall time "
             "cannot fall here.", "",
             "| instance | n | m | r(D) | workers | verdict | wall s | CPU s | load |", "|---|---|---|---|---|---|---|---|---|"]
    for name, n, m, r, cells in rows:
        for workers, verdict, wall, cpu, load, _ in cells:
            lines.append(f"| {name} | {n} | {m} | {r} | {workers or 'none'} | {verdict} | {wall:.1f} | {cpu:.1f} | "
                         f"{load:.2f} |")
    Path(args.output).write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
