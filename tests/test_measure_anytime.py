"""The anytime measure: every printed bound is a proof, whatever the budget.

Truth comes from a brute force over every pair, written straight from the
definitions (robustcheck/definitions.py; docs/definitions.md, *Reachability
and robustness*). Budgets are deterministic: time is a count of engine and
heuristic calls, never wall time.
"""

from __future__ import annotations

import functools
import json

import pytest
from conftest import INSTANCES, random_cases, random_digraph, sweep

from robustcheck import definitions as defs
from robustcheck.api import measure, optimize
from robustcheck.api.measurement import Budget
from robustcheck.engines import Deadline
from robustcheck.graph import Digraph
from robustcheck.properties import RRobust, RSRobust, all_pairs

DATA = INSTANCES.parent / "tests" / "data"


class CallBudget(Budget):
    """A budget of ``calls`` engine or heuristic calls; calls numbered in ``limited`` hit their limit at once."""

    def __init__(self, calls: int, limited: tuple[int, ...] = ()) -> None:
        super().__init__(None)
        self.limit = float(calls)
        self.used = 0
        self.limited = set(limited)

    def now(self) -> float:
        return float(self.used)

    def remaining(self) -> float | None:
        return max(0.0, self.limit - self.used)

    def expired(self) -> bool:
        return self.used >= self.limit

    def call(self, cap: float | None) -> Deadline:
        self.used += 1
        return Deadline(0) if self.used in self.limited or self.used > self.limit else Deadline(None)


@functools.cache
def _truth_cached(key: tuple) -> dict[str, int]:
    D = _GRAPHS[key]
    n = D.n
    pairs = [(w["S1"], w["S2"]) for w in all_pairs(n)]
    if not pairs:
        return {"r": 1, "s": 1, "F_total": 0, "F_local": 0}

    def robust(r: int) -> bool:
        return not any(defs.is_robust_counterexample(D, r, S1, S2) for S1, S2 in pairs)

    def rs(r: int, s: int) -> bool:
        return not any(defs.is_rs_counterexample(D, r, s, S1, S2) for S1, S2 in pairs)

    r = max(v for v in range((n + 1) // 2 + 1) if robust(v))
    s = max((v for v in range(1, n + 1) if rs(r, v)), default=0)
    F_total = max((F for F in range(n) if rs(F + 1, F + 1)), default=-1)
    return {"r": r, "s": s, "F_total": F_total, "F_local": (r - 1) // 2}


_GRAPHS: dict[tuple, Digraph] = {}


def truth(D: Digraph, key: tuple) -> dict[str, int]:
    _GRAPHS[key] = D
    return _truth_cached(key)


def check_measurement(D: Digraph, m, true: dict[str, int] | None) -> None:
    """Bounds bracket the truth, witnesses re-check at the stated level, and no bound is weaker than an implied one."""
    v = m.values
    n = D.n
    for name, b in v.items():
        assert b.lower <= b.upper, (name, b)
        if true is not None and name in true:
            assert b.lower <= true[name] <= b.upper, (name, b, true)
        assert b.proofs and b.proofs.get("lower") and b.proofs.get("upper"), (name, b)
        if b.witness is not None:
            params = b.witness_params
            witness = {k: D.indices(x) for k, x in b.witness.items()}
            prop = RSRobust(r=params["r"], s=params["s"]) if "s" in params else RRobust(r=params["r"])
            assert prop.is_counterexample(D, witness), (name, b)
    r, s, Ft, Fl = v["r"], v["s"], v["F_total"], v["F_local"]
    # The witness of each bound is stated one level above it.
    if r.witness is not None:
        assert r.witness_params == {"r": r.upper + 1}
    if Fl.witness is not None:
        assert Fl.witness_params == {"r": 2 * Fl.upper + 3}
    if Ft.witness is not None:
        assert Ft.witness_params == {"r": Ft.upper + 2, "s": Ft.upper + 2}
    if s.witness is not None and r.exact:
        assert s.witness_params == {"r": r.lower, "s": s.upper + 1}
    # Implications (docs/definitions.md, *(r,s) versus r* and *Extremal values*).
    assert s.lower >= 1  # r(D)-robust implies (r(D), 1)-robust
    assert Fl.lower == (r.lower - 1) // 2 and Fl.upper == (r.upper - 1) // 2
    assert Ft.lower >= Fl.lower  # (2F+1)-robust implies (F+1, F+1)-robust
    if r.lower >= 1:
        assert Ft.lower >= 0
    if n >= 2:
        assert Ft.upper <= r.upper - 1  # (F+1, F+1)-robust implies (F+1)-robust
        assert Fl.upper <= Ft.upper
    if r.exact and r.lower >= 1:
        assert Ft.lower >= min(r.lower, s.lower) - 1  # (r, s)-robust implies (a, a) for a <= min(r, s)
        if s.witness is not None:
            assert Ft.upper <= max(r.lower, s.upper + 1) - 2
    if r.exact and r.lower == 0:
        assert s.exact and s.lower == n  # s*(0) = n
    if n >= 2 and s.lower == n - 1:
        raise AssertionError("s*(r) is never n - 1")


CASES = list(random_cases(18, 7, seed=11, n_min=2))


@pytest.mark.parametrize("engine", ["sat", "exhaustive"])
@pytest.mark.parametrize("case", CASES, ids=[f"n{n}p{p}s{seed % 1000}" for n, p, seed in CASES])
def test_bounds_bracket_the_truth_under_every_budget(case, engine):
    """On small seeded graphs, for budgets of 0 to 8 calls (some calls cut at once), and without a limit."""
    n, p, seed = case
    D = random_digraph(n, p, seed)
    true = truth(D, case)
    for calls, limited in ((0, ()), (1, ()), (2, ()), (3, (2,)), (5, ()), (6, (1, 3)), (8, (4,))):
        m = measure(D, engine=engine, budget=CallBudget(calls, limited))
        check_measurement(D, m, true)
    m = measure(D, engine=engine)
    check_measurement(D, m, true)
    assert {name: b.value for name, b in m.values.items()} == true


#: Dense graphs of 10-13 nodes whose cheap proofs leave r a gap of two or more levels.
TOP_CASES = [c for c in random_cases(14, 13, seed=23, n_min=10) if c[1] in (0.55, 0.7)]


@pytest.mark.parametrize("case", sweep(TOP_CASES, fast=2), ids=lambda c: f"n{c[0]}p{c[1]}s{c[2] % 1000}")
def test_r_searched_and_asked_at_its_top_first_still_brackets_the_truth(case, monkeypatch):
    """r's heuristic search and the first proof at its upper end (robustcheck/api/ladders.py, *Schedule*) run
    here on small dense graphs (the portfolio's size threshold lowered). Under every budget, with the top proof
    cut or not, r's bounds bracket the exhaustive engine's value and each witness re-checks; with a limit to
    spare, r's first engine call after the search proves the upper end, not the level above the lower one."""
    from robustcheck.engines import portfolio

    monkeypatch.setattr(portfolio, "SEARCH_MIN_NODES", 2)
    n, p, seed = case
    D = random_digraph(n, p, seed)
    true = optimize(D, "r", engine="exhaustive").lower

    def bracketed(m) -> None:
        b = m.values["r"]
        assert b.lower <= true <= b.upper and b.proofs["lower"] and b.proofs["upper"], b
        if b.witness is not None:
            witness = {k: D.indices(x) for k, x in b.witness.items()}
            assert RRobust(r=b.upper + 1).is_counterexample(D, witness), b

    for calls, limited in ((1, ()), (2, ()), (3, (2,)), (4, (2,)), (6, (2, 3))):
        bracketed(measure(D, engine="sat", only=["r"], budget=CallBudget(calls, limited)))
    events: list[tuple[str, tuple[int, int]]] = []
    m = measure(D, engine="sat", only=["r"], time_limit=600,
                progress=lambda e: events.append((e["activity"] or "", tuple(e["bounds"]["r"]))))
    bracketed(m)
    assert m.values["r"].exact
    steps = [(a, b) for a, b in events if a.startswith("r: ")]
    # First one short decision at the cheap pairs' upper end, then the search (PROBE_SECONDS) ...
    activity, (_, upper) = steps[0]
    assert activity == f"r: looking for a counterexample to {upper}-robust", steps[:3]
    searched = [k for k, (a, _) in enumerate(steps) if a == "r: heuristic search"]
    assert searched or m.values["r"].exact, steps[:4]
    after = [(a, b) for a, b in steps[searched[-1] + 1:] if a != "r: heuristic search"] if searched else []
    # ... and after the search, the proof of the upper end where two or more levels are open.
    if after and after[0][1][1] - after[0][1][0] >= 2:
        activity, (_, upper) = after[0]
        assert activity == f"r: proving {upper}-robust", after[:3]


def test_r_decides_its_upper_end_once_before_the_search(monkeypatch):
    """Before r's heuristic search, one decision at the cheap pairs' upper end (robustcheck/api/ladders.py,
    *Schedule*): where that end is already r(D) (the exhaustive engine's value) it proves it and no search
    runs; elsewhere its counterexample lowers the end. The cap is raised so that no machine's speed can
    change which of the two happens."""
    from robustcheck.api import ladders
    from robustcheck.engines import portfolio
    from robustcheck.engines.sat.pairs import cheap_pairs
    from robustcheck.pairs import known, r_value

    monkeypatch.setattr(portfolio, "SEARCH_MIN_NODES", 2)
    monkeypatch.setattr(ladders, "PROBE_SECONDS", 600.0)
    seen = {True: 0, False: 0}
    for n, p, seed in random_cases(16, 12, seed=41, n_min=8):
        D = random_digraph(n, p, seed)
        if not portfolio.worth_searching(D):
            continue
        true = optimize(D, "r", engine="exhaustive").lower
        cheap = min(known(r_value(D, *pair)) for pair in cheap_pairs(D))
        events: list[tuple[str, tuple[int, int]]] = []
        m = measure(D, engine="sat", only=["r"], time_limit=600,
                    progress=lambda e: events.append((e["activity"] or "", tuple(e["bounds"]["r"]))))
        assert m.values["r"].exact and m.values["r"].value == true
        steps = [(a, b) for a, b in events if a.startswith("r: ")]
        if not steps:
            continue  # the cheap proofs alone made it exact
        # The decision reports its activity with the bounds before its answer, then with those after it.
        (asked, before), (answered, after) = steps[0], steps[1]
        assert asked == answered == f"r: looking for a counterexample to {cheap}-robust" and before[1] == cheap
        if cheap == true:
            assert after == (true, true) and "r: heuristic search" not in [a for a, _ in steps], steps[:4]
        else:
            assert after[1] < cheap, (cheap, true, steps[:4])
        seen[cheap == true] += 1
    assert seen[True] and seen[False], seen


def test_r_skips_the_search_where_the_portfolio_does():
    """Below the portfolio's size or density threshold r's ladder runs no heuristic search (it cost 2-3 s on a
    34-node graph whose exact r took 0.3 s); on a dense graph above it, it does."""
    from robustcheck.engines import portfolio

    for D, searched in ((random_digraph(30, 0.6, 3), False), (random_digraph(42, 0.2, 4), False),
                        (random_digraph(portfolio.SEARCH_MIN_NODES, 0.7, 5), True)):
        assert portfolio.worth_searching(D) is searched
        events: list[str] = []
        measure(D, engine="sat", only=["r"], budget=CallBudget(2), progress=lambda e: events.append(e["activity"]))
        assert ("r: heuristic search" in events) is searched


@pytest.mark.slow
def test_bounds_on_larger_graphs_against_the_exhaustive_engine():
    """n = 9..13 (past the brute force): sat-driven anytime bounds bracket the exhaustive engine's values."""
    for index, (n, p, seed) in enumerate(random_cases(6, 13, seed=5, n_min=9)):
        D = random_digraph(n, p, seed)
        exact = measure(D, engine="exhaustive")
        true = {name: b.value for name, b in exact.values.items()}
        check_measurement(D, exact, None)
        for calls in (2, 4, 7):
            check_measurement(D, measure(D, engine="sat", budget=CallBudget(calls, (index % 3 + 1,))), true)
        assert {name: b.value for name, b in measure(D, engine="sat").values.items()} == true


def test_zero_budget_still_gives_the_cheap_proofs():
    """With no engine call at all: 1-robust by an out-branching root, r <= ⌈n/2⌉, F_total >= 0."""
    from robustcheck.families import complete

    D = complete(7)
    m = measure(D, engine="sat", budget=CallBudget(0))
    # K_7 is 4-robust by the in-degree bound alone (docs/definitions.md, *Anytime measurement*, 1).
    assert m.values["r"].exact and m.values["r"].value == 4
    assert "in-degree bound" in m.values["r"].proofs["lower"]
    check_measurement(D, m, None)


def test_not_one_robust_has_plain_words(cli):
    """Two source components (docs/definitions.md, *One-robustness and out-branchings*): r = 0 with the two
    components as the pair, F_total and F_local 'none', s = n explained; JSON keeps -1 and n."""
    res = cli("measure", DATA / "sample.json")
    assert res.code == 0
    lines = {line.split("=")[0].strip(): line for line in res.out.splitlines() if " = " in line and line[0] != " "}
    assert "not 1-robust: S1 = {1, 2, 3} and S2 = {6}" in lines["r"]
    assert "F_total  = none" in res.out and "not even F = 0" in lines["F_total"]
    assert "F_local  = none" in res.out
    assert "says nothing" in lines["s"]
    assert "-1" not in lines["F_total"].split("(")[0]
    data = cli("measure", DATA / "sample.json", "--json").json()
    assert data["F_total"]["value"] == -1 and data["F_local"]["value"] == -1 and data["s"]["value"] == 6


def test_text_shows_engine_time_and_exactness(cli):
    res = cli("measure", INSTANCES / "paper" / "fig1_n20_k15.graphml", "--engine", "exhaustive")
    assert res.code == 0
    assert "engine: exhaustive;" in res.out and " s; exact: r yes, s yes" in res.out
    assert "r        = 8   exact  (exhaustive," in res.out
    assert "proof: exhaustive proved D 8-robust" in res.out


def test_json_shape_is_unchanged_and_only_adds_keys(cli):
    data = cli("measure", DATA / "sample.json", "--json").json()
    for key in ("graph", "nodes", "edges", "r", "s", "F_total", "F_local", "command"):
        assert key in data
    for name in ("r", "s", "F_total", "F_local"):
        assert {"value", "exact", "lower", "upper", "witness", "witness_params", "engine", "seconds"} <= set(data[name])
        assert set(data[name]["proofs"]) == {"lower", "upper"}
        assert isinstance(data[name]["engine"], str) and data[name]["engine"]
    json.dumps(data)


def test_only_computes_and_reports_what_is_asked(cli, tmp_path):
    from robustcheck.io import write_graph

    D = random_digraph(8, 0.6, 3)
    path = tmp_path / "g.json"
    write_graph(D, path)
    full = cli("measure", path, "--json").json()
    data = cli("measure", path, "--only", "r,F_total", "--json").json()
    assert "r" in data and "F_total" in data and "s" not in data and "F_local" not in data
    assert data["r"]["value"] == full["r"]["value"] and data["F_total"]["value"] == full["F_total"]["value"]
    data = cli("measure", path, "--only", "s", "--json").json()
    assert "s" in data and "r" not in data and data["s"]["value"] == full["s"]["value"]
    res = cli("measure", path, "--only", "r,bogus")
    assert res.code == 2 and "bogus" in res.err and res.out == ""
    res = cli("measure", path, "--only", "strong_r")
    assert res.code == 2 and "--leaders" in res.err
    data = cli("measure", path, "--only", "tlf_F", "--leaders", "0,1", "--json").json()
    assert set(data) & {"r", "s", "F_total", "F_local", "strong_r"} == set() and data["tlf_F"]["exact"]


def test_quiet_and_progress(cli, tmp_path):
    """Progress goes to stderr only when asked (or on a terminal); --quiet silences it; stdout is unchanged."""
    from robustcheck.io import write_graph

    path = tmp_path / "g.json"
    write_graph(random_digraph(9, 0.6, 4), path)
    shown = cli("measure", path, "--progress", "--engine", "sat")
    assert "measure:" in shown.err and "r " in shown.err and "F_total" in shown.err
    quiet = cli("measure", path, "--quiet", "--engine", "sat")
    assert quiet.err == ""
    plain = cli("measure", path, "--engine", "sat")  # stderr is not a terminal here
    assert plain.err == ""
    assert quiet.out.split("engine:")[0] == shown.out.split("engine:")[0]
    json_out = cli("measure", path, "--progress", "--json", "--engine", "sat")
    json.loads(json_out.out)  # progress never reaches stdout
    both = cli("measure", path, "--quiet", "--progress", "--engine", "sat")
    assert both.code == 0 and both.err == ""  # --quiet wins, as in regress and sweep


def test_progress_callback_sees_bounds_tighten():
    D = random_digraph(12, 0.6, 2)
    seen: list[dict] = []
    m = measure(D, engine="sat", progress=seen.append)
    assert seen and all(set(state) == {"elapsed", "activity", "bounds"} for state in seen)
    first, last = seen[0]["bounds"]["r"], seen[-1]["bounds"]["r"]
    assert first[0] <= last[0] <= last[1] <= first[1]
    assert last == (m.values["r"].lower, m.values["r"].upper)


def test_leader_values_tightened_by_their_relations(monkeypatch):
    """tlf_F + 1 <= strong_r and ⌊(strong_r - 1)/2⌋ <= tlf_F (docs/definitions.md, *Leader-property relations*):
    when one leader quantity is cut short, the other's bounds and witness tighten it."""
    from robustcheck.api import measurement
    from robustcheck.result import Bound

    D = random_digraph(9, 0.6, 7)
    L = [0, 1, 2, 3]
    full = measure(D, leaders=L)
    strong, tlf = full.values["strong_r"], full.values["tlf_F"]
    real = measurement.optimize_indices

    def cut_tlf(D_, name, **kw):
        if name == "tlf_F":
            return Bound("tlf_F", -1, D_.n, None, None, "peel", 0.0, "limit reached: proved bounds only")
        return real(D_, name, **kw)

    monkeypatch.setattr(measurement, "optimize_indices", cut_tlf)
    m = measure(D, leaders=L)
    t = m.values["tlf_F"]
    assert t.lower == max(-1, (strong.value - 1) // 2) and t.upper == strong.value - 1
    assert t.lower <= tlf.value <= t.upper
    C = D.indices(t.witness["C"])
    assert defs.is_tlf_counterexample(D, t.upper + 1, D.indices(L), C)


def test_text_of_bounds_says_what_each_end_rests_on():
    """A run cut short prints intervals with the proof of each end, and F_total 'possibly none' rather than -1."""
    from robustcheck.cli.text import format_measurement

    D = random_digraph(12, 0.5, 9)
    m = measure(D, engine="sat", budget=CallBudget(0))
    text = format_measurement(m)
    r = m.values["r"]
    assert not r.exact
    assert f"r        = between {r.lower} and {r.upper}   bounds only" in text
    assert f"at least {r.lower}: " in text and f"at most {r.upper}: " in text
    assert "exact: r no" in text
    if m.values["F_total"].lower == -1:
        assert "F_total  = at most" in text and "possibly none" in text


@pytest.mark.parametrize("calls", sweep([0, 1, 2, 5]))
def test_every_cut_short_measurement_passes_the_saved_result_schema(calls):
    """What measure writes under any budget is accepted and re-checked by resultfile (one schema for both)."""
    from robustcheck import resultfile

    for n, p, seed in [(13, 0.3, 2), (13, 0.6, 1), (16, 0.6, 2), (8, 0.6, 1)]:
        D = random_digraph(n, p, seed)
        data = json.loads(json.dumps(measure(D, engine="sat", budget=CallBudget(calls)).to_dict()))
        resultfile.validate_result(data, "m.json")
        resultfile.assess(data, D, fresh=True)  # every witness re-checked at its stated level


def test_saved_s_above_one_without_an_exact_r_is_refused():
    """With r(D) only bounded, no lower bound above 1 on s*(r(D)) is proved; a file claiming one is refused."""
    from robustcheck import resultfile
    from robustcheck.errors import InvalidParameter

    D = random_digraph(16, 0.6, 2)
    data = json.loads(json.dumps(measure(D, engine="sat", budget=CallBudget(0)).to_dict()))
    assert not data["r"]["exact"]
    data["s"]["lower"] = 2
    data["s"]["exact"] = data["s"]["upper"] == 2
    data["s"]["value"] = 2 if data["s"]["exact"] else None
    with pytest.raises(InvalidParameter, match="r\\(D\\) is not exact"):
        resultfile.assess(resultfile.validate_result(data, "m.json"), D)


def test_measure_keeps_the_open_cubes_of_a_cut_proof_for_the_same_question(monkeypatch):
    """measure runs its ladders inside cubes.resuming() (robustcheck/engines/cubes.py, *Resuming*): every
    engine call it makes sees one store of open cubes, the same one throughout, and none is left after."""
    cubes = pytest.importorskip("robustcheck.engines.cubes")
    from robustcheck.api import ladders

    seen = []
    decide = ladders._Search.decide

    def spy(self, *args, **kwargs):
        seen.append(cubes._OPEN.get())
        return decide(self, *args, **kwargs)

    monkeypatch.setattr(ladders._Search, "decide", spy)
    D = random_digraph(22, 0.5, 4)
    m = measure(D, only=["r"], time_limit=60)
    assert m.values["r"].exact and m.values["r"].value == optimize(D, "r", engine="exhaustive").lower
    assert seen and all(isinstance(store, dict) and store is seen[0] for store in seen)
    assert cubes._OPEN.get() is None


def test_no_upper_step_repeats_a_cut_top_proof_before_the_climb_reaches_it(monkeypatch):
    """When r's first proof at the upper end hi is cut (robustcheck/api/ladders.py, *Schedule*), the ladder
    does not ask hi again in short upper steps: the climb goes first, and hi is asked again only once the
    lower end is hi - 1 (that step resumes the cut proof's cubes). The bounds still bracket the truth."""
    from robustcheck.engines import portfolio

    monkeypatch.setattr(portfolio, "SEARCH_MIN_NODES", 2)
    cut = 0
    for n, p, seed in TOP_CASES:
        D = random_digraph(n, p, seed)
        true = optimize(D, "r", engine="exhaustive").lower
        for top in (4, 5):  # the call that is the top proof (after the probe and the search) or the one after it
            events: list[tuple[str, tuple[int, int]]] = []
            m = measure(D, engine="sat", only=["r"], budget=CallBudget(60, (top,)),
                        progress=lambda e: events.append((e["activity"] or "", tuple(e["bounds"]["r"]))))
            b = m.values["r"]
            assert b.lower <= true <= b.upper and b.exact, (b, true)
            steps = [(a, bounds) for a, bounds in events if a.startswith("r: ")]
            proofs = [k for k, (a, (lo, hi)) in enumerate(steps) if a == f"r: proving {hi}-robust" and hi - lo >= 2]
            if not proofs or steps[proofs[0] + 1][1] != steps[proofs[0]][1]:
                continue  # no top proof, or it answered: nothing was cut
            cut += 1
            hi = steps[proofs[0]][1][1]
            for activity, (lo, upper) in steps[proofs[0] + 2:]:  # after the top proof's own two reports
                if upper == hi and activity.endswith(f" {hi}-robust"):
                    assert lo >= hi - 1, (activity, lo, steps)
    assert cut >= 2, cut  # the check ran on cut top proofs


def test_s_upper_end_comes_from_the_min_conflicts_search_in_a_limited_run(monkeypatch):
    """In a limited run, s*'s deferred search lowers the upper end with heuristics.rs_witness, a bound at a
    time (robustcheck/api/ladders.py, *Schedule*). With s's engine calls cut at once and the descent over
    pairs taken away, its upper end is still the exhaustive s*(r(D)) on small graphs (where the search
    finds a pair whenever one exists), and the witness re-checks; with the search's moves set to 0 the
    upper end stays above it. Where the ends are one apart the single step left is not cut for it."""
    from robustcheck.api import ladders

    decide = ladders._Search.decide

    def cut_s_calls(self, name, prop, cap, step):
        if name != "s":
            return decide(self, name, prop, cap, step)
        self.budget.call(cap)  # one call of the budget, cut at once
        return "limit"

    monkeypatch.setattr(ladders._Search, "decide", cut_s_calls)
    monkeypatch.setattr(ladders, "rs_pairs", lambda *args, **kwargs: [])
    lowered = 0
    for n, p, seed in random_cases(16, 10, seed=61, n_min=6):
        D = random_digraph(n, p, seed)
        true = truth(D, ("s-search", n, p, seed))
        monkeypatch.setattr(ladders, "RS_SEARCH_MOVES", 0)
        cheap = measure(D, engine="sat", only=["s"], budget=CallBudget(40)).values["s"]
        monkeypatch.setattr(ladders, "RS_SEARCH_MOVES", 4000)
        b = measure(D, engine="sat", only=["s"], budget=CallBudget(40)).values["s"]
        assert b.lower <= true["s"] <= b.upper and cheap.lower <= true["s"] <= cheap.upper, (b, cheap, true)
        if cheap.upper > true["s"] and cheap.upper - cheap.lower == 1:
            # The step at hi = lo + 1 asks the search's own question, so it is not cut for the search.
            assert b.upper == cheap.upper, (b, cheap, true)
        elif cheap.upper > true["s"]:
            assert b.upper == true["s"], (b, cheap, true)
            assert "min-conflicts" in b.proofs["upper"], b.proofs
            lowered += 1
        if b.witness is not None:
            witness = {k: D.indices(x) for k, x in b.witness.items()}
            assert RSRobust(r=true["r"], s=b.upper + 1).is_counterexample(D, witness), b
    assert lowered >= 4, lowered


def test_s_search_waits_until_the_engine_steps_have_spent_their_time(monkeypatch):
    """s*'s min-conflicts search is deferred (robustcheck/api/ladders.py, *Schedule*): it runs only in a
    limited run, only once the ladder's engine steps have spent DEFER_SECONDS without making s* exact, and
    until then no step is given more than the time left before that point. (A CallBudget's clock counts
    calls, so each step costs one unit.)"""
    from robustcheck.api import ladders

    events: list[tuple[str, float | None]] = []
    decide = ladders._Search.decide
    spy = lambda *args, **kwargs: events.append(("search", None)) or (None, {})
    monkeypatch.setattr(ladders, "rs_witness", spy)

    def recorded(self, name, prop, cap, step):
        if name == "s":
            events.append((step, cap))
        return decide(self, name, prop, cap, step)

    monkeypatch.setattr(ladders._Search, "decide", recorded)
    D = random_digraph(12, 0.5, 4)
    assert measure(D, engine="sat", only=["s"]).values["s"].exact
    assert ("search", None) not in events  # no limit: never
    events.clear()
    monkeypatch.setattr(ladders, "DEFER_SECONDS", 1000.0)
    assert measure(D, engine="sat", only=["s"], budget=CallBudget(40)).values["s"].exact
    assert events and ("search", None) not in events  # the steps made s* exact first
    events.clear()
    monkeypatch.setattr(ladders, "DEFER_SECONDS", 0.0)
    measure(D, engine="sat", only=["s"], budget=CallBudget(40))
    assert events[0] == ("search", None), events  # due at once: before any step

    monkeypatch.setattr(ladders, "DEFER_SECONDS", 3.0)

    def cut(self, name, prop, cap, step):
        if name != "s":
            return decide(self, name, prop, cap, step)
        events.append((step, cap))
        self.budget.call(cap)  # one unit of the clock, cut at once
        return "limit"

    monkeypatch.setattr(ladders._Search, "decide", cut)
    monkeypatch.setattr(ladders, "rs_pairs", lambda *args, **kwargs: [])  # leave s* open for the steps
    events.clear()
    measure(D, engine="sat", only=["s"], budget=CallBudget(40))
    first = events.index(("search", None))
    assert first == 3, events  # three cut steps of one unit each, then the search
    for k, (_, cap) in enumerate(events[:first]):
        assert cap is not None and cap <= 3.0 - k, events  # no step past the point the search is due


class _ScriptedSearch:
    """What a ladder needs of its _Search, with every step cut at once (one unit of a CallBudget each)."""

    def __init__(self, budget):
        self.budget = budget
        self.calls = 0
        self.steps: list[tuple[str, int, float | None]] = []

    def decide(self, name, prop, cap, step):
        self.steps.append((step, prop, cap))
        self.budget.call(cap)
        self.calls += 1
        return "limit"

    def report(self, activity=None):
        pass

    def charge(self, name, seconds):
        pass


@pytest.mark.parametrize("gap", [2, 3, 5])
def test_s_lower_steps_are_cut_for_the_deferred_search_only_across_a_gap_of_three_or_more(gap, monkeypatch):
    """While the deferred search waits, a lower step is capped to end where the search is due only when
    the ends are at least 3 apart: across a gap of 2 the step's proof is needed whatever the search finds
    short of a pair of value lo, and the portfolio races that search inside it (robustcheck/api/ladders.py,
    *Schedule*). The ladder's bounds are fixed here, and every step hits its limit at once."""
    from robustcheck.api import ladders
    from robustcheck.api.ledger import _Bounds

    monkeypatch.setattr(ladders, "DEFER_SECONDS", 5.0)
    searched: list[int] = []

    class Fixed(ladders._Ladder):
        name = "s"

        def bounds(self):
            return _Bounds(1, 1 + gap, "", "")

        def at(self, level):
            return level

        def defers(self):
            return True

        def deferred(self, deadline):
            searched.append(len(search.steps))

    search = _ScriptedSearch(CallBudget(100))
    ladder = Fixed(search)
    ladder.heuristics_done = True
    ladder.run(50.0)
    lower = [(level, cap) for step, level, cap in search.steps if step == "lower"]
    assert lower, search.steps
    if gap == 2:
        assert lower[0][0] == 2 and lower[0][1] > 40.0, search.steps  # the rest of the share, uncut
        assert searched == [] and len(lower) == 1  # and cut at its limit, it ends the share
    else:
        assert searched and searched[0] <= 5, (searched, search.steps)  # due after 5 units of steps
        before = search.steps[:searched[0]]
        assert any(step == "lower" for step, _, _ in before), search.steps
        assert all(cap <= 5.0 - k for k, (_, _, cap) in enumerate(before)), search.steps  # none past it
