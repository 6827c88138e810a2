"""The instance catalogue: graph families, expectations, regression runs and theorem sweeps.

* :mod:`~robustcheck.catalogue.generate`: the graph families (``robustcheck generate``).
* :mod:`~robustcheck.catalogue.manifest`: the catalogue under instances/ as data.
* :mod:`~robustcheck.catalogue.expectations`: the ``expectations`` schema and re-checking one.
* :mod:`~robustcheck.catalogue.regress`: re-verify every expectation (``robustcheck regress``).
* :mod:`~robustcheck.catalogue.sweep`: Theorems 3 and 4 against an exact engine (``robustcheck sweep``).
* :mod:`~robustcheck.catalogue.executor`: one ``concurrent.futures`` path for local processes and Dask.
"""

from .executor import open_executor, run_tasks
from .expectations import Expectation, Outcome, check_expectation, encode_expectations, parse_expectations
from .generate import FAMILIES, build
from .regress import discover, exit_status, run_regression

__all__ = ["open_executor", "run_tasks", "Expectation", "Outcome", "check_expectation", "encode_expectations",
           "parse_expectations", "FAMILIES", "build", "discover", "exit_status", "run_regression"]
