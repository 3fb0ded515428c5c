"""What the project sets per task: the paper's tasks and their tuned defaults.

The values were chosen by measurement; the runs that chose them are in
docs/benchmarks.md ("PPO settings", "Reward scaling", "Discriminator").
"""

from __future__ import annotations

import dataclasses

from pcail.params import PPOParams

ENV_IDS = (
    "Pendulum-v1",
    "Hopper-v5",
    "Walker2d-v5",
    "HalfCheetah-v5",
    "Swimmer-v5",
    "Ant-v5",
    "pcail/USVRecon-v0",
)
"""The seven tasks of the paper (MuJoCo tasks at gymnasium's v5)."""

NEVER_TERMINATES = frozenset({"Pendulum-v1", "HalfCheetah-v5", "Swimmer-v5"})
"""Tasks whose episodes only end by the time limit (no termination rule)."""

_MUJOCO = PPOParams(n_envs=8, n_steps=256, batch_size=256, target_kl=0.02)

PPO_DEFAULTS: dict[str, PPOParams] = {
    "Pendulum-v1": PPOParams(
        n_envs=4,
        n_steps=512,
        batch_size=256,
        n_epochs=10,
        learning_rate=5e-4,
        gamma=0.99,
        gae_lambda=0.95,
        ent_coef=0.005,
        use_sde=True,
        sde_sample_freq=4,
        target_kl=0.02,
    ),
    "Hopper-v5": dataclasses.replace(_MUJOCO, norm_reward=False),
    "Walker2d-v5": dataclasses.replace(_MUJOCO, norm_reward=False),
    "HalfCheetah-v5": _MUJOCO,
    "Swimmer-v5": dataclasses.replace(_MUJOCO, gamma=0.9999),
    "Ant-v5": _MUJOCO,
    "pcail/USVRecon-v0": _MUJOCO,
}
"""PPO defaults of the paper's tasks: 2048 transitions per iteration from
several envs, minibatches of 256 and the trust-region guard
``target_kl = 0.02``; the learned reward unscaled on Hopper and Walker2d
(docs/benchmarks.md, "PPO settings" and "Reward scaling")."""

GENERIC_PPO = PPOParams(n_envs=4, n_steps=512, batch_size=256, target_kl=0.02)
"""PPO defaults of every other task: the tuned tasks' shape of an iteration
and trust-region guard, SB3's defaults for the rest, and the learned reward
scaled (docs/benchmarks.md, "PPO settings"). A run records them in its
config.json and ``task.json`` says ``"ppo_defaults": "generic"``."""

DISC_GRAD_PENALTY: dict[str, float] = {
    **{env_id: 0.0 for env_id in ENV_IDS},
    "Pendulum-v1": 0.1,
    "Swimmer-v5": 10.0,
    "HalfCheetah-v5": 10.0,
    "Walker2d-v5": 10.0,
}
"""Per-task default of ``AlgoParams.disc_grad_penalty`` (0 for other tasks):
on where the discriminator otherwise wins (docs/benchmarks.md,
"Discriminator")."""

DISC_ENTROPY_BONUS: dict[str, float] = {env_id: 0.0 for env_id in ENV_IDS}
"""Per-task default of ``AlgoParams.disc_entropy_bonus``; 0 (off) on every task
until measurement chooses otherwise (docs/benchmarks.md, "Discriminator")."""
