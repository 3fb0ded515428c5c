"""Per-task SB3 PPO settings chosen for wall-clock speed on one CPU core.

Values taken from rl-baselines3-zoo (``hyperparams/ppo.yml``, tuned MuJoCo
entries) are marked "zoo"; the rest trade sample efficiency for throughput:
several environments per rollout and large minibatches, so that one core
collects and trains at a few thousand steps per second.
"""

from __future__ import annotations

import dataclasses
from typing import Any, Literal


@dataclasses.dataclass(frozen=True)
class ExpertConfig:
    """How one task's expert is trained."""

    n_envs: int
    """Environments stepped together (DummyVecEnv)."""
    ppo: dict[str, Any]
    """Keyword arguments of ``stable_baselines3.PPO`` (no policy_kwargs)."""
    net_arch: tuple[int, ...] = (64, 64)
    """Hidden layer widths, shared by the actor and the critic."""
    activation: Literal["tanh", "relu"] = "tanh"
    """Hidden activation of both networks."""
    log_std_init: float = 0.0
    """Initial log standard deviation of the Gaussian policy."""
    norm_reward: bool = True
    """Whether VecNormalize also scales rewards (observations always)."""
    algorithm: str = "PPO"
    """The SB3 algorithm (only PPO is used: it is the fastest per step here)."""


_FAST = {
    "n_steps": 256,
    "batch_size": 256,
    "n_epochs": 10,
    "learning_rate": 3e-4,
    "gamma": 0.99,
    "gae_lambda": 0.95,
    "clip_range": 0.2,
}

CONFIGS: dict[str, ExpertConfig] = {
    "Hopper-v5": ExpertConfig(n_envs=8, ppo=_FAST),
    # zoo HalfCheetah: gamma 0.98, gae_lambda 0.92, clip_range 0.1,
    # log_std_init -2, ReLU, 256x256; larger batches than zoo's for speed.
    "HalfCheetah-v5": ExpertConfig(
        n_envs=4,
        ppo={
            **_FAST,
            "n_steps": 512,
            "n_epochs": 20,
            "learning_rate": 1e-4,
            "gamma": 0.98,
            "gae_lambda": 0.92,
            "clip_range": 0.1,
            "max_grad_norm": 0.8,
        },
        net_arch=(256, 256),
        activation="relu",
        log_std_init=-2.0,
    ),
    "Walker2d-v5": ExpertConfig(n_envs=8, ppo=_FAST),
    "Ant-v5": ExpertConfig(n_envs=8, ppo=_FAST),
}
"""Training settings per task id (Swimmer's expert comes from
:mod:`pcail.experts.ars`: PPO plateaued there at about 240)."""
