"""Write the seeded benchmark suite to instances/bench/ (the files are committed).

``python benchmarks/make_instances.py [--force]``

Files already there are never rewritten (``--force`` replaces them): each
is compared with what the generator makes now, and a file whose graph
(labels, arcs, direction) or attributes differ is an error. The files of the
first suite differ from a fresh write only in the XML declaration line that
the GraphML writer of the time added, so they are kept byte for byte.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import networkx as nx

from robustcheck import families
from robustcheck.families import circulant
from robustcheck.graph import Digraph
from robustcheck.io import load_graph, write_graph

__all__ = ["suite"]

OUT = ROOT / "instances" / "bench"
SEED = 20260513


def gnp(n: int, p: float, seed: int) -> Digraph:
    """Directed G(n, p): every ordered pair is an arc with probability p (labels 0..n-1)."""
    return families.random_digraph(n, p, seed, first=0)


def k_in(n: int, k: int, seed: int) -> Digraph:
    """Every node receives from k distinct other nodes chosen uniformly (labels 0..n-1)."""
    return families.random_k_in(n, k, seed, first=0)


def geometric(n: int, radius: float, seed: int) -> Digraph:
    """Undirected random geometric graph in the unit square."""
    return Digraph.from_networkx(nx.random_geometric_graph(n, radius, seed=seed))


def suite() -> dict[str, tuple[Digraph, dict]]:
    """name -> (graph, attributes describing how it was made)."""
    out: dict[str, tuple[Digraph, dict]] = {}
    for n in (10, 12, 14):  # small, so the naive 3^n baseline can run
        out[f"gnp_n{n}_p50"] = gnp(n, 0.5, SEED + n), {"family": "gnp", "n": n, "p": 0.5, "seed": SEED + n}
    for n in (20, 30, 40, 50, 60):
        for p in (0.3, 0.5):
            seed = SEED + 100 * n + int(100 * p)
            out[f"gnp_n{n}_p{int(100 * p)}"] = gnp(n, p, seed), {"family": "gnp", "n": n, "p": p, "seed": seed}
    for n, k in ((30, 15), (40, 20), (50, 20), (60, 30)):
        out[f"circulant_n{n}_k{k}"] = circulant(n, k), {"family": "circulant", "n": n, "k": k}
    for n, k in ((20, 6), (30, 8), (40, 10), (60, 12)):
        seed = SEED + 7 * n + k
        out[f"kin_n{n}_k{k}"] = k_in(n, k, seed), {"family": "k-in", "n": n, "k": k, "seed": seed}
    for n, radius in ((20, 0.45), (30, 0.4), (40, 0.35), (60, 0.3)):
        seed = SEED + 11 * n
        out[f"rgg_n{n}_r{int(100 * radius)}"] = geometric(n, radius, seed), {
            "family": "geometric (undirected)", "n": n, "radius": radius, "seed": seed}
    # Added for issue 11: a second seed per (n, p), odd-n circulants (C_21(1..10) is the issue's
    # measure example, C_45(1..20) its MILP-versus-SAT case) and an undirected circulant.
    for n in (20, 30, 40, 50, 60):
        for p in (0.3, 0.5):
            seed = SEED + 100_000 + 100 * n + int(100 * p)
            out[f"gnp_n{n}_p{int(100 * p)}_s2"] = gnp(n, p, seed), {"family": "gnp", "n": n, "p": p, "seed": seed}
    for n, k in ((21, 10), (35, 15), (45, 20), (55, 25)):
        out[f"circulant_n{n}_k{k}"] = circulant(n, k), {"family": "circulant", "n": n, "k": k}
    out["ucirculant_n41_k10"] = circulant(41, 10, undirected=True), {"family": "circulant (undirected)", "n": 41,
                                                                     "k": 10}
    return out


def _same(a, b) -> bool:
    return (a.digraph.labels, a.digraph.in_neighbors, a.digraph.directed, a.attributes) == (
        b.digraph.labels, b.digraph.in_neighbors, b.digraph.directed, b.attributes)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--force", action="store_true", help="replace existing instance files that differ")
    args = parser.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    written, same, differ = [], [], []
    with tempfile.TemporaryDirectory() as scratch:
        for name, (D, attributes) in suite().items():
            path = OUT / f"{name}.graphml"
            if not path.exists():
                write_graph(D, path, attributes=attributes)
                written.append(name)
                continue
            fresh = Path(scratch) / path.name
            write_graph(D, fresh, attributes=attributes)
            if fresh.read_bytes() == path.read_bytes() or _same(load_graph(fresh), load_graph(path)):
                same.append(name)
            elif args.force:
                write_graph(D, path, attributes=attributes, overwrite=True)
                written.append(name)
            else:
                differ.append(name)
    print(f"{len(written)} written, {len(same)} kept unchanged (the same graph and attributes)", file=sys.stderr)
    if differ:
        print("differ from what the generator makes now (use --force to replace): " + ", ".join(differ), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
