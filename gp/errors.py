"""The one exception base of the GP engine, and how the ``gp`` commands report errors."""

from __future__ import annotations

import contextlib
import signal
from collections.abc import Iterator

import click

from primitives.streams import reader_gone


class GPError(Exception):
    """A GP run cannot go on: bad parameters, a bad run directory, an unreadable checkpoint.

    The message says what was expected and what came. The CLI prints it as ``Error: ...``.
    A failed evaluation is not a GPError: it gets the worst fitness and the run goes on.
    """


@contextlib.contextmanager
def reported_on_the_command_line() -> Iterator[None]:
    """A GPError, or a file the user named that cannot be written or read, ends the command
    with ``Error: ...`` and exit 1, never a traceback; standard output closed by its reader
    ends it quietly."""
    try:
        yield
    except GPError as exc:
        raise click.ClickException(str(exc)) from None
    except OSError as exc:
        if reader_gone(exc):
            raise  # `gp report DIR | head`: click ends the command quietly, as Unix tools do
        where = f"{exc.filename}: " if exc.filename else ""
        raise click.ClickException(f"{where}{exc.strerror or exc}") from None


@contextlib.contextmanager
def terminate_as_interrupt() -> Iterator[None]:
    """Within: SIGTERM (a kill, or gp multirun stopping its runs) raises KeyboardInterrupt,
    so a command ends as after Ctrl-C, saying how to go on."""

    def interrupt(signum: int, frame: object) -> None:
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGTERM, interrupt)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


@contextlib.contextmanager
def naming_the_file() -> Iterator[None]:
    """An OSError becomes a GPError that names the file (never 'cannot write None')."""
    try:
        yield
    except OSError as exc:
        raise GPError(f"cannot write {exc.filename}: {exc.strerror or exc}") from None
