"""Helpers for the simulator tests: hand-made controller modules and hand-built swarms."""

from pathlib import Path

import numpy as np
import pytest

from simulator.inputs import State
from simulator.maps import parse_map

CONTROLLERS = Path(__file__).parent / "controllers"
# --doctest-modules imports every module; these exit at import, by design.
collect_ignore = ["controllers/exits_on_import.py", "controllers/hard_exit_on_import.py"]


def controller_path(name: str) -> str:
    return str(CONTROLLERS / f"{name}.py")


def swarm(pos, vel=None, alive=None, reached=None, world=None) -> State:
    """A one-trial state from per-vehicle rows; aims at ``world``'s targets (else zero)."""
    pos = np.asarray(pos, float)[None]
    vel = np.ones_like(pos) if vel is None else np.asarray(vel, float)[None]
    alive = np.ones(pos.shape[:2], bool) if alive is None else np.asarray(alive)[None]
    reached = np.zeros(pos.shape[:2], np.int64) if reached is None else np.asarray(reached)[None]
    return aimed(pos, vel, alive, reached, world)


def aimed(pos, vel, alive, reached, world=None) -> State:
    """The state of these arrays: each vehicle's aim its current target of ``world`` as at
    time 0 (zero without a world), and no recon cell seen."""
    aim = np.zeros(pos.shape)
    cells = 0
    if world is not None:
        if len(world.targets):
            aim = world.targets[np.minimum(reached, len(world.targets) - 1)].astype(float)
        region = world.mission.region
        cells = region.cells if region is not None else 0
    seen = np.zeros((pos.shape[0], cells), bool)
    return State(pos, vel, alive, reached, aim, seen)


def make_map(targets, start=(0.0, 0.0, 0.0), time=10.0, **extra):
    data = {"time": time, "start": list(start), "targets": [list(t) for t in targets], **extra}
    if not targets and "targets" not in extra:
        del data["targets"]  # a recon map's
    return parse_map(data, Path("test-map.toml"))


@pytest.fixture
def appendix_d() -> str:
    return controller_path("appendix_d")


def random_state(seed: int, k: int = 3, n: int = 15, side: float = 3.0) -> State:
    """A crowded batch beside the ground, a box and a sphere (OBSTACLE_WORLD): contacts
    happen; some vehicles are dead, some have reached targets."""
    rng = np.random.default_rng(seed)
    pos = rng.uniform([-side, -2.8, -side], [side, 2, side], (k, n, 3))
    heading = rng.normal(size=(k, n, 3))
    speed = rng.uniform(1, 2, (k, n, 1))
    vel = heading / np.linalg.norm(heading, axis=2, keepdims=True) * speed
    alive = rng.random((k, n)) > 0.15
    reached = rng.integers(0, 4, (k, n))
    return aimed(pos, vel, alive, reached, OBSTACLE_WORLD)


OBSTACLE_WORLD = make_map(
    [(0, 2, 0), (3, 0, 1), (-2, 1, 2)],
    boxes=[{"min": [1, -3, -1], "max": [2, 1, 1]}],
    spheres=[{"center": [-2, 0, -2], "radius": 1.0}],
)


@pytest.fixture(params=["kernels", "reference"])
def engine(request):
    """Each engine in turn: a rule test holds the kernels and their oracle alike."""
    from simulator import kernels, reference

    return {"kernels": kernels, "reference": reference}[request.param]
