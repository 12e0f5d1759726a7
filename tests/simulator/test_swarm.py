"""Each trial's start (docs/model.md §4): in the cube, at minimum speed, no two cones touching."""

import numpy as np
import pytest

from simulator import reference
from simulator.config import SimConfig
from simulator.errors import SimulationError
from simulator.inputs import build_inputs
from simulator.maps import load_map
from simulator.swarm import start_state


@pytest.mark.parametrize(("vehicles", "side"), [(20, 6.0), (60, 6.0), (300, 4.0)])
def test_starts_are_in_the_cube_at_minimum_speed_and_apart(vehicles, side):
    config = SimConfig(vehicles=vehicles, start_side=side)
    world = load_map("baseline")
    inputs = build_inputs(config, world)
    state = start_state([np.random.default_rng(s) for s in range(2)], inputs, config)
    assert state.pos.shape == (2, vehicles, 3)
    assert (np.abs(state.pos - world.start) <= side / 2).all()
    np.testing.assert_allclose(np.linalg.norm(state.vel, axis=2), config.min_speed)
    for k in range(2):  # the reference finds no contact in what the kernels placed
        pairs = reference.find_pairs(state.pos[k : k + 1], state.alive[k : k + 1], 1.0)
        touching = reference.touching_rows(state.pos[k], state.vel[k], inputs.body,
                                           inputs.solids, *pairs)  # fmt: skip
        assert not touching.any()


def test_a_crowded_start_redraws_until_no_cone_touches_another():
    """300 vehicles in a cube of side 4 (and the ground at its bottom face): the first draw
    has touching pairs, the start has none (the previous test checks it), and the draws
    are the trial's own: the same seed, the same start."""
    config = SimConfig(vehicles=300, start_side=4.0)
    inputs = build_inputs(config, load_map("baseline"))
    first = start_state([np.random.default_rng(3)], inputs, config)
    again = start_state([np.random.default_rng(3)], inputs, config)
    np.testing.assert_array_equal(first.pos, again.pos)
    raw = np.random.default_rng(3).uniform(-2, 2, (300, 3))
    assert not np.allclose(first.pos[0], raw)  # some were redrawn


def test_a_swarm_that_cannot_fit_is_refused():
    config = SimConfig(vehicles=30, start_side=0.2)
    inputs = build_inputs(config, load_map("baseline"))
    with pytest.raises(SimulationError, match="raise start_side"):
        start_state([np.random.default_rng(0)], inputs, config)
