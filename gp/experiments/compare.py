"""Fly several controllers on several configurations, many trials each (docs/model.md §10).

Trial k of every configuration starts from simulate's seed S + k (contract 2), so every
controller meets the same starts (common random numbers). The trials of one controller ×
configuration cell are cut into chunks of a fixed size, ``--seed S+k0 --trials m`` each,
that run in parallel; the chunks do not depend on the number of workers, so the same seed
gives the same trials and the same report.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, fields
from typing import Any, TextIO

from gp.errors import GPError
from gp.evaluation.programs import Answer
from gp.simulate_command import simulate_args
from primitives.progress import Progress

CHUNK_TRIALS = 10  # trials per simulate request; fixed so that results ignore --workers


@dataclass(frozen=True)
class Contender:
    """One of the controllers a comparison judges: its label, what simulate is given (a
    module's path or ``handcoded``), where it came from and the speed it flies at."""

    label: str
    path: str  # a controller module's path, or a controller simulate ships ("handcoded")
    source: str  # what the user named: an s-expression, module, run directory or name
    max_speed: float | None = None  # None: the simulator's default
    roles: tuple[int, ...] = ()  # a controller of several programs: the vehicles of each
    from_run: str = ""  # a run directory's program flown: "champion" or "best of run"
    parts: tuple[str, ...] = ()  # module files it loads from beside it (gp.experiments.teams)

    @property
    def settings(self) -> tuple[str, ...]:
        """The simulate ``--set``s this controller brings to every configuration."""
        return (f"roles={','.join(map(str, self.roles))}",) if self.roles else ()


@dataclass(frozen=True)
class Configuration:
    """A map, a swarm size and a simulation time, with what normalisation needs."""

    name: str
    map: str  # a map name or path, as simulate's --map takes it
    vehicles: int
    time: float
    targets: int  # |G|
    path_length: float  # L
    settings: tuple[str, ...] = ()  # simulate's --set NAME=VALUE (noise, say); () for none
    mission: str = "targets"  # the map's mission kind (docs/model.md §4): guard, recon, ...


@dataclass(frozen=True)
class Trial:
    """One trial's result: which cell, which start, and every measure (docs/model.md §7)."""

    controller: str
    configuration: str
    trial: int
    seed: int
    fitness: float
    targets_reached: int
    crashes: int
    target_dist: float
    center_dist: float
    crash_penalty: float
    crashes_ground: int
    crashes_obstacle: int
    crashes_vehicle: int
    mean_crash_time: float | None  # None: no vehicle crashed
    fuel: float | None = None  # Σ ‖a‖·dt (None: trials recorded before simulate gave it)
    completion_time: float | None = None  # when the mission was done, else T
    within_target: float | None = None  # tracking: the vehicles' mean share within the radius
    coverage: float | None = None  # recon: the share of cells seen at the end
    unseen: float | None = None  # recon: U
    away: float | None = None  # tracking: A, the live vehicles' time off the target, priced
    raiders_fitness: float | None = None  # guard: the raiders' team fitness F_A (§7)
    guards_fitness: float | None = None  # guard: the guards' team fitness F_B
    strikes: int | None = None  # guard: S, raiders that struck a target
    interceptions: int | None = None  # guard: I, raiders intercepted


TRIAL_FIELDS: tuple[str, ...] = tuple(f.name for f in fields(Trial))


@dataclass(frozen=True)
class Comparison:
    """What a comparison flies: controllers × configurations, ``trials`` each from ``seed``."""

    controllers: tuple[Contender, ...]
    configurations: tuple[Configuration, ...]
    trials: int
    seed: int

    def plan(self) -> list[Chunk]:
        """Every cell's trials in chunks of CHUNK_TRIALS, configuration by configuration."""
        return [
            Chunk(ctl, cfg, first, min(CHUNK_TRIALS, self.trials - first))
            for cfg in self.configurations
            for ctl in self.controllers
            for first in range(0, self.trials, CHUNK_TRIALS)
        ]


@dataclass(frozen=True)
class Chunk:
    """One simulate request: trials first .. first + count - 1 of one cell."""

    controller: Contender
    configuration: Configuration
    first: int
    count: int

    def args(self, seed: int) -> list[str]:
        cfg, ctl = self.configuration, self.controller
        return simulate_args(
            ctl.path,
            map_name=cfg.map,
            seed=seed + self.first,
            trials=self.count,
            vehicles=cfg.vehicles,
            time=cfg.time,
            max_speed=ctl.max_speed,
            settings=cfg.settings + ctl.settings,
            as_json=True,
        )


def parse_chunk(chunk: Chunk, seed: int, answer: Answer) -> list[Trial]:
    """The trials of a chunk from simulate's answer; GPError if it failed or disagrees."""
    where = f"{chunk.controller.label} on {chunk.configuration.name}"
    if answer.timed_out or answer.exit != 0:
        why = "timed out" if answer.timed_out else f"exit {answer.exit}"
        raise GPError(f"simulate failed for {where} ({why}): {answer.stderr.strip()}")
    try:
        records = json.loads(answer.stdout)["trials"]
        trials = [_trial(chunk, seed, i, r) for i, r in enumerate(records)]
    except (ValueError, KeyError, TypeError) as exc:
        raise GPError(f"simulate answered {where} with unexpected JSON: {exc}") from None
    if len(trials) != chunk.count:
        raise GPError(f"simulate gave {len(trials)} trials for {where}, expected {chunk.count}")
    return trials


def _trial(chunk: Chunk, seed: int, index: int, record: dict) -> Trial:
    k = chunk.first + index
    if record["seed"] != seed + k:
        raise ValueError(f"trial {k} has seed {record['seed']}, expected {seed + k}")
    return Trial(
        controller=chunk.controller.label,
        configuration=chunk.configuration.name,
        trial=k,
        seed=seed + k,
        fitness=float(record["fitness"]),
        targets_reached=int(record["targets_reached"]),
        crashes=int(record["crashes"]),
        target_dist=float(record["target_dist"]),
        center_dist=float(record["center_dist"]),
        crash_penalty=float(record["crash_penalty"]),
        crashes_ground=int(record["crashes_ground"]),
        crashes_obstacle=int(record["crashes_obstacle"]),
        crashes_vehicle=int(record["crashes_vehicle"]),
        mean_crash_time=_optional_float(record["mean_crash_time"]),
        fuel=_optional_float(record.get("fuel")),
        completion_time=_optional_float(record.get("completion_time")),
        within_target=_mean_or_none(record.get("within_target")),
        coverage=_optional_float(record.get("coverage")),
        unseen=_optional_float(record.get("unseen")),
        away=_optional_float(record.get("away")),
        **_teams(record),
    )


def _teams(record: dict) -> dict[str, Any]:
    """A guard trial's team measures (docs/model.md §7): each team's fitness by its name,
    the strikes and the interceptions; none on another mission."""
    if "teams" not in record:
        return {}
    teams = {str(team["team"]): float(team["fitness"]) for team in record["teams"]}
    if set(teams) != {"raiders", "guards"}:
        raise ValueError(f"teams {sorted(teams)}: expected raiders and guards")
    return {
        "raiders_fitness": teams["raiders"],
        "guards_fitness": teams["guards"],
        "strikes": int(record["strikes"]),
        "interceptions": int(record["interceptions"]),
    }


def _mean_or_none(values: object) -> float | None:
    """The mean of a list of numbers (each vehicle's), None without one."""
    if not isinstance(values, list) or not values:
        return None
    return sum(float(v) for v in values) / len(values)


def _optional_float(value: object) -> float | None:
    return None if value is None else float(value)  # type: ignore[arg-type]


def run_chunks(
    chunks: list[Chunk],
    seed: int,
    simulate: Callable[[list[str]], Answer],
    workers: int,
    progress: TextIO | None = None,
) -> list[Trial]:
    """Run every chunk through ``simulate`` on ``workers`` threads; trials in plan order.
    Progress counts trials (what the user asked for), not the chunks they are flown in."""
    trials: list[Trial] = []
    total = sum(chunk.count for chunk in chunks)
    shown = Progress(total, "trials", progress, prefix="compare: ") if progress else None
    executor = ThreadPoolExecutor(max_workers=max(1, workers))
    try:
        answers = executor.map(lambda chunk: simulate(chunk.args(seed)), chunks)
        for chunk, answer in zip(chunks, answers, strict=True):
            trials += parse_chunk(chunk, seed, answer)
            if shown:
                shown.update(len(trials))
    finally:
        executor.shutdown(wait=True, cancel_futures=True)  # a failure drops queued chunks
        if shown:
            shown.close()
    return trials
