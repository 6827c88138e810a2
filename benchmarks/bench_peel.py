"""Benchmark of the peel engine on large random digraphs; writes reports/peel.md.

Run from the repository root::

    python benchmarks/bench_peel.py            # the 200,000-node, 2,000,000-edge row and smaller ones
    python benchmarks/bench_peel.py --quick    # smaller rows only

Each graph gives every node ``m/n`` distinct random in-neighbours. The
leader set is a random 5 % of the nodes. Times are wall-clock seconds of
:func:`robustcheck.api.verify` / :func:`robustcheck.api.optimize` (engine
call plus the front end's certificate re-check), measured once after the
graph is built; "arrays" is the one-off conversion to compressed rows, which
the first engine call on a graph pays and later ones reuse.
"""

from __future__ import annotations

import argparse
import platform
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from robustcheck.api import optimize, verify  # noqa: E402
from robustcheck.engines.peel import arrays  # noqa: E402
from robustcheck.graph import Digraph  # noqa: E402


def random_graph(n: int, in_degree: int, seed: int) -> Digraph:
    """Every node gets ``in_degree`` distinct random in-neighbours other than itself."""
    rng = np.random.default_rng(seed)
    sources = rng.integers(0, n - 1, size=(n, in_degree))
    # shift to skip the node itself, then resample duplicates row by row
    sources += sources >= np.arange(n)[:, None]
    in_neighbors = []
    for i, row in enumerate(sources.tolist()):
        s = set(row)
        while len(s) < in_degree:
            j = int(rng.integers(0, n))
            if j != i:
                s.add(j)
        in_neighbors.append(frozenset(s))
    return Digraph(labels=tuple(range(n)), in_neighbors=tuple(in_neighbors))


def timed(func):
    start = time.perf_counter()
    value = func()
    return value, time.perf_counter() - start


def run_row(n: int, in_degree: int, seed: int) -> list[str]:
    D, build = timed(lambda: random_graph(n, in_degree, seed))
    rng = np.random.default_rng(seed + 1)
    leaders = sorted(rng.choice(n, size=max(1, n // 20), replace=False).tolist())
    _, convert = timed(lambda: arrays(D))
    rows = []
    for prop, params in (("strong", {"r": 1}), ("strong", {"r": 3}), ("tlf", {"F": 0}), ("tlf", {"F": 2})):
        result, seconds = timed(lambda: verify(D, prop, leaders=leaders, engine="peel", **params))
        detail = (f"order of {len(result.certificate['order'])}" if result.verdict.value == "holds"
                  else f"|C| = {len(result.certificate['C'])}")
        rows.append(f"| {n:,} | {D.arc_count:,} | {prop} {params} | {result.verdict.value} ({detail}) "
                    f"| {seconds:.2f} |")
    L = D.indices(leaders)
    for quantity in ("strong_r", "tlf_F"):
        bound, seconds = timed(lambda: optimize(D, quantity, engine="peel", leaders=L))
        rows.append(f"| {n:,} | {D.arc_count:,} | {quantity} | {bound.value} | {seconds:.2f} |")
    rows.append(f"| {n:,} | {D.arc_count:,} | (graph build / arrays) | — | {build:.2f} / {convert:.2f} |")
    return rows


def circulant_row(n: int, k: int) -> list[str]:
    """C_n(1..k) with the k leaders 0..k-1 and r = k: the peel frees one node at a time,
    a cascade n - k deep (the worst case for round-based peeling, linear here)."""
    in_neighbors = tuple(frozenset((i - a) % n for a in range(1, k + 1)) for i in range(n))
    D = Digraph(labels=tuple(range(n)), in_neighbors=in_neighbors)
    leaders = list(range(k))
    arrays(D)
    rows = []
    for prop, params in (("strong", {"r": k}), ("tlf", {"F": (k - 1) // 2})):
        result, seconds = timed(lambda: verify(D, prop, leaders=leaders, engine="peel", **params))
        rows.append(f"| {n:,} (C_n(1..{k})) | {D.arc_count:,} | {prop} {params} | {result.verdict.value} | {seconds:.2f} |")
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="skip the 200,000-node row")
    parser.add_argument("--output", default=str(ROOT / "reports" / "peel.md"))
    args = parser.parse_args()
    sizes = [(2_000, 10), (20_000, 10)] + ([] if args.quick else [(200_000, 10)])
    lines = [
        "# peel engine benchmark",
        "",
        f"Machine: {platform.processor() or platform.machine()}, Python {platform.python_version()}. "
        "Command: `python benchmarks/bench_peel.py`.",
        "Random digraphs, every node with 10 random in-neighbours; leaders a random 5 %. "
        "Last rows: a circulant whose peel is one long cascade.",
        "Seconds are wall-clock for one `verify`/`optimize` call (engine + certificate re-check).",
        "",
        "| n | arcs | question | answer | seconds |",
        "|---|---|---|---|---|",
    ]
    for n, degree in sizes:
        lines += run_row(n, degree, seed=n)
        print("\n".join(lines[-7:]), file=sys.stderr)
    lines += circulant_row(20_000 if args.quick else 200_000, 10)
    print("\n".join(lines[-2:]), file=sys.stderr)
    Path(args.output).write_text("\n".join(lines) + "\n")
    print(f"wrote {args.output}", file=sys.stderr)


if __name__ == "__main__":
    main()
