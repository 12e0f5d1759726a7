"""The line protocol by which one long-lived program answers many command lines.

``convert --serve`` and ``simulate --serve`` read one JSON object per line on standard
input, ``{"args": ["ind.sexpr", "-o", "ind.py"]}``, run exactly the command line ``args``
would run, and answer with one JSON line ``{"exit": 0, "stdout": "...", "stderr": "..."}``.
Files stay the contract; the server only saves the cost of starting Python per request.
A request that is not valid JSON gets exit 2 and the reason. End of input ends the server.

Both ends are here: :func:`serve` (with :func:`parse_request` and :func:`answer_line`) for
the programs, :func:`request_line` and :func:`parse_answer` for the client
(:mod:`gp.evaluation.pool`).

>>> parse_request(request_line(["ind.sexpr", "-o", "ind.py"]))
['ind.sexpr', '-o', 'ind.py']
>>> parse_answer(answer_line(0, "done\\n", ""))
(0, 'done\\n', '')
"""

from __future__ import annotations

import json
import sys
import traceback
from collections.abc import Sequence
from typing import TextIO

import click
from click.testing import CliRunner

from primitives.lifeline import watch_parent
from primitives.streams import private_stdout


def request_line(args: Sequence[str]) -> str:
    """One request: the command line ``args``, as one line of JSON."""
    return json.dumps({"args": list(args)}) + "\n"


def parse_request(line: str) -> list[str]:
    """The command line of a request line; ValueError saying what is wrong with it."""
    try:
        args = json.loads(line)["args"]
    except (ValueError, KeyError, TypeError) as exc:
        raise ValueError(f"expected a JSON object with 'args': {exc}") from None
    if not (isinstance(args, list) and all(isinstance(a, str) for a in args)):
        raise ValueError(f"'args' must be a list of strings, got {args!r}")
    return args


def answer_line(exit_code: int, stdout: str, stderr: str) -> str:
    """One answer: the exit status and the output, as one line of JSON."""
    return json.dumps({"exit": exit_code, "stdout": stdout, "stderr": stderr}) + "\n"


ANSWER_START = '{"exit": '  # how answer_line begins every answer


def parse_answer(line: str) -> tuple[int, str, str] | None:
    """``(exit, stdout, stderr)`` of an answer line, also one that follows noise without a
    newline (a C library's printf on the server's stdout); None for any other line."""
    parsed = _parsed(line)
    if parsed is None and ANSWER_START in line:
        parsed = _parsed(line[line.rindex(ANSWER_START) :])
    return parsed


def _parsed(line: str) -> tuple[int, str, str] | None:
    try:
        data = json.loads(line)
        return int(data["exit"]), str(data["stdout"]), str(data["stderr"])
    except (ValueError, KeyError, TypeError):
        return None


def run_args(command: click.Command, args: list[str]) -> tuple[int, str, str]:
    """Run ``command`` on ``args`` in this process, as its console script would."""
    result = CliRunner().invoke(command, args, catch_exceptions=True)
    stderr = result.stderr
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        exc = result.exception
        stderr += "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))
    return result.exit_code, result.stdout, stderr


def _answer(command: click.Command, line: str) -> str:
    try:
        args = parse_request(line)
    except ValueError as exc:
        return answer_line(2, "", f"bad request {line.strip()!r}: {exc}\n")
    return answer_line(*run_args(command, args))


def serve(command: click.Command, stdin: TextIO, stdout: TextIO) -> None:
    """Answer each request line of ``stdin`` on ``stdout`` until end of input."""
    for line in stdin:
        if line.strip():
            stdout.write(_answer(command, line))
            stdout.flush()


def serve_forever(command: click.Command) -> None:
    """The ``--serve`` mode of a program: answers on a private copy of standard output
    (fd 1 then points at stderr, so nothing else can break the answer lines), and the
    server dies with the process that started it (:mod:`primitives.lifeline`)."""
    answers = private_stdout()
    watch_parent()
    with answers:
        serve(command, sys.stdin, answers)
