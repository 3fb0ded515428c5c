"""Reward relabelling: the generator learns from the method's learned reward.

:class:`TransitionRecorder` sits between the raw vectorised env (under
VecMonitor, so true episode returns stay in ``info["episode"]``) and
VecNormalize (so it sees raw observations). It buffers every transition and
hands PPO a zero reward. At the end of the rollout, before PPO's update,
:func:`relabel_rollout` writes the learned reward, computed for the whole
iteration in one batch, into SB3's rollout buffer and recomputes returns and
advantages. SB3 has already added ``gamma * V(s_T)`` to the (zero) reward of
every truncated step; that bootstrap term is kept. Rewards are scaled by the
running std of their discounted return (VecNormalize's rule), the same for
every method, unless ``ppo.norm_reward`` is off.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import torch
from stable_baselines3.common.buffers import RolloutBuffer
from stable_baselines3.common.running_mean_std import RunningMeanStd
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper
from stable_baselines3.common.vec_env.base_vec_env import VecEnvStepReturn


class TransitionRecorder(VecEnvWrapper):
    """Buffers raw transitions and returns zero rewards (see module docstring)."""

    def __init__(self, venv: VecEnv, device: torch.device) -> None:
        super().__init__(venv)
        self.device = device
        assert isinstance(venv.action_space, gym.spaces.Box)
        self.action_low = venv.action_space.low
        self.action_high = venv.action_space.high
        self._obs: np.ndarray | None = None
        self._acts: np.ndarray | None = None
        self._clear()

    def _clear(self) -> None:
        self._buf: dict[str, list[np.ndarray]] = {
            "obs": [],
            "acts": [],
            "next_obs": [],
            "dones": [],
        }
        self.true_returns: list[float] = []

    def reset(self) -> np.ndarray:
        self._obs = np.asarray(self.venv.reset())
        return self._obs

    def step_async(self, actions: np.ndarray) -> None:
        self._acts = np.clip(actions, self.action_low, self.action_high)
        self.venv.step_async(actions)

    def step_wait(self) -> VecEnvStepReturn:
        obs, _, dones, infos = self.venv.step_wait()
        assert self._obs is not None and self._acts is not None
        next_obs = np.array(obs, copy=True)
        terminated = np.zeros(len(dones), dtype=np.float32)
        for i, done in enumerate(dones):
            if done:
                next_obs[i] = infos[i]["terminal_observation"]
                terminated[i] = not infos[i].get("TimeLimit.truncated", False)
                if "episode" in infos[i]:
                    self.true_returns.append(float(infos[i]["episode"]["r"]))
        self._buf["obs"].append(np.asarray(self._obs, dtype=np.float32))
        self._buf["acts"].append(np.asarray(self._acts, dtype=np.float32))
        self._buf["next_obs"].append(next_obs.astype(np.float32))
        self._buf["dones"].append(terminated)
        self._obs = np.asarray(obs)
        return obs, np.zeros(len(dones), dtype=np.float32), dones, infos

    def pop_transitions(self) -> tuple[dict[str, torch.Tensor], list[float]]:
        """This rollout's transitions (flat, step-major) and finished true returns."""
        arrays = {
            k: torch.as_tensor(np.concatenate(v), device=self.device)
            for k, v in self._buf.items()
        }
        returns = self.true_returns
        self._clear()
        return arrays, returns


class RewardScaler:
    """Divides rewards by the running std of their discounted return; with
    ``enabled`` False it passes them through untouched."""

    def __init__(
        self, n_envs: int, gamma: float, clip: float = 10.0, enabled: bool = True
    ) -> None:
        self.rms = RunningMeanStd(shape=())
        self.ret = np.zeros(n_envs)
        self.gamma, self.clip, self.enabled = gamma, clip, enabled

    def __call__(self, rews: np.ndarray, episode_starts: np.ndarray) -> np.ndarray:
        """``rews`` and ``episode_starts`` of shape (n_steps, n_envs)."""
        if not self.enabled:
            return rews
        returns = np.empty_like(rews, dtype=np.float64)
        for t in range(len(rews)):
            self.ret = self.ret * self.gamma * (1.0 - episode_starts[t]) + rews[t]
            returns[t] = self.ret
        self.rms.update(returns.reshape(-1))
        return np.clip(rews / np.sqrt(self.rms.var + 1e-8), -self.clip, self.clip)

    def state(self) -> dict[str, object]:
        return {
            "mean": self.rms.mean,
            "var": self.rms.var,
            "count": self.rms.count,
            "ret": self.ret,
        }

    def load_state(self, state: dict) -> None:
        self.rms.mean, self.rms.var = state["mean"], state["var"]
        self.rms.count, self.ret = state["count"], state["ret"]


def relabel_rollout(
    buffer: RolloutBuffer,
    rews: torch.Tensor,
    scaler: RewardScaler,
    last_values: torch.Tensor,
    dones: np.ndarray,
) -> None:
    """Add the scaled learned reward to the buffer and recompute advantages."""
    shaped = rews.detach().cpu().numpy().reshape(buffer.rewards.shape)
    buffer.rewards += scaler(shaped, buffer.episode_starts).astype(np.float32)
    buffer.compute_returns_and_advantage(last_values=last_values, dones=dones)
