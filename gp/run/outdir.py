"""Claiming an output directory (``gp multirun``'s, ``gp compare``'s): one writer at a
time (:mod:`gp.run.lock`), an existing non-empty directory kept unless ``--force`` (which
replaces only a directory of the same kind, and only when nothing in it is being
written), reopened as it is with ``--resume``.

A claimed directory gets its kind's marker file at once (``.comparison``, ``.multirun``),
before any other output: a directory that a failed or interrupted command left half-made
is still recognised as its own kind, so ``--force`` replaces it.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from gp.errors import GPError, naming_the_file
from gp.run.lock import LOCK_NAME, DirectoryLock, clear_but_lock
from primitives.atomic_write import write_atomically


def claim(
    directory: Path,
    what: str,
    marker: str | None,
    ours: Callable[[Path], bool] = lambda _: False,
    force: bool = False,
    resume: bool = False,
    resumable: bool = False,
) -> DirectoryLock:
    """The held lock of ``directory`` (``what``: "multirun directory"), made ready for new
    output and marked with the file ``marker`` (None: no marker): cleared with ``force``
    when it has that marker or ``ours(directory)`` says it is of its kind (made before
    markers were). ``resumable``: the refusal offers ``--resume``."""
    kind = _Kind(what, marker, ours, resumable)
    if not resume:
        kind.refuse_to_replace(directory, force)
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise GPError(f"cannot make {directory}: {exc.strerror}") from None
    lock = DirectoryLock(directory, what)
    lock.acquire()
    try:
        if not resume and kind.occupied(directory):
            kind.refuse_to_replace(directory, force)
            _refuse_held(directory)
            with naming_the_file():
                clear_but_lock(directory)
        if marker is not None:
            write_atomically(directory / marker, f"{what}\n")
    except BaseException:
        lock.release()
        raise
    return lock


class _Kind:
    """What claim knows of the directories of one kind."""

    def __init__(
        self, what: str, marker: str | None, ours: Callable[[Path], bool], resumable: bool
    ) -> None:
        self.what, self.marker, self._ours, self.resumable = what, marker, ours, resumable

    def occupied(self, directory: Path) -> bool:
        """Whether ``directory`` holds anything but its lock and marker (or is no directory):
        a claim that stopped before any output blocks nothing."""
        if not directory.is_dir():
            return directory.exists() or directory.is_symlink()
        return any(e.name not in (LOCK_NAME, self.marker) for e in directory.iterdir())

    def ours(self, directory: Path) -> bool:
        marked = self.marker is not None and (directory / self.marker).is_file()
        return marked or self._ours(directory)

    def refuse_to_replace(self, directory: Path, force: bool) -> None:
        if not self.occupied(directory):
            return
        if not directory.is_dir():
            raise GPError(f"--out {directory} is not a directory: choose another --out")
        if not force:
            resume = f", --resume {directory} to go on with it," if self.resumable else ""
            raise GPError(
                f"{self.what} {directory} already exists: "
                f"choose another --out{resume} or --force to replace it"
            )
        if directory.is_symlink() or not self.ours(directory):
            raise GPError(f"--force will not remove {directory}: it is not a {self.what}")


def _refuse_held(directory: Path) -> None:
    """Refuse to clear a directory with a run (``run-*``) another process is writing."""
    for run in sorted(directory.glob("run-*")):
        holder = DirectoryLock(run, "run").holder() if run.is_dir() else None
        if holder is not None:
            raise GPError(f"--force will not remove {run}: process {holder} is writing it")
