"""One call of the simulator as the command line makes it: results as the JSON contract."""

from __future__ import annotations

import io
import json
import math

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


def checked_finite(results: list[TrialResult]) -> list[TrialResult]:
    """``results``, refused if a fitness or one of its parts is not a finite number (JSON
    has no Infinity; a fitness that overflowed judges nothing)."""
    for r in results:
        parts = {"fitness": r.fitness, "C": r.center_dist, "D": r.target_dist}
        parts["CP"] = r.crash_penalty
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
    .npz arrays (``time``, ``step``, ``position``, ``velocity``, ``alive``, ``reached``)."""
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
