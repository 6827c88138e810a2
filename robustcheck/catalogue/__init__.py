"""The instance catalogue: expectations, regression runs and theorem checks (graphs come from
:mod:`robustcheck.families`).

* :mod:`~robustcheck.catalogue.manifest`: the catalogue under instances/ as data.
* :mod:`~robustcheck.catalogue.expectations`: the ``expectations`` schema and re-checking one.
* :mod:`~robustcheck.catalogue.regress`: re-verify every expectation (``robustcheck regress``).
* :mod:`~robustcheck.catalogue.theorem`: Theorems 3 and 4 next to the exact verdicts (``robustcheck theorem``).
* :mod:`~robustcheck.catalogue.sweep`: Theorems 3 and 4 on many configurations (``robustcheck sweep``).
"""

from ..executor import open_executor, run_tasks
from .expectations import Expectation, Outcome, check_expectation, encode_expectations, parse_expectations
from .regress import discover, exit_status, run_regression

__all__ = ["open_executor", "run_tasks", "Expectation", "Outcome", "check_expectation", "encode_expectations",
           "parse_expectations", "discover", "exit_status", "run_regression"]
