"""Ctrl-C on an anytime command keeps what it proved (issue 18, item 8).

``measure`` turns a KeyboardInterrupt during its search into
:class:`~robustcheck.errors.Interrupted`, whose ``partial`` holds the bounds
proved by then, marked ``interrupted``; the command line prints them (text,
or JSON with ``--json``) and exits 130. The interrupt is injected where a
real Ctrl-C lands: in the middle of the search, at a progress report.
"""

from __future__ import annotations

import json

import pytest
from conftest import random_digraph

from robustcheck.api import measure, optimize
from robustcheck.api import measurement as measurement_module
from robustcheck.cli import main
from robustcheck.errors import Interrupted


@pytest.fixture
def ctrl_c_at(monkeypatch):
    """Ctrl-C at the k-th progress report of the search."""
    def arm(k: int) -> None:
        original = measurement_module._Search.report
        calls = {"n": 0}

        def report(self, activity=None):
            calls["n"] += 1
            if calls["n"] == k:
                raise KeyboardInterrupt
            return original(self, activity)

        monkeypatch.setattr(measurement_module._Search, "report", report)
    return arm


def test_measure_interrupted_keeps_its_proved_bounds(ctrl_c_at):
    D = random_digraph(14, 0.5, 5)
    truth = optimize(D, "r", engine="exhaustive").lower
    ctrl_c_at(3)
    with pytest.raises(Interrupted) as caught:
        measure(D)
    partial = caught.value.partial
    assert isinstance(caught.value, KeyboardInterrupt)  # a caller that ignores it still stops
    assert partial.interrupted and partial.to_dict()["interrupted"] is True
    r = partial.values["r"]
    assert r.lower <= truth <= r.upper  # the bounds are proved, not guessed
    for bound in partial.values.values():
        assert bound.exact or "interrupted" in (bound.note or "")


@pytest.mark.parametrize("as_json", (True, False), ids=("json", "text"))
def test_the_command_prints_the_bounds_and_exits_130(as_json, ctrl_c_at, tmp_path, capsys):
    graph = tmp_path / "g.txt"
    graph.write_text("".join(f"{u} {v}\n" for u, v in random_digraph(14, 0.5, 5).arcs()))
    ctrl_c_at(1)  # the first report: only the cheap bounds are known
    status = main(["measure", str(graph), *(["--json"] if as_json else [])])
    out, err = capsys.readouterr()
    assert status == 130 and "interrupted" in err and "Traceback" not in err
    if as_json:
        data = json.loads(out)
        assert data["interrupted"] is True and data["r"]["lower"] <= data["r"]["upper"]
    else:
        assert "interrupted" in out and "r " in out


def test_quantities_not_yet_searched_get_the_bounds_that_hold_by_definition(ctrl_c_at):
    D = random_digraph(10, 0.5, 2)
    leaders = D.label_list(frozenset({0, 1, 2}))
    ctrl_c_at(1)
    with pytest.raises(Interrupted) as caught:
        measure(D, leaders=leaders)
    values = caught.value.partial.values
    assert (values["strong_r"].lower, values["strong_r"].upper) == (0, D.n)
    assert (values["tlf_F"].lower, values["tlf_F"].upper) == (-1, D.n)
    assert "interrupted" in values["tlf_F"].note
