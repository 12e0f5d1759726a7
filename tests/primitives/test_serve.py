"""The serve line protocol answers exactly what the command line would."""

import io
import json

import click
import pytest

from primitives.serve import answer_line, parse_answer, parse_request, request_line, serve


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


@pytest.mark.parametrize(
    "args",
    [[], ["ind.sexpr", "-o", "ind.py"], ["--set", "a=b c"], ["line\nbreak", "é ✓", '"quoted"']],
)
def test_a_request_line_reads_back_as_its_command_line(args):
    line = request_line(args)
    assert line.endswith("\n") and line.count("\n") == 1  # one line, whatever the args hold
    assert parse_request(line) == args


@pytest.mark.parametrize(
    ("line", "message"),
    [
        ("not json", "expected a JSON object with 'args'"),
        ('{"argv": []}', "expected a JSON object with 'args'"),
        ("[1, 2]", "expected a JSON object with 'args'"),
        ('{"args": "hello"}', "'args' must be a list of strings, got 'hello'"),
        ('{"args": ["a", 1]}', "'args' must be a list of strings"),
    ],
)
def test_a_bad_request_line_says_what_is_wrong(line, message):
    with pytest.raises(ValueError, match=message):
        parse_request(line)


@pytest.mark.parametrize(
    "answer", [(0, "", ""), (1, "out\n", "Error: no\n"), (-1, "a\nb", "é\n" * 3)]
)
def test_an_answer_line_reads_back(answer):
    line = answer_line(*answer)
    assert line.count("\n") == 1
    assert parse_answer(line) == answer
    assert parse_answer("no newline here" + line) == answer  # a C library's printf first


@pytest.mark.parametrize(
    "line", ["pybullet build time: today\n", "{}", '{"exit": "x", "stdout": "", "stderr": ""}', ""]
)
def test_anything_else_on_the_servers_stdout_is_no_answer(line):
    assert parse_answer(line) is None
