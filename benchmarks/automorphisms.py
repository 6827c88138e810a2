"""Which graphs have a symmetry left to break? Colour refinement on the bench graphs and the class seeds.

``python benchmarks/automorphisms.py [--class-rows benchmarks/class/*.jsonl]``

Colour refinement (1-dimensional Weisfeiler-Leman on a digraph): every node starts with one colour;
each round a node's new colour is its old one with the multisets of its in-neighbours' and
out-neighbours' colours; stop when the number of colours stops growing. An automorphism maps each
node to one of the same final colour, so a *discrete* result (n colours) proves that the only
automorphism is the identity: no symmetry break beyond the swap of S1 and S2 can apply. Fewer
colours prove nothing either way (a circulant keeps one colour, and it has n rotations).

Prints one line per bench graph (instances/bench) and a count over the seeds of the class
benchmark's raw rows (directed G(50, 0.5), ``families.random_digraph(50, 0.5, seed, first=0)``).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from robustcheck import families
from robustcheck.graph import Digraph
from robustcheck.io import load_graph

__all__ = ["colour_classes", "main"]


def colour_classes(D: Digraph) -> int:
    """The number of colours when colour refinement on in- and out-neighbours is stable."""
    out: list[list[int]] = [[] for _ in range(D.n)]
    for i, ins in enumerate(D.in_neighbors):
        for j in ins:
            out[j].append(i)
    colour = [0] * D.n
    classes = 1
    while True:
        signature = [(colour[i], tuple(sorted(colour[j] for j in D.in_neighbors[i])),
                      tuple(sorted(colour[j] for j in out[i]))) for i in range(D.n)]
        names = {s: k for k, s in enumerate(sorted(set(signature)))}
        colour = [names[s] for s in signature]
        if len(names) == classes:
            return classes
        classes = len(names)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bench", type=Path, default=ROOT / "instances" / "bench")
    ap.add_argument("--class-rows", type=Path, nargs="*",
                    default=sorted((ROOT / "benchmarks" / "class").glob("gnp_n50_p50_master*.jsonl")))
    args = ap.parse_args()
    print("| graph | n | colours | automorphism group |")
    print("|---|---:|---:|---|")
    for path in sorted(args.bench.glob("*.graphml")):
        D = load_graph(path).digraph
        classes = colour_classes(D)
        verdict = "trivial (proved)" if classes == D.n else "not decided by refinement"
        print(f"| {path.stem} | {D.n} | {classes} | {verdict} |")
    seeds = [json.loads(line)["seed"] for rows in args.class_rows for line in rows.read_text().splitlines() if line]
    trivial = sum(colour_classes(families.random_digraph(50, 0.5, int(seed), first=0)) == 50 for seed in seeds)
    print(f"\nclass seeds (directed G(50, 0.5)): {len(seeds)}, with a trivial automorphism group (proved): {trivial}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
