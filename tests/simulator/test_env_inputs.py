"""Bad inputs of the learning environments (simulator/env.py, simulator/episode.py): each
refused before anything flies with one SimulationError that says what was expected and
what came, the same in both environments where both take it."""

import math

import numpy as np
import pytest

pytest.importorskip("pettingzoo")
pytest.importorskip("gymnasium")

from simulator.config import SimConfig  # noqa: E402
from simulator.env import SwarmEnv, SwarmParallelEnv  # noqa: E402
from simulator.errors import SimulationError  # noqa: E402

SMALL = SimConfig(vehicles=5, time=3.0)
ENVIRONMENTS = pytest.mark.parametrize(
    "make", [SwarmEnv, SwarmParallelEnv], ids=["gymnasium", "pettingzoo"]
)


@ENVIRONMENTS
@pytest.mark.parametrize(
    ("seed", "message"),
    [
        (-1, "got -1"),
        ("x", "got 'x'"),
        (math.nan, "got nan"),
        ([1, 2], r"got \[1, 2\]"),
        (1.5, "got 1.5"),  # not seed 1
        (True, "got True"),
        (np.int64(-3), "got np.int64.-3."),
    ],
)
def test_a_seed_that_is_not_a_whole_number_from_0_is_refused(make, seed, message):
    env = make("baseline", SMALL)
    with pytest.raises(SimulationError, match=rf"^seed: expected a whole number ≥ 0, {message}$"):
        env.reset(seed=seed)
    assert env.core.episode._flight is None  # nothing started


@ENVIRONMENTS
def test_numpy_s_whole_numbers_are_seeds_as_python_s(make):
    first, _ = make("baseline", SMALL).reset(seed=np.int64(3))
    again, _ = make("baseline", SMALL).reset(seed=3)
    if isinstance(first, dict):
        first, again = first["uav_0"], again["uav_0"]
    assert np.array_equal(first, again)
