"""The `convert` command: s-expression file (or standard input) to controller module."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from converter.errors import ConvertError
from converter.module import convert_text
from primitives.atomic_write import write_atomically
from primitives.lifeline import watch_parent
from primitives.serve import serve_forever
from primitives.streams import reader_gone, write_stdout


@click.command()
@click.argument("input_path", metavar="INPUT", required=False)
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    help="Write the module to this file instead of standard output.",
)
@click.option(
    "--serve",
    is_flag=True,
    help="Answer one JSON request {'args': [...]} per line of standard input (for gp).",
)
@click.version_option(package_name="swarm-gp")
def main(input_path: str | None, output: Path | None, serve: bool) -> None:
    """Convert the s-expression in INPUT (a path, or - for standard input) into a Python
    controller module defining control(s).

    INPUT is a plain s-expression, possibly over several lines, or the printed form of an
    ECJ individual (a line `Tree 0:` followed by the expression).
    """
    if serve:
        serve_forever(main)
        return
    watch_parent()  # started by gp: dies with it
    if input_path is None:
        raise click.UsageError("Missing argument 'INPUT' (a path, or - for standard input).")
    text, source = _read(input_path)
    try:
        module = convert_text(text, source)
    except ConvertError as exc:
        raise click.ClickException(str(exc)) from None
    _write(module, output)


def _read(input_path: str) -> tuple[str, str]:
    """The input's text and the name error messages give it."""
    if input_path == "-":
        if sys.stdin is None:
            raise click.ClickException("cannot read standard input: it is closed")
        return sys.stdin.read().removeprefix("\ufeff"), "<stdin>"  # a BOM, as in a file
    try:
        return Path(input_path).read_text(encoding="utf-8-sig"), input_path
    except OSError as exc:
        raise click.ClickException(f"cannot read {input_path}: {exc.strerror}") from None
    except UnicodeDecodeError as exc:
        what = f"expected UTF-8 text, got byte {exc.object[exc.start]:#04x} at offset {exc.start}"
        raise click.ClickException(f"cannot read {input_path}: {what}") from None


def _write(module: str, output: Path | None) -> None:
    """The module on standard output or, atomically, in ``output`` (simulate never flies
    half a module; a failed overwrite keeps the old one)."""
    try:
        if output is None:
            write_stdout(module)
        else:
            write_atomically(output, module)
    except OSError as exc:
        if output is None and reader_gone(exc):
            raise  # `convert ... | head`: click ends it quietly, as Unix tools do
        where = output if output is not None else exc.filename
        raise click.ClickException(f"cannot write {where}: {exc.strerror}") from None
