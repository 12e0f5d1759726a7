"""Each team's fitness on a guard mission (docs/model.md §7), from the tally the guard
kernel keeps (kernels/guard.py).

With n raiders, S strikes and I interceptions, and for each team its C and D (its own
vehicles about its own centre, and toward its own aim: a raider's target, the target a
guard guards) and its crash penalty CP (its own vehicles' crashes):

- raiders: F_A = (C_A + D_A + CP_A + IP) · (n − S) / (n + 1), IP = β·L·Σ intercepted
  raiders (T − t) / 0.05: an intercepted raider is lost as a crashed one is;
- guards:  F_B = (C_B + D_B + CP_B + SP) · (n − I) / (n + 1), SP = β·L·Σ strikes
  (T − t) / 0.05: a strike costs the guards what a vehicle lost then would.

Both are equation 25's form, the raiders' strikes and the guards' interceptions in the
place of targets reached: 0 is perfect (every raider struck, or every raider intercepted).
"""

from __future__ import annotations

import numpy as np

from simulator.config import SimConfig
from simulator.guard_map import TEAMS
from simulator.inputs import BREVE_STEP, Tally
from simulator.kernels.guard import INTERCEPTED, STRUCK
from simulator.maps import WorldMap


def lost_time(times: np.ndarray, end: float) -> float:
    """Σ (T − t) / 0.05 over the finite ``times``: what CP weighs by β·L."""
    return float(np.nan_to_num(end - times, nan=0.0).sum() / BREVE_STEP)


def team_records(
    tally: Tally, k: int, team: np.ndarray, world: WorldMap, config: SimConfig, end: float
) -> list[dict]:
    """Trial k's record of each team (TEAMS' order): its fitness and its parts."""
    scale = config.beta * world.path_length
    fate, fate_time = tally.fate[k], tally.fate_time[k]
    raiders = int((team == 0).sum())
    strikes, caught = int((fate == STRUCK).sum()), int((fate == INTERCEPTED).sum())
    lost = {  # the other term of each team's penalty: the raiders lost, the strikes let in
        0: scale * lost_time(np.where(fate == INTERCEPTED, fate_time, np.nan), end),
        1: scale * lost_time(np.where(fate == STRUCK, fate_time, np.nan), end),
    }
    scored = {0: strikes, 1: caught}
    records = []
    for t, name in enumerate(TEAMS):
        crash_time = np.where(team == t, tally.crash_time[k], np.nan)
        c, d = float(tally.team_center[k, t]), float(tally.team_target[k, t])
        cp = scale * lost_time(crash_time, end)
        f = (c + d + cp + lost[t]) * (raiders - scored[t]) / (raiders + 1)
        records.append({
            "team": name,
            "vehicles": int((team == t).sum()),
            "fitness": f,
            "center_dist": c,
            "target_dist": d,
            "crash_penalty": cp,
            "loss_penalty": lost[t],
            "crashes": int(np.isfinite(crash_time).sum()),
            "scored": scored[t],
        })  # fmt: skip
    return records
