"""A class, not a seed: exact r(D) on freshly drawn directed G(n, p), against the published MILP.

``nice -n 5 python benchmarks/bench_class.py [--n 50] [--p 0.5] [--seeds 10] [--master SEED]
[--limit 300] [--milp-limit 300] [--out reports/class_gnp50.md]``, or ``--from RAW.jsonl`` (with the
same ``--limit``/``--milp-limit``) to render the table of an earlier run again.

The seeds are drawn at run time from a master seed (printed, and written into
the report; a fresh one from the clock unless ``--master`` is given), so no
seed was tuned on. Each graph is written to a GraphML file in a scratch
folder and measured as a user would: ``python -m robustcheck measure FILE
--only r --time-limit LIMIT --json`` in a fresh process, start-up included.
Beside it, the published MILP (Usevitch & Panagou; ``optimize(D, "r",
engine="ilp:highs")``) runs in its own process with ``--milp-limit``. A run
that ends with bounds only is shown as ``> limit`` with its bounds, never as
a time. The load average before and after each run is recorded: the machine
is shared, so the numbers are noisy.

Raw rows go to ``benchmarks/class/<name>.jsonl`` (one JSON object per run) and
the table to ``--out``.
"""

from __future__ import annotations

import argparse
import compileall
import datetime
import json
import os
import random
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from robustcheck import families
from robustcheck.io import write_graph

__all__ = ["MILP", "timed", "run_seed", "main"]

MILP = """
import json, sys, time
from robustcheck.api import optimize
from robustcheck.engines import Deadline
from robustcheck.io import load_graph
D = load_graph(sys.argv[1]).digraph
start = time.perf_counter()
b = optimize(D, "r", engine="ilp:highs", deadline=Deadline(float(sys.argv[2])))
print(json.dumps({"lower": b.lower, "upper": b.upper, "seconds": time.perf_counter() - start}))
"""


def timed(argv: list[str], limit: float) -> tuple[dict, float, list[float]]:
    """Run ``argv`` (its stdout is one JSON object): its JSON, wall seconds and the load before/after.

    Exit statuses 0, 1 and 3 are answers (holds or exact; fails; unknown at the limit)."""
    load = os.getloadavg()[0]
    start = time.perf_counter()
    done = subprocess.run(argv, capture_output=True, text=True, timeout=limit + 120, check=False)
    seconds = time.perf_counter() - start
    if done.returncode not in (0, 1, 3):
        raise RuntimeError(f"{' '.join(argv)} exited {done.returncode}: {done.stderr[-500:]}")
    return json.loads(done.stdout), seconds, [round(load, 2), round(os.getloadavg()[0], 2)]


def run_seed(path: Path, limit: float, milp_limit: float) -> dict:
    measured, wall, load = timed([sys.executable, "-m", "robustcheck", "measure", str(path), "--only", "r",
                                   "--time-limit", str(limit), "--json"], limit)
    r = measured["r"]
    row = {"project": {"lower": r["lower"], "upper": r["upper"], "seconds": wall, "load": load}}
    milp, wall, load = timed([sys.executable, "-c", MILP, str(path), str(milp_limit)], milp_limit)
    row["milp"] = {"lower": milp["lower"], "upper": milp["upper"], "seconds": wall, "load": load}
    return row


def _cell(run: dict, limit: float) -> str:
    if run["lower"] == run["upper"]:
        return f"{run['seconds']:.1f}"
    return f"> {limit:g} ({run['lower']}..{run['upper']})"


def render(rows: list[dict], args: argparse.Namespace, master: int, command: str) -> str:
    lines = [f"# Exact r(D) on a class: {args.seeds} fresh seeds of directed G({args.n}, {args.p})", "",
             f"Made by `{command}` on {datetime.date.today().isoformat()}; master seed **{master}** (the seeds "
             f"below were drawn from it at run time; none was tuned on). Machine: {os.cpu_count()} cores, "
             "shared; the load average before/after each run is listed. Times are wall-clock seconds of the "
             f"whole command, process start-up included. Limits: robustcheck {args.limit:g} s, the MILP "
             f"{args.milp_limit:g} s.", "",
             "| seed | r(D) | robustcheck `measure --only r` (s) | load | MILP on HiGHS (s) | load | MILP / robustcheck |",
             "|---:|---:|---:|---|---:|---|---:|"]
    exact_times, ratios = [], []
    for row in rows:
        p, m = row["project"], row["milp"]
        value = p["lower"] if p["lower"] == p["upper"] else (m["lower"] if m["lower"] == m["upper"] else
                                                             f"{p['lower']}..{p['upper']}")
        ratio = "—"
        if p["lower"] == p["upper"]:
            exact_times.append(p["seconds"])
            if m["lower"] == m["upper"]:
                ratios.append(m["seconds"] / p["seconds"])
                ratio = f"{ratios[-1]:.1f}×"
            elif args.milp_limit >= p["seconds"]:
                ratio = f"> {args.milp_limit / p['seconds']:.1f}×"  # the MILP was still open at its limit
            else:
                ratio = "— (MILP open at its limit)"
        lines.append(f"| {row['seed']} | {value} | {_cell(p, args.limit)} | {p['load'][0]}/{p['load'][1]} | "
                     f"{_cell(m, args.milp_limit)} | {m['load'][0]}/{m['load'][1]} | {ratio} |")
    lines.append("")
    within = sum(1 for row in rows if row["project"]["lower"] == row["project"]["upper"])
    if rows:
        # An unfinished seed counts at its time (at least the limit): the median over all seeds is then a lower bound.
        times = [row["project"]["seconds"] for row in rows]
        lines.append(f"robustcheck exact on {within} of {len(rows)} seeds"
                     + (f" (slowest exact {max(exact_times):.1f} s)" if exact_times else "")
                     + f"; median over all {len(rows)} seeds {'at least ' if within < len(rows) else ''}"
                     f"{statistics.median(times):.1f} s (targets: median ≤ 60 s, every seed ≤ 300 s).")
    if ratios:
        geo = statistics.geometric_mean(ratios)
        lines.append(f"Geometric mean MILP/robustcheck over the {len(ratios)} seeds both solved: {geo:.1f}×.")
    lines.append("")
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=50)
    ap.add_argument("--p", type=float, default=0.5)
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--master", type=int, help="the master seed (default: drawn from the clock)")
    ap.add_argument("--limit", type=float, default=300.0)
    ap.add_argument("--milp-limit", type=float, default=300.0)
    ap.add_argument("--skip", type=int, default=0,
                    help="draw --seeds seeds but run only those after the first SKIP (to extend an earlier run)")
    ap.add_argument("--out", type=Path)
    ap.add_argument("--from", dest="raw", type=Path, help="render the table of a raw file of an earlier run")
    args = ap.parse_args()
    if args.raw is not None:
        rows = [json.loads(line) for line in args.raw.read_text().splitlines() if line.strip()]
        text = render(rows, args, rows[0]["master"], "python benchmarks/bench_class.py " + " ".join(sys.argv[1:]))
        (args.out or ROOT / "reports" / f"class_{args.raw.stem}.md").write_text(text)
        print(text)
        return 0
    # Bytecode first, as pip's install does: where PYTHONDONTWRITEBYTECODE is set, each timed process would
    # otherwise compile robustcheck's modules again (about 0.35 s of its start-up).
    compileall.compile_dir(ROOT / "robustcheck", quiet=1)
    master = args.master if args.master is not None else int(time.time()) % 1_000_000
    print(f"master seed {master}", file=sys.stderr)
    seeds = random.Random(master).sample(range(10_000, 100_000), args.seeds)[args.skip:]
    name = f"gnp_n{args.n}_p{round(args.p * 100)}_master{master}"
    raw = ROOT / "benchmarks" / "class" / f"{name}.jsonl"
    raw.parent.mkdir(parents=True, exist_ok=True)
    rows = []
    with tempfile.TemporaryDirectory(prefix="bench-class-") as scratch:
        for seed in seeds:
            D = families.random_digraph(args.n, args.p, seed, first=0)
            path = Path(scratch) / f"gnp_{seed}.graphml"
            write_graph(D, path)
            row = {"seed": seed, "n": args.n, "p": args.p, "master": master, **run_seed(path, args.limit, args.milp_limit)}
            rows.append(row)
            with raw.open("a") as out:
                out.write(json.dumps(row) + "\n")
            print(json.dumps(row), file=sys.stderr)
    command = "python benchmarks/bench_class.py " + " ".join(sys.argv[1:])
    text = render(rows, args, master, command)
    out = args.out or ROOT / "reports" / f"class_{name}.md"
    out.write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
