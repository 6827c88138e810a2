"""A networkx user's first hour (issue 21): messages, version, results as text, start-up.

Each test names what the newcomer saw before and what the command now says.
"""

from __future__ import annotations

import networkx as nx
import pytest

import robustcheck as rc


def _edgelist(tmp_path, G, name="g.edgelist"):
    path = tmp_path / name
    nx.write_edgelist(G, path, data=False)
    return path


# -- item 8: --version, the command's own usage errors, "did you mean", a flag that does not apply ---------


def test_version_flag_prints_the_package_version(cli):
    res = cli("--version")
    assert res.code == 0
    assert res.out.strip() == f"robustcheck {rc.__version__}"


def test_unrecognized_argument_names_the_command(cli, tmp_path):
    """`measure -r 2`: measure takes no -r; the message names measure, not the top-level parser."""
    path = _edgelist(tmp_path, nx.cycle_graph(5))
    res = cli("measure", path, "--undirected", "-r", "2")
    assert res.code == 2
    lines = res.err.strip().splitlines()
    assert len(lines) == 1, res.err
    assert lines[0].startswith("robustcheck measure: error: unrecognized arguments: -r 2")
    assert "robustcheck measure --help" in lines[0]
    assert res.out == ""


def test_unrecognized_argument_with_json_prints_one_error_object(cli, tmp_path):
    path = _edgelist(tmp_path, nx.cycle_graph(5))
    res = cli("measure", path, "--undirected", "--json", "--bogus")
    assert res.code == 2
    assert "unrecognized arguments: --bogus" in res.json()["error"]


def test_mistyped_label_gets_a_suggestion(cli, tmp_path):
    path = _edgelist(tmp_path, nx.florentine_families_graph())
    res = cli("verify", path, "--undirected", "--property", "strong", "-r", "1", "--leaders", "Strozi,Medici")
    assert res.code == 2
    assert "'Strozi', which is not a node of the graph; did you mean 'Strozzi'?" in res.err


def test_mistyped_label_in_the_api_gets_a_suggestion():
    with pytest.raises(rc.InvalidParameter, match="did you mean 'Strozzi'"):
        rc.is_strongly_robust(nx.florentine_families_graph(), 1, leaders=["Strozi"])


def test_far_label_gets_no_suggestion():
    with pytest.raises(rc.InvalidParameter) as caught:
        rc.is_strongly_robust(nx.florentine_families_graph(), 1, leaders=["zz"])
    assert "did you mean" not in str(caught.value)


def test_a_flag_that_does_not_apply_is_named_before_a_missing_one(cli, tmp_path):
    """`-F 1` on r-robust: the problem is -F (it applies to tlf), not only the missing -r."""
    path = _edgelist(tmp_path, nx.cycle_graph(5))
    res = cli("verify", path, "--undirected", "--property", "r-robust", "-F", "1")
    assert res.code == 2
    assert "property r-robust does not take -F; it takes -r" in res.err
