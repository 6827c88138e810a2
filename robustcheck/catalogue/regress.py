"""Re-verify every expectation of an instance catalogue.

:func:`discover` finds the instance files under a directory and reads their
expectations; :func:`run_regression` checks each expectation as one task on a
``concurrent.futures`` executor (local processes or Dask, see
:mod:`robustcheck.executor`) and returns one
:class:`~robustcheck.catalogue.expectations.Outcome` per check. Nothing is
skipped silently: a file that cannot be read or whose expectations are
malformed, and a check that no engine can decide, are ``error`` outcomes.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from ..errors import GraphInputError, RobustcheckError
from ..executor import run_tasks
from ..graph import Digraph
from ..io import load_graph
from .expectations import Expectation, Outcome, check_expectation, parse_expectations

__all__ = ["INSTANCE_SUFFIXES", "Discovered", "discover", "run_check", "run_regression", "summarise", "exit_status"]

#: File types that can carry expectations (graph attributes survive only in these).
INSTANCE_SUFFIXES = (".graphml", ".json")


@dataclass(frozen=True)
class Discovered:
    """What :func:`discover` found: the checks to run, files that failed to load, files with no expectations."""

    tasks: list[tuple[str, Digraph, tuple | None, Expectation]]  # (path, graph, file leaders, check)
    errors: list[Outcome]
    plain_graphs: list[str]


def _instance_files(root: Path) -> list[Path]:
    if root.is_file():
        return [root]
    if not root.is_dir():
        raise GraphInputError(str(root), "no such file or directory")
    return sorted(p for p in root.rglob("*") if p.is_file() and p.suffix.lower() in INSTANCE_SUFFIXES)


def discover(*roots: str | os.PathLike) -> Discovered:
    """Every expectation in the graph files under ``roots`` (files or directories, searched recursively)."""
    tasks: list[tuple[str, Digraph, tuple | None, Expectation]] = []
    errors: list[Outcome] = []
    plain: list[str] = []
    for root in roots:
        for path in _instance_files(Path(root)):
            name = str(path)
            try:
                loaded = load_graph(name)
                checks = parse_expectations(name, loaded.attributes)
            except RobustcheckError as error:
                errors.append(Outcome(instance=name, id="-", check="load", expected=None, found=None,
                                      status="error", message=str(error)))
                continue
            if checks is None:
                plain.append(name)
                continue
            leaders = tuple(loaded.leaders) if loaded.leaders is not None else None
            tasks.extend((name, loaded.digraph, leaders, check) for check in checks)
    return Discovered(tasks, errors, plain)


def run_check(path: str, D: Digraph, leaders: tuple | None, check: Expectation, engine: str,
              time_limit: float | None, certify_up_to: int | None = None) -> dict:
    """One task: re-check one expectation (runs on a worker).

    The task carries the graph itself, not the file name, so workers of a
    Dask cluster need no access to the catalogue's file system.
    """
    return check_expectation(path, D, leaders, check, engine=engine, time_limit=time_limit,
                             certify_up_to=certify_up_to).to_dict()


def run_regression(discovered: Discovered, executor, *, engine: str = "auto", time_limit: float | None = None,
                   progress: Callable[[int, int], None] | None = None,
                   certify_up_to: int | None = None) -> list[Outcome]:
    """Run every discovered check on ``executor``; load errors come first, then checks in file order.

    ``certify_up_to``: certify every passing ``holds`` check on graphs of at most this many nodes
    (:func:`~robustcheck.catalogue.expectations.check_expectation`).
    """
    tasks = [(path, D, leaders, check, engine, time_limit, certify_up_to) for path, D, leaders, check in discovered.tasks]
    results = run_tasks(executor, run_check, tasks, progress=progress)
    return list(discovered.errors) + [Outcome(**result) for result in results]


def summarise(outcomes: list[Outcome]) -> dict[str, int]:
    """Counts per status (every status present, zero or not)."""
    counts = {"pass": 0, "mismatch": 0, "unknown": 0, "error": 0}
    for outcome in outcomes:
        counts[outcome.status] += 1
    return counts


def exit_status(outcomes: list[Outcome]) -> int:
    """1 on any mismatch; else 3 when a check stayed unknown or could not run; else 0."""
    counts = summarise(outcomes)
    if counts["mismatch"]:
        return 1
    if counts["unknown"] or counts["error"]:
        return 3
    return 0
