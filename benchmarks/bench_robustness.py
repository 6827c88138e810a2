"""Benchmark r(D) and s*(r(D)) across engines and the portfolio; writes reports/benchmarks.md.

``python benchmarks/bench_robustness.py [--workers 2] [--limit 300] [--sat-limit 100] [--ilp-limit 60]``
``python benchmarks/bench_robustness.py --heldout [...]``   (fresh instances, not in instances/bench)
``python benchmarks/bench_robustness.py --render-only``

Every run goes through :func:`robustcheck.api.optimize`, so every reported
value carries a certificate re-checked by the definitions, and a run that hits
its limit is shown as ``> limit``, never as a number. Raw results are kept in
``benchmarks/results.jsonl`` (``benchmarks/heldout.jsonl`` for ``--heldout``),
one JSON object per run, with the wall time, the CPU time of the run (its
process and the processes it started) and the 1-minute load average before and
after, so the table can be re-rendered with ``--render-only``.

Scheduling: the single-process engines run ``--workers`` at a time; ``auto``
(the portfolio, which races two processes) and ``pb`` runs that split into
cubes then run one at a time, so the portfolio has the cores it would have
on an otherwise idle machine. The machine is shared with other users: the
load average is recorded per run and summarised in the report.
"""

from __future__ import annotations

import argparse
import datetime
import json
import math
import os
import platform
import resource
import statistics
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from robustcheck import families
from robustcheck.api import optimize
from robustcheck.engines import Deadline
from robustcheck.graph import Digraph
from robustcheck.io import load_graph

__all__ = ["main", "HELDOUT", "load_instance"]

INSTANCES = ROOT / "instances" / "bench"
RAW = ROOT / "benchmarks" / "results.jsonl"
HELD_RAW = ROOT / "benchmarks" / "heldout.jsonl"
RUNS = ROOT / "benchmarks" / "runs.txt"  # one line per run that produced the raw files: date, command
REPORT = ROOT / "reports" / "benchmarks.md"
ENGINES = ("auto", "pb", "sat", "ilp:highs", "ilp:cbc", "exhaustive", "naive")
EXCLUSIVE = ("auto",)  # run alone: it starts processes of its own
SIZE_LIMIT = {"exhaustive": 22, "naive": 14}
RS_MAX_NODES = 40
RS_ENGINES = ("auto", "pb", "sat", "ilp:highs", "exhaustive")
REFERENCE = "ilp:highs"  # the published MILP (Usevitch & Panagou 2020) on HiGHS

#: Fresh instances for the held-out run: never in instances/bench, never looked at while choosing the
#: pb engine's defaults or the portfolio's policy. The first eight are the prototype's held-out list
#: (drawn before its tuning); the rest were drawn for this run (seeds 7001-7012). Spec strings:
#: gnp:N:P:SEED (directed G(n,p)), ugnp:N:P:SEED (undirected), kin:N:K:SEED, circ:N:K (C_N(1..K)),
#: ucirc:N:K (C_N(±1..±K)).
HELDOUT = ("gnp:37:0.55:201", "gnp:42:0.5:202", "gnp:53:0.35:203", "gnp:55:0.3:204", "circ:41:18", "ucirc:43:9",
           "kin:45:12:205", "ugnp:48:0.5:206",
           "gnp:33:0.45:7001", "gnp:47:0.3:7002", "gnp:51:0.5:7003", "gnp:58:0.4:7004", "gnp:39:0.6:7005",
           "ugnp:44:0.3:7006", "ugnp:57:0.45:7007", "kin:38:9:7008", "kin:52:13:7009", "circ:37:16", "circ:49:22",
           "ucirc:50:12", "gnp:27:0.5:7010", "gnp:29:0.35:7011")


def load_instance(name: str) -> Digraph:
    """A bench file by name, or a held-out spec (see HELDOUT)."""
    if ":" not in name:
        return load_graph(INSTANCES / f"{name}.graphml").digraph
    kind, *a = name.split(":")
    if kind == "gnp":
        return families.random_digraph(int(a[0]), float(a[1]), int(a[2]), first=0)
    if kind == "ugnp":
        return families.random_digraph(int(a[0]), float(a[1]), int(a[2]), undirected=True, first=0)
    if kind == "kin":
        return families.random_k_in(int(a[0]), int(a[1]), int(a[2]), first=0)
    if kind == "circ":
        return families.circulant(int(a[0]), int(a[1]), labels=range(int(a[0])))
    if kind == "ucirc":
        return families.circulant(int(a[0]), int(a[1]), undirected=True, labels=range(int(a[0])))
    raise ValueError(f"unknown instance {name!r}")


def _cpu() -> float:
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def _run_once(name: str, engine: str, quantity: str, limit: float, r: int | None) -> dict:
    D = load_instance(name)
    params = {} if r is None else {"r": r}
    load, cpu, start = os.getloadavg()[0], _cpu(), time.perf_counter()
    bound = optimize(D, quantity, engine=engine, deadline=Deadline(limit), **params)
    seconds = time.perf_counter() - start
    return {"lower": bound.lower, "upper": bound.upper, "seconds": seconds, "exact": bound.lower == bound.upper,
            "cpu": _cpu() - cpu, "by": bound.engine, "load": [round(load, 2), round(os.getloadavg()[0], 2)]}


def run_task(name: str, engine: str, quantity: str, limit: float, r: int | None, repeats: int) -> dict:
    """Run one (instance, engine, quantity); repeat quick runs and keep every time."""
    runs = [_run_once(name, engine, quantity, limit, r)]
    if runs[0]["exact"] and runs[0]["seconds"] < 2.0:
        runs += [_run_once(name, engine, quantity, limit, r) for _ in range(repeats - 1)]
    first = runs[0]
    return {"instance": name, "engine": engine, "quantity": quantity, "r": r, "limit": limit,
            "lower": first["lower"], "upper": first["upper"], "exact": all(x["exact"] for x in runs),
            "times": [x["seconds"] for x in runs], "cpu": [round(x["cpu"], 4) for x in runs],
            "by": [x["by"] for x in runs], "load": [x["load"] for x in runs],
            "finished": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M:%S")}


#: Which machine ran which results (the raw rows do not record it; written by hand when it changes).
MACHINES = ("The two runs of 2026-12-20 (auto and ilp:highs, r(D) only) and the two of 2026-12-24 (auto and "
            "ilp:highs, s*(r(D)) only) ran on AMD EPYC machines of the same kind, each pair one run after the "
            "other, so the ratios of auto and their geometric means compare times from one machine; every "
            "other result (the pb, sat, ilp:cbc, exhaustive and naive columns and the held-out run) is from "
            "2026-12-13/14 on an Intel Xeon. So the pb and sat ratio columns of the r(D) table divide a time of "
            "an EPYC by one of the Xeon and are not a measure, nor is a comparison of the auto column with the "
            "pb, sat or exhaustive columns; the held-out run compares the Xeon with itself.")


def _machine() -> str:
    model = "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{os.cpu_count()} cores, {model}, Python {platform.python_version()}, {platform.system()} {platform.release()}"


def _load_raw(path: Path) -> list[dict]:
    if not path.exists():
        return []
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def _median(result: dict | None) -> float | None:
    if result is None or not result["exact"]:
        return None
    return statistics.median(result["times"])


def _cell(result: dict | None) -> str:
    if result is None:
        return "—"
    if not result["exact"]:
        return f"> {result['limit']:g} s"
    return f"{_median(result):.3g} s"


def _ratio(result: dict | None, reference: dict | None) -> str:
    """reference time / this time; '>' when the reference timed out (its limit understates it)."""
    if result is None or reference is None or not result["exact"]:
        return "—"
    mine = max(_median(result), 1e-6)
    if reference["exact"]:
        return f"{_median(reference) / mine:.3g}"
    return f"> {reference['limit'] / mine:.3g}"


def _winner(result: dict | None) -> str:
    if result is None or not result.get("by"):
        return "—"
    names = sorted({b.replace("portfolio(", "").rstrip(")") for b in result["by"] if b})
    return ", ".join(names)


def _summary(rows: list[tuple[str, dict | None, dict | None]], what: str) -> list[str]:
    """Geometric mean of reference/auto, and the worst slowdown of auto against the reference."""
    logs, censored, slow, missing = [], 0, [], []
    for name, auto, ref in rows:
        if auto is None or ref is None:
            continue
        if not auto["exact"]:
            if ref["exact"]:
                missing.append(name)
            continue
        mine = max(_median(auto), 1e-6)
        theirs = _median(ref) if ref["exact"] else ref["limit"]
        logs.append(math.log(theirs / mine))
        censored += not ref["exact"]
        if ref["exact"]:
            slow.append((mine / max(_median(ref), 1e-6), name))
    lines = []
    if logs:
        lines.append(f"- {what}: geometric mean of {REFERENCE} time / auto time over the {len(logs)} instances auto "
                     f"solved: **{math.exp(sum(logs) / len(logs)):.3g}** ({censored} with {REFERENCE} at its limit, "
                     "counted at the limit, so this understates the speed-up).")
    if slow:
        worst = sorted(slow, reverse=True)[:3]
        lines.append(f"- {what}: largest auto time / {REFERENCE} time: "
                     + ", ".join(f"**{x:.3g}** ({name})" for x, name in worst)
                     + " (target: at most 1.25).")
    if missing:
        lines.append(f"- {what}: auto hit its limit where {REFERENCE} did not: " + ", ".join(missing) + ".")
    return lines


def _loads(raw: list[dict]) -> str:
    values = [v for x in raw for pair in x.get("load", []) for v in pair]
    if not values:
        return "not recorded"
    return (f"min {min(values):.2f}, median {statistics.median(values):.2f}, max {max(values):.2f} "
            f"over {len(raw)} runs")


def _value(cells: dict[str, dict | None]) -> str:
    exact = [c for c in cells.values() if c and c["exact"]]
    if exact:
        return str(exact[0]["lower"])
    known = [c for c in cells.values() if c]
    if not known:
        return "?"
    return f"{max(c['lower'] for c in known)}..{min(c['upper'] for c in known)}"


def _tables(raw: list[dict], names: list[str], engines: tuple[str, ...], rs_engines: tuple[str, ...]) -> list[str]:
    table = {(x["instance"], x["engine"], x["quantity"]): x for x in raw}
    lines = ["## r(D), exact", "",
             "| instance | n | m | r(D) | " + " | ".join(engines) + " | auto won by | "
             + " | ".join(f"{e} ratio" for e in ("auto", "pb", "sat") if e in engines) + " |",
             "|---" * (4 + len(engines) + 1 + len([e for e in ("auto", "pb", "sat") if e in engines])) + "|"]
    rows = []
    for name in names:
        D = load_instance(name)
        cells = {e: table.get((name, e, "r")) for e in engines}
        ref = cells.get(REFERENCE)
        rows.append((name, cells.get("auto"), ref))
        lines.append(f"| {name} | {D.n} | {D.arc_count} | {_value(cells)} | "
                     + " | ".join(_cell(cells[e]) for e in engines) + f" | {_winner(cells.get('auto'))} | "
                     + " | ".join(_ratio(cells[e], ref) for e in ("auto", "pb", "sat") if e in engines) + " |")
    summary = _summary(rows, "r(D)")
    lines += [""] + summary
    s_names = [x for x in names if any(table.get((x, e, "s")) for e in rs_engines)]
    lines += ["", f"## s*(r(D)), exact, n <= {RS_MAX_NODES}", "",
              "| instance | n | r(D) | s*(r(D)) | " + " | ".join(rs_engines) + " | auto won by | auto ratio |",
              "|---" * (4 + len(rs_engines) + 2) + "|"]
    s_rows = []
    for name in s_names:
        cells = {e: table.get((name, e, "s")) for e in rs_engines}
        some = next(c for c in cells.values() if c)
        D = load_instance(name)
        s_rows.append((name, cells.get("auto"), cells.get(REFERENCE)))
        lines.append(f"| {name} | {D.n} | {some['r']} | {_value(cells)} | "
                     + " | ".join(_cell(cells[e]) for e in rs_engines)
                     + f" | {_winner(cells.get('auto'))} | {_ratio(cells.get('auto'), cells.get(REFERENCE))} |")
    lines += [""] + _summary(s_rows, "s*(r(D))")
    return lines


def render(command: str, started: str) -> str:
    raw, held = _load_raw(RAW), _load_raw(HELD_RAW)
    names = sorted({x["instance"] for x in raw}, key=lambda s: (load_instance(s).n, s))
    runs = [line for line in (RUNS.read_text().splitlines() if RUNS.exists() else []) if "  " in line]
    lines = [
        "# Benchmark: r(D) and s*(r(D))", "",
        "- Commands that produced these results (UTC start time; a later partial run replaces the "
        "earlier results of the engines and instances it names):",
        *[f"  - {line.split('  ', 1)[0]}: `{line.split('  ', 1)[1]}`" for line in runs],
        f"- Report written by `{command}` at {started} UTC",
        f"- Machine of the latest run: {_machine()}; shared with other users. {MACHINES} "
        "1-minute load average at the start and end of each "
        f"run: {_loads(raw)} (held-out run: {_loads(held)}). Under load a wall time can be several times the "
        "CPU time; `cpu` in the raw files is the CPU time of each run (its processes included).",
        "- Each cell is the median wall time of `robustcheck.api.optimize` (model building, solving and the "
        "certificate re-check included) over up to 3 runs (runs under 2 s are repeated, slower ones run once). "
        "`> L s` means the run hit its limit L without proving the value: it is not a time.",
        f"- Ratio = {REFERENCE} time / engine time (higher is better for the engine); `> x` when {REFERENCE} hit "
        "its limit, so x understates the speed-up. `auto won by` names the engine whose proof (or, for an "
        "inexact value, last certificate) the portfolio reported.",
        "- `auto` is the portfolio of robustcheck.engines.portfolio (exhaustive for small graphs); it ran alone, "
        "the other engines two at a time (one process each).",
        "- Instances: `instances/bench/` (seeded; `python benchmarks/make_instances.py`).", "",
    ]
    lines += _tables(raw, names, ENGINES, RS_ENGINES)
    if held:
        held_names = sorted({x["instance"] for x in held}, key=lambda s: (load_instance(s).n, s))
        engines = tuple(e for e in ENGINES if any(x["engine"] == e for x in held))
        rs_engines = tuple(e for e in RS_ENGINES if any(x["engine"] == e and x["quantity"] == "s" for x in held))
        lines += ["", "# Held-out instances", "",
                  "Fresh instances, not in instances/bench and never looked at while the pb defaults and the "
                  "portfolio's policy were chosen (specs in `HELDOUT` of this script: gnp:N:P:SEED, ugnp, "
                  "kin:N:K:SEED, circ:N:K, ucirc:N:K). Same rules as above.", ""]
        lines += ["#" + line if line.startswith("## ") else line for line in _tables(held, held_names, engines, rs_engines)]
    return "\n".join(lines) + "\n"


def _submit_all(pool, tasks, raw_path: Path, on_result=None) -> None:
    futures = [pool.submit(run_task, *task) for task in tasks]
    with raw_path.open("a") as raw:
        for future in as_completed(futures):
            result = future.result()
            raw.write(json.dumps(result) + "\n")
            raw.flush()
            if on_result:
                on_result(result)


def _run_phase(tasks: list[tuple], workers: int, raw_path: Path, on_result=None) -> None:
    shared = [t for t in tasks if t[1] not in EXCLUSIVE]
    alone = [t for t in tasks if t[1] in EXCLUSIVE]
    if shared:
        with ProcessPoolExecutor(workers) as pool:
            _submit_all(pool, shared, raw_path, on_result)
    if alone:
        with ProcessPoolExecutor(1) as pool:
            _submit_all(pool, alone, raw_path, on_result)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--workers", type=int, default=2, help="parallel single-process runs (default 2)")
    parser.add_argument("--limit", type=float, default=300.0, help="limit for auto and pb (default 300 s)")
    parser.add_argument("--sat-limit", type=float, default=100.0)
    parser.add_argument("--ilp-limit", type=float, default=60.0)
    parser.add_argument("--other-limit", type=float, default=60.0, help="limit for exhaustive and naive")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--only", nargs="*", help="instances to run (default: all)")
    parser.add_argument("--engines", nargs="*", help="engines to (re)run, keeping the other results (default: all)")
    parser.add_argument("--quantities", nargs="*", default=["r", "s"], choices=["r", "s"])
    parser.add_argument("--heldout", action="store_true", help="run the held-out instances (HELDOUT)")
    parser.add_argument("--render-only", action="store_true", help="rewrite the report from the raw files")
    args = parser.parse_args()
    command = "python benchmarks/bench_robustness.py " + " ".join(sys.argv[1:])
    started = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M")
    if not args.render_only:
        raw_path = HELD_RAW if args.heldout else RAW
        names = list(HELDOUT) if args.heldout else sorted(p.stem for p in INSTANCES.glob("*.graphml"))
        if args.only:
            names = [x for x in names if x in args.only]
        engines = tuple(args.engines or (("auto", "pb", "sat", "ilp:highs") if args.heldout else ENGINES))
        partial = bool(args.only or args.engines or args.quantities != ["r", "s"])
        previous = RUNS.read_text() if RUNS.exists() else ""
        RUNS.write_text(previous + f"{started}  {command}\n")
        if partial or args.heldout:  # drop only the runs being redone
            kept = [x for x in _load_raw(raw_path) if not (x["engine"] in engines and x["instance"] in names
                                                         and x["quantity"] in args.quantities)]
            raw_path.write_text("".join(json.dumps(x) + "\n" for x in kept))
        else:
            raw_path.unlink(missing_ok=True)
        r_values = {x["instance"]: x["lower"] for x in _load_raw(raw_path) if x["quantity"] == "r" and x["exact"]}
        limits = {"auto": args.limit, "pb": args.limit, "sat": args.sat_limit, "ilp:highs": args.ilp_limit,
                  "ilp:cbc": args.ilp_limit}

        def remember(result: dict) -> None:
            if result["quantity"] == "r" and result["exact"]:
                r_values[result["instance"]] = result["lower"]

        if "r" in args.quantities:
            r_tasks = [(name, engine, "r", limits.get(engine, args.other_limit), None, args.repeats)
                       for name in names for engine in engines
                       if load_instance(name).n <= SIZE_LIMIT.get(engine, 10**9)]
            _run_phase(r_tasks, args.workers, raw_path, remember)
        if "s" in args.quantities:
            s_tasks = [(name, engine, "s", limits.get(engine, args.other_limit), r_values[name], args.repeats)
                       for name in names if load_instance(name).n <= RS_MAX_NODES and name in r_values
                       for engine in RS_ENGINES if engine in engines
                       and load_instance(name).n <= SIZE_LIMIT.get(engine, 10**9)]
            _run_phase(s_tasks, args.workers, raw_path)
    REPORT.parent.mkdir(exist_ok=True)
    REPORT.write_text(render(command, started))
    return 0


if __name__ == "__main__":
    sys.exit(main())
