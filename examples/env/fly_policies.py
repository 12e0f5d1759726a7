"""Fly the swarm world as a learning environment: a random policy, then an evolved controller
as the policy, in the PettingZoo environment (one agent per vehicle) on the same starts, and
print each episode's return beside simulate's figures for the controller.

    .venv/bin/pip install -e '.[env]'
    .venv/bin/python examples/env/fly_policies.py [--seed S] [--controller FILE]

The return is minus the trial's C + D + CP (simulator/episode.py says how each step's share
is given out); the controller's trial record is simulate's, exactly.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from simulator import SimConfig, load_controller, load_map, run_trials
from simulator.env import SwarmParallelEnv

HERE = Path(__file__).resolve().parent
EVOLVED = HERE.parent / "thesis-comparison" / "controllers" / "test5.py"  # thesis-test5's best


def random_episode(env: SwarmParallelEnv, seed: int) -> tuple[float, dict]:
    rng = np.random.default_rng(seed)  # the policy's own generator, apart from the world's
    env.reset(seed=seed)
    total, infos = 0.0, {}
    while env.agents:
        actions = {agent: rng.uniform(-2, 2, 3) for agent in env.agents}
        _, rewards, _, _, infos = env.step(actions)
        total += sum(rewards.values())
    return total, next(iter(infos.values()))["trial"]


def controller_episode(env: SwarmParallelEnv, seed: int, controller: object) -> tuple[float, dict]:
    observations, _ = env.reset(seed=seed)
    agents, episode = env.possible_agents, env.core.episode
    total, infos = 0.0, {}
    while env.agents:
        full = np.zeros((len(agents), env.observation_space(agents[0]).shape[0]))
        for agent, row in observations.items():
            full[agents.index(agent)] = row
        desired = controller(episode.senses_of(full), len(agents))  # type: ignore[operator]
        observations, rewards, _, _, infos = env.step(
            {agent: desired[agents.index(agent)] for agent in env.agents}
        )
        total += sum(rewards.values())
    return total, next(iter(infos.values()))["trial"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--controller", type=Path, default=EVOLVED)
    args = parser.parse_args()
    config = SimConfig(time=160.0)
    env, controller = SwarmParallelEnv("baseline", config), load_controller(args.controller)
    for name, (total, trial) in (
        ("random policy", random_episode(env, args.seed)),
        (args.controller.name, controller_episode(env, args.seed, controller)),
    ):
        print(
            f"{name}: return {total:,.1f}; fitness {trial['fitness']:,.1f}, "
            f"{trial['targets_reached']} targets reached, {trial['crashes']} crashes"
        )
    (simulated,) = run_trials(controller, load_map("baseline"), config, args.seed, 1)
    print(
        f"simulate --seed {args.seed}: fitness {simulated.fitness:,.1f}, "
        f"{simulated.targets_reached} targets reached, {simulated.crashes} crashes"
    )


if __name__ == "__main__":
    main()
