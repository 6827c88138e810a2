"""Summarise bench_rs_encoding.py's JSON lines: per variant, and the slow questions.

    python benchmarks/summarise_rs_encoding.py benchmarks/rs_encoding/tuned.jsonl

"hard" questions are those on which the base model (``sat`` for sat-*,
``pb`` for pb-*) took at least 0.1 s; ratios are base time / variant time
on the same question (> 1: the variant is faster), as a geometric mean.
"""

from __future__ import annotations

import collections
import json
import math
import sys


def gm(xs: list[float]) -> float:
    return math.exp(sum(math.log(max(x, 1e-4)) for x in xs) / len(xs)) if xs else float("nan")


def main() -> None:
    rows = []
    for name in sys.argv[1:]:
        with open(name) as f:
            rows += [json.loads(line) for line in f]
    by: dict[tuple, dict] = collections.defaultdict(dict)
    for r in rows:
        by[(r["graph"], r["r"], r["s"])][r["variant"]] = r
    variants = sorted({r["variant"] for r in rows}, key=lambda v: (not v.startswith("sat"), v))
    print("| variant | questions | unknown | total s | geomean s, holds | geomean s, fails | max s "
          "| ratio vs base, all | hard | ratio vs base, hard |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for v in variants:
        base = "sat" if v.startswith("sat") else "pb"
        qs = [q for q in by.values() if v in q and q[v]["status"] != "skip"]
        rs = [q[v] for q in qs]
        unk = sum(r["status"] == "unknown" for r in rs)
        tot = sum(r["seconds"] for r in rs)
        gh = gm([r["seconds"] for r in rs if r["truth"] == "holds"])
        gf = gm([r["seconds"] for r in rs if r["truth"] == "fails"])
        ratio = [q[base]["seconds"] / max(q[v]["seconds"], 1e-4) for q in qs if base in q]
        hard = [q[base]["seconds"] / max(q[v]["seconds"], 1e-4) for q in qs if base in q and q[base]["seconds"] >= 0.1]
        print(f"| {v} | {len(rs)} | {unk} | {tot:.1f} | {gh:.3f} | {gf:.3f} | {max(r['seconds'] for r in rs):.2f} "
              f"| {gm(ratio):.2f} | {len(hard)} | {gm(hard):.2f} |")
    print()
    print("| graph | r | s | s* | truth | sat s | sat conflicts | sat vars | pb s | pb status | pb conflicts |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for (g, r, s), q in by.items():
        sat, p = q.get("sat"), q.get("pb")
        if sat and p and p["status"] != "skip" and (sat["seconds"] >= 0.1 or p["seconds"] >= 1.0):
            print(f"| {g} | {r} | {s} | {sat['sstar']} | {sat['truth']} | {sat['seconds']:.2f} | {sat['conflicts']} "
                  f"| {sat['vars']} | {p['seconds']:.2f} | {p['status']} | {p['conflicts']} |")


if __name__ == "__main__":
    main()
