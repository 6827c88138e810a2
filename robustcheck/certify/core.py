"""Certify a ``holds``: write the CNF and its DRAT proof into a directory, check the proof, record it all.

:func:`certify` is what ``verify --certify DIR``, ``measure --certify DIR`` and
``certify=True`` in the API call after the plain answer is known; it never
changes that answer. Where the certificate cannot be had (a time limit, the
solver finding a model, a checker rejecting the proof) the record says
``certified: false`` with the reason.

The record (``Result.certification``, checked by :mod:`robustcheck.resultfile`)::

    {"certified": true, "kind": "drat", "encoding": "robustcheck-certify-1",
     "cnf": {"file": NAME, "sha256": HEX, "bytes": N, "variables": N, "clauses": N},
     "proof": {"file": NAME, "format": "DRAT", "sha256": HEX, "bytes": N, "lines": N},
     "solver": "...", "checks": [{"checker": ..., "verdict": "VERIFIED", "seconds": ..., "reason": ...}],
     "seconds": {"solve": ..., "check": ...}}

File names are chosen fresh: an existing file is never replaced; when the
plain name is taken, ``-2``, ``-3``, ... is appended and the record's
``note`` says so.
"""

from __future__ import annotations

import hashlib
import os
import re
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ..errors import InternalError, InvalidParameter
from ..files import write_file
from ..graph import Digraph
from ..properties import Property, RRobust, RSRobust
from .encode import ENCODING, Encoding, encode_robust, encode_rs
from .order import order_certificate
from .prove import Hashing, check, drat_text, solve

__all__ = ["certify", "certification", "encoding_for", "certifiable", "stem_for"]


#: The CNF of each property that a DRAT proof certifies (:attr:`~robustcheck.properties.Property.certified_by`
#: ``drat``), by type: each keeps its own encoding, byte for byte, so check-proof can re-derive it.
ENCODERS: dict[type[Property], Callable[[Digraph, Any], Encoding]] = {
    RRobust: lambda D, prop: encode_robust(D, prop.r),
    RSRobust: lambda D, prop: encode_rs(D, prop.r, prop.s),
}


def certifiable(prop: Property) -> bool:
    """True for the properties a DRAT proof can certify (r-robust, rs-robust)."""
    return prop.certified_by == "drat" and type(prop) in ENCODERS


def encoding_for(D: Digraph, prop: Property) -> Encoding:
    """The CNF of docs/definitions.md, *Certified holds*, for ``prop`` on ``D``."""
    encoder = ENCODERS.get(type(prop)) if prop.certified_by == "drat" else None
    if encoder is None:
        raise InvalidParameter(f"{prop.name} has no DRAT certificate" + (
            " (its holds carries an order certificate)" if prop.certified_by == "order" else ""))
    return encoder(D, prop)


def stem_for(prop: Property, graph_name: str | None = None) -> str:
    """A file-name stem such as ``gnp_n30_p50-r-robust-r7``."""
    params = "-".join(f"{k}{getattr(prop, k)}" for k in prop.parameters)
    base = re.sub(r"[^A-Za-z0-9_.-]+", "_", graph_name or "graph").strip("._-") or "graph"
    return f"{base}-{prop.name}-{params}"


def _fresh(directory: Path, stem: str) -> tuple[str, str | None]:
    """A stem whose .cnf and .drat are both free in ``directory``, and a note when it is not ``stem``."""
    for attempt in range(1, 1000):
        candidate = stem if attempt == 1 else f"{stem}-{attempt}"
        if not any(os.path.lexists(directory / f"{candidate}{ext}") for ext in (".cnf", ".drat")):
            note = None if attempt == 1 else (f"{stem}.cnf or {stem}.drat already existed in {directory}; "
                                              f"wrote {candidate}.* instead (nothing was replaced)")
            return candidate, note
    raise InvalidParameter(f"{directory}: no free name for {stem}.cnf and {stem}.drat")


def _failed(reason: str, **extra: Any) -> dict[str, Any]:
    return {"certified": False, "kind": "drat", "encoding": ENCODING, "reason": reason, **extra}


def certify(D: Digraph, prop: Property, directory: str | os.PathLike | None, *, graph_name: str | None = None,
            time_limit: float | None = None) -> dict[str, Any]:
    """Prove that ``prop`` holds on ``D`` by a checked DRAT proof; return the certification record.

    ``directory`` receives ``STEM.cnf`` and ``STEM.drat``; with None they go
    to a temporary directory that is removed afterwards (the record then
    names no files). ``time_limit`` bounds the solver and drat-trim; the
    in-process dratify check runs to its end (it has no time limit).
    Raises EngineUnavailable when dratify is missing, InternalError when the
    CNF has a model that is a re-checked counterexample (an engine said
    ``holds`` wrongly).
    """
    if directory is None:
        with tempfile.TemporaryDirectory(prefix="robustcheck-certify-") as scratch:
            record = certify(D, prop, scratch, graph_name=graph_name, time_limit=time_limit)
        for part in ("cnf", "proof"):
            if part in record:
                record[part] = {**record[part], "file": None}
        record.pop("note", None)
        return record
    folder = Path(directory)
    if not folder.is_dir():
        raise InvalidParameter(f"{folder}: the --certify directory does not exist")
    enc = encoding_for(D, prop)
    stem, note = _fresh(folder, stem_for(prop, graph_name))
    cnf_name, proof_name = f"{stem}.cnf", f"{stem}.drat"
    write_file(folder / cnf_name, enc.data)
    cnf_record: dict[str, Any] = {"file": cnf_name, "sha256": hashlib.sha256(enc.data).hexdigest(),
                                  "bytes": len(enc.data), "variables": enc.variables, "clauses": enc.clauses}
    written: dict[str, Hashing] = {}
    problems: list[str] = []

    def stream(binary: Any) -> None:
        hashing = Hashing(drat_text(binary))
        try:
            write_file(folder / proof_name, hashing)
        except ValueError as error:  # the solver's binary trace does not decode: no proof file is left
            problems.append(str(error))
        else:
            written["proof"] = hashing

    outcome = solve(enc.text, time_limit, stream)
    extra: dict[str, Any] = {"cnf": cnf_record, "solver": outcome.solver, "seconds": {"solve": round(outcome.seconds, 6)}}
    if note:
        extra["note"] = note
    if outcome.status == "limit":
        return _failed(f"the proof-logging solver reached the time limit ({time_limit:g} s)", **extra)
    if outcome.status == "sat":
        model = set(outcome.model or ())
        S1 = [i for i in range(D.n) if i + 1 in model]
        S2 = [i for i in range(D.n) if D.n + i + 1 in model]
        if prop.is_counterexample(D, {"S1": S1, "S2": S2}):
            raise InternalError(f"an engine said {prop.describe(D)} holds, but the certification CNF has a model "
                                f"that is a counterexample (S1 = {S1}, S2 = {S2})")
        raise InternalError("the certification CNF has a model that is not a counterexample: an encoder bug")
    if problems:
        return _failed(f"the solver's proof could not be read: {problems[0]}", **extra)
    proof = written["proof"]
    proof_record = {"file": proof_name, "format": "DRAT", "sha256": proof.sha256, "bytes": proof.size,
                    "lines": proof.lines}
    start = time.perf_counter()
    remaining = None if time_limit is None else max(time_limit - outcome.seconds, 1.0)
    checked = check(enc.data, folder / proof_name, cnf_path=folder / cnf_name, time_limit=remaining)
    extra["seconds"]["check"] = round(time.perf_counter() - start, 6)
    extra |= {"proof": proof_record, "checks": [o.to_dict() for o in checked.outcomes]}
    if not checked.verified:
        rejected = ", ".join(o.checker for o in checked.outcomes if not o.verified)
        return _failed(f"the proof was rejected by {rejected}", **extra)
    return {"certified": True, "kind": "drat", "encoding": ENCODING, **extra}


def certification(D: Digraph, prop: Property, directory: str | os.PathLike | None, *,
                  graph_name: str | None = None, time_limit: float | None = None) -> dict[str, Any] | None:
    """The certification record of a ``holds`` of ``prop``, of the kind its type names
    (:attr:`~robustcheck.properties.Property.certified_by`): a checked DRAT proof, an order checked by the
    definitions, or None for a property with no independent certificate."""
    if certifiable(prop):
        return certify(D, prop, directory, graph_name=graph_name, time_limit=time_limit)
    if prop.certified_by == "order":
        return order_certificate(D, prop)
    return None
