"""Before ``--resume`` goes on, the run directory must match its checkpoint.

A resume that trusted a mismatched directory lost rows for good (a truncated
``evolution.csv``), failed every remaining evaluation (``individuals/`` deleted) or ran on
with parameters edited since. Each check refuses with what differs:

- ``params.toml`` holds the parameters the checkpoint records (speed-only ones aside);
- a map file has the content it had when the run started (its SHA-256);
- the checkpoint's counters are possible for those parameters;
- ``evolution.csv`` has a row for every evaluation the checkpoint accounts for, in order;
- ``individuals/`` exists and, for a run evaluated through files, holds the s-expression
  of every one of them.

A coevolution run (:func:`verify_coevolution`) is checked the same way side by side (each
side's counters against its share of the run, each side's ``evolution.csv`` against its
state), and its generation champions counted against each side's insertions; its
encounters' files are not the record of anything a resume reads, so they are not checked.
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import TYPE_CHECKING

from gp.engine.coevolution import side_params
from gp.engine.opponents import SIDES, generation_end
from gp.engine.population import State
from gp.errors import GPError
from gp.evaluation.individual import individual_files
from gp.params import Params
from gp.run.checkpoint import Checkpoint, map_sha256, recorded

if TYPE_CHECKING:
    from gp.run.coevolve_dir import CoCheckpoint, CoRunDir
    from gp.run.rundir import RunDir


def verify(run_dir: RunDir, params: Params, point: Checkpoint) -> None:
    """GPError unless ``run_dir`` (whose params.toml gave ``params``) matches ``point``."""
    where = f"--resume {run_dir.path}"
    _same_parameters(recorded(params), point.params, where)
    _same_map(params.map, point.map_sha256, where)
    _possible(point.state, params, f"{where}: the checkpoint")
    flown = _rows(run_dir.csv, point.state.inserted, where)
    _individuals(run_dir.individuals, flown, where)


def verify_coevolution(run_dir: CoRunDir, params: Params, point: CoCheckpoint) -> None:
    """GPError unless the coevolution run ``run_dir`` (whose params.toml gave ``params``)
    matches ``point``: its parameters, its map, each side's counters and rows."""
    where = f"--resume {run_dir.path}"
    _same_parameters(recorded(params), point.params, where)
    _same_map(params.map, point.map_sha256, where)
    state = point.state
    if len(state.sides) != len(SIDES) or len(state.champions) != len(SIDES):
        raise GPError(
            f"{where}: the checkpoint has {len(state.sides)} sides and "
            f"{len(state.champions)} lists of champions, expected {len(SIDES)} of each"
        )
    for side, (name, folder) in enumerate(zip(SIDES, run_dir.sides, strict=True)):
        own, rules = state.sides[side], side_params(params, side)
        _possible(own, rules, f"{where}: the checkpoint's {name}")
        _champions(len(state.champions[side]), own.inserted, rules, f"{where}: the {name}")
        _rows(folder.csv, own.inserted, f"{where}, {name}")


def _champions(count: int, inserted: int, rules: Params, where: str) -> None:
    """A side's champions: one at each generation's end and one at its last evaluation."""
    last = inserted == rules.evaluations and not generation_end(inserted, rules.population)
    expected = inserted // rules.population + int(last)
    if count != expected:
        raise GPError(
            f"{where} have {count} generation champions in the checkpoint, expected "
            f"{expected} for {inserted} evaluations of populations of {rules.population}"
        )


def _same_parameters(now: dict, then: dict, where: str) -> None:
    differ = [
        f"{name} {_value(now, name)} (the run was made with {_value(then, name)})"
        for name in sorted(set(now) | set(then))
        if now.get(name) != then.get(name)
    ]
    if differ:
        raise GPError(f"{where}: params.toml differs from the checkpoint: {'; '.join(differ)}")


def _value(values: dict, name: str) -> str:
    """A recorded parameter's value; one left out is at its default (checkpoint.ADDED_LATER)."""
    if name in values:
        return repr(values[name])
    default = getattr(Params(), name, None)
    return f"the default {list(default) if isinstance(default, tuple) else default!r}"


def _same_map(map_file: str, then: str | None, where: str) -> None:
    if then is None:
        return  # a shipped map, or a checkpoint older than the map's digest
    now = map_sha256(map_file)
    if now != then:
        raise GPError(
            f"{where}: the map file {map_file} changed since the run started (SHA-256 "
            f"{then[:12]}… then, {now and now[:12]}… now): the rest of the run would fly "
            "another map; put the file back as it was, or start a new run"
        )


def _possible(state: State, params: Params, where: str) -> None:
    inserted, bred = state.inserted, state.next_evaluation
    pending = [job.evaluation for job in state.pending]
    # checked in order, each only once the ones before it hold: the pending range is
    # built only when bred is known to be at most the run's evaluations (an edited
    # checkpoint's 10**9 would build a list of 10**9 numbers)
    rules = [
        (
            lambda: 0 <= inserted <= bred <= params.evaluations,
            "0 <= inserted <= bred <= evaluations",
        ),
        (
            lambda: len(state.population) == min(inserted, params.total_population),
            "one member per insertion up to population × islands",
        ),
        (
            lambda: pending == list(range(inserted, bred)),
            "pending evaluations inserted .. bred - 1",
        ),
        (lambda: 0 <= state.failures <= inserted, "0 <= failures <= inserted"),
        (lambda: (state.best is None) == (inserted == 0), "a best once anything is inserted"),
    ]
    for holds, rule in rules:
        if not holds():
            raise GPError(
                f"{where} has impossible counters: expected {rule}, got inserted {inserted}, "
                f"bred {bred}, {len(state.population)} members, pending {pending[:5]}, "
                f"failures {state.failures}"
            )


def _rows(path: Path, inserted: int, where: str) -> list[int]:
    """Check the rows the checkpoint accounts for; the evaluations among them that flew (a
    copy, or a program remembered, took its fitness without files)."""
    try:
        with open(path, newline="") as handle:
            rows = list(csv.reader(handle))
    except OSError as exc:
        raise GPError(f"{where}: cannot read {path}: {exc.strerror}") from None
    numbers = [row[0] if row else "" for row in rows[1 : inserted + 1]]
    if len(numbers) < inserted:
        raise GPError(
            f"{where}: {path.name} has {len(numbers)} rows, the checkpoint accounts for "
            f"{inserted}: rows were lost, and a resume would not redo them"
        )
    for expected, number in enumerate(numbers):
        if number != str(expected):
            raise GPError(
                f"{where}: {path.name} row {expected + 1} is evaluation {number!r}, expected "
                f"{expected}"
            )
    flew = rows[0].index("flew") if rows and "flew" in rows[0] else None
    counted = rows[1 : inserted + 1]
    return [e for e, row in enumerate(counted) if flew is None or row[flew] != "0"]


def _individuals(folder: Path, flown: list[int], where: str) -> None:
    if not folder.is_dir():
        raise GPError(f"{where}: {folder} is missing: the run's individuals are gone")
    if not any(folder.iterdir()):
        return  # evaluated in-process (tests): no files were written
    missing = [e for e in flown if not individual_files(folder, e)[0].is_file()]
    if missing:
        more = f" (and {len(missing) - 1} more)" if len(missing) > 1 else ""
        name = individual_files(folder, missing[0])[0].name
        raise GPError(f"{where}: {folder.name}/{name} is missing{more}")
