"""A coevolution run's directory (``gp coevolve``) and its checkpoint.

- ``params.toml``: the parameters fully resolved; ``summary.json``; ``checkpoint.json``;
  ``fitness.png``: both sides' best so far and population mean (``gp report`` redraws it);
- ``raiders/`` and ``guards/``: each side's ``evolution.csv`` (gp evolve's columns, its
  evaluations numbered within the side), ``failures.log``, ``encounters/eNNNNNN/`` (each
  encounter's files), ``champion.sexpr`` (the side's champion: :mod:`gp.run.master`);
- ``champion.sexpr``: both champions as one individual of two trees (roles 0 and 1),
  which ``convert`` makes a module that ``simulate --map guard --set roles=…`` flies;
- ``master.csv``, ``master.png``, ``master/``: the master tournament; ``ciao.csv``,
  ``ciao.png``: its CIAO curves (gp.run.master.ciao).

Each side's folder is a :class:`gp.run.rundir.RunDir` for its rows and failures, so the
rows are written and truncated on a resume by the single-swarm run's own code; the lock
is the top directory's. The checkpoint holds both sides' states as gp evolve's checkpoint
stores one (:mod:`gp.run.checkpoint`), the generation champions, the random state and the
map file's SHA-256 taken when the run began (None for a shipped map), which
:func:`gp.run.verify.verify_coevolution` checks before a resume goes on.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from gp.engine.coevolution import TEAM_OBJECTIVES, CoState
from gp.engine.opponents import SIDES
from gp.errors import GPError, naming_the_file
from gp.params import Params, load_file, resolve, to_toml
from gp.run.checkpoint import (
    checked_object,
    digest,
    member_entry,
    member_from,
    params_and_map,
    reading,
    recorded,
    state_entry,
    state_from,
)
from gp.run.lock import DirectoryLock
from gp.run.outdir import claim
from gp.run.rundir import RunDir, columns
from primitives.atomic_write import remove_stale_temporaries, write_atomically
from primitives.csv_text import csv_line

KIND = "coevolution"
VERSION = 2  # 2: each side's members carry its team's objectives (TEAM_OBJECTIVES)


@dataclass(frozen=True)
class CoCheckpoint:
    state: CoState
    params: dict[str, Any]  # the result-affecting parameters the run was made with
    map_sha256: str | None = None  # the map file's digest at the start; None: a shipped map


class CoRunDir:
    def __init__(self, path: Path) -> None:
        self.path = path
        self.params_file = path / "params.toml"
        self.checkpoint = path / "checkpoint.json"
        self.summary = path / "summary.json"
        self.sides = [RunDir(path / name) for name in SIDES]
        self.lock = DirectoryLock(path, "coevolution run directory")
        self.map_sha256: str | None = None  # the map file's digest when the run began

    @classmethod
    def create(cls, path: Path, params: Params, force: bool = False) -> CoRunDir:
        """A new run directory, locked; an existing one replaced only with ``force``."""
        run = cls(path)
        what = "coevolution run directory"
        run.lock = claim(path, what, None, is_coevolution_run, force, resumable=True)
        try:
            with naming_the_file():
                write_atomically(run.params_file, to_toml(params))
                for side in run.sides:
                    side.path.mkdir(exist_ok=True)
                    side.objectives = TEAM_OBJECTIVES
                    write_atomically(side.csv, csv_line(columns(side.objectives)))
        except BaseException:
            run.release()
            raise
        return run

    @classmethod
    def open(cls, path: Path) -> CoRunDir:
        """An existing run directory, locked."""
        run = cls(path)
        if not is_coevolution_run(path):
            raise GPError(f"{path} is not a coevolution run directory: expected params.toml "
                          f"and {', '.join(SIDES)}/ in it")  # fmt: skip
        run.lock.acquire()
        try:
            run.remove_temporaries()
        except BaseException:
            run.release()
            raise
        return run

    def remove_temporaries(self) -> list[Path]:
        """The temporary files a killed run left (a write cut before its rename), removed:
        in the top folder, the sides', every encounter's folder and the master's."""
        folders = [self.path, self.path / "master"]
        for side in self.sides:
            folders += [side.path, *sorted((side.path / "encounters").glob("e*"))]
        removed = []
        for folder in folders:
            if folder.is_dir():
                removed += remove_stale_temporaries(folder)
        return removed

    def release(self) -> None:
        self.lock.release()

    def params(self) -> Params:
        return resolve(Params(), load_file(self.params_file), str(self.params_file))

    def redraw_fitness(self, population: int) -> None:
        """Draw both sides' evolution.csv into fitness.png: the two fitness curves."""
        from gp.plots.fitness import plot_sides  # matplotlib is slow to import: only to draw

        csvs = {name: side.csv for name, side in zip(SIDES, self.sides, strict=True)}
        with naming_the_file():
            write_atomically(
                self.path / "fitness.png", plot_sides(csvs, population, self.path.name)
            )

    def save(self, state: CoState, params: Params) -> None:
        """Write the checkpoint atomically: a kill leaves the previous one or this one."""
        data: dict[str, Any] = {"kind": KIND, "version": VERSION}
        data["params"] = recorded(params)
        data["params_sha256"] = digest(data["params"])
        data["sides"] = [state_entry(_with_rng(s, state.rng_state)) for s in state.sides]
        data["champions"] = [[member_entry(m) for m in side] for side in state.champions]
        data["elapsed"] = state.elapsed
        data["map_sha256"] = self.map_sha256
        with naming_the_file():
            write_atomically(self.checkpoint, json.dumps(data))

    def load(self) -> CoCheckpoint:
        """The checkpoint: its state, the parameters and map digest it records; GPError if
        it is unreadable or its parameters do not match their digest."""
        with reading(self.checkpoint):
            data = checked_object(self.checkpoint, VERSION, KIND)
            params, map_digest = params_and_map(data)
            sides = [state_from(entry) for entry in data["sides"]]
            champions = [[member_from(m) for m in side] for side in data["champions"]]
            state = CoState(sides, champions, sides[0].rng_state, float(data["elapsed"]))
        return CoCheckpoint(state, params, map_digest)


def _with_rng(side: Any, rng_state: tuple) -> Any:
    """A side's state carrying the run's one random state (both sides draw from it)."""
    side.rng_state = rng_state
    return side


def is_coevolution_run(path: Path) -> bool:
    """Whether ``path`` is a coevolution run directory: params.toml and both sides' folders."""
    return (path / "params.toml").is_file() and all((path / name).is_dir() for name in SIDES)
