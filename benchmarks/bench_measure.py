"""Benchmark of the anytime ``measure``: the intervals a time limit leaves; writes reports/measure.md.

Run from the repository root::

    python benchmarks/bench_measure.py                       # 60 s per graph, this checkout
    python benchmarks/bench_measure.py --baseline DIR        # also an older checkout (e.g. a git archive)
    python benchmarks/bench_measure.py --limit 20 --quick    # two graphs, for a smoke run

Each graph is measured once by ``robustcheck measure GRAPH --time-limit L
--json --progress`` in a subprocess (``--progress`` only where the checkout
has it). The table gives the final interval of each quantity, the seconds
each quantity used (the ``seconds`` of its bound), the wall time of the
command, and, from the progress lines on stderr, where r's time went:
heuristic search, lower steps (proving a level), upper steps (looking for a
counterexample at a level).

Graphs: ``instances/bench/gnp_n50_p50.graphml`` (the issue's graph, on which
the schedule was developed) and graphs that were not used for tuning, made
here from fixed seeds: G(45, 0.5), G(51, 0.4), the circulant C_45(1..20), a
random 11-in digraph on 55 nodes and G(52, 0.45). The first run's G(51, 0.4)
row (an upper bound weaker than the old descending search's) led to the
min-conflicts search in the heuristics; G(52, 0.45) was added then and not
looked at before the committed run.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from robustcheck import families
from robustcheck.files import write_file
from robustcheck.io import write_graph

QUANTITIES = ("r", "s", "F_total", "F_local")


def instances(directory: Path, quick: bool) -> list[tuple[str, Path, bool]]:
    """(name, file, tuned on it) for every benchmark graph."""
    out = [("gnp_n50_p50", ROOT / "instances" / "bench" / "gnp_n50_p50.graphml", True)]
    fresh = [
        ("gnp_n45_p50_s4501", families.random_digraph(45, 0.5, 4501)),
        ("gnp_n51_p40_s5104", families.random_digraph(51, 0.4, 5104)),
        ("circulant_n45_k20", families.circulant(45, 20)),
        ("kin_n55_k11_s5511", families.random_k_in(55, 11, 5511)),
        # added after the first run (whose G(51, 0.4) row led to the min-conflicts search): never looked at
        ("gnp_n52_p45_s5245", families.random_digraph(52, 0.45, 5245)),
    ]
    for name, D in fresh[:1] if quick else fresh:
        path = directory / f"{name}.graphml"
        write_graph(D, path)
        out.append((name, path, False))
    return out


def timeline(stderr: str) -> dict[str, dict[str, float]]:
    """Seconds per quantity and step kind, from the progress lines (one line per update)."""
    marks: list[tuple[float, str]] = []
    for line in stderr.replace("\r", "\n").splitlines():
        # "measure: 3 step [00:01, 2.1 step/s, 12.3 s  r 2..5  ...  [r: proving ...]]" (tqdm, cli/measure.py)
        m = re.search(r"(?:^measure\s+|, )([\d.]+) s  .*\[([^\[\]]*)\]\]?\s*$", line)
        if m and (not marks or marks[-1][1] != m.group(2)):
            marks.append((float(m.group(1)), m.group(2)))
    spent: dict[str, dict[str, float]] = {}
    for (t, activity), (t2, _) in zip(marks, marks[1:]):
        name, _, what = activity.partition(": ")
        kind = ("heuristic" if what.startswith("heuristic") else "lower" if what.startswith("proving")
                else "upper" if what.startswith("looking") else "other")
        if kind == "other":
            continue
        spent.setdefault(name, {}).setdefault(kind, 0.0)
        spent[name][kind] += t2 - t
    return {name: {kind: round(t, 1) for kind, t in kinds.items()} for name, kinds in spent.items()}


def run(checkout: Path, graph: Path, limit: float, progress: bool) -> dict[str, Any]:
    env = dict(os.environ, PYTHONPATH=str(checkout))
    command = [sys.executable, "-m", "robustcheck", "measure", str(graph), "--time-limit", str(limit), "--json"]
    if progress:
        command.append("--progress")
    start = time.monotonic()
    done = subprocess.run(command, cwd=checkout, env=env, capture_output=True, text=True, timeout=limit * 5 + 120)
    wall = time.monotonic() - start
    if done.returncode not in (0, 3):
        raise RuntimeError(f"{' '.join(command)} exited {done.returncode}: {done.stderr[-2000:]}")
    data = json.loads(done.stdout)
    row: dict[str, Any] = {"wall": round(wall, 1), "nodes": data["nodes"], "edges": data["edges"]}
    for q in QUANTITIES:
        b = data[q]
        row[q] = [b["lower"], b["upper"]]
        row[f"{q}_seconds"] = round(b["seconds"], 1)
    row["steps"] = timeline(done.stderr) if progress else {}
    return row


def interval(pair: list[int]) -> str:
    low, high = pair
    return str(low) if low == high else f"{low}..{high}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--limit", type=float, default=60.0, help="--time-limit of each run (default 60)")
    parser.add_argument("--baseline", type=Path, help="an older checkout to run the same commands with")
    parser.add_argument("--quick", action="store_true", help="two graphs only")
    parser.add_argument("--output", default=str(ROOT / "reports" / "measure.md"))
    parser.add_argument("--results", default=str(ROOT / "benchmarks" / "measure_results.json"))
    args = parser.parse_args()
    started = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, path, tuned in instances(Path(tmp), args.quick):
            row = {"instance": name, "tuned": tuned, "new": run(ROOT, path, args.limit, progress=True)}
            if args.baseline is not None:
                row["baseline"] = run(args.baseline, path, args.limit, progress=False)
            rows.append(row)
            print(json.dumps(row), file=sys.stderr)
    load = os.getloadavg() if hasattr(os, "getloadavg") else None
    lines = [
        "# Benchmark: anytime `measure` under a time limit",
        "",
        f"- Command: `python benchmarks/bench_measure.py --limit {args.limit:g}"
        + (" --baseline BASE" if args.baseline else "") + (" --quick" if args.quick else "") + f"` ({started})",
        "- Each row: one run of `robustcheck measure GRAPH --time-limit "
        f"{args.limit:g} --json` with the default engine (`auto`: the portfolio of pb and sat above 14 nodes, 24 for s).",
        f"- Machine: {os.cpu_count()} cores, {platform.processor() or platform.machine()}, Python "
        f"{platform.python_version()}; shared with other work (load average at the end: "
        + (", ".join(f"{x:.1f}" for x in load) if load else "unknown") + "), so times are noisy.",
        "- Intervals are proved bounds (`a..b`; one number when exact). Seconds per quantity are those its "
        "bound reports; *wall* is the whole command, start-up included.",
        "- r's time: heuristic search / lower steps (proving a level) / upper steps (looking for a "
        "counterexample at a level), from the progress lines.",
        "",
    ]
    header = "| instance | tuned on | n | m | r | s | F_total | F_local | r s | F_total s | wall s | r's time: heur / lower / upper |"
    if args.baseline is not None:
        header += " before: r | before: s | before: F_total |"
    lines += [header, "|" + "---|" * (header.count("|") - 1)]
    for row in rows:
        new = row["new"]
        steps = new["steps"].get("r", {})
        cells = [row["instance"], "yes" if row["tuned"] else "no", new["nodes"], new["edges"],
                 *(interval(new[q]) for q in QUANTITIES), new["r_seconds"], new["F_total_seconds"], new["wall"],
                 " / ".join(f"{steps.get(k, 0.0):.1f}" for k in ("heuristic", "lower", "upper"))]
        if "baseline" in row:
            old = row["baseline"]
            cells += [interval(old["r"]), interval(old["s"]), interval(old["F_total"])]
        lines.append("| " + " | ".join(str(c) for c in cells) + " |")
    write_file(args.output, "\n".join(lines) + "\n", force=True)
    write_file(args.results, json.dumps({"command_started": started, "limit": args.limit, "rows": rows},
                                        indent=1) + "\n", force=True)
    print(f"wrote {args.output} and {args.results}", file=sys.stderr)


if __name__ == "__main__":
    main()
