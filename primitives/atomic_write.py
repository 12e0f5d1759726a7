"""Writing a file atomically: a reader sees the old file or the new one, never half of one.

The data goes to a temporary file in the target's own directory (a rename is atomic only
within one file system), is flushed to the disk (fsync), and the temporary file is then
renamed over the target. Like an ordinary ``open(path, "w")``:

- a new file gets the mode the umask gives an ordinary file (0o666 & ~umask), not the
  0o600 of :func:`tempfile.mkstemp`; a replaced file keeps its mode;
- a symbolic link is written through: its target is replaced, the link stays.

Unlike it, anything but a regular file (a directory, ``/dev/full``, a FIFO) is refused:
renaming over it would replace the device or fail half-way. Every error is an
:class:`OSError` whose ``filename`` is the path asked for, never the temporary file's, and
no temporary file is left behind, except by a writer killed between writing and renaming:
:func:`remove_stale_temporaries` removes those once their process is gone.

>>> import pathlib, tempfile
>>> folder = pathlib.Path(tempfile.mkdtemp())
>>> write_atomically(folder / "a.txt", "hello\\n")
>>> (folder / "a.txt").read_text()
'hello\\n'
>>> import shutil; shutil.rmtree(folder)
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
import stat
from pathlib import Path

from primitives.lifeline import process_alive

_TEMPORARY = re.compile(r"\.(?P<target>.+)\.(?P<pid>\d+)\.(?P<attempt>\d+)\.tmp")  # _temporary_name
_TEMPORARY_FLAGS = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0)


class NotARegularFileError(OSError):
    """The target exists and is not a regular file, so it is not replaced."""


def write_atomically(path: str | os.PathLike[str], data: str | bytes) -> None:
    """Replace (or create) the file ``path`` with ``data`` (text is written as UTF-8)."""
    asked = Path(path)
    target = Path(os.path.realpath(asked))  # through symbolic links, to what they name
    mode = _mode_to_keep(target, asked)
    payload = data.encode("utf-8") if isinstance(data, str) else data
    try:
        temporary = _write_temporary(target, payload, mode)
    except OSError as exc:
        raise _about(exc, asked) from None
    try:
        os.replace(temporary, target)
    except OSError as exc:
        _remove(temporary)
        raise _about(exc, asked) from None
    except BaseException:
        _remove(temporary)
        raise


def _mode_to_keep(target: Path, asked: Path) -> int | None:
    """The mode of the file being replaced; None for a new file (the umask decides)."""
    try:
        status = target.stat()
    except FileNotFoundError:
        return None
    except OSError as exc:
        raise _about(exc, asked) from None
    if not stat.S_ISREG(status.st_mode):
        kind = _kind(status.st_mode)
        raise NotARegularFileError(
            errno.EEXIST, f"expected a regular file or no file, found {kind}", str(asked)
        )
    return stat.S_IMODE(status.st_mode)


def _write_temporary(target: Path, payload: bytes, mode: int | None) -> Path:
    """The data in a new file beside ``target``, flushed to the disk."""
    for attempt in range(100):
        temporary = target.with_name(_temporary_name(target.name, os.getpid(), attempt))
        try:
            fd = os.open(temporary, _TEMPORARY_FLAGS, 0o666)  # the umask applies, as for open()
        except FileExistsError:
            continue
        try:
            with os.fdopen(fd, "wb") as out:
                if mode is not None:
                    os.fchmod(out.fileno(), mode)
                out.write(payload)
                out.flush()
                os.fsync(out.fileno())
        except BaseException:
            _remove(temporary)
            raise
        return temporary
    raise FileExistsError(errno.EEXIST, "no free temporary file name beside it", str(target))


def _temporary_name(name: str, pid: int, attempt: int) -> str:
    return f".{name}.{pid}.{attempt}.tmp"


def remove_stale_temporaries(folder: str | os.PathLike[str]) -> list[Path]:
    """Remove from ``folder`` the temporary files of writers that were killed between
    writing and renaming (their process is gone); the paths removed."""
    removed = []
    for path in Path(folder).glob(".*.tmp"):
        named = _TEMPORARY.fullmatch(path.name)
        if named and path.is_file() and not process_alive(int(named["pid"])):
            _remove(path)
            removed.append(path)
    return removed


def _about(exc: OSError, asked: Path) -> OSError:
    """The same error, naming the path the caller gave."""
    if isinstance(exc, NotARegularFileError):
        return exc
    return type(exc)(exc.errno, exc.strerror or str(exc), str(asked))


def _remove(temporary: Path) -> None:
    with contextlib.suppress(OSError):
        temporary.unlink()


def _kind(mode: int) -> str:
    kinds = [
        (stat.S_ISDIR, "a directory"),
        (stat.S_ISCHR, "a character device"),
        (stat.S_ISBLK, "a block device"),
        (stat.S_ISFIFO, "a FIFO"),
        (stat.S_ISSOCK, "a socket"),
    ]
    return next((name for test, name in kinds if test(mode)), "not a regular file")
