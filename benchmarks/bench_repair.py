"""Benchmark of ``robustcheck repair``; writes reports/repair.md.

Run from the repository root (each exact row stops at its time limit, so
the whole run takes up to about half an hour on 2 cores)::

    nice -n 5 python benchmarks/bench_repair.py                 # every section
    nice -n 5 python benchmarks/bench_repair.py --only gnp20    # one section (see SECTIONS)
    nice -n 5 python benchmarks/bench_repair.py --only gnp --n 25 --seeds 1-5 --output /tmp/g25.md

Sections:

* **circulant**: directed C_n(1..k) and undirected C_n(±1..±k), repaired to
  r(D) + 1 (robustcheck.families, labels 1..n);
* **gnp20**, **gnp30**: seeded G(n, 0.3) (robustcheck.families.random_digraph,
  seeds 1..10 and 1..5) repaired to r(D) + 1 and r(D) + 2; targets: r(D) + 1
  in <= 10 s (n = 20) and <= 60 s (n = 30);
* **gnp**: G(n, 0.3) for the ``--n`` and ``--seeds`` given (seeds the
  tuning never saw: a speed claim holds only on instances nobody tuned on);
* **paper**: instances/paper/example_n10_k7.graphml (leaders 1, 4, 5) to
  strong (2F+1)-robustness and TLF robustness w.r.t. smaller leader sets,
  with arcs only and with the leader/arc mix;
* **medium**: strong/TLF on G(20..40, p): the greedy against the two exact
  searches;
* **large**: the greedy strong/TLF repair on 200,000 nodes with 10 random
  in-neighbours each and a random 5 % of leaders, built as
  benchmarks/bench_peel.py builds them; target <= 10 s.

Columns: seconds = the whole :func:`robustcheck.repair` call (wall clock,
including the verdict on the original graph and the final re-verification);
master and oracle = the time inside them; the gap is upper - lower.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from robustcheck.api import optimize
from robustcheck.families import circulant, random_digraph
from robustcheck.io import load_graph
from robustcheck.repair import repair

LIMIT = 60.0


def _n(value) -> str:
    if value is None:
        return "—"
    return f"{value:g}" if isinstance(value, float) else str(value)


def pair_header() -> list[str]:
    return ["| instance | r(D) | target | status | arcs added | lower..upper (gap) | seconds | master s | "
            "oracle calls / s | iterations / cuts | final check s |",
            "|---|---|---|---|---|---|---|---|---|---|---|"]


#: (section, level above r(D), fix, seconds) of every pair row, for the targets summary.
PAIR_RESULTS: list[tuple[str, int, object, float]] = []
#: (question, fix, seconds) of every large row.
LARGE_RESULTS: list[tuple[str, object, float]] = []


def pair_row(tag: str, D, r0: int, r: int, limit: float, section: str = "") -> str:
    started = time.perf_counter()
    fix = repair(D, "r-robust", r=r, time_limit=limit, undirected=False)  # arcs, also on C_n(±1..±k)
    seconds = time.perf_counter() - started
    st = fix.stats
    gap = "—" if fix.upper is None else f"{_n(fix.lower)}..{_n(fix.upper)} ({_n(fix.upper - fix.lower)})"
    row = (f"| {tag} | {r0} | {r} | {fix.status} | {_n(None if fix.arcs is None else len(fix.arcs))} | {gap} | "
           f"{seconds:.2f} | {st.get('master seconds', 0):.2f} | {st.get('oracle calls', 0)} / "
           f"{st.get('oracle seconds', 0):.2f} | {st.get('iterations', 0)} / {st.get('cuts', 0)} | "
           f"{st.get('after seconds', 0):.2f} |")
    print(row, file=sys.stderr, flush=True)
    PAIR_RESULTS.append((section, r - r0, fix, seconds))
    return row


def section_circulant(limit: float) -> list[str]:
    lines = ["## k-circulants to one level above their robustness", "",
             f"`repair(D, 'r-robust', r=r(D)+1, time_limit={limit:g})`; C_n(1..k) directed, C_n(±1..±k) undirected.",
             ""] + pair_header()
    for n, k, undirected in [(10, 3, False), (12, 4, False), (15, 5, False), (16, 6, False), (20, 6, False),
                             (12, 2, True), (16, 3, True), (20, 4, True)]:
        D = circulant(n, k, undirected=undirected)
        r0 = optimize(D, "r").value
        if r0 + 1 > (n + 1) // 2:
            continue
        lines.append(pair_row(f"C_{n}({'±' if undirected else ''}1..{'±' if undirected else ''}{k})", D, r0, r0 + 1,
                              limit, "circulant"))
    return lines + [""]


def section_gnp(n: int, seeds: list[int], limit: float, section: str = "") -> list[str]:
    section = section or f"gnp{n}"
    lines = [f"## G({n}, 0.3) to r(D)+1 and r(D)+2" + ("" if section == f"gnp{n}" else f", seeds {_ranges(seeds)}"), "",
             f"`repair(random_digraph({n}, 0.3, seed), 'r-robust', r=r(D)+k, time_limit={limit:g})`, every missing "
             "arc allowed at cost 1.", ""] + pair_header()
    for up in (1, 2):
        for seed in seeds:
            D = random_digraph(n, 0.3, seed)
            r0 = optimize(D, "r").value
            if r0 + up > (n + 1) // 2:
                continue
            lines.append(pair_row(f"G({n},0.3) seed {seed}", D, r0, r0 + up, limit, section))
    return lines + [""]


def _ranges(seeds: list[int]) -> str:
    return f"{seeds[0]}..{seeds[-1]}" if seeds == list(range(seeds[0], seeds[-1] + 1)) else ", ".join(map(str, seeds))


def section_paper(limit: float) -> list[str]:
    path = ROOT / "instances" / "paper" / "example_n10_k7.graphml"
    D = load_graph(path).digraph
    lines = ["## The paper's example (instances/paper/example_n10_k7.graphml, leaders 1, 4, 5)", "",
             "Strong (2F+1)-robustness and TLF robustness w.r.t. the paper's leaders and smaller sets; with "
             "arcs only, then with new leaders allowed at a cost each (the leader/arc mix).", "",
             "| question | status | arcs added | leaders added | cost | lower | seconds | method / reason |",
             "|---|---|---|---|---|---|---|---|"]
    questions = []
    for F in (0, 1, 2):
        for L in ([1, 4, 5], [1, 4], [1]):
            questions.append(("strong", {"r": 2 * F + 1}, L, None))
    for F in (1, 2):
        for L in ([1, 4, 5], [1, 4]):
            questions.append(("tlf", {"F": F}, L, None))
    questions += [("strong", {"r": 5}, [3, 5, 7, 9, 10], None), ("tlf", {"F": 3}, [1, 4, 5, 6], None),
                  ("strong", {"r": 5}, [1, 4, 5], 3.0), ("strong", {"r": 5}, [1, 4], 3.0),
                  ("strong", {"r": 5}, [1, 4], 1.0), ("strong", {"r": 3}, [1], 2.0), ("tlf", {"F": 2}, [1, 4], 3.0)]
    for name, params, L, leader_cost in questions:
        started = time.perf_counter()
        fix = repair(D, name, leaders=L, time_limit=limit, leader_cost=leader_cost, **params)
        seconds = time.perf_counter() - started
        question = (f"{name} {', '.join(f'{k}={v}' for k, v in params.items())}, L = {{{', '.join(map(str, L))}}}"
                    + ("" if leader_cost is None else f", leader cost {leader_cost:g}"))
        note = fix.reason if fix.status == "impossible" else fix.method
        row = (f"| {question} | {fix.status} | {_n(None if fix.arcs is None else len(fix.arcs))} | "
               f"{'{' + ', '.join(map(str, fix.leaders_added)) + '}' if fix.leaders_added else '—'} | {_n(fix.cost)} "
               f"| {_n(fix.lower)} | {seconds:.2f} | {note} |")
        print(row, file=sys.stderr, flush=True)
        lines.append(row)
    return lines + [""]


def section_medium(limit: float) -> list[str]:
    """Greedy against the exact searches on mid-size graphs (how far the greedy is from the optimum)."""
    import numpy as np

    lines = ["## Strong/TLF: greedy against the exact searches on mid-size graphs", "",
             f"`random_digraph(n, p, seed)` (labels 0..n-1), leaders a seeded random max(3, n/8); exact = the "
             f"counterexample-guided search (SAT master, peel oracle, the default up to 40 followers), order = the "
             f"order MILP (HiGHS); time limit {limit:g} s each.", "",
             "| instance | question | greedy (lower) | greedy s | exact: status, cost | exact s | order MILP: status, "
             "cost (lower) | order s |", "|---|---|---|---|---|---|---|---|"]
    for n, p, seed in [(20, 0.2, 1), (20, 0.3, 2), (30, 0.15, 3), (30, 0.2, 4), (40, 0.1, 5), (40, 0.15, 6)]:
        D = random_digraph(n, p, seed, first=0)
        rng = np.random.default_rng(seed)
        L = sorted(rng.choice(n, size=max(3, n // 8), replace=False).tolist())
        for name, params in (("strong", {"r": 3}), ("tlf", {"F": 1})):
            cells = []
            for method in ("greedy", "exact", "order"):
                started = time.perf_counter()
                fix = repair(D, name, leaders=L, method=method, time_limit=limit, **params)
                cells.append((fix, time.perf_counter() - started))
            (g, gs), (e, es), (o, os_) = cells
            row = (f"| G({n},{p}) seed {seed}, |L| = {len(L)} | {name} "
                   f"{', '.join(f'{k}={v}' for k, v in params.items())} | {_n(g.cost)} ({_n(g.lower)}) | {gs:.2f} | "
                   f"{e.status}, {_n(e.cost)} | {es:.2f} | {o.status}, {_n(o.cost)} ({_n(o.lower)}) | {os_:.2f} |")
            print(row, file=sys.stderr, flush=True)
            lines.append(row)
    return lines + [""]


def section_large(n: int) -> list[str]:
    import numpy as np
    from bench_peel import random_graph

    started = time.perf_counter()
    D = random_graph(n, 10, seed=n)
    build = time.perf_counter() - started
    rng = np.random.default_rng(n + 1)
    L = sorted(rng.choice(n, size=max(1, n // 20), replace=False).tolist())
    lines = [f"## Greedy strong/TLF repair on {n:,} nodes", "",
             f"{n:,} nodes, 10 random in-neighbours each ({D.arc_count:,} arcs), leaders a random 5 % "
             f"({len(L):,}); every missing arc allowed at cost 1 (graph build {build:.2f} s, not counted). "
             "`repair(D, name, leaders=L)` picks the greedy above 40 followers; its lower bound is the packing "
             "of disjoint counterexamples.", "",
             "| question | status | arcs added | lower | gap | seconds | before s | greedy s | bound s | after s |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for name, params in (("strong", {"r": 3}), ("strong", {"r": 4}), ("strong", {"r": 5}), ("tlf", {"F": 2}),
                         ("tlf", {"F": 3})):
        started = time.perf_counter()
        fix = repair(D, name, leaders=L, **params)
        seconds = time.perf_counter() - started
        st = fix.stats
        row = (f"| {name} {', '.join(f'{k}={v}' for k, v in params.items())} | {fix.status} | "
               f"{_n(len(fix.arcs or []))} | {_n(fix.lower)} | {_n(fix.upper - fix.lower)} | {seconds:.2f} | "
               f"{st.get('before seconds', 0):.2f} | {st.get('greedy seconds', 0):.2f} | "
               f"{st.get('bound seconds', 0):.2f} | {st.get('after seconds', 0):.2f} |")
        print(row, file=sys.stderr, flush=True)
        lines.append(row)
        LARGE_RESULTS.append((f"{name} {params}", fix, seconds))
    return lines + [""]


def targets() -> list[str]:
    """The issue's targets against the rows just measured."""
    lines = ["## Targets", ""]
    goals = [("gnp20", "G(20, 0.3)", 10.0), ("gnp20", "G(20, 0.3)", 60.0), ("gnp30", "G(30, 0.3)", 60.0)]
    goals += [(name, f"G({name[3:].split()[0]}, 0.3) {name.split(' ', 1)[1]}", 60.0)
              for name in dict.fromkeys(sec_name for sec_name, *_ in PAIR_RESULTS) if " seeds " in name]
    for section, label, goal in goals:
        rows = [(fix, sec) for sec_name, up, fix, sec in PAIR_RESULTS if sec_name == section and up == 1]
        if not rows:
            continue
        met = [sec for fix, sec in rows if fix.status == "optimal" and sec <= goal]
        missed = [(fix, sec) for fix, sec in rows if not (fix.status == "optimal" and sec <= goal)]
        line = (f"* Exact repair of {label} to r(D)+1 in <= {goal:g} s: **{len(met)} of {len(rows)}** seeds "
                f"(slowest of those {max(met, default=0):.2f} s).")
        for fix, sec in missed:
            st = fix.stats
            share = 100 * st.get("master seconds", 0) / sec if sec else 0
            line += (f" Missed: {fix.status} after {sec:.1f} s with {fix.lower:g} <= cost <= {fix.upper:g} "
                     f"({share:.0f} % of the time in the master, {st.get('oracle seconds', 0):.1f} s in "
                     f"{st.get('oracle calls', 0)} oracle calls).")
        lines.append(line)
    if LARGE_RESULTS:
        worst = max(sec for _, _, sec in LARGE_RESULTS)
        within = sum(1 for _, _, sec in LARGE_RESULTS if sec <= 10.0)
        lines.append(f"* Greedy strong/TLF repair on 200,000 nodes in <= 10 s: **{within} of {len(LARGE_RESULTS)}** "
                     f"questions (slowest {worst:.2f} s, whole call including the verdict on the original graph "
                     "and the re-check of the repaired graph's order certificate).")
    return lines + [""]


NOTES = """## Where the time goes

* Trivial +1 rows (1-2 arcs) are settled in one master solve by the degree cuts; their time is the
  verdict on the original graph and the final exhaustive re-verification (n = 20).
* The hard rows (target r close to the minimum in-degree: G(20,0.3) seed 9 to 5, G(30,0.3) seed 5 to 6,
  most +2 rows) still end at the limit. With the counts the master spends about half the time it did;
  the SAT answers at the proved bound (a model of cost k) take seconds as well as the UNSAT proofs.
  The oracle (one SAT decision per call, with the completion's drop pass asking it once per chosen
  arc) was 30-80 % of these rows under load; since the warm oracle (robustcheck.repair.oracle) it is
  3-5 % of G(20,0.3) seed 9 and about a third of G(30,0.3) seed 5, and the master is the larger part.
* Measured before issue 22: seed 9 to 5 with a 900 s limit ends at 12..18 (905 s in the master,
  870 cuts): the optimum may need far more cuts than 60 s allows, whatever the master.
* Circulants: rotations (and reflections) are used for orbit cuts and lex-leader constraints
  (robustcheck.repair.pairs, *Symmetry*).
* 200,000 nodes: the greedy itself is 1-3 s; the rest is the peel of the original graph, the
  definitions' re-check of the counterexample and of the repaired graph's order certificate. The
  packing lower bound is 1 there (the largest counterexample holds ~94 % of the nodes).
"""

SECTIONS = ("circulant", "gnp20", "gnp30", "gnp", "paper", "medium", "large")


def seed_list(text: str) -> list[int]:
    """``1-5,9`` -> [1, 2, 3, 4, 5, 9]."""
    seeds: list[int] = []
    for part in text.split(","):
        low, _, high = part.partition("-")
        seeds += list(range(int(low), int(high or low) + 1))
    return seeds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", choices=SECTIONS, action="append", help="run only these sections")
    parser.add_argument("--limit", type=float, default=LIMIT, help="time limit of each exact row (default 60 s)")
    parser.add_argument("--circulant-limit", type=float, default=120.0,
                        help="time limit of each circulant row (default 120 s)")
    parser.add_argument("--n", type=int, action="append", help="section gnp: the sizes (repeatable)")
    parser.add_argument("--seeds", default="11-20", help="section gnp: seeds as 11-20,25 (default 11-20)")
    parser.add_argument("--output", default=str(ROOT / "reports" / "repair.md"))
    args = parser.parse_args()
    chosen = args.only or list(SECTIONS)
    lines = ["# repair benchmark", "",
             f"Machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores (shared), Python "
             f"{platform.python_version()}. Command: `nice -n 5 python benchmarks/bench_repair.py`. Times are "
             "wall-clock seconds on a machine shared with other jobs.", ""]
    if "circulant" in chosen:
        lines += section_circulant(args.circulant_limit)
    if "gnp20" in chosen:
        lines += section_gnp(20, list(range(1, 11)), args.limit)
    if "gnp30" in chosen:
        lines += section_gnp(30, list(range(1, 6)), args.limit)
    if "gnp" in chosen:
        for n in args.n or [20]:
            lines += section_gnp(n, seed_list(args.seeds), args.limit, f"gnp{n} seeds {args.seeds}")
    if "paper" in chosen:
        lines += section_paper(args.limit)
    if "medium" in chosen:
        lines += section_medium(min(args.limit, 30.0))
    if "large" in chosen:
        lines += section_large(200_000)
    lines[4:4] = targets() + NOTES.splitlines() + [""]
    Path(args.output).write_text("\n".join(lines) + "\n")
    print(f"wrote {args.output}", file=sys.stderr)


if __name__ == "__main__":
    main()
