"""How the final proof's time falls with the number of cube workers; writes reports/cubes.md.

``python benchmarks/bench_cubes.py [--instance SPEC ...] [--workers 1 2 4] [--limit 300] [--dask]``

For each instance (a bench file name or a held-out spec of bench_robustness,
e.g. ``gnp:36:0.5:3``) r(D) is first found with ``auto`` (not timed). Then
the proof that D is r(D)-robust, the unsatisfiable question at level
r(D) - 1 that ends every r(D) search, is timed with ``verify(engine="pb")``
on one process without a split, and with ``workers=N`` (cubes on N local
processes, robustcheck/engines/cubes.py) for each N asked. Each verdict is
re-checked as always; every run must say ``holds``.

With ``--dask`` the N workers are a dask.distributed LocalCluster started for
the run (N worker processes of one thread each, on the loopback interface),
and the proof goes to it by its address, as ``--dask ADDRESS`` does; the
cluster is started before the clock starts and closed after it stops.
``--max-load L`` (default 2.5) times a run only when the 1-minute load
average is below L, waiting up to ``--wait`` seconds for it; a run that
never got a quiet machine is timed anyway and marked ``busy``.

``--slices tail every`` times each rule for which cubes get a time slice
(robustcheck/engines/cubes.py, ``SLICES``: the cubes at the end of the queue
only, or every cube) on every worker count; the slices are given in this
process, so setting the rule here sets it for the run. ``--r R`` takes r(D)
as known instead of searching it first (each run must still say ``holds``),
``--no-unsplit`` leaves out the one-process run. Besides wall and CPU time
each row gives the cube statistics: cubes solved, splits, the longest cube,
and the busy seconds summed over the workers (cubes that ran out of their
slice included). Raw rows go to ``--raw`` (JSON lines, appended).

On a 2-core machine 4 workers oversubscribe the cores: the table shows what
the split costs there, not what 4 cores would give.
"""

from __future__ import annotations

import argparse
import contextlib
import datetime
import json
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
from robustcheck.engines import cubes

REPORT = ROOT / "reports" / "cubes.md"


def _cpu() -> float:
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def _quiet(max_load: float, wait: float) -> bool:
    """Wait (up to ``wait`` seconds) for the 1-minute load average to fall below ``max_load``."""
    stop = time.monotonic() + wait
    while os.getloadavg()[0] >= max_load:
        if time.monotonic() >= stop:
            return False
        time.sleep(5)
    return True


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--instance", nargs="*", default=["gnp:36:0.5:3", "gnp_n40_p50"])
    parser.add_argument("--workers", nargs="*", type=int, default=[1, 2, 4])
    parser.add_argument("--limit", type=float, default=300.0)
    parser.add_argument("--output", default=str(REPORT))
    parser.add_argument("--dask", action="store_true", help="the workers are a Dask LocalCluster")
    parser.add_argument("--max-load", type=float, default=2.5)
    parser.add_argument("--wait", type=float, default=120.0, help="seconds to wait for the load to fall")
    parser.add_argument("--slices", nargs="*", default=[cubes.SLICES], choices=cubes.SLICE_CHOICES,
                        help="which cubes get a time slice (default: the engine's rule)")
    parser.add_argument("--raw", help="append one JSON line per run to this file")
    parser.add_argument("--no-unsplit", action="store_true", help="skip the one-process run without a split")
    parser.add_argument("--r", type=int, help="r(D) of every instance, known from an earlier run (not searched; "
                                              "each run must still say holds)")
    args = parser.parse_args()
    started = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M")
    rows = []
    for name in args.instance:
        D = load_instance(name)
        if args.r is None:
            bound = optimize(D, "r", engine="auto")
            if bound.lower != bound.upper:
                print(f"{name}: r(D) not found exactly ({bound.lower}..{bound.upper}); skipped", file=sys.stderr)
                continue
            r = bound.lower
        else:
            r = args.r
        cells = []
        runs = ([] if args.no_unsplit else [(None, cubes.SLICES)]) + [(w, sl) for w in args.workers for sl in args.slices]
        for workers, slicing in runs:
            with contextlib.ExitStack() as stack:
                stack.callback(setattr, cubes, "SLICES", cubes.SLICES)
                cubes.SLICES = slicing
                where: dict[str, object] = {"workers": workers}
                if args.dask and workers is not None:
                    from distributed import LocalCluster

                    cluster = stack.enter_context(LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                                               dashboard_address=":0", host="127.0.0.1"))
                    where = {"dask": cluster.scheduler_address}
                quiet = _quiet(args.max_load, args.wait)
                load, cpu, start = os.getloadavg()[0], _cpu(), time.perf_counter()
                result = verify(D, "r-robust", r=r, engine="pb", time_limit=args.limit, **where)  # type: ignore[arg-type]
                wall = time.perf_counter() - start
                load_after = os.getloadavg()[0]
            cpu = _cpu() - cpu
            cells.append((workers, slicing, result.verdict.value, wall, cpu, load, result.stats.get("cubes"),
                          load_after, quiet))
            if args.raw:
                with open(args.raw, "a") as raw:
                    raw.write(json.dumps({"instance": name, "n": D.n, "m": D.arc_count, "r": r, "workers": workers,
                                          "slices": slicing if workers else None, "verdict": result.verdict.value,
                                          "wall_s": round(wall, 3), "cpu_s": round(cpu, 3), "load": load,
                                          "load_after": load_after, "quiet": quiet,
                                          "cubes": result.stats.get("cubes"), "started": started}) + "\n")
            print(f"{name} r={r} workers={workers} slices={slicing}: {result.verdict.value} {wall:.1f} s", file=sys.stderr)
        rows.append((name, D.n, D.arc_count, r, cells))
    lines = ["# Cube-and-conquer: the final proof of r(D) on 1, 2 and 4 workers", "",
             f"- Command: `python benchmarks/bench_cubes.py {' '.join(sys.argv[1:])}`".rstrip() + f" ({started} UTC)",
             f"- Machine: {os.cpu_count()} cores, shared with other work; 1-minute load average before each run "
             "is given. Wall and CPU seconds of `verify(D, 'r-robust', r=r(D), engine='pb', workers=N)`, "
             "which proves that no pair has both sets below r(D) outside in-neighbours (unsatisfiable).",
             "- `none`: one process, no split. `N`: the question is split into cubes "
             "(robustcheck/engines/cubes.py; heavy cubes split again) on N worker processes"
             + (", the workers of a Dask LocalCluster (one thread each) started for the run." if args.dask else "."),
             f"- load: the 1-minute load average before / after each run; `busy`: it stayed at or above "
             f"{args.max_load} for {args.wait:.0f} s before the run, so the run was timed on a busy machine.",
             "- With 2 cores, 4 workers share 2 cores: the proof is CPU-bound, so beyond 2 workers the wall time "
             "cannot fall here.",
             "- slices: which cubes get a time slice (`tail`: those at the end of the queue, `every`: all; "
             "robustcheck/engines/cubes.py); speed-up vs 1: the 1-worker wall time of the same rule over this "
             "row's; cubes: solved / split, the longest cube, and "
             "the seconds the workers were busy (cubes cut off at their slice included).", "",
             "| instance | n | m | r(D) | workers | slices | verdict | wall s | speed-up vs 1 | CPU s "
             "| cubes / splits | longest s | busy s | load | |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, n, m, r, cells in rows:
        for workers, slicing, verdict, wall, cpu, load, cube_stats, load_after, quiet in cells:
            one = next((w for k, rule, _, w, *_ in cells if k == 1 and rule == slicing), None)
            speed = f"{one / wall:.2f}" if one and workers else "—"
            info = cube_stats if isinstance(cube_stats, dict) else {}
            count = f"{info.get('done', '—')} / {info.get('splits', '—')}" if info else "—"
            lines.append(f"| {name} | {n} | {m} | {r} | {workers or 'none'} | {slicing if workers else '—'} | {verdict} "
                         f"| {wall:.1f} | {speed} | {cpu:.1f} | {count} | {info.get('largest_s', '—')} "
                         f"| {info.get('busy_s', '—')} | {load:.2f} / {load_after:.2f} | {'' if quiet else 'busy'} |")
    Path(args.output).write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
