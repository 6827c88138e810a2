"""``robustcheck check-proof``: re-check every certificate of a saved result, with nothing taken on trust.

For a DRAT certification the CNF is re-derived from the graph (whose hash the
result records and :func:`robustcheck.resultfile.load_result_graph` checks),
its SHA-256 compared with the recorded one, the proof file's SHA-256 compared
with the recorded one, and the checker run again. An order certificate
(strong, tlf) and a counterexample (``fails``) are re-checked by
``robustcheck.definitions``. Each statement gives one :class:`Finding`.
"""

from __future__ import annotations

import hashlib
import os
import stat
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import InvalidParameter
from ..graph import Digraph
from ..properties import QUANTITIES, Property, from_params
from .core import encoding_for
from .prove import check

__all__ = ["Finding", "recheck"]


@dataclass(frozen=True)
class Finding:
    """One statement of the result: what it is, whether it checked, and how."""

    subject: str
    ok: bool
    how: str
    checks: tuple[Mapping[str, Any], ...] = ()

    def to_dict(self) -> dict[str, Any]:
        return {"subject": self.subject, "certified": self.ok, "how": self.how, "checks": list(self.checks)}


def _file_sha256(path: Path) -> str | None:
    """SHA-256 of a regular file reached without following a link, read in chunks; None when there is none."""
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0))
    except OSError:
        return None
    with os.fdopen(fd, "rb") as handle:
        if not stat.S_ISREG(os.fstat(handle.fileno()).st_mode):
            return None
        sha = hashlib.sha256()
        for chunk in iter(lambda: handle.read(1 << 20), b""):
            sha.update(chunk)
        return sha.hexdigest()


def _drat(D: Digraph, prop: Property, record: Mapping[str, Any], folder: Path, subject: str,
          time_limit: float | None) -> Finding:
    enc = encoding_for(D, prop)
    derived = hashlib.sha256(enc.data).hexdigest()
    if derived != record["cnf"]["sha256"]:
        return Finding(subject, False, f"the CNF re-derived from the graph has SHA-256 {derived[:16]}..., the result "
                                       f"records {record['cnf']['sha256'][:16]}... (another encoding or an edited record)")
    name = record["proof"].get("file")
    if name is None:
        return Finding(subject, False, "the proof was not kept (certified without a directory); rerun with --certify DIR")
    proof = folder / name
    found = _file_sha256(proof)
    if found is None:
        return Finding(subject, False, f"{proof}: no such proof file (give the certify directory with --dir)")
    if found != record["proof"]["sha256"]:
        return Finding(subject, False, f"{proof}: SHA-256 {found[:16]}... differs from the recorded "
                                       f"{record['proof']['sha256'][:16]}... (the proof file was changed)")
    cnf_file = record["cnf"].get("file")
    cnf_path = folder / cnf_file if cnf_file and _file_sha256(folder / cnf_file) == derived else None
    checked = check(enc.data, proof, cnf_path=cnf_path, time_limit=time_limit)
    names = " and ".join(o.checker for o in checked.outcomes)
    outcomes = tuple(o.to_dict() for o in checked.outcomes)
    if not checked.verified:
        return Finding(subject, False, f"DRAT proof REJECTED by {names}", outcomes)
    return Finding(subject, True, f"holds, certified: DRAT proof checked by {names} (CNF re-derived from the graph, "
                                  f"SHA-256 {derived[:16]}... as recorded)", outcomes)


def _order(D: Digraph, prop: Property, order: Any, subject: str, whose: str) -> Finding:
    try:
        indices = list(D.resolve_each(order, "order", by_text=True))
    except InvalidParameter as error:  # a label the graph does not have
        return Finding(subject, False, f"the order certificate does not fit the graph: {error}")
    ok = prop.is_proof(D, {"order": indices})
    checker = getattr(prop, "proof_checker", "") or "robustcheck.definitions"
    return Finding(subject, ok, f"holds, certified: {whose} order certificate checked by {checker}" if ok
                   else f"the {whose} order certificate does NOT check ({checker})")


def _one(D: Digraph, name: str, params: Mapping[str, Any], verdict: str, certificate: Any,
         record: Mapping[str, Any] | None, folder: Path, subject: str, time_limit: float | None) -> Finding:
    prop = from_params(D, name, params)
    if verdict == "fails":
        witness = {k: set(D.resolve_each(v, k, by_text=True)) for k, v in (certificate or {}).items()}
        ok = prop.is_counterexample(D, witness)
        return Finding(subject, ok, "fails: the counterexample is re-checked by robustcheck.definitions" if ok
                       else "fails, but the counterexample does NOT check")
    if verdict != "holds":
        return Finding(subject, False, "unknown: nothing is claimed, nothing to check")
    if record is not None and not record.get("certified"):
        return Finding(subject, False, f"holds, not certified: {record.get('reason')}")
    if record is not None and record.get("kind") == "drat":
        return _drat(D, prop, record, folder, subject, time_limit)
    if record is not None and record.get("kind") == "order":
        return _order(D, prop, record.get("order"), subject, "the recorded")
    if isinstance(certificate, Mapping) and "order" in certificate:
        return _order(D, prop, certificate["order"], subject, "the result's")
    return Finding(subject, False, "holds, proved by the solver only: the result has no certificate to check "
                                   "(rerun with --certify DIR)")


def recheck(data: Mapping[str, Any], D: Digraph, folder: str | os.PathLike, *,
            time_limit: float | None = None) -> list[Finding]:
    """Re-check every certificate of the validated result ``data`` on its graph ``D``.

    ``folder`` is where the proof files are looked for (by the plain names the
    result records). For a measurement, the certified lower bounds of r and s
    (``certification`` in each bound) are checked.
    """
    where = Path(folder)
    if "property" in data:
        subject = f"{data['property']} {', '.join(f'{k} = {v}' for k, v in data['params'].items())}"
        return [_one(D, data["property"], data["params"], data["verdict"], data.get("certificate"),
                     data.get("certification"), where, subject, time_limit)]
    findings = []
    for key in ("r", "s"):  # the measured values whose lower bound measure --certify proves
        name = QUANTITIES[key].property.name
        bound = data.get(key)
        if not isinstance(bound, Mapping) or bound.get("certification") is None:
            continue
        record = bound["certification"]
        params = dict(record.get("params") or {})
        findings.append(_one(D, name, params, "holds", None, record, where,
                             f"{key} >= {bound['lower']} ({name} {', '.join(f'{k} = {v}' for k, v in params.items())})",
                             time_limit))
    return findings
