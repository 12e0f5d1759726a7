"""``simulate --timeout SECONDS``: the command flown in a child process, stopped with
everything it started once the time is up.

A thread or an alarm in the process itself would wait for the interpreter: a compiled
flight, or a controller stuck in C code, holds it for as long as it runs. A child is
stopped whatever it does: it leads its own process group (a controller's own children
die with it), and it dies with this process (:mod:`primitives.lifeline`). It writes to the
same standard output and error, so nothing of its output is held back.
"""

from __future__ import annotations

import subprocess
import sys

from primitives.lifeline import kill_tree, start_owned
from simulator.errors import SimulationError

OFF = 0.0  # --timeout 0: no deadline (the default, and what the child is given)
# the child: the same command line, its last --timeout (the one click takes) OFF
CHILD = "from simulator.cli import main; main(prog_name='simulate')"


def fly_within(args: list[str], seconds: float) -> int:
    """Run ``simulate ARGS`` in a child and return its exit status; a SimulationError
    once ``seconds`` pass without it ending (the child and its group killed)."""
    command = [sys.executable, "-c", CHILD, *without_deadline(args)]
    child = start_owned(command, stdin=None, stdout=None, stderr=None)
    try:
        code = child.wait(timeout=seconds)
    except subprocess.TimeoutExpired:
        kill_tree(child)
        raise SimulationError(
            f"no answer within {seconds:g} s (--timeout {seconds:g}): expected the flight "
            "to end sooner; it was stopped, with everything it started"
        ) from None
    except BaseException:  # Ctrl-C: no flight left behind
        kill_tree(child)
        raise
    return code if code >= 0 else 128 - code  # killed by signal -code, as a shell says


def without_deadline(args: list[str]) -> list[str]:
    """``args`` with ``--timeout 0`` last among the options (before a ``--``).

    >>> without_deadline(["handcoded", "--timeout", "5"])
    ['handcoded', '--timeout', '5', '--timeout', '0']
    >>> without_deadline(["--timeout=5", "--", "-odd-name.py"])
    ['--timeout=5', '--timeout', '0', '--', '-odd-name.py']
    """
    end = args.index("--") if "--" in args else len(args)
    return [*args[:end], "--timeout", f"{OFF:g}", *args[end:]]
