"""Certified holds: the proof is written to a file, its hashes recorded, and the checker chain
rejects corrupted proofs (docs/definitions.md, *Certified holds*)."""

from __future__ import annotations

import hashlib
import io
import json
from pathlib import Path

import networkx as nx
import pytest

from robustcheck.certify.core import certify, encoding_for
from robustcheck.certify.prove import check, drat_text
from robustcheck.graph import Digraph, as_digraph
from robustcheck.properties import make_property

pytest.importorskip("dratify")

K6 = as_digraph(nx.complete_graph(6, nx.DiGraph))  # 3-robust: ⌈6/2⌉ = 3 (docs/definitions.md, *Extremal values*)


def _certified(tmp_path: Path, D: Digraph = K6, prop: str = "r-robust", **params: int) -> tuple[dict, bytes, list[str]]:
    rec = certify(D, make_property(D, prop, **params), tmp_path, graph_name="k6")
    assert rec["certified"], rec
    cnf = (tmp_path / rec["cnf"]["file"]).read_bytes()
    proof = (tmp_path / rec["proof"]["file"]).read_text().splitlines()
    return rec, cnf, proof


def _check(tmp_path: Path, cnf: bytes, lines: list[str], engine: str = "auto") -> bool:
    path = tmp_path / "corrupted.drat"
    path.write_text("".join(f"{line}\n" for line in lines))
    return check(cnf, path, engine=engine).verified


def test_a_holds_gets_a_proof_file_with_its_hashes_and_a_verified_check(tmp_path: Path) -> None:
    rec, cnf, proof = _certified(tmp_path, r=3)
    assert rec["cnf"]["sha256"] == hashlib.sha256(cnf).hexdigest() == hashlib.sha256(
        encoding_for(K6, make_property(K6, "r-robust", r=3)).data).hexdigest()
    data = (tmp_path / rec["proof"]["file"]).read_bytes()
    assert rec["proof"] == {"file": "k6-r-robust-r3.drat", "format": "DRAT", "sha256": hashlib.sha256(data).hexdigest(),
                            "bytes": len(data), "lines": len(proof)}
    assert proof[-1] == "0"  # the empty clause ends the refutation
    assert [c["verdict"] for c in rec["checks"]] == ["VERIFIED"] * len(rec["checks"])
    assert rec["checks"][0]["checker"].startswith("dratify ")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["k6-r-robust-r3.cnf", "k6-r-robust-r3.drat"]


def test_rs_robust_holds_is_certified_and_fails_are_internal_errors(tmp_path: Path) -> None:
    _certified(tmp_path, prop="rs-robust", r=3, s=6)  # K6 is (3, 6)-robust: s*(3) = n for complete digraphs
    from robustcheck.errors import InternalError

    with pytest.raises(InternalError, match="counterexample"):  # K6 is not 4-robust: the CNF has a model
        certify(K6, make_property(K6, "r-robust", r=4), tmp_path)


def test_existing_files_are_never_replaced(tmp_path: Path) -> None:
    (tmp_path / "k6-r-robust-r3.cnf").write_text("mine\n")
    rec, _, _ = _certified(tmp_path, r=3)
    assert rec["cnf"]["file"] == "k6-r-robust-r3-2.cnf" and "nothing was replaced" in rec["note"]
    assert (tmp_path / "k6-r-robust-r3.cnf").read_text() == "mine\n"


def test_without_a_directory_nothing_is_left_behind(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import tempfile

    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    rec = certify(K6, make_property(K6, "r-robust", r=2), None)
    assert rec["certified"] and rec["proof"]["file"] is None and list(tmp_path.iterdir()) == []


def test_a_time_limit_gives_certified_no_with_the_reason(tmp_path: Path) -> None:
    D = as_digraph(nx.gnp_random_graph(30, 0.5, seed=1))
    rec = certify(D, make_property(D, "r-robust", r=8), tmp_path, time_limit=0.0)
    assert rec["certified"] is False and "time limit" in rec["reason"]


# -- the checker chain on corrupted proofs ------------------------------------------------

def _propagates_to_conflict(clauses: list[tuple[int, ...]], assumed: set[int]) -> bool:
    """Naive unit propagation (no watches, no cleverness): True when it reaches a conflict."""
    true = set(assumed)
    changed = True
    while changed:
        changed = False
        for clause in clauses:
            if any(lit in true for lit in clause):
                continue
            open_ = [lit for lit in clause if -lit not in true]
            if not open_:
                return True
            if len(open_) == 1:
                true.add(open_[0])
                changed = True
    return False


def _valid_step(clauses: list[tuple[int, ...]], lemma: tuple[int, ...]) -> bool:
    """RUP, or RAT on the first literal: the two rules of DRAT."""
    if _propagates_to_conflict(clauses, {-lit for lit in lemma}):
        return True
    pivot = lemma[0]
    return all(_propagates_to_conflict(clauses, {-lit for lit in lemma} | {-lit for lit in other if lit != -pivot})
               for other in clauses if -pivot in other)


def test_a_flipped_literal_that_breaks_a_step_is_rejected(tmp_path: Path) -> None:
    _, cnf, proof = _certified(tmp_path, r=3)
    formula = [tuple(map(int, line.split()[:-1])) for line in cnf.decode().splitlines()
               if line and line[0] not in "cp"]
    broken = 0
    clauses = list(formula)
    for k, line in enumerate(proof[:40]):
        if line.startswith("d"):
            gone = sorted(map(int, line.split()[1:-1]))
            clauses = [c for c in clauses if sorted(c) != gone]  # every copy: only stricter
            continue
        lemma = tuple(map(int, line.split()[:-1]))
        if lemma:
            flipped = (-lemma[0], *lemma[1:])
            if not _valid_step(clauses, flipped):  # the flipped lemma follows by neither rule
                broken += 1
                assert not _check(tmp_path, cnf, [*proof[:k], " ".join(map(str, flipped)) + " 0", *proof[k + 1:]])
                assert not _check(tmp_path, cnf, [*proof[:k], " ".join(map(str, flipped)) + " 0", *proof[k + 1:]],
                                  engine="python")
        clauses.append(lemma)
    assert broken >= 3  # the test did test something
    assert _check(tmp_path, cnf, proof) and _check(tmp_path, cnf, proof, engine="python")


def test_a_deleted_cnf_clause_is_rejected(tmp_path: Path) -> None:
    _, cnf, proof = _certified(tmp_path, r=3)
    lines = cnf.decode().splitlines()
    nonempty = next(i for i, line in enumerate(lines) if line == " ".join(str(i + 1) for i in range(6)) + " 0")
    header = next(i for i, line in enumerate(lines) if line.startswith("p cnf"))
    _, _, variables, count = lines[header].split()
    # Without "S1 is nonempty" the CNF is satisfiable (S1 = ∅, S2 = V), so no proof can be valid.
    smaller = [*lines[:header], f"p cnf {variables} {int(count) - 1}", *lines[header + 1:nonempty], *lines[nonempty + 1:]]
    assert not _check(tmp_path, ("\n".join(smaller) + "\n").encode(), proof)
    assert not _check(tmp_path, ("\n".join(smaller) + "\n").encode(), proof, engine="python")


def test_a_truncated_proof_is_rejected(tmp_path: Path) -> None:
    _, cnf, proof = _certified(tmp_path, r=3)
    for cut in (len(proof) - 1, len(proof) // 2, 0):
        assert not _check(tmp_path, cnf, proof[:cut])
        assert not _check(tmp_path, cnf, proof[:cut], engine="python")
    assert not _check(tmp_path, cnf, [*proof[:-2], proof[-2][: len(proof[-2]) // 2]])  # cut inside a line


def test_binary_drat_decodes_to_text() -> None:
    # 'a' 2 5 0 is the clause (1 -2); 'd' 4 0 deletes (2); 'a' 0 is the empty clause
    data = bytes([97, 2, 5, 0, 100, 4, 0, 97, 0]) + bytes([97, 0x82, 0x01, 0])  # 130 = 2 * 65: the clause (65)
    assert b"".join(drat_text(io.BytesIO(data))) == b"1 -2 0\nd 2 0\n0\n65 0\n"
    with pytest.raises(ValueError, match="middle of a step"):
        b"".join(drat_text(io.BytesIO(bytes([97, 2]))))
    with pytest.raises(ValueError, match="cannot start"):
        b"".join(drat_text(io.BytesIO(bytes([5]))))


def test_the_record_is_json(tmp_path: Path) -> None:
    rec, _, _ = _certified(tmp_path, r=2)
    assert json.loads(json.dumps(rec)) == rec


def test_the_api_certifies_a_holds_and_only_a_holds(tmp_path: Path) -> None:
    from robustcheck import verify

    res = verify(nx.complete_graph(6, nx.DiGraph), "rs-robust", r=3, s=6, certify=tmp_path, graph_name="k6")
    assert res.holds and res.certification is not None and res.certification["certified"] is True
    assert res.to_dict()["certification"]["proof"]["file"] == "k6-rs-robust-r3-s6.drat"
    kept = verify(nx.complete_graph(6, nx.DiGraph), "r-robust", r=3, certify=True)
    assert kept.certification is not None and kept.certification["proof"]["file"] is None
    fails = verify(nx.complete_graph(6, nx.DiGraph), "r-robust", r=4, certify=True)
    assert fails.fails and fails.certification is None and "certification" not in fails.to_dict()
    plain = verify(nx.complete_graph(6, nx.DiGraph), "r-robust", r=3)
    assert plain.certification is None and "certification" not in plain.to_dict()
    from robustcheck.result import Result

    assert Result.from_dict(res.to_dict()).certification == res.certification


def test_a_streamed_file_is_written_whole_or_not_at_all(tmp_path: Path) -> None:
    from robustcheck.files import write_file

    write_file(tmp_path / "ok.txt", iter([b"a\n", b"b\n"]))
    assert (tmp_path / "ok.txt").read_bytes() == b"a\nb\n"

    def broken():
        yield b"partial\n"
        raise ValueError("the stream broke")

    with pytest.raises(ValueError, match="the stream broke"):
        write_file(tmp_path / "bad.txt", broken())
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ok.txt"]  # no bad.txt, no .partial file


def test_drat_trim_on_path_is_run_too_and_must_agree(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import os
    import stat

    (tmp_path / "proofs").mkdir()
    _, cnf, proof = _certified(tmp_path / "proofs", r=3)
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    verdict = tmp_path / "verdict"
    fake = bin_dir / "drat-trim"  # stands in for drat-trim: answers what the test tells it, for files that exist
    fake.write_text(f'#!/bin/sh\n[ -f "$1" ] && [ -f "$2" ] && cat "{verdict}"\n')
    fake.chmod(fake.stat().st_mode | stat.S_IXUSR)
    monkeypatch.setenv("PATH", f"{bin_dir}{os.pathsep}{os.environ['PATH']}")
    (tmp_path / "f.cnf").write_bytes(cnf)
    (tmp_path / "p.drat").write_text("".join(f"{line}\n" for line in proof))
    verdict.write_text("c drat-trim\ns VERIFIED\n")
    both = check(cnf, tmp_path / "p.drat", cnf_path=tmp_path / "f.cnf")
    assert [o.checker for o in both.outcomes][1:] == ["drat-trim"] and both.verified
    verdict.write_text("s NOT VERIFIED\n")
    assert not check(cnf, tmp_path / "p.drat", cnf_path=tmp_path / "f.cnf").verified  # dratify alone is not enough


def test_file_names_are_plain_whatever_the_graph_is_called() -> None:
    import re

    from robustcheck.certify.core import stem_for

    prop = make_property(K6, "rs-robust", r=2, s=3)
    for name in ("-odd name", "../../etc/passwd", ".hidden", "", None, "ünïcode"):
        stem = stem_for(prop, name)
        assert re.fullmatch(r"[A-Za-z0-9_][A-Za-z0-9_.-]*", stem) and stem.endswith("-rs-robust-r2-s3"), stem
