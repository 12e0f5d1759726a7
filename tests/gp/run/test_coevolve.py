"""A coevolution run's directory: its files, the same from the same seed, and a run killed
at any point and resumed ends exactly as one never interrupted."""

import csv
import hashlib
import json
import shutil
import subprocess
from pathlib import Path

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


def killed_run(path, params, kill_at):
    """A run killed once it has written its ``kill_at``-th row (both sides counted)."""
    run_dir, state = new_run(path, params)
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
    return path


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
    killed_run(tmp_path / "killed", params, kill_at)
    run_dir, again, state = reopen_run(tmp_path / "killed", {"workers": 1})
    assert again == params.replace(workers=1)
    execute(run_dir, again, state, ToyEncounters(), show_progress=False)
    assert contents(tmp_path / "killed") == whole


@pytest.mark.slow  # seconds of real programs; CI's slow pass runs it
def test_a_resume_refuses_other_parameters_and_an_edited_params_toml(tmp_path):
    params = coevo_params()
    path = whole_run(tmp_path / "run", params)
    with pytest.raises(GPError, match="cannot change population"):
        reopen_run(path, {"population": 8})
    toml = path / "params.toml"
    toml.write_text(toml.read_text().replace("opponent_k = 2", "opponent_k = 1"))
    with pytest.raises(GPError, match="params.toml differs from the checkpoint"):
        reopen_run(path, {})


@pytest.mark.slow  # seconds of real programs; CI's slow pass runs it
def test_a_failed_side_logs_its_own_failures_only(tmp_path):
    params = coevo_params()
    run_dir, state = new_run(tmp_path / "run", params)
    broken = ToyEncounters(fail=lambda e: e.folder.startswith("raiders/") and e.number == 0
                           and e.folder.endswith("3"))  # fmt: skip
    execute(run_dir, params, state, broken, show_progress=False)
    log = (tmp_path / "run" / "raiders" / "failures.log").read_text()
    assert log.startswith("evaluation 3 ") and "toy failure" in log
    assert not (tmp_path / "run" / "guards" / "failures.log").exists()


GUARD_MAP = Path(__file__).parents[3] / "simulator" / "maps" / "guard.toml"


def map_run(tmp_path, monkeypatch):
    """A run on a map file of the user's (a copy of the guard map), killed at its 13th row
    (both sides' sixth are checkpointed, the raiders' seventh row is written)."""
    tmp_path.mkdir(exist_ok=True)
    arena = tmp_path / "arena.toml"
    shutil.copy(GUARD_MAP, arena)
    params = coevo_params(map=str(arena))
    monkeypatch.setattr(coevolve_module, "CHECKPOINT_SECONDS", 0.0)
    return killed_run(tmp_path / "run", params, 13), params


def edit_map(run):
    arena = run.parent / "arena.toml"
    arena.write_text(arena.read_text() + "\n# edited\n")


def drop_rows(run, side="raiders"):
    csv_file = run / side / "evolution.csv"
    csv_file.write_text("".join(csv_file.read_text().splitlines(keepends=True)[:5]))


def renumber_row(run, side="guards", row=3):
    csv_file = run / side / "evolution.csv"
    lines = csv_file.read_text().splitlines(keepends=True)
    lines[row] = "7" + lines[row][lines[row].index(",") :]
    csv_file.write_text("".join(lines))


def drop_a_champion(run):
    point = json.loads((run / "checkpoint.json").read_text())
    point["champions"][1].pop()
    (run / "checkpoint.json").write_text(json.dumps(point))


def edit_params(run):
    toml = run / "params.toml"
    toml.write_text(toml.read_text().replace("opponent_k = 2", "opponent_k = 1"))


def impossible_counters(run):
    point = json.loads((run / "checkpoint.json").read_text())
    point["sides"][0]["failures"] = 99
    (run / "checkpoint.json").write_text(json.dumps(point))


@pytest.mark.parametrize(
    ("tamper", "message"),
    [
        (edit_map, "the map file {run}/../arena.toml changed since the run started (SHA-256 "),
        (drop_rows, "--resume {run}, raiders: evolution.csv has 4 rows, the checkpoint "
                    "accounts for 6: rows were lost"),
        (renumber_row, "--resume {run}, guards: evolution.csv row 3 is evaluation '7', "
                       "expected 2"),
        (drop_a_champion, "--resume {run}: the guards have 0 generation champions in the "
                          "checkpoint, expected 1 for 6 evaluations of populations of 6"),
        (edit_params, "--resume {run}: params.toml differs from the checkpoint: opponent_k 1 "
                      "(the run was made with the default 2)"),
        (impossible_counters, "--resume {run}: the checkpoint's raiders has impossible "
                              "counters: expected 0 <= failures <= inserted"),
    ],
)  # fmt: skip
def test_a_resume_refuses_a_directory_that_disagrees_with_its_checkpoint(
    tmp_path, monkeypatch, tamper, message
):
    run, _ = map_run(tmp_path, monkeypatch)
    tamper(run)
    before = {p: p.read_bytes() for p in run.rglob("*") if p.is_file()}
    with pytest.raises(GPError) as refused:
        reopen_run(run, {})
    expected = message.format(run=run).replace(f"{run}/../", f"{run.parent}/")
    assert expected in str(refused.value)
    assert {p: p.read_bytes() for p in run.rglob("*") if p.is_file()} == before  # nothing cut


@pytest.mark.slow  # seconds of real programs; CI's slow pass runs it
def test_a_changed_map_says_what_was_expected_and_what_came(tmp_path, monkeypatch):
    run, params = map_run(tmp_path, monkeypatch)
    arena = Path(params.map)
    then = hashlib.sha256(arena.read_bytes()).hexdigest()
    edit_map(run)
    now = hashlib.sha256(arena.read_bytes()).hexdigest()
    with pytest.raises(GPError, match=f"SHA-256 {then[:12]}… then, {now[:12]}… now"):
        reopen_run(run, {})
    shutil.copy(GUARD_MAP, arena)  # put back: the run goes on (and the refusal let go the lock)
    run_dir, again, state = reopen_run(run, {})
    execute(run_dir, again, state, ToyEncounters(), show_progress=False)


def test_the_checkpoint_records_the_map_files_digest_and_a_shipped_maps_none(tmp_path, monkeypatch):
    run, params = map_run(tmp_path / "file", monkeypatch)
    point = json.loads((run / "checkpoint.json").read_text())
    assert point["map_sha256"] == hashlib.sha256(Path(params.map).read_bytes()).hexdigest()
    shipped = killed_run(tmp_path / "shipped", coevo_params(), 3)
    assert json.loads((shipped / "checkpoint.json").read_text())["map_sha256"] is None


def dead_pid():
    gone = subprocess.Popen(["true"])
    gone.wait()
    return gone.pid


@pytest.mark.slow  # seconds of real programs; CI's slow pass has it
def test_a_resume_removes_the_temporaries_a_killed_run_left_and_ends_the_same(tmp_path):
    params = coevo_params()
    whole = contents(whole_run(tmp_path / "whole", params))
    killed_run(tmp_path / "killed", params, 13)
    run, pid = tmp_path / "killed", dead_pid()
    left = [run / "raiders" / "encounters" / "e000006" / f".ind-000001.json.{pid}.0.tmp",
            run / "guards" / "encounters" / "e000005" / f".ind-000000.py.{pid}.0.tmp",
            run / "master" / f".ind-000003.sexpr.{pid}.0.tmp",
            run / "guards" / f".evolution.csv.{pid}.0.tmp"]  # fmt: skip
    for path in left:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text("half a file")
    run_dir, again, state = reopen_run(run, {})
    assert [path for path in left if path.exists()] == []
    execute(run_dir, again, state, ToyEncounters(), show_progress=False)
    assert contents(run) == whole
