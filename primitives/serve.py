"""The line protocol by which one long-lived program answers many command lines.

``convert --serve`` and ``simulate --serve`` read one JSON object per line on standard
input, ``{"args": ["ind.sexpr", "-o", "ind.py"]}``, run exactly the command line ``args``
would run, and answer with one JSON line ``{"exit": 0, "stdout": "...", "stderr": "..."}``.
Files stay the contract; the server only saves the cost of starting Python per request.
A request that is not valid JSON gets exit 2 and the reason. End of input ends the server.
"""

from __future__ import annotations

import json
import traceback
from typing import TextIO

import click
from click.testing import CliRunner


def run_args(command: click.Command, args: list[str]) -> dict[str, object]:
    """Run ``command`` on ``args`` in this process, as its console script would."""
    result = CliRunner().invoke(command, args, catch_exceptions=True)
    stderr = result.stderr
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        exc = result.exception
        stderr += "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))
    return {"exit": result.exit_code, "stdout": result.stdout, "stderr": stderr}


def _answer(command: click.Command, line: str) -> dict[str, object]:
    try:
        request = json.loads(line)
        args = request["args"]
        if not (isinstance(args, list) and all(isinstance(a, str) for a in args)):
            raise ValueError("'args' must be a list of strings")
    except (ValueError, KeyError, TypeError) as exc:
        return {"exit": 2, "stdout": "", "stderr": f"bad request {line.strip()!r}: {exc}\n"}
    return run_args(command, args)


def serve(command: click.Command, stdin: TextIO, stdout: TextIO) -> None:
    """Answer each request line of ``stdin`` on ``stdout`` until end of input."""
    for line in stdin:
        if line.strip():
            stdout.write(json.dumps(_answer(command, line)) + "\n")
            stdout.flush()
