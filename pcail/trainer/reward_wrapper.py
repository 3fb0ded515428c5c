"""Reward relabelling: the generator sees the method's learned reward.

:class:`LearnedRewardVecEnv` sits between the raw vectorised env (under
VecMonitor, so true episode returns stay in ``info["episode"]``) and
VecNormalize (so it sees raw observations). Each step it replaces the true
reward with ``reward_fn(obs, acts, next_obs, dones)`` and buffers the
transition, so that after a rollout the trainer can hand the iteration's
policy samples to the discriminator (the ``imitation`` library's
composition, with the buffer in the wrapper).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import torch
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper
from stable_baselines3.common.vec_env.base_vec_env import VecEnvStepReturn

from pcail.algorithms.demos import PolicyBatch

RewardFn = Callable[
    [torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor], torch.Tensor
]


class LearnedRewardVecEnv(VecEnvWrapper):
    """Replaces rewards by a learned reward and records the transitions."""

    def __init__(
        self,
        venv: VecEnv,
        reward_fn: RewardFn,
        device: torch.device,
        action_low: np.ndarray,
        action_high: np.ndarray,
    ) -> None:
        super().__init__(venv)
        self.reward_fn, self.device = reward_fn, device
        self.action_low, self.action_high = action_low, action_high
        self._obs: np.ndarray | None = None
        self._acts: np.ndarray | None = None
        self._clear()

    def _clear(self) -> None:
        self._buf: dict[str, list[np.ndarray]] = {
            "obs": [],
            "acts": [],
            "next_obs": [],
            "dones": [],
            "rews": [],
        }
        self.true_returns: list[float] = []
        self.learned_rewards: list[float] = []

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
        for i, done in enumerate(dones):
            if done:
                next_obs[i] = infos[i]["terminal_observation"]
                if "episode" in infos[i]:
                    self.true_returns.append(float(infos[i]["episode"]["r"]))
        # A truncated episode did not terminate: its next state still has value.
        terminated = np.array(
            [
                d and not info.get("TimeLimit.truncated", False)
                for d, info in zip(dones, infos, strict=True)
            ],
            dtype=np.float32,
        )
        t = {
            k: torch.as_tensor(np.asarray(v, dtype=np.float32), device=self.device)
            for k, v in (
                ("obs", self._obs),
                ("acts", self._acts),
                ("next_obs", next_obs),
                ("dones", terminated),
            )
        }
        rews = self.reward_fn(t["obs"], t["acts"], t["next_obs"], t["dones"])
        for key, value in (
            ("obs", self._obs),
            ("acts", self._acts),
            ("next_obs", next_obs),
            ("dones", terminated),
        ):
            self._buf[key].append(np.asarray(value, dtype=np.float32))
        rews_np = rews.cpu().numpy().astype(np.float32)
        self._buf["rews"].append(rews_np)
        self._obs = np.asarray(obs)
        return obs, rews_np, dones, infos

    def pop_batch(self) -> tuple[PolicyBatch, list[float]]:
        """This rollout's transitions and the true returns of episodes that ended."""
        arrays = {
            k: torch.as_tensor(np.concatenate(v), device=self.device)
            for k, v in self._buf.items()
        }
        returns = self.true_returns
        self._clear()
        return PolicyBatch(**arrays), returns
