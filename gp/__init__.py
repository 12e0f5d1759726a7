"""`gp`: the steady-state GP engine (`gp evolve`) and the tools around its runs.

The names a program that uses gp from Python needs, importable from here (each loaded on
first use, so that ``import gp.errors`` does not import the whole package)::

    from gp import Params, new_run, reopen_run, execute, FunctionEvaluator, Job, Result

docs/architecture.md says what each subpackage holds.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from gp.errors import GPError

if TYPE_CHECKING:  # "X as X": re-exported for type checkers, loaded lazily below
    from gp.engine.jobs import Evaluator as Evaluator
    from gp.engine.jobs import FunctionEvaluator as FunctionEvaluator
    from gp.engine.jobs import Job as Job
    from gp.engine.jobs import Result as Result
    from gp.evaluation.individual import FileEvaluator as FileEvaluator
    from gp.evaluation.individual import evaluate_in as evaluate_in
    from gp.evaluation.pool import ServerPool as ServerPool
    from gp.evaluation.programs import Answer as Answer
    from gp.evaluation.programs import ProcessPool as ProcessPool
    from gp.params import Params as Params
    from gp.run.runner import execute as execute
    from gp.run.runner import new_run as new_run
    from gp.run.runner import reopen_run as reopen_run

PUBLIC = {
    "Params": "gp.params",
    "new_run": "gp.run.runner",
    "reopen_run": "gp.run.runner",
    "execute": "gp.run.runner",
    "Evaluator": "gp.engine.jobs",
    "FunctionEvaluator": "gp.engine.jobs",
    "Job": "gp.engine.jobs",
    "Result": "gp.engine.jobs",
    "FileEvaluator": "gp.evaluation.individual",
    "evaluate_in": "gp.evaluation.individual",
    "ServerPool": "gp.evaluation.pool",
    "ProcessPool": "gp.evaluation.programs",
    "Answer": "gp.evaluation.programs",
}

__all__ = ["GPError", *PUBLIC]


def __getattr__(name: str) -> Any:
    if name not in PUBLIC:
        raise AttributeError(f"module 'gp' has no attribute {name!r}")
    return getattr(importlib.import_module(PUBLIC[name]), name)
