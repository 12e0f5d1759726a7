"""Claiming an output directory (``gp multirun``'s, ``gp compare``'s): one writer at a
time (:mod:`gp.lock`), an existing non-empty directory kept unless ``--force`` (which
replaces only a directory of the same kind, and only when nothing in it is being
written), reopened as it is with ``--resume``."""

from __future__ import annotations

import shutil
from collections.abc import Callable
from pathlib import Path

from gp.errors import GPError
from gp.lock import LOCK_NAME, DirectoryLock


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
            _clear(directory)
        except BaseException:
            lock.release()
            raise
    return lock


def occupied(path: Path) -> bool:
    """Whether ``path`` holds anything but a lock file (or is not a directory)."""
    if not path.is_dir():
        return path.exists() or path.is_symlink()
    return any(entry.name != LOCK_NAME for entry in path.iterdir())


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


def _clear(directory: Path) -> None:
    for entry in directory.iterdir():
        if entry.name == LOCK_NAME:
            continue
        if entry.is_dir() and not entry.is_symlink():
            shutil.rmtree(entry)
        else:
            entry.unlink()
