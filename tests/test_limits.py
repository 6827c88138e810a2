"""Limits that are out of range: time limits (one check, API and command line) and worker counts.

Issue 18, items 6, 10 and 19: a limit beyond what the platform can wait
means no limit, nan, negative numbers, strings and bools are refused with a
one-line message that names no command-line flag, and a worker count is
capped at the cores this process may use.
"""

from __future__ import annotations

import math

import pytest
from conftest import random_digraph

from robustcheck.api import measure, optimize, verify
from robustcheck.cli import main
from robustcheck.engines import portfolio
from robustcheck.engines.base import MAX_TIME_LIMIT_S, Deadline, check_time_limit
from robustcheck.errors import InvalidParameter, RobustcheckError
from robustcheck.executor import default_workers, worker_count
from robustcheck.result import Verdict

HUGE = (3_000_000, 99_999_999_999, math.inf, 1e308, 10**400)


@pytest.mark.parametrize("value", HUGE)
def test_a_limit_beyond_the_platform_is_no_limit(value):
    assert check_time_limit(value) is None
    assert Deadline(value).remaining() is None and not Deadline(value).expired()


def test_limits_up_to_the_threshold_are_kept():
    assert check_time_limit(0) == 0.0 and check_time_limit(2.5) == 2.5
    assert check_time_limit(MAX_TIME_LIMIT_S) == MAX_TIME_LIMIT_S
    assert check_time_limit(None) is None


@pytest.mark.parametrize("value", (math.nan, -1, -0.5, "5", True, False, [1], complex(1, 0)))
def test_bad_limits_are_refused_in_one_line_naming_no_flag(value):
    with pytest.raises(InvalidParameter) as caught:
        check_time_limit(value)
    message = str(caught.value)
    assert "\n" not in message and "--" not in message and "time_limit" in message
    # every API entry point goes through the same check
    D = random_digraph(6, 0.5, 1)
    for call in (lambda: verify(D, "r-robust", r=1, time_limit=value),
                 lambda: optimize(D, "r", time_limit=value),
                 lambda: measure(D, time_limit=value)):
        with pytest.raises(RobustcheckError, match="time_limit"):
            call()


def test_a_huge_limit_on_a_raced_question_gives_the_answer(monkeypatch):
    """The crash was an OverflowError in the race's wait once a question was raced."""
    if not (portfolio.can_race() and portfolio.pb_available()):
        pytest.skip("no race here (one core, a daemon, or no pb extra)")
    monkeypatch.setattr(portfolio, "PROBE_S", 0.0)
    D = random_digraph(20, 0.5, 2)
    want = verify(D, "r-robust", r=3, engine="pb").verdict
    for value in (3_000_000, math.inf, 1e400):
        result = verify(D, "r-robust", r=3, engine="portfolio", time_limit=value)
        assert result.verdict is want and result.verdict is not Verdict.UNKNOWN
        assert result.stats["raced"] is True


@pytest.mark.parametrize("text", ("3000000", "inf", "1e308", "1e400", "99999999999"))
def test_the_command_line_takes_huge_limits_as_none(text, tmp_path, capsys):
    graph = tmp_path / "g.txt"
    graph.write_text("a b\nb a\n")
    assert main(["verify", str(graph), "--property", "r-robust", "-r", "1", "--time-limit", text]) == 0
    assert main(["measure", str(graph), "--time-limit", text]) == 0
    assert "error" not in capsys.readouterr().err


@pytest.mark.parametrize("text", ("nan", "-1", "0", "five"))
def test_the_command_line_refuses_bad_limits(text, tmp_path, capsys):
    graph = tmp_path / "g.txt"
    graph.write_text("a b\nb a\n")
    with pytest.raises(SystemExit) as caught:
        main(["verify", str(graph), "--property", "r-robust", "-r", "1", "--time-limit", text])
    assert caught.value.code == 2
    err = capsys.readouterr().err
    assert "time limit" in err and "Traceback" not in err


def test_workers_are_capped_at_the_cores():
    cores = default_workers()
    assert worker_count(1) == 1
    assert worker_count(10**9) == cores == worker_count(10**10)
    for bad in (0, -3, True, 2.5, "2"):
        with pytest.raises(InvalidParameter):
            worker_count(bad)


def test_the_command_line_caps_workers_and_says_so(tmp_path, capsys):
    graph = tmp_path / "g.txt"
    graph.write_text("a b\nb a\n")
    assert main(["verify", str(graph), "--property", "r-robust", "-r", "1", "--workers", "1000000000"]) == 0
    err = capsys.readouterr().err
    assert f"using {default_workers()}" in err and "1000000000" in err
    with pytest.raises(SystemExit) as caught:
        main(["verify", str(graph), "--property", "r-robust", "-r", "1", "--workers", "0"])
    assert caught.value.code == 2


def test_report_reprove_time_limit_inf_is_no_limit_not_the_default(tmp_path, capsys, monkeypatch):
    """--time-limit inf is None (no limit); report must not mistake it for 'not given' (60 s)."""
    from robustcheck import resultfile

    graph = tmp_path / "g.txt"
    graph.write_text("a b\nb a\n")
    assert main(["verify", str(graph), "--property", "r-robust", "-r", "1", "--json"]) == 0
    (tmp_path / "result.json").write_text(capsys.readouterr().out)
    seen = []
    real = resultfile.reprove
    monkeypatch.setattr(resultfile, "reprove", lambda *a, **k: seen.append(k["time_limit"]) or real(*a, **k))
    for text in ("inf", "5"):
        out = tmp_path / f"report-{text}"
        assert main(["report", str(tmp_path / "result.json"), "--reprove", "--time-limit", text, "--out", str(out)]) == 0
    assert main(["report", str(tmp_path / "result.json"), "--reprove", "--out", str(tmp_path / "default")]) == 0
    from robustcheck.cli.report import REPROVE_TIME_LIMIT

    assert seen == [None, 5.0, REPROVE_TIME_LIMIT]


# -- CaDiCaL's chunks end near the deadline (issue 22: a 5 s limit ran to 7.2-7.5 s) ----------------

class _PacedSolver:
    """A stand-in for CaDiCaL that never finishes: a chunk of b conflicts takes b / pace seconds on the
    fake clock, and the pace changes at the given clock times (a machine getting busier)."""

    def __init__(self, clock: list[float], paces: list[tuple[float, float]]) -> None:
        self.clock, self.paces, self.budgets = clock, paces, []

    def conf_budget(self, budget: int) -> None:
        self.budgets.append(budget)

    def solve_limited(self, assumptions=()):
        pace = next(p for since, p in reversed(self.paces) if self.clock[0] >= since)
        self.clock[0] += self.budgets[-1] / pace
        return None


@pytest.mark.parametrize("limit", (0.05, 0.7, 5.0, 60.0))
@pytest.mark.parametrize("pace", (300.0, 5_000.0, 200_000.0))
def test_cadical_chunks_stop_within_a_small_chunk_of_the_deadline(monkeypatch, limit, pace):
    import time

    from robustcheck.engines import solvers

    clock = [1000.0]
    monkeypatch.setattr(time, "monotonic", lambda: clock[0])
    solver = _PacedSolver(clock, [(0.0, pace)])
    assert solvers.solve_sat(solver, [], Deadline(limit), "cadical195") is None
    over = clock[0] - 1000.0 - limit
    # At a steady pace only the first chunk or the floor chunk can carry the solve past the deadline.
    assert 0 <= over <= max(solver.budgets[0], 100) / pace
    assert all(b1 <= 2 * b0 for b0, b1 in zip(solver.budgets, solver.budgets[1:]))


def test_a_slower_pace_shortens_the_next_chunk(monkeypatch):
    import time

    from robustcheck import pacing
    from robustcheck.engines import solvers

    clock = [0.0]
    monkeypatch.setattr(time, "monotonic", lambda: clock[0])
    solver = _PacedSolver(clock, [(0.0, 20_000.0), (3.0, 2_000.0)])  # ten times slower after 3 s
    assert solvers.solve_sat(solver, [], Deadline(10.0), "cadical195") is None
    assert clock[0] - 10.0 <= pacing.CHUNK_S  # the chunk that met the slowdown is the only long one
    assert max(solver.budgets) <= 20_000.0 * pacing.CHUNK_S


def test_next_budget_fits_the_pace_and_the_time_left():
    from robustcheck.pacing import CHUNK_S, next_budget

    for budget in (100, 1000, 7000, 40_000):
        for seconds in (0.0, 0.001, 0.3, 4.0):
            for remaining in (0.01, 0.4, 3.0, 100.0):
                b = next_budget(budget, seconds, remaining)
                assert 100 <= b <= max(100, 2 * budget)
                if seconds > 0 and b > 100:  # at the last chunk's pace, b fits the target
                    assert b * seconds / budget <= min(CHUNK_S, remaining / 2) + 1e-9
