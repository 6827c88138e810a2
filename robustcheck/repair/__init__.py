"""Repair: the fewest (or cheapest) arcs that make a digraph r-robust, (r,s)-robust, strongly r-robust
or TLF robust, with proofs.

* :mod:`.core`: :func:`repair`, the front door (validation, the before verdict, impossible targets,
  dispatch, the final re-verification);
* :mod:`.pairs`: the exact counterexample-guided search for r-robust and rs-robust (the cuts and
  their proofs of validity are its docstring);
* :mod:`.activation`: strong and tlf (the greedy with its packing bound, the exact search with peel
  counterexamples, the order MILP with optional new leaders);
* :mod:`.master`: the SAT and MILP masters;
* :mod:`.candidates`: reading the candidate arcs (a file, or labels);
* :mod:`.problem`: the problem by index; :mod:`.result`: the :class:`Repair` record;
* :mod:`.replay`: the attack of the original counterexample, replayed before and after the repair.

``robustcheck.repair``, the attribute of the top-level package, is the function :func:`repair`
(the public API); import this package's modules with ``from robustcheck.repair import pairs``.
"""

from .candidates import CandidateArcs, read_candidates
from .core import repair
from .result import EXIT_STATUS, STATUSES, Repair

__all__ = ["repair", "Repair", "read_candidates", "CandidateArcs", "STATUSES", "EXIT_STATUS"]
