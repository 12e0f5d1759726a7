"""The sense kernel fills each sense as the dense numpy reference does, from either search."""

import numpy as np
import pytest

from simulator import kernels, reference
from simulator.config import SimConfig
from simulator.inputs import build_inputs
from tests.simulator.conftest import OBSTACLE_WORLD, make_map, random_state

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
# a recon region about the same swarm, its cells of side 1 seen at random (issue 21)
RECON_WORLD = make_map(
    [],
    mission={"kind": "recon", "region": {"min": [-5, -3, -5], "max": [5, 3, 5]}, "cell": 1.0,
             "view_radius": 1.0},
    boxes=[{"min": [1, -3, -1], "max": [2, 1, 1]}],
    spheres=[{"center": [-2, 0, -2], "radius": 1.0}],
)  # fmt: skip
RECON = build_inputs(SimConfig(target_radius=1.5), RECON_WORLD)
# a guard mission's two teams about the same swarm (issue 35): senses within a team
GUARD_WORLD = make_map(
    [(0, 2, 0)], start=(-20, 0, 0), mission={"kind": "guard", "guard_start": [20, 0, 0]},
    boxes=[{"min": [1, -3, -1], "max": [2, 1, 1]}],
)  # fmt: skip
GUARD = build_inputs(
    SimConfig(target_radius=1.5, vehicles=20, roles=(12, 8), role_sensor_radius=(8.0, 2.0)),
    GUARD_WORLD,
)
OWN = {"getClosestOtherRole": "roles", "getNearestUnseen": "recon", "getClosestEnemy": "guard"}


def recon_state(seed, k=3, n=40, side=4.0, share=0.9):
    """random_state with its swarms' cells seen at random, ``share`` of them."""
    state = random_state(seed, k=k, n=n, side=side)
    seen = np.random.default_rng(seed).random((k, RECON.scoring.recon.cells)) < share
    return state._replace(seen=seen)


def table(engine, state, wants, grid=False, inputs=INPUTS):
    pairs = kernels.find_pairs(state.pos, state.alive, inputs.pair_radius, grid)
    out = np.zeros((len(ROWS), state.alive.size, 3))
    engine.sense_all(state, inputs.scoring, inputs.sensing, inputs.solids, wants, *pairs, out)
    return out


@pytest.mark.parametrize(
    ("inputs", "n"),
    [(INPUTS, 40), (OTHER_READINGS, 40), (ROLES, 15), (RECON, 40), (GUARD, 20)],
    ids=["printed", "earlier", "roles", "recon", "guard"],
)  # fmt: skip
@pytest.mark.parametrize("grid", [False, True], ids=["all", "grid"])
@pytest.mark.parametrize("seed", range(4))
def test_every_sense_equals_the_reference(seed, grid, inputs, n):
    side = 4.0 if n == 40 else 3.0
    state = recon_state(seed, n=n, side=side) if inputs is RECON else random_state(seed, 3, n, side)
    wants = np.ones(len(ROWS), bool)
    ours = table(kernels, state, wants, grid, inputs)
    theirs = table(reference, state, wants, inputs=inputs)
    said = (np.abs(theirs) > 0).any(axis=(1, 2))  # every sense has something to say
    kind = {id(ROLES): "roles", id(RECON): "recon", id(GUARD): "guard"}.get(id(inputs))
    assert all(said[ROWS.index(row)] for row in ROWS if OWN.get(row, kind) == kind)
    for row, name in enumerate(ROWS):
        np.testing.assert_allclose(ours[row], theirs[row], atol=1e-12, err_msg=name)


@pytest.mark.parametrize("name", ROWS)
def test_a_sense_asked_alone_is_the_same(name):
    inputs = RECON if name == "getNearestUnseen" else ROLES
    state = recon_state(11, n=15, side=3.0) if inputs is RECON else random_state(11)
    wants = np.array([row == name for row in ROWS])
    everything = np.ones(len(ROWS), bool)
    ours, every = (
        table(kernels, state, wants, inputs=inputs),
        table(kernels, state, everything, inputs=inputs),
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


@pytest.mark.parametrize("engine", [kernels, reference], ids=["kernels", "reference"])
def test_the_nearest_unseen_cell_is_unseen_and_nearest_and_zero_when_all_are_seen(engine):
    state = recon_state(4, k=2, n=10, share=0.97)
    wants = np.array([row == "getNearestUnseen" for row in ROWS])
    got = table(engine, state, wants, inputs=RECON)[ROWS.index("getNearestUnseen")]
    centres = reference.mission.cell_centres(RECON.scoring.recon)
    pos = state.pos.reshape(-1, 3)
    for m in range(pos.shape[0]):
        unseen = centres[~state.seen[m // 10]]
        distances = np.linalg.norm(unseen - pos[m], axis=1)
        assert np.linalg.norm(got[m]) == pytest.approx(distances.min())
        assert np.isclose(np.linalg.norm(unseen - (pos[m] + got[m]), axis=1), 0).any()
    everything = state._replace(seen=np.ones_like(state.seen))
    assert not table(engine, everything, wants, inputs=RECON).any()
