"""Cubes of the pb engine: they partition the search space, and solving them answers the question.

The partition is checked by brute force: every assignment of a node state
(S1, S2, neither) to n <= 7 nodes that the "first" symmetry break admits
(docs/definitions.md, *Symmetry constraints*, 1; with a circulant's rotation
break, node 0 in S1) lies in exactly one cube of each scheme, and the three
parts of a split partition their cube. The answers are checked against the
exhaustive engine, in this process, on a local process pool with slices so
short that heavy cubes get split, and on a loopback Dask cluster.
"""

from __future__ import annotations

import functools
import itertools
import os
import pickle
import time

import pytest
from conftest import process_state, random_cases, random_digraph

from robustcheck import definitions as defs
from robustcheck.engines import Deadline, Parallel

cubes = pytest.importorskip("robustcheck.engines.cubes")
pytest.importorskip("exact")

from robustcheck.api import optimize, verify
from robustcheck.engines import pb
from robustcheck.engines.pb_model import DEFAULTS
from robustcheck.executor import worker_count
from robustcheck.families import circulant
from robustcheck.result import Verdict


def admissible(n: int, rotation_fixed: bool):
    """Every state vector with both sets nonempty whose first non-empty state is S1 (1)."""
    for states in itertools.product((0, 1, 2), repeat=n):
        if 1 not in states or 2 not in states:
            continue
        first = next(a for a in states if a)
        if first != 1 or (rotation_fixed and states[0] != 1):
            continue
        yield states


def holds(cube, states) -> bool:
    for name, value in cube:
        node = int(name[1:])
        member = states[node] == (1 if name[0] == "x" else 2)
        if member != bool(value):
            return False
    return True


@pytest.mark.parametrize("n", range(2, 8))
@pytest.mark.parametrize("rotation_fixed", (False, True))
def test_cube_schemes_and_splits_partition_the_space(n, rotation_fixed):
    schemes = [cubes.first_node_cubes(n, rotation_fixed)] + [cubes.prefix_cubes(n, k, rotation_fixed)
                                                             for k in range(5)]
    everything = list(admissible(n, rotation_fixed))
    for scheme in schemes:
        for states in everything:
            assert sum(holds(cube, states) for cube in scheme) == 1, (scheme, states)
        for cube in scheme[:3]:
            node = cubes.next_free(cube, n)
            if node is None:
                continue
            parts = cubes.split(cube, node)
            for states in everything:
                assert sum(holds(part, states) for part in parts) == holds(cube, states)


def test_the_prefix_cubes_are_the_states_of_the_first_nodes():
    # first non-empty state S1 at node 0 (9), at node 1 (3), at node 2 (1), then C_3..C_8 (6)
    assert len(cubes.prefix_cubes(10, 3)) == 9 + 3 + 1 + 6
    assert len(cubes.prefix_cubes(10, 3, rotation_fixed=True)) == 9  # node 0 in S1: 3 * 3 states
    assert cubes.first_node_cubes(5)[2] == (("x2", 1), ("x0", 0), ("y0", 0), ("x1", 0), ("y1", 0))


GRAPHS = [random_digraph(n, p, seed) for n, p, seed in random_cases(30, 11, seed=31, n_min=3)]
GRAPHS += [circulant(10, 4), circulant(11, 3, undirected=True)]


def _levels(D):
    r = optimize(D, "r", engine="exhaustive").lower
    return [(t, "violation" if t + 1 > r else "none") for t in (r - 1, r) if t >= 0]


@pytest.mark.parametrize("scheme", ("first-node", "prefix-1", "prefix-3"))
def test_cubes_in_process_answer_like_exhaustive(scheme):
    for D in GRAPHS:
        for t, want in _levels(D):
            model = pb.PairModel(D, t)
            rotation = model.circulant is not None
            start = (cubes.first_node_cubes(model.D.n, rotation) if scheme == "first-node"
                     else cubes.prefix_cubes(model.D.n, int(scheme[-1]), rotation))
            got = cubes.solve_cubes(D, cubes.Question("r", t), Deadline(None), model=model, cubes=start)
            assert got.status == want, (scheme, t, D.arcs())
            if want == "violation":
                assert defs.is_robust_counterexample(D, t + 1, got.witness["S1"], got.witness["S2"])


def test_rs_cubes_answer_like_exhaustive():
    for D in GRAPHS[::3]:
        for r in range(1, 4):
            s_star = optimize(D, "s", engine="exhaustive", r=r).lower
            for m, want in ((s_star - 1, "none"), (s_star, "violation")):
                if m < 0 or s_star >= D.n:
                    continue
                got = cubes.solve_cubes(D, cubes.Question("rs", r, m), Deadline(None))
                assert got.status == want, (r, m, D.arcs())
                if want == "violation":
                    assert defs.is_rs_counterexample(D, r, m + 1, got.witness["S1"], got.witness["S2"])


def test_probe_then_cubes_through_the_engine():
    """Options(cubes=True, probe_s=0): every level goes straight to the cubes."""
    opts = pb.Options(cubes=True, probe_s=0.0)
    for D in GRAPHS[:12]:
        want = optimize(D, "r", engine="exhaustive")
        got = pb.robustness(D, Deadline(None), opts=opts)
        assert (got.lower, got.upper) == (want.lower, want.upper)


def stubborn(D, question, opts, cube, limit):
    """A cube task whose cubes fixing fewer than 5 nodes all "run out of time" (so they get split)."""
    if len({name[1:] for name, _ in cube}) < min(5, D.n):
        return {"status": "limit", "pair": None, "seconds": 0.0, "worker": "stub"}
    return cubes.run_cube(D, question, opts, cube, limit)


def test_heavy_cubes_are_split_on_a_process_pool():
    """Cubes that time out are split on their next free node until they are solved; the answers
    stay those of the exhaustive engine, and every split is counted."""
    for D in GRAPHS[::4]:
        for t, want in _levels(D):
            got = cubes.solve_cubes(D, cubes.Question("r", t), Deadline(None), parallel=Parallel(workers=2),
                                    task=stubborn)
            assert got.status == want, (t, D.arcs())
            assert got.stats["cubes"]["workers"] == 2
            if want == "violation":
                assert defs.is_robust_counterexample(D, t + 1, got.witness["S1"], got.witness["S2"])
            elif D.n > 5:
                assert got.stats["cubes"]["splits"] > 0
                assert got.stats["cubes"]["done"] >= got.stats["cubes"]["initial"]


def test_verify_with_workers_splits_and_agrees():
    D = random_digraph(18, 0.55, 9)
    r = optimize(D, "r", engine="exhaustive").lower
    for engine in ("pb", "auto"):
        held = verify(D, "r-robust", r=r, engine=engine, workers=2)
        failed = verify(D, "r-robust", r=r + 1, engine=engine, workers=2)
        assert held.verdict is Verdict.HOLDS and failed.verdict is Verdict.FAILS
    with pytest.raises(Exception, match="cannot split"):
        verify(D, "r-robust", r=r, engine="sat", workers=2)


def test_a_time_limit_stops_the_cubes():
    D = random_digraph(40, 0.5, 3)
    got = cubes.solve_cubes(D, cubes.Question("r", 8), Deadline(0.3), parallel=Parallel(workers=2))
    assert got.status in ("limit", "none")


def test_cubes_on_a_loopback_dask_cluster():
    distributed = pytest.importorskip("distributed")
    D = random_digraph(14, 0.5, 5)
    r = optimize(D, "r", engine="exhaustive").lower
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                                  host="127.0.0.1") as cluster:
        for t, want in ((r - 1, "none"), (r, "violation")):
            got = cubes.solve_cubes(D, cubes.Question("r", t), Deadline(120),
                                    parallel=Parallel(dask=cluster.scheduler_address), slice_s=0.02)
            assert got.status == want
            assert got.stats["cubes"]["workers"] == 2
        result = verify(D, "r-robust", r=r + 1, engine="pb", dask=cluster.scheduler_address)
        assert result.verdict is Verdict.FAILS


def recording(path, D, question, opts, cube, limit, stop=None):
    """run_cube, writing the limit each cube was given to ``path`` (one line per cube)."""
    with open(path, "a") as out:
        out.write(f"{limit}\n")
    return cubes.run_cube(D, question, opts, cube, limit, stop)


def _limits_given(tmp_path, parallel):
    D = random_digraph(16, 0.5, 4)
    r = optimize(D, "r", engine="exhaustive").lower
    path = tmp_path / "limits.txt"
    got = cubes.solve_cubes(D, cubes.Question("r", r - 1), Deadline(None), parallel=parallel,
                            task=functools.partial(recording, path), slice_s=30.0)
    return got, path.read_text().split()


@pytest.mark.parametrize("rule", ("tail", "every"))
def test_only_the_last_cubes_of_the_queue_get_a_slice(tmp_path, monkeypatch, rule):
    """Under "tail" a cube runs whole while every worker has a cube waiting after it; under "every"
    each cube gets the slice. The proof (no pair: every cube refuted) is the same either way."""
    monkeypatch.setattr(cubes, "SLICES", rule)
    got, limits = _limits_given(tmp_path, Parallel(workers=2))
    assert got.status == "none" and got.stats["cubes"]["splits"] == 0
    initial, workers = got.stats["cubes"]["initial"], got.stats["cubes"]["workers"]  # 2, or 1 on one core
    assert len(limits) == initial
    sliced = (0 if workers == 1 else workers) if rule == "tail" else initial
    assert sorted(limits) == sorted(["30.0"] * sliced + ["None"] * (initial - sliced))
    # each worker process built one model and gave it every cube it got
    assert 1 <= got.stats["cubes"]["models"] <= workers


def test_a_worker_keeps_one_model_for_equal_copies_of_the_graph():
    """Each task brings its own unpickled copy of the graph; the worker's model is still reused, so
    what its solver learnt on one cube serves the next."""
    D, other = random_digraph(14, 0.5, 6), random_digraph(14, 0.5, 7)
    question = cubes.Question("r", 2)
    todo = cubes.initial_cubes(question.model(D, DEFAULTS))[:4]
    calls = [cubes.run_cube(pickle.loads(pickle.dumps(D)), question, DEFAULTS, cube, None)["calls"]
             for cube in todo]
    assert calls == [1, 2, 3, 4]
    assert cubes.run_cube(other, question, DEFAULTS, todo[0], None)["calls"] == 1  # another graph, a new model
    assert cubes.run_cube(D, cubes.Question("r", 3), DEFAULTS, todo[0], None)["calls"] == 1


def test_one_dask_worker_never_slices(tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=":0",
                                  host="127.0.0.1") as cluster:
        got, limits = _limits_given(tmp_path, Parallel(dask=cluster.scheduler_address))
    assert got.status == "none" and got.stats["cubes"]["workers"] == 1
    assert limits == ["None"] * got.stats["cubes"]["initial"]


def wait_until_exists(path, seconds=30.0):
    """Poll for ``path`` for up to ``seconds`` (worker processes write it); True once it exists."""
    for _ in range(int(seconds / 0.02)):
        if path.exists():
            return True
        time.sleep(0.02)
    return path.exists()


def sleeper(path, D, question, opts, cube, limit):
    """The first cube's worker sleeps (writing its pid to ``path``); every other cube is solved once
    the sleeper has begun (else the answer could come before the sleeper's worker starts its cube)."""
    if cube == cubes.initial_cubes(question.model(D, opts))[0]:
        path.write_text(str(os.getpid()))
        time.sleep(300)
        path.with_suffix(".woke").write_text("the sleeper finished its cube")
    wait_until_exists(path)
    return cubes.run_cube(D, question, opts, cube, limit)


def test_a_worker_still_on_a_whole_cube_is_killed_once_a_counterexample_is_found(tmp_path):
    if worker_count(2) < 2:
        pytest.skip("needs two worker processes (this process may use one core)")
    D = random_digraph(12, 0.5, 2)
    t = max(D.in_degrees)  # every pair is a counterexample to (t+1)-robustness
    path = tmp_path / "pid"
    got = cubes.solve_cubes(D, cubes.Question("r", t), Deadline(None), parallel=Parallel(workers=2),
                            task=functools.partial(sleeper, path))
    assert got.status == "violation"
    assert defs.is_robust_counterexample(D, t + 1, got.witness["S1"], got.witness["S2"])
    assert not path.with_suffix(".woke").exists()  # the answer did not wait for the sleeping cube
    pid = int(path.read_text())
    assert ended(pid), f"worker {pid} still runs the first cube"  # reaped by the pool's shutdown


def waits_for_the_stop(path, D, question, opts, cube, limit, stop=None):
    """The first cube waits on its task's deadline, whose limit is none, so only the driver's stop
    can end it (it writes what it saw to ``path``); every other cube starts once it has begun."""
    if cube == cubes.initial_cubes(question.model(D, opts))[0]:
        deadline, began = cubes.task_deadline(limit, stop), time.monotonic()
        path.with_suffix(".began").write_text("")
        while not deadline.expired() and time.monotonic() - began < 120:
            time.sleep(0.02)
        path.write_text(f"{deadline.expired()} {limit}")
        return {"status": "limit", "pair": None, "seconds": time.monotonic() - began, "worker": "w", "calls": 1}
    wait_until_exists(path.with_suffix(".began"))
    return cubes.run_cube(D, question, opts, cube, limit, stop)


def test_a_dask_worker_still_on_a_cube_stops_once_a_counterexample_is_found(tmp_path):
    """A Dask cluster's workers are not ours to kill: the cube still running is told to stop, and
    ends long before its limit (here none)."""
    distributed = pytest.importorskip("distributed")
    D = random_digraph(12, 0.5, 2)
    t = max(D.in_degrees)  # every pair is a counterexample to (t+1)-robustness
    path = tmp_path / "seen"
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                                  host="127.0.0.1") as cluster:
        got = cubes.solve_cubes(D, cubes.Question("r", t), Deadline(None),
                                parallel=Parallel(dask=cluster.scheduler_address),
                                task=functools.partial(waits_for_the_stop, path))
        assert got.status == "violation"
        assert defs.is_robust_counterexample(D, t + 1, got.witness["S1"], got.witness["S2"])
        assert wait_until_exists(path, 10.0)  # the cube asks every STOP_POLL_S; 10 s for a slow machine
        assert path.read_text() == "True None"  # it saw the stop, with no limit of its own


class _CutAfter:
    """A model's solve that answers its first ``k`` cubes and then reports the limit, as a deadline
    passing would, recording every cube it was given."""

    def __init__(self, model, k: int) -> None:
        self.real, self.k, self.given = model.solve, k, []

    def __call__(self, deadline, cube=()):
        self.given.append(cube)
        if len(self.given) > self.k:
            return "limit", None
        return self.real(deadline, cube)


def test_a_proof_cut_at_its_limit_resumes_from_its_open_cubes():
    """Within resuming(), a proof cut after two cubes keeps the cubes it had not refuted; asked again,
    the same question starts from exactly those, never solves a refuted cube again, and answers like
    the exhaustive engine (docstring of robustcheck/engines/cubes.py, *Resuming*)."""
    checked = 0
    for D in GRAPHS:
        for t, want in _levels(D):
            question = cubes.Question("r", t)
            every = cubes.initial_cubes(question.model(D, DEFAULTS))
            if len(every) < 4:
                continue
            with cubes.resuming():
                first = question.model(D, DEFAULTS)
                first.solve = cut = _CutAfter(first, 2)
                got = cubes.solve_cubes(D, question, Deadline(None), model=first)
                refuted = cut.given[:-1]
                if got.status == "violation":  # one of the first two cubes held the counterexample
                    assert want == "violation"
                    continue
                assert got.status == "limit" and len(refuted) == 2
                second = question.model(D, DEFAULTS)
                second.solve = again = _CutAfter(second, 10**9)
                got = cubes.solve_cubes(D, question, Deadline(None), model=second)
            assert got.status == want, (t, D.arcs())
            assert got.stats["cubes"]["resumed"] and got.stats["cubes"]["initial"] == len(every) - 2
            assert not set(again.given) & set(refuted)
            if want == "violation":
                assert defs.is_robust_counterexample(D, t + 1, got.witness["S1"], got.witness["S2"])
            else:
                assert again.given == every[2:]
            checked += 1
    assert checked >= 20


def test_nothing_is_resumed_outside_the_block_or_for_another_question():
    D = next(D for D in GRAPHS if D.n >= 8)
    t = optimize(D, "r", engine="exhaustive").lower - 1  # D is (t+1)-robust: every cube is refuted
    every = cubes.initial_cubes(cubes.Question("r", t).model(D, DEFAULTS))

    def cut_run(question):
        model = question.model(D, DEFAULTS)
        model.solve = _CutAfter(model, 1)
        return cubes.solve_cubes(D, question, Deadline(None), model=model)

    assert cut_run(cubes.Question("r", t)).status == "limit"
    again = cubes.solve_cubes(D, cubes.Question("r", t), Deadline(None))  # outside resuming(): from the start
    assert again.status == "none" and "resumed" not in again.stats["cubes"]
    assert again.stats["cubes"]["initial"] == len(every)
    with cubes.resuming():
        assert cut_run(cubes.Question("r", t)).status == "limit"
        other = cubes.solve_cubes(D, cubes.Question("r", t - 1), Deadline(None))  # another level
        assert "resumed" not in other.stats["cubes"]
        given = cubes.solve_cubes(D, cubes.Question("r", t), Deadline(None), cubes=every)  # the caller's cubes
        assert "resumed" not in given.stats["cubes"]
        same = cubes.solve_cubes(D, cubes.Question("r", t), Deadline(None))
        assert same.status == "none" and same.stats["cubes"]["resumed"]
        assert same.stats["cubes"]["initial"] == len(every) - 1


def holds_out_past(deadline_s, D, question, opts, cube, limit):
    """A cube task: the cubes with node 0 in S1 are solved; the others wait out the search's deadline
    of ``deadline_s`` seconds and come back at their limit, so they are still running when it passes."""
    if any(name == "x0" and value == 1 for name, value in cube):
        return cubes.run_cube(D, question, opts, cube, limit)
    time.sleep(deadline_s + 0.3)
    return {"status": "limit", "pair": None, "seconds": deadline_s + 0.3, "worker": "late", "calls": 1}


def test_a_proof_cut_on_a_process_pool_resumes_with_its_running_and_waiting_cubes():
    """On worker processes the open cubes are those still running or waiting at the limit; the
    resumed proof answers like the exhaustive engine."""
    if worker_count(2) < 2:
        pytest.skip("needs two worker processes (this process may use one core)")
    for D in (random_digraph(9, 0.6, 5), random_digraph(10, 0.5, 8)):
        for t, want in _levels(D):
            question = cubes.Question("r", t)
            every = cubes.initial_cubes(question.model(D, DEFAULTS))
            with cubes.resuming():
                cut = cubes.solve_cubes(D, question, Deadline(1.0), parallel=Parallel(workers=2), slice_s=30.0,
                                        task=functools.partial(holds_out_past, 1.0))
                if cut.status == "violation":
                    assert want == "violation"
                    continue
                assert cut.status == "limit"
                got = cubes.solve_cubes(D, question, Deadline(None), parallel=Parallel(workers=2))
            assert got.status == want, (t, D.arcs())
            assert got.stats["cubes"]["resumed"]
            # no cube is split before the deadline (30 s slices), so every cube was refuted or is still open
            assert got.stats["cubes"]["initial"] == len(every) - cut.stats["cubes"]["done"]
            if want == "violation":
                assert defs.is_robust_counterexample(D, t + 1, got.witness["S1"], got.witness["S2"])


def slow_first_cube(path, seconds, D, question, opts, cube, limit):
    """A cube task: the first cube notes each start in ``path`` (its worker's pid) and waits ``seconds``
    before it is solved, so a short deadline cuts the proof while it runs; other cubes are solved at once.
    The wait counts against the cube's own limit, as a solver's time would."""
    deadline, began = Deadline(limit), time.perf_counter()
    if cube == cubes.initial_cubes(question.model(D, opts))[0]:
        with open(path, "a") as out:
            out.write(f"{os.getpid()}\n")
        time.sleep(seconds)
    if deadline.expired():
        return {"status": "limit", "pair": None, "seconds": time.perf_counter() - began, "worker": f"{os.getpid()}:0",
                "calls": 1}
    return cubes.run_cube(D, question, opts, cube, deadline.remaining())


def stopped(pid, seconds=5.0):
    """Whether ``pid`` is seen stopped within ``seconds`` (a signal takes effect when the kernel next runs it)."""
    for _ in range(int(seconds / 0.02)):
        if process_state(pid) == "T":
            return True
        time.sleep(0.02)
    return False


def ended(pid, seconds=5.0):
    """Whether ``pid`` ends (is reaped) within ``seconds``."""
    for _ in range(int(seconds / 0.05)):
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return True
        time.sleep(0.05)
    return False


def _needs_paused_workers():
    if worker_count(2) < 2:
        pytest.skip("needs two worker processes (this process may use one core)")
    if not os.path.exists(f"/proc/{os.getpid()}/stat"):
        pytest.skip("reads process states from /proc")


def test_a_proof_cut_on_worker_processes_pauses_them_and_its_running_cube_goes_on(tmp_path):
    """Within resuming(), a limit stops (SIGSTOP) the workers of a split proof instead of killing them; asked
    again, the cube that was running goes on in its own worker, so it is never started twice, and the
    answer is the exhaustive engine's (docstring of robustcheck/engines/cubes.py, *Resuming*)."""
    _needs_paused_workers()
    checked = 0
    for D in (random_digraph(10, 0.5, 8), random_digraph(9, 0.6, 5)):
        for t, want in _levels(D):
            question = cubes.Question("r", t)
            starts = tmp_path / f"starts-{D.n}-{t}"
            task = functools.partial(slow_first_cube, starts, 1.5)
            with cubes.resuming():
                cut = cubes.solve_cubes(D, question, Deadline(0.5), parallel=Parallel(workers=2), task=task)
                if cut.status == "violation":  # found in another cube before the limit
                    assert want == "violation"
                    continue
                assert cut.status == "limit" and cut.stats["cubes"]["paused"] >= 1
                pid = int(starts.read_text().split()[0])
                assert stopped(pid)
                got = cubes.solve_cubes(D, question, Deadline(None), parallel=Parallel(workers=2), task=task)
            assert got.status == want, (t, D.arcs())
            assert got.stats["cubes"]["resumed"] and got.stats["cubes"]["continued"] >= 1
            assert starts.read_text().split() == [str(pid)]  # started once, finished by the same worker
            assert got.stats["cubes"]["splits"] == 0  # with no limit of its own, it went on whole
            if want == "violation":
                assert defs.is_robust_counterexample(D, t + 1, got.witness["S1"], got.witness["S2"])
            checked += 1
            assert ended(pid)  # the proof ended, and with it the pool it went on in
    assert checked >= 2


def test_paused_workers_are_killed_past_the_limit_on_paused_proofs_elsewhere_and_at_the_block_end(
        tmp_path, monkeypatch):
    """At most MAX_PAUSED proofs keep paused workers (the oldest keeps only its open cubes); a paused proof
    asked in this process starts its open cubes again; the block's end kills the workers still paused.
    Each resumed proof still answers like the exhaustive engine."""
    _needs_paused_workers()
    monkeypatch.setattr(cubes, "MAX_PAUSED", 1)
    graphs = [random_digraph(10, 0.5, 8), random_digraph(9, 0.6, 5), random_digraph(10, 0.6, 3)]
    questions = [cubes.Question("r", optimize(D, "r", engine="exhaustive").lower - 1) for D in graphs]
    pids = []
    with cubes.resuming():
        for k, (D, question) in enumerate(zip(graphs, questions)):
            starts = tmp_path / f"starts-{k}"
            cut = cubes.solve_cubes(D, question, Deadline(0.5), parallel=Parallel(workers=2),
                                    task=functools.partial(slow_first_cube, starts, 30.0))
            assert cut.status == "limit" and cut.stats["cubes"]["paused"] >= 1
            pids.append(int(starts.read_text().split()[0]))
            assert stopped(pids[-1])
            if k:
                assert ended(pids[k - 1])  # the proof paused before it keeps only its open cubes
        # the first proof (cubes only) on workers again, the second (paused) in this process
        for D, question, parallel in ((graphs[0], questions[0], Parallel(workers=2)), (graphs[1], questions[1], None)):
            got = cubes.solve_cubes(D, question, Deadline(None), parallel=parallel)
            assert got.status == "none" and got.stats["cubes"]["resumed"]
            assert "continued" not in got.stats["cubes"]
        assert ended(pids[1])  # killed once its proof went on without it
        assert stopped(pids[2])
    assert ended(pids[2])


class _EndsOnFile(Deadline):
    """A search deadline that passes once ``path`` exists (a worker writes it), so a test decides exactly
    which cube comes back after the limit."""

    def __init__(self, path) -> None:
        super().__init__(60.0)
        self.path = path

    def expired(self) -> bool:
        return self.path.exists() or super().expired()

    def remaining(self):
        return 0.0 if self.path.exists() else super().remaining()


def logs_its_cubes(path, D, question, opts, cube, limit):
    """A cube task that appends (phase, cube, status) to ``path`` once each cube ends. Before the file
    ``path``.phase2 exists, the first cube waits 5 s, and a cube with a limit of its own (a tail cube) writes
    ``path``.ended, which ends the search (:class:`_EndsOnFile`), and comes back at its limit; from then on
    every cube is solved."""
    phase = 2 if path.with_suffix(".phase2").exists() else 1
    began = time.perf_counter()
    if phase == 1 and cube == cubes.initial_cubes(question.model(D, opts))[0]:
        time.sleep(5.0)
    if phase == 1 and limit is not None:
        path.with_suffix(".ended").write_text("")
        result = {"status": "limit", "pair": None, "seconds": time.perf_counter() - began,
                  "worker": f"{os.getpid()}:0", "calls": 1}
    else:
        result = cubes.run_cube(D, question, opts, cube, limit)
    with open(path, "a") as out:
        out.write(repr((phase, cube, result["status"])) + "\n")
    return result


def test_a_paused_proof_also_solves_the_cubes_that_came_back_at_its_limit(tmp_path):
    """The open cubes of a paused proof are the running ones and also those waiting or come back at the
    limit; resumed, it has every cube it had not refuted answered before it says none."""
    _needs_paused_workers()
    import ast

    for D in (random_digraph(10, 0.5, 8), random_digraph(9, 0.6, 5)):
        t = optimize(D, "r", engine="exhaustive").lower - 1  # D is (t+1)-robust: the answer is none
        question = cubes.Question("r", t)
        log = tmp_path / f"log-{D.n}-{len(D.arcs())}"
        task = functools.partial(logs_its_cubes, log)
        with cubes.resuming():
            cut = cubes.solve_cubes(D, question, _EndsOnFile(log.with_suffix(".ended")), parallel=Parallel(workers=2),
                                    task=task)
            assert cut.status == "limit" and cut.stats["cubes"]["paused"] >= 1
            log.with_suffix(".phase2").write_text("")
            got = cubes.solve_cubes(D, question, Deadline(None), parallel=Parallel(workers=2), task=task)
        assert got.status == "none" and got.stats["cubes"]["continued"] >= 1
        ended_cubes = [ast.literal_eval(line) for line in log.read_text().splitlines()]
        assert any(phase == 1 and status == "limit" for phase, _, status in ended_cubes)
        refuted = {cube for _, cube, status in ended_cubes if status == "none"}

        def covered(cube):  # refuted itself, or each part of its split (on its first free node) is
            node = cubes.next_free(cube, D.n)
            return cube in refuted or (node is not None and all(covered(p) for p in cubes.split(cube, node)))

        assert all(covered(cube) for cube in cubes.initial_cubes(question.model(D, DEFAULTS)))
