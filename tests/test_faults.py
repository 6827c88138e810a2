"""Fault injection: killed parents, racers and Dask workers, no temporary folder, a silent scheduler.

Each test starts its own small driver process (``python -c``) with TMPDIR
pointed at a folder of its own, learns its children's pids from files the
children write into ``tmp_path``, injects the fault, and then checks the
state: every child it started is gone, its TMPDIR is empty, and nothing was
printed that should not be (issue 18, items 5, 7, 8 and 9).
"""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import pytest
from conftest import ROOT, process_state, random_digraph

from robustcheck.engines import Deadline, Search, portfolio
from robustcheck.errors import InvalidParameter

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="parent-death signals are Linux's")

#: The racers of the drivers: each writes its pid into PIDS, then spins (100% CPU) forever.
SPIN = """
import os, sys, time
PIDS = sys.argv[1]
def spin(*args):
    open(os.path.join(PIDS, str(os.getpid())), "w").close()
    while True:
        pass
"""

RACE_DRIVER = SPIN + """
from robustcheck.engines import Deadline, portfolio
try:
    portfolio.race([portfolio.Racer("a", spin), portfolio.Racer("b", spin)], Deadline(None))
except KeyboardInterrupt:
    sys.exit(130)
"""

POOL_DRIVER = SPIN + """
from robustcheck.executor import open_executor
try:
    with open_executor(2) as pool:
        for future in [pool.submit(spin) for _ in range(2)]:
            future.result()
except KeyboardInterrupt:
    sys.exit(130)
"""

#: Cube workers paused by a cut proof (robustcheck/engines/cubes.py, *Resuming*): both spin on a whole cube,
#: the proof's limit passes, and the driver waits with them stopped (SIGSTOP), as measure's climb would.
PAUSED_DRIVER = SPIN + """
from robustcheck.engines import Deadline, Parallel, cubes
from robustcheck.families import random_digraph
def spin_cube(D, question, opts, cube, limit):
    spin()
try:
    with cubes.resuming():
        cut = cubes.solve_cubes(random_digraph(10, 0.5, 8), cubes.Question("r", 1), Deadline(0.5),
                                parallel=Parallel(workers=2), task=spin_cube)
        assert cut.status == "limit" and cut.stats["cubes"]["paused"] == 2, cut.stats
        open(PIDS + ".paused", "w").close()
        time.sleep(600)
except KeyboardInterrupt:
    sys.exit(130)
"""


def alive(pid: int) -> bool:
    """Whether ``pid`` is a live process (a zombie, dead but not yet reaped, is not)."""
    return process_state(pid) not in (None, "Z", "X")


def wait_for(condition, seconds: float) -> bool:
    """Poll ``condition`` until it holds or ``seconds`` pass (a bound that only stops a hang)."""
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if condition():
            return True
        time.sleep(0.02)
    return condition()


def start_driver(script: str, tmp_path: Path, children: int) -> tuple[subprocess.Popen, list[int], Path]:
    """The driver, its TMPDIR (empty) and the pids of its ``children`` once each is running."""
    pids, tmpdir = tmp_path / "pids", tmp_path / "tmp"
    pids.mkdir()
    tmpdir.mkdir()
    driver = subprocess.Popen([sys.executable, "-c", script, str(pids)], cwd=ROOT, stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True, env={**os.environ, "TMPDIR": str(tmpdir)})
    try:
        assert wait_for(lambda: len(list(pids.iterdir())) >= children, 60), driver.stderr
    except BaseException:
        driver.kill()
        driver.communicate()
        raise
    return driver, [int(p.name) for p in pids.iterdir()], tmpdir


def cleanup(driver: subprocess.Popen, pids: list[int]) -> None:
    """Never leave the driver or a spinner behind, even when a test fails."""
    if driver.poll() is None:
        driver.kill()
        driver.communicate()
    for pid in pids:
        if alive(pid):
            os.kill(pid, signal.SIGKILL)


@pytest.mark.parametrize("script", (RACE_DRIVER, POOL_DRIVER), ids=("racers", "pool-workers"))
@pytest.mark.parametrize("fault", (signal.SIGKILL, signal.SIGTERM, signal.SIGHUP), ids=("KILL", "TERM", "HUP"))
def test_children_die_with_their_killed_parent(script, fault, tmp_path):
    """Items 5 and 9: racers and pool workers die with their parent, however it dies, and leave no folder."""
    driver, pids, tmpdir = start_driver(script, tmp_path, 2)
    try:
        assert all(alive(pid) for pid in pids)
        driver.send_signal(fault)
        driver.communicate(timeout=30)
        assert wait_for(lambda: not any(alive(pid) for pid in pids), 2), [p for p in pids if alive(p)]
        assert list(tmpdir.iterdir()) == []
    finally:
        cleanup(driver, pids)


@pytest.mark.parametrize("script", (RACE_DRIVER, POOL_DRIVER), ids=("racers", "pool-workers"))
def test_ctrl_c_stops_the_children_and_no_child_prints_a_traceback(script, tmp_path):
    """Item 8: SIGINT is the parent's; the children ignore it from their first instruction, and the parent
    stops them (the pool's workers too, though their tasks never end)."""
    driver, pids, tmpdir = start_driver(script, tmp_path, 2)
    try:
        driver.send_signal(signal.SIGINT)
        _, err = driver.communicate(timeout=30)
        assert driver.returncode == 130
        assert "Traceback" not in err and "KeyboardInterrupt" not in err, err
        assert not any(alive(pid) for pid in pids)
        assert list(tmpdir.iterdir()) == []
    finally:
        cleanup(driver, pids)


@pytest.mark.parametrize("fault", (signal.SIGKILL, signal.SIGTERM, signal.SIGINT), ids=("KILL", "TERM", "INT"))
def test_paused_cube_workers_die_with_their_parent(fault, tmp_path):
    """Workers that a cut proof paused (SIGSTOP) still die with their parent, by its parent-death SIGKILL or,
    on Ctrl-C, killed as resuming() ends; no traceback, no folder."""
    if os.cpu_count() is None or len(os.sched_getaffinity(0)) < 2:
        pytest.skip("needs two worker processes (this process may use one core)")
    driver, pids, tmpdir = start_driver(PAUSED_DRIVER, tmp_path, 2)
    try:
        assert wait_for(lambda: (tmp_path / "pids.paused").exists(), 60), driver.stderr
        assert wait_for(lambda: all(process_state(pid) == "T" for pid in pids), 5)
        driver.send_signal(fault)
        _, err = driver.communicate(timeout=30)
        if fault == signal.SIGINT:
            assert driver.returncode == 130
            assert "Traceback" not in err and "KeyboardInterrupt" not in err, err
        assert wait_for(lambda: not any(alive(pid) for pid in pids), 2), [p for p in pids if alive(p)]
        assert list(tmpdir.iterdir()) == []
    finally:
        cleanup(driver, pids)


def suicide(dl: Deadline) -> Search:
    os.kill(os.getpid(), signal.SIGKILL)
    return Search("none")


def answer(dl: Deadline) -> Search:
    time.sleep(0.2)
    return Search("violation", {"S1": {0}, "S2": {1}})


def test_a_racer_killed_by_sigkill_loses_and_leaves_nothing(tmp_path, monkeypatch):
    """kill -9 of a racer: the race reports its death and the other racer wins."""
    if not portfolio.can_race():
        pytest.skip("this process cannot start racers")
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    search, info = portfolio.race([portfolio.Racer("killed", suicide), portfolio.Racer("answer", answer)],
                                  Deadline(60))
    assert info["winner"] == "answer" and search.status == "violation"
    assert "died" in info["racers"]["killed"]["error"]
    assert list(tmp_path.iterdir()) == []


def test_a_race_needs_no_temporary_folder(tmp_path, monkeypatch):
    """Item 9: with no temporary folder at all, a raced question is still answered."""
    if not (portfolio.can_race() and portfolio.pb_available()):
        pytest.skip("no race here (one core, a daemon, or no pb extra)")
    from robustcheck.api import verify

    missing = tmp_path / "missing"
    monkeypatch.setattr(tempfile, "tempdir", str(missing))  # what gettempdir() answers: a folder that is not there
    monkeypatch.setenv("TMPDIR", str(missing))
    monkeypatch.setattr(portfolio, "PROBE_S", 0.0)  # every question goes to a race
    D = random_digraph(24, 0.5, 3)
    result = verify(D, "r-robust", r=3, engine="portfolio")
    assert result.stats["raced"] is True
    assert result.verdict is verify(D, "r-robust", r=3, engine="pb").verdict
    assert not missing.exists()


@pytest.fixture
def silent_scheduler():
    """A local socket that accepts connections and never answers (a hung Dask scheduler)."""
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(8)
    accepted: list[socket.socket] = []
    stop = threading.Event()

    def accept() -> None:
        server.settimeout(0.1)
        while not stop.is_set():
            try:
                accepted.append(server.accept()[0])
            except OSError:
                continue

    thread = threading.Thread(target=accept, daemon=True)
    thread.start()
    yield f"tcp://127.0.0.1:{server.getsockname()[1]}"
    stop.set()
    thread.join(5)
    for conn in accepted:
        conn.close()
    server.close()


def test_a_scheduler_that_never_answers_gives_an_error_within_the_deadline(silent_scheduler):
    """Item 7: every Dask call runs under the deadline; a hung scheduler is a one-line error."""
    pytest.importorskip("distributed")
    if not portfolio.pb_available():
        pytest.skip("the cube split needs the pb extra")
    from robustcheck.engines import Parallel, cubes

    D = random_digraph(12, 0.5, 1)
    box: dict = {}

    def run() -> None:
        try:  # the cube split itself (verify's probe would answer this small question first)
            cubes.solve_cubes(D, cubes.Question("r", 2), Deadline(0.5), parallel=Parallel(dask=silent_scheduler))
        except Exception as error:
            box["error"] = error

    thread = threading.Thread(target=run, daemon=True)
    thread.start()
    thread.join(30)  # only stops a hang: the state is what is asserted
    assert not thread.is_alive(), "verify hung on a scheduler that never answers"
    assert isinstance(box.get("error"), InvalidParameter)
    assert "did not answer" in str(box["error"]) and "\n" not in str(box["error"])


DASK_DRIVER = """
import json, os, signal, sys
from pathlib import Path
OUT = Path(sys.argv[1])

def killer(D, question, opts, cube, limit, stop=None):
    # a cube task whose first call anywhere SIGKILLs its own worker process; the others solve the cube
    from robustcheck.engines.cubes import run_cube
    (OUT / "pids" / str(os.getpid())).touch()
    try:
        os.close(os.open(str(OUT / "killed"), os.O_CREAT | os.O_EXCL))
    except FileExistsError:
        return run_cube(D, question, opts, cube, limit, stop)
    os.kill(os.getpid(), signal.SIGKILL)

if __name__ == "__main__":
    from distributed import LocalCluster
    sys.path.insert(0, "tests")
    from conftest import random_digraph
    from robustcheck.engines import Deadline, Parallel, cubes
    from robustcheck.engines.pb import decide_level
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster:
        D = random_digraph(14, 0.5, 2)
        got = cubes.solve_cubes(D, cubes.Question("r", 2), Deadline(120),
                                parallel=Parallel(dask=cluster.scheduler_address), task=killer)
        want = decide_level(D, 2, Deadline(None))
        print(json.dumps({"got": got.status, "want": want.status}))
"""


@pytest.mark.slow
def test_a_dask_worker_killed_by_sigkill_is_replaced_and_the_answer_stands(tmp_path):
    """kill -9 of a Dask worker mid-task: the cluster retries the cube, the answer is the in-process one,
    and once the run ends no worker process and nothing in TMPDIR is left."""
    pytest.importorskip("distributed")
    if not portfolio.pb_available():
        pytest.skip("the cube split needs the pb extra")
    (tmp_path / "pids").mkdir()
    tmpdir, scratch = tmp_path / "tmp", tmp_path / "dask"
    tmpdir.mkdir()
    env = {**os.environ, "TMPDIR": str(tmpdir), "DASK_TEMPORARY_DIRECTORY": str(scratch)}
    done = subprocess.run([sys.executable, "-c", DASK_DRIVER, str(tmp_path)], cwd=ROOT, capture_output=True,
                          text=True, timeout=240, env=env)
    assert done.returncode == 0, done.stderr[-2000:]
    answer = json.loads(done.stdout.strip().splitlines()[-1])
    assert answer["got"] == answer["want"]
    assert (tmp_path / "killed").exists()  # the fault really happened
    pids = [int(p.name) for p in (tmp_path / "pids").iterdir()]
    assert len(pids) >= 2  # the killed worker, and the ones that solved the cubes
    assert wait_for(lambda: not any(alive(pid) for pid in pids), 5), [p for p in pids if alive(p)]
    assert list(tmpdir.iterdir()) == []


@pytest.mark.parametrize("address", ("bogus", "", "http://x", "tcp://host:99999"))
def test_a_malformed_dask_address_is_a_one_line_error(address, tmp_path):
    """Item 7: --dask bogus, '' and http://x are usage errors (exit 2, no traceback), in the API too."""
    from robustcheck.api import verify

    with pytest.raises(InvalidParameter, match="not a Dask scheduler address"):
        verify(random_digraph(6, 0.5, 1), "r-robust", r=1, dask=address)
    graph = tmp_path / "g.txt"
    graph.write_text("a b\nb a\n")
    done = subprocess.run([sys.executable, "-m", "robustcheck", "verify", str(graph), "--property", "r-robust",
                           "-r", "1", "--dask", address], cwd=ROOT, capture_output=True, text=True, timeout=60,
                          env={**os.environ, "TMPDIR": str(tmp_path)})
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert "not a Dask scheduler address" in done.stderr and done.stdout == ""



def sleeper(dl: Deadline) -> Search:
    time.sleep(60)
    return Search("none")


def test_a_ctrl_c_delivered_as_the_fork_ends_still_stops_the_racer(monkeypatch):
    """SIGINT is blocked across each fork; a Ctrl-C that came meanwhile arrives as the block ends, after
    the child exists. The race must stop that child too (it is registered before it is started)."""
    if not portfolio.can_race():
        pytest.skip("this process cannot start racers")
    from contextlib import contextmanager

    @contextmanager
    def interrupt_at_the_end():
        yield
        raise KeyboardInterrupt

    started: list = []
    real_start = portfolio.multiprocessing.get_context("fork").Process.start

    def start(self):
        real_start(self)
        started.append(self.pid)

    monkeypatch.setattr(portfolio, "interrupts_blocked", interrupt_at_the_end)
    monkeypatch.setattr(portfolio.multiprocessing.get_context("fork").Process, "start", start)
    with pytest.raises(KeyboardInterrupt):
        portfolio.race([portfolio.Racer("a", sleeper), portfolio.Racer("b", sleeper)], Deadline(60))
    assert len(started) == 1 and not alive(started[0])
