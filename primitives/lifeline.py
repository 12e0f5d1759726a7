"""A child that dies with its parent, even one killed with ``kill -9``.

A parent that must not leave orphans (``gp multirun`` and its ``gp evolve`` runs, a GP
run and its ``convert`` and ``simulate`` servers) starts its children with
:func:`child_environment`, which names the parent's pid in ``SWARM_GP_PARENT``. A child
calls :func:`watch_parent` once: a daemon thread then checks every quarter second that its
parent is still the process that started it; once it is not (the parent died and the child
was re-parented), the child sends SIGTERM to its own process group when it leads one (so
whatever it started dies too), else to itself. A program that handles SIGTERM (``gp
evolve`` does: it stops as after Ctrl-C) ends cleanly; the others end at once.

Without the variable (a program started by hand) nothing is watched.

:func:`start_owned` starts such a child as the leader of its own process group, and
:func:`kill_tree` kills that group: the child and whatever it started.

>>> env = child_environment()
>>> int(env[PARENT_VARIABLE]) == os.getpid()
True
"""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import threading
import time
from typing import Any

PARENT_VARIABLE = "SWARM_GP_PARENT"
POLL_SECONDS = 0.25


def process_alive(pid: int) -> bool:
    """Whether process ``pid`` exists (another user's counts)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process
        return True
    return True


def child_environment() -> dict[str, str]:
    """This process's environment, naming it as the parent to watch."""
    return {**os.environ, PARENT_VARIABLE: str(os.getpid())}


def watch_parent() -> bool:
    """Start watching the parent named in the environment (the variable is removed, so
    that what this process starts does not inherit it); False when none is named."""
    named = os.environ.pop(PARENT_VARIABLE, "")
    if not named.isdigit():
        return False
    parent = int(named)
    threading.Thread(target=_watch, args=(parent,), daemon=True, name="lifeline").start()
    return True


def _watch(parent: int) -> None:
    while os.getppid() == parent:
        time.sleep(POLL_SECONDS)
    end_this_process_group()


def end_this_process_group() -> None:
    """SIGTERM to this process's group if it leads one, else to this process alone."""
    if os.getpgrp() == os.getpid():
        os.killpg(os.getpgrp(), signal.SIGTERM)
    else:
        os.kill(os.getpid(), signal.SIGTERM)


def start_owned(command: list[str], **options: Any) -> subprocess.Popen[str]:
    """Start ``command`` as the leader of its own process group, told to die with this
    process (:mod:`primitives.lifeline`); text pipes for stdout and stderr unless given."""
    options.setdefault("stdout", subprocess.PIPE)
    options.setdefault("stderr", subprocess.PIPE)
    return subprocess.Popen(command, text=True, process_group=0, env=child_environment(), **options)


def kill_tree(process: subprocess.Popen[str], sig: int = signal.SIGKILL) -> None:
    """Send ``sig`` to the whole process group that ``process`` leads (whatever it started
    too), then reap it if it was a kill."""
    with contextlib.suppress(ProcessLookupError, PermissionError):
        os.killpg(process.pid, sig)
    if sig == signal.SIGKILL:
        process.wait()
