"""One writer per directory: an exclusive ``fcntl.flock`` on the directory's ``.lock`` file.

The kernel releases the lock when its holder exits, however it exits (``kill -9``
included), so a stale lock never blocks a resume. The holder writes its pid into the file,
so a second writer is refused with a message naming the process that holds it:

>>> import tempfile, pathlib
>>> folder = pathlib.Path(tempfile.mkdtemp())
>>> first = DirectoryLock(folder, "run directory")
>>> first.acquire()
>>> DirectoryLock(folder, "run directory").acquire()  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
gp.errors.GPError: run directory ... is in use by process ...: wait for it to end, or stop it
>>> first.release()
"""

from __future__ import annotations

import contextlib
import fcntl
import os
import shutil
from pathlib import Path

from gp.errors import GPError

LOCK_NAME = ".lock"


class DirectoryLock:
    """The lock of ``directory`` (which must exist); ``what`` names it in messages."""

    def __init__(self, directory: Path, what: str) -> None:
        self.path = directory / LOCK_NAME
        self.directory, self.what = directory, what
        self._fd: int | None = None

    def acquire(self) -> None:
        """Hold the lock, or raise a GPError naming the pid of the process that holds it."""
        if self._fd is not None:
            return
        fd = self._open()
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = _holder(fd)
            os.close(fd)
            who = f"process {holder}" if holder else "another process"
            raise GPError(
                f"{self.what} {self.directory} is in use by {who}: wait for it to end, or stop it"
            ) from None
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode())
        self._fd = fd

    def release(self) -> None:
        """Release the lock; the file stays (removing it would race with a new holder),
        emptied of the pid."""
        if self._fd is not None:
            with contextlib.suppress(OSError):
                os.ftruncate(self._fd, 0)
            with contextlib.suppress(OSError):
                os.close(self._fd)  # closing the descriptor releases the flock
            self._fd = None

    def holder(self) -> int | None:
        """The pid of the process holding the lock; None when no process does."""
        if self._fd is not None:
            return os.getpid()
        if not self.path.is_file():
            return None
        fd = self._open()
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            return _holder(fd) or -1
        finally:
            os.close(fd)  # also releases the lock just taken
        return None

    def _open(self) -> int:
        try:
            return os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o666)
        except OSError as exc:
            raise GPError(f"cannot lock {self.what} {self.directory}: {exc.strerror}") from None

    def __del__(self) -> None:  # a lock object dropped unreleased releases its lock
        with contextlib.suppress(Exception):  # even while the interpreter shuts down
            self.release()

    def __enter__(self) -> DirectoryLock:
        self.acquire()
        return self

    def __exit__(self, *exc: object) -> None:
        self.release()


def _holder(fd: int) -> int | None:
    """The pid the holder wrote (None if it has not written it yet)."""
    with contextlib.suppress(OSError, ValueError):
        return int(os.pread(fd, 32, 0).decode().strip() or "x")
    return None


def occupied(path: Path) -> bool:
    """Whether ``path`` holds anything but a lock file (or is not a directory)."""
    if not path.is_dir():
        return path.exists() or path.is_symlink()
    return any(entry.name != LOCK_NAME for entry in path.iterdir())


def clear_but_lock(path: Path) -> None:
    """Remove everything in ``path`` but its lock file (which the caller holds)."""
    for entry in path.iterdir():
        if entry.name == LOCK_NAME:
            continue
        if entry.is_dir() and not entry.is_symlink():
            shutil.rmtree(entry)
        else:
            entry.unlink()
