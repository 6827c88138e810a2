"""The catalogue's executor is :mod:`robustcheck.executor` (a lower layer, so engines can use it too).

Kept so that ``robustcheck.catalogue.executor`` still imports.
"""

from ..executor import default_workers, open_executor, run_tasks

__all__ = ["open_executor", "run_tasks", "default_workers"]
