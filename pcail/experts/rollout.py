"""Episodes of a policy on a task, recorded for datasets and evaluation."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from pcail.envs.factory import make_env
from pcail.experts.policy import ExpertPolicy

Policy = Callable[[np.ndarray], np.ndarray]
"""Maps one observation to one action."""
EVAL_SEED = 1_000
"""First reset seed of the in-training checkpoint evaluations."""


@dataclasses.dataclass(frozen=True)
class Episode:
    """One recorded episode; ``qpos[t]``/``qvel[t]`` is the state at ``obs[t]``."""

    obs: np.ndarray
    acts: np.ndarray
    rews: np.ndarray
    next_obs: np.ndarray
    terminals: np.ndarray
    qpos: np.ndarray
    qvel: np.ndarray

    @property
    def ret(self) -> float:
        """Undiscounted return."""
        return float(self.rews.sum())

    def __len__(self) -> int:
        return len(self.obs)


def run_episode(
    env: gym.Env,
    policy: Policy | None,
    *,
    seed: int,
    rng: np.random.Generator,
    noise_std: float = 0.0,
) -> Episode:
    """Roll out one episode on an env made with ``make_env(..., record=True)``.

    Args:
        env: the task, wrapped by :class:`~pcail.envs.state_recorder.StateRecorder`.
        policy: deterministic policy, or None for uniformly random actions.
        seed: reset seed of the episode.
        rng: source of action noise and random actions.
        noise_std: std of Gaussian noise added to the policy's action (the
            executed action is clipped to the action space and recorded).
    """
    space = env.action_space
    assert isinstance(space, gym.spaces.Box)
    low, high = space.low, space.high
    obs, info = env.reset(seed=seed)
    state = info["state"]
    rows: dict[str, list] = {k: [] for k in ("obs", "acts", "rews", "next", "term")}
    qpos, qvel = [], []
    done = False
    while not done:
        if policy is None:
            act = rng.uniform(low, high).astype(np.float32)
        else:
            mean = policy(obs)
            noise = noise_std * rng.standard_normal(mean.shape) if noise_std > 0 else 0
            act = np.clip(mean + noise, low, high).astype(np.float32)
        qpos.append(state["qpos"])
        qvel.append(state["qvel"])
        next_obs, rew, terminated, truncated, info = env.step(act)
        state = info["state"]
        for key, value in zip(rows, (obs, act, rew, next_obs, terminated), strict=True):
            rows[key].append(value)
        obs = next_obs
        done = terminated or truncated
    return Episode(
        obs=np.asarray(rows["obs"], dtype=np.float32),
        acts=np.asarray(rows["acts"], dtype=np.float32),
        rews=np.asarray(rows["rews"], dtype=np.float32),
        next_obs=np.asarray(rows["next"], dtype=np.float32),
        terminals=np.asarray(rows["term"], dtype=bool),
        qpos=np.asarray(qpos),
        qvel=np.asarray(qvel),
    )


def evaluate(
    env_id: str,
    policy: Policy | None,
    *,
    n_episodes: int,
    seed: int,
    rng: np.random.Generator,
    noise_std: float = 0.0,
) -> np.ndarray:
    """Returns of ``n_episodes`` episodes, reset seeds ``seed, seed+1, ...``."""
    env = make_env(env_id, record=True)
    try:
        return np.array(
            [
                run_episode(
                    env, policy, seed=seed + i, rng=rng, noise_std=noise_std
                ).ret
                for i in range(n_episodes)
            ]
        )
    finally:
        env.close()


def save_checkpoint(
    env_id: str, policy: ExpertPolicy, out_dir: Path, step: int, n_eval: int
) -> dict[str, Any]:
    """Export ``policy`` as ``out_dir/checkpoints/step_<step>.npz`` and evaluate it
    on ``n_eval`` deterministic episodes; returns its ``summary.json`` record."""
    name = f"step_{step:08d}"
    policy.save(out_dir / "checkpoints" / f"{name}.npz")
    returns = evaluate(
        env_id, policy, n_episodes=n_eval, seed=EVAL_SEED, rng=np.random.default_rng(0)
    )
    return {
        "name": name,
        "step": step,
        "eval_mean": float(returns.mean()),
        "eval_std": float(returns.std()),
    }
