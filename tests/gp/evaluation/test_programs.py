"""Finding the programs: beside the running Python, on PATH, or a path as given."""

import sys
from pathlib import Path

import pytest

from gp.errors import GPError
from gp.evaluation.programs import Answer, command_name, program_path


@pytest.mark.parametrize("program", ["convert", "simulate", "gp"])
def test_the_programs_of_this_environment_are_beside_its_python(program):
    assert program_path(program) == str(Path(sys.executable).parent / program)


@pytest.mark.parametrize("path", ["./bin/fake", "/opt/tools/simulate", "relative/convert"])
def test_a_name_with_a_slash_is_a_path_taken_as_it_is(path):
    assert program_path(path) == path


def test_a_program_found_nowhere_is_a_gp_error(monkeypatch, tmp_path):
    monkeypatch.setenv("PATH", str(tmp_path))
    with pytest.raises(GPError, match="cannot find the program 'no-such-program' beside"):
        program_path("no-such-program")


BIN = Path(sys.executable).parent


@pytest.mark.parametrize(
    ("path", "cwd", "typed"),
    [
        (str(BIN), "/", "gp"),  # the environment activated: its gp is the one found
        ("/nowhere", str(BIN.parent.parent), str(Path(BIN.parent.name, BIN.name, "gp"))),
        ("/nowhere", "/", str(BIN / "gp")),  # from elsewhere: the whole path
    ],
)
def test_a_printed_command_names_the_program_as_it_can_be_typed(monkeypatch, path, cwd, typed):
    monkeypatch.setenv("PATH", path)
    monkeypatch.chdir(cwd)
    assert command_name("gp") == typed


@pytest.mark.parametrize(
    ("answer", "ok"),
    [(Answer(0, "", ""), True), (Answer(1, "", "e"), False), (Answer(0, "", "", True), False)],
)
def test_an_answer_is_ok_only_when_it_exited_0_in_time(answer, ok):
    assert answer.ok is ok
