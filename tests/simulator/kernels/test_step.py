"""The step kernel does what the numpy reference does, from crowded random states."""

import copy

import numpy as np
import pytest

from simulator import kernels, reference
from simulator.config import SimConfig
from simulator.fitness import new_tally
from simulator.inputs import build_inputs
from tests.simulator.conftest import OBSTACLE_WORLD, aimed, make_map, random_state

VARIANTS = {
    "default": {},
    "substeps": {"contact_substeps": 10},
    "both crash": {"pair_crash": "both"},
    "breve cone": {"cone_extent": "breve"},
    "eq15-velocity": {"zeta": "eq15-velocity"},
    "capped-acceleration": {"zeta": "capped-acceleration"},
    "tally over all": {"tally_over": "all"},
}


def desired_velocities(seed: int, rows: int) -> np.ndarray:
    rng = np.random.default_rng(seed + 100)
    out = rng.normal(scale=5, size=(rows, 3))
    out[::7], out[1::7], out[2::7] = np.nan, 0.0, 1e308
    return out


def fly_one_step(engine, state, desired, inputs):
    state = copy.deepcopy(state)
    tally = new_tally(state.alive.shape)
    static = np.random.default_rng(0).uniform(0, 0.6, state.alive.size)  # as if last step's
    table = np.zeros((len(kernels.SENSE_ROWS), state.alive.size, 3))
    wants = np.zeros(len(kernels.SENSE_ROWS), bool)
    # each engine's own pairs: the kernel's are only those that can touch in the step
    pairs = engine.sense_step(state, inputs, False, wants, table)
    with np.errstate(all="ignore"):
        engine.fly_step(state, desired, inputs, *pairs, 0.05, static, tally)
    return state, tally, static


@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("seed", range(5))
def test_kernel_step_equals_the_reference(seed, variant):
    inputs = build_inputs(SimConfig(target_radius=1.5, **VARIANTS[variant]), OBSTACLE_WORLD)
    state = random_state(seed)
    desired = desired_velocities(seed, state.alive.size)
    ref, ref_tally, ref_static = fly_one_step(reference, state, desired, inputs)
    got, got_tally, got_static = fly_one_step(kernels, state, desired, inputs)
    assert (ref.alive != state.alive).any()  # the case has crashes
    assert (ref.reached != state.reached).any()  # and targets reached
    np.testing.assert_array_equal(got.alive, ref.alive)
    np.testing.assert_array_equal(got.reached, ref.reached)
    np.testing.assert_array_equal(got_tally.crash_cause, ref_tally.crash_cause)
    np.testing.assert_array_equal(got_tally.crash_time, ref_tally.crash_time)
    pairs = [(got.pos, ref.pos), (got.vel, ref.vel), (got_static, ref_static)]
    pairs += [(got_tally.center, ref_tally.center), (got_tally.target, ref_tally.target)]
    for ours, theirs in pairs:
        np.testing.assert_allclose(ours, theirs, atol=1e-12)


def test_the_random_states_crash_by_every_cause():
    inputs = build_inputs(SimConfig(target_radius=1.5), OBSTACLE_WORLD)
    causes = set()
    for seed in range(5):
        state = random_state(seed)
        _, tally, _ = fly_one_step(
            kernels, state, desired_velocities(seed, state.alive.size), inputs
        )
        causes |= set(tally.crash_cause.reshape(-1).tolist())
    assert causes == {0, 1, 2, 3}


@pytest.mark.parametrize("seed", range(5))
def test_the_step_gets_the_pairs_near_enough_to_touch_in_their_order(seed):
    inputs = build_inputs(SimConfig(), OBSTACLE_WORLD)
    state = random_state(seed)
    table = np.zeros((len(kernels.SENSE_ROWS), state.alive.size, 3))
    wants = np.zeros(len(kernels.SENSE_ROWS), bool)
    first, second = kernels.find_pairs(state.pos, state.alive, inputs.pair_radius, False)
    pos = state.pos.reshape(-1, 3)
    near = np.linalg.norm(pos[second] - pos[first], axis=1) <= inputs.touch_radius
    got = kernels.sense_step(state, inputs, False, wants, table)
    assert 0 < near.sum() < near.size  # some pairs kept, some dropped
    np.testing.assert_array_equal(got[0], first[near])
    np.testing.assert_array_equal(got[1], second[near])
    vmax_dt = inputs.motion.max_speed * inputs.motion.dt  # the most a vehicle moves in a step
    assert inputs.touch_radius == pytest.approx(2 * inputs.body.bound + 2 * vmax_dt)


def test_a_pair_just_out_of_reach_that_rounding_brings_together_still_crashes():
    """Two cones head on near 1e8 (found by an adversarial test): the rounded start gap,
    2.0000000064, exceeds touch_radius (2.0) by more than a relative 1e-9, yet the rounded
    move brings them to 1.5999999961, within 2·bound (1.6), and they touch. The kernel must
    crash one as the reference, which tests every pair, does."""
    config = SimConfig(cone_extent="breve", min_speed=1.0, max_speed=1.0, dt=0.2, max_accel=1.0)
    far = (1e8, 3e7, -1e8)  # a map whose start is that far out
    inputs = build_inputs(config, make_map([(1e8, 3e7 + 50, -1e8)], start=far))
    assert inputs.touch_radius == pytest.approx(2.0)
    pos = [[99999999.75936641, 30000008.916019853, -100000001.4683973],
           [100000000.00016667, 30000009.85396794, -99999999.7184634]]  # fmt: skip
    u = [0.12040012733430996, 0.4689740438319874, 0.8749669454040852]
    state = aimed(
        np.array([pos]), np.array([[u, [-x for x in u]]]), np.ones((1, 2), bool),
        np.zeros((1, 2), np.int64),
    )  # fmt: skip
    crashed = []
    for engine in (reference, kernels):
        _, tally, _ = fly_one_step(engine, state, state.vel.reshape(-1, 3).copy(), inputs)
        crashed.append(tally.crash_cause[0].tolist())
    assert crashed == [[3, 0], [3, 0]]  # the lower-indexed one, by the other vehicle
