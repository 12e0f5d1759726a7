"""Helpers for the simulator tests: hand-made controller modules and hand-built swarms."""

from pathlib import Path

import numpy as np
import pytest

from simulator.maps import parse_map
from simulator.swarm import SwarmState

CONTROLLERS = Path(__file__).parent / "controllers"


def controller_path(name: str) -> str:
    return str(CONTROLLERS / f"{name}.py")


def swarm(pos, vel=None, alive=None, reached=None, n_targets=1) -> SwarmState:
    """A one-trial state from per-vehicle rows."""
    pos = np.asarray(pos, float)[None]
    vel = np.ones_like(pos) if vel is None else np.asarray(vel, float)[None]
    alive = np.ones(pos.shape[:2], bool) if alive is None else np.asarray(alive)[None]
    reached = np.zeros(pos.shape[:2], int) if reached is None else np.asarray(reached)[None]
    return SwarmState(pos, vel, alive, reached, n_targets)


def make_map(targets, start=(0.0, 0.0, 0.0), time=10.0, **extra):
    data = {"time": time, "start": list(start), "targets": [list(t) for t in targets], **extra}
    return parse_map(data, Path("test-map.toml"))


@pytest.fixture
def appendix_d() -> str:
    return controller_path("appendix_d")
