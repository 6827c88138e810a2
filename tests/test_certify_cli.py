"""verify --certify, measure --certify and check-proof on small graphs (docs/definitions.md, *Certified holds*)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

pytest.importorskip("dratify")


def _k6(folder: Path) -> Path:
    path = folder / "k6.edgelist"  # the complete digraph on 6 nodes: 3-robust, not 4-robust
    path.write_text("".join(f"{u} {v}\n" for u in range(6) for v in range(6) if u != v))
    return path


def _certify(cli, tmp_path: Path, *extra: str):
    graph = _k6(tmp_path)
    res = cli("verify", graph, "--property", "r-robust", "-r", "3", "--certify", tmp_path, "--json", *extra)
    assert res.code == 0, res.err
    (tmp_path / "result.json").write_text(res.out)
    return res.json()


def test_verify_certify_records_the_proof_and_check_proof_accepts_it(cli, tmp_path: Path) -> None:
    data = _certify(cli, tmp_path)
    record = data["certification"]
    assert record["certified"] is True and record["kind"] == "drat"
    assert (tmp_path / record["proof"]["file"]).stat().st_size == record["proof"]["bytes"]
    text = cli("verify", tmp_path / "k6.edgelist", "--property", "r-robust", "-r", "3", "--certify", tmp_path)
    assert "holds, certified: DRAT proof checked by dratify" in text.out
    assert "k6-r-robust-r3.drat already existed" in text.err and "k6-r-robust-r3-2.drat" in text.out
    res = cli("check-proof", tmp_path / "result.json")
    assert res.code == 0 and "holds, certified: DRAT proof checked by dratify" in res.out, res.out + res.err
    assert cli("check-proof", tmp_path / "result.json", "--json").json()["certified"] is True


def test_check_proof_rejects_an_edited_proof_and_an_edited_record(cli, tmp_path: Path) -> None:
    data = _certify(cli, tmp_path)
    proof = tmp_path / data["certification"]["proof"]["file"]
    lines = proof.read_text().splitlines()
    proof.write_text("\n".join(lines[:-1]) + "\n")  # the empty clause cut off
    res = cli("check-proof", tmp_path / "result.json")
    assert res.code == 1 and "differs from the recorded" in res.out
    # the record made to match the truncated proof: the hash now agrees, the checker rejects it
    import hashlib

    data["certification"]["proof"]["sha256"] = hashlib.sha256(proof.read_bytes()).hexdigest()
    (tmp_path / "result.json").write_text(json.dumps(data))
    res = cli("check-proof", tmp_path / "result.json")
    assert res.code == 1 and "REJECTED" in res.out, res.out
    # another r recorded: the CNF re-derived from the graph no longer has the recorded hash
    data["params"]["r"] = 2
    (tmp_path / "result.json").write_text(json.dumps(data))
    res = cli("check-proof", tmp_path / "result.json")
    assert res.code == 1 and "CNF re-derived from the graph has SHA-256" in res.out


def test_a_malformed_certification_record_is_exit_2_with_one_line(cli, tmp_path: Path) -> None:
    data = _certify(cli, tmp_path)
    for field, value, message in [("sha256", "abc", "certification.proof.sha256"),
                                  ("file", "../../etc/passwd", "plain file name")]:
        bad = json.loads(json.dumps(data))
        bad["certification"]["proof"][field] = value
        (tmp_path / "bad.json").write_text(json.dumps(bad))
        res = cli("check-proof", tmp_path / "bad.json")
        assert res.code == 2 and message in res.err and len(res.err.strip().splitlines()) == 1, res.err
    bad = json.loads(json.dumps(data))
    bad["verdict"], bad["certificate"] = "fails", {"S1": [0], "S2": [1]}
    (tmp_path / "bad.json").write_text(json.dumps(bad))
    res = cli("check-proof", tmp_path / "bad.json")
    assert res.code == 2 and "only for a holds verdict" in res.err


def test_a_holds_without_certification_is_not_certified(cli, tmp_path: Path) -> None:
    graph = _k6(tmp_path)
    res = cli("verify", graph, "--property", "r-robust", "-r", "3", "--json")
    (tmp_path / "plain.json").write_text(res.out)
    res = cli("check-proof", tmp_path / "plain.json")
    assert res.code == 1 and "proved by the solver only" in res.out


def test_strong_and_tlf_holds_are_checked_by_their_orders(cli, tmp_path: Path) -> None:
    graph = _k6(tmp_path)
    for args in (["--property", "strong", "-r", "2"], ["--property", "tlf", "-F", "1"]):
        res = cli("verify", graph, *args, "--leaders", "0,1", "--certify", tmp_path, "--json")
        assert res.code == 0, res.err
        assert res.json()["certification"]["kind"] == "order"
        (tmp_path / "lead.json").write_text(res.out)
        checked = cli("check-proof", tmp_path / "lead.json")
        assert checked.code == 0 and "order certificate checked by robustcheck.definitions" in checked.out
        bad = res.json()
        bad["certification"]["order"] = list(reversed(bad["certification"]["order"]))[:1]
        (tmp_path / "lead.json").write_text(json.dumps(bad))
        assert cli("check-proof", tmp_path / "lead.json").code == 1


def test_a_fails_is_rechecked_and_certify_leaves_it_alone(cli, tmp_path: Path) -> None:
    graph = _k6(tmp_path)
    res = cli("verify", graph, "--property", "r-robust", "-r", "4", "--certify", tmp_path, "--json")
    assert res.code == 1 and "certification" not in res.json()
    (tmp_path / "fails.json").write_text(res.out)
    checked = cli("check-proof", tmp_path / "fails.json")
    assert checked.code == 0 and "counterexample is re-checked" in checked.out


def test_measure_certify_certifies_the_lower_bounds(cli, tmp_path: Path) -> None:
    graph = _k6(tmp_path)
    res = cli("measure", graph, "--certify", tmp_path, "--json")
    assert res.code == 0, res.err
    data = res.json()
    assert data["r"]["value"] == 3 and data["r"]["certification"]["params"] == {"r": 3}
    assert data["s"]["certification"]["params"] == {"r": 3, "s": data["s"]["value"]}
    (tmp_path / "m.json").write_text(res.out)
    checked = cli("check-proof", tmp_path / "m.json")
    assert checked.code == 0 and checked.out.count("holds, certified: DRAT") == 2, checked.out
    text = cli("measure", graph, "--certify", tmp_path)
    assert text.out.count("lower bound (r=3") == 2 and "holds, certified: DRAT proof checked by" in text.out
    assert cli("report", tmp_path / "m.json", "--out", tmp_path / "rep").code == 0
    assert (tmp_path / "rep" / "report.md").read_text().count("holds, certified: DRAT proof checked by") == 2


def test_a_missing_certify_directory_is_refused_before_the_search(cli, tmp_path: Path) -> None:
    res = cli("verify", _k6(tmp_path), "--property", "r-robust", "-r", "3", "--certify", tmp_path / "nope")
    assert res.code == 2 and "does not exist" in res.err


def test_without_dratify_the_error_names_the_extra(monkeypatch: pytest.MonkeyPatch) -> None:
    import builtins

    from robustcheck.certify.prove import require_checker
    from robustcheck.errors import EngineUnavailable

    real = builtins.__import__

    def no_dratify(name, *args, **kwargs):
        if name == "dratify":
            raise ImportError(name)
        return real(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_dratify)
    with pytest.raises(EngineUnavailable, match=r"pip install -e '\.\[certify\]'"):
        require_checker()


def test_the_report_keeps_certified_apart_from_proved_by_the_solver(cli, tmp_path: Path) -> None:
    _certify(cli, tmp_path)
    assert cli("report", tmp_path / "result.json", "--out", tmp_path / "rep").code == 0
    text = (tmp_path / "rep" / "report.md").read_text()
    assert "holds, certified: DRAT proof checked by dratify" in text and "holds, proved by" not in text
    plain = cli("verify", tmp_path / "k6.edgelist", "--property", "r-robust", "-r", "2", "--json")
    (tmp_path / "plain.json").write_text(plain.out)
    assert cli("report", tmp_path / "plain.json", "--out", tmp_path / "rep2").code == 0
    text = (tmp_path / "rep2" / "report.md").read_text()
    assert "holds, proved by" in text and "not certified" in text and "certified: DRAT" not in text


def test_regress_certify_certifies_the_holds_checks_up_to_the_size_given(cli, tmp_path: Path) -> None:
    import shutil

    root = Path(__file__).resolve().parent.parent / "instances" / "closed"
    for name in ("complete_n5.graphml", "dcycle_n6.graphml"):
        shutil.copy(root / name, tmp_path / name)
    res = cli("regress", tmp_path, "--certify", "8", "--workers", "1", "--json")
    assert res.code == 0, res.err
    checks = res.json()["checks"]
    holds = [c for c in checks if c["found"] == "holds" and c["status"] == "pass" and "property" not in c]
    assert holds and all((c["certified"] or "").startswith("yes: ") for c in holds), checks
    assert all(c["certified"] is None for c in checks if c["found"] != "holds")
    small = cli("regress", tmp_path, "--certify", "4", "--workers", "1", "--json").json()["checks"]
    assert all(c["certified"] is None for c in small)  # both graphs have more than 4 nodes
