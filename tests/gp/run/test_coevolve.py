"""A coevolution run's directory: its files, the same from the same seed, and a run killed
at any point and resumed ends exactly as one never interrupted."""

import csv
import json

import pytest

from gp.errors import GPError
from gp.run import coevolve as coevolve_module
from gp.run.coevolve import execute, new_run, reopen_run
from gp.run.rundir import TIMING_COLUMNS
from tests.gp.engine.test_coevolution import ToyEncounters, coevo_params

FILES = ("champion.sexpr", "master.csv", "ciao.csv", "raiders/champion.sexpr",
         "guards/champion.sexpr", "params.toml")  # fmt: skip


class KilledError(Exception):
    pass


def rows_without_timing(path):
    with open(path, newline="") as handle:
        return [{k: v for k, v in row.items() if k not in TIMING_COLUMNS}
                for row in csv.DictReader(handle)]  # fmt: skip


def contents(path):
    """Everything a rerun must give again: every file but the wall-clock figures."""
    seen = {name: (path / name).read_text() for name in FILES}
    for side in ("raiders", "guards"):
        seen[side] = rows_without_timing(path / side / "evolution.csv")
    summary = json.loads((path / "summary.json").read_text())
    summary.pop("seconds")
    seen["summary"] = summary
    return seen


def whole_run(path, params):
    run_dir, state = new_run(path, params)
    execute(run_dir, params, state, ToyEncounters(), show_progress=False)
    return path


def test_a_run_writes_both_populations_champions_and_the_master_tournament(tmp_path):
    params = coevo_params()
    path = whole_run(tmp_path / "run", params)
    written = ("summary.json", "checkpoint.json", "master.png", "ciao.png", "raiders/evolution.csv",
               "guards/evolution.csv", "raiders/fitness.png")  # fmt: skip
    for name in (*FILES, *written):
        assert (path / name).is_file(), name
    for side in ("raiders", "guards"):
        assert len(rows_without_timing(path / side / "evolution.csv")) == 15
    with open(path / "master.csv", newline="") as handle:
        pairs = list(csv.DictReader(handle))
    assert len(pairs) == 3 * 3  # every champion of one side against every one of the other
    summary = json.loads((path / "summary.json").read_text())
    assert summary["sides"]["raiders"]["generations"] == 3
    assert (path / "champion.sexpr").read_text().startswith("Tree 0:\n")


@pytest.mark.slow  # the resume test above runs the same run twice too
def test_the_same_seed_gives_the_same_files(tmp_path):
    params = coevo_params()
    first = contents(whole_run(tmp_path / "a", params))
    assert contents(whole_run(tmp_path / "b", params)) == first


SLOW = pytest.mark.slow  # each a whole run twice, about 5 s: one in the default suite


@pytest.mark.parametrize(  # initial, founded, bred, last; checkpoints at every row or none
    ("kill_at", "checkpoint_seconds"),
    [
        pytest.param(1, 0.0, marks=SLOW),
        pytest.param(7, 1e9, marks=SLOW),
        (13, 0.0),
        pytest.param(22, 1e9, marks=SLOW),
        pytest.param(29, 0.0, marks=SLOW),
    ],
)
def test_a_killed_run_resumes_to_the_same_end(tmp_path, monkeypatch, kill_at, checkpoint_seconds):
    params = coevo_params()
    whole = contents(whole_run(tmp_path / "whole", params))
    monkeypatch.setattr(coevolve_module, "CHECKPOINT_SECONDS", checkpoint_seconds)
    run_dir, state = new_run(tmp_path / "killed", params)
    written = []
    for side in run_dir.sides:
        append = side.append

        def append_then_die(row, append=append):
            append(row)
            written.append(row)
            if len(written) == kill_at:
                raise KilledError

        side.append = append_then_die
    with pytest.raises(KilledError):
        execute(run_dir, params, state, ToyEncounters(), show_progress=False)
    run_dir, again, state = reopen_run(tmp_path / "killed", {"workers": 1})
    assert again == params.replace(workers=1)
    execute(run_dir, again, state, ToyEncounters(), show_progress=False)
    assert contents(tmp_path / "killed") == whole


def test_a_resume_refuses_other_parameters_and_an_edited_params_toml(tmp_path):
    params = coevo_params()
    path = whole_run(tmp_path / "run", params)
    with pytest.raises(GPError, match="cannot change population"):
        reopen_run(path, {"population": 8})
    toml = path / "params.toml"
    toml.write_text(toml.read_text().replace("opponent_k = 2", "opponent_k = 1"))
    with pytest.raises(GPError, match="params.toml differs from the checkpoint"):
        reopen_run(path, {})


def test_a_failed_side_logs_its_own_failures_only(tmp_path):
    params = coevo_params()
    run_dir, state = new_run(tmp_path / "run", params)
    broken = ToyEncounters(fail=lambda e: e.folder.startswith("raiders/") and e.number == 0
                           and e.folder.endswith("3"))  # fmt: skip
    execute(run_dir, params, state, broken, show_progress=False)
    log = (tmp_path / "run" / "raiders" / "failures.log").read_text()
    assert log.startswith("evaluation 3 ") and "toy failure" in log
    assert not (tmp_path / "run" / "guards" / "failures.log").exists()
