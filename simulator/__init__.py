"""The simulator: fly a swarm with a controller on a map, return its fitness (docs/model.md)."""

from simulator.config import SimConfig
from simulator.errors import SimulationError
from simulator.fitness import TrialResult
from simulator.loading import LoadedController, load_controller
from simulator.maps import MAP_NAMES, WorldMap, load_map
from simulator.trial import run_trials

__all__ = [
    "MAP_NAMES",
    "LoadedController",
    "SimConfig",
    "SimulationError",
    "TrialResult",
    "WorldMap",
    "load_controller",
    "load_map",
    "run_trials",
]
