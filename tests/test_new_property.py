"""A property added through the registry alone (issue 20; the worked example of CONTRIBUTING.md).

The property, *r-splitting*: every nonempty proper subset S of V is
r-reachable (some i in S has |V_i \\ S| >= r). It is defined here, in this one
file, by a type of ~40 lines and two calls to the registry; nothing else in
robustcheck is edited, and ``verify`` (library and command line), ``measure``,
``report`` and the JSON round trip all work for it. Every answer is compared
with a brute force written here from the definition, independently of
robustcheck's own definitions module.

Why it is a property worth the example: it implies r-robustness (of two
disjoint nonempty sets, the first is a proper subset, so it is r-reachable),
and it is monotone in r, so "the largest r" is a measured quantity.
"""

from __future__ import annotations

import itertools
import json
import random
import re
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import networkx as nx
import pytest
from conftest import sweep

import robustcheck as rc
from robustcheck import definitions as defs
from robustcheck.cli import main
from robustcheck.errors import InvalidParameter
from robustcheck.explanation import Explanation, NodeRow, SetExplanation, compare, labels, outside_rows, set_of
from robustcheck.graph import Digraph
from robustcheck.properties import PROPERTIES, QUANTITIES, Property, Quantity, Witness
from robustcheck.report import write_report
from robustcheck.resultfile import assess, load_result

# -- the whole addition: one type, one quantity -------------------------------------------------------------

@dataclass(frozen=True, kw_only=True)
class RSplitting(Property):
    """Every nonempty proper subset of V is r-reachable."""

    name: ClassVar[str] = "r-splitting"
    meaning: ClassVar[str] = "every nonempty proper subset of the nodes is r-reachable"
    parameters: ClassVar[tuple[str, ...]] = ("r",)
    counterexample_keys: ClassVar[tuple[str, ...]] = ("S",)

    r: int

    def describe(self, D: Digraph | None = None) -> str:
        return f"{self.r}-splitting"

    def is_counterexample(self, D: Digraph, witness: Witness) -> bool:
        S = frozenset(witness.get("S", ()))
        return 0 < len(S) < D.n and not defs.is_r_reachable(D, S, self.r)

    def candidates(self, D: Digraph) -> Iterator[Witness]:
        for size in range(1, D.n):
            for S in itertools.combinations(range(D.n), size):
                yield {"S": frozenset(S)}

    def explain_counterexample(self, D: Digraph, witness: Witness | None, roles: dict[str, Any]) -> Explanation:
        if not witness or not self.is_counterexample(D, witness):
            raise InvalidParameter(f"the counterexample does not check: S is not a nonempty proper set that fails "
                                   f"to be {self.r}-reachable in this graph")
        S, r = frozenset(witness["S"]), self.r
        roles["S"] = labels(D, sorted(S))
        rows, text = [], ["counterexample:", f"  S = {set_of(D, sorted(S))}"]
        for i, outside in outside_rows(D, S):
            line = f"in-neighbours outside S = {set_of(D, outside)}: {len(outside)} < r = {r}"
            rows.append(NodeRow(D.labels[i], labels(D, outside), len(outside), r, False,
                                cells=(str(D.labels[i]), set_of(D, outside), compare(len(outside), r)), text=line))
            text.append(f"    {D.labels[i]}: {line}")
        block = SetExplanation("S", roles["S"], tuple(rows), f"No node of S has r = {r} in-neighbours outside S.",
                               ("node", "in-neighbours outside S", f"count vs r = {r}"))
        return Explanation("counterexample", f"The graph is not {r}-splitting: the proper set S = "
                           f"{set_of(D, sorted(S))} is not {r}-reachable.", (block,), (), roles, text=tuple(text))


SPLITTING = Quantity("split_r", RSplitting, "r", (), "the largest r for which D is r-splitting")


@pytest.fixture
def registered(monkeypatch: pytest.MonkeyPatch) -> None:
    """The addition, for one test only (the registry is restored after it)."""
    monkeypatch.setitem(PROPERTIES, RSplitting.name, RSplitting)
    monkeypatch.setitem(QUANTITIES, SPLITTING.name, SPLITTING)


# -- an independent oracle, from the definition ---------------------------------------------------------------

def brute_counterexamples(G: nx.DiGraph, r: int) -> list[frozenset[Any]]:
    """Every nonempty proper set of nodes of G (by label) with no member having r in-neighbours outside it."""
    nodes = list(G.nodes)
    found = []
    for size in range(1, len(nodes)):
        for S in itertools.combinations(nodes, size):
            inside = set(S)
            if all(sum(1 for u in G.predecessors(v) if u not in inside) < r for v in S):
                found.append(frozenset(S))
    return found


def brute_largest(G: nx.DiGraph) -> int:
    r = 0
    while r < G.number_of_nodes() and not brute_counterexamples(G, r + 1):
        r += 1
    return r


def random_digraph(seed: int) -> nx.DiGraph:
    rng = random.Random(seed)
    n = rng.randint(2, 8)
    return nx.gnp_random_graph(n, rng.choice((0.3, 0.5, 0.8)), seed=seed, directed=True)


# -- what works for it -------------------------------------------------------------------------------------

@pytest.mark.parametrize("seeds", sweep([range(k, k + 10) for k in range(0, 40, 10)]))
def test_verify_agrees_with_the_brute_force(registered: None, seeds: Any) -> None:
    for seed in seeds:
        G = random_digraph(seed)
        for r in range(min(4, G.number_of_nodes() + 1)):
            result = rc.verify(G, "r-splitting", r=r)
            bad = brute_counterexamples(G, r)
            assert result.holds == (not bad), (seed, r)
            if result.fails:
                assert frozenset(result.certificate["S"]) in bad, (seed, r)
                assert result.engine == "naive"  # no engine of its own: the brute force from its candidates


def test_measure_finds_the_largest_level(registered: None) -> None:
    for seed in range(12):
        G = random_digraph(seed)
        m = rc.measure(G, only=["split_r"])
        bound = m.values["split_r"]
        assert bound.exact and bound.lower == brute_largest(G), seed
        if bound.witness is not None:  # the counterexample one level up, by label
            assert frozenset(bound.witness["S"]) in brute_counterexamples(G, bound.upper + 1), seed


def test_cli_verify_json_round_trip_and_report(registered: None, tmp_path: Any,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    G = nx.DiGraph([(1, 2), (2, 3), (3, 1), (1, 3)])  # node 2 hears only from 1: {2} is not 2-reachable
    graph = tmp_path / "g.edgelist"
    nx.write_edgelist(G, graph, data=False)
    assert main(["verify", str(graph), "--property", "r-splitting", "-r", "2"]) == 1
    text = capsys.readouterr().out
    assert "property: 2-splitting" in text and "verdict: FAILS" in text
    assert "counterexample:" in text and "in-neighbours outside S" in text

    assert main(["verify", str(graph), "--property", "r-splitting", "-r", "2", "--json"]) == 1
    saved = tmp_path / "result.json"
    saved.write_text(capsys.readouterr().out)
    data = load_result(saved)  # the schema check derives from the property type
    assert data["property"] == "r-splitting" and data["params"] == {"r": 2}
    D = rc.load_graph(graph).digraph
    claims = assess(data, D).claims
    assert [c.status for c in claims] == ["checked"]  # the counterexample, re-checked on the graph

    edited = dict(data, certificate={"S": [1, 2, 3]})  # V itself is not a proper subset
    with pytest.raises(InvalidParameter):
        assess(edited, D)

    files = write_report(data, tmp_path / "report", D)
    html = (tmp_path / "report" / "report.html").read_text()
    assert files and "not 2-splitting" in html and "in-neighbours outside S" in html

    assert main(["measure", str(graph), "--only", "split_r", "--json"]) == 0
    measured = json.loads(capsys.readouterr().out)
    assert measured["split_r"]["lower"] == measured["split_r"]["upper"] == brute_largest(G)


def test_unregistered_it_is_refused() -> None:
    with pytest.raises(InvalidParameter, match="unknown property 'r-splitting'"):
        rc.verify(nx.complete_graph(3, nx.DiGraph), "r-splitting", r=1)


# -- and nothing else needs to know ----------------------------------------------------------------------

#: An isinstance test against a property type, or a comparison with a property's name.
_BRANCH = re.compile(
    r"isinstance\([^)]*\b(RReachable|RRobust|RSRobust|StrongRobust|TLFRobust|PairProperty|LeaderProperty)\b"
    r"|[=!]=\s*[\"'](r-reachable|r-robust|rs-robust|strong|tlf)[\"']"
    r"|[\"'](r-reachable|r-robust|rs-robust|strong|tlf)[\"']\s*(==|!=|in\b)"
    r"|\bin\s*\([^)]*[\"'](r-reachable|r-robust|rs-robust|strong|tlf)[\"']")

#: Modules that name properties as data, not to dispatch: the paper's Theorem 3 has a part on strong
#: robustness and a part on TLF robustness, and its sweep and catalogue tabulate the two.
_THEOREM_DATA = {"catalogue/manifest.py", "catalogue/sweep.py", "cli/sweep.py"}


def test_no_module_outside_the_property_types_branches_on_a_property() -> None:
    package = Path(rc.__file__).parent
    found = []
    for path in sorted(package.rglob("*.py")):
        where = path.relative_to(package).as_posix()
        if where.startswith(("properties/", "engines/")) or where in _THEOREM_DATA:
            continue
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
            if _BRANCH.search(line):
                found.append(f"{where}:{number}: {line.strip()}")
    assert not found, "ask the property type instead:\n" + "\n".join(found)
