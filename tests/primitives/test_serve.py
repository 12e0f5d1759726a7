"""The serve line protocol answers exactly what the command line would."""

import io
import json

import click
import pytest

from primitives.serve import serve


@click.command()
@click.argument("word")
@click.option("--fail", is_flag=True)
@click.option("--crash", is_flag=True)
def echo(word: str, fail: bool, crash: bool) -> None:
    if crash:
        raise RuntimeError("boom")
    if fail:
        raise click.ClickException(f"cannot {word}")
    click.echo(word)


def answers(*lines: str) -> list[dict]:
    out = io.StringIO()
    serve(echo, io.StringIO("".join(line + "\n" for line in lines)), out)
    return [json.loads(x) for x in out.getvalue().splitlines()]


@pytest.mark.parametrize(
    ("request_line", "exit_code", "text"),
    [
        ('{"args": ["hello"]}', 0, "hello"),
        ('{"args": ["x", "--fail"]}', 1, "cannot x"),
        ('{"args": ["x", "--crash"]}', 1, "RuntimeError: boom"),
        ('{"args": []}', 2, "Missing argument"),
        ("not json", 2, "bad request"),
        ('{"args": "hello"}', 2, "list of strings"),
        ('{"argv": ["hello"]}', 2, "bad request"),
    ],
)
def test_each_request_gets_one_answer(request_line, exit_code, text):
    (answer,) = answers(request_line)
    assert answer["exit"] == exit_code
    assert text in answer["stdout"] + answer["stderr"]


def test_server_goes_on_after_a_failure_and_skips_blank_lines():
    got = answers('{"args": ["a", "--crash"]}', "", '{"args": ["b"]}')
    assert [a["exit"] for a in got] == [1, 0]
    assert got[1]["stdout"] == "b\n"
