"""The simulator's kernels compiled before a run's first evaluation is timed.

simulate compiles its numba kernels on its first flight on a machine (1-2 minutes, then
cached). Every evaluation has a time-out, so a compile must never fall inside one: a run
that had would differ from the same run on a warm cache (docs/model.md §9: a run's results
depend on its parameters and seed, not on timing). Where ``simulate --describe`` says the
kernels are not cached, gp first flies one trial of a one-node program with the run's
simulation, under no evaluation's time-out, and says so when it starts and when it ends.
"""

from __future__ import annotations

import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from gp.errors import GPError
from gp.evaluation.individual import evaluation_args
from gp.evaluation.programs import ProcessPool
from gp.params import Params
from primitives import SETS
from primitives.atomic_write import write_atomically
from primitives.individual import individual_text

COMPILE_SECONDS = 1800.0  # a compile on a loaded machine takes minutes; this long is a hang
COMPILING = (
    "gp: simulate compiles its kernels, once, before the first evaluation "
    "(1-2 minutes, then cached)"
)


def compile_kernels(params: Params, say: Callable[[str], None]) -> float:
    """Fly one trial of the run's simulation so that simulate compiles (and caches) its
    kernels; the seconds it took. GPError if it fails: no evaluation could fly either."""
    say(COMPILING)
    start = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="gp-compile-") as folder:
        sexpr, module = Path(folder) / "compile.sexpr", Path(folder) / "compile.py"
        terminal = SETS[params.primitive_set].terminals[0]  # any program flies the kernels
        write_atomically(sexpr, individual_text((terminal,) * params.trees))
        for program, args in (
            ("convert", [str(sexpr), "-o", str(module)]),
            ("simulate", evaluation_args(module, params.replace(trials=1), params.seed, None)),
        ):
            answer = ProcessPool(program, 1, COMPILE_SECONDS).run(args)
            if not answer.ok:
                why = answer.stderr.strip().removeprefix("Error: ") or f"exit {answer.exit}"
                raise GPError(f"{program} failed while simulate compiled its kernels: {why}")
    seconds = time.monotonic() - start
    say(f"gp: simulate's kernels compiled in {seconds:.0f} s")
    return seconds
