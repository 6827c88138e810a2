"""``robustcheck regress``: every expectation re-proved; mismatches, unknowns and errors never pass."""

from __future__ import annotations

import json

import pytest
from conftest import INSTANCES

from robustcheck import definitions as defs
from robustcheck.catalogue.regress import discover, exit_status, run_regression
from robustcheck.executor import open_executor
from robustcheck.families import complete
from robustcheck.io import write_graph


def _instance(path, D, checks, leaders=None):
    write_graph(D, path, attributes={"name": path.stem, "expectations": json.dumps(checks)}, leaders=leaders)
    return path


SOURCE = "docs/definitions.md fact: K_n is ceil(n/2)-robust and (ceil(n/2), n)-robust"


def test_the_catalogue_has_no_mismatch_and_only_engine_availability_errors():
    """Every catalogued expectation that an available engine can decide is re-proved."""
    discovered = discover(INSTANCES)
    with open_executor(workers=1) as executor:
        outcomes = run_regression(discovered, executor)
    assert len(outcomes) >= 100
    assert not [o for o in outcomes if o.status in ("mismatch", "unknown")]
    for o in outcomes:
        if o.status == "error":
            assert "no available exact engine" in o.message, o
    assert sum(o.status == "pass" for o in outcomes) >= 90


def test_a_wrong_verdict_is_a_mismatch_with_a_rechecked_certificate(cli, tmp_path):
    """K_5 is 3-robust and not 4-robust (⌈5/2⌉ = 3 is the cap)."""
    D = complete(5)
    path = _instance(tmp_path / "k5.graphml", D, [
        {"id": "ok", "property": "r-robust", "r": 3, "expect": "holds", "source": SOURCE},
        {"id": "wrong", "property": "r-robust", "r": 4, "expect": "holds", "source": "deliberately wrong"},
    ])
    res = cli("regress", path, "--workers", "1")
    assert res.code == 1
    line = next(line for line in res.out.splitlines() if line.startswith("MISMATCH"))
    assert str(path) in line and "expected holds, found fails" in line
    certificate = json.loads(line.split("certificate: ", 1)[1])
    assert defs.is_robust_counterexample(D, 4, D.indices(certificate["S1"]), D.indices(certificate["S2"]))
    data = cli("regress", path, "--workers", "1", "--json").json()
    assert data["exit"] == 1 and data["counts"] == {"pass": 1, "mismatch": 1, "unknown": 0, "error": 0}


def test_a_wrong_value_is_a_mismatch(cli, tmp_path):
    path = _instance(tmp_path / "k6.json", complete(6), [
        {"id": "rD", "quantity": "r", "expect": 2, "source": "deliberately wrong (K_6 has r = 3)"},
        {"id": "s", "quantity": "s", "r": 3, "expect": 6, "source": SOURCE},
    ])
    data = cli("regress", path, "--workers", "1", "--json").json()
    by_id = {c["id"]: c for c in data["checks"]}
    assert data["exit"] == 1
    assert by_id["rD"]["status"] == "mismatch" and by_id["rD"]["found"] == 3
    assert by_id["s"]["status"] == "pass"


def test_an_expectation_no_engine_can_check_is_an_error_not_a_pass(cli):
    """The naive engine stops at n = 14; fig1 has n = 20, so --engine naive cannot check it."""
    res = cli("regress", INSTANCES / "paper/fig1_n20_k15.graphml", "--engine", "naive", "--workers", "1", "--json")
    data = res.json()
    assert res.code == 3 and data["counts"]["pass"] == 0 and data["counts"]["error"] == len(data["checks"]) > 0


def test_a_check_needing_leaders_without_any_is_an_error(cli, tmp_path):
    path = _instance(tmp_path / "k4.graphml", complete(4), [
        {"id": "t", "property": "tlf", "F": 0, "expect": "holds", "source": "test"}])
    data = cli("regress", path, "--workers", "1", "--json").json()
    assert data["exit"] == 3 and "needs leaders" in data["checks"][0]["message"]


def test_a_broken_file_is_reported_and_the_rest_still_run(cli, tmp_path):
    _instance(tmp_path / "k4.graphml", complete(4), [
        {"id": "rD", "quantity": "r", "expect": 2, "source": SOURCE}])
    (tmp_path / "broken.graphml").write_text("<graphml><graph><edge source='a' target='b'/></graph></graphml>")
    (tmp_path / "plain.json").write_text(json.dumps({"directed": True, "nodes": [{"id": 1}], "edges": []}))
    res = cli("regress", tmp_path, "--workers", "1")
    assert res.code == 3
    assert "broken.graphml" in res.out and "plain.json" in res.err and "not a catalogued instance" in res.err
    assert "1 pass" in res.out and "1 error" in res.out


def test_progress_goes_to_stderr_and_never_to_stdout(cli, tmp_path):
    path = _instance(tmp_path / "k4.graphml", complete(4), [
        {"id": "rD", "quantity": "r", "expect": 2, "source": SOURCE}])
    res = cli("regress", path, "--workers", "1", "--progress", "--json")
    assert "regress: 100%" in res.err and "1/1" in res.err and "\r" not in res.out
    assert json.loads(res.out)["exit"] == 0


def test_exit_status_orders_mismatch_before_unknown():
    from robustcheck.catalogue.expectations import Outcome

    def o(status):
        return Outcome("i", "x", "c", 1, 1, status)

    assert exit_status([o("pass")]) == 0
    assert exit_status([o("pass"), o("unknown")]) == 3
    assert exit_status([o("error"), o("mismatch")]) == 1


def test_two_local_processes_give_the_same_outcomes_as_one_thread():
    discovered = discover(INSTANCES / "closed")
    with open_executor(workers=1) as single:
        one = run_regression(discovered, single)
    with open_executor(workers=2) as pool:
        two = run_regression(discovered, pool)
    strip = lambda outcomes: [{k: v for k, v in o.to_dict().items() if k != "seconds"} for o in outcomes]
    assert strip(one) == strip(two)


@pytest.fixture(scope="module")
def dask_address(tmp_path_factory):
    distributed = pytest.importorskip("distributed")
    import dask

    # loopback only; threads in this process keep the test fast. The scheduler's and worker's scratch folder is the
    # module's own (a module fixture runs before each test's temporary root is set, so the default would be /tmp).
    with dask.config.set({"temporary-directory": str(tmp_path_factory.mktemp("dask"))}), \
            distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False, protocol="tcp",
                                     host="127.0.0.1", dashboard_address=":0") as cluster:
        yield cluster.scheduler_address


def test_the_dask_path_gives_the_same_outcomes_as_the_local_one(dask_address, cli):
    discovered = discover(INSTANCES / "theorem3" / "negative", INSTANCES / "closed")
    with open_executor(workers=1) as local:
        expected = run_regression(discovered, local)
    with open_executor(dask=dask_address) as remote:
        found = run_regression(discovered, remote)
    strip = lambda outcomes: [{k: v for k, v in o.to_dict().items() if k != "seconds"} for o in outcomes]
    assert strip(found) == strip(expected)
    res = cli("regress", INSTANCES / "closed", "--dask", dask_address, "--json")
    assert res.code == 0 and res.json()["counts"]["pass"] == len(res.json()["checks"])


def test_an_unreachable_dask_scheduler_is_an_invalid_parameter():
    from robustcheck.errors import InvalidParameter

    with pytest.raises(InvalidParameter, match="cannot reach the Dask scheduler"):
        with open_executor(dask="tcp://127.0.0.1:9", connect_timeout=1):
            pass


def test_a_time_limit_gives_unknown_never_a_verdict(cli):
    """r(D) of the 20-node paper graph cannot be settled in a microsecond: bounds only, exit 3."""
    res = cli("regress", INSTANCES / "paper/fig1_n20_k15.graphml", "--time-limit", "0.000001", "--workers", "1",
              "--json")
    data = res.json()
    assert res.code == 3 and data["counts"]["unknown"] == len(data["checks"])
    assert all(check["certificate"] is None for check in data["checks"] if check["found"] == "unknown")


def test_an_engine_with_a_bad_certificate_fails_the_run(monkeypatch, tmp_path):
    """A certificate the definitions reject is a regression of the tool: status mismatch, exit 1."""
    from robustcheck.catalogue import expectations
    from robustcheck.errors import InternalError

    def broken(*args, **kwargs):
        raise InternalError("engine returned a counterexample that is not one")

    monkeypatch.setattr(expectations.api, "verify", broken)
    path = _instance(tmp_path / "k4.graphml", complete(4), [
        {"id": "r2", "property": "r-robust", "r": 2, "expect": "holds", "source": SOURCE}])
    with open_executor(workers=1) as executor:
        [outcome] = run_regression(discover(path), executor)
    assert outcome.status == "mismatch" and "not one" in outcome.message and exit_status([outcome]) == 1
