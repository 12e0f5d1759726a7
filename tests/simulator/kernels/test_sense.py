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
# a swarm of roles of 15 (random_state's n), role 1 of a shorter sensor (issue 22)
ROLES = build_inputs(
    SimConfig(target_radius=1.5, vehicles=15, roles=(10, 5), role_sensor_radius=(8.0, 2.0)),
    OBSTACLE_WORLD,
)
WITHOUT_ROLES = [row for row in ROWS if row != "getClosestOtherRole"]


def table(engine, state, wants, grid=False, inputs=INPUTS):
    pairs = kernels.find_pairs(state.pos, state.alive, inputs.pair_radius, grid)
    out = np.zeros((len(ROWS), state.alive.size, 3))
    engine.sense_all(state, inputs.scoring, inputs.sensing, inputs.solids, wants, *pairs, out)
    return out


@pytest.mark.parametrize(
    ("inputs", "n"), [(INPUTS, 40), (OTHER_READINGS, 40), (ROLES, 15)],
    ids=["printed", "earlier", "roles"],
)  # fmt: skip
@pytest.mark.parametrize("grid", [False, True], ids=["all", "grid"])
@pytest.mark.parametrize("seed", range(4))
def test_every_sense_equals_the_reference(seed, grid, inputs, n):
    state = random_state(seed, k=3, n=n, side=4.0 if n == 40 else 3.0)
    wants = np.ones(len(ROWS), bool)
    ours = table(kernels, state, wants, grid, inputs)
    theirs = table(reference, state, wants, inputs=inputs)
    said = (np.abs(theirs) > 0).any(axis=(1, 2))  # every sense has something to say
    assert all(said[ROWS.index(row)] for row in (ROWS if inputs is ROLES else WITHOUT_ROLES))
    for row, name in enumerate(ROWS):
        np.testing.assert_allclose(ours[row], theirs[row], atol=1e-12, err_msg=name)


@pytest.mark.parametrize("name", ROWS)
def test_a_sense_asked_alone_is_the_same(name):
    state = random_state(11)
    wants = np.array([row == name for row in ROWS])
    everything = np.ones(len(ROWS), bool)
    ours, every = (
        table(kernels, state, wants, inputs=ROLES),
        table(kernels, state, everything, inputs=ROLES),
    )
    row = ROWS.index(name)
    np.testing.assert_array_equal(ours[row], every[row])
    assert ours[row].any()


@pytest.mark.parametrize("name", ROWS)
def test_a_sense_not_asked_for_is_left_as_it_was(name):
    state = random_state(12)
    wants = np.array([row == name for row in ROWS])
    pairs = kernels.find_pairs(state.pos, state.alive, ROLES.pair_radius, False)
    out = np.full((len(ROWS), state.alive.size, 3), 7.0)
    out[ROWS.index(name)] = 0.0  # the caller zeroes the rows it asks for
    kernels.sense_all(state, ROLES.scoring, ROLES.sensing, ROLES.solids, wants, *pairs, out)
    others = [row for row in range(len(ROWS)) if row != ROWS.index(name)]
    assert (out[others] == 7.0).all()


def test_the_nearest_of_another_role_is_of_another_role_and_seen():
    state = random_state(5, k=2, n=15)
    wants = np.array([row == "getClosestOtherRole" for row in ROWS])
    other = table(kernels, state, wants, inputs=ROLES)[ROWS.index("getClosestOtherRole")]
    pos, alive = state.pos.reshape(-1, 3), state.alive.reshape(-1)
    roles = np.tile(ROLES.sensing.roles, 2)
    radius = np.tile(ROLES.sensing.radii, 2)
    found = np.abs(other).sum(axis=1) > 0
    assert found.any()
    for m in np.flatnonzero(found):
        seen = pos[m] + other[m]
        j = int(np.argmin(np.linalg.norm(pos - seen, axis=1)))
        assert roles[j] != roles[m] and alive[j] and j // 15 == m // 15  # its own trial
        assert np.linalg.norm(other[m]) <= radius[m]
    assert not table(kernels, state, wants)[ROWS.index("getClosestOtherRole")].any()  # no roles
