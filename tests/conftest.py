"""Shared fixtures: seeded random digraphs and a CLI runner."""

from __future__ import annotations

import json
import os
import random
import sys
import tempfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from robustcheck import families
from robustcheck.graph import Digraph

INSTANCES = ROOT / "instances"


@pytest.fixture(autouse=True)
def own_temp_root(tmp_path_factory, monkeypatch) -> Path:
    """Each test gets a temporary root of its own: TMPDIR (inherited by the processes it starts) and
    ``tempfile.gettempdir()`` point to a fresh folder under pytest's base temporary directory (beside
    the test's ``tmp_path``, not in it, so a test that lists its tmp_path sees only its own files). A test
    that looks for leftovers (race folders, temporary files) then sees only what it, and the code it ran,
    made there; another pytest worker or a user's robustcheck run elsewhere on the machine cannot change
    what it finds."""
    root = tmp_path_factory.mktemp("tmp-root")
    monkeypatch.setenv("TMPDIR", str(root))
    monkeypatch.setattr(tempfile, "tempdir", str(root))
    return root


def child_pids(pid: int | None = None) -> set[int]:
    """Process ids of the direct children of ``pid`` (this process by default), from Linux /proc;
    empty where there is no procfs."""
    found: set[int] = set()
    for task in Path(f"/proc/{pid or os.getpid()}/task").glob("*/children"):
        try:
            found |= {int(child) for child in task.read_text().split()}
        except OSError:  # the thread ended while we read
            pass
    return found


def process_state(pid: int) -> str | None:
    """The state letter of ``pid`` in /proc (T: stopped, Z: a zombie), or None once it is gone."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (OSError, IndexError):
        return None


def random_digraph(n: int, p: float, seed: int) -> Digraph:
    """G(n, p) digraph with labels 0..n-1 (robustcheck.families, so labels equal indices)."""
    return families.random_digraph(n, p, seed, first=0)


def random_cases(count: int, n_max: int, seed: int, n_min: int = 1):
    """``count`` seeded (n, p, seed) triples covering sparse to complete densities."""
    rng = random.Random(seed)
    densities = (0.1, 0.25, 0.4, 0.55, 0.7, 0.85, 1.0)
    for index in range(count):
        yield rng.randint(n_min, n_max), densities[index % len(densities)], rng.randrange(10**9)


def sweep(items, fast: int = 1, before: tuple = ()) -> list:
    """Parameters of a long seeded sweep split into parts: the first ``fast`` parts run in the inner loop
    (``python -m pytest -m "not slow"``), the others carry the ``slow`` marker. The README's test
    command and CI run every part, so the sweep as a whole stays what it was. ``before``: values of
    the test's earlier parameters, put in front of each part (``parametrize("engine, batch", ...)``)."""
    return [pytest.param(*before, item, marks=() if index < fast else pytest.mark.slow)
            for index, item in enumerate(items)]


def batch_graphs(batch) -> list[Digraph]:
    """The digraphs of a batch of :func:`random_cases` triples."""
    return [random_digraph(n, p, seed) for n, p, seed in batch]


def top(D: Digraph) -> int:
    """The largest r(D) on D.n nodes: ceil(n/2), and 1 for one node (docs/definitions.md, *Extremal values*)."""
    return 1 if D.n == 1 else (D.n + 1) // 2


def shuffled(D: Digraph, seed: int) -> Digraph:
    """D with its nodes listed in a seeded random order (same labels, same arcs, another node order)."""
    order = list(D.labels)
    random.Random(seed).shuffle(order)
    return Digraph.from_edges(order, [(D.labels[j], D.labels[i]) for j, i in D.arcs()], directed=D.directed)


def recheck_pair(D: Digraph, witness, r: int, s: int | None = None) -> bool:
    """Whether ``witness`` (labels S1, S2) is a counterexample to r-robustness, or to (r,s)-robustness when s is given,
    straight from robustcheck.definitions."""
    from robustcheck import definitions as defs

    S1, S2 = D.indices(witness["S1"]), D.indices(witness["S2"])
    return defs.is_robust_counterexample(D, r, S1, S2) if s is None else defs.is_rs_counterexample(D, r, s, S1, S2)


class CLIResult:
    def __init__(self, code: int, out: str, err: str) -> None:
        self.code, self.out, self.err = code, out, err

    def json(self):
        return json.loads(self.out)


@pytest.fixture
def cli(capsys):
    """Run the command line in-process: ``cli("verify", path, ...)`` -> CLIResult."""
    from robustcheck.cli import main

    def run(*argv: str) -> CLIResult:
        capsys.readouterr()
        try:
            code = main([str(a) for a in argv])
        except SystemExit as exit_:  # argparse usage errors
            code = exit_.code if isinstance(exit_.code, int) else 2
        captured = capsys.readouterr()
        return CLIResult(code, captured.out, captured.err)

    return run
