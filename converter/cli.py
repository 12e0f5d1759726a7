"""The `convert` command: s-expression file (or standard input) to controller module."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from converter.errors import ConvertError
from converter.module import convert_text
from primitives.atomic_write import write_atomically
from primitives.serve import serve as serve_lines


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
def main(input_path: str | None, output: Path | None, serve: bool) -> None:
    """Convert the s-expression in INPUT (a path, or - for standard input) into a Python
    controller module defining control(s).

    INPUT is a plain s-expression, possibly over several lines, or the printed form of an
    ECJ individual (a line `Tree 0:` followed by the expression).
    """
    if serve:
        serve_lines(main, sys.stdin, sys.stdout)
        return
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
        return sys.stdin.read(), "<stdin>"
    try:
        return Path(input_path).read_text(encoding="utf-8-sig"), input_path
    except OSError as exc:
        raise click.ClickException(f"cannot read {input_path}: {exc.strerror}") from None
    except UnicodeDecodeError as exc:
        what = f"expected UTF-8 text, got byte {exc.object[exc.start]:#04x} at offset {exc.start}"
        raise click.ClickException(f"cannot read {input_path}: {what}") from None


def _write(module: str, output: Path | None) -> None:
    if output is None:
        click.echo(module, nl=False)
        return
    try:
        write_atomically(output, module)  # simulate never flies half a module
    except OSError as exc:
        raise click.ClickException(f"cannot write {output}: {exc.strerror}") from None
