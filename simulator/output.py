"""One call of the simulator as the command line makes it: results as the JSON contract."""

from __future__ import annotations

import io
import json
import math
from collections.abc import Callable
from dataclasses import dataclass, fields

import numpy as np

from simulator.config import SimConfig
from simulator.errors import SimulationError
from simulator.fitness import TrialResult
from simulator.loading import LoadedController
from simulator.maps import WorldMap


def report(
    results: list[TrialResult], controller: LoadedController, world: WorldMap, config: SimConfig
) -> dict:
    """Contract 2's object: the mean fitness and the trials, with what produced them."""
    mean = sum(r.fitness for r in results) / len(results)
    return {
        "fitness": mean,
        "trials": [r.to_dict() for r in results],
        "controller": controller.name,
        "map": world.to_dict(),
        "config": config.to_dict(),
    }


def summary(obj: dict) -> str:
    """A readable table: one line per trial, then the mean, in the columns that mean
    something on the map's mission (recon: no targets, its coverage and U instead)."""
    cfg, world = obj["config"], obj["map"]
    mission = world.get("mission", "targets")
    end = cfg["time"] if cfg["time"] is not None else world["time"]
    head = (
        f"controller {obj['controller']} on map {world['name']} ({mission}): "
        f"{len(obj['trials'])} trial(s) of {cfg['vehicles']} vehicles, {end:g} time units, "
        f"dt {cfg['dt']:g}"
    )
    columns = [c for c in _COLUMNS if c.missions is None or mission in c.missions]
    lines = [head, *_changed_line(cfg), " ".join(f"{c.title:>{c.width}}" for c in columns)]
    for t in obj["trials"]:
        lines.append(" ".join(f"{c.cell(t):>{c.width}}" for c in columns))
    lines.append(f"mean fitness {obj['fitness']:.2f}" + _guards_mean(obj["trials"]))
    return "\n".join(lines + _packed([c.legend for c in columns if c.legend]))


def _guards_mean(trials: list[dict]) -> str:
    """On a guard mission, what the mean fitness is (the raiders') and the guards' mean."""
    if not trials or trials[0].get("teams") is None:
        return ""
    mean = sum(t["teams"][1]["fitness"] for t in trials) / len(trials)
    return f" (the raiders'); the guards' {mean:.2f}"


@dataclass(frozen=True)
class _Column:
    title: str
    width: int
    cell: Callable[[dict], str]  # a trial's record -> its text
    legend: str = ""  # what the title means, if it does not say
    missions: tuple[str, ...] | None = None  # where it means something (None: everywhere)


def _number(key: str, digits: int = 1) -> Callable[[dict], str]:
    return lambda t: f"{t[key]:.{digits}f}"


def _share(key: str) -> Callable[[dict], str]:
    """A share (0 … 1), or the mean of each vehicle's (a list), as a percentage."""

    def cell(t: dict) -> str:
        values = t[key] if isinstance(t[key], list) else [t[key]]
        return f"{100 * sum(values) / max(len(values), 1):.1f}%"

    return cell


def _causes(t: dict) -> str:
    return f"{t['crashes_ground']}/{t['crashes_obstacle']}/{t['crashes_vehicle']}"


def _crash_time(t: dict) -> str:
    return "-" if t["mean_crash_time"] is None else f"{t['mean_crash_time']:.1f}"


def _team(team: int, key: str) -> Callable[[dict], str]:
    """A guard mission's team's figure (TrialResult.teams)."""
    return lambda t: f"{t['teams'][team][key]:.2f}"


_TARGETED = ("targets", "tracking")  # the missions with targets to reach
_ONE_SWARM = ("targets", "tracking", "recon")  # one fitness (a guard mission: one a team)
_GUARD = ("guard",)
_COLUMNS = (
    _Column("seed", 6, lambda t: str(t["seed"])),
    _Column("fitness", 11, _number("fitness", 2), missions=_ONE_SWARM),
    _Column("raiders_F", 11, _team(0, "fitness"), "raiders_F, guards_F: each team's F", _GUARD),
    _Column("guards_F", 11, _team(1, "fitness"), missions=_GUARD),
    _Column("strikes", 7, lambda t: str(t["strikes"]), missions=_GUARD),
    _Column(
        "caught", 6, lambda t: str(t["interceptions"]), "caught: raiders intercepted", _GUARD
    ),  # fmt: skip
    _Column("targets", 7, lambda t: str(t["targets_reached"]), missions=_TARGETED),
    _Column("crashes", 7, lambda t: str(t["crashes"])),
    _Column("g/o/v", 7, _causes, "g/o/v: crashes on the ground, an obstacle, another vehicle"),
    _Column("t_crash", 7, _crash_time, "t_crash: their mean time"),
    _Column("center_dist", 11, _number("center_dist"), missions=_ONE_SWARM),
    _Column("target_dist", 11, _number("target_dist"), missions=_TARGETED),
    _Column("unseen", 10, _number("unseen"), "unseen: U, in D's place", ("recon",)),
    _Column("away", 10, _number("away"), "away: A, the time off the target", ("tracking",)),
    _Column("crash_pen", 10, _number("crash_penalty"), missions=_ONE_SWARM),
    _Column("fuel", 7, _number("fuel"), "fuel: Σ‖a‖·dt"),
    _Column("t_done", 6, _number("completion_time"), "t_done: when the mission was done, else T"),
    _Column(
        "within",
        6,
        _share("within_target"),
        "within: the vehicles' mean share of steps within the target radius",
        ("tracking",),
    ),
    _Column("coverage", 8, _share("coverage"), "coverage: the share of cells seen", ("recon",)),
)
LEGEND_WIDTH = 92


def _packed(entries: list[str]) -> list[str]:
    """``entries`` joined by "; " into lines of at most LEGEND_WIDTH (an entry is not cut)."""
    lines: list[str] = []
    for entry in entries:
        if lines and len(lines[-1]) + 2 + len(entry) <= LEGEND_WIDTH:
            lines[-1] += "; " + entry
        else:
            lines.append(entry)
    return lines


_IN_THE_HEADER = ("vehicles", "time", "dt")  # the header states them itself


def _changed_line(cfg: dict) -> list[str]:
    """``set: NAME=VALUE, ...``: every parameter not at SimConfig's default (none: no line)."""
    config, default = SimConfig.from_dict(cfg), SimConfig()
    changed = [
        f"{f.name}={_setting(getattr(config, f.name))}"
        for f in fields(SimConfig)
        if f.name not in _IN_THE_HEADER and getattr(config, f.name) != getattr(default, f.name)
    ]
    return [f"set: {', '.join(changed)}"] if changed else []


def _setting(value: object) -> str:
    """A value as --set takes it: 1.5 (repr: exactly the float), point-mass, 15/5."""
    if isinstance(value, tuple):
        return "/".join(map(_setting, value))
    return repr(value) if isinstance(value, float) else str(value)


def checked_finite(results: list[TrialResult]) -> list[TrialResult]:
    """``results``, refused if a fitness or one of its parts is not a finite number (JSON
    has no Infinity; a fitness that overflowed judges nothing)."""
    for r in results:
        parts = {"fitness": r.fitness, "C": r.center_dist, "D": r.target_dist}
        parts["CP"] = r.crash_penalty
        for team in getattr(r, "teams", []):  # a guard mission's (GuardTrialResult)
            parts[f"{team['team']}' fitness"] = team["fitness"]
        bad = [f"{name} {value}" for name, value in parts.items() if not math.isfinite(value)]
        if bad:
            raise SimulationError(
                f"trial with seed {r.seed}: {', '.join(bad)}: expected finite numbers; the "
                "parameters or the map's coordinates overflow (beta, time, targets?)"
            )
    return results


def to_json(obj: dict) -> str:
    """One line of strict JSON (never NaN or Infinity)."""
    try:
        return json.dumps(obj, indent=None, allow_nan=False) + "\n"
    except ValueError as exc:
        raise SimulationError(f"the result is not valid JSON: {exc}") from None


def trace_bytes(path: str, trace: dict, config: SimConfig) -> bytes:
    """A --trace file: ``.csv`` gives one row per vehicle per step, anything else numpy's
    .npz arrays (``time``, ``step``, ``position``, ``velocity``, ``alive``, ``reached``;
    on recon ``seen_step``, the step after which each trial saw each cell, -1 never)."""
    times = trace["step"] * config.dt
    if str(path).endswith(".csv"):
        return _csv(trace, times).encode()
    buffer = io.BytesIO()
    np.savez_compressed(buffer, time=times, **trace)
    return buffer.getvalue()


def _csv(trace: dict, times: np.ndarray) -> str:
    s, k, n = trace["alive"].shape
    grid = np.indices((s, k, n)).reshape(3, -1).T
    cols = [
        grid[:, 0],
        times[grid[:, 0]],
        grid[:, 1],
        grid[:, 2],
        *trace["position"].reshape(-1, 3).T,
        *trace["velocity"].reshape(-1, 3).T,
        trace["alive"].reshape(-1),
        trace["reached"].reshape(-1),
    ]
    header = "step,time,trial,vehicle,x,y,z,vx,vy,vz,alive,reached"
    text = io.StringIO()
    np.savetxt(text, np.column_stack(cols), delimiter=",", header=header, comments="", fmt="%.10g")
    return text.getvalue()
