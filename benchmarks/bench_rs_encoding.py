"""Why are the (r,s) models slow? Per-question timings of encoding variants (issue 22).

Run from the repository root::

    python benchmarks/bench_rs_encoding.py --seeds 1 2 3 --limit 5 --out benchmarks/rs_encoding/tuned.jsonl
    python benchmarks/bench_rs_encoding.py --seeds 101 102 --limit 5 --out benchmarks/rs_encoding/heldout.jsonl
    python benchmarks/bench_rs_encoding.py --s-star instances/bench/kin_n30_k8.graphml --limit 60

For each seed it draws graphs (n = 14..20): G(n, p) directed and undirected,
sparse and dense, and a circulant with shuffled labels. For every r in
1..r(D)+1 it asks "(r, s)-robust?" at s = s*(r) (the answer is holds: an
UNSAT proof) and s = s*(r)+1 (fails: a SAT model), truth from the exhaustive
engine, of each variant:

* ``sat``: the engine's :class:`RSFormula` (CaDiCaL, totalizer over the X variables);
* ``sat-seq``: the same clauses, but |X1| + |X2| <= s-1 as a sequential counter
  (pysat ``CardEnc.atmost``) for the one bound asked;
* ``sat-xdef``: X_{k,i} also implies "i in S_k and >= r outside in-neighbours"
  (X defined both ways, so the solver cannot count a node spuriously);
* ``sat-card``: the implied bound |S_k| >= δ_min(S-candidates) - r + 2: a stuck
  member has >= d_i - r + 1 in-neighbours inside S_k, so |S_k| >= δ - r + 2;
* ``sat-nosym``: without the S1/S2 symmetry break (its value);
* ``sat-max``: maximality at level r-1: a node outside S1 ∪ S2 has >= r
  in-neighbours outside S1 and >= r outside S2 (adding a node with at most
  r-1 outside in-neighbours to S_k lowers its members' outside counts, so
  |X_{S_k}^r| cannot grow and the pair stays a counterexample);
* ``pb``: the engine's :class:`RSModel` (Exact); ``pb-card``: with the bound above;
  ``pb-size``: the |S1| <= |S2| symmetry break instead of "first";
  ``pb-xdef``: a counted node has >= r outside in-neighbours (as ``sat-xdef``);
  ``sat-nobound`` / ``pb-nobound``: a diagnostic, the engine's model
  without the bound |X1| + |X2| <= s-1 (not checked against the truth);
  ``pb-max``: the model's own ``maximality`` option (the constraint above);
* ``sat-implied``: the engine's formula with its ``implied_size`` option
  (a stuck member i of S_k forces |S_k| >= d_i - r + 2, and stuck members
  i of S1, j of S2 need (d_i - r + 2) + (d_j - r + 2) <= n);
  ``pb-implied``: the same bounds as the pb model's ``implied_size`` option;
* whole engines, through their deciders: ``exhaustive`` (``exhaustive-truth``:
  the time of the truth's own :func:`exhaustive.min_pair_rs` call, which is
  all the exhaustive decider does, for both questions at that r); the portfolio with
  its (r,s) routing (``portfolio.RS_SAT_ONLY``) set per variant:
  ``portfolio-race`` (every open question raced, pb against sat),
  ``portfolio-mid`` (bounds with 0.3 <= (s-1)/n < 0.8 go on with SAT alone),
  ``portfolio-sat`` (every (r,s) question with s >= 2 goes on with SAT alone).

Any variant may end in ``-nolex``: the same with the lex-leader constraints
of circulants off (robustcheck/engines/symmetry.py); so may an ``--s-star``
configuration (``sat-fresh-nolex``). ``sat-bitsN`` (and ``pb-bitsN``) is the
engine's model with the lex-leader comparisons cut after N bits. ``--circulants K`` draws K shuffled
circulants per seed (n in the ``--n`` range) instead of the mixed graphs.

Every SAT/fails answer's pair is re-checked with rs_value and the
reachability condition; a wrong answer aborts the run. Times are
wall-clock seconds of one solve (model building included).
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import json
import random
import sys
import time
from typing import Any

from robustcheck.engines import exhaustive, pb, portfolio, symmetry
from robustcheck.engines.base import Deadline
from robustcheck.engines.sat import pairs
from robustcheck.engines.solvers import solve_sat
from robustcheck.families import circulant, random_digraph
from robustcheck.graph import Digraph
from robustcheck.pairs import rs_value
from robustcheck.properties import RSRobust


def shuffled(D: Digraph, seed: int) -> Digraph:
    perm = list(range(D.n))
    random.Random(seed).shuffle(perm)
    ins: list[list[int]] = [[] for _ in range(D.n)]
    for i in range(D.n):
        ins[perm[i]] = [perm[j] for j in D.in_neighbors[i]]
    return Digraph.from_in_neighbors(ins, directed=D.directed)


def graphs(seed: int, lo: int = 14, hi: int = 18) -> list[tuple[str, Digraph]]:
    rng = random.Random(seed)
    out = []
    for kind, p, und in (("und-sparse", 0.3, True), ("und-dense", 0.6, True),
                         ("dir-sparse", 0.35, False), ("dir-dense", 0.65, False)):
        n = rng.randint(lo, hi)
        out.append((f"{kind} n={n} s{seed}", random_digraph(n, p, seed * 100 + n, undirected=und)))
    n = rng.randint(lo, hi)
    k = rng.randint(2, n // 3)
    und = rng.random() < 0.5
    out.append((f"circ{'U' if und else 'D'} C{n}({k}) s{seed}", shuffled(circulant(n, k, undirected=und), seed)))
    return out


def circulant_graphs(seed: int, lo: int, hi: int, count: int) -> list[tuple[str, Digraph]]:
    """``--circulants``: ``count`` circulants per seed, n in lo..hi, directed or undirected, k drawn
    from 2..n/2 (directed) or 2..n/4 (undirected), labels shuffled."""
    rng = random.Random(seed * 7919)
    out = []
    for _ in range(count):
        n = rng.randint(lo, hi)
        und = rng.random() < 0.5
        k = rng.randint(2, max(2, n // 4 if und else n // 2))
        out.append((f"circ{'U' if und else 'D'} C{n}({k}) s{seed}", shuffled(circulant(n, k, undirected=und), seed)))
    return out


@contextlib.contextmanager
def lex(on: bool):
    """The lex-leader constraints of circulants (robustcheck/engines/symmetry.py) on or off, for every
    model built inside (both engines read ``symmetry.LEX_MAX_NODES`` when they build one)."""
    saved = symmetry.LEX_MAX_NODES
    symmetry.LEX_MAX_NODES = saved if on else 0
    try:
        yield
    finally:
        symmetry.LEX_MAX_NODES = saved


@contextlib.contextmanager
def lex_bits(bits: int | None):
    """``symmetry.LEX_BITS`` set to ``bits`` (None: left as it is) for the models built inside."""
    saved = symmetry.LEX_BITS
    symmetry.LEX_BITS = saved if bits is None else bits
    try:
        yield
    finally:
        symmetry.LEX_BITS = saved


def ok_pair(D: Digraph, r: int, s: int, S1: frozenset[int], S2: frozenset[int]) -> bool:
    """(S1, S2) is a counterexample to (r, s)-robustness."""
    value = rs_value(D, r, S1, S2)  # None: not a pair, or a side fully r-reachable (robustcheck.pairs)
    return value is not None and value <= s - 1


class SatVariant(pairs._Formula):
    """RSFormula's clauses, rebuilt here with switches (the engine's own class is ``sat``)."""

    def __init__(self, D: Digraph, r: int, m: int, card: str = "tot", xdef: bool = False,
                 bound: bool = False, sym: bool = True, maximal: bool = False) -> None:
        if not sym:
            from pysat.formula import IDPool

            self.D, self.pool, self.reserved_top = D, IDPool(), 0
            self.solver_name = pairs.SAT_SOLVER
            self.solver = pairs.sat_solver(self.solver_name)
            for i in range(D.n):
                self.add([-self.member(1, i), -self.member(2, i)])
            for k in (1, 2):
                self.add([self.member(k, i) for i in range(D.n)])
        else:
            super().__init__(D)
        self.r = r
        reached = []
        for k in (1, 2):
            stuck = []
            dmin = None
            for i in range(D.n):
                d = len(D.in_neighbors[i])
                is_stuck = self.pool.id(("stuck", k, i))
                stuck.append(is_stuck)
                self.add([-is_stuck, self.member(k, i)])
                dmin = d if dmin is None else min(dmin, d)
                if d >= r:
                    outside = self.counter([-self.member(k, j) for j in sorted(D.in_neighbors[i])], r)
                    at_least_r = outside.rhs[r - 1]
                    in_x = self.pool.id(("X", k, i))
                    self.add([-self.member(k, i), -at_least_r, in_x])
                    if xdef:
                        self.add([-in_x, self.member(k, i)])
                        self.add([-in_x, at_least_r])
                    reached.append(in_x)
                    self.add([-is_stuck, -at_least_r])
                    if maximal:  # a node outside both sets has >= r in-neighbours outside S_k
                        self.add([self.member(1, i), self.member(2, i), at_least_r])
                elif maximal and k == 1:  # fewer than r in-neighbours: it could always join
                    self.add([self.member(1, i), self.member(2, i)])
            self.add(stuck)
            if bound and dmin is not None and dmin - r + 2 >= 2:
                from pysat.card import CardEnc, EncType
                lits = [self.member(k, i) for i in range(D.n)]
                top = self.top_variable()
                enc = CardEnc.atleast(lits, dmin - r + 2, top_id=top, encoding=EncType.seqcounter)
                if enc.nv > top:
                    self.pool.occupy(top + 1, enc.nv)
                self.reserved_top = max(self.reserved_top, enc.nv)
                self.solver.append_formula(enc.clauses)
        self.assumptions: list[int] = []
        if m < 0:
            self.add([])
        elif reached and m < len(reached):
            if card == "tot":
                total = self.counter(reached, len(reached))
                self.assumptions = [-total.rhs[m]]
            else:
                from pysat.card import CardEnc, EncType
                enc = CardEnc.atmost(reached, m, top_id=self.top_variable(),
                                     encoding={"seq": EncType.seqcounter, "card": EncType.cardnetwrk}[card])
                self.reserved_top = max(self.reserved_top, enc.nv)
                self.solver.append_formula(enc.clauses)


def run_sat(D: Digraph, r: int, s: int, limit: float, variant: str) -> dict[str, Any]:
    t0 = time.perf_counter()
    if variant in ("sat", "sat-nobound", "sat-implied"):
        f: Any = pairs.RSFormula(D, r, implied_size=variant == "sat-implied")
        assumptions = [] if variant == "sat-nobound" else f.at_most(s - 1)
    else:
        opts = {"sat-seq": {"card": "seq"}, "sat-xdef": {"xdef": True}, "sat-card": {"bound": True},
                "sat-nosym": {"sym": False}, "sat-max": {"maximal": True}, "sat-all": {"xdef": True, "bound": True}}[variant]
        f = SatVariant(D, r, s - 1, **opts)
        assumptions = f.assumptions
    clauses = f.solver.nof_clauses()
    try:
        answer = solve_sat(f.solver, assumptions, Deadline(limit), f.solver_name)
        secs = time.perf_counter() - t0
        st = f.solver.accum_stats() or {}
        res = {"status": {None: "unknown", True: "fails", False: "holds"}[answer], "seconds": secs,
               "vars": f.top_variable(), "clauses": clauses,
               "conflicts": st.get("conflicts"), "decisions": st.get("decisions"),
               "propagations": st.get("propagations")}
        if answer:
            res["pair_ok"] = ok_pair(D, r, s, *f.pair(f.solver.get_model()))
        return res
    finally:
        f.close()


def run_pb(D: Digraph, r: int, s: int, limit: float, variant: str) -> dict[str, Any]:
    t0 = time.perf_counter()
    if s == 1:
        return {"status": "skip"}  # the engine asks the pair model at s = 1
    opts = {"pb-size": dataclasses.replace(pb.DEFAULTS, sym="size"),
            "pb-max": dataclasses.replace(pb.DEFAULTS, maximality=True),
            "pb-implied": dataclasses.replace(pb.DEFAULTS, implied_size=True)}.get(variant, pb.DEFAULTS)
    model = pb.RSModel(D, r, opts)
    if variant == "pb-card":
        G = model.D
        dmin = min(len(G.in_neighbors[i]) for i in range(G.n))
        if dmin - r + 2 >= 2:
            for B in (model.X, model.Y):
                model.at_least([(1, b) for b in B], dmin - r + 2)
    if variant == "pb-xdef":  # C_i -> at least r in-neighbours outside: sum_j B_j + r C_i <= d_i
        G = model.D
        for B, C in ((model.X, model.U), (model.Y, model.V)):
            for i in range(G.n):
                d = len(G.in_neighbors[i])
                if d - r + 1 > 0:
                    model.at_most([(1, B[j]) for j in G.in_neighbors[i]] + [(r, C[i])], d)
    if variant != "pb-nobound":
        model.bound(s - 1)
    status, pair = model.solve(Deadline(limit))
    secs = time.perf_counter() - t0
    res = {"status": {"limit": "unknown", "violation": "fails", "none": "holds"}[status], "seconds": secs,
           "constraints": model.constraints, "conflicts": model.conflicts()}
    if pair is not None:
        res["pair_ok"] = ok_pair(D, r, s, *pair)
    return res


#: The portfolio's routing of (r,s) questions per variant (portfolio.RS_SAT_ONLY).
ROUTES: dict[str, tuple[float, float] | None] = {
    "portfolio-race": None, "portfolio-mid": (0.3, 0.8), "portfolio-sat": (0.0, 2.0)}


def run_engine(D: Digraph, r: int, s: int, limit: float, variant: str) -> dict[str, Any]:
    """The question through a whole engine's decider: ``exhaustive`` or the portfolio with a routing."""
    prop = RSRobust(r=r, s=s)
    t0 = time.perf_counter()
    if variant == "exhaustive":
        search = exhaustive.decide_rs_robust(D, prop, Deadline(limit))
    else:
        saved = portfolio.RS_SAT_ONLY
        portfolio.RS_SAT_ONLY = ROUTES[variant]
        try:
            search = portfolio.decide_rs_robust(D, prop, Deadline(limit))
        finally:
            portfolio.RS_SAT_ONLY = saved
    secs = time.perf_counter() - t0
    res: dict[str, Any] = {"status": {"limit": "unknown", "violation": "fails", "none": "holds"}[search.status],
                           "seconds": secs, "engine": search.engine or variant,
                           "raced": bool(search.stats.get("raced", False))}
    if search.witness is not None:
        res["pair_ok"] = ok_pair(D, r, s, frozenset(search.witness["S1"]), frozenset(search.witness["S2"]))
    return res


def s_star_runs(files: list[str], limit: float, configs: list[str], out: Any) -> None:
    """``--s-star``: s*(r(D)) of each graph file through the portfolio, per configuration
    (``race``/``mid``/``sat`` routing, ``-fresh``: a new SAT formula per bound instead of one kept
    for the whole descent); r(D) from the portfolio first (not timed). A run that hits ``limit`` is
    recorded with its bounds, never as a value."""
    from robustcheck.io import read_graph

    for name in files:
        D = read_graph(name)
        rd = portfolio.robustness(D, Deadline(None))
        if rd.lower != rd.upper:
            raise SystemExit(f"r(D) of {name} not proved")
        for config in configs:
            route, *flags = config.split("-")
            saved = portfolio.RS_SAT_ONLY, portfolio.REUSE_RS_FORMULA
            portfolio.RS_SAT_ONLY, portfolio.REUSE_RS_FORMULA = ROUTES[f"portfolio-{route}"], "fresh" not in flags
            t0 = time.perf_counter()
            try:
                with lex("nolex" not in flags):
                    got = portfolio.s_star(D, Deadline(limit), rd.lower, lower=1)
            finally:
                portfolio.RS_SAT_ONLY, portfolio.REUSE_RS_FORMULA = saved
            secs = time.perf_counter() - t0
            if got.witness is not None and not ok_pair(D, rd.lower, got.upper + 1, frozenset(got.witness["S1"]),
                                                       frozenset(got.witness["S2"])):
                raise SystemExit(f"BAD PAIR: {config} {name}")
            levels = got.stats.get("levels", [])
            row = {"graph": name, "n": D.n, "r": rd.lower, "config": config, "lower": got.lower, "upper": got.upper,
                   "seconds": secs, "questions": len(levels), "raced": sum(bool(x.get("raced")) for x in levels),
                   "winners": [x.get("winner") for x in levels]}
            print(json.dumps(row), file=out, flush=True)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--limit", type=float, default=5.0)
    ap.add_argument("--variants", nargs="+",
                    default=["sat", "sat-seq", "sat-xdef", "sat-card", "sat-nosym", "pb", "pb-card", "pb-size"])
    ap.add_argument("--out", default="-")
    ap.add_argument("--n", type=int, nargs=2, default=[14, 18], help="node-count range")
    ap.add_argument("--all-r", action="store_true", help="r = 1..max in-degree+1, not 1..r(D)+1")
    ap.add_argument("--circulants", type=int, default=0, metavar="K",
                    help="draw K shuffled circulants per seed instead of the five mixed graphs")
    ap.add_argument("--s-star", nargs="+", metavar="GRAPH", help="time s*(r(D)) of these graph files instead")
    ap.add_argument("--configs", nargs="+", default=["race", "mid", "sat", "race-fresh"],
                    help="with --s-star: portfolio routings, '-fresh' for a formula per bound")
    args = ap.parse_args()
    out = sys.stdout if args.out == "-" else open(args.out, "w")  # noqa: SIM115
    if args.s_star:
        s_star_runs(args.s_star, args.limit, args.configs, out)
        return
    for seed in args.seeds:
        drawn = circulant_graphs(seed, *args.n, args.circulants) if args.circulants else graphs(seed, *args.n)
        for name, D in drawn:
            r_d = exhaustive.robustness(D, Deadline(None)).lower
            top = max(len(v) for v in D.in_neighbors) + 1 if args.all_r else r_d + 1
            for r in range(1, top + 1):
                t0 = time.perf_counter()
                found = exhaustive.min_pair_rs(D, r)
                truth_s = time.perf_counter() - t0
                star = D.n if found is None else min(found[0], D.n)
                for s in sorted({max(star, 1), star + 1}):
                    if s > D.n:
                        continue
                    truth = "holds" if s <= star else "fails"
                    for v in args.variants:
                        if v == "exhaustive-truth":  # the truth's own computation: what exhaustive's decider does
                            res = {"status": truth, "seconds": truth_s, "engine": "exhaustive"}
                        else:
                            run = run_sat if v.startswith("sat") else run_pb if v.startswith("pb") else run_engine
                            base, _, chain = v.removesuffix("-nolex").partition("-bits")
                            with lex(not v.endswith("-nolex")), lex_bits(int(chain) if chain else None):
                                res = run(D, r, s, args.limit, base)
                        if v.endswith("-nobound"):  # a diagnostic: the same model without the X bound
                            res.pop("pair_ok", None)
                        elif res["status"] in ("holds", "fails") and res["status"] != truth:
                            raise SystemExit(f"WRONG: {v} {name} r={r} s={s}: {res['status']} vs {truth}")
                        if res.get("pair_ok") is False:
                            raise SystemExit(f"BAD PAIR: {v} {name} r={r} s={s}")
                        row = {"graph": name, "n": D.n, "r": r, "s": s, "sstar": star, "truth": truth,
                               "variant": v, **res}
                        print(json.dumps(row), file=out, flush=True)


if __name__ == "__main__":
    main()
