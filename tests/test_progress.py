"""Progress bars (robustcheck/cli/progress.py, tqdm) and regress's note on non-instances (issue 13, items 6, 10).

Bars go to stderr only, appear on a terminal or with --progress, and --quiet
silences them; graph files without expectations found in a folder get one
summary line, not one warning each.
"""

from __future__ import annotations

import argparse
import io
import json
import sys

import networkx as nx
from conftest import INSTANCES

from robustcheck.cli.progress import Progress, progress_enabled, progress_for


def test_enabled_bar_counts_on_stderr_and_shows_status(monkeypatch):
    err = io.StringIO()
    monkeypatch.setattr(sys, "stderr", err)
    with Progress("measure", enabled=True, unit="step") as bar:
        bar.update()
        bar.status("r in [2, 5]")
        bar(3, 10)  # the run_tasks callback: done, total
        bar.write("a line above the bar")
    text = err.getvalue()
    assert "measure" in text and "r in [2, 5]" in text and "3/10" in text and "a line above the bar" in text


def test_disabled_bar_prints_nothing_but_still_writes_lines(monkeypatch):
    err = io.StringIO()
    monkeypatch.setattr(sys, "stderr", err)
    with Progress("regress", enabled=False) as bar:
        bar(1, 2)
        bar.status("x")
        bar.update(5)
        bar.write("kept")
    assert err.getvalue() == "kept\n"


def test_quiet_beats_progress_and_a_non_terminal_gets_no_bar(monkeypatch):
    args = argparse.Namespace(quiet=True, progress=True)
    assert progress_enabled(args) is False
    assert progress_enabled(argparse.Namespace(progress=True)) is True
    assert progress_enabled(argparse.Namespace()) is None
    err = io.StringIO()  # not a terminal
    monkeypatch.setattr(sys, "stderr", err)
    with progress_for(argparse.Namespace(), "sweep") as bar:
        bar(1, 1)
    assert err.getvalue() == ""


def test_regress_quiet_and_progress(cli, tmp_path):
    path = INSTANCES / "closed" / "complete_n5.graphml"
    loud = cli("regress", path, "--workers", "1", "--progress")
    assert loud.code == 0 and "regress: 100%" in loud.err
    quiet = cli("regress", path, "--workers", "1", "--progress", "--quiet")
    assert quiet.code == 0 and quiet.err == ""


def test_sweep_draws_the_same_bar(cli, tmp_path):
    res = cli("sweep", "theorem3", "--n", "3..4", "--F", "0", "--workers", "1", "--report", "-", "--progress")
    assert res.code == 0 and "sweep theorem3: 100%" in res.err and "\r" not in res.out
    assert cli("sweep", "theorem3", "--n", "3", "--F", "0", "--workers", "1", "--report", "-", "--quiet").err == ""


def test_plain_graphs_in_a_folder_get_one_summary_line(cli, tmp_path):
    """instances/bench/ holds 25 graphs that are not catalogued instances: regress instances/
    printed 25 warnings. Now one line says how many were skipped, and where."""
    (tmp_path / "bench").mkdir()
    for k in range(5):
        nx.write_graphml(nx.path_graph(k + 2), tmp_path / "bench" / f"g{k}.graphml")
    res = cli("regress", tmp_path, "--workers", "1")
    lines = res.err.strip().splitlines()
    assert len(lines) == 1 and "skipped 5 graph files" in lines[0] and f"{tmp_path / 'bench'}/ (5)" in lines[0]
    assert cli("regress", tmp_path, "--workers", "1", "--quiet").err == ""
    listed = cli("regress", tmp_path, "--workers", "1", "--json").json()["not_instances"]
    assert len(listed) == 5
    named = cli("regress", tmp_path / "bench" / "g0.graphml", "--workers", "1", "--quiet")
    assert "g0.graphml has no 'expectations' attribute" in named.err  # a file asked for by name is always named


def test_the_catalogue_itself_has_one_line_for_the_benchmarks(cli):
    res = cli("regress", INSTANCES / "closed", INSTANCES / "bench", "--workers", "1", "--json")
    assert json.loads(res.out)["exit"] == 0
    notes = [line for line in res.err.splitlines() if "bench" in line]
    assert len(notes) == 1 and "skipped 40 graph files" in notes[0]
