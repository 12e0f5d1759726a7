"""``--resume`` given another command's directory: gp evolve's, gp coevolve's and gp
multirun's each say which command goes on with it, before reading it as their own."""

import json

import pytest
from click.testing import CliRunner

from gp.cli import main
from gp.evaluation.programs import command_name
from gp.params import Params, to_toml

GP = "GP"  # the command as the messages print it, from where the test runs


def made(kind, path):
    """A directory as each command leaves it, as far as telling them apart goes."""
    path.mkdir()
    (path / "params.toml").write_text(to_toml(Params(population=4, evaluations=8)))
    if kind == "evolve":
        (path / "checkpoint.json").write_text('{"version": 4}')
    elif kind == "coevolve":
        (path / "raiders").mkdir()
        (path / "guards").mkdir()
        (path / "checkpoint.json").write_text('{"kind": "coevolution", "version": 2}')
    elif kind == "multirun":
        (path / "multirun.json").write_text(json.dumps({"runs": 2, "base_seed": 1}))
    else:
        (path / "params.toml").unlink()
        (path / "notes.txt").write_text("not a run\n")
    return path


@pytest.mark.parametrize(
    ("command", "kind", "message"),
    [
        ("evolve", "coevolve", "D is a coevolution run (gp coevolve's), not a gp evolve run: go "
                               f"on with it with {GP} coevolve --resume D"),
        ("evolve", "multirun", "D is a gp multirun directory, not a gp evolve run: go on with "
                               f"it with {GP} multirun --resume D"),
        ("multirun", "evolve", "D is a gp evolve run, not a gp multirun directory: go on with "
                               f"it with {GP} evolve --resume D"),
        ("multirun", "coevolve", f"D is a coevolution run (gp coevolve's), not a gp multirun "
                                 f"directory: go on with it with {GP} coevolve --resume D"),
        ("multirun", "other", "D is not a multirun directory: expected its plan multirun.json "
                              "in it (gp multirun writes it when it starts), got none"),
        ("coevolve", "evolve", "D is a gp evolve run, not a coevolution run (gp coevolve's): go "
                               f"on with it with {GP} evolve --resume D"),
        ("coevolve", "multirun", "D is a gp multirun directory, not a coevolution run (gp "
                                 f"coevolve's): go on with it with {GP} multirun --resume D"),
    ],
)  # fmt: skip
def test_resume_of_another_commands_directory_names_that_command(
    tmp_path, monkeypatch, command, kind, message
):
    made(kind, tmp_path / "D")
    monkeypatch.chdir(tmp_path)
    result = CliRunner().invoke(main, [command, "--resume", "D"])
    assert result.exit_code == 1, result.output
    assert result.stderr == f"Error: {message.replace(GP, command_name('gp'))}\n"
    assert sorted(p.name for p in (tmp_path / "D").iterdir()) == sorted(
        p.name for p in made(kind, tmp_path / "again").iterdir()
    )  # nothing written (no lock left, no temporaries removed)


def test_a_dry_run_of_a_resume_tells_the_kind_too(tmp_path):
    made("coevolve", tmp_path / "D")
    result = CliRunner().invoke(main, ["evolve", "--resume", str(tmp_path / "D"), "--dry-run"])
    assert result.exit_code == 1 and "is a coevolution run (gp coevolve's)" in result.stderr
