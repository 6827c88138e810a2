"""Benchmark of certified holds (issue 19); writes reports/certify.md and benchmarks/certify_results.json.

Run from the repository root::

    python benchmarks/bench_certify.py                      # every bench instance with n <= 40
    python benchmarks/bench_certify.py --only gnp_n30_p50   # some of them

For each instance of ``instances/bench/`` with at most ``--max-n`` nodes, in
its own child process (killed after ``--timeout`` seconds; its proof files
live in a temporary directory of the parent, removed afterwards):

* **plain**: wall time of :func:`robustcheck.api.optimize` for r(D) (the
  engine's proof at r(D) and the re-checked counterexample at r(D)+1), not
  certified;
* **certify**: :func:`robustcheck.certify.core.certify` of "D is r(D)-robust"
  (the proved lower bound): the plain CNF, CaDiCaL 1.9.5 with proof logging
  (solver limit ``--limit`` seconds), the proof streamed to a file, then
  dratify (native) on it; the proof's lines and bytes;
* **pure Python**: dratify's pure-Python checker on the same proof, only for
  proofs of at most ``--python-lines`` lines.

With ``--end-to-end NAME`` (default gnp_n30_p50) one more row times the whole
of ``measure`` r and s*(r) plus the certification of both lower bounds (what
``robustcheck measure --certify DIR`` does), once.

Timings are wall-clock seconds on a shared machine, measured once: read them
as orders of magnitude (the 1-minute load average is recorded).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from robustcheck.files import write_file

BENCH = ROOT / "instances" / "bench"


def child(path: str, directory: str, limit: float, python_lines: int) -> dict:
    from robustcheck.api import optimize
    from robustcheck.certify.core import certify
    from robustcheck.certify.prove import check
    from robustcheck.io import load_graph
    from robustcheck.properties import make_property

    D = load_graph(path).digraph
    start = time.perf_counter()
    bound = optimize(D, "r")
    plain = time.perf_counter() - start
    row: dict = {"instance": Path(path).stem, "n": D.n, "m": D.edge_count, "r": bound.value, "plain_s": plain}
    start = time.perf_counter()
    record = certify(D, make_property(D, "r-robust", r=bound.lower), directory, graph_name=Path(path).stem,
                     time_limit=limit)
    row |= {"certify_s": time.perf_counter() - start, "certified": record["certified"],
            "reason": record.get("reason"), "solve_s": record.get("seconds", {}).get("solve"),
            "check_s": record.get("seconds", {}).get("check"), "variables": record["cnf"]["variables"],
            "clauses": record["cnf"]["clauses"], "checker": (record.get("checks") or [{}])[0].get("checker")}
    if "proof" in record:
        row |= {"proof_lines": record["proof"]["lines"], "proof_bytes": record["proof"]["bytes"]}
        if record["certified"] and record["proof"]["lines"] <= python_lines:
            cnf = (Path(directory) / record["cnf"]["file"]).read_bytes()
            start = time.perf_counter()
            ok = check(cnf, Path(directory) / record["proof"]["file"], engine="python").verified
            row["python_check_s"] = time.perf_counter() - start if ok else None
    return row


def end_to_end(path: str, directory: str, limit: float) -> dict:
    from robustcheck.api import measure
    from robustcheck.api.core import certified_measurement
    from robustcheck.io import load_graph

    D = load_graph(path).digraph
    start = time.perf_counter()
    m = measure(D, only=["r", "s"])
    plain = time.perf_counter() - start
    m = certified_measurement(D, m, directory, limit, Path(path).stem)
    total = time.perf_counter() - start
    out: dict = {"instance": Path(path).stem, "plain_s": plain, "total_s": total}
    for key in ("r", "s"):
        b = m.values[key]
        rec = b.certification or {}
        out[key] = {"value": b.value, "certified": rec.get("certified"), "reason": rec.get("reason"),
                    "seconds": rec.get("seconds"), "proof_lines": (rec.get("proof") or {}).get("lines"),
                    "proof_bytes": (rec.get("proof") or {}).get("bytes")}
    return out


def _run_child(args: list[str], timeout: float) -> dict | None:
    try:
        done = subprocess.run([sys.executable, __file__, *args], capture_output=True, text=True, timeout=timeout,
                              check=False)
    except subprocess.TimeoutExpired:
        return None
    if done.returncode != 0:
        return {"error": done.stderr.strip().splitlines()[-1] if done.stderr.strip() else f"exit {done.returncode}"}
    return json.loads(done.stdout)


def _s(value: float | None) -> str:
    if value is None:
        return "—"
    return f"{value:.3g} s" if value < 100 else f"{value:.0f} s"


def _table(rows: list[dict], timeout: float) -> list[str]:
    lines = ["| instance | n | m | r(D) | plain r(D) | certify r(D)-robust | of which solve | of which check (native) "
             "| check, pure Python | proof lines | proof MB | CNF vars / clauses | certified |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for row in rows:
        if "timeout" in row:
            lines.append(f"| {row['instance']} | {row['n']} | | | | > {timeout:.0f} s (child killed) | | | | | | | no: "
                         "over the benchmark's time-out |")
            continue
        if "error" in row:
            lines.append(f"| {row['instance']} | {row['n']} | | | | error: {row['error']} | | | | | | | no |")
            continue
        proof_mb = f"{row['proof_bytes'] / 1e6:.2f}" if row.get("proof_bytes") is not None else "—"
        lines_ = f"{row['proof_lines']:,}" if row.get("proof_lines") is not None else "—"
        verdict = "yes" if row["certified"] else f"no: {row['reason']}"
        lines.append(f"| {row['instance']} | {row['n']} | {row['m']} | {row['r']} | {_s(row['plain_s'])} | "
                     f"{_s(row['certify_s'])} | {_s(row['solve_s'])} | {_s(row['check_s'])} | "
                     f"{_s(row.get('python_check_s'))} | {lines_} | {proof_mb} | "
                     f"{row['variables']:,} / {row['clauses']:,} | {verdict} |")
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--max-n", type=int, default=40)
    parser.add_argument("--only", nargs="*")
    parser.add_argument("--limit", type=float, default=60.0, help="solver time limit of each certification")
    parser.add_argument("--timeout", type=float, default=240.0, help="wall-clock limit of each instance's child")
    parser.add_argument("--python-lines", type=int, default=10_000)
    parser.add_argument("--end-to-end", default="gnp_n30_p50")
    parser.add_argument("--child", nargs=2, metavar=("FILE", "DIR"), help=argparse.SUPPRESS)
    parser.add_argument("--child-end-to-end", nargs=2, metavar=("FILE", "DIR"), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        print(json.dumps(child(*args.child, args.limit, args.python_lines)))
        return
    if args.child_end_to_end:
        print(json.dumps(end_to_end(*args.child_end_to_end, args.limit)))
        return

    from robustcheck.io import load_graph

    started = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    load = [os.getloadavg()[0]]
    files = sorted(BENCH.glob("*.graphml"), key=lambda p: (load_graph(str(p)).digraph.n, p.name))
    files = [p for p in files if load_graph(str(p)).digraph.n <= args.max_n and (not args.only or p.stem in args.only)]
    rows = []
    with tempfile.TemporaryDirectory(prefix="bench-certify-") as scratch:
        for path in files:
            n = load_graph(str(path)).digraph.n
            folder = Path(scratch) / path.stem
            folder.mkdir()
            row = _run_child(["--child", str(path), str(folder), "--limit", str(args.limit),
                              "--python-lines", str(args.python_lines)], args.timeout)
            row = row if row is not None else {"instance": path.stem, "n": n, "timeout": True}
            row.setdefault("n", n)
            rows.append(row)
            print(json.dumps(row), file=sys.stderr)
        e2e = None
        if args.end_to_end:
            folder = Path(scratch) / "end-to-end"
            folder.mkdir()
            e2e = _run_child(["--child-end-to-end", str(BENCH / f"{args.end_to_end}.graphml"), str(folder),
                              "--limit", str(args.limit)], 2 * args.timeout)
            print(json.dumps(e2e), file=sys.stderr)
    load.append(os.getloadavg()[0])
    command = "python benchmarks/bench_certify.py " + " ".join(sys.argv[1:])
    write_file(ROOT / "benchmarks" / "certify_results.json",
               json.dumps({"command": command, "started": started, "load": load, "rows": rows, "end_to_end": e2e},
                          indent=1) + "\n", force=True)
    import dratify

    out = [
        "# Benchmark: certified holds (issue 19)",
        "",
        f"- Command: `{command.strip()}` ({started}).",
        f"- Machine: {os.cpu_count()} cores, Python {platform.python_version()}, {platform.system()} "
        f"{platform.release()}; **shared with other users, measured under load** (1-minute load average "
        f"{load[0]:.2f} at the start, {load[1]:.2f} at the end). Each time is one wall-clock run.",
        f"- python-sat's CaDiCaL 1.9.5 with proof logging; dratify {dratify.__version__} with the native checker "
        "of cdclkit-native; drat-trim was " + ("on PATH" if __import__("shutil").which("drat-trim") else
                                               "not on PATH (not run)") + ".",
        f"- **plain r(D)**: `api.optimize(D, 'r')` (engine proof at r(D) plus the re-checked counterexample at "
        f"r(D)+1), not certified. **certify**: the plain CNF of docs/definitions.md, *Certified holds*, at r = r(D) "
        f"(the lower bound; the upper bound is the counterexample), solved with a {args.limit:g} s limit, proof "
        f"streamed to a file and checked. Each instance ran in its own process, killed after {args.timeout:g} s.",
        "",
        "## r(D) of every bench instance with n ≤ 40",
        "",
        f"`—` in *check, pure Python*: not run (proof over {args.python_lines:,} lines) or nothing to check. The check "
        "times include reading and parsing the CNF and the proof, which is most of the native checker's time on "
        "tiny proofs (so the pure-Python checker is sometimes faster there).",
        "",
        *_table(rows, args.timeout),
        "",
    ]
    if e2e is not None and "r" in e2e:
        out += ["## End to end: measure r(D) and s*(r(D)) and certify both lower bounds", "",
                f"`{e2e['instance']}`: measure (uncertified) {_s(e2e['plain_s'])}; measure plus both "
                f"certifications {_s(e2e['total_s'])} in all (target: ≤ 120 s on 2 cores).", "",
                "| value | certified | solve | check | proof lines | proof MB |", "|---|---|---|---|---|---|"]
        for key in ("r", "s"):
            v = e2e[key]
            sec = v.get("seconds") or {}
            out.append(f"| {key} = {v['value']} | {'yes' if v['certified'] else 'no: ' + str(v['reason'])} | "
                       f"{_s(sec.get('solve'))} | {_s(sec.get('check'))} | "
                       f"{v['proof_lines']:,} | {(v['proof_bytes'] or 0) / 1e6:.2f} |"
                       if v.get("proof_lines") is not None else
                       f"| {key} = {v['value']} | no: {v['reason']} | {_s(sec.get('solve'))} | | | |")
        out.append("")
    # The analysis below the tables is written by hand; a rerun keeps it.
    heading = "## Where it stops being practical"
    report = ROOT / "reports" / "certify.md"
    previous = report.read_text() if report.exists() else ""
    kept = previous[previous.index(heading):].rstrip() if heading in previous else f"{heading}\n\n(to be written)"
    write_file(report, "\n".join(out) + "\n" + kept + "\n", force=True)


if __name__ == "__main__":
    main()
