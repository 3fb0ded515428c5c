"""Your own gymnasium task with your own demonstrations, from Python.

Records demonstrations of ``point_mass:PointMass-v0`` (this folder's
``point_mass.py``) with a PD controller, some of them made worse by noise and
rated with a per-step confidence, trains GAIL (or any method, ``--algo``) on
them with no file in between, and compares the learned policy with random
actions. Run from anywhere::

    python examples/own_task.py --timesteps 50000 --out runs/point-mass
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))  # makes point_mass importable

from point_mass import expert_action

import pcail

ENV_ID = "point_mass:PointMass-v0"


def record_demos(episodes: int, seed: int) -> list[dict[str, np.ndarray]]:
    """Trajectories in imitation's layout: ``obs`` one longer than ``acts``.

    Half the episodes add Gaussian noise (std 0.8) to the controller's
    actions; their steps carry confidence 0.2, the clean ones 1.0.
    """
    env = gym.make(ENV_ID)
    rng = np.random.default_rng(seed)
    trajectories = []
    for episode in range(episodes):
        noisy = episode % 2 == 1
        obs, _ = env.reset(seed=seed + episode)
        states, actions, done, terminal = [obs], [], False, False
        while not done:
            act = expert_action(obs)
            if noisy:
                act = np.clip(act + rng.normal(0, 0.8, 1), -1, 1).astype(np.float32)
            obs, _, terminal, truncated, _ = env.step(act)
            states.append(obs)
            actions.append(act)
            done = terminal or truncated
        trajectories.append(
            {
                "obs": np.array(states),
                "acts": np.array(actions),
                "terminal": terminal,
                "confidence": np.full(len(actions), 0.2 if noisy else 1.0),
            }
        )
    return trajectories


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--algo", default="gail")
    parser.add_argument("--timesteps", type=int, default=50_000)
    parser.add_argument("--episodes", type=int, default=10)
    parser.add_argument("--out", default="runs/point-mass")
    args = parser.parse_args(argv)

    demos = pcail.from_trajectories(record_demos(args.episodes, seed=0), env_id=ENV_ID)
    print(f"{len(demos)} demonstration steps in {demos.n_trajectories} episodes")
    config = {
        "algo": args.algo,
        "total_timesteps": args.timesteps,
        "eval_every": 2,
        "ppo": {"n_envs": 2, "n_steps": 256, "batch_size": 128},
        "params": {"disc_updates": 5, "assess_pretrain_steps": 100},
    }
    result = pcail.train(config, demos=demos, env=ENV_ID, out_dir=args.out)
    random = pcail.random_return(ENV_ID, episodes=10)
    learned = pcail.evaluate(result.run_dir, episodes=10)["eval/return_mean"]
    print(f"trained {result.timesteps} timesteps in {result.wall_s:.0f} s")
    print(f"return: learned policy {learned:.2f}, random actions {random:.2f}")
    if result.reward is not None:
        obs = demos.obs[:3]
        reward = result.reward(obs, demos.acts[:3], demos.next_obs[:3], np.zeros(3))
        print(f"learned reward of the first 3 demonstration steps: {reward.round(3)}")
    print(f"run folder: {result.run_dir}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
