"""The checkpoint: an exact round trip of the loop's state, written atomically."""

import json
import random

import pytest

from gp.engine.steady_state import run, start
from gp.errors import GPError
from gp.run import checkpoint
from tests.gp.fakes import MODES, CountingEvaluator, ObjectiveEvaluator, small_params


def half_run(params, evaluator=None):
    rng = random.Random(params.seed)
    state = start(params, rng)
    stop_at = params.total_population + 7

    def stop(row, result, state):
        if state.inserted == stop_at:
            raise StopIteration

    with pytest.raises(StopIteration):
        run(params, evaluator or CountingEvaluator(), rng, state, stop)
    return state, rng


def test_round_trip_keeps_population_pending_counters_best_and_rng(tmp_path):
    params = small_params()
    state, rng = half_run(params)
    path = tmp_path / "checkpoint.json"
    checkpoint.save(path, state, params)
    loaded = checkpoint.load(path).state
    assert loaded == state
    assert checkpoint.load(path).params == checkpoint.recorded(params)
    assert loaded.pending  # children bred ahead, not yet inserted
    again = random.Random()
    again.setstate(loaded.rng_state)
    assert [again.random() for _ in range(5)] == [rng.random() for _ in range(5)]


@pytest.mark.parametrize("mode", MODES)
def test_round_trip_keeps_every_islands_members_and_their_objectives(tmp_path, mode):
    params = small_params().replace(**MODES[mode])
    state, _ = half_run(params, ObjectiveEvaluator())
    checkpoint.save(tmp_path / "checkpoint.json", state, params)
    loaded = checkpoint.load(tmp_path / "checkpoint.json").state
    assert loaded == state
    assert all(len(m.objectives) == 4 for m in loaded.population)
    assert len(loaded.population) == params.total_population


def test_writes_leave_no_temporary_files(tmp_path):
    state, _ = half_run(small_params())
    for _ in range(3):
        checkpoint.save(tmp_path / "checkpoint.json", state, small_params())
    assert [p.name for p in tmp_path.iterdir()] == ["checkpoint.json"]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("{not json", "unreadable checkpoint"),
        ('{"version": 99}', "version 99, expected 4"),
        ("[1, 2, 3]", "expected a JSON object, got list"),  # issue 8: was a traceback
        ('{"version": 3}', "version 3, expected 4 \\(another version of gp wrote it"),
        # gp coevolve's: told as another kind, not as another version
        ('{"kind": "coevolution", "version": 2}', "expected gp evolve's checkpoint, got kind"),
        ('{"version": 4}', "unreadable checkpoint .*: 'params'"),
        ('{"version": 4, "params": {}, "params_sha256": "0"}', "do not match their digest"),
    ],
)
def test_a_bad_checkpoint_is_a_gp_error(tmp_path, text, message):
    path = tmp_path / "checkpoint.json"
    path.write_text(text)
    with pytest.raises(GPError, match=message):
        checkpoint.load(path)


def test_a_bad_tree_in_a_checkpoint_is_a_gp_error(tmp_path):
    state, _ = half_run(small_params())
    path = tmp_path / "checkpoint.json"
    checkpoint.save(path, state, small_params())
    data = json.loads(path.read_text())
    data["population"][0][0] = "(vAdd unitVector)"
    path.write_text(json.dumps(data))
    with pytest.raises(GPError, match="unreadable checkpoint"):
        checkpoint.load(path)


@pytest.mark.parametrize(
    "damage",
    [
        lambda d: d.update(inserted="many"),
        lambda d: d.update(rng_state=[3, "x", None]),
        lambda d: d.update(pending=[[1, 2]]),
        lambda d: d.update(population=7),
        lambda d: d.update(map_sha256=5),
    ],
)
def test_damaged_fields_are_a_gp_error_not_a_traceback(tmp_path, damage):
    state, _ = half_run(small_params())
    path = tmp_path / "checkpoint.json"
    checkpoint.save(path, state, small_params())
    data = json.loads(path.read_text())
    damage(data)
    path.write_text(json.dumps(data))
    with pytest.raises(GPError, match="unreadable checkpoint"):
        checkpoint.load(path)
