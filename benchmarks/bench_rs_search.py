"""(r,s) questions with and without the local search racing SAT on the second core.

An (r,s) question still open after the portfolio's 0.25 s SAT probe goes on with SAT. With
``portfolio.RS_SEARCH`` on (the default) SAT is raced against ``heuristics.rs_witness``, a local
search that can only find a counterexample; off, SAT goes on alone in the process, as before round 7
(reports/rs_encoding.md). Each run is a fresh ``python`` process that sets the flag, then runs the
command line in-process, so the times are what a user sees, start-up included.

Modes: ``search`` (the flag on) and ``sat`` (off). Three kinds of job:

* ``SPEC:R:S`` asks ``verify --property rs-robust -r R -s S`` (a fails is a counterexample, a holds
  SAT's proof; with the flag on a holds also shows what the racing search costs SAT);
* ``--measure FILE`` runs ``measure FILE --only s`` (s*(r(D)), r(D) searched first);
* ``--draw COUNT --master M`` draws COUNT directed G(n, p) (n in 41..48, p in 0.45..0.55) from the
  master seed M (printed; from the clock when not given), measures r(D) once (``measure --only r``,
  flag on, as it has no effect there), then asks the (r(D), 2) and (r(D), 3) questions in each mode.

Each row names the commit of the checkout it ran (``code``): run the script from a worktree of an older
commit to time that code. SPEC is a graph file or ``gnp:N:P:SEED`` (``families.random_digraph(N, P, SEED, first=0)``, written to
a temporary file that is removed at the end). Rows are appended to ``--out`` (default
benchmarks/rs_search/rows.jsonl).

    python benchmarks/bench_rs_search.py instances/bench/gnp_n40_p50.graphml:11:2 --limit 120
    python benchmarks/bench_rs_search.py --measure instances/bench/kin_n40_k10.graphml --limit 60
    python benchmarks/bench_rs_search.py --draw 6 --limit 60
"""

from __future__ import annotations

import argparse
import json
import os
import random
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from robustcheck import families
from robustcheck.io import write_graph

RUN = ("import sys; from robustcheck.engines import portfolio; portfolio.RS_SEARCH = {flag}; "
       "from robustcheck.cli import main; sys.exit(main({argv!r}))")


def materialise(spec: str, folder: str) -> tuple[str, str]:
    """(name, path) of a graph file or a ``gnp:N:P:SEED`` spec written into ``folder``."""
    if spec.startswith("gnp:"):
        _, n, p, seed = spec.split(":")
        path = os.path.join(folder, spec.replace(":", "_") + ".graphml")
        if not os.path.exists(path):
            write_graph(families.random_digraph(int(n), float(p), int(seed), first=0), path)
        return spec, path
    return Path(spec).stem, spec


def cli(argv: list[str], search: bool, timeout: float) -> tuple[dict, float]:
    """Run the command line in a fresh process with RS_SEARCH set; (its JSON, wall seconds)."""
    began = time.perf_counter()
    done = subprocess.run([sys.executable, "-c", RUN.format(flag=search, argv=argv)], capture_output=True,
                          text=True, cwd=ROOT, timeout=timeout)
    wall = time.perf_counter() - began
    try:
        return json.loads(done.stdout), wall
    except json.JSONDecodeError:
        return {"error": (done.stderr or done.stdout).strip().splitlines()[-1:]}, wall


def question(name: str, path: str, r: int, s: int, mode: str, limit: float) -> dict:
    out, wall = cli(["verify", path, "--property", "rs-robust", "-r", str(r), "-s", str(s), "--time-limit",
                     str(limit), "--json"], mode == "search", limit + 120)
    stats = out.get("stats", {})
    return {"kind": "question", "instance": name, "r": r, "s": s, "mode": mode, "limit": limit,
            "verdict": out.get("verdict", out.get("error")), "engine": out.get("engine"),
            "winner": stats.get("winner"), "seconds": round(wall, 2)}


def measure(name: str, path: str, mode: str, limit: float, only: str = "s") -> dict:
    out, wall = cli(["measure", path, "--only", only, "--time-limit", str(limit), "--json"], mode == "search",
                    limit + 120)
    value = out.get(only, {})
    return {"kind": "measure", "quantity": only, "instance": name, "mode": mode, "limit": limit,
            "lower": value.get("lower"), "upper": value.get("upper"), "exact": value.get("exact"),
            "engine": value.get("engine"), "seconds": round(wall, 2),
            "r": (value.get("witness_params") or {}).get("r")}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("questions", nargs="*", help="SPEC:R:S")
    parser.add_argument("--measure", nargs="*", default=[], help="graph files or gnp specs: measure --only s")
    parser.add_argument("--draw", type=int, default=0, help="fresh directed G(n, p) to draw")
    parser.add_argument("--master", type=int, help="master seed of --draw (default: from the clock)")
    parser.add_argument("--modes", nargs="+", default=["search", "sat"], choices=["search", "sat"])
    parser.add_argument("--limit", type=float, default=60.0)
    parser.add_argument("--out", default=str(ROOT / "benchmarks" / "rs_search" / "rows.jsonl"))
    args = parser.parse_args()
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)

    code = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True,
                          text=True).stdout.strip() or "unknown"

    def emit(row: dict) -> None:
        row["code"] = code
        row["load"] = round(os.getloadavg()[0], 2)
        row["when"] = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
        print(json.dumps(row), flush=True)
        with open(args.out, "a") as f:
            f.write(json.dumps(row) + "\n")

    with tempfile.TemporaryDirectory(prefix="robustcheck-bench-rs-search-") as folder:
        for spec in args.questions:
            head, r, s = spec.rsplit(":", 2)
            name, path = materialise(head, folder)
            for mode in args.modes:
                emit(question(name, path, int(r), int(s), mode, args.limit))
        for spec in args.measure:
            name, path = materialise(spec, folder)
            for mode in args.modes:
                emit(measure(name, path, mode, args.limit))
        if args.draw:
            master = args.master if args.master is not None else int(time.time()) % 1000003
            print(f"master seed {master}", file=sys.stderr, flush=True)
            rng = random.Random(master)
            for _ in range(args.draw):
                spec = f"gnp:{rng.randint(41, 48)}:{rng.choice((0.45, 0.5, 0.55))}:{rng.randrange(100000)}"
                name, path = materialise(spec, folder)
                row = measure(name, path, "search", 300.0, only="r")
                row["master"] = master
                emit(row)
                if not row["exact"]:
                    continue
                for s in (2, 3):
                    for mode in args.modes:
                        found = question(name, path, row["lower"], s, mode, args.limit)
                        found["master"] = master
                        emit(found)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
