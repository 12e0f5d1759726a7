"""Before a run starts: simulate itself judges the simulation every evaluation will ask for.

``simulate --describe`` with an evaluation's arguments checks the map, every simulation
parameter, the number of steps and the memory the flight needs, and flies nothing. A run
that simulate would refuse is refused at once with simulate's own message, instead of
failing every one of its evaluations.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

from gp.errors import GPError
from gp.evaluate import evaluation_args
from gp.params import Params
from gp.programs import ProcessPool

DESCRIBE_SECONDS = 120.0  # simulate starts (imports numpy and its kernels) and answers


COMPILE_NOTICE = (
    "gp: simulate compiles its kernels on its first flight, once: the first evaluations "
    "wait about a minute (then they are cached)"
)


def check_simulation(params: Params, say: Callable[[str], None] | None = None) -> None:
    """GPError with simulate's message if it refuses the run's simulations; ``say`` is
    told when the first flights will wait for simulate to compile its kernels."""
    controller, *flight = evaluation_args(Path("controller.py"), params, params.seed, out=None)
    answer = ProcessPool("simulate", 1, DESCRIBE_SECONDS).run(["--describe", *flight])
    if not answer.ok:
        message = answer.stderr.strip().removeprefix("Error: ") or f"exit {answer.exit}"
        raise GPError(f"simulate refuses the run's simulations: {message}")
    if say is not None and not _kernels_compiled(answer.stdout):
        say(COMPILE_NOTICE)


def _kernels_compiled(described: str) -> bool:
    try:
        return bool(json.loads(described).get("kernels_compiled", True))
    except (ValueError, AttributeError):
        return True  # not simulate's description: say nothing of it
