"""Claiming an output directory (``gp multirun``'s, ``gp compare``'s): one writer at a
time (:mod:`gp.lock`), an existing non-empty directory kept unless ``--force`` (which
replaces only a directory of the same kind, and only when nothing in it is being
written), reopened as it is with ``--resume``."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from gp.errors import GPError
from gp.lock import DirectoryLock, clear_but_lock, occupied


def claim(
    directory: Path,
    what: str,
    ours: Callable[[Path], bool],
    force: bool = False,
    resume: bool = False,
) -> DirectoryLock:
    """The held lock of ``directory`` (``what``: "multirun directory"), made ready for new
    output: cleared with ``force`` when ``ours(directory)`` says it is of its kind."""
    if not resume:
        _refuse_to_replace(directory, what, ours, force)
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise GPError(f"cannot make {directory}: {exc.strerror}") from None
    lock = DirectoryLock(directory, what)
    lock.acquire()
    if not resume and occupied(directory):
        try:
            _refuse_to_replace(directory, what, ours, force)
            _refuse_held(directory)
            clear_but_lock(directory)
        except BaseException:
            lock.release()
            raise
    return lock


def _refuse_to_replace(
    directory: Path, what: str, ours: Callable[[Path], bool], force: bool
) -> None:
    if not occupied(directory):
        return
    if not directory.is_dir():
        raise GPError(f"{directory} is not a directory: choose another --out")
    if not force:
        resume = f", --resume {directory} to go on with it," if "multirun" in what else ""
        raise GPError(
            f"{directory} already exists: choose another --out{resume} or --force to replace it"
        )
    if directory.is_symlink() or not ours(directory):
        raise GPError(f"--force will not remove {directory}: it is not a {what}")


def _refuse_held(directory: Path) -> None:
    """Refuse to clear a directory with a run (``run-*``) another process is writing."""
    for run in sorted(directory.glob("run-*")):
        holder = DirectoryLock(run, "run").holder() if run.is_dir() else None
        if holder is not None:
            raise GPError(f"--force will not remove {run}: process {holder} is writing it")
