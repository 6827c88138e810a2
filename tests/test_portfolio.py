"""The portfolio (what ``auto`` uses above the exhaustive range): same answers, clean races.

Verdicts and optimal values agree with the exhaustive engine whether the
probe answers or the question is raced (PROBE_S = 0 forces every question
into a race); every certificate is re-checked by the front end and here.
A race stops its losers (SIGTERM, then SIGKILL for one that ignores it),
leaves no child process and no temporary file, and a time limit gives
``unknown``.
"""

from __future__ import annotations

import signal
import sys
import time
from pathlib import Path

import pytest
from conftest import child_pids, random_cases, random_digraph
from conftest import recheck_pair as recheck

from robustcheck.api import optimize, verify
from robustcheck.engines import Deadline, Search, choose_engine, portfolio
from robustcheck.errors import InternalError
from robustcheck.properties import RRobust, RSRobust
from robustcheck.result import Verdict

CASES = list(random_cases(60, 10, seed=41, n_min=2))


@pytest.fixture(autouse=True)
def no_children_left():
    """After each test, this process has no child that it did not have before the test (multiprocessing's
    view and Linux /proc): every racer was stopped and reaped."""
    import multiprocessing

    before = child_pids()
    yield
    assert multiprocessing.active_children() == []
    assert child_pids() - before == set()


@pytest.fixture
def raced(monkeypatch):
    """Every question goes to a race (no in-process probe)."""
    if not portfolio.can_race():
        pytest.skip("this process cannot start racers (one core, or a daemon)")
    if not portfolio.pb_available():
        pytest.skip("the pb extra (Exact) is not installed: without it the portfolio is the SAT engine, no race")
    monkeypatch.setattr(portfolio, "PROBE_S", 0.0)
    monkeypatch.setattr(portfolio, "RS_SAT_ONLY", None)  # (r,s) questions race too
    return monkeypatch


@pytest.fixture
def search_raced(monkeypatch):
    """Every question goes to a race at once; (r,s) questions race SAT against the local search (the default
    route after the probe)."""
    if not portfolio.can_race():
        pytest.skip("this process cannot start racers (one core, or a daemon)")
    monkeypatch.setattr(portfolio, "PROBE_S", 0.0)
    monkeypatch.setattr(portfolio, "RS_SEARCH_AFTER_S", 0.0)
    assert portfolio.RS_SEARCH and portfolio.RS_SAT_ONLY is not None
    return monkeypatch


def _s_star_matches_exhaustive(D, r: int):
    """The portfolio's s*(r) and s*(r + 1) have the exhaustive engine's bounds, and each witness re-checks;
    returns the exhaustive s*(r + 1)."""
    for rr in (r, r + 1):
        want = optimize(D, "s", engine="exhaustive", r=rr)
        got = optimize(D, "s", engine="portfolio", r=rr)
        assert (got.lower, got.upper) == (want.lower, want.upper), (rr, D.arcs())
        if got.witness:
            assert recheck(D, got.witness, rr, got.upper + 1)
    return want


@pytest.mark.parametrize("forced", (None, "raced", "search_raced"), ids=("probe", "race", "race-search"))
def test_verdicts_and_values_match_exhaustive(forced, request):
    if forced:
        request.getfixturevalue(forced)
    for n, p, seed in CASES[::2] if forced else CASES:
        D = random_digraph(n, p, seed)
        want = optimize(D, "r", engine="exhaustive")
        got = optimize(D, "r", engine="portfolio")
        assert (got.lower, got.upper) == (want.lower, want.upper)
        assert got.engine.startswith("portfolio")
        if got.witness:
            assert recheck(D, got.witness, got.upper + 1)
        r = max(want.lower, 1)
        want_s = _s_star_matches_exhaustive(D, r)
        for rr in (want.lower, want.lower + 1):
            result = verify(D, "r-robust", r=rr, engine="portfolio")
            assert result.verdict is verify(D, "r-robust", r=rr, engine="exhaustive").verdict
            if result.verdict is Verdict.FAILS:
                assert recheck(D, result.certificate, rr)
        result = verify(D, "rs-robust", r=r, s=want_s.lower + 1 if want_s.lower < n else n, engine="portfolio")
        assert result.verdict is verify(D, "rs-robust", r=r, s=min(want_s.lower + 1, n), engine="exhaustive").verdict


def test_r_asks_the_cheap_end_once_before_its_local_search(monkeypatch):
    """On the graphs where the portfolio's r(D) runs its local search (the size threshold lowered here), one
    question at the cheap pairs' value comes first (PROBE_S, raised so that no machine's speed changes the
    outcome): where that value is r(D) its proof ends the optimisation and no search runs; elsewhere the
    value still matches the exhaustive engine's and the witness re-checks."""
    from robustcheck.engines.sat.pairs import cheap_pairs
    from robustcheck.pairs import known, r_value

    monkeypatch.setattr(portfolio, "SEARCH_MIN_NODES", 2)
    monkeypatch.setattr(portfolio, "PROBE_S", 60.0)
    seen = {True: 0, False: 0}
    for n, p, seed in CASES:
        D = random_digraph(n, p, seed)
        if not portfolio.worth_searching(D):
            continue
        want = optimize(D, "r", engine="exhaustive").lower
        cheap = min(known(r_value(D, *pair)) for pair in cheap_pairs(D))
        got = portfolio.robustness(D, Deadline(None))
        assert (got.lower, got.upper) == (want, want), D.arcs()
        if got.witness:
            assert recheck(D, got.witness, want + 1)
        first = got.stats["levels"][0]
        assert first["level"] == cheap - 1, got.stats
        if cheap == want:
            assert first["status"] == "none" and "local_search" not in got.stats, got.stats
        seen[cheap == want] += 1
    assert seen[True] and seen[False], seen


def test_an_open_r_question_on_a_dense_graph_goes_to_cubes_on_every_core(raced):
    """Past the probe, an r question on a graph whose final proof pb splits into cubes (dense, n >= 30,
    not a circulant) goes to pb's cubes on local worker processes instead of a race (SPLIT_DENSE,
    measured in reports/cubes.md); with SPLIT_DENSE off it is raced. The verdicts are pb's own, and
    the counterexample re-checks."""
    from robustcheck.engines import pb

    D = random_digraph(30, 0.5, 11)
    assert pb.uses_cubes(D)
    r = optimize(D, "r", engine="pb").lower
    for split in (True, False):
        raced.setattr(portfolio, "SPLIT_DENSE", split)
        held = verify(D, "r-robust", r=r, engine="portfolio")
        failed = verify(D, "r-robust", r=r + 1, engine="portfolio")
        assert (held.verdict, failed.verdict) == (Verdict.HOLDS, Verdict.FAILS)
        assert recheck(D, failed.certificate, r + 1)
        for result in (held, failed):
            assert result.stats["raced"] is not split
            assert result.stats.get("split", False) is split
            assert result.engine == ("portfolio(pb)" if split else f"portfolio({result.stats['winner']})")


def test_the_result_names_the_winner_and_the_racers(raced):
    D = random_digraph(12, 0.5, 4)  # in-degrees >= 2: no linear-time answer (engines/linear.py), so a race
    assert portfolio.linear.decide_pairs(D, 2) is None
    result = verify(D, "r-robust", r=2, engine="portfolio")
    assert result.engine in ("portfolio(pb)", "portfolio(sat)")
    assert result.stats["raced"] is True
    racers = result.stats["racers"]
    assert result.engine == f"portfolio({result.stats['winner']})"
    assert racers[result.stats["winner"]]["won"] is True


def test_open_rs_questions_go_on_with_sat_alone(monkeypatch):
    """With the local search off (RS_SEARCH), an (r,s) question (s >= 2) still open after the probe is not
    raced: SAT goes on in this process and proves or refutes it; with the routing off it is raced against
    pb. Both answers match exhaustive."""
    if not portfolio.pb_available():
        pytest.skip("the pb extra (Exact) is not installed: without it there is no race to skip")
    monkeypatch.setattr(portfolio, "PROBE_S", 0.0)
    monkeypatch.setattr(portfolio, "RS_SEARCH", False)
    D = random_digraph(12, 0.5, 4)
    r = 2
    star = optimize(D, "s", engine="exhaustive", r=r).lower
    asked = 0
    for s in (star, star + 1):
        if not 2 <= s <= D.n or portfolio.linear.decide_pairs(D, r, s) is not None:
            continue
        asked += 1
        want = verify(D, "rs-robust", r=r, s=s, engine="exhaustive").verdict
        result = verify(D, "rs-robust", r=r, s=s, engine="portfolio")
        assert (result.verdict, result.engine, result.stats["raced"]) == (want, "portfolio(sat)", False)
        if portfolio.can_race():
            monkeypatch.setattr(portfolio, "RS_SAT_ONLY", None)
            raced = verify(D, "rs-robust", r=r, s=s, engine="portfolio")
            assert (raced.verdict, raced.stats["raced"]) == (want, True)
            assert raced.engine in ("portfolio(sat)", "portfolio(pb)")
            monkeypatch.undo()
            monkeypatch.setattr(portfolio, "PROBE_S", 0.0)
            monkeypatch.setattr(portfolio, "RS_SEARCH", False)
    assert asked == 2  # a proof (s*) and a counterexample (s* + 1), neither with a linear-time answer


@pytest.fixture
def stalled_sat(monkeypatch):
    """Every question is raced at once, and SAT's (r,s) solves never answer: each one sleeps until its
    deadline (or until the race stops it) and says ``limit``. What the race then answers is the local
    search's."""
    if not portfolio.can_race():
        pytest.skip("this process cannot start racers (one core, or a daemon)")
    from robustcheck.engines.sat import pairs as sat_pairs

    def stalled(self, assumptions, deadline):
        remaining = deadline.remaining()
        time.sleep(3600 if remaining is None else remaining)
        return "limit", None

    monkeypatch.setattr(portfolio, "PROBE_S", 0.0)
    monkeypatch.setattr(portfolio, "RS_SEARCH_AFTER_S", 0.0)
    monkeypatch.setattr(sat_pairs.RSFormula, "solve", stalled)
    return monkeypatch


def test_an_open_rs_question_races_sat_against_the_local_search(stalled_sat):
    """By default SAT races heuristics.rs_witness on the second core. With SAT stalled, every refuted
    question is refuted by the search, whose counterexample the front end re-checks like any other;
    a question that holds is never answered by it (the search proves nothing), so it ends unknown."""
    from robustcheck.theorems import recognise_circulant

    refuted = held = 0
    for n, p, seed in CASES[:24]:
        D = random_digraph(n, p, seed)
        if n < 6 or recognise_circulant(D) is not None:  # complete graphs are circulants: not raced
            continue
        r = max(optimize(D, "r", engine="exhaustive").lower, 1)
        star = optimize(D, "s", engine="exhaustive", r=r).lower
        for s in (star, star + 1):
            if not 2 <= s <= n or portfolio.linear.decide_pairs(D, r, s) is not None:
                continue
            want = verify(D, "rs-robust", r=r, s=s, engine="exhaustive").verdict
            limit = 30 if want == Verdict.FAILS else 0.5  # the search finds its counterexamples in milliseconds
            result = verify(D, "rs-robust", r=r, s=s, engine="portfolio", time_limit=limit)
            if want == Verdict.FAILS:
                assert result.stats["raced"] is True
                assert (result.verdict, result.engine, result.stats["winner"]) == (Verdict.FAILS, "portfolio(search)", "search")
                assert recheck(D, result.certificate, r, s)
                refuted += 1
            else:
                assert result.verdict == Verdict.UNKNOWN
                # The 0.5 s may pass before the race starts on a loaded machine: then no race, and still unknown.
                assert result.stats.get("winner", "none") in ("none", "sat")
                assert result.stats.get("racers", {}).get("search", {"status": "limit"})["status"] == "limit"
                held += 1
    assert refuted >= 5 and held >= 3


def test_short_questions_and_circulants_are_not_raced_against_the_search(stalled_sat):
    """SAT keeps an (r,s) question in this process for RS_SEARCH_AFTER_S before the race: one it answers
    by then is not raced. A circulant's question is never raced against the search (with SAT stalled it
    ends unknown even where a counterexample exists)."""
    from robustcheck import families
    from robustcheck.engines.sat import pairs as sat_pairs

    C = families.circulant(13, 4)
    r = max(optimize(C, "r", engine="exhaustive").lower, 1)
    star = optimize(C, "s", engine="exhaustive", r=r).lower
    assert 2 <= star + 1 <= C.n and portfolio.linear.decide_pairs(C, r, star + 1) is None
    result = verify(C, "rs-robust", r=r, s=star + 1, engine="portfolio", time_limit=0.5)
    assert (result.verdict, result.stats["raced"]) == (Verdict.UNKNOWN, False)
    stalled_sat.undo()
    stalled_sat.setattr(portfolio, "PROBE_S", 0.0)
    calls = []
    solve = sat_pairs.RSFormula.solve
    stalled_sat.setattr(sat_pairs.RSFormula, "solve", lambda self, *a: calls.append(1) or solve(self, *a))
    D = random_digraph(12, 0.5, 4)
    star = optimize(D, "s", engine="exhaustive", r=2).lower
    result = verify(D, "rs-robust", r=2, s=star + 1, engine="portfolio")
    assert (result.verdict, result.engine, result.stats["raced"]) == (Verdict.FAILS, "portfolio(sat)", False)
    assert len(calls) == 2  # the probe's solve (cut at once) and the in-process one that answered


def test_without_a_race_an_open_rs_question_stays_with_sat(monkeypatch):
    """Where no race is possible (one core, a daemon), RS_SEARCH changes nothing: SAT answers in-process."""
    monkeypatch.setattr(portfolio, "PROBE_S", 0.0)
    monkeypatch.setattr(portfolio, "can_race", lambda: False)
    D = random_digraph(12, 0.5, 4)
    r = 2
    star = optimize(D, "s", engine="exhaustive", r=r).lower
    result = verify(D, "rs-robust", r=r, s=star + 1, engine="portfolio")
    assert (result.verdict, result.engine, result.stats["raced"]) == (Verdict.FAILS, "portfolio(sat)", False)


def test_one_formula_for_the_whole_s_star_descent_gives_the_same_values(monkeypatch):
    """REUSE_RS_FORMULA (off by default) asks every bound of the s* descent of one SAT formula: s*(r)
    still matches the exhaustive engine, at r(D) and r(D) + 1."""
    monkeypatch.setattr(portfolio, "REUSE_RS_FORMULA", True)
    for n, p, seed in CASES[::3]:
        D = random_digraph(n, p, seed)
        r = max(optimize(D, "r", engine="exhaustive").lower, 1)
        _s_star_matches_exhaustive(D, r)


def test_auto_uses_exhaustive_on_small_graphs_and_the_portfolio_above():
    from robustcheck.engines import AUTO_EXHAUSTIVE_MAX_NODES, AUTO_EXHAUSTIVE_RS_MAX_NODES

    small, large = random_digraph(AUTO_EXHAUSTIVE_MAX_NODES, 0.3, 1), random_digraph(AUTO_EXHAUSTIVE_RS_MAX_NODES + 1, 0.3, 1)
    assert choose_engine(small, RRobust) == "exhaustive"
    assert choose_engine(large, RRobust) == "portfolio"
    assert choose_engine(large, RSRobust) == "portfolio"
    assert choose_engine(random_digraph(AUTO_EXHAUSTIVE_RS_MAX_NODES, 0.3, 1), RSRobust) == "exhaustive"
    assert verify(large, "r-robust", r=1).engine.startswith("portfolio")


# -- the race itself ---------------------------------------------------------------------------

def quick(dl: Deadline) -> Search:
    return Search("none", stats={"who": "quick"})


#: Where the sleeping racers leave a mark if they ever finish their sleep (set by the tests that race them;
#: a forked racer inherits it). No mark means the race stopped them instead of waiting for them.
FINISHED: Path | None = None


def _finished(name: str) -> None:
    if FINISHED is not None:
        (FINISHED / f"{name}-finished").touch()


def sleeper(dl: Deadline) -> Search:
    time.sleep(60)
    _finished("sleeper")
    return Search("none")


def stubborn(dl: Deadline) -> Search:
    """Ignores SIGTERM and sleeps."""
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    time.sleep(60)
    _finished("stubborn")
    return Search("none")


def broken(dl: Deadline) -> Search:
    raise RuntimeError("this racer always fails")


@pytest.fixture
def can_race():
    if not portfolio.can_race():
        pytest.skip("this process cannot start racers")


@pytest.fixture
def marks(tmp_path, monkeypatch) -> Path:
    folder = tmp_path / "marks"
    folder.mkdir()
    monkeypatch.setattr(sys.modules[__name__], "FINISHED", folder)
    return folder


def test_first_answer_wins_and_losers_are_stopped(can_race, own_temp_root, marks):
    search, info = portfolio.race([portfolio.Racer("sleeper", sleeper), portfolio.Racer("stubborn", stubborn),
                                   portfolio.Racer("quick", quick)], Deadline(30))
    assert search.status == "none" and search.stats["who"] == "quick"
    assert info["winner"] == "quick"
    # The sleepers were stopped, not waited for: neither sent an answer, and the autouse fixture finds
    # no child left. This test's own temporary root is empty: the race makes no temporary files or folders.
    assert set(info["racers"]) == {"quick"}
    assert list(marks.iterdir()) == []
    assert list(own_temp_root.iterdir()) == []


def test_a_time_limit_stops_every_racer(can_race, own_temp_root, marks):
    search, info = portfolio.race([portfolio.Racer("a", sleeper), portfolio.Racer("b", stubborn)], Deadline(0.3))
    assert search.status == "limit" and info["winner"] is None
    assert info["racers"] == {}  # neither answered: both were stopped at the deadline
    assert list(marks.iterdir()) == []
    assert list(own_temp_root.iterdir()) == []


def test_a_failing_racer_loses_and_all_failing_is_an_error(can_race):
    _, info = portfolio.race([portfolio.Racer("broken", broken), portfolio.Racer("quick", quick)], Deadline(30))
    assert info["winner"] == "quick" and "always fails" in info["racers"]["broken"]["error"]
    with pytest.raises(InternalError, match="every racer failed"):
        portfolio.race([portfolio.Racer("a", broken), portfolio.Racer("b", broken)], Deadline(30))


def test_time_limits_give_unknown_or_the_truth(raced):
    for n, p, seed in [(26, 0.5, 1), (30, 0.6, 2)]:
        D = random_digraph(n, p, seed)
        verdict = verify(D, "r-robust", r=n // 3, engine="sat").verdict
        truth = optimize(D, "r", engine="pb" if portfolio.pb_available() else "sat").lower
        for limit in (0.0, 0.05):
            result = verify(D, "r-robust", r=n // 3, engine="portfolio", time_limit=limit)
            assert result.verdict in (Verdict.UNKNOWN, verdict)
            bound = optimize(D, "r", engine="portfolio", time_limit=limit)
            assert bound.lower <= truth <= bound.upper


def test_nothing_imports_exact_unless_asked_and_auto_works_without_it():
    """Exact (AGPL-3.0) is optional: importing robustcheck, its API and the engine registry does not
    import it, and with it missing the pb engine says how to install it while auto (the portfolio)
    still answers, with the SAT engine (checked in fresh interpreters)."""
    import subprocess
    import sys

    from conftest import ROOT

    loaded = ("import sys, robustcheck, robustcheck.api, robustcheck.cli\n"
              "from robustcheck.engines import get_engine\n"
              "get_engine('portfolio'); get_engine('sat')\n"
              "print('exact' in sys.modules)\n")
    done = subprocess.run([sys.executable, "-c", loaded], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert done.stdout.strip() == "False", done.stderr
    missing = ("import sys\n"
               "sys.modules['exact'] = None  # import exact raises ImportError\n"
               "from robustcheck import families\n"
               "from robustcheck.api import verify, optimize\n"
               "D = families.random_digraph(30, 0.5, 1, first=0)\n"
               "try:\n"
               "    verify(D, 'r-robust', r=2, engine='pb')\n"
               "except Exception as error:\n"
               "    print(type(error).__name__, error)\n"
               "b = optimize(D, 'r')\n"
               "print(b.engine, b.lower == b.upper)\n")
    done = subprocess.run([sys.executable, "-c", missing], cwd=ROOT, capture_output=True, text=True, timeout=300)
    lines = done.stdout.splitlines()
    assert lines[0].startswith("EngineUnavailable") and "exact" in lines[0], done.stdout + done.stderr
    assert lines[1] == "portfolio(sat) True"


def looker(dl: Deadline) -> Search:
    """A counterexample search that finds nothing for a minute (a racer with proves=False)."""
    time.sleep(60)
    _finished("looker")
    return Search("limit")


def gives_up(dl: Deadline) -> Search:
    return Search("limit")


def finds(dl: Deadline) -> Search:
    return Search("violation", {"S1": frozenset({0}), "S2": frozenset({1})}, {"who": "finds"})


def test_a_race_ends_when_no_racer_that_can_prove_is_left(can_race, marks):
    """Without a deadline, a counterexample search (proves=False) is not waited for once every prover has
    ended: a prover's limit ends the race with limit, a prover's failure is an error, and the search is
    stopped, not waited for (it leaves no mark). A non-prover's counterexample still wins."""
    search, info = portfolio.race([portfolio.Racer("prover", gives_up),
                                   portfolio.Racer("looker", looker, proves=False)], Deadline(None))
    assert search.status == "limit" and info["winner"] is None and set(info["racers"]) == {"prover"}
    with pytest.raises(InternalError, match="every racer that can prove the question failed: prover: RuntimeError"):
        portfolio.race([portfolio.Racer("prover", broken), portfolio.Racer("looker", looker, proves=False)],
                       Deadline(None))
    assert list(marks.iterdir()) == []
    search, info = portfolio.race([portfolio.Racer("prover", sleeper),
                                   portfolio.Racer("finder", finds, proves=False)], Deadline(30))
    assert (search.status, info["winner"], search.stats["who"]) == ("violation", "finder", "finds")
    assert list(marks.iterdir()) == []
