"""Theorem sweeps: check Theorems 3 and 4 of the paper against an exact engine.

For each k-circulant C_n(1..k) (Theorem 3) or undirected circulant
C_n(±1..±k) (Theorem 4), each leader set and each F, the sweep evaluates the
window conditions (:func:`robustcheck.theorems.strong_window`,
:func:`~robustcheck.theorems.tlf_window`) and decides the two properties
exactly (strong (2F+1)-robustness and TLF robustness with parameter F):

* window holds, property fails: a **contradiction** of the theorem, kept with
  its re-checked counterexample;
* window fails, property holds: a **gap**, a configuration the sufficient
  condition misses; the counts measure how far it is from necessary.

Leader sets are taken up to the symmetries that preserve both the graph and
the window condition: rotations i -> i+c (both theorems) and, for the
undirected circulant, reflections i -> -i. Only nonempty proper subsets are
swept (L = V makes both properties hold vacuously). F ranges over values
with 2F+1 <= n. Small n are enumerated completely; larger n are sampled
with a seeded generator.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from ..executor import run_tasks
from ..families import circulant
from ..theorems import Circulant
from .theorem import theorem_checks

__all__ = ["THEOREMS", "canonical_mask", "leader_sets", "sweep_task", "plan_tasks", "run_sweep", "SweepResult",
           "format_report"]

#: Sweep name -> (undirected circulant?, theorem label).
THEOREMS = {"theorem3": (False, "Theorem 3"), "theorem4": (True, "Theorem 4")}
PROPERTIES = ("strong", "tlf")


def _rotations(mask: int, n: int):
    full = (1 << n) - 1
    for shift in range(n):
        yield ((mask << shift) | (mask >> (n - shift))) & full


def _reflect(mask: int, n: int) -> int:
    """i -> -i mod n on a bitmask over 0..n-1."""
    return sum(1 << ((-i) % n) for i in range(n) if mask >> i & 1)


def canonical_mask(mask: int, n: int, undirected: bool) -> int:
    """The smallest mask in the orbit of ``mask`` under rotations (and reflection when undirected)."""
    best = min(_rotations(mask, n))
    if undirected:
        best = min(best, min(_rotations(_reflect(mask, n), n)))
    return best


def k_values(n: int, undirected: bool) -> range:
    """Offsets k to sweep: 1..n-1 directed; 1..n//2 undirected (larger k repeat C_n(±1..±n//2) = K_n)."""
    return range(1, n // 2 + 1) if undirected else range(1, n)


def leader_sets(n: int, undirected: bool, samples: int | None, rng: random.Random) -> list[int]:
    """Canonical leader masks: all of them (``samples`` None) or up to ``samples`` distinct random ones.

    A sample first draws the size |L| uniformly in 1..n-1, then the set, so
    small leader sets (where the theorems bite) are as common as large ones.
    """
    full = (1 << n) - 1
    if samples is None:
        return [m for m in range(1, full) if canonical_mask(m, n, undirected) == m]
    chosen: dict[int, None] = {}
    for _ in range(samples * 4):  # distinct canonical sets may be fewer than asked for at small n
        if len(chosen) >= samples:
            break
        size = rng.randint(1, n - 1)
        mask = sum(1 << i for i in rng.sample(range(n), size))
        chosen.setdefault(canonical_mask(mask, n, undirected))
    return sorted(chosen)


def _members(mask: int, n: int) -> list[int]:
    return [i for i in range(n) if mask >> i & 1]


def sweep_task(theorem: str, n: int, k: int, masks: Sequence[int], F_values: Sequence[int], engine: str,
               time_limit: float | None) -> list[dict[str, Any]]:
    """One task: every (leader mask, F) for C_n with offsets 1..k. Rows are JSON-ready; labels are 1..n."""
    undirected = THEOREMS[theorem][0]
    D = circulant(n, k, undirected=undirected)
    # Built, not recognised: C_n(1..n-1) is also an undirected circulant, but the task is about this k.
    circ = Circulant("undirected" if undirected else "directed", n, k)
    rows = []
    for mask in masks:
        L = frozenset(_members(mask, n))
        for F in F_values:
            row: dict[str, Any] = {"n": n, "k": k, "F": F, "leaders": D.label_list(L)}
            for check in theorem_checks(D, circ, L, F, engine=engine, time_limit=time_limit):
                entry: dict[str, Any] = {"window": check.window is not None, "verdict": check.verdict}
                if check.result is None:
                    entry["message"] = check.error
                else:
                    entry["engine"] = check.result.engine
                # certificates only where someone will read them: contradictions and gaps
                if check.result is not None and (check.contradiction or check.gap):
                    entry["certificate"] = check.result.certificate
                if check.window is not None:
                    entry["P_L"] = [D.labels[i] for i in check.window.nodes]
                row[check.name] = entry
            rows.append(row)
    return rows


def plan_tasks(theorem: str, n_values: Sequence[int], F_values: Sequence[int], *, samples: int | None,
               enumerate_max: int, seed: int, engine: str, time_limit: float | None) -> list[tuple]:
    """The (theorem, n, k, masks, F_values, engine, time_limit) tasks of a sweep, seeded and deterministic."""
    undirected = THEOREMS[theorem][0]
    rng = random.Random(seed)
    tasks = []
    for n in n_values:
        Fs = [F for F in F_values if n >= 2 * F + 1]
        if n < 3 or not Fs:
            continue
        enumerate_all = samples is None or n <= enumerate_max
        all_masks = leader_sets(n, undirected, None, rng) if enumerate_all else None
        for k in k_values(n, undirected):
            masks = all_masks if all_masks is not None else leader_sets(n, undirected, samples, rng)
            tasks.append((theorem, n, k, masks, Fs, engine, time_limit))
    return tasks


@dataclass
class SweepResult:
    """Every swept row, plus the tallies the report shows."""

    theorem: str
    rows: list[dict[str, Any]]

    def problems(self, kind: str) -> list[tuple[str, dict[str, Any]]]:
        """(property, row) for ``contradiction``, ``gap`` or ``unchecked`` (unknown or error) configurations."""
        out = []
        for row in self.rows:
            for name in PROPERTIES:
                entry = row[name]
                verdict = entry["verdict"]
                if (kind == "contradiction" and entry["window"] and verdict == "fails") or (kind == "gap" and not entry["window"] and verdict == "holds") or (kind == "unchecked" and verdict not in ("holds", "fails")):
                    out.append((name, row))
        return out

    def tallies(self) -> dict[tuple[int, int, int], dict[str, dict[str, int]]]:
        """(n, k, F) -> property -> counts of configs, window, holds, gap, contradiction, unchecked."""
        table: dict[tuple[int, int, int], dict[str, dict[str, int]]] = {}
        for row in self.rows:
            key = (row["n"], row["k"], row["F"])
            per = table.setdefault(key, {name: dict(configs=0, window=0, holds=0, gap=0, contradiction=0,
                                                    unchecked=0) for name in PROPERTIES})
            for name in PROPERTIES:
                entry, counts = row[name], per[name]
                counts["configs"] += 1
                counts["window"] += entry["window"]
                verdict = entry["verdict"]
                counts["holds"] += verdict == "holds"
                counts["gap"] += (not entry["window"]) and verdict == "holds"
                counts["contradiction"] += entry["window"] and verdict == "fails"
                counts["unchecked"] += verdict not in ("holds", "fails")
        return dict(sorted(table.items()))


def run_sweep(theorem: str, tasks: list[tuple], executor,
              progress: Callable[[int, int], None] | None = None) -> SweepResult:
    """Run the planned tasks on ``executor`` (local processes or Dask) and collect the rows."""
    results = run_tasks(executor, sweep_task, tasks, progress=progress)
    rows = [row for chunk in results for row in chunk]
    return SweepResult(theorem, rows)


def _smallest(problems: list[tuple[str, dict[str, Any]]], name: str, count: int) -> list[dict[str, Any]]:
    rows = [row for prop, row in problems if prop == name]
    rows.sort(key=lambda row: (row["n"], len(row["leaders"]), row["k"], row["F"], row["leaders"]))
    return rows[:count]


def format_report(result: SweepResult, *, command: str, enumerated: dict[int, str], examples: int = 5) -> str:
    """The markdown report (reports/theorem3.md or theorem4.md)."""
    undirected, label = THEOREMS[result.theorem]
    graph = "undirected circulants C_n(±1..±k)" if undirected else "k-circulant digraphs C_n(1..k)"
    engines = sorted({row[name].get("engine") for row in result.rows for name in PROPERTIES} - {None})
    lines = [
        f"# {label} sweep: {graph}",
        "",
        f"Generated by `{command}`. Engines that decided the properties: {', '.join(engines) or 'none'}.",
        "",
        f"{label} (Usevitch & Panagou, ACC 2018) gives *sufficient* window conditions: a run P_L of at most k "
        "consecutive agents with at least 2F+1 leaders makes the graph strongly (2F+1)-robust with respect to L; "
        "a run of at most k-F agents with at least F+1 leaders makes it TLF robust with parameter F. "
        "Each configuration (n, k, F, L) is checked with an exact engine. Leader sets are nonempty proper subsets "
        "taken up to rotation" + (" and reflection" if undirected else "") + "; F ranges over 2F+1 <= n.",
        "",
        "* **contradiction**: window holds but the property fails (would refute the theorem).",
        "* **gap**: window fails but the property holds (the condition is sufficient, not necessary).",
        "* **unchecked**: no exact verdict (time limit or no engine for this size).",
        "",
        "Leader sets per n: " + ", ".join(f"n={n}: {how}" for n, how in sorted(enumerated.items())) + ".",
        "",
    ]
    total = {name: dict(configs=0, window=0, holds=0, gap=0, contradiction=0, unchecked=0) for name in PROPERTIES}
    for per in result.tallies().values():
        for name in PROPERTIES:
            for key, value in per[name].items():
                total[name][key] += value
    lines += ["## Totals", "", "| property | configs | window holds | property holds | gap | contradiction | unchecked |",
              "|---|---:|---:|---:|---:|---:|---:|"]
    for name, title in (("strong", "strong (2F+1)-robust"), ("tlf", "TLF robust, F")):
        t = total[name]
        lines.append(f"| {title} | {t['configs']} | {t['window']} | {t['holds']} | {t['gap']} | "
                     f"{t['contradiction']} | {t['unchecked']} |")
    lines.append("")
    if not undirected:
        lines += [
            "For k-circulant digraphs the strong window condition is also necessary when L is a proper subset, "
            "which is why the strong gap count above is zero: the in-neighbours of agent i are exactly the run "
            "i-k, ..., i-1 of k consecutive agents, so if no run of at most k agents holds 2F+1 leaders, no "
            "follower has 2F+1 in-neighbours outside C = V \\ L, and C is a counterexample. Undirected "
            "circulants have no such argument (the neighbourhood i-k..i+k is not a run of k agents), and "
            "neither has TLF robustness.",
            "",
        ]
    for kind, heading in (("contradiction", "Contradictions (with counterexamples)"),
                          ("gap", "Smallest gap examples (robust although the window condition fails)")):
        problems = result.problems(kind)
        lines += [f"## {heading}", ""]
        for name in PROPERTIES:
            chosen = _smallest(problems, name, examples if kind == "gap" else len(problems))
            what = "strong (2F+1)-robust" if name == "strong" else "TLF robust"
            if not chosen:
                lines.append(f"* {what}: none.")
                continue
            for row in chosen:
                cert = row[name].get("certificate")
                lines.append(f"* {what}: n={row['n']}, k={row['k']}, F={row['F']}, leaders {row['leaders']}"
                             + (f"; certificate {cert}" if cert else "; proved by exhaustion") + ".")
        lines.append("")
    lines += ["## Counts per (n, k, F)", "",
              "| n | k | F | configs | strong: window | strong: holds | strong: gap | tlf: window | tlf: holds "
              "| tlf: gap | contradictions | unchecked |",
              "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for (n, k, F), per in result.tallies().items():
        s, t = per["strong"], per["tlf"]
        lines.append(f"| {n} | {k} | {F} | {s['configs']} | {s['window']} | {s['holds']} | {s['gap']} | "
                     f"{t['window']} | {t['holds']} | {t['gap']} | {s['contradiction'] + t['contradiction']} | "
                     f"{s['unchecked'] + t['unchecked']} |")
    return "\n".join(lines) + "\n"
