"""Building blocks of a run: device, seeding, vectorised envs, PPO, demo tensors."""

from __future__ import annotations

import random
from typing import Any

import gymnasium as gym
import numpy as np
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.logger import Logger
from stable_baselines3.common.utils import set_random_seed
from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv, VecMonitor
from torch import nn

from pcail.algorithms.demos import DemoTensors
from pcail.algorithms.networks import HIDDEN
from pcail.config import PPOParams
from pcail.data.dataset import Dataset
from pcail.envs import USV_ENV_ID
from pcail.envs.factory import make_env


def resolve_device(name: str) -> torch.device:
    """``auto`` picks CUDA when present; ``cuda`` without a GPU is an error."""
    if name == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    if name == "cuda" and not torch.cuda.is_available():
        raise ValueError("device: cuda was asked for but no CUDA device is available")
    return torch.device(name)


def seed_everything(seed: int) -> np.random.Generator:
    """Seed python, numpy and torch; one torch thread; return the run's generator."""
    torch.set_num_threads(1)
    random.seed(seed)
    set_random_seed(seed)
    return np.random.default_rng(seed)


def make_vec_env(env_id: str, n_envs: int, seed: int) -> VecEnv:
    """``n_envs`` training envs (the batched simulator for the USV), monitored."""
    venv: VecEnv
    if env_id == USV_ENV_ID:
        from pcail.envs.usv.vec_env import USVVecEnv

        venv = USVVecEnv(n_envs, seed=seed)
    else:
        venv = DummyVecEnv([lambda: make_env(env_id) for _ in range(n_envs)])
        venv.seed(seed)
    return VecMonitor(venv)


def spaces_of(env_id: str) -> tuple[gym.spaces.Box, gym.spaces.Box]:
    env = make_env(env_id)
    try:
        obs_space, act_space = env.observation_space, env.action_space
    finally:
        env.close()
    assert isinstance(obs_space, gym.spaces.Box) and isinstance(
        act_space, gym.spaces.Box
    )
    return obs_space, act_space


def policy_kwargs() -> dict[str, Any]:
    """The shared 3 x 64 tanh actor and critic (paper, Sec. V-A); Adam's fused
    kernel (one call for every parameter, CPU and CUDA) saves about 5 % per run."""
    return {
        "net_arch": {"pi": list(HIDDEN), "vf": list(HIDDEN)},
        "activation_fn": nn.Tanh,
        "optimizer_kwargs": {"fused": True},
    }


def make_ppo(venv: VecEnv, ppo: PPOParams, seed: int, device: torch.device) -> PPO:
    model = PPO(
        "MlpPolicy",
        venv,
        n_steps=ppo.n_steps,
        batch_size=ppo.batch_size,
        n_epochs=ppo.n_epochs,
        learning_rate=ppo.learning_rate,
        gamma=ppo.gamma,
        gae_lambda=ppo.gae_lambda,
        clip_range=ppo.clip_range,
        ent_coef=ppo.ent_coef,
        vf_coef=ppo.vf_coef,
        max_grad_norm=ppo.max_grad_norm,
        use_sde=ppo.use_sde,
        sde_sample_freq=ppo.sde_sample_freq,
        target_kl=ppo.target_kl or None,
        policy_kwargs=policy_kwargs(),
        seed=seed,
        device=device,
        verbose=0,
    )
    model.set_logger(Logger(folder=None, output_formats=[]))
    return model


def demo_tensors(
    dataset: Dataset,
    labels: np.ndarray,
    act_space: gym.spaces.Box,
    device: torch.device,
) -> DemoTensors:
    """The dataset as tensors, actions clipped to the action space."""

    def t(x: np.ndarray) -> torch.Tensor:
        return torch.as_tensor(np.asarray(x, dtype=np.float32), device=device)

    first, second = dataset.consecutive_pairs()
    dones = (
        dataset.terminals if dataset.terminals is not None else np.zeros(len(dataset))
    )
    return DemoTensors(
        obs=t(dataset.obs),
        acts=t(np.clip(dataset.acts, act_space.low, act_space.high)),
        next_obs=None if dataset.next_obs is None else t(dataset.next_obs),
        dones=t(dones),
        labels=t(labels),
        pairs=torch.as_tensor(
            np.stack([first, second], 1), dtype=torch.long, device=device
        ),
    )


def return_range(dataset: Dataset, env_id: str) -> tuple[float, float] | None:
    """The range that puts a true return on PCAIL's progress scale (0 to 1).

    The demonstrations' lowest and highest trajectory return where they carry
    rewards and differ; else the task's random-policy return and the
    project's expert return (``experts.json``); else None (the scheduler then
    reads raw returns).
    """
    if dataset.rews is not None and dataset.n_trajectories > 1:
        returns = np.add.reduceat(np.asarray(dataset.rews), dataset.episode_starts)
        if float(returns.max() - returns.min()) > 1e-6:
            return float(returns.min()), float(returns.max())
    from pcail.experts.policy import load_records

    record = load_records().get(env_id)
    if record is None:
        return None
    return float(record["random_return"]), float(record["return_mean"])
