"""One call of the simulator as the command line makes it: results as the JSON contract."""

from __future__ import annotations

import json

from simulator.config import SimConfig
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
    """A readable table: one line per trial, then the mean."""
    cfg, world = obj["config"], obj["map"]
    end = cfg["time"] if cfg["time"] is not None else world["time"]
    head = (
        f"controller {obj['controller']} on map {world['name']}: {len(obj['trials'])} trial(s) "
        f"of {cfg['vehicles']} vehicles, {end:g} time units, dt {cfg['dt']:g}"
    )
    cols = f"{'seed':>6} {'fitness':>12} {'targets':>8} {'crashes':>8} {'g/o/v':>9} "
    cols += f"{'t_crash':>8} {'center_dist':>12} {'target_dist':>12} {'crash_pen':>12}"
    lines = [head, cols]
    for t in obj["trials"]:
        causes = f"{t['crashes_ground']}/{t['crashes_obstacle']}/{t['crashes_vehicle']}"
        when = "-" if t["mean_crash_time"] is None else f"{t['mean_crash_time']:.1f}"
        lines.append(
            f"{t['seed']:>6} {t['fitness']:>12.2f} {t['targets_reached']:>8} {t['crashes']:>8} "
            f"{causes:>9} {when:>8} {t['center_dist']:>12.2f} {t['target_dist']:>12.2f} "
            f"{t['crash_penalty']:>12.2f}"
        )
    lines.append(f"mean fitness {obj['fitness']:.2f}")
    lines.append(
        "g/o/v: crashes on the ground, an obstacle, another vehicle; t_crash: their mean time"
    )
    return "\n".join(lines)


def to_json(obj: dict) -> str:
    return json.dumps(obj, indent=None) + "\n"
