"""Standard output a program can trust: writes that fail loudly, and a private fd 1.

:func:`write_stdout` writes a program's result and flushes it at once, so a full disk or a
closed standard output is an :class:`OSError` naming ``standard output`` while the program
can still say so (exit 1), not an exit 0 having written nothing or a complaint at exit.

:func:`private_stdout` keeps the real standard output for the program's own lines and
points file descriptor 1 at standard error, so whatever else writes there (a controller's
``print``, a C library's ``printf``) cannot corrupt a JSON answer.

>>> import io, contextlib
>>> buffer = io.StringIO()
>>> with contextlib.redirect_stdout(buffer):
...     write_stdout("done\\n")
>>> buffer.getvalue()
'done\\n'
"""

from __future__ import annotations

import contextlib
import errno
import io
import os
import sys
from typing import BinaryIO, TextIO

STDOUT = "standard output"


def write_stdout(text: str, stream: TextIO | None = None) -> None:
    """Write ``text`` to ``stream`` (default ``sys.stdout``) and flush it; any failure is
    an OSError whose filename is ``standard output``."""
    stream = stream or sys.stdout
    if stream is None:
        raise OSError(errno.EBADF, "it is closed", STDOUT)
    try:
        binary = getattr(stream, "buffer", None)
        if binary is None:  # a text stream only (a StringIO)
            stream.write(text)
            stream.flush()
        else:
            stream.flush()
            _write_all(binary, text.encode(stream.encoding or "utf-8", stream.errors or "strict"))
    except OSError as exc:
        _discard_the_rest(stream)
        raise OSError(exc.errno, exc.strerror or str(exc), STDOUT) from None
    except ValueError:  # "I/O operation on closed file"
        raise OSError(errno.EBADF, "it is closed", STDOUT) from None


def _write_all(binary: BinaryIO, data: bytes) -> None:
    """Every byte of ``data``: a buffered write to a pipe whose reader goes away mid-write
    returns short and silently (the next write would fail), so it is written on until
    all is written or a write fails."""
    view = memoryview(data)
    while view:
        written = binary.write(view)
        if written is None:  # a non-blocking stream that could take nothing now
            raise OSError(errno.EAGAIN, "it would block", STDOUT)
        view = view[written:]
    binary.flush()


def reader_gone(exc: OSError) -> bool:
    """Whether ``exc`` (from :func:`write_stdout`) is standard output's reader having gone
    (``| head``): a Unix tool then stops quietly, so the program lets click end it (exit 1,
    no message) rather than report it as an error."""
    return exc.errno == errno.EPIPE and exc.filename == STDOUT


def _discard_the_rest(stream: TextIO) -> None:
    """Point the failed stream's descriptor at /dev/null, so that Python's own flush at
    exit does not fail a second time with a traceback-like complaint."""
    with contextlib.suppress(OSError, ValueError, io.UnsupportedOperation):
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, stream.fileno())
        os.close(devnull)


def private_stdout() -> TextIO:
    """A line-buffered text stream on a copy of the real fd 1, with fd 1 (and
    ``sys.stdout``) then pointed at standard error. Raises OSError when fd 1 is closed."""
    sys.stdout.flush()
    try:
        kept = os.dup(1)
    except OSError:
        raise OSError(errno.EBADF, "it is closed", STDOUT) from None
    os.dup2(2, 1)
    sys.stdout = sys.stderr
    return open(kept, "w", buffering=1, encoding="utf-8", closefd=True)  # noqa: SIM115


def stderr_is_a_terminal() -> bool:
    """Whether a person is likely watching stderr (notices for them, not for logs)."""
    return sys.stderr is not None and sys.stderr.isatty()
