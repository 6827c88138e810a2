"""Summarise bench_rs_encoding.py's JSON lines: per variant, and the slow questions.

    python benchmarks/summarise_rs_encoding.py benchmarks/rs_encoding/tuned.jsonl

"hard" questions are those on which the base model (``sat`` for sat-*,
``pb`` for pb-*, ``exhaustive`` for the whole engines: portfolio-* and
exhaustive) took at least 0.1 s; ratios are base time / variant time
on the same question (> 1: the variant is faster), as a geometric mean.
"<= 5x exh." counts the questions a variant answered within 5 times the
exhaustive engine's time (or within 0.05 s, below which timings are noise).
"""

from __future__ import annotations

import collections
import json
import math
import sys


def gm(xs: list[float]) -> float:
    return math.exp(sum(math.log(max(x, 1e-4)) for x in xs) / len(xs)) if xs else float("nan")


def kind(variant: str) -> int:
    """0: a SAT model variant, 1: a pb model variant, 2: a whole engine (portfolio-*, exhaustive)."""
    return 0 if variant.startswith("sat") else 1 if variant.startswith("pb") else 2


def main() -> None:
    rows = []
    for name in sys.argv[1:]:
        with open(name) as f:
            rows += [json.loads(line) for line in f]
    by: dict[tuple, dict] = collections.defaultdict(dict)
    for r in rows:
        by[(r["graph"], r["r"], r["s"])][r["variant"]] = r
    variants = sorted({r["variant"] for r in rows}, key=lambda v: (kind(v), v))
    exhaustive = "exhaustive" if "exhaustive" in variants else "exhaustive-truth"
    print("| variant | questions | unknown | total s | geomean s, holds | geomean s, fails | max s "
          "| ratio vs base, all | hard | ratio vs base, hard | <= 5x exh. |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for v in variants:
        base = ("sat", "pb", exhaustive)[kind(v)]
        qs = [q for q in by.values() if v in q and q[v]["status"] != "skip"]
        rs = [q[v] for q in qs]
        unk = sum(r["status"] == "unknown" for r in rs)
        tot = sum(r["seconds"] for r in rs)
        gh = gm([r["seconds"] for r in rs if r["truth"] == "holds"])
        gf = gm([r["seconds"] for r in rs if r["truth"] == "fails"])
        ratio = [q[base]["seconds"] / max(q[v]["seconds"], 1e-4) for q in qs if base in q]
        hard = [q[base]["seconds"] / max(q[v]["seconds"], 1e-4) for q in qs if base in q and q[base]["seconds"] >= 0.1]
        exh = [q for q in qs if exhaustive in q]
        within = sum(q[v]["status"] != "unknown"
                     and q[v]["seconds"] <= max(5 * q[exhaustive]["seconds"], 0.05) for q in exh)
        print(f"| {v} | {len(rs)} | {unk} | {tot:.1f} | {gh:.3f} | {gf:.3f} | {max(r['seconds'] for r in rs):.2f} "
              f"| {gm(ratio):.2f} | {len(hard)} | {gm(hard):.2f} | {f'{within}/{len(exh)}' if exh else '-'} |")
    engines = [v for v in variants if kind(v) == 2]
    if engines:
        print()
        print("| (s-1)/n | questions | " + " | ".join(f"{v} geomean s (max)" for v in engines) + " |")
        print("|---|---|" + "---|" * len(engines))
        buckets: dict[str, list[dict]] = collections.defaultdict(list)
        for q in by.values():
            if all(v in q for v in engines):
                x = (q[engines[0]]["s"] - 1) / q[engines[0]]["n"]
                buckets["< 0.3" if x < 0.3 else "0.3–0.8" if x < 0.8 else ">= 0.8"].append(q)
        for name in ("< 0.3", "0.3–0.8", ">= 0.8"):
            qs = buckets.get(name, [])
            if qs:
                cells = [f"{gm([q[v]['seconds'] for q in qs]):.3f} ({max(q[v]['seconds'] for q in qs):.2f})"
                         for v in engines]
                print(f"| {name} | {len(qs)} | " + " | ".join(cells) + " |")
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
