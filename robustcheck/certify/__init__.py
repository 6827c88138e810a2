"""Certified ``holds`` verdicts: a plain CNF, a DRAT proof streamed to a file, an independent checker.

See docs/definitions.md, *Certified holds*. :mod:`.encode` writes the CNF
(no engine code); :mod:`.prove` solves it with a proof-logging solver and
checks the proof with ``dratify`` (and ``drat-trim`` where it is on PATH).
"""
