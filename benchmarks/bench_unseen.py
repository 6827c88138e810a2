"""Unseen instances, end to end: robustcheck's command line against the published MILP, on graphs drawn at run time.

``nice -n 5 python benchmarks/bench_unseen.py [--count 10] [--master SEED] [--limit 300]
[--milp-limit 120] [--out reports/unseen.md]``, or ``--from RAW.jsonl`` to render an earlier run again.

The instances are drawn from a master seed (printed and written into the
report; a fresh one from the clock unless ``--master`` is given): the family
cycles through directed G(n, p), undirected G(n, p), random k-in graphs,
circulants C_n(1..k) and undirected circulants C_n(±1..±k); n is drawn
from 26..47 with odd and even n alternating, and the density from a range per
family. None of them was looked at before the run, so no setting was tuned on
them. Each graph is written to a GraphML file and timed as a user runs it, in
fresh processes, start-up included:

* ``measure``: ``python -m robustcheck measure FILE --only r --json`` (the
  user does not know r(D));
* ``verify pair``: ``verify FILE --property r-robust -r R`` and ``-r R+1``
  with R the value measure found (the proof that r(D) = R, as two questions);
* the MILP (Usevitch & Panagou; ``optimize(D, "r", engine="ilp:highs")``),
  timed inside its own process, so its start-up is *not* counted against it.

Before timing, the package is compiled to bytecode (``compileall``), as pip
does when it installs it and as the first run does on a user's machine;
where ``PYTHONDONTWRITEBYTECODE`` is set, every process would otherwise
compile robustcheck's modules again (about 0.35 s of each start-up).

The ratio is the MILP's time over robustcheck's; where the MILP hit its
limit the ratio is a lower bound (``>``). The load average before and after
each run is recorded: the machine is shared, so the numbers are noisy. Raw
rows go to ``benchmarks/unseen/master<SEED>.jsonl``.
"""

from __future__ import annotations

import argparse
import compileall
import datetime
import json
import os
import random
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from bench_class import MILP, timed  # the published MILP in its own process; a timed CLI run
from bench_robustness import load_instance  # the spec strings gnp:N:P:SEED, ...

from robustcheck.io import write_graph

FAMILIES = ("gnp", "ugnp", "kin", "circ", "ucirc")


def draw(rng: random.Random, index: int) -> str:
    """The spec of the index-th instance (bench_robustness's format): odd n for even index, even n for odd."""
    family = FAMILIES[index % len(FAMILIES)]
    n = rng.randrange(26, 47)
    n += (n + index + 1) % 2
    if family in ("gnp", "ugnp"):
        return f"{family}:{n}:{rng.choice((0.3, 0.35, 0.4, 0.45, 0.5))}:{rng.randrange(100_000)}"
    if family == "kin":
        return f"kin:{n}:{rng.randrange(n // 5, n // 3)}:{rng.randrange(100_000)}"
    if family == "circ":
        return f"circ:{n}:{rng.randrange(n // 4, n // 2)}"
    return f"ucirc:{n}:{rng.randrange(n // 6, n // 4)}"


def run_instance(path: Path, limit: float, milp_limit: float) -> dict:
    cli = [sys.executable, "-m", "robustcheck"]
    measured, wall, load = timed(cli + ["measure", str(path), "--only", "r", "--time-limit", str(limit), "--json"],
                                 limit)
    r = measured["r"]
    row: dict = {"measure": {"lower": r["lower"], "upper": r["upper"], "seconds": wall, "load": load}}
    if r["lower"] == r["upper"]:
        pair = []
        for level, expected in ((r["lower"], "holds"), (r["lower"] + 1, "fails")):
            verdict, wall, load = timed(cli + ["verify", str(path), "--property", "r-robust", "-r", str(level),
                                               "--time-limit", str(limit), "--json"], limit)
            if verdict["verdict"] != expected:
                raise RuntimeError(f"{path}: verify -r {level} said {verdict['verdict']}, measure found r(D) = "
                                   f"{r['lower']}")
            pair.append({"r": level, "verdict": verdict["verdict"], "seconds": wall, "load": load})
        row["verify"] = pair
    milp, wall, load = timed([sys.executable, "-c", MILP, str(path), str(milp_limit)], milp_limit)
    row["milp"] = {"lower": milp["lower"], "upper": milp["upper"], "seconds": milp["seconds"], "wall": wall,
                   "load": load}
    return row


def _ratio(milp: dict, ours: float, milp_limit: float) -> tuple[float | None, str]:
    """MILP time / ours, and its cell; a lower bound where the MILP stopped at its limit."""
    if milp["lower"] == milp["upper"]:
        return milp["seconds"] / ours, f"{milp['seconds'] / ours:.1f}×"
    return milp_limit / ours, f"> {milp_limit / ours:.1f}×"


def render(rows: list[dict], args: argparse.Namespace, master: int, command: str) -> str:
    lines = [f"# Unseen instances, end to end: {len(rows)} graphs drawn at run time", "",
             f"Made by `{command}` on {datetime.date.today().isoformat()}; master seed **{master}** (the "
             "instances below were drawn from it at run time; none was tuned on). Machine: "
             f"{os.cpu_count()} cores, shared; the load average before/after each run is listed. robustcheck's "
             "times are wall-clock seconds of whole commands, process start-up included (the verify pair is two "
             "processes); the MILP's is its solve inside its own process, start-up not counted. Limits: "
             f"robustcheck {args.limit:g} s per command, the MILP {args.milp_limit:g} s.", "",
             "| instance | n | r(D) | measure (s) | verify R, R+1 (s) | load | MILP on HiGHS (s) | load | "
             "MILP / measure | MILP / verify pair |",
             "|---|---:|---:|---:|---:|---|---:|---|---:|---:|"]
    on_measure, on_pair, on_process, bounded, slower = [], [], [], 0, []
    for row in rows:
        m, milp = row["measure"], row["milp"]
        exact = m["lower"] == m["upper"]
        value = m["lower"] if exact else f"{m['lower']}..{m['upper']}"
        cells = [f"{m['seconds']:.2f}" if exact else f"> {args.limit:g} ({value})"]
        pair = sum(v["seconds"] for v in row.get("verify", [])) if exact else None
        cells.append(f"{pair:.2f}" if pair is not None else "—")
        milp_cell = (f"{milp['seconds']:.2f}" if milp["lower"] == milp["upper"]
                     else f"> {args.milp_limit:g} ({milp['lower']}..{milp['upper']})")
        ratio_cells = ["—", "—"]
        if exact and pair is not None:
            bounded += milp["lower"] != milp["upper"]
            for k, (ours, into) in enumerate(((m["seconds"], on_measure), (pair, on_pair))):
                ratio, cell = _ratio(milp, ours, args.milp_limit)
                into.append(ratio)
                ratio_cells[k] = cell
                if ratio < 1 and milp["lower"] == milp["upper"]:
                    slower.append(f"{row['instance']} ({'measure' if k == 0 else 'verify pair'})")
            on_process.append((milp["wall"] if milp["lower"] == milp["upper"] else args.milp_limit) / m["seconds"])
        loads = [m["load"]] + [v["load"] for v in row.get("verify", [])]
        load = f"{min(x for pair_ in loads for x in pair_)}-{max(x for pair_ in loads for x in pair_)}"
        lines.append(f"| `{row['instance']}` | {row['n']} | {value} | {cells[0]} | {cells[1]} | {load} | {milp_cell} | "
                     f"{milp['load'][0]}/{milp['load'][1]} | {ratio_cells[0]} | {ratio_cells[1]} |")
    lines.append("")
    if on_measure:
        bound = " (a lower bound: the MILP hit its limit on " + f"{bounded} of them)" if bounded else ""
        lines.append(f"Geometric mean of MILP / robustcheck over the {len(on_measure)} instances robustcheck solved"
                     f"{bound}: **{statistics.geometric_mean(on_measure):.1f}×** for `measure`, "
                     f"**{statistics.geometric_mean(on_pair):.1f}×** for the verify pair (target: ≥ 10×). "
                     "Against the MILP's whole process (its start-up counted, as robustcheck's is): "
                     f"{statistics.geometric_mean(on_process):.1f}× for `measure`.")
    unsolved = [row["instance"] for row in rows if row["measure"]["lower"] != row["measure"]["upper"]]
    if unsolved:
        lines.append(f"robustcheck did not finish within its limit on: {', '.join(unsolved)}.")
    lines.append("Slower than the MILP on: " + (", ".join(slower) if slower else "none") + ".")
    lines.append("")
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--count", type=int, default=10)
    ap.add_argument("--master", type=int, help="the master seed (default: drawn from the clock)")
    ap.add_argument("--limit", type=float, default=300.0)
    ap.add_argument("--milp-limit", type=float, default=120.0)
    ap.add_argument("--out", type=Path, default=ROOT / "reports" / "unseen.md")
    ap.add_argument("--from", dest="raw", type=Path, help="render the table of a raw file of an earlier run")
    args = ap.parse_args()
    command = "python benchmarks/bench_unseen.py " + " ".join(sys.argv[1:])
    if args.raw is not None:
        rows = [json.loads(line) for line in args.raw.read_text().splitlines() if line.strip()]
        text = render(rows, args, rows[0]["master"], command)
        args.out.write_text(text)
        print(text)
        return 0
    compileall.compile_dir(ROOT / "robustcheck", quiet=1)
    master = args.master if args.master is not None else int(time.time()) % 1_000_000
    print(f"master seed {master}", file=sys.stderr)
    rng = random.Random(master)
    specs = [draw(rng, i) for i in range(args.count)]
    raw = ROOT / "benchmarks" / "unseen" / f"master{master}.jsonl"
    raw.parent.mkdir(parents=True, exist_ok=True)
    rows = []
    with tempfile.TemporaryDirectory(prefix="bench-unseen-") as scratch:
        for spec in specs:
            D = load_instance(spec)
            path = Path(scratch) / (spec.replace(":", "_") + ".graphml")
            write_graph(D, path)
            row = {"instance": spec, "n": D.n, "master": master, **run_instance(path, args.limit, args.milp_limit)}
            rows.append(row)
            with raw.open("a") as out:
                out.write(json.dumps(row) + "\n")
            print(json.dumps(row), file=sys.stderr)
    text = render(rows, args, master, command)
    args.out.write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
