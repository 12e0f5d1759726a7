"""docs/model.md §5's point mass (kernels/physics.py): its integration held to pybullet's,
the autopilot by hand, the gusts' statistics, and the kernels held to the reference."""

import numpy as np
import pybullet
import pytest

from simulator.config import SimConfig
from simulator.inputs import build_inputs
from simulator.kernels import physics as kernel
from simulator.reference import physics as reference
from simulator.trial import seeded_inputs
from tests.simulator.conftest import make_map

WORLD = make_map([(0, 50, 0)], start=(0, 20, 0))
WINDY = {"wind_x": 1.0, "wind_z": -0.5, "gust_sigma": 0.8, "drag_quadratic": 0.2}


def physics_of(vehicles=3, seed=5, **changes):
    config = SimConfig(vehicles=vehicles, dynamics="point-mass", **changes)
    inputs = build_inputs(config, WORLD)
    return seeded_inputs(inputs, [np.random.default_rng(seed)], vehicles).physics, config


@pytest.mark.parametrize("changes", [{}, WINDY, {**WINDY, "mass": 1.3, "physics_substeps": 7}])
def test_the_integration_is_pybullet_s(changes):
    """pybullet integrates a body of the same mass, under the same gravity, with the same
    force applied at each of its steps (the held thrust plus the drag at its velocity in
    the step's wind), damping off: the same semi-implicit Euler scheme in double
    precision, so the two differ only by the order of their roundings — a few 1e-15 m over
    200 control steps and some 15 m of flight; 1e-9 m leaves a millionfold margin, while a
    wrong force, sign or scheme moves a position by millimetres within a step."""
    physics, config = physics_of(**changes)
    rng = np.random.default_rng(1)
    dt, n = config.dt, 3
    h = dt / physics.substeps
    pos = np.array([[0.0, 0, 0], [20.0, 0, 0], [0, 0, 20.0]])
    vel = rng.normal(size=(n, 3))
    client = pybullet.connect(pybullet.DIRECT)
    try:
        pybullet.setGravity(0, -config.gravity, 0, physicsClientId=client)
        pybullet.setTimeStep(h, physicsClientId=client)
        ball = pybullet.GEOM_SPHERE
        shape = pybullet.createCollisionShape(ball, radius=0.1, physicsClientId=client)
        bodies = []
        for i in range(n):
            body = pybullet.createMultiBody(config.mass, shape, basePosition=pos[i].tolist(),
                                            physicsClientId=client)  # fmt: skip
            pybullet.changeDynamics(body, -1, linearDamping=0, angularDamping=0,
                                    activationState=pybullet.ACTIVATION_STATE_DISABLE_SLEEPING,
                                    physicsClientId=client)  # fmt: skip
            pybullet.resetBaseVelocity(body, vel[i].tolist(), physicsClientId=client)
            bodies.append(body)
        live, worst = np.ones(n, bool), 0.0
        for k in range(200):
            thrust = rng.normal(0, 5, (n, 3)) + [0, config.mass * config.gravity, 0]
            out_pos, out_vel = np.empty_like(pos), np.empty_like(vel)
            wind = kernel.winds(live, physics, k * dt)
            kernel.integrate(pos, vel, thrust, live, physics, wind, dt, out_pos, out_vel)
            pos, vel = out_pos, out_vel
            for _ in range(physics.substeps):
                for i, body in enumerate(bodies):
                    v = np.array(pybullet.getBaseVelocity(body, physicsClientId=client)[0])
                    air = v - wind[i]
                    force = thrust[i] + reference.drag(physics, air[None])[0]
                    at = pybullet.getBasePositionAndOrientation(body, physicsClientId=client)[0]
                    pybullet.applyExternalForce(body, -1, force.tolist(), at, pybullet.WORLD_FRAME,
                                                physicsClientId=client)  # fmt: skip
                pybullet.stepSimulation(physicsClientId=client)
            theirs = [pybullet.getBasePositionAndOrientation(b, physicsClientId=client)[0]
                      for b in bodies]  # fmt: skip
            worst = max(worst, float(np.abs(np.array(theirs) - pos).max()))
    finally:
        pybullet.disconnect(client)
    assert worst <= 1e-9
    assert np.abs(pos - [[0.0, 0, 0], [20.0, 0, 0], [0, 0, 20.0]]).max() > 1.0  # it flew


@pytest.mark.parametrize("changes", [{}, WINDY])
def test_with_thrust_to_spare_one_integration_step_reaches_the_wanted_velocity(changes):
    """The autopilot cancels gravity and the drag it predicts at the step's start: over a
    single integration step that prediction is exact, so the vehicle flies what ζ asked."""
    physics, config = physics_of(physics_substeps=1, **changes)
    vel = np.array([[1.0, 0, 0], [0, 1.5, 0], [0.3, -1.0, 0.5]])
    wanted = vel + [[0.1, 0, 0], [0, -0.1, 0.05], [0.0, 0.1, 0]]
    pos, live = np.zeros((3, 3)), np.ones(3, bool)
    out_pos, out_vel = np.empty_like(pos), np.empty_like(vel)
    kernel.fly_point_masses(pos, vel, wanted, live, physics, config.dt, 2.0, out_pos, out_vel)
    np.testing.assert_allclose(out_vel, wanted, rtol=0, atol=1e-12)
    np.testing.assert_allclose(out_pos, config.dt * wanted, rtol=0, atol=1e-12)


def test_a_thrust_beyond_the_limit_is_clipped_to_it():
    physics, config = physics_of(max_thrust=12.0)
    vel = np.array([[1.0, 0, 0], [1.0, 0, 0], [1.0, 0, 0]])
    wanted = np.array([[1.0, 0, 0], [1.0, 1.0, 0], [-1.0, 0, 0]])  # hover, climb hard, reverse
    live = np.ones(3, bool)
    wind = kernel.winds(live, physics, 0.0)
    thrust = kernel.autopilot(vel, wanted, live, physics, wind, config.dt)
    sizes = np.linalg.norm(thrust, axis=1)
    assert sizes[0] < 12.0 and sizes[1] == pytest.approx(12.0) and sizes[2] == pytest.approx(12.0)
    assert thrust[1, 1] > 0 and thrust[2, 0] < 0  # clipped along what was asked


def test_the_gusts_are_smooth_with_the_sigma_asked_for():
    physics, _ = physics_of(vehicles=400, gust_sigma=0.7, gust_period=5.0)
    rows = np.arange(400)
    at = [reference.winds(rows, physics, t) for t in (0.0, 3.0, 40.0)]
    for wind in at:  # 1,200 numbers each: σ within 10 %, the mean within 4σ/√1200
        assert np.std(wind) == pytest.approx(0.7, rel=0.1)
        assert abs(np.mean(wind)) < 4 * 0.7 / np.sqrt(1200)
    # a control step later it has barely moved: the field's rate has an RMS of
    # σ·ω_rms ≈ 0.7 · 2.2 · 2π/5 ≈ 1.9 a second, so about 0.1 in 0.05 s
    step = reference.winds(rows, physics, 3.05) - at[1]
    assert np.sqrt(np.mean(step**2)) < 0.2
    gone = at[2] - at[0]  # but it moves, and does not come back (no common period)
    assert np.sqrt(np.mean(gone**2)) > 0.7


def test_every_trial_draws_its_own_gusts_from_its_seed():
    a, _ = physics_of(gust_sigma=0.5, seed=1)
    b, _ = physics_of(gust_sigma=0.5, seed=1)
    c, _ = physics_of(gust_sigma=0.5, seed=2)
    assert np.array_equal(a.gusts, b.gusts) and not np.array_equal(a.gusts, c.gusts)
    assert physics_of(seed=1)[0].gusts.shape[0] == 0  # no gusts: nothing drawn


def test_the_kernels_wind_is_the_reference_s():
    physics, _ = physics_of(vehicles=30, **WINDY)
    live = np.ones(30, bool)
    for t in (0.0, 7.3):
        mine, theirs = kernel.winds(live, physics, t), reference.winds(np.arange(30), physics, t)
        np.testing.assert_allclose(mine, theirs, rtol=0, atol=1e-12)


@pytest.mark.parametrize("changes", [{}, WINDY, {**WINDY, "max_thrust": 11.0}])
def test_the_kernels_fly_the_reference_s_point_masses(changes):
    physics, config = physics_of(vehicles=50, **changes)
    rng = np.random.default_rng(3)
    pos, vel = rng.normal(size=(50, 3)) * 5, rng.normal(size=(50, 3))
    wanted, live = vel + rng.normal(size=(50, 3)) * 0.1, rng.random(50) < 0.8
    flown = []
    for engine in (kernel, reference):
        out_pos, out_vel = pos.copy(), vel.copy()
        engine.fly_point_masses(pos, vel, wanted, live, physics, config.dt, 1.5, out_pos, out_vel)
        flown.append((out_pos, out_vel))
    for mine, theirs in zip(*flown, strict=True):
        np.testing.assert_allclose(mine, theirs, rtol=0, atol=1e-12)
    assert np.array_equal(flown[0][0][~live], pos[~live])  # a crashed row is left as it was


def test_without_drag_wind_or_a_thrust_limit_one_substep_flies_the_kinematic_step():
    """docs/model.md §5: the autopilot's prediction is then exact, so the point mass flies
    what the kinematic model flies, to rounding (compared over 20 steps, before the swarm's
    chaos can amplify a rounding)."""
    from simulator import load_controller, load_map
    from simulator.render import Trace
    from simulator.trial import run_trials

    flights = []
    exact = {"dynamics": "point-mass", "physics_substeps": 1, "drag_linear": 0.0,
             "drag_quadratic": 0.0, "max_thrust": 1e6}  # fmt: skip
    for changes in ({}, exact):
        trace = Trace()
        config = SimConfig(time=1.0, **changes)
        run_trials(load_controller("handcoded"), load_map("baseline"), config, 4, 1, trace)
        flights.append(trace.arrays())
    kinematic, point_mass = flights
    np.testing.assert_allclose(point_mass["position"], kinematic["position"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(point_mass["velocity"], kinematic["velocity"], rtol=0, atol=1e-9)
