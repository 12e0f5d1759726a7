"""Configuration files: TOML errors name the file, unknown keys and bad fields are named."""

import pytest

from primitives.config_files import field_error, load_toml, reject_unknown


class ProgramError(Exception):
    """Stands for a program's own exception base (GPError, SimulationError)."""


@pytest.mark.parametrize(
    ("content", "expected"),
    [
        (b"a = 1\nb = 'x'\n", {"a": 1, "b": "x"}),
        (b"", {}),
        (b"[[configuration]]\nmap = 'baseline'\n", {"configuration": [{"map": "baseline"}]}),
    ],
)
def test_a_toml_file_loads(tmp_path, content, expected):
    path = tmp_path / "p.toml"
    path.write_bytes(content)
    assert load_toml(path, "parameter file") == expected


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda p: None, r"cannot read parameter file .*p.toml: No such file or directory$"),
        (lambda p: p.mkdir(), r"cannot read parameter file .*p.toml: Is a directory$"),
        (lambda p: p.write_bytes(b"a = = 1"), r"^parameter file .*p.toml: not valid TOML: "),
        (lambda p: p.write_bytes(b"a = 'caf\xe9'"), r"^parameter file .*p.toml: expected UTF-8"),
    ],
)
def test_a_bad_toml_file_is_the_programs_error_naming_the_file(tmp_path, make, message):
    path = tmp_path / "p.toml"
    make(path)
    with pytest.raises(ProgramError, match=message):
        load_toml(path, "parameter file", ProgramError)


@pytest.mark.parametrize(
    ("keys", "known"),
    [({}, ("a",)), ({"a": 1}, ("a", "b")), (["b", "a"], ["a", "b"])],
)
def test_known_keys_pass(keys, known):
    reject_unknown(keys, known, "somewhere")


@pytest.mark.parametrize(
    ("keys", "noun", "message"),
    [
        ({"speed": 2}, "field", "t.toml: unknown field 'speed'; expected one of: trials, seed$"),
        ({"z": 1, "y": 2}, "field", "t.toml: unknown field 'y';"),  # the first, sorted
        (["populaton"], "parameter", "t.toml: unknown parameter 'populaton'; expected one of"),
    ],
)
def test_an_unknown_key_is_refused_with_the_known_ones(keys, noun, message):
    with pytest.raises(ProgramError, match=message):
        reject_unknown(keys, ("trials", "seed"), "t.toml", ProgramError, noun)


def test_a_field_error_names_the_field_and_what_came():
    error = field_error("map file m.toml", "start", "a list of 3 numbers", [0, 0], ProgramError)
    assert isinstance(error, ProgramError)
    assert str(error) == "map file m.toml: field 'start': expected a list of 3 numbers, got [0, 0]"
