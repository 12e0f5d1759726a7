"""The sense kernel fills each sense as the dense numpy reference does, from either search."""

import numpy as np
import pytest

from simulator import kernels, reference
from simulator.config import SimConfig
from simulator.inputs import build_inputs
from tests.simulator.conftest import OBSTACLE_WORLD, random_state

INPUTS = build_inputs(SimConfig(target_radius=1.5), OBSTACLE_WORLD)
ROWS = kernels.SENSE_ROWS


# the readings of the senses (docs/model.md §2, §8): the defaults, then the earlier model's
OTHER_READINGS = build_inputs(
    SimConfig(target_radius=1.5, center_sign="toward", obstacle_sense="surface"), OBSTACLE_WORLD
)


def table(engine, state, wants, grid=False, inputs=INPUTS):
    pairs = kernels.find_pairs(state.pos, state.alive, inputs.pair_radius, grid)
    out = np.zeros((len(ROWS), state.alive.size, 3))
    engine.sense_all(state, inputs.scoring, inputs.sensing, inputs.solids, wants, *pairs, out)
    return out


@pytest.mark.parametrize("inputs", [INPUTS, OTHER_READINGS], ids=["printed", "earlier"])
@pytest.mark.parametrize("grid", [False, True], ids=["all", "grid"])
@pytest.mark.parametrize("seed", range(4))
def test_every_sense_equals_the_reference(seed, grid, inputs):
    state = random_state(seed, k=3, n=40, side=4.0)
    wants = np.ones(len(ROWS), bool)
    ours = table(kernels, state, wants, grid, inputs)
    theirs = table(reference, state, wants, inputs=inputs)
    assert (np.abs(theirs) > 0).any(axis=(1, 2)).all()  # every sense has something to say
    for row, name in enumerate(ROWS):
        np.testing.assert_allclose(ours[row], theirs[row], atol=1e-12, err_msg=name)


@pytest.mark.parametrize("name", ROWS)
def test_a_sense_asked_alone_is_the_same(name):
    state = random_state(11)
    wants = np.array([row == name for row in ROWS])
    ours, every = table(kernels, state, wants), table(kernels, state, np.ones(len(ROWS), bool))
    row = ROWS.index(name)
    np.testing.assert_array_equal(ours[row], every[row])
    assert ours[row].any()


@pytest.mark.parametrize("name", ROWS)
def test_a_sense_not_asked_for_is_left_as_it_was(name):
    state = random_state(12)
    wants = np.array([row == name for row in ROWS])
    pairs = kernels.find_pairs(state.pos, state.alive, INPUTS.pair_radius, False)
    out = np.full((len(ROWS), state.alive.size, 3), 7.0)
    out[ROWS.index(name)] = 0.0  # the caller zeroes the rows it asks for
    kernels.sense_all(state, INPUTS.scoring, INPUTS.sensing, INPUTS.solids, wants, *pairs, out)
    others = [row for row in range(len(ROWS)) if row != ROWS.index(name)]
    assert (out[others] == 7.0).all()
